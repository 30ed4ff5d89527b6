// The sides of a comparison, the per-frame tiers, the verdicts and the golden update.
#include "compare/compare.h"

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <set>
#include <thread>

#include "base/error.h"
#include "base/format.h"
#include "farm/files.h"
#include "farm/frame_range.h"
#include "farm/inspect.h"
#include "farm/job.h"
#include "farm/record.h"
#include "renderer/image/image_io.h"

namespace bulbfarm::compare {

namespace fs = std::filesystem;

namespace {

constexpr const char* kSideHint =
    "give a job directory, a golden hash file (from 'bulbfarm hashes') or a directory of golden EXR or PNG "
    "frames (NAME.####.exr)";

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// The frame number of a sequence file "NAME.0012.exr" (or "NAME_12.png", "0012.exr"): the digits right
// before the extension. -1 if there are none.
int frame_number(const std::string& file_name) {
  const std::string stem = fs::path(file_name).stem().string();
  size_t begin = stem.size();
  while (begin > 0 && std::isdigit(static_cast<unsigned char>(stem[begin - 1]))) --begin;
  if (begin == stem.size() || stem.size() - begin > 9) return -1;
  return std::stoi(stem.substr(begin));
}

bool same_hex(const std::string& a, const std::string& b) { return !a.empty() && lower(a) == lower(b); }

Side open_images(const std::string& path) {
  std::map<std::string, std::map<int, std::string>> by_ext;  // ".exr" -> frame -> file name
  for (const auto& entry : fs::directory_iterator(path)) {
    const std::string name = entry.path().filename().string();
    if (name.empty() || name[0] == '.' || !entry.is_regular_file()) continue;  // temporaries start with '.'
    const std::string ext = lower(entry.path().extension().string());
    if (ext != ".exr" && ext != ".png") continue;
    const int frame = frame_number(name);
    if (frame < 0) continue;
    auto [it, fresh] = by_ext[ext].emplace(frame, name);
    if (!fresh)
      throw bad_input(
          path + ": two files for frame " + std::to_string(frame) + ": " + it->second + " and " + name,
          "keep one image sequence per golden directory");
  }
  Side side;
  side.kind = Side::Kind::kImages;
  side.path = path;
  // EXR wins when both are there: it holds the scene-linear pixels the hashes are defined on.
  side.image_ext = by_ext.count(".exr") ? ".exr" : ".png";
  if (!by_ext.count(side.image_ext))
    throw bad_input(path + ": no frames (no NAME.####.exr or NAME.####.png files in the directory)",
                    kSideHint);
  for (const auto& [frame, name] : by_ext[side.image_ext]) {
    FrameFiles& f = side.frames[frame];
    f.name = name;
    (side.image_ext == ".exr" ? f.exr : f.png) = path + "/" + name;
  }
  return side;
}

// Which file of a frame the comparison reads: PNGs only against a PNG sequence, EXRs otherwise.
std::string compared_ext(const Side& a, const Side& b) {
  if (b.kind == Side::Kind::kImages) return b.image_ext;
  if (a.kind == Side::Kind::kImages) return a.image_ext;
  return ".exr";
}

std::string file_of(const FrameFiles& f, const std::string& ext) { return ext == ".png" ? f.png : f.exr; }

std::string describe_side(const Side& s) { return std::string(kind_name(s.kind)) + " " + s.path; }

// The exact tier's hash of one side's frame; empty when the side has no bulbfarm pixel hash for it (a PNG,
// an EXR without R, G, B and A).
std::string side_hash(const Side& side, const FrameFiles& f, const std::string& ext) {
  if (side.kind == Side::Kind::kHashFile) return f.golden_hash;
  if (ext != ".exr") return {};
  try {
    return exr_pixel_hash(f.exr);
  } catch (const Error& e) {
    if (e.code() == ExitCode::kBadInput) return {};  // no R, G, B, A: compare pixels instead
    throw;
  }
}

std::string percent(uint64_t n, uint64_t of) { return significant(of ? 100.0 * n / of : 0) + "%"; }

std::string describe_stats(const ImageStats& s, const Options& o) {
  std::string channels;
  for (const auto& c : o.channels) channels += (channels.empty() ? "" : ",") + c;
  return channels + ": max error " + significant(s.max_error) + " at (" + std::to_string(s.max_x) + ", " +
         std::to_string(s.max_y) + ") " + s.max_channel + ", mean " + significant(s.mean_error) + ", " +
         percent(s.over_fail, s.pixels) + " of pixels over --fail " + significant(o.thresholds.fail) + " (" +
         std::to_string(s.over_fail) + " of " + std::to_string(s.pixels) + "), " +
         percent(s.over_warn, s.pixels) + " over --warn " + significant(o.thresholds.warn) + ", PSNR " +
         significant(s.psnr) + " dB";
}

FrameResult compare_frame(int frame, const Side& a, const Side& b, const Options& o) {
  FrameResult r;
  r.frame = frame;
  const auto ia = a.frames.find(frame), ib = b.frames.find(frame);
  r.name = ia != a.frames.end() ? ia->second.name : ib->second.name;
  r.verdict = Verdict::kFail;
  r.tier = "missing";
  const std::string ext = compared_ext(a, b);
  bool& no_png = r.no_png;
  auto missing = [&](const Side& s, const std::map<int, FrameFiles>::const_iterator& it) {
    if (it == s.frames.end()) return "frame " + std::to_string(frame) + " is missing in " + describe_side(s);
    if (s.kind == Side::Kind::kJob && file_of(it->second, ext).empty()) {
      no_png = true;
      return "frame " + std::to_string(frame) + ": " + describe_side(s) +
             " writes no PNGs (output.png is false); compare it against EXRs";
    }
    if (s.kind != Side::Kind::kHashFile && !farm::file_exists(file_of(it->second, ext)))
      return "frame " + std::to_string(frame) + " is missing in " + describe_side(s) + ": no " +
             file_of(it->second, ext);
    return std::string();
  };
  r.message = missing(a, ia);
  r.missing_in_a = !r.message.empty() && !no_png;
  if (r.message.empty()) r.message = missing(b, ib);
  if (!r.message.empty()) return r;

  try {
    // What the pixels alone do not show: a job's PNG deleted or altered (verify would say so, and compare
    // passed it), an EXR that is another frame's (copied or renamed over this one).
    for (const auto& [side, it] : {std::pair{&a, ia}, std::pair{&b, ib}}) {
      const FrameFiles& f = it->second;
      if (side->kind == Side::Kind::kJob && !f.png_sha1.empty()) {
        const bool present = farm::file_exists(f.png);
        if (!present || farm::file_sha1(f.png) != f.png_sha1) {
          r.tier = present ? "png" : "missing";
          r.missing_in_a = side == &a && !present;
          r.message = "frame " + std::to_string(frame) + " in " + describe_side(*side) + ": its PNG " +
                      f.png +
                      (present ? " is not the one its record names (altered or damaged)" : " is missing") +
                      "; 'bulbfarm resume " + side->path + "' renders the frame again";
          return r;
        }
      }
      if (side->kind != Side::Kind::kHashFile && ext == ".exr") {
        const int holds = exr_frame_attribute(f.exr);
        if (holds >= 0 && holds != frame) {
          r.tier = "frame";
          r.message = f.exr + " in " + describe_side(*side) + " holds frame " + std::to_string(holds) +
                      "'s pixels (its bulbfarm:frame attribute), not frame " + std::to_string(frame) + "'s";
          return r;
        }
      }
    }

    r.a_hash = side_hash(a, ia->second, ext);
    r.b_hash = side_hash(b, ib->second, ext);
    if (same_hex(r.a_hash, r.b_hash)) {
      r.verdict = Verdict::kPass;
      r.tier = "hash";
      r.message.clear();
      return r;
    }
    if (a.kind == Side::Kind::kHashFile || b.kind == Side::Kind::kHashFile) {
      r.tier = "hash-only";
      r.message = "pixel hash " + r.a_hash + " differs from " + r.b_hash +
                  " (a hash file holds no pixels: compare against golden images or a job for the numbers)";
      return r;
    }
    std::string diff;
    if (!o.diff_dir.empty()) {
      r.diff_image = o.diff_dir + "/" + fs::path(r.name).stem().string() + ".diff.png";
      diff = r.diff_image;
    }
    const std::string pa = file_of(ia->second, ext), pb = file_of(ib->second, ext);
    const ImageComparison c = compare_images(pa, pb, o.channels, o.thresholds, diff, r.name);
    if (c.size_mismatch) {
      r.tier = "size";
      r.diff_image.clear();
      r.message = "sizes differ: " + c.a_size + " in " + describe_side(a) + ", " + c.b_size + " in " +
                  describe_side(b);
      return r;
    }
    r.tier = "image";
    r.stats = c.stats;
    r.verdict = c.stats.verdict;
    if (r.verdict == Verdict::kPass) r.diff_image.clear();
    r.message = describe_stats(c.stats, o);
  } catch (const std::exception& e) {
    r.verdict = Verdict::kFail;
    r.tier = "error";
    r.diff_image.clear();
    r.message = e.what();
  }
  return r;
}

// An unknown --channels name is bad input (exit 2), not a failure of every frame: checked once, on the
// first frame file of each side that has pixels.
void check_channels(const Side& side, const std::string& ext, const std::vector<std::string>& channels) {
  if (side.kind == Side::Kind::kHashFile) return;
  for (const auto& [frame, f] : side.frames) {
    const std::string path = file_of(f, ext);
    if (!farm::file_exists(path)) continue;
    std::vector<std::string> have;
    try {
      have = image_channels(path);
    } catch (const Error&) {
      continue;  // unreadable: that frame's own failure, in the table (a junk first frame ended the run)
    }
    for (const auto& c : channels)
      if (std::find(have.begin(), have.end(), c) == have.end()) {
        std::string list;
        for (const auto& h : have) list += (list.empty() ? "" : ", ") + h;
        throw bad_input("unknown channel '" + c + "' in --channels: " + path + " has " + list,
                        "name channels as the files do, e.g. --channels R,G,B,A or --channels Z");
      }
    return;
  }
}

std::string previous_name(const std::string& path) {
  std::string stamp = farm::utc_timestamp();  // 2024-05-01T12:34:56.789Z -> 20240501T123456Z
  stamp.erase(std::remove_if(stamp.begin(), stamp.end(), [](char c) { return c == '-' || c == ':'; }),
              stamp.end());
  stamp = stamp.substr(0, stamp.find('.')) + "Z";
  std::string name = path + ".previous-" + stamp;
  for (int n = 2; fs::exists(name); ++n) name = path + ".previous-" + stamp + "-" + std::to_string(n);
  return name;
}

void rename_or_throw(const std::string& from, const std::string& to) {
  std::error_code ec;
  fs::rename(from, to, ec);
  if (ec) throw failure("cannot rename " + from + " to " + to + ": " + ec.message());
}

}  // namespace

const char* verdict_name(Verdict v) {
  switch (v) {
    case Verdict::kPass:
      return "pass";
    case Verdict::kWarn:
      return "warn";
    case Verdict::kFail:
      return "fail";
  }
  return "?";
}

const char* kind_name(Side::Kind k) {
  switch (k) {
    case Side::Kind::kJob:
      return "job";
    case Side::Kind::kHashFile:
      return "golden hash file";
    case Side::Kind::kImages:
      return "golden image directory";
  }
  return "?";
}

void check_thresholds(const Thresholds& t) {
  const std::pair<const char*, double> values[] = {{"--fail", t.fail},
                                                   {"--fail-percent", t.fail_percent},
                                                   {"--warn", t.warn},
                                                   {"--warn-percent", t.warn_percent},
                                                   {"--hard-fail", t.hard_fail}};
  for (const auto& [option, v] : values) {
    if (std::isnan(v) || v < 0)
      throw bad_input(std::string(option) + " must be 0 or more, got " + significant(v),
                      "thresholds are absolute channel differences, percentages are of the frame's pixels");
  }
  for (const auto& [option, v] : {values[1], values[3]})
    if (v > 100) throw bad_input(std::string(option) + " is a percentage (0 to 100), got " + significant(v));
}

std::vector<std::string> parse_channels(const std::string& list) {
  std::vector<std::string> names;
  size_t begin = 0;
  while (true) {
    const size_t end = list.find(',', begin);
    const std::string name = list.substr(begin, end == std::string::npos ? end : end - begin);
    if (name.empty())
      throw bad_input("--channels '" + list + "' has an empty channel name", "e.g. --channels R,G,B,A");
    if (std::find(names.begin(), names.end(), name) != names.end())
      throw bad_input("--channels '" + list + "' names channel '" + name + "' twice");
    names.push_back(name);
    if (end == std::string::npos) return names;
    begin = end + 1;
  }
}

Side open_side(const std::string& given) {
  // "golden/" and "golden" are one directory; the update renames it, which needs the name without '/'.
  std::string path = given;
  while (path.size() > 1 && path.back() == '/') path.pop_back();
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (ec || !fs::exists(st)) throw bad_input(given + " does not exist", kSideHint);
  if (fs::is_directory(st)) {
    if (!fs::exists(path + "/job.json")) return open_images(path);
    const farm::Job job = farm::Job::open(path);
    Side side;
    side.kind = Side::Kind::kJob;
    side.path = path;
    for (int frame : job.frames()) {
      FrameFiles& f = side.frames[frame];
      f = {job.exr_name(frame), job.exr_path(frame), job.output().png ? job.png_path(frame) : "", {}, {}};
      if (const auto record = farm::load_record(job.record_path(frame)); record && record->png_written)
        f.png_sha1 = record->png_sha1;
    }
    if (side.frames.empty()) throw bad_input(path + ": the job has no frames", kSideHint);
    return side;
  }
  Side side;
  side.kind = Side::Kind::kHashFile;
  side.path = path;
  for (const auto& [name, hash] : farm::parse_golden(farm::read_file(path), path)) {
    const int frame = frame_number(name);
    if (frame < 0)
      throw bad_input(path + ": golden entry '" + name + "' has no frame number",
                      "entries are 'NAME.####.exr SHA1' (as 'bulbfarm hashes' writes them)");
    side.frames[frame] = {name, {}, {}, hash, {}};
  }
  if (side.frames.empty())
    throw bad_input(path + ": no frames (the golden hash file has no entries)", kSideHint);
  return side;
}

std::vector<FrameResult> compare_sides(const Side& a, const Side& b, const Options& options) {
  const std::string ext = compared_ext(a, b);
  check_channels(a, ext, options.channels);
  check_channels(b, ext, options.channels);
  if (!options.diff_dir.empty()) farm::ensure_directory(options.diff_dir);

  std::set<int> all;
  for (const auto& [frame, f] : a.frames) all.insert(frame);
  for (const auto& [frame, f] : b.frames) all.insert(frame);
  const std::vector<int> frames(all.begin(), all.end());
  std::vector<FrameResult> results(frames.size());

  // Frames are independent and each is one decode, one hash and maybe one comparison: one thread per
  // frame at a time, every core busy.
  const int wanted =
      options.threads > 0 ? options.threads : static_cast<int>(std::thread::hardware_concurrency());
  const int threads = std::max(1, std::min(wanted, static_cast<int>(frames.size())));
  std::atomic<size_t> next{0};
  auto work = [&] {
    for (size_t i = next++; i < frames.size(); i = next++)
      results[i] = compare_frame(frames[i], a, b, options);
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(work);
  work();
  for (auto& t : pool) t.join();
  return results;
}

void check_verdicts(const std::vector<FrameResult>& results, const Side& a, const Side& b) {
  std::vector<int> failed, missing_in_a;
  bool no_png = false;
  for (const auto& r : results) {
    if (r.verdict == Verdict::kFail) failed.push_back(r.frame);
    if (r.missing_in_a) missing_in_a.push_back(r.frame);
    no_png |= r.no_png;
  }
  if (failed.empty()) return;
  // --update would refuse a golden with holes: frames A lacks are rendered, not accepted.
  const std::string hint =
      !missing_in_a.empty()
          ? "frame(s) " + farm::describe_frames(missing_in_a) + " are missing in " + describe_side(a) +
                (a.kind == Side::Kind::kJob ? ": render them with 'bulbfarm resume " + a.path + "'" : "")
      : no_png ? "a job without PNGs (output.png false) compares against EXRs: a golden of NAME.####.exr "
                 "files, a hash file or a job"
               : "if the change is intended, accept it with 'bulbfarm compare A GOLDEN --update'";
  throw Error(ExitCode::kFramesFailed,
              std::to_string(failed.size()) + " of " + std::to_string(results.size()) +
                  " frames fail against " + describe_side(b) + ": frame(s) " + farm::describe_frames(failed),
              hint);
}

std::string update_golden(const Side& a, const Side& golden, const std::vector<FrameResult>& results) {
  if (golden.kind == Side::Kind::kJob)
    throw bad_input("--update replaces a golden hash file or image directory; " + golden.path +
                    " is a job directory");
  // A golden set with holes would pass frames it no longer checks: every frame of A must be there.
  std::map<int, std::string> a_hash;
  for (const auto& r : results) a_hash[r.frame] = r.a_hash;
  const std::string ext = golden.kind == Side::Kind::kImages ? golden.image_ext : ".exr";
  std::vector<int> missing;
  std::string text;
  for (const auto& [frame, f] : a.frames) {
    const std::string path = file_of(f, ext);
    if (!farm::file_exists(path)) {
      missing.push_back(frame);
      continue;
    }
    if (golden.kind == Side::Kind::kHashFile) {
      std::string& hash = a_hash[frame];
      if (hash.empty()) hash = exr_pixel_hash(path);  // frames the comparison did not hash (missing in B)
      text += f.name + " " + hash + "\n";
    }
  }
  if (!missing.empty())
    throw Error(ExitCode::kFramesFailed,
                "frame(s) " + farm::describe_frames(missing) + " missing in " + describe_side(a) +
                    "; the golden " + golden.path + " was not updated",
                "render them first ('bulbfarm resume " + a.path + "')");

  const std::string previous = previous_name(golden.path);
  if (golden.kind == Side::Kind::kHashFile) {
    rename_or_throw(golden.path, previous);
    farm::publish_file(golden.path, text);
    return previous;
  }
  // The new directory is complete before either rename, so the golden is never half a set.
  const std::string fresh = temp_path_for(golden.path);
  fs::remove_all(fresh);
  farm::ensure_directory(fresh);
  for (const auto& [frame, f] : a.frames) {
    const std::string from = file_of(f, ext);
    std::error_code ec;
    fs::copy_file(from, fresh + "/" + fs::path(from).filename().string(), ec);
    if (ec) {
      fs::remove_all(fresh);
      throw failure("cannot copy " + from + " into " + fresh + ": " + ec.message());
    }
  }
  rename_or_throw(golden.path, previous);
  rename_or_throw(fresh, golden.path);
  return previous;
}

}  // namespace bulbfarm::compare
