// The comparison's reports: a line per frame for people, JSON for scripts, JUnit XML for CI systems (one
// test case per frame, so that a frame regression shows the way a failing test does).
#include <cmath>
#include <nlohmann/json.hpp>

#include "base/markup.h"
#include "compare/compare.h"

namespace bulbfarm::compare {

namespace {

struct Counts {
  int pass = 0, identical = 0, warn = 0, fail = 0;
};

Counts count(const std::vector<FrameResult>& results) {
  Counts c;
  for (const auto& r : results) {
    if (r.verdict == Verdict::kPass) ++c.pass;
    if (r.verdict == Verdict::kWarn) ++c.warn;
    if (r.verdict == Verdict::kFail) ++c.fail;
    if (r.tier == "hash") ++c.identical;
  }
  return c;
}

// The report's markup escape serves XML too: &#39; and U+FFFD (for control characters, which XML 1.0
// does not allow) are both valid XML.
std::string xml_escape(const std::string& s) { return markup::escape(s); }

// JSON has no infinity: an identical comparison's PSNR is null.
nlohmann::ordered_json number(double v) {
  if (std::isfinite(v)) return v;
  return nullptr;
}

}  // namespace

void print_text(const std::vector<FrameResult>& results, const Side& a, const Side& b, std::FILE* out) {
  std::fprintf(out, "compare: %s %s against %s %s\n", kind_name(a.kind), a.path.c_str(), kind_name(b.kind),
               b.path.c_str());
  for (const auto& r : results) {
    if (r.tier == "hash") {
      std::fprintf(out, "%s: pass (identical pixel hash)\n", r.name.c_str());
      continue;
    }
    const char* verdict = r.verdict == Verdict::kFail   ? "FAIL"
                          : r.verdict == Verdict::kWarn ? "warn"
                                                        : "pass";
    std::fprintf(out, "%s: %s: %s%s%s\n", r.name.c_str(), verdict, r.message.c_str(),
                 r.diff_image.empty() ? "" : "; diff ", r.diff_image.c_str());
  }
  const Counts c = count(results);
  std::fprintf(out, "summary: %zu frames: %d pass (%d with identical hashes), %d warn, %d fail\n",
               results.size(), c.pass + c.warn, c.identical, c.warn, c.fail);
  std::fflush(out);
}

std::string to_json(const std::vector<FrameResult>& results, const Side& a, const Side& b,
                    const Options& options) {
  using J = nlohmann::ordered_json;
  const Thresholds& t = options.thresholds;
  J frames = J::array();
  for (const auto& r : results) {
    J f = {{"frame", r.frame}, {"name", r.name}, {"verdict", verdict_name(r.verdict)}, {"tier", r.tier}};
    if (!r.message.empty()) f["message"] = r.message;
    if (!r.a_hash.empty()) f["a_hash"] = r.a_hash;
    if (!r.b_hash.empty()) f["b_hash"] = r.b_hash;
    if (r.stats) {
      const ImageStats& s = *r.stats;
      f["width"] = s.width;
      f["height"] = s.height;
      f["max_error"] = s.max_error;
      f["max_x"] = s.max_x;
      f["max_y"] = s.max_y;
      f["max_channel"] = s.max_channel;
      f["mean_error"] = s.mean_error;
      f["rms_error"] = s.rms_error;
      f["psnr"] = number(s.psnr);
      f["pixels"] = s.pixels;
      f["pixels_over_fail"] = s.over_fail;
      f["pixels_over_warn"] = s.over_warn;
      f["percent_over_fail"] = s.pixels ? 100.0 * s.over_fail / s.pixels : 0.0;
      f["percent_over_warn"] = s.pixels ? 100.0 * s.over_warn / s.pixels : 0.0;
    }
    if (!r.diff_image.empty()) f["diff_image"] = r.diff_image;
    frames.push_back(f);
  }
  const Counts c = count(results);
  const J doc = {{"a", {{"kind", kind_name(a.kind)}, {"path", a.path}}},
                 {"b", {{"kind", kind_name(b.kind)}, {"path", b.path}}},
                 {"channels", options.channels},
                 {"thresholds",
                  {{"fail", t.fail},
                   {"fail_percent", t.fail_percent},
                   {"warn", t.warn},
                   {"warn_percent", t.warn_percent},
                   {"hard_fail", number(t.hard_fail)}}},
                 {"summary",
                  {{"frames", results.size()},
                   {"pass", c.pass},
                   {"identical", c.identical},
                   {"warn", c.warn},
                   {"fail", c.fail}}},
                 {"frames", frames}};
  return doc.dump(2) + "\n";
}

std::string to_junit(const std::vector<FrameResult>& results, const Side& a, const Side& b) {
  const Counts c = count(results);
  const std::string suite = "bulbfarm compare " + a.path + " " + b.path;
  std::string x = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  x += "<testsuites tests=\"" + std::to_string(results.size()) + "\" failures=\"" + std::to_string(c.fail) +
       "\">\n";
  x += "  <testsuite name=\"" + xml_escape(suite) + "\" tests=\"" + std::to_string(results.size()) +
       "\" failures=\"" + std::to_string(c.fail) + "\" errors=\"0\" skipped=\"0\">\n";
  for (const auto& r : results) {
    x += "    <testcase classname=\"bulbfarm.compare\" name=\"" + xml_escape(r.name) + "\"";
    if (r.verdict == Verdict::kPass && r.message.empty()) {
      x += "/>\n";
      continue;
    }
    x += ">\n";
    const std::string detail = r.message + (r.diff_image.empty() ? "" : "\ndiff image: " + r.diff_image);
    if (r.verdict == Verdict::kFail)
      x += "      <failure type=\"" + r.tier + "\" message=\"" + xml_escape(r.message) + "\">" +
           xml_escape(detail) + "</failure>\n";
    else  // JUnit has no warning: a warning passes and says why in the case's output
      x += "      <system-out>" + std::string(verdict_name(r.verdict)) + ": " + xml_escape(detail) +
           "</system-out>\n";
    x += "    </testcase>\n";
  }
  x += "  </testsuite>\n</testsuites>\n";
  return x;
}

}  // namespace bulbfarm::compare
