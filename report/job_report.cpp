#include "report/job_report.h"

#include <signal.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <optional>
#include <set>
#include <sstream>

#include "base/build_info.h"
#include "base/markup.h"
#include "farm/files.h"
#include "farm/inspect.h"
#include "farm/job.h"
#include "farm/job_lock.h"
#include "farm/journal.h"
#include "farm/progress.h"
#include "farm/record.h"
#include "report/plot.h"
#include "report/thumbnail.h"

namespace bulbfarm::report {

using markup::escape;
using markup::number;
using markup::url_path;

namespace fs = std::filesystem;

namespace {

constexpr int kLogLines = 20;          // lines of a failed frame's last log shown on the page
constexpr size_t kLogLineChars = 400;  // a longer line is cut (a log can hold anything)
constexpr int kReloadSeconds = 5;      // the page's reload period while a farm runs the job

struct FrameInfo {
  int frame = 0;
  std::optional<farm::FrameRecord> record;
  bool done = false;
  FrameMark mark = FrameMark::kPending;
  int attempts = 0;                   // attempts made, over every run, not counting interrupted ones
  int interrupted = 0;                // attempts stopped from outside (Ctrl-C, SIGTERM): not tries
  std::vector<std::string> failures;  // reasons of failed attempts, oldest first
  std::string thumb;                  // path of the thumbnail, if there is one
  std::string thumb_problem;
  std::string verify_problem;   // with --verify / --golden
  std::string compare_verdict;  // from compare's JSON
};

// Whether a failed attempt was the scheduler's timeout rather than the frame's own error.
bool is_timeout(const std::string& reason) {
  return reason.find("timeout") != std::string::npos || reason.find("no progress") != std::string::npos ||
         reason.find("no heartbeat") != std::string::npos;
}

// Removes temporary files under `dir` whose writer has died (a refresh killed with its farm); a live
// writer's (a `bulbfarm report` running beside a refresh) are left alone.
void sweep_dead_temp_files(const std::string& dir) {
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (!is_temp_name(name)) continue;
    const int pid = std::atoi(name.substr(name.rfind("tmp-") + 4).c_str());
    if (pid > 0 && (::kill(pid, 0) == 0 || errno != ESRCH)) continue;
    std::error_code rm;
    fs::remove(it->path(), rm);
  }
}

// The last `count` lines of a log, each cut to a sane length.
std::vector<std::string> tail_lines(const std::string& path, int count) {
  std::vector<std::string> lines;
  std::istringstream in(farm::read_file(path));
  std::string line;
  while (std::getline(in, line)) {
    if (line.size() > kLogLineChars) line = line.substr(0, kLogLineChars) + " [...]";
    lines.push_back(line);
    if (static_cast<int>(lines.size()) > count) lines.erase(lines.begin());
  }
  return lines;
}

// A URL from the page's directory to `target`, for href and src.
std::string link(const std::string& page_dir, const std::string& target) {
  std::error_code ec;
  fs::path rel = fs::relative(fs::absolute(target, ec), fs::absolute(page_dir, ec), ec);
  if (ec || rel.empty()) rel = fs::absolute(target, ec);
  return escape(url_path(rel.generic_string()));
}

// A path as a shell word, for the commands the page suggests (copied into a terminal as they are).
std::string shell_word(const std::string& s) {
  if (!s.empty() &&
      s.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789._-/+=:,@") ==
          std::string::npos)
    return s;
  std::string out = "'";
  for (const char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

std::string frame_number_text(int frame) {
  char text[16];
  std::snprintf(text, sizeof text, "%04d", frame);
  return text;
}

struct Page {
  std::string html;
  void add(const std::string& s) { html += s; }
};

const char* kStyle = R"CSS(
:root { color-scheme: dark; --bg:#14161b; --panel:#1d2027; --line:#2d313b; --text:#e4e6eb; --dim:#9aa0ab;
  --done:#6cb6ff; --retried:#f0a03c; --timed:#c678dd; --failed:#ff5c5c; --pending:#5b606b; --rendering:#8fd694; }
* { box-sizing: border-box; }
body { margin: 0; background: var(--bg); color: var(--text); font: 14px/1.45 system-ui, sans-serif; }
header { padding: 18px 24px 12px; border-bottom: 1px solid var(--line); }
h1 { margin: 0 0 4px; font-size: 20px; font-weight: 600; word-break: break-all; }
h2 { font-size: 16px; font-weight: 600; margin: 28px 0 10px; }
main { padding: 0 24px 40px; }
.sub { color: var(--dim); word-break: break-all; }
.state { display: inline-block; padding: 2px 10px; border-radius: 10px; font-weight: 600; margin-right: 8px; }
.state.running { background: #1f3b24; color: var(--rendering); }
.state.finished { background: #1b2f45; color: var(--done); }
.state.failed, .state.stopped { background: #45201f; color: var(--failed); }
.state.interrupted, .state.incomplete { background: #3f3320; color: var(--retried); }
.bar { height: 6px; background: var(--line); border-radius: 3px; overflow: hidden; margin: 10px 0 0; max-width: 640px; }
.bar span { display: block; height: 100%; background: var(--done); }
.sheet { display: grid; grid-template-columns: repeat(auto-fill, minmax(170px, 1fr)); gap: 10px; }
.frame { margin: 0; background: var(--panel); border-radius: 6px; overflow: hidden; border: 2px solid transparent; }
.frame img, .frame .nothumb { display: block; width: 100%; height: auto; background: #000; }
.frame .nothumb { aspect-ratio: var(--aspect); display: flex; align-items: center; justify-content: center;
  color: var(--dim); font-size: 12px; padding: 6px; text-align: center; }
.frame figcaption { padding: 4px 8px; font-size: 12px; color: var(--dim); display: flex; justify-content: space-between; gap: 6px; }
.frame figcaption b { color: var(--text); font-weight: 600; }
.frame.retried { border-color: var(--retried); } .frame.timed-out { border-color: var(--timed); }
.frame.failed { border-color: var(--failed); } .frame.failed .nothumb { color: var(--failed); }
.frame.rendering { border-color: var(--rendering); } .frame.pending { opacity: 0.55; }
.frame .cmp-fail { color: var(--failed); } .frame .cmp-warn { color: var(--retried); }
.plots { display: grid; grid-template-columns: repeat(auto-fill, minmax(420px, 1fr)); gap: 14px; }
.plotbox { background: var(--panel); border-radius: 6px; padding: 10px 12px; }
.plotbox h3 { margin: 0 0 4px; font-size: 13px; font-weight: 600; }
svg.plot { width: 100%; height: auto; display: block; }
svg.plot .grid { stroke: var(--line); stroke-width: 1; }
svg.plot .tick, svg.plot .unit { fill: var(--dim); font: 11px system-ui, sans-serif; }
svg.plot .series { fill: none; stroke: #3f6f9c; stroke-width: 1.2; }
svg.plot .pt.done { fill: var(--done); } svg.plot .pt.retried { fill: var(--retried); }
svg.plot .pt.timed-out { fill: var(--timed); } svg.plot .pt.rendering { fill: var(--rendering); }
svg.plot path.pt { fill: none; stroke-width: 1.6; } svg.plot path.pt.failed { stroke: var(--failed); }
svg.plot path.pt.pending, svg.plot path.pt.rendering { stroke: var(--pending); }
svg.plot circle.pt.failed { fill: var(--failed); }
.legend { color: var(--dim); font-size: 12px; margin: 6px 0 0; }
.legend i { display: inline-block; width: 10px; height: 10px; border-radius: 5px; margin: 0 4px 0 12px; vertical-align: -1px; }
table { border-collapse: collapse; background: var(--panel); border-radius: 6px; overflow: hidden; }
td, th { padding: 5px 12px; border-bottom: 1px solid var(--line); text-align: left; vertical-align: top; }
th { color: var(--dim); font-weight: 500; white-space: nowrap; }
td { word-break: break-all; }
code, pre { font: 12px/1.4 ui-monospace, monospace; }
pre { background: #0e0f13; border: 1px solid var(--line); border-radius: 6px; padding: 10px; overflow-x: auto;
  white-space: pre-wrap; word-break: break-all; margin: 6px 0 0; }
.failure { background: var(--panel); border-left: 3px solid var(--failed); border-radius: 6px; padding: 10px 14px; margin: 0 0 12px; }
.ok { color: var(--rendering); } .bad { color: var(--failed); } .warn { color: var(--retried); }
video { max-width: 100%; border-radius: 6px; background: #000; }
a { color: var(--done); }
footer { color: var(--dim); font-size: 12px; padding: 16px 24px; border-top: 1px solid var(--line); }
)CSS";

// A job's page, written in steps: first what the job directory says (the journal, the records, the
// thumbnails, compare's results), then the page's sections in order.
struct ReportWriter {
  const ReportOptions& options;
  const farm::Job job;
  std::string report_dir, thumbs_dir, page_dir;
  ReportSummary summary;
  Json job_json;
  int samples = 1;
  std::vector<int> frame_numbers;

  // From the journal.
  std::vector<std::string> journal_problems;
  std::map<int, FrameInfo> info;
  std::map<int, size_t> last_start, last_outcome;  // event index + 1 of each frame's last start and outcome
  std::map<int, bool> outcome_failed;
  Json last_run = Json::object();
  bool last_run_resumed = false;
  // The job's state, and what the checks found.
  std::string state;
  bool running = false;
  bool verify = false;
  int golden_mismatches = 0, verify_failures = 0;
  std::string compare_path;
  std::optional<Json> compare;
  // Totals over the done frames.
  double render_total = 0, render_max = 0, rss_max = 0;
  std::map<std::string, int> builds, simd, precisions, hosts;

  Page p;

  explicit ReportWriter(const ReportOptions& o) : options(o), job(farm::Job::open(o.job_dir)) {
    report_dir = job.dir() + "/report";
    thumbs_dir = report_dir + "/thumbs";
    farm::ensure_directory(thumbs_dir);
    sweep_dead_temp_files(report_dir);
    sweep_dead_temp_files(thumbs_dir);
    summary.page = options.out.empty() ? report_dir + "/index.html" : options.out;
    if (fs::is_directory(summary.page))
      throw bad_input("--out " + summary.page + " is a directory",
                      "name the page's file, e.g. " + summary.page + "/index.html");
    page_dir = fs::path(summary.page).parent_path().empty() ? std::string(".")
                                                            : fs::path(summary.page).parent_path().string();
    job_json = Json::parse(farm::read_file(job.dir() + "/job.json"));
    const Json& output = job_json["timeline"]["output"];
    samples = output.is_object() ? output.value("samples", 1) : 1;
    frame_numbers = job.frames();
  }

  ReportSummary write() {
    read_journal();
    find_state();
    judge_frames();
    update_thumbnails();
    read_compare();
    add_totals();
    page_header();
    page_sheet();
    page_plots();
    page_video();
    page_failures();
    page_checks();
    page_settings();
    page_notes();
    farm::publish_file(summary.page, p.html);
    return summary;
  }

  // The journal: attempts, failures and what each run was started with.
  void read_journal() {
    const std::vector<Json> events = farm::read_job_journals(job.dir(), &journal_problems);
    for (int f : frame_numbers) info[f].frame = f;
    for (size_t i = 0; i < events.size(); ++i) {
      const Json& e = events[i];
      using farm::JournalEvent;
      const std::optional<JournalEvent> event = farm::journal_event_of(e);
      if (event == JournalEvent::kJobStarted || event == JournalEvent::kJobResumed) {
        last_run = e;
        last_run_resumed = event == JournalEvent::kJobResumed;
      }
      if (!e.contains("frame") || !info.count(e.at("frame").get<int>())) continue;
      FrameInfo& fi = info[e.at("frame").get<int>()];
      if (event == JournalEvent::kFrameStarted) {
        ++fi.attempts;
        last_start[fi.frame] = i + 1;
      } else if (event == JournalEvent::kAttemptInterrupted) {
        fi.attempts = std::max(0, fi.attempts - 1);  // its frame_started counted it
        ++fi.interrupted;
      } else if (event == JournalEvent::kAttemptFailed) {
        fi.failures.push_back(e.value("reason", std::string("(no reason recorded)")));
      } else if (event == JournalEvent::kFrameDone || event == JournalEvent::kFrameFailed) {
        last_outcome[fi.frame] = i + 1;
        outcome_failed[fi.frame] = event == JournalEvent::kFrameFailed;
      }
    }
  }

  // How the job stands: the caller's word, or running while a farm holds its lock.
  void find_state() {
    state = options.run_state;
    const int holder = farm::lock_holder(job.lock_path());
    if (state.empty() && holder) state = "running";
    running = state == "running";
  }

  // Records (and, when asked, the full re-hash against records and golden) decide what is done.
  void judge_frames() {
    std::vector<farm::FrameCheck> checks;
    verify = options.verify || !options.golden.empty();
    std::map<std::string, std::string> golden;
    if (!options.golden.empty()) {
      if (!farm::file_exists(options.golden))
        throw bad_input("golden file " + options.golden + " does not exist",
                        "write one with 'bulbfarm hashes DIR --out FILE' from a job you trust");
      golden = farm::parse_golden(farm::read_file(options.golden), options.golden);
    }
    if (verify) checks = farm::check_frames(job, frame_numbers);
    for (size_t i = 0; i < frame_numbers.size(); ++i) {
      FrameInfo& fi = info[frame_numbers[i]];
      if (verify) {
        fi.record = checks[i].record;
        fi.done = checks[i].done;
        if (!fi.done && fi.record) fi.verify_problem = checks[i].reason;
        if (!golden.empty()) {
          const auto it = golden.find(job.exr_name(fi.frame));
          if (it == golden.end()) {
            fi.verify_problem +=
                (fi.verify_problem.empty() ? "" : "; ") + std::string("not in the golden file");
            ++golden_mismatches;
          } else if (!checks[i].exr_hash.empty() &&
                     !std::equal(it->second.begin(), it->second.end(), checks[i].exr_hash.begin(),
                                 checks[i].exr_hash.end(), [](char a, char b) {
                                   return std::toupper(static_cast<unsigned char>(a)) ==
                                          std::toupper(static_cast<unsigned char>(b));
                                 })) {
            fi.verify_problem += (fi.verify_problem.empty() ? "" : "; ") +
                                 std::string("pixel hash differs from the golden ") + it->second;
            ++golden_mismatches;
          }
        }
        if (!fi.verify_problem.empty() || !fi.done) ++verify_failures;
      } else {
        fi.record = farm::load_record(job.record_path(fi.frame));
        // A record that names no PNG (a job that writes none) needs none.
        fi.done = fi.record && farm::file_exists(job.exr_path(fi.frame)) &&
                  (fi.record->png.empty() || farm::file_exists(job.png_path(fi.frame)));
      }
      const bool failed_last = outcome_failed[fi.frame];
      const bool timed_out = std::any_of(fi.failures.begin(), fi.failures.end(), is_timeout);
      if (fi.done) {
        fi.attempts = std::max(fi.attempts, fi.record->attempts);
        fi.mark = timed_out ? FrameMark::kTimedOut : fi.attempts > 1 ? FrameMark::kRetried : FrameMark::kDone;
      } else if (running && last_start[fi.frame] > last_outcome[fi.frame]) {
        fi.mark = FrameMark::kRendering;
      } else if (failed_last) {
        fi.mark = FrameMark::kFailed;
      }
      if (fi.done) ++summary.done;
      if (fi.mark == FrameMark::kFailed) ++summary.failed;
    }
    summary.frames = static_cast<int>(frame_numbers.size());
    if (state.empty())
      state = summary.done == summary.frames ? "finished" : summary.failed ? "failed" : "incomplete";
  }

  // Thumbnails: one per frame version, named by the PNG's hash; others of the same frame are stale.
  void update_thumbnails() {
    std::map<std::string, std::vector<std::string>> thumbs_of;  // frame stem -> thumbnail file names
    {
      std::error_code ec;
      for (fs::directory_iterator it(thumbs_dir, ec), end; !ec && it != end; it.increment(ec)) {
        const std::string name = it->path().filename().string();
        if (is_temp_name(name) || name.size() < 4) continue;
        const size_t dot = name.rfind('.', name.size() - 5);
        if (dot != std::string::npos) thumbs_of[name.substr(0, dot)].push_back(name);
      }
    }
    for (auto& [frame, fi] : info) {
      if (!fi.done || fi.record->png_sha1.size() < 12) continue;
      const std::string stem = job.frame_stem(frame);
      const std::string name = stem + "." + fi.record->png_sha1.substr(0, 12) + ".jpg";
      const std::string path = thumbs_dir + "/" + name;
      if (!farm::file_exists(path)) {
        const std::string problem = make_thumbnail(job.png_path(frame), path, options.thumbnail_width);
        if (!problem.empty()) {
          fi.thumb_problem = problem;
          summary.problems.push_back("frame " + std::to_string(frame) + ": no thumbnail: " + problem);
          continue;
        }
        ++summary.thumbnails_made;
      }
      fi.thumb = path;
      for (const std::string& old : thumbs_of[stem])
        if (old != name) {
          std::error_code rm;
          fs::remove(thumbs_dir + "/" + old, rm);
        }
    }
  }

  // compare's results, when there are some.
  void read_compare() {
    compare_path = options.compare_json;
    if (compare_path.empty() && farm::file_exists(job.dir() + "/compare.json"))
      compare_path = job.dir() + "/compare.json";
    if (!compare_path.empty()) {
      try {
        compare = Json::parse(farm::read_file(compare_path));
        for (const Json& f : compare->at("frames")) {
          const int frame = f.at("frame").get<int>();
          if (info.count(frame)) info[frame].compare_verdict = f.at("verdict").get<std::string>();
        }
      } catch (const std::exception& e) {
        summary.problems.push_back(compare_path +
                                   " is not the JSON of 'bulbfarm compare --json': " + e.what());
        compare.reset();
      }
    }
    for (const std::string& p : journal_problems) summary.problems.push_back("journal: " + p);
  }

  // Render time, memory and provenance over the done frames.
  void add_totals() {
    for (const auto& [frame, fi] : info) {
      if (!fi.done) continue;
      render_total += fi.record->render_seconds;
      render_max = std::max(render_max, fi.record->render_seconds);
      rss_max = std::max(rss_max, fi.record->peak_rss_kb / 1024.0);
      ++builds[fi.record->build];
      ++simd[fi.record->simd_target];
      ++precisions[fi.record->precision];
      ++hosts[fi.record->host];
    }
  }

  // The head and the header: the job, its state, its progress.
  void page_header() {
    const std::string title = job.name() + " - bulbfarm job";
    p.add("<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n");
    p.add("<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n");
    // While a farm renders the job the page reloads itself to follow it; the last page a run writes has no
    // reload, so a finished job's page stays still.
    if (running) p.add("<meta http-equiv=\"refresh\" content=\"" + std::to_string(kReloadSeconds) + "\">\n");
    p.add("<title>" + escape(title) + "</title>\n<style>" + std::string(kStyle) +
          "</style></head>\n<body>\n");
    p.add("<header><h1>" + escape(job.name()) + "</h1>\n");
    p.add("<div class=\"sub\">timeline <span id=\"timeline-path\">" + escape(job.source()) +
          "</span> &middot; job " + escape(job.dir()) + "</div>\n");
    const std::map<std::string, std::string> state_text = {{"running", "Rendering"},
                                                           {"finished", "Finished"},
                                                           {"failed", "Finished with failed frames"},
                                                           {"interrupted", "Interrupted"},
                                                           {"stopped", "Stopped"},
                                                           {"incomplete", "Not running, not finished"}};
    const auto st = state_text.find(state);
    p.add("<p><span class=\"state " + escape(state) + "\" id=\"state\">" +
          escape(st == state_text.end() ? state : st->second) + "</span>" + std::to_string(summary.done) +
          " of " + std::to_string(summary.frames) + " frames done");
    if (summary.failed) p.add(", <span class=\"bad\">" + std::to_string(summary.failed) + " failed</span>");
    if (render_total > 0)
      p.add(" &middot; " +
            escape(render_total < 60 ? number(render_total) + " s" : farm::format_duration(render_total)) +
            " of render time, slowest frame " + escape(number(render_max)) + " s, peak RSS " +
            escape(number(rss_max)) + " MiB");
    if (running)
      p.add(" &middot; <span id=\"live\">this page reloads every " + std::to_string(kReloadSeconds) +
            " s while the farm runs</span>");
    else if (state == "interrupted" || state == "stopped" || state == "incomplete" || state == "failed")
      p.add(" &middot; <code>bulbfarm resume " + escape(shell_word(job.dir())) + "</code> renders the rest");
    p.add("</p>\n<div class=\"bar\"><span style=\"width:" +
          number(summary.frames ? 100.0 * summary.done / summary.frames : 0, 4) +
          "%\"></span></div></header>\n<main>\n");
  }

  // The contact sheet: every frame's thumbnail, or why it has none.
  void page_sheet() {
    const std::string aspect = std::to_string(job.width()) + "/" + std::to_string(job.height());
    p.add("<h2>Frames</h2>\n<div class=\"sheet\" id=\"sheet\" style=\"--aspect:" + aspect + "\">\n");
    const int thumb_w = std::min(options.thumbnail_width, job.width());
    const int thumb_h =
        std::max(1, static_cast<int>(static_cast<long long>(job.height()) * thumb_w / job.width()));
    for (const auto& [frame, fi] : info) {
      p.add("<figure class=\"frame " + std::string(mark_class(fi.mark)) + "\" id=\"frame-" +
            std::to_string(frame) + "\" data-frame=\"" + std::to_string(frame) + "\">");
      const std::string label = "frame " + std::to_string(frame);
      if (!fi.thumb.empty()) {
        p.add("<a href=\"" + link(page_dir, job.png_path(frame)) + "\" title=\"" +
              escape(job.png_name(frame)) + " (full frame)\"><img src=\"" + link(page_dir, fi.thumb) +
              "\" width=\"" + std::to_string(thumb_w) + "\" height=\"" + std::to_string(thumb_h) +
              "\" alt=\"" + escape(label) + "\"></a>");
      } else if (fi.done && fi.record->png.empty()) {
        p.add("<a href=\"" + link(page_dir, job.exr_path(frame)) +
              "\"><div class=\"nothumb\">no PNG for this frame (its EXR)</div></a>");
      } else if (fi.done) {
        p.add("<a href=\"" + link(page_dir, job.png_path(frame)) +
              "\"><div class=\"nothumb\">no thumbnail: " + escape(fi.thumb_problem) + "</div></a>");
      } else if (fi.mark == FrameMark::kFailed) {
        p.add("<a href=\"#failed-" + std::to_string(frame) + "\"><div class=\"nothumb\">failed after " +
              std::to_string(fi.attempts) + " attempt(s)</div></a>");
      } else {
        p.add(std::string("<div class=\"nothumb\">") + mark_label(fi.mark) + "</div>");
      }
      p.add("<figcaption><b>" + frame_number_text(frame) + "</b><span>");
      if (fi.done) p.add(escape(number(fi.record->render_seconds)) + " s");
      if (fi.attempts > 1) p.add(" &middot; " + std::to_string(fi.attempts) + " tries");
      if (fi.interrupted > 0) p.add(" &middot; interrupted " + std::to_string(fi.interrupted) + "x");
      if (!fi.compare_verdict.empty() && fi.compare_verdict != "pass")
        p.add(" &middot; <span class=\"cmp-" + escape(fi.compare_verdict) + "\">compare " +
              escape(fi.compare_verdict) + "</span>");
      if (!fi.verify_problem.empty()) p.add(" &middot; <span class=\"bad\">does not verify</span>");
      p.add("</span></figcaption></figure>\n");
    }
    p.add("</div>\n");
  }

  // Where the time went: per-frame plots.
  void page_plots() {
    std::vector<PlotPoint> render_pts, de_pts, rss_pts, attempt_pts;
    const double pixel_samples = double(job.width()) * job.height() * samples;
    for (const auto& [frame, fi] : info) {
      PlotPoint pt{frame, fi.done, 0, fi.mark};
      PlotPoint r = pt, d = pt, m = pt, a = pt;
      if (fi.done) {
        r.value = fi.record->render_seconds;
        d.value = fi.record->de_evaluations / pixel_samples;
        m.value = fi.record->peak_rss_kb / 1024.0;
      }
      a.has_value = fi.attempts > 0;
      a.value = fi.attempts;
      render_pts.push_back(r);
      de_pts.push_back(d);
      rss_pts.push_back(m);
      attempt_pts.push_back(a);
    }
    p.add("<h2>Where the time went</h2>\n<div class=\"plots\">\n");
    const auto plot = [&](const std::string& id, const std::string& heading, const std::string& unit,
                          const std::vector<PlotPoint>& pts, bool integers) {
      p.add("<div class=\"plotbox\"><h3>" + escape(heading) + " <span class=\"sub\">(" + escape(unit) +
            ")</span></h3>" + svg_plot(id, heading, unit, pts, integers) + "</div>\n");
    };
    plot("plot-render", "Render time per frame", "s", render_pts, false);
    plot("plot-de", "DE evaluations per pixel sample", "evaluations", de_pts, false);
    plot("plot-rss", "Peak RSS of the worker", "MiB", rss_pts, false);
    plot("plot-attempts", "Attempts per frame", "attempts", attempt_pts, true);
    p.add(
        "</div>\n<p class=\"legend\"><i style=\"background:var(--done)\"></i>done<i "
        "style=\"background:var(--retried)\">"
        "</i>retried<i style=\"background:var(--timed)\"></i>an attempt timed out<i "
        "style=\"background:var(--failed)\">"
        "</i>failed (&times; on the axis: no value)<i style=\"background:var(--pending)\"></i>not rendered "
        "yet</p>\n");
  }

  // The video, when it has been made.
  void page_video() {
    for (const char* ext : {".mp4", ".mov"}) {
      const std::string video = job.video_dir() + "/" + job.name() + ext;
      if (!farm::file_exists(video)) continue;
      // The first frame's thumbnail as the poster: a browser that cannot decode the video still shows the
      // shot.
      std::string poster;
      for (const auto& [frame, fi] : info)
        if (!fi.thumb.empty()) {
          poster = " poster=\"" + link(page_dir, fi.thumb) + "\"";
          break;
        }
      p.add("<h2>Video</h2>\n<video id=\"video\" controls preload=\"metadata\" width=\"" +
            std::to_string(std::min(960, job.width())) + "\"" + poster + " src=\"" + link(page_dir, video) +
            "\"></video>\n<p><a href=\"" + link(page_dir, video) + "\">" + escape(job.name() + ext) +
            "</a></p>\n");
      break;
    }
  }

  // Failed frames with the end of their last log.
  void page_failures() {
    std::vector<const FrameInfo*> failed;
    for (const auto& [frame, fi] : info)
      if (fi.mark == FrameMark::kFailed) failed.push_back(&fi);
    if (!failed.empty()) {
      p.add("<h2 id=\"failures\">Failed frames</h2>\n");
      for (const FrameInfo* fi : failed) {
        p.add("<div class=\"failure\" id=\"failed-" + std::to_string(fi->frame) + "\"><b>frame " +
              std::to_string(fi->frame) + "</b> failed after " + std::to_string(fi->attempts) +
              " attempt(s)");
        if (!fi->failures.empty()) p.add(": " + escape(fi->failures.back()));
        const std::vector<std::string> logs = job.attempt_logs(fi->frame);
        if (!logs.empty()) {
          p.add("<div class=\"sub\">last log <a href=\"" + link(page_dir, logs.back()) + "\">" +
                escape(logs.back()) + "</a>, its last lines:</div><pre class=\"log\">");
          try {
            for (const std::string& line : tail_lines(logs.back(), kLogLines)) p.add(escape(line) + "\n");
          } catch (const std::exception& e) {
            p.add(escape(e.what()));
          }
          p.add("</pre>");
        }
        p.add("</div>\n");
      }
    }
  }

  // Checks: verify, golden, compare.
  void page_checks() {
    p.add("<h2>Checks</h2>\n<table id=\"checks\">\n");
    if (verify) {
      p.add("<tr><th>verify</th><td class=\"" + std::string(verify_failures ? "bad" : "ok") + "\">");
      if (!verify_failures)
        p.add("all " + std::to_string(summary.frames) + " frames re-hashed: each EXR matches its record");
      else
        p.add(std::to_string(verify_failures) + " of " + std::to_string(summary.frames) +
              " frames do not verify");
      p.add("</td></tr>\n");
      for (const auto& [frame, fi] : info)
        if (!fi.verify_problem.empty())
          p.add("<tr><th>frame " + std::to_string(frame) + "</th><td class=\"bad\">" +
                escape(fi.verify_problem) + "</td></tr>\n");
      if (!options.golden.empty())
        p.add("<tr><th>golden</th><td class=\"" + std::string(golden_mismatches ? "bad" : "ok") + "\">" +
              escape(options.golden) + ": " +
              (golden_mismatches ? std::to_string(golden_mismatches) + " frame(s) differ or are missing"
                                 : "every frame's pixel hash matches") +
              "</td></tr>\n");
    } else {
      p.add("<tr><th>verify</th><td>each frame was hashed as it was published; <code>bulbfarm report " +
            escape(shell_word(job.dir())) +
            " --verify</code> (or <code>--golden FILE</code>) re-hashes every EXR</td></tr>\n");
    }
    if (compare) {
      const Json& s = (*compare)["summary"];
      const int fails = s.value("fail", 0), warns = s.value("warn", 0);
      p.add("<tr><th>compare</th><td class=\"" +
            std::string(fails   ? "bad"
                        : warns ? "warn"
                                : "ok") +
            "\" id=\"compare\">against " + escape((*compare)["b"].value("path", std::string("?"))) + " (" +
            escape((*compare)["b"].value("kind", std::string("?"))) +
            "): " + std::to_string(s.value("frames", 0)) + " frames, " + std::to_string(s.value("pass", 0)) +
            " pass (" + std::to_string(s.value("identical", 0)) + " identical), " + std::to_string(warns) +
            " warn, " + std::to_string(fails) + " fail &middot; from " + escape(compare_path) +
            "</td></tr>\n");
      for (const Json& f : (*compare)["frames"]) {
        const std::string verdict = f.value("verdict", std::string());
        if (verdict == "pass" && f.value("tier", std::string()) == "hash") continue;
        p.add("<tr><th>" + escape(f.value("name", std::string())) + "</th><td class=\"" +
              std::string(verdict == "fail"   ? "bad"
                          : verdict == "warn" ? "warn"
                                              : "ok") +
              "\">" + escape(verdict) + ": " + escape(f.value("message", std::string())));
        const std::string diff = f.value("diff_image", std::string());
        if (!diff.empty() && farm::file_exists(diff))
          p.add(" &middot; <a href=\"" + link(page_dir, diff) + "\">diff image</a>");
        p.add("</td></tr>\n");
      }
    } else {
      p.add("<tr><th>compare</th><td>none: <code>bulbfarm compare " + escape(shell_word(job.dir())) +
            " GOLDEN --json --diff-dir DIR &gt; " + escape(shell_word(job.dir() + "/compare.json")) +
            "</code> puts one here</td></tr>\n");
    }
    p.add("</table>\n");
  }

  // The job's settings and provenance.
  void page_settings() {
    const auto row = [&](const std::string& k, const std::string& v_escaped) {
      p.add("<tr><th>" + escape(k) + "</th><td>" + v_escaped + "</td></tr>\n");
    };
    const auto counted = [](const std::map<std::string, int>& m) {
      std::string s;
      for (const auto& [k, n] : m)
        s += (s.empty() ? "" : "<br>") + escape(k) +
             (m.size() > 1 ? " (" + std::to_string(n) + " frames)" : "");
      return s.empty() ? std::string("-") : s;
    };
    p.add("<h2>Job</h2>\n<table id=\"settings\">\n");
    row("timeline", escape(job.source()));
    row("timeline hash", "<code>" + escape(job_json.value("timeline_hash", std::string())) + "</code>");
    row("frames", escape(job.settings().frames.to_string()) + " (" + std::to_string(summary.frames) + "), " +
                      std::to_string(job.width()) + "x" + std::to_string(job.height()) + ", " +
                      std::to_string(samples) + " sample(s) per pixel, " + escape(number(job.fps(), 4)) +
                      " fps");
    row("files", escape(job.frames_dir() + "/" + job.name()) + ".####.{exr,png}");
    row("display / view",
        escape((job.settings().display.empty() ? "config default" : job.settings().display) + " / " +
               (job.settings().view.empty() ? "config default" : job.settings().view)));
    row("backend", fs::exists(job.dir() + "/slurm")
                       ? "Slurm (task journals in " + escape(job.dir() + "/slurm") + ")"
                       : "local worker processes");
    if (!last_run.empty())
      row(last_run_resumed ? "last run (resumed)" : "last run",
          escape(last_run.value("time", std::string())) + ": " +
              std::to_string(last_run.value("workers", 0)) + " worker(s) x " +
              std::to_string(last_run.value("threads_per_worker", 0)) + " thread(s), " +
              std::to_string(last_run.value("retries", 0)) + " retries");
    row("build fingerprint", counted(builds));
    row("SIMD target", counted(simd));
    row("precision", counted(precisions));
    row("hosts", counted(hosts));
    row("created", escape(job_json.value("created", std::string())) + " by bulbfarm " +
                       escape(job_json.value("bulbfarm_version", std::string())));
    p.add("</table>\n");
  }

  // What went wrong while the page was made (unreadable journal lines, thumbnails, compare's JSON).
  void page_notes() {
    if (!summary.problems.empty()) {
      p.add("<h2>Notes</h2>\n<ul id=\"problems\">\n");
      for (const std::string& problem : summary.problems) p.add("<li>" + escape(problem) + "</li>\n");
      p.add("</ul>\n");
    }
    p.add("</main>\n<footer>written by bulbfarm " + escape(version()) + " at " +
          escape(farm::utc_timestamp()) + "</footer>\n</body></html>\n");
  }
};

}  // namespace

ReportSummary write_report(const ReportOptions& options) { return ReportWriter(options).write(); }

}  // namespace bulbfarm::report
