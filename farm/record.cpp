#include "farm/record.h"

#include <algorithm>
#include <atomic>
#include <limits>
#include <thread>

#include "farm/files.h"
#include "farm/json_text.h"
#include "renderer/image/image_io.h"
#include "renderer/scene/scene_json.h"

namespace bulbfarm::farm {

Json FrameRecord::to_json() const {
  Json j;
  j["frame"] = frame;
  j["exr"] = exr;
  j["png"] = png;
  j["pixel_sha1"] = pixel_sha1;
  // Version 1 records never had the field: writing it only from version 2 on keeps a version-1 record
  // byte-for-byte what bulbfarm 0.2 wrote.
  if (pixel_hash_version != 1) j["pixel_hash_version"] = pixel_hash_version;
  if (!exr_seal.empty()) j["exr_seal"] = exr_seal;
  j["png_sha1"] = png_sha1;
  if (!png_written) j["png_written"] = false;
  j["scene_hash"] = scene_hash;
  j["build"] = build;
  j["simd_target"] = simd_target;
  j["precision"] = precision;
  j["render_seconds"] = render_seconds;
  j["total_seconds"] = total_seconds;
  if (publish_seconds > 0) j["publish_seconds"] = publish_seconds;
  j["de_evaluations"] = de_evaluations;
  j["peak_rss_kb"] = peak_rss_kb;
  j["attempt"] = attempt;
  j["attempts"] = attempts;
  j["threads"] = threads;
  j["worker_pid"] = worker_pid;
  j["host"] = host;
  j["finished"] = finished;
  return j;
}

namespace {

// Typed reads that name the field. nlohmann's get<int>() of 1e300 is a float-to-int cast out of range
// (undefined behaviour), and its type_error names no field: a record is untrusted input.
const Json* field(const Json& j, const char* key, bool required) {
  if (j.contains(key)) return &j.at(key);
  if (required) throw failure(std::string("missing \"") + key + "\"");
  return nullptr;
}

Error wrong_type(const char* key, const char* want, const Json& value) {
  return failure(std::string("\"") + key + "\" must be " + want + ", not " + value.dump().substr(0, 40));
}

std::string text_field(const Json& j, const char* key, bool required) {
  const Json* v = field(j, key, required);
  if (!v) return {};
  if (!v->is_string()) throw wrong_type(key, "a string", *v);
  return v->get<std::string>();
}

template <class Int>
Int integer_field(const Json& j, const char* key, bool required) {
  const Json* v = field(j, key, required);
  if (!v) return Int{0};
  bool fits = false;
  if (v->is_number_unsigned()) {
    fits = v->get<uint64_t>() <= uint64_t{std::numeric_limits<Int>::max()};
  } else if (v->is_number_integer()) {
    const int64_t i = v->get<int64_t>();
    fits = i >= int64_t{std::numeric_limits<Int>::min()} &&
           (i < 0 || static_cast<uint64_t>(i) <= uint64_t{std::numeric_limits<Int>::max()});
  }
  if (!fits) throw wrong_type(key, "an integer in range", *v);
  return v->is_number_unsigned() ? static_cast<Int>(v->get<uint64_t>()) : static_cast<Int>(v->get<int64_t>());
}

double number_field(const Json& j, const char* key, bool required) {
  const Json* v = field(j, key, required);
  if (!v) return 0;
  if (!v->is_number()) throw wrong_type(key, "a number", *v);
  return v->get<double>();
}

}  // namespace

FrameRecord FrameRecord::from_json(const Json& j) {
  if (!j.is_object()) throw failure("not a JSON object");
  FrameRecord r;
  r.frame = integer_field<int>(j, "frame", true);
  r.exr = text_field(j, "exr", true);
  r.png = text_field(j, "png", true);
  r.pixel_sha1 = text_field(j, "pixel_sha1", true);
  r.png_sha1 = text_field(j, "png_sha1", true);
  r.pixel_hash_version =
      j.contains("pixel_hash_version") ? integer_field<int>(j, "pixel_hash_version", true) : 1;
  if (r.pixel_hash_version < 1 || r.pixel_hash_version > kPixelHashVersion)
    throw failure("\"pixel_hash_version\" " + std::to_string(r.pixel_hash_version) +
                  " is not one this bulbfarm knows (1 to " + std::to_string(kPixelHashVersion) + ")");
  r.exr_seal = text_field(j, "exr_seal", false);
  if (j.contains("png_written")) {
    if (!j.at("png_written").is_boolean())
      throw wrong_type("png_written", "true or false", j.at("png_written"));
    r.png_written = j.at("png_written").get<bool>();
  }
  r.scene_hash = text_field(j, "scene_hash", true);
  r.build = text_field(j, "build", true);
  r.simd_target = text_field(j, "simd_target", false);
  r.precision = text_field(j, "precision", false);
  r.render_seconds = number_field(j, "render_seconds", true);
  r.total_seconds = number_field(j, "total_seconds", false);
  r.publish_seconds = number_field(j, "publish_seconds", false);
  r.de_evaluations = integer_field<uint64_t>(j, "de_evaluations", false);
  r.peak_rss_kb = integer_field<uint64_t>(j, "peak_rss_kb", false);
  r.attempt = integer_field<int>(j, "attempt", false);
  r.attempts = integer_field<int>(j, "attempts", true);
  r.threads = integer_field<int>(j, "threads", false);
  r.worker_pid = integer_field<int>(j, "worker_pid", false);
  r.host = text_field(j, "host", false);
  r.finished = text_field(j, "finished", false);
  return r;
}

std::optional<FrameRecord> load_record(const std::string& path, std::string* why) {
  if (!file_exists(path)) {
    if (why) *why = "no record";
    return std::nullopt;
  }
  // Every reason names the record: it ends up in verify's and resume's messages about the frame.
  Json j;
  try {
    j = Json::parse(read_file(path));
  } catch (const Json::exception& e) {
    if (why) *why = "record " + path + " unreadable: not valid JSON (" + json_error_text(e) + ")";
    return std::nullopt;
  } catch (const Error& e) {
    if (why) *why = "record " + path + " unreadable: " + e.what();
    return std::nullopt;
  }
  try {
    return FrameRecord::from_json(j);
  } catch (const Error& e) {
    if (why) *why = "record " + path + " unreadable: " + e.what();
    return std::nullopt;
  }
}

FrameCheck check_frame(const Job& job, int frame, const std::string& scene_hash, CheckDepth depth) {
  FrameCheck check;
  const std::string record_path = job.record_path(frame), exr = job.exr_path(frame),
                    png = job.png_path(frame);
  check.record = load_record(record_path, &check.reason);
  if (!check.record) return check;
  const FrameRecord& r = *check.record;
  const std::string png_name = job.output().png ? job.png_name(frame) : "";
  if (r.frame != frame || r.exr != job.exr_name(frame) || r.png != png_name ||
      r.png_written != job.output().png) {
    check.reason = "record " + record_path + " names frame " + std::to_string(r.frame) + " (" + r.exr + ")";
    return check;
  }
  if (!scene_hash.empty() && r.scene_hash != scene_hash) {
    check.reason = "record " + record_path + " is for a different scene (scene hash " + r.scene_hash + ")";
    return check;
  }
  if (!file_exists(exr)) {
    check.reason = "EXR missing (" + exr + ")";
    return check;
  }
  bool proven_by_bytes = false;
  if (depth == CheckDepth::kFast && !r.exr_seal.empty()) {
    try {
      proven_by_bytes = exr_seal(exr, r.pixel_sha1) == r.exr_seal;
    } catch (const std::exception& e) {
      check.reason = "EXR " + exr + " unreadable: " + e.what();
      return check;
    }
  }
  if (proven_by_bytes) {
    check.exr_hash = r.pixel_sha1;
  } else {
    check.decoded = true;
    try {
      check.exr_hash = exr_pixel_hash(exr, r.pixel_hash_version);
    } catch (const std::exception& e) {
      check.reason = "EXR " + exr + " unreadable (truncated or corrupted): " + e.what();
      return check;
    }
    if (check.exr_hash != r.pixel_sha1) {
      check.reason = "EXR pixel hash " + check.exr_hash + " differs from the record's " +
                     r.pixel_sha1.substr(0, 64) + " (" + record_path + ")";
      return check;
    }
  }
  if (!r.png_written) {
    check.done = true;
    check.reason.clear();
    return check;
  }
  if (!file_exists(png)) {
    check.reason = "PNG missing (" + png + ")";
    return check;
  }
  try {
    if (file_sha1(png) != r.png_sha1) {
      check.reason = "PNG " + png + " differs from the one recorded in " + record_path;
      return check;
    }
  } catch (const std::exception& e) {
    check.reason = "PNG " + png + " unreadable: " + e.what();
    return check;
  }
  check.done = true;
  check.reason.clear();
  return check;
}

std::vector<FrameCheck> check_frames(const Job& job, const std::vector<int>& frames, int threads,
                                     const std::function<bool()>& stop, CheckDepth depth) {
  std::vector<FrameCheck> checks(frames.size());
  for (FrameCheck& c : checks) c.reason = "not checked";
  if (threads <= 0) threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  threads = std::max(1, std::min<int>(threads, static_cast<int>(frames.size())));
  std::atomic<size_t> next{0};
  const auto work = [&] {
    for (size_t i; (i = next++) < frames.size();) {
      if (stop && stop()) return;
      checks[i] = check_frame(job, frames[i], json_sha1(job.timeline().evaluate_json(frames[i])), depth);
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(work);
  work();
  for (std::thread& t : pool) t.join();
  return checks;
}

}  // namespace bulbfarm::farm
