#include "farm/job.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>

#include "base/build_info.h"
#include "farm/files.h"
#include "farm/json_text.h"
#include "renderer/image/image_io.h"

namespace bulbfarm::farm {

namespace fs = std::filesystem;

namespace {

constexpr const char* kFormat = "bulbfarm-job";
// 2: records hold the pixel hash defined in image_io.h (bulbfarm 0.2); 1 held OIIO's block-wise hash.
constexpr int kFormatVersion = 2;

std::string job_json_path(const std::string& dir) { return dir + "/job.json"; }

std::string short_value(const Json& value) {
  std::string text = value.dump();
  if (text.size() > 48) text = text.substr(0, 45) + "...";
  return text;
}

// "/tracks/2/keys/0/value" -> "track /camera/position: /keys/0/value", using the track's own path.
std::string readable_path(const Json& before, const Json& after, const std::string& pointer) {
  const std::string prefix = "/tracks/";
  if (pointer.rfind(prefix, 0) != 0) return pointer;
  const size_t end = pointer.find('/', prefix.size());
  const std::string index_text =
      pointer.substr(prefix.size(), end == std::string::npos ? end : end - prefix.size());
  const std::string rest = end == std::string::npos ? "" : pointer.substr(end);
  for (const Json* doc : {&after, &before}) {
    const Json::json_pointer track_ptr("/tracks/" + index_text + "/path");
    if (doc->contains(track_ptr) && doc->at(track_ptr).is_string())
      return "track " + doc->at(track_ptr).get<std::string>() + (rest.empty() ? "" : ": " + rest);
  }
  return pointer;
}

bool is_number_vector(const Json& doc, const Json::json_pointer& ptr) {
  if (ptr.empty() || !doc.contains(ptr)) return false;
  const Json& v = doc.at(ptr);
  return v.is_array() && !v.empty() &&
         std::all_of(v.begin(), v.end(), [](const Json& x) { return x.is_number(); });
}

}  // namespace

std::vector<std::string> describe_timeline_changes(const Json& before, const Json& after, size_t limit) {
  std::vector<std::string> lines;
  std::vector<std::string> vectors_done;
  const Json patch = Json::diff(before, after);
  for (const Json& op : patch) {
    const std::string kind = op.value("op", "");
    std::string pointer = op.value("path", "");
    // A changed component of a vector (a position, a colour) is reported as the whole vector, once.
    const Json::json_pointer ptr(pointer);
    if (kind == "replace" && !ptr.empty()) {
      const Json::json_pointer parent = ptr.parent_pointer();
      if (is_number_vector(before, parent) && is_number_vector(after, parent)) {
        const std::string vector_path = parent.to_string();
        if (std::find(vectors_done.begin(), vectors_done.end(), vector_path) != vectors_done.end()) continue;
        vectors_done.push_back(vector_path);
        lines.push_back(readable_path(before, after, vector_path) + ": " + short_value(before.at(parent)) +
                        " -> " + short_value(after.at(parent)));
        continue;
      }
    }
    const std::string where = readable_path(before, after, pointer);
    if (kind == "replace") {
      const Json::json_pointer ptr(pointer);
      lines.push_back(where + ": " + short_value(before.at(ptr)) + " -> " + short_value(op.at("value")));
    } else if (kind == "add") {
      lines.push_back(where + ": added " + short_value(op.at("value")));
    } else if (kind == "remove") {
      lines.push_back(where + ": removed");
    } else {
      lines.push_back(where + ": changed");
    }
  }
  if (lines.size() > limit) {
    const size_t more = lines.size() - limit;
    lines.resize(limit);
    lines.push_back("... and " + std::to_string(more) + " more");
  }
  return lines;
}

std::string Job::frame_stem(int frame) const {
  char digits[24];
  std::snprintf(digits, sizeof digits, "%04d", frame);
  return name_ + "." + digits;
}

std::string Job::log_path(int frame, int attempt) const {
  return logs_dir() + "/" + frame_stem(frame) + ".attempt-" + std::to_string(attempt) + ".log";
}

std::vector<std::string> Job::attempt_logs(int frame) const {
  std::vector<std::pair<int, std::string>> found;
  const std::string prefix = frame_stem(frame) + ".attempt-";
  std::error_code ec;
  for (fs::directory_iterator it(logs_dir(), ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.rfind(prefix, 0) != 0) continue;
    const int attempt = std::atoi(name.c_str() + prefix.size());
    if (attempt > 0) found.emplace_back(attempt, it->path().string());
  }
  std::sort(found.begin(), found.end());
  std::vector<std::string> out;
  for (auto& [attempt, path] : found) out.push_back(path);
  return out;
}

int Job::next_attempt(int frame) const {
  int highest = 0;
  const std::string prefix = frame_stem(frame) + ".attempt-";
  for (const std::string& path : attempt_logs(frame)) {
    const std::string name = fs::path(path).filename().string();
    highest = std::max(highest, std::atoi(name.c_str() + prefix.size()));
  }
  return highest + 1;
}

uint64_t Job::frame_bytes_estimate() const {
  // EXR: R, G, B, A half and the passes' channels float, uncompressed; PNG: 4 bytes per pixel; plus headers
  // and the record.
  uint64_t bytes_per_pixel = 4 * 2 + (output_.png ? 4 : 0);
  for (int p = 0; p < kPassCount; ++p)
    if (output_.exr.passes[p] != PassStorage::kOff)
      bytes_per_pixel += 4 * static_cast<uint64_t>(pass_channel_count(static_cast<Pass>(p)));
  const uint64_t pixels = static_cast<uint64_t>(width_) * static_cast<uint64_t>(height_);
  return pixels * bytes_per_pixel + 64 * 1024;
}

namespace {

// The passes a job writes where its timeline names none: today's defaults for a new job; bulbfarm 0.3's
// (every pass) for a job it made, whose job.json has no "default_passes", so that its frames stay alike.
std::vector<std::string> pass_names(const PassSet& passes) {
  std::vector<std::string> names;
  for (int p = 0; p < kPassCount; ++p)
    if (passes[p] != PassStorage::kOff) names.push_back(kPassNames[p]);
  return names;
}

}  // namespace

Json Job::to_json() const {
  Json j;
  j["format"] = kFormat;
  j["format_version"] = kFormatVersion;
  j["bulbfarm_version"] = created_by_version_;
  j["created"] = created_;
  j["source"] = source_;
  j["timeline_hash"] = timeline_hash_;
  j["settings"] = {
      {"frames", settings_.frames.to_string()}, {"display", settings_.display}, {"view", settings_.view}};
  j["deliverables"] = {
      {"video", deliverables_.video}, {"prores", deliverables_.prores}, {"report", deliverables_.report}};
  j["name"] = name_;
  j["width"] = width_;
  j["height"] = height_;
  j["fps"] = timeline_->fps();
  j["default_passes"] = pass_names(default_passes_);
  j["timeline"] = frozen_timeline_;
  return j;
}

Job Job::from_json(const std::string& dir, const Json& j) {
  const std::string where = job_json_path(dir);
  const auto broken = [&](const std::string& what) {
    return bad_input(where + " is not a bulbfarm job file: " + what,
                     "it was edited or written by something else; start a new job with --job NEWDIR");
  };
  // Every field is checked for its type here: a hand-edited file must end in this message naming the
  // field, not in a JSON library's type_error that names neither the file nor the field.
  const auto text_at = [&](const Json& object, const std::string& key, const std::string& name,
                           bool required) {
    if (!object.contains(key)) {
      if (required) throw broken("missing \"" + name + "\"");
      return std::string();
    }
    const Json& value = object.at(key);
    if (!value.is_string())
      throw broken("\"" + name + "\" must be a string, not " + std::string(value.type_name()));
    return value.get<std::string>();
  };
  if (!j.is_object() || !j.contains("format") || !j.at("format").is_string() ||
      j.at("format").get<std::string>() != kFormat)
    throw broken("no \"format\": \"bulbfarm-job\"");
  const Json version = j.value("format_version", Json());
  if (version == 1)
    throw bad_input(
        where + " was written by bulbfarm 0.1, whose frame records hold an older pixel hash",
        "finish that job with bulbfarm 0.1, or render it again into a new job directory with --job NEWDIR");
  if (version != kFormatVersion)
    throw broken("format_version " + version.dump() + " (this bulbfarm reads " +
                 std::to_string(kFormatVersion) + ")");
  for (const char* key : {"timeline", "timeline_hash", "settings", "source"})
    if (!j.contains(key)) throw broken(std::string("missing \"") + key + "\"");
  const Json& s = j.at("settings");
  if (!s.is_object()) throw broken("\"settings\" must be an object, not " + std::string(s.type_name()));
  Job job;
  job.dir_ = dir;
  job.frozen_timeline_ = j.at("timeline");
  job.timeline_hash_ = text_at(j, "timeline_hash", "timeline_hash", true);
  job.source_ = text_at(j, "source", "source", true);
  job.created_ = text_at(j, "created", "created", false);
  job.created_by_version_ = text_at(j, "bulbfarm_version", "bulbfarm_version", false);
  const std::string frames = text_at(s, "frames", "settings.frames", false);
  try {
    job.settings_.frames = FrameSelection::parse(frames.empty() ? "0" : frames);
  } catch (const Error& e) {
    throw broken("settings.frames: " + std::string(e.what()));
  }
  job.settings_.display = text_at(s, "display", "settings.display", false);
  job.settings_.view = text_at(s, "view", "settings.view", false);
  // Jobs from before it was remembered have none: the defaults.
  if (const Json d = j.value("deliverables", Json::object()); !d.is_object()) {
    throw broken("\"deliverables\" must be an object, not " + std::string(d.type_name()));
  } else {
    for (auto [key, member] :
         {std::pair{"video", &JobDeliverables::video}, std::pair{"prores", &JobDeliverables::prores},
          std::pair{"report", &JobDeliverables::report}}) {
      if (!d.contains(key)) continue;
      if (!d.at(key).is_boolean())
        throw broken(std::string("\"deliverables.") + key + "\" must be true or false, not " +
                     d.at(key).type_name());
      job.deliverables_.*member = d.at(key).get<bool>();
    }
  }
  // A job made before "default_passes" was recorded wrote every pass but interior where its timeline named
  // none, in RLE where it named no method.
  const bool made_before_default_passes = !j.contains("default_passes");
  job.default_passes_ = kAllPasses;
  job.default_passes_[static_cast<int>(Pass::kInterior)] = PassStorage::kOff;
  if (j.contains("default_passes")) {
    const Json& d = j.at("default_passes");
    if (!d.is_array()) throw broken("\"default_passes\" must be an array of pass names");
    job.default_passes_.fill(PassStorage::kOff);
    for (const Json& name : d) {
      const auto* known =
          name.is_string() ? std::find(std::begin(kPassNames), std::end(kPassNames), name.get<std::string>())
                           : std::end(kPassNames);
      if (known == std::end(kPassNames))
        throw broken("\"default_passes\" holds " + name.dump() + ", not a pass");
      job.default_passes_[known - std::begin(kPassNames)] = PassStorage::kAuto;
    }
  }
  auto timeline = std::make_shared<Timeline>(
      Timeline::from_text(job.frozen_timeline_.dump(2), where + " (the job's frozen timeline)"));
  if (timeline->content_hash() != job.timeline_hash_)
    throw broken("the frozen timeline's hash " + timeline->content_hash() + " is not the recorded " +
                 job.timeline_hash_);
  // Frames outside output.frames are frames the timeline never had (create_or_open refuses them too).
  if (job.settings_.frames.first < timeline->first_frame() ||
      job.settings_.frames.last > timeline->last_frame())
    throw broken("settings.frames " + job.settings_.frames.to_string() +
                 " is outside the frozen timeline's output.frames [" +
                 std::to_string(timeline->first_frame()) + ", " + std::to_string(timeline->last_frame()) +
                 "]");
  const Scene first = timeline->evaluate(timeline->first_frame());
  job.name_ = first.output.name;
  job.width_ = first.output.width;
  job.height_ = first.output.height;
  job.output_ = first.output;
  ExrSettings& exr = job.output_.exr;
  if (!exr.passes_given) exr.passes = job.default_passes_;
  if (made_before_default_passes) {  // bulbfarm 0.3's other defaults: RLE, and zlib at OpenEXR's 4
    if (!exr.compression_given) exr.compression = ExrCompression::kRle;
    const bool zlib = exr.compression == ExrCompression::kZip || exr.compression == ExrCompression::kZips;
    if (zlib && exr.level == 0) exr.level = 4;
  }
  job.timeline_ = std::move(timeline);
  return job;
}

void Job::make_directories() const {
  ensure_directory(dir_);
  for (const std::string& sub : {frames_dir(), records_dir(), logs_dir(), video_dir()}) ensure_directory(sub);
}

Job Job::open(const std::string& dir) {
  const std::string path = job_json_path(dir);
  if (!file_exists(path))
    throw bad_input(dir + " is not a job directory (no job.json)",
                    "start a job with 'bulbfarm run TIMELINE --job " + dir + "'");
  Json j;
  try {
    j = Json::parse(read_file(path));
  } catch (const Json::exception& e) {
    throw bad_input(path + " is not valid JSON: " + json_error_text(e), "start a new job with --job NEWDIR");
  }
  return from_json(dir, j);
}

void Job::set_deliverables(const JobDeliverables& d) {
  if (d == deliverables_) return;
  deliverables_ = d;
  publish_file(job_json_path(dir_), to_json().dump(2) + "\n");
}

Job Job::create_or_open(const std::string& dir, const Timeline& timeline, const std::string& timeline_path,
                        const JobSettings& settings, bool* resumed) {
  const std::string source = fs::absolute(timeline_path).lexically_normal().string();
  if (settings.frames.first < timeline.first_frame() || settings.frames.last > timeline.last_frame())
    throw bad_input("frames " + settings.frames.to_string() + " are outside the timeline's output.frames [" +
                        std::to_string(timeline.first_frame()) + ", " +
                        std::to_string(timeline.last_frame()) + "]",
                    "choose --frames within " + std::to_string(timeline.first_frame()) + "-" +
                        std::to_string(timeline.last_frame()));
  if (file_exists(job_json_path(dir))) {
    Job job = open(dir);
    if (job.timeline_hash_ != timeline.content_hash()) {
      std::string what;
      for (const std::string& line : describe_timeline_changes(job.frozen_timeline_, timeline.doc().root()))
        what += "\n    " + line;
      Error e = bad_input(
          dir + " was made from a different timeline (" + job.source_ + "); " + timeline_path +
              " has changed since:" + what,
          "a job renders exactly one timeline, so its frames stay consistent (bulbfarm refuses rather than "
          "guessing which frames the change affects). Start a new job with --job NEWDIR, or run "
          "'bulbfarm resume " +
              dir + "' to finish the job with the timeline it was started with");
      throw e;
    }
    if (job.settings_.display != settings.display || job.settings_.view != settings.view)
      throw bad_input(dir + " renders PNGs for display '" + job.settings_.display + "', view '" +
                          job.settings_.view + "'; this run asks for display '" + settings.display +
                          "', view '" + settings.view + "'",
                      "use the job's display/view, or start a new job with --job NEWDIR");
    if (!(job.settings_.frames == settings.frames)) {
      job.settings_.frames = settings.frames;
      publish_file(job_json_path(dir), job.to_json().dump(2) + "\n");
    }
    job.make_directories();
    if (resumed) *resumed = true;
    return job;
  }

  Job job;
  job.dir_ = dir;
  job.frozen_timeline_ = timeline.doc().root();
  job.timeline_hash_ = timeline.content_hash();
  job.source_ = source;
  job.created_ = utc_timestamp();
  job.created_by_version_ = version();
  job.settings_ = settings;
  job.default_passes_ = kDefaultPasses;
  const Scene first = timeline.evaluate(timeline.first_frame());
  job.name_ = first.output.name;
  job.width_ = first.output.width;
  job.height_ = first.output.height;
  job.output_ = first.output;
  job.timeline_ = std::make_shared<Timeline>(timeline);
  job.make_directories();
  publish_file(job_json_path(dir), job.to_json().dump(2) + "\n");
  if (resumed) *resumed = false;
  return job;
}

}  // namespace bulbfarm::farm
