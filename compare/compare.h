// Frame regression comparison (`bulbfarm compare`): the exact pixel-hash tier first, then, for frames whose
// hashes differ, an OpenImageIO comparison of chosen channels with idiff's thresholds and verdicts.
//
// This library is the only part of bulbfarm that links OpenImageIO. It runs in its own executable
// (bulbfarm-compare, which `bulbfarm compare` execs), so that render workers never load OIIO's ~250 shared
// libraries (see docs/regression.md).
#pragma once

#include <cstdint>
#include <cstdio>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace bulbfarm::compare {

// idiff's options and defaults: a pixel "fails" (warns) where any chosen channel differs by more than
// `fail` (`warn`); a frame fails if more than `fail_percent` % of its pixels fail or its largest error
// exceeds `hard_fail`, and warns if more than `warn_percent` % of its pixels warn.
struct Thresholds {
  double fail = 1e-6;
  double fail_percent = 0;
  double warn = 1e-6;
  double warn_percent = 0;
  double hard_fail = std::numeric_limits<double>::infinity();
};

// Throws Error(kBadInput) naming the option: negative, NaN, or a percentage above 100.
void check_thresholds(const Thresholds& t);

// "R,G,B,A" -> {"R", "G", "B", "A"}; an empty name or a repeated one is Error(kBadInput).
std::vector<std::string> parse_channels(const std::string& list);

enum class Verdict { kPass, kWarn, kFail };
const char* verdict_name(Verdict v);  // "pass", "warn", "fail"

// ImageBufAlgo::compare's numbers over the chosen channels, with idiff's verdict.
struct ImageStats {
  int width = 0, height = 0;
  double max_error = 0, mean_error = 0, rms_error = 0;
  // OIIO's PSNR: 20 log10(peak / rms), the peak being the images' largest value (1 when they are darker:
  // measured, not documented); inf if identical.
  double psnr = std::numeric_limits<double>::infinity();
  int max_x = 0, max_y = 0;
  std::string max_channel;
  uint64_t pixels = 0, over_fail = 0, over_warn = 0;  // pixels with some channel over --fail / --warn
  Verdict verdict = Verdict::kPass;
};

// The result of comparing two image files. `size_mismatch` set: the numbers are not meaningful.
struct ImageComparison {
  ImageStats stats;
  bool size_mismatch = false;
  std::string a_size, b_size;  // "WxH"
};

// Compares `channels` (by name) of two image files (EXR or PNG, read as float). If `diff_png` is set and
// the verdict is warn or fail, writes there a heat map of the per-pixel largest channel error (scaled so
// that the largest error is the top of the map) titled with `title`. A channel missing from either file
// is Error(kBadInput) naming the channel, the file and the channels it has; an unreadable file is
// Error(kFailure) naming it.
ImageComparison compare_images(const std::string& a_path, const std::string& b_path,
                               const std::vector<std::string>& channels, const Thresholds& t,
                               const std::string& diff_png = {}, const std::string& title = {});

// The channel names of an image file, in the file's order. Unreadable: Error(kFailure).
std::vector<std::string> image_channels(const std::string& path);

// The frame number bulbfarm wrote into an EXR's header (bulbfarm:frame); -1 if it has none. Unreadable:
// Error(kFailure).
int exr_frame_attribute(const std::string& path);

// One side of a comparison: a job directory, a golden hash file or a directory of golden images.
struct FrameFiles {
  std::string name;         // "NAME.####.exr" (or the image file's name): what reports call the frame
  std::string exr, png;     // paths; empty if the side has no such file for the frame
  std::string golden_hash;  // from a golden hash file
  std::string png_sha1;     // a job's frame: the PNG's SHA-1 its record names (empty: no record, or no PNG)
};
struct Side {
  enum class Kind { kJob, kHashFile, kImages } kind = Kind::kJob;
  std::string path;
  std::map<int, FrameFiles> frames;  // by frame number
  std::string image_ext;             // kImages: ".exr" or ".png", the one format the directory is compared in
};
const char* kind_name(Side::Kind k);

// Opens a side: a directory with job.json is a job, another directory a golden image sequence
// (NAME.####.exr or .png, frame number = the digits before the extension; EXR when both exist), a file a
// golden hash file. Throws Error(kBadInput) for a path that does not exist, a directory with no frames,
// two files for one frame.
Side open_side(const std::string& path);

struct FrameResult {
  int frame = 0;
  std::string name;
  Verdict verdict = Verdict::kPass;
  // How the verdict was reached: "hash" (identical pixel hashes), "image" (OIIO comparison), "hash-only"
  // (hashes differ and one side has no pixels), "missing", "size", "error", "frame" (an EXR holds another
  // frame's pixels), "png" (a job's PNG is not the one its record names).
  std::string tier;
  bool missing_in_a = false;  // the frame is missing from A: rendering it, not --update, is the answer
  bool no_png = false;        // a job that writes no PNGs against a PNG sequence: compare EXRs instead
  std::string message;        // why, for failures and warnings (and the report's detail)
  std::string a_hash, b_hash;
  std::optional<ImageStats> stats;
  std::string diff_image;
};

struct Options {
  std::vector<std::string> channels = {"R", "G", "B", "A"};
  Thresholds thresholds;
  std::string diff_dir;  // empty: no diff images
  int threads = 0;       // frames compared at once; 0: all cores
};

// Compares every frame of either side (a frame on one side only is a failure naming the side it is
// missing from). Frames run in parallel; the result is in frame order.
std::vector<FrameResult> compare_sides(const Side& a, const Side& b, const Options& options);

// Reports. The text form is one line per frame and a summary line; JSON and JUnit XML carry the numbers.
void print_text(const std::vector<FrameResult>& results, const Side& a, const Side& b, std::FILE* out);
std::string to_json(const std::vector<FrameResult>& results, const Side& a, const Side& b,
                    const Options& options);
std::string to_junit(const std::vector<FrameResult>& results, const Side& a, const Side& b);

// Throws Error(kFramesFailed) naming the failing frames if any failed.
void check_verdicts(const std::vector<FrameResult>& results, const Side& a, const Side& b);

// Replaces the golden `golden` (a hash file or an image directory) with one made from job `a`, after
// renaming the previous one to PATH.previous-TIMESTAMP beside it. Returns that path. Every frame of `a` must
// have been readable (`results` has its hashes); otherwise Error(kFramesFailed) and nothing changes.
std::string update_golden(const Side& a, const Side& golden, const std::vector<FrameResult>& results);

}  // namespace bulbfarm::compare
