// A timeline is a scene file plus animation: "version": 1 and "tracks": [{ "path": JSON pointer into the
// scene, "keys": [{ "frame" | "time", "value", "interp"/"ease" }] }], and optional "zoom" and "orbit" helpers
// that drive the camera. evaluate(frame) substitutes every track's value into the scene document and parses
// the result, so anything parse_scene accepts can be animated and is validated the same way.
// A plain scene (no tracks) is a timeline whose frames are all the same.
//
// Order of evaluation per frame: tracks, then zoom (camera position along a fixed direction toward its
// target, distance log-linear in frame), then orbit (rotates the whole camera rig: position, target and up,
// about an axis, so it never flips). The format is specified in timelines/schema/timeline.schema.json and
// docs/scenes.md (every field: docs/scene-reference.md).
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "base/json_doc.h"
#include "renderer/scene/scene.h"

namespace bulbfarm {

struct TimelineOptions {
  // load() evaluates and validates every frame of output.frames (ranges, NaN/Inf, camera flips) when there
  // are at most this many, else this many evenly spaced frames plus every key frame.
  int max_validated_frames = 10000;
};

class Timeline {
 public:
  // Parses and validates the whole file: structure, every track and key, and the frames evaluated (see
  // TimelineOptions). Throws Error(kBadInput) with file:line:col and pointer.
  static Timeline load(const std::string& path, const TimelineOptions& options = {});
  static Timeline from_text(const std::string& text, const std::string& file_name,
                            const TimelineOptions& options = {});

  int first_frame() const { return first_; }
  int last_frame() const { return last_; }
  double fps() const { return fps_; }
  const std::string& file() const { return doc_.file(); }

  // The scene at `frame` (any frame number; outside the range, tracks hold their end values).
  Scene evaluate(int frame) const;
  // The fully substituted JSON of `frame` (what evaluate parses, without "tracks", "zoom" and "orbit");
  // its json_sha1 is the frame's scene hash.
  Json evaluate_json(int frame) const;
  // evaluate() with `edit` applied to the frame's JSON first (a command line's --width); `json` receives
  // the edited JSON, so that its json_sha1 describes the scene that is returned.
  Scene evaluate_edited(int frame, const std::function<void(Json&)>& edit, Json* json) const;

  // For `bulbfarm check`: frames, duration, resolution, and a line per track.
  std::string describe() const;

  // SHA-1 of the canonical timeline JSON: the identity of a job's input.
  std::string content_hash() const;
  const JsonDoc& doc() const { return doc_; }

  // The value a track gives at a (possibly fractional) frame, as a flat list of numbers; for tests.
  // Throws std::out_of_range if no track has this path.
  std::vector<double> track_value(const std::string& path, double frame) const;

  struct Track;  // defined in timeline.cpp
  struct Rig;    // zoom and orbit, defined in timeline.cpp

 private:
  explicit Timeline(JsonDoc doc);
  // The constructor's steps, in order.
  void check_version() const;
  std::shared_ptr<const Track> parse_track(const std::string& pointer, const JsonDoc& stripped) const;
  void parse_zoom(JsonReader& zoom, Rig* rig) const;
  void parse_orbit(JsonReader& orbit, Rig* rig) const;
  JsonDoc evaluate_doc(int frame) const;
  Vec3d target_of_pixel(JsonReader& zoom, int frame) const;
  Scene parse_frame(const JsonDoc& doc, int frame) const;
  void validate_frames(const TimelineOptions& options) const;

  JsonDoc doc_;
  int first_ = 0, last_ = 0;
  double fps_ = 30;
  Scene base_;  // the file parsed as a plain scene: defaults for camera values the file does not set
  std::vector<std::shared_ptr<const Track>> tracks_;
  std::shared_ptr<const Rig> rig_;
};

}  // namespace bulbfarm
