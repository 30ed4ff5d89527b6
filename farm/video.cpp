#include "farm/video.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <sstream>
#include <thread>

#include "base/format.h"
#include "farm/files.h"
#include "farm/frame_range.h"
#include "farm/interrupt.h"
#include "farm/process.h"
#include "renderer/image/image_io.h"

namespace bulbfarm::farm {

namespace fs = std::filesystem;

namespace {

const char* const kPadEven = "pad=ceil(iw/2)*2:ceil(ih/2)*2";

// Consecutively numbered links to the job's PNGs (a --frames A-BxSTEP job has gaps ffmpeg cannot read).
std::string link_sequence(const Job& job, const std::string& dir) {
  ensure_directory(dir);
  int index = 0;
  char name[64];
  for (int frame : job.frames()) {
    std::snprintf(name, sizeof name, "%04d", index++);
    std::error_code ec;
    fs::create_symlink(fs::absolute(job.png_path(frame)), dir + "/" + job.name() + "." + name + ".png", ec);
    if (ec) throw failure("cannot link " + job.png_path(frame) + " into " + dir + ": " + ec.message());
  }
  return dir + "/" + job.name() + ".%04d.png";
}

// The job writes no PNGs (output.png off): the video's frames are made from the EXRs, through the same
// OCIO display transform the PNGs would have had, as consecutively numbered PNGs in `dir`; removed with it.
std::string sequence_from_exrs(const Job& job, const std::string& dir) {
  ensure_directory(dir);
  DisplayOptions display;
  display.display = job.settings().display;
  display.view = job.settings().view;
  display.exact = !uses_display_tables(job.output());
  display.lut_cache = job.cache_dir();
  int index = 0;
  char name[64];
  for (int frame : job.frames()) {
    std::snprintf(name, sizeof name, "%04d", index++);
    write_png(read_exr_rgba(job.exr_path(frame)), display, dir + "/" + job.name() + "." + name + ".png");
  }
  return dir + "/" + job.name() + ".%04d.png";
}

}  // namespace

std::string find_on_path(const std::string& tool) {
  const char* path = std::getenv("PATH");
  if (!path) return {};
  std::istringstream dirs(path);
  std::string dir;
  while (std::getline(dirs, dir, ':')) {
    const std::string candidate = (dir.empty() ? std::string(".") : dir) + "/" + tool;  // empty entry: cwd
    if (::access(candidate.c_str(), X_OK) == 0 && file_exists(candidate)) return candidate;
  }
  return {};
}

namespace {
// What both encodings start with: read exactly `frames` PNGs of the sequence at the job's frame rate.
std::vector<std::string> sequence_input(const std::string& pattern, int start_number, double fps,
                                        int frames) {
  return {"-hide_banner",
          "-nostdin",
          "-loglevel",
          "error",
          "-y",
          "-framerate",
          significant(fps),
          "-start_number",
          std::to_string(start_number),
          "-i",
          pattern,
          "-frames:v",
          std::to_string(frames)};
}
}  // namespace

std::vector<std::string> h264_arguments(const std::string& pattern, int start_number, double fps, int frames,
                                        const std::string& output) {
  std::vector<std::string> args = sequence_input(pattern, start_number, fps, frames);
  args.insert(args.end(),
              {"-vf",
               std::string(kPadEven) + ",scale=out_color_matrix=bt709:out_range=tv,format=yuv420p",
               "-c:v",
               "libx264",
               "-preset",
               "medium",
               "-crf",
               "18",
               "-pix_fmt",
               "yuv420p",
               "-colorspace",
               "bt709",
               "-color_primaries",
               "bt709",
               "-color_trc",
               "iec61966-2-1",
               "-color_range",
               "tv",
               "-movflags",
               "+faststart",
               "-f",
               "mp4",
               output});
  return args;
}

std::vector<std::string> prores_arguments(const std::string& pattern, int start_number, double fps,
                                          int frames, const std::string& output) {
  std::vector<std::string> args = sequence_input(pattern, start_number, fps, frames);
  args.insert(args.end(),
              {"-vf",
               std::string(kPadEven) + ",scale=out_color_matrix=bt709:out_range=tv,format=yuv422p10le",
               "-c:v",
               "prores_ks",
               "-profile:v",
               "3",
               "-vendor",
               "apl0",
               "-pix_fmt",
               "yuv422p10le",
               "-colorspace",
               "bt709",
               "-color_primaries",
               "bt709",
               "-color_trc",
               "bt709",
               "-color_range",
               "tv",
               "-bsf:v",
               "prores_metadata=color_primaries=bt709:color_trc=bt709:colorspace=bt709",
               "-f",
               "mov",
               output});
  return args;
}

std::vector<VideoResult> make_videos(const Job& job, bool prores, const Journal& journal) {
  const std::vector<int> frames = job.frames();
  std::vector<int> missing;
  const bool from_exrs = !job.output().png;
  const auto source_name = [&](int frame) { return from_exrs ? job.exr_name(frame) : job.png_name(frame); };
  for (int frame : frames)
    if (!file_exists(from_exrs ? job.exr_path(frame) : job.png_path(frame))) missing.push_back(frame);
  if (!missing.empty()) {
    std::string names;
    for (size_t i = 0; i < missing.size() && i < 5; ++i) names += (i ? ", " : "") + source_name(missing[i]);
    journal.append(JournalEvent::kVideoFailed, {{"reason", "frames missing"}, {"missing", missing}});
    throw failure(
        "no video: " + std::to_string(missing.size()) + " frame(s) missing: " + describe_frames(missing) +
            " (" + names + (missing.size() > 5 ? ", ..." : "") + ")",
        "run 'bulbfarm resume " + job.dir() + "' to render them; the video is made when every frame is done");
  }
  const std::string ffmpeg = find_on_path("ffmpeg"), ffprobe = find_on_path("ffprobe");
  for (const auto& [tool, found] : {std::pair{"ffmpeg", ffmpeg}, std::pair{"ffprobe", ffprobe}}) {
    if (!found.empty()) continue;
    journal.append(JournalEvent::kVideoFailed, {{"reason", std::string(tool) + " not found on PATH"}});
    throw failure(std::string(tool) + " not found on PATH: no video was made; all " +
                      std::to_string(frames.size()) + " frames are kept in " + job.frames_dir(),
                  "install it (Debian: apt-get install ffmpeg), then run 'bulbfarm resume " + job.dir() +
                      "' to make the video");
  }

  const FrameSelection& selection = job.settings().frames;
  std::string pattern = job.frames_dir() + "/" + job.name() + ".%04d.png";
  int start = selection.first;
  double fps = job.fps();
  const std::string links = job.video_dir() + "/.sequence.tmp-" + std::to_string(::getpid());
  if (selection.step > 1) fps /= selection.step;  // a preview of every STEPth frame keeps the duration
  if (selection.step > 1 && !from_exrs) {
    pattern = link_sequence(job, links);
    start = 0;
  }
  const std::string log = job.logs_dir() + "/video.log";

  std::vector<VideoResult> results;
  struct Kind {
    const char* extension;
    const char* codec;
    decltype(&h264_arguments) arguments;
  };
  std::vector<Kind> kinds = {{".mp4", "h264", &h264_arguments}};
  if (prores) kinds.push_back({".mov", "prores", &prores_arguments});
  std::string temp;  // the encoding under way: removed on every way out but its publication
  try {
    if (from_exrs) {
      pattern = sequence_from_exrs(job, links);
      start = 0;
    }
    for (const Kind& kind : kinds) {
      const std::string final_path = job.video_dir() + "/" + job.name() + kind.extension;
      temp = temp_path_for(final_path);
      const int count = static_cast<int>(frames.size());
      const ProcessResult encoded = run_tool(ffmpeg, kind.arguments(pattern, start, fps, count, temp), log);
      if (encoded.status != 0) {
        journal.append(JournalEvent::kVideoFailed,
                       {{"reason", "ffmpeg " + std::string(kind.codec) + " failed"}, {"log", log}});
        throw failure(
            "ffmpeg failed to encode " + final_path + " (status " + std::to_string(encoded.status) + ")",
            "see " + log);
      }
      const ProcessResult probed =
          run_tool(ffprobe,
                   {"-v", "error", "-count_frames", "-select_streams", "v:0", "-show_entries",
                    "stream=nb_read_frames", "-of", "default=nokey=1:noprint_wrappers=1", temp},
                   log);
      const int counted = std::atoi(probed.out.c_str());
      if (probed.status != 0 || counted != count) {
        journal.append(JournalEvent::kVideoFailed,
                       {{"reason", "frame count"}, {"expected", count}, {"counted", counted}});
        throw failure("the encoded " + final_path + " has " + std::to_string(counted) + " frames, the job " +
                          std::to_string(count) + "; it was not published",
                      "see " + log);
      }
      std::error_code renamed;
      fs::rename(temp, final_path, renamed);  // the throwing overload's filesystem_error is not an Error
      if (renamed) {
        journal.append(JournalEvent::kVideoFailed,
                       {{"reason", "cannot publish " + final_path + ": " + renamed.message()}});
        throw failure("cannot publish " + final_path + ": " + renamed.message(),
                      "make " + job.video_dir() + " writable and remove anything named " +
                          fs::path(final_path).filename().string() + " there, then run 'bulbfarm resume " +
                          job.dir() + "'");
      }
      temp.clear();
      journal.append(JournalEvent::kVideoWritten,
                     {{"path", final_path}, {"codec", kind.codec}, {"frames", count}});
      results.push_back({final_path, count});
    }
  } catch (...) {
    // Also an interruption: SIGTERM kills ffmpeg in the middle of its file (run_tool throws).
    std::error_code ec;
    if (!temp.empty()) fs::remove(temp, ec);
    fs::remove_all(links, ec);
    throw;
  }
  std::error_code ec;
  fs::remove_all(links, ec);
  return results;
}

}  // namespace bulbfarm::farm
