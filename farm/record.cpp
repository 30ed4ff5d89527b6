#include "farm/record.h"

#include <algorithm>
#include <atomic>
#include <thread>

#include "farm/files.h"
#include "renderer/image/image_io.h"
#include "renderer/scene/scene_json.h"

namespace bulbfarm::farm {

Json FrameRecord::to_json() const {
  Json j;
  j["frame"] = frame;
  j["exr"] = exr;
  j["png"] = png;
  j["pixel_sha1"] = pixel_sha1;
  j["png_sha1"] = png_sha1;
  j["scene_hash"] = scene_hash;
  j["build"] = build;
  j["simd_target"] = simd_target;
  j["precision"] = precision;
  j["render_seconds"] = render_seconds;
  j["total_seconds"] = total_seconds;
  j["de_evaluations"] = de_evaluations;
  j["peak_rss_kb"] = peak_rss_kb;
  j["attempts"] = attempts;
  j["threads"] = threads;
  j["worker_pid"] = worker_pid;
  j["host"] = host;
  j["finished"] = finished;
  return j;
}

FrameRecord FrameRecord::from_json(const Json& j) {
  try {
    FrameRecord r;
    r.frame = j.at("frame").get<int>();
    r.exr = j.at("exr").get<std::string>();
    r.png = j.at("png").get<std::string>();
    r.pixel_sha1 = j.at("pixel_sha1").get<std::string>();
    r.png_sha1 = j.at("png_sha1").get<std::string>();
    r.scene_hash = j.at("scene_hash").get<std::string>();
    r.build = j.at("build").get<std::string>();
    r.simd_target = j.value("simd_target", "");
    r.precision = j.value("precision", "");
    r.render_seconds = j.at("render_seconds").get<double>();
    r.total_seconds = j.value("total_seconds", 0.0);
    r.de_evaluations = j.value("de_evaluations", uint64_t{0});
    r.peak_rss_kb = j.value("peak_rss_kb", uint64_t{0});
    r.attempts = j.at("attempts").get<int>();
    r.threads = j.value("threads", 0);
    r.worker_pid = j.value("worker_pid", 0);
    r.host = j.value("host", "");
    r.finished = j.value("finished", "");
    return r;
  } catch (const Json::exception& e) {
    throw failure(std::string("bad frame record: ") + e.what());
  }
}

std::optional<FrameRecord> load_record(const std::string& path, std::string* why) {
  if (!file_exists(path)) {
    if (why) *why = "no record";
    return std::nullopt;
  }
  try {
    return FrameRecord::from_json(Json::parse(read_file(path)));
  } catch (const std::exception& e) {
    if (why) *why = std::string("record unreadable (") + e.what() + ")";
    return std::nullopt;
  }
}

FrameCheck check_frame(const Job& job, int frame, const std::string& scene_hash) {
  FrameCheck check;
  check.record = load_record(job.record_path(frame), &check.reason);
  if (!check.record) return check;
  const FrameRecord& r = *check.record;
  if (r.frame != frame || r.exr != job.exr_name(frame) || r.png != job.png_name(frame)) {
    check.reason = "record names another frame";
    return check;
  }
  if (!scene_hash.empty() && r.scene_hash != scene_hash) {
    check.reason = "record is for a different scene (scene hash " + r.scene_hash + ")";
    return check;
  }
  if (!file_exists(job.exr_path(frame))) {
    check.reason = "EXR missing";
    return check;
  }
  try {
    check.exr_hash = exr_pixel_hash(job.exr_path(frame));
  } catch (const std::exception& e) {
    check.reason = std::string("EXR unreadable (truncated or corrupted): ") + e.what();
    return check;
  }
  if (check.exr_hash != r.pixel_sha1) {
    check.reason = "EXR pixel hash " + check.exr_hash + " differs from the record's " + r.pixel_sha1;
    return check;
  }
  if (!file_exists(job.png_path(frame))) {
    check.reason = "PNG missing";
    return check;
  }
  try {
    if (file_sha1(job.png_path(frame)) != r.png_sha1) {
      check.reason = "PNG differs from the one recorded";
      return check;
    }
  } catch (const std::exception& e) {
    check.reason = std::string("PNG unreadable: ") + e.what();
    return check;
  }
  check.done = true;
  check.reason.clear();
  return check;
}

std::vector<FrameCheck> check_frames(const Job& job, const std::vector<int>& frames, int threads,
                                     const std::function<bool()>& stop) {
  std::vector<FrameCheck> checks(frames.size());
  for (FrameCheck& c : checks) c.reason = "not checked";
  if (threads <= 0) threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  threads = std::max(1, std::min<int>(threads, static_cast<int>(frames.size())));
  std::atomic<size_t> next{0};
  const auto work = [&] {
    for (size_t i; (i = next++) < frames.size();) {
      if (stop && stop()) return;
      checks[i] = check_frame(job, frames[i], json_sha1(job.timeline().evaluate_json(frames[i])));
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(work);
  work();
  for (std::thread& t : pool) t.join();
  return checks;
}

}  // namespace bulbfarm::farm
