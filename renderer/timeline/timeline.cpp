#include "renderer/timeline/timeline.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <set>
#include <stdexcept>

#include "base/format.h"
#include "renderer/render/renderer.h"
#include "renderer/scene/scene_json.h"
#include "renderer/timeline/interpolate.h"

namespace bulbfarm {

namespace {

constexpr const char* kTimelineOnlyKeys[] = {"tracks", "zoom", "orbit"};

// render.shadow_reach in a timeline with a zoom that does not set it, in view distances (docs/scenes.md,
// "Lengths that follow a zoom").
constexpr double kZoomShadowReach = 4;

// --- small helpers
// -------------------------------------------------------------------------------------------

std::string vec_text(const Vec3d& v) {
  std::string out = "[";  // built by appending: GCC 12 warns falsely (-Wrestrict) on "[" + std::string
  out += significant(v.x) + ", " + significant(v.y) + ", " + significant(v.z) + "]";
  return out;
}

// Rotation of v by `degrees` about the unit axis (Rodrigues).
Vec3d rotate(const Vec3d& v, const Vec3d& axis, double degrees) {
  const double a = degrees * (M_PI / 180.0);
  const double c = std::cos(a), s = std::sin(a);
  return v * c + cross(axis, v) * s + axis * (dot(axis, v) * (1 - c));
}

Json vec_json(const Vec3d& v) { return Json::array({v.x, v.y, v.z}); }

std::vector<std::string> keys_of_object(const Json& object) {
  std::vector<std::string> keys;
  for (const auto& item : object.items()) keys.push_back(item.key());
  return keys;
}

std::string keys_of(const Json& object) {
  std::string out;
  for (const auto& item : object.items()) out += (out.empty() ? "" : ", ") + item.key();
  return out;
}

// "a number", "an array of 3 numbers", ...; for shape messages.
std::string shape_text(const Json& v) {
  if (v.is_number()) return "a number";
  if (v.is_boolean()) return "true or false";
  if (v.is_string()) return "a string";
  if (v.is_null()) return "null";
  if (v.is_object()) return "an object";
  bool all_numbers = std::all_of(v.begin(), v.end(), [](const Json& e) { return e.is_number(); });
  if (all_numbers) return "an array of " + std::to_string(v.size()) + " numbers";
  return "an array of " + std::to_string(v.size()) + " elements";
}

bool all_numeric(const Json& v) {
  if (v.is_number()) return true;
  if (!v.is_array()) return false;
  return std::all_of(v.begin(), v.end(), [](const Json& e) { return all_numeric(e); });
}

void flatten(const Json& v, std::vector<double>* out) {
  if (v.is_number()) {
    out->push_back(v.get<double>());
    return;
  }
  for (const Json& e : v) flatten(e, out);
}

// Pointers of the numeric leaves of v (below `pointer`), in flatten order.
void leaf_pointers(const Json& v, const std::string& pointer, std::vector<std::string>* out) {
  if (v.is_number()) {
    out->push_back(pointer);
    return;
  }
  for (size_t i = 0; i < v.size(); ++i) leaf_pointers(v[i], pointer + "/" + std::to_string(i), out);
}

// Every pointer at and below `pointer` in v (arrays only; values are never objects here).
void all_pointers(const Json& v, const std::string& pointer, std::vector<std::string>* out) {
  out->push_back(pointer);
  if (v.is_array())
    for (size_t i = 0; i < v.size(); ++i) all_pointers(v[i], pointer + "/" + std::to_string(i), out);
}

bool is_prefix_path(const std::string& a, const std::string& b) {  // a is b or an ancestor of b
  return b.size() >= a.size() && b.compare(0, a.size(), a) == 0 &&
         (b.size() == a.size() || b[a.size()] == '/');
}

Json without_timeline_keys(const Json& root) {
  Json copy = root;
  if (copy.is_object()) {
    for (const char* key : kTimelineOnlyKeys) copy.erase(key);
  }
  return copy;
}

}  // namespace

// --- the model
// -----------------------------------------------------------------------------------------------

struct Timeline::Track {
  std::string path;                // the animated JSON pointer
  std::string pointer;             // where the track is: /tracks/N
  Json base;                       // the scene's value at `path`: the shape every key value has
  bool numeric = true;             // numbers and arrays of numbers; otherwise step between whole values
  std::vector<bool> integer_leaf;  // per flattened component: the scene takes an integer there
  std::vector<std::string> leaf_offsets;  // per component, pointer suffix below `path` ("", "/0", ...)
  std::vector<std::string> key_pointers;  // /tracks/N/keys/K
  std::vector<Json> key_values;           // raw values (non-numeric tracks substitute these)
  std::optional<Curve> curve;             // numeric: the values; non-numeric: the key index
  std::string summary_interp;             // for describe()
};

struct Zoom {
  Vec3d target;
  Vec3d direction;  // unit, from the target toward the camera
  double start_distance = 1, end_distance = 1;
  int start_frame = 0, end_frame = 0;
  Ease ease;
  double distance(double frame) const {
    const double u = std::clamp((frame - start_frame) / double(end_frame - start_frame), 0.0, 1.0);
    return exponential_lerp(start_distance, end_distance, ease.apply(u));
  }
};

struct Orbit {
  Vec3d center;
  Vec3d axis;  // unit
  double start_angle = 0, end_angle = 360;
  int start_frame = 0, end_frame = 0;
  Ease ease;
  double angle(double frame) const {
    const double u = std::clamp((frame - start_frame) / double(end_frame - start_frame), 0.0, 1.0);
    const double e = ease.apply(u);
    return start_angle * (1 - e) + end_angle * e;
  }
};

struct Timeline::Rig {
  std::optional<Zoom> zoom;
  std::optional<Orbit> orbit;
};

namespace {

// Reads an "ease" value (a name or [x1, y1, x2, y2]) at `pointer`.
Ease parse_ease(const JsonDoc& doc, const std::string& pointer) {
  const Json& v = doc.root().at(Json::json_pointer(pointer));
  Ease ease;
  if (v.is_string()) {
    if (Ease::named(v.get<std::string>(), &ease)) return ease;
    throw doc.error_at(pointer, "unknown ease \"" + v.get<std::string>() + "\"",
                       "use linear, ease-in, ease-out, ease-in-out or [x1, y1, x2, y2] (a cubic-bezier)");
  }
  if (v.is_array() && v.size() == 4 &&
      std::all_of(v.begin(), v.end(), [](const Json& e) { return e.is_number(); })) {
    const double x1 = v[0].get<double>(), y1 = v[1].get<double>(), x2 = v[2].get<double>(),
                 y2 = v[3].get<double>();
    for (double c : {x1, y1, x2, y2})
      if (!std::isfinite(c)) throw doc.error_at(pointer, "cubic-bezier control points must be finite");
    if (x1 < 0 || x1 > 1 || x2 < 0 || x2 > 1)
      throw doc.error_at(pointer,
                         "cubic-bezier x1 and x2 must be in [0, 1] (got " + significant(x1) + " and " +
                             significant(x2) + ")",
                         "x is time: outside [0, 1] the curve would run backwards");
    if (y1 < -10 || y1 > 10 || y2 < -10 || y2 > 10)
      throw doc.error_at(pointer, "cubic-bezier y1 and y2 must be in [-10, 10]");
    return Ease::cubic_bezier(x1, y1, x2, y2);
  }
  throw doc.error_at(pointer, "ease must be a name or an array [x1, y1, x2, y2], got " + shape_text(v),
                     "use linear, ease-in, ease-out, ease-in-out or [0.42, 0, 0.58, 1]");
}

// Resolves `path` in the base scene; throws at `where` (the track's "path" value) naming the missing part.
const Json& resolve_path(const JsonDoc& doc, const Json& root, const std::string& path,
                         const std::string& where) {
  if (path.empty() || path[0] != '/')
    throw doc.error_at(where, "path \"" + path + "\" is not a JSON pointer",
                       "pointers start with '/', e.g. /camera/fov");
  const Json* node = &root;
  std::string walked;
  size_t start = 1;
  while (true) {
    const size_t slash = path.find('/', start);
    const std::string raw =
        path.substr(start, slash == std::string::npos ? std::string::npos : slash - start);
    std::string token;
    for (size_t i = 0; i < raw.size(); ++i) {
      if (raw[i] != '~') {
        token += raw[i];
      } else if (i + 1 < raw.size() && (raw[i + 1] == '0' || raw[i + 1] == '1')) {
        token += raw[++i] == '0' ? '~' : '/';
      } else {
        throw doc.error_at(where, "path " + path + ": '~' must be followed by 0 or 1 (~0 is '~', ~1 is '/')");
      }
    }
    const std::string here = walked.empty() ? "the scene" : walked;
    if (node->is_object()) {
      if (!node->contains(token)) {
        const std::string guess = closest_match(token, keys_of_object(*node));
        throw doc.error_at(where, "path " + path + " does not exist: " + here + " has no \"" + token + "\"",
                           guess.empty()
                               ? (node->empty() ? here + " is empty"
                                                : "it has: " + keys_of(*node) +
                                                      ". A track animates a value the scene sets; add "
                                                      "it to the scene first")
                               : "did you mean '" + guess + "'?");
      }
      node = &(*node)[token];
    } else if (node->is_array()) {
      const bool digits = !token.empty() && std::all_of(token.begin(), token.end(),
                                                        [](char c) { return c >= '0' && c <= '9'; });
      if (!digits || (token.size() > 1 && token[0] == '0'))
        throw doc.error_at(where,
                           "path " + path + ": " + here + " is an array; \"" + token + "\" is not an index",
                           "array elements are numbered from 0, e.g. " + walked + "/0");
      const size_t index = token.size() > 9 ? SIZE_MAX : std::stoul(token);
      if (index >= node->size())
        throw doc.error_at(where, "path " + path + " does not exist: " + here + " has " +
                                      std::to_string(node->size()) + " element" +
                                      (node->size() == 1 ? "" : "s") + ", no index " + token);
      node = &(*node)[index];
    } else {
      throw doc.error_at(where, "path " + path + " does not exist: " + here + " is " + shape_text(*node) +
                                    ", it has no \"" + token + "\"");
    }
    walked += "/" + raw;
    if (slash == std::string::npos) break;
    start = slash + 1;
  }
  return *node;
}

// Does the scene parser insist on an integer at this leaf? Asked of the parser itself: nudge the value by a
// fraction and see whether parse_scene objects at exactly that pointer.
bool scene_wants_integer(const JsonDoc& stripped, const std::string& leaf) {
  const Json& v = stripped.root().at(Json::json_pointer(leaf));
  if (!v.is_number_integer() && !v.is_number_unsigned()) return false;
  for (double delta : {0.5, -0.5, 0.25, -0.25}) {
    JsonDoc probe = stripped;
    probe.root().at(Json::json_pointer(leaf)) = v.get<double>() + delta;
    try {
      parse_scene(probe);
      return false;
    } catch (const Error& e) {
      if (e.pointer() != leaf) return false;
    }
  }
  return true;
}

// Checks `value` (at `where`) against the base value's shape; `path` names the scene value in messages.
void check_shape(const JsonDoc& doc, const Json& base, const Json& value, const std::string& where,
                 const std::string& path) {
  auto wrong = [&]() {
    return doc.error_at(
        where,
        "value has the wrong shape: " + path + " is " + shape_text(base) + ", this is " + shape_text(value),
        "a key's value must have the shape of the value it animates");
  };
  if (base.is_number()) {
    if (!value.is_number()) throw wrong();
    if (!std::isfinite(value.get<double>())) throw doc.error_at(where, "value must be a finite number");
  } else if (base.is_array()) {
    if (!value.is_array() || value.size() != base.size()) throw wrong();
    for (size_t i = 0; i < base.size(); ++i)
      check_shape(doc, base[i], value[i], where + "/" + std::to_string(i), path + "/" + std::to_string(i));
  } else if (base.is_boolean()) {
    if (!value.is_boolean()) throw wrong();
  } else if (base.is_string()) {
    if (!value.is_string()) throw wrong();
  } else {
    throw wrong();
  }
}

int frame_in_range(JsonReader& r, const std::string& key, int fallback, int first, int last) {
  const int frame = r.integer(key, fallback, -1000000000, 1000000000);
  if (frame < first || frame > last)
    throw r.error(key, key + " " + std::to_string(frame) + " is outside output.frames [" +
                           std::to_string(first) + ", " + std::to_string(last) + "]");
  return frame;
}

// A required key is missing: report a misspelt key first (its did-you-mean is the better message).
Error missing_key(const JsonDoc& doc, JsonReader& r, const std::vector<std::string>& known,
                  const std::string& message) {
  for (const std::string& k : known) r.accept(k);
  r.finish();
  return doc.error_at(r.pointer(), message);
}

Vec3d unit_or_throw(JsonReader& r, const std::string& key, const Vec3d& v) {
  const double len = length(v);
  if (!(len > 0) || !std::isfinite(len)) throw r.error(key, key + " must not be the zero vector");
  return v * (1 / len);
}

}  // namespace

// --- loading
// -------------------------------------------------------------------------------------------------

namespace {

// A track's keys, in frame order, checked against the track's shape and the timeline's frames; also
// fills the track's key pointers and values and the summary of its interpolations.
std::vector<Curve::Key> parse_keys(const JsonDoc& doc, Timeline::Track& track,
                                   const std::vector<std::string>& key_pointers,
                                   const std::string& track_interp_name, const Ease& track_ease, int first,
                                   int last, double fps) {
  const Json& root = doc.root();
  std::vector<Curve::Key> keys;
  std::set<std::string> interps;
  for (size_t k = 0; k < key_pointers.size(); ++k) {
    const std::string& kp = key_pointers[k];
    JsonReader kr(doc, kp, "a key");
    Curve::Key key;
    if (!kr.has("value"))
      throw missing_key(doc, kr, {"frame", "time", "value", "interp", "ease"}, "a key needs a \"value\"");
    const bool has_frame = kr.has("frame"), has_time = kr.has("time");
    if (has_frame == has_time)
      throw doc.error_at(kp, has_frame ? "a key has either \"frame\" or \"time\", not both"
                                       : "a key needs \"frame\" (a frame number) or \"time\" (seconds)");
    if (has_frame) {
      key.frame = kr.integer("frame", 0, -1000000000, 1000000000);
    } else {
      const double seconds = kr.number("time", 0, -1e9, 1e9);
      key.frame = seconds * fps;
      // time * fps lands a hair off an integer (0.1 * 30); such a key means that frame.
      if (std::fabs(key.frame - std::round(key.frame)) < 1e-6) key.frame = std::round(key.frame);
    }
    const std::string frame_key = has_frame ? "frame" : "time";
    if (key.frame < first || key.frame > last)
      throw kr.error(
          frame_key,
          "key " + frame_key + " " +
              (has_frame ? std::to_string(static_cast<long long>(key.frame))
                         : significant(key.frame / fps) + " s (frame " + significant(key.frame) + ")") +
              " is outside output.frames [" + std::to_string(first) + ", " + std::to_string(last) + "]",
          "keys must lie inside the frames the timeline renders");
    if (!keys.empty() && !(key.frame > keys.back().frame))
      throw kr.error(frame_key,
                     "key frames must increase: frame " + significant(key.frame) +
                         " does not come after frame " + significant(keys.back().frame) + " (" +
                         key_pointers[k - 1] + ")",
                     "list the keys of a track in frame order, each frame once");
    kr.accept("value");
    const Json& value = root.at(Json::json_pointer(kp + "/value"));
    check_shape(doc, track.base, value, kp + "/value", track.path);
    const std::string interp_name =
        kr.choice("interp", track_interp_name, {"step", "linear", "smooth", "smooth_clamped", "exponential"});
    parse_interp(interp_name, &key.interp);
    if (!track.numeric && key.interp != Interp::kStep)
      throw kr.error("interp", track.path + " is " + shape_text(track.base) + ": it can only step",
                     "use \"interp\": \"step\"");
    key.ease = track_ease;
    if (kr.has("ease")) {
      kr.accept("ease");
      key.ease = parse_ease(doc, kp + "/ease");
    }
    kr.finish();
    if (track.numeric) {
      flatten(value, &key.value);
    } else {
      key.value = {static_cast<double>(k)};
    }
    if (k + 1 < key_pointers.size())
      interps.insert(interp_name + (key.ease.is_linear() ? "" : ", " + key.ease.name));
    track.key_pointers.push_back(kp);
    track.key_values.push_back(value);
    keys.push_back(std::move(key));
  }
  if (interps.empty()) interps.insert("constant");
  for (const auto& s : interps) track.summary_interp += (track.summary_interp.empty() ? "" : "; ") + s;
  return keys;
}

// A numeric track's components: which take integers (the scene's own type there), and key values that
// integer components or exponential interpolation cannot take.
void check_numeric_keys(const JsonDoc& doc, const JsonDoc& stripped, Timeline::Track& track,
                        const std::vector<Curve::Key>& keys) {
  std::vector<std::string> leaves;
  leaf_pointers(track.base, track.path, &leaves);
  for (const std::string& leaf : leaves) {
    track.leaf_offsets.push_back(leaf.substr(track.path.size()));
    track.integer_leaf.push_back(scene_wants_integer(stripped, leaf));
  }
  for (size_t k = 0; k < keys.size(); ++k) {
    for (size_t c = 0; c < leaves.size(); ++c) {
      const double v = keys[k].value[c];
      const std::string vp = track.key_pointers[k] + "/value" + track.leaf_offsets[c];
      if (track.integer_leaf[c] && v != std::round(v))
        throw doc.error_at(vp, leaves[c] + " takes an integer; " + significant(v) + " is not one",
                           "integer values are interpolated and rounded to the nearest integer per frame");
      if (k + 1 < keys.size() && keys[k].interp == Interp::kExponential) {
        const double next = keys[k + 1].value[c];
        if (v == 0 || next == 0 || (v < 0) != (next < 0))
          throw doc.error_at(vp,
                             "exponential interpolation needs non-zero values of one sign; " + leaves[c] +
                                 " goes from " + significant(v) + " to " + significant(next) +
                                 " between frames " + significant(keys[k].frame) + " and " +
                                 significant(keys[k + 1].frame),
                             "use \"linear\" or \"smooth\" for values that reach or cross zero");
      }
    }
  }
}

}  // namespace

// "version": 1, which a file with tracks, a zoom or an orbit must state.
void Timeline::check_version() const {
  const Json& root = doc_.root();
  bool animated = false;
  for (const char* key : kTimelineOnlyKeys) animated = animated || root.contains(key);
  if (root.contains("version")) {
    const Json& v = root["version"];
    if (!v.is_number_integer() && !v.is_number_unsigned())
      throw doc_.error_at("/version", "version must be the integer 1, got " + shape_text(v));
    if (v.get<long long>() != 1)
      throw doc_.error_at("/version", "unsupported timeline version " + std::to_string(v.get<long long>()),
                          "this bulbfarm reads version 1");
  } else if (animated) {
    throw doc_.error_at("", "a timeline with tracks, zoom or orbit needs \"version\": 1",
                        "add \"version\": 1 at the top of the file");
  }
}

Timeline::Timeline(JsonDoc doc) : doc_(std::move(doc)) {
  const Json& root = doc_.root();
  if (!root.is_object()) throw doc_.error_at("", "a timeline must be a JSON object, got " + shape_text(root));
  check_version();

  // The file as a plain scene: validates everything static and gives the frame range and the defaults.
  const JsonDoc stripped = doc_.with_root(without_timeline_keys(root));
  base_ = parse_scene(stripped);
  first_ = base_.output.first_frame;
  last_ = base_.output.last_frame;
  fps_ = base_.output.fps;

  JsonReader top(doc_, "", "a timeline");
  if (root.contains("tracks"))
    for (const std::string& pointer : top.array("tracks")) tracks_.push_back(parse_track(pointer, stripped));
  auto rig = std::make_shared<Rig>();
  if (auto zoom = top.object("zoom", "the zoom")) parse_zoom(*zoom, rig.get());
  if (auto orbit = top.object("orbit", "the orbit")) parse_orbit(*orbit, rig.get());
  if (rig->zoom || rig->orbit) rig_ = rig;
}

// One track at `tp` (/tracks/N): its path into the scene, its interpolation and its keys.
std::shared_ptr<const Timeline::Track> Timeline::parse_track(const std::string& tp,
                                                             const JsonDoc& stripped) const {
  const Json& root = doc_.root();
  JsonReader tr(doc_, tp, "a track");
  auto track = std::make_shared<Track>();
  track->pointer = tp;
  if (!tr.has("path"))
    throw missing_key(doc_, tr, {"path", "interp", "ease", "keys"},
                      "a track needs a \"path\" (a JSON pointer such as /camera/fov)");
  if (!tr.has("keys"))
    throw missing_key(doc_, tr, {"path", "interp", "ease", "keys"},
                      "a track needs \"keys\": [{\"frame\", \"value\"}, ...]");
  track->path = tr.string("path", "");
  const std::string where = tp + "/path";
  for (const char* reserved : {"/output", "/version", "/tracks", "/zoom", "/orbit"}) {
    if (is_prefix_path(reserved, track->path))
      throw doc_.error_at(where, std::string(reserved + 1) + " cannot be animated",
                          std::string(reserved) == "/output"
                              ? "output settings (size, samples, fps, frames) are the same for every frame"
                              : "tracks animate scene values");
  }
  if (track->path.empty() || track->path == "/")
    throw doc_.error_at(where, "a track cannot animate the whole scene", "name one value, e.g. /camera/fov");
  track->base = resolve_path(doc_, root, track->path, where);
  if (track->base.is_object() || track->base.is_null() ||
      (track->base.is_array() && !all_numeric(track->base)))
    throw doc_.error_at(where,
                        track->path + " is " + shape_text(track->base) + "; a track animates a number, " +
                            "a vector or colour, true/false or a string",
                        track->base.is_object() ? "animate one of its members: " + keys_of(track->base) : "");
  for (const auto& other : tracks_) {
    if (is_prefix_path(other->path, track->path) || is_prefix_path(track->path, other->path))
      throw doc_.error_at(
          where,
          track->path + " is already animated by the track at " + other->pointer + " (" + other->path + ")",
          "use one track per value");
  }
  track->numeric = all_numeric(track->base);

  const std::string track_interp_name =
      tr.choice("interp", track->numeric ? "linear" : "step",
                {"step", "linear", "smooth", "smooth_clamped", "exponential"});
  Ease track_ease;
  if (tr.has("ease")) {
    tr.accept("ease");
    track_ease = parse_ease(doc_, tp + "/ease");
  }
  const std::vector<std::string> key_pointers = tr.array("keys", 1);
  tr.finish();
  if (!track->numeric && track_interp_name != "step")
    throw doc_.error_at(tp + "/interp",
                        track->path + " is " + shape_text(track->base) + ": it can only step from key to key",
                        "use \"interp\": \"step\"");

  std::vector<Curve::Key> keys =
      parse_keys(doc_, *track, key_pointers, track_interp_name, track_ease, first_, last_, fps_);
  if (track->numeric) check_numeric_keys(doc_, stripped, *track, keys);
  track->curve.emplace(std::move(keys));
  return track;
}

// The zoom rig: the camera flies along `direction` toward `target`, its distance eased exponentially.
void Timeline::parse_zoom(JsonReader& zr, Rig* rig) const {
  auto camera_track = [&](const std::string& member) -> const Track* {
    for (const auto& t : tracks_)
      if (is_prefix_path("/camera/" + member, t->path) || is_prefix_path(t->path, "/camera/" + member))
        return t.get();
    return nullptr;
  };
  Zoom zoom;
  const std::vector<std::string> kZoomKeys = {"target",       "target_pixel", "direction", "start_distance",
                                              "end_distance", "start_frame",  "end_frame", "ease"};
  if (!zr.has("target") && !zr.has("target_pixel"))
    throw missing_key(doc_, zr, kZoomKeys,
                      "the zoom needs a \"target\" point [x, y, z] or a \"target_pixel\" [x, y]");
  if (zr.has("target") && zr.has("target_pixel"))
    throw zr.error("target_pixel", "the zoom has both a target and a target_pixel", "give one of them");
  if (!zr.has("end_distance")) throw missing_key(doc_, zr, kZoomKeys, "the zoom needs an \"end_distance\"");
  zoom.start_frame = frame_in_range(zr, "start_frame", first_, first_, last_);
  zoom.end_frame = frame_in_range(zr, "end_frame", last_, first_, last_);
  if (zr.has("target_pixel"))
    zoom.target = target_of_pixel(zr, zoom.start_frame);
  else
    zoom.target = zr.vec3("target", {});
  if (zr.has("direction")) {
    zoom.direction = unit_or_throw(zr, "direction", zr.vec3("direction", {}));
  } else {
    const Vec3d away = base_.camera.position - zoom.target;
    if (!(length(away) > 0))
      throw doc_.error_at("/zoom/target",
                          "the zoom target is the camera position: no direction to zoom along",
                          "move the camera or give \"direction\" (from the target toward the camera)");
    zoom.direction = away * (1 / length(away));
  }
  const double camera_distance = length(base_.camera.position - zoom.target);
  zoom.start_distance = zr.positive("start_distance", camera_distance > 0 ? camera_distance : 1);
  zoom.end_distance = zr.positive("end_distance", 1);
  if (zoom.end_frame <= zoom.start_frame)
    throw zr.error("end_frame", "the zoom's end_frame must come after its start_frame (" +
                                    std::to_string(zoom.start_frame) + ")");
  if (zr.has("ease")) {
    zr.accept("ease");
    zoom.ease = parse_ease(doc_, "/zoom/ease");
  }
  zr.finish();
  for (const char* member : {"position", "target"}) {
    if (const Track* t = camera_track(member))
      throw doc_.error_at(
          t->pointer + "/path",
          "the zoom drives /camera/" + std::string(member) + "; this track animates " + t->path + " as well",
          "remove the track, or the zoom and key the camera yourself");
  }
  rig->zoom = zoom;
}

// The orbit rig: the camera turns about `axis` through `center` (by default the zoom's target).
void Timeline::parse_orbit(JsonReader& orr, Rig* rig) const {
  Orbit orbit;
  orbit.center = orr.vec3("center", rig->zoom ? rig->zoom->target : base_.camera.target);
  orbit.axis = unit_or_throw(orr, "axis", orr.vec3("axis", {0, 1, 0}));
  orbit.start_angle = orr.number("start_angle", 0, -1e6, 1e6);
  orbit.end_angle = orr.number("end_angle", 360, -1e6, 1e6);
  orbit.start_frame = frame_in_range(orr, "start_frame", first_, first_, last_);
  orbit.end_frame = frame_in_range(orr, "end_frame", last_, first_, last_);
  if (orbit.end_frame <= orbit.start_frame)
    throw orr.error("end_frame", "the orbit's end_frame must come after its start_frame (" +
                                     std::to_string(orbit.start_frame) + ")");
  if (orr.has("ease")) {
    orr.accept("ease");
    orbit.ease = parse_ease(doc_, "/orbit/ease");
  }
  orr.finish();
  rig->orbit = orbit;
}

// zoom.target_pixel [x, y]: the point where the ray through the centre of that pixel meets the surface, in
// the frame `frame` as the scene and its tracks give it (before the zoom moves the camera: the zoom needs
// the target to place the camera, so it cannot be part of the view the pixel is picked in).
Vec3d Timeline::target_of_pixel(JsonReader& zoom, int frame) const {
  const auto [x, y] = zoom.int_pair("target_pixel", {0, 0});
  const Scene scene = evaluate(frame);
  const std::string pointer = zoom.pointer() + "/target_pixel";
  if (x < 0 || x >= scene.output.width || y < 0 || y >= scene.output.height)
    throw doc_.error_at(pointer,
                        "pixel [" + std::to_string(x) + ", " + std::to_string(y) + "] is outside the " +
                            std::to_string(scene.output.width) + "x" + std::to_string(scene.output.height) +
                            " frame",
                        "pixels count from [0, 0] at the top left");
  const Vec3d dir = pixel_direction(scene, x + 0.5, y + 0.5);
  // Aimed at the surface as the zoom's last frame resolves it (its pixel footprint at end_distance).
  const double end_distance = zoom.positive("end_distance", 1);
  const std::optional<double> t =
      cast_ray(scene, scene.camera.position, dir, epsilon_at(scene, end_distance));
  if (!t)
    throw doc_.error_at(pointer,
                        "the ray through pixel [" + std::to_string(x) + ", " + std::to_string(y) +
                            "] of frame " + std::to_string(frame) + " meets no surface",
                        "pick a pixel on the fractal (render the frame and look), or give \"target\"");
  return scene.camera.position + dir * *t;
}

Timeline Timeline::load(const std::string& path, const TimelineOptions& options) {
  Timeline t(JsonDoc::parse_file(path));
  t.validate_frames(options);
  return t;
}

Timeline Timeline::from_text(const std::string& text, const std::string& file_name,
                             const TimelineOptions& options) {
  Timeline t(JsonDoc::parse_text(text, file_name));
  t.validate_frames(options);
  return t;
}

// --- evaluation
// ----------------------------------------------------------------------------------------------

JsonDoc Timeline::evaluate_doc(int frame) const {
  JsonDoc out = doc_.with_root(without_timeline_keys(doc_.root()));
  Json& root = out.root();
  const std::string at_frame = " at frame " + std::to_string(frame);

  for (const auto& track : tracks_) {
    size_t segment = 0;
    const std::vector<double> flat = track->curve->evaluate(frame, &segment);
    const std::string& source = track->key_pointers[segment];
    Json value;
    if (!track->numeric) {
      value = track->key_values[static_cast<size_t>(flat[0])];
    } else {
      value = track->base;
      for (size_t c = 0; c < flat.size(); ++c) {
        const std::string& offset = track->leaf_offsets[c];
        if (!std::isfinite(flat[c]))
          throw doc_.error_at(source + "/value" + offset,
                              track->path + offset + " evaluates to " + significant(flat[c]) + at_frame,
                              "the keys' values are too large to interpolate");
        Json& leaf = offset.empty() ? value : value.at(Json::json_pointer(offset));
        if (track->integer_leaf[c]) {
          leaf = static_cast<long long>(std::llround(std::clamp(flat[c], -9e18, 9e18)));
        } else {
          leaf = flat[c];
        }
      }
    }
    root.at(Json::json_pointer(track->path)) = value;
    // Messages about the substituted value point at the key that produced it.
    std::vector<std::string> pointers;
    all_pointers(value, "", &pointers);
    for (const std::string& p : pointers) out.set_source(track->path + p, source + "/value" + p);
  }

  if (rig_) {
    if (!root.contains("camera")) {
      root["camera"] = Json::object();
    }
    Json& camera = root["camera"];
    auto current = [&](const char* member, const Vec3d& fallback) {
      if (!camera.contains(member)) return fallback;
      const Json& v = camera[member];
      return Vec3d{v.at(0).get<double>(), v.at(1).get<double>(), v.at(2).get<double>()};
    };
    Vec3d position = current("position", base_.camera.position);
    Vec3d target = current("target", base_.camera.target);
    Vec3d up = current("up", base_.camera.up);
    if (rig_->zoom) {
      const Zoom& zoom = *rig_->zoom;
      target = zoom.target;
      position = zoom.target + zoom.direction * zoom.distance(frame);
      for (const char* member : {"position", "target"})
        out.set_source(std::string("/camera/") + member, "/zoom");
    }
    if (rig_->orbit) {
      const Orbit& orbit = *rig_->orbit;
      const double angle = orbit.angle(frame);
      position = orbit.center + rotate(position - orbit.center, orbit.axis, angle);
      target = orbit.center + rotate(target - orbit.center, orbit.axis, angle);
      up = rotate(up, orbit.axis, angle);
      for (const char* member : {"position", "target", "up"})
        out.set_source(std::string("/camera/") + member, "/orbit");
    }
    for (const Vec3d* v : {&position, &target, &up})
      if (!std::isfinite(v->x) || !std::isfinite(v->y) || !std::isfinite(v->z))
        throw doc_.error_at(rig_->zoom ? "/zoom" : "/orbit",
                            "the camera evaluates to " + vec_text(*v) + at_frame);
    camera["position"] = vec_json(position);
    camera["target"] = vec_json(target);
    camera["up"] = vec_json(up);
    // A zoom's shadows come from what is near the surface in view, not from the whole fractal: the
    // structure far outside the frame would otherwise shadow every deep frame (and cost most of its time).
    if (rig_->zoom) {
      Json& render = root["render"];
      if (render.is_null()) render = Json::object();
      if (render.is_object() && !render.contains("shadow_reach"))
        render["shadow_reach"] = Json{{"relative", kZoomShadowReach}};
    }
  }
  return out;
}

Json Timeline::evaluate_json(int frame) const { return evaluate_doc(frame).root(); }

Scene Timeline::evaluate(int frame) const { return parse_frame(evaluate_doc(frame), frame); }

Scene Timeline::evaluate_edited(int frame, const std::function<void(Json&)>& edit, Json* json) const {
  JsonDoc doc = evaluate_doc(frame);
  edit(doc.root());
  if (json) *json = doc.root();
  return parse_frame(doc, frame);
}

Scene Timeline::parse_frame(const JsonDoc& doc, int frame) const {
  Scene scene;
  try {
    scene = parse_scene(doc);
  } catch (const Error& e) {
    if (tracks_.empty() && !rig_) throw;
    // A value that is fine at the keys can leave its range in between (a smooth overshoot): say when.
    std::string message = std::string(e.what()) + " (at frame " + std::to_string(frame);
    for (const auto& t : tracks_)
      if (is_prefix_path(t->path, e.pointer())) message += ", animated by the track at " + t->pointer;
    message += ")";
    throw Error::at(e.where(), e.pointer(), message, e.hint());
  }
  return scene;
}

void Timeline::validate_frames(const TimelineOptions& options) const {
  std::set<int> frames;
  const long long count = static_cast<long long>(last_) - first_ + 1;
  const int budget = std::max(2, options.max_validated_frames);
  if (count <= budget) {
    for (int f = first_; f <= last_; ++f) frames.insert(f);
  } else {
    for (int i = 0; i < budget; ++i) frames.insert(first_ + static_cast<int>((count - 1) * i / (budget - 1)));
    for (const auto& t : tracks_)
      for (const auto& k : t->curve->keys()) frames.insert(static_cast<int>(std::floor(k.frame)));
  }
  if (tracks_.empty() && !rig_) frames = {first_};  // every frame is the same scene

  std::optional<Vec3d> previous_right;
  int previous_frame = first_;
  for (int f : frames) {
    const Scene scene = evaluate(f);
    const Vec3d forward = scene.camera.target - scene.camera.position;
    Vec3d right = cross(forward, scene.camera.up) * (1 / length(cross(forward, scene.camera.up)));
    // An orbit turns the whole rig, up included, so it never flips the camera, however fast it turns:
    // compare the camera as it was before the orbit's turn (an orbit of 720 degrees in 3 frames is legal).
    if (rig_ && rig_->orbit) right = rotate(right, rig_->orbit->axis, -rig_->orbit->angle(f));
    if (previous_right && f == previous_frame + 1 && dot(*previous_right, right) < 0) {
      std::string pointer = "/camera";
      for (const auto& t : tracks_)
        if (is_prefix_path("/camera", t->path)) {
          pointer = t->pointer;
          break;
        }
      throw doc_.error_at(pointer,
                          "the camera flips between frames " + std::to_string(previous_frame) + " and " +
                              std::to_string(f) + ": its view direction passes its up vector",
                          "animate /camera/up with the position, or use \"orbit\", which turns the up vector "
                          "with the camera");
    }
    previous_right = right;
    previous_frame = f;
  }
}

std::vector<double> Timeline::track_value(const std::string& path, double frame) const {
  for (const auto& t : tracks_)
    if (t->path == path) return t->curve->evaluate(frame);
  throw std::out_of_range("no track animates " + path);
}

// --- reporting
// -----------------------------------------------------------------------------------------------

std::string Timeline::describe() const {
  std::string out = describe_scene(evaluate(first_));
  if (tracks_.empty() && !rig_) return out + "animation: none (a still scene)\n";
  out +=
      "animation: version 1 (camera, objects and lights above are at frame " + std::to_string(first_) + ")\n";
  out += "tracks (" + std::to_string(tracks_.size()) + "):\n";
  for (const auto& t : tracks_) {
    const auto& keys = t->curve->keys();
    out += "  " + t->path + ": " + std::to_string(keys.size()) + " key" + (keys.size() == 1 ? "" : "s") +
           ", frames " + significant(keys.front().frame) + "-" + significant(keys.back().frame) + ", " +
           t->summary_interp + "\n";
  }
  if (rig_ && rig_->zoom) {
    const Zoom& z = *rig_->zoom;
    out += "zoom: toward " + vec_text(z.target) + ", distance " + significant(z.start_distance) + " -> " +
           significant(z.end_distance) + " (" + significant(z.end_distance / z.start_distance) +
           " of the start) over frames " + std::to_string(z.start_frame) + "-" + std::to_string(z.end_frame) +
           ", log-linear" + (z.ease.is_linear() ? "" : ", " + z.ease.name) + "\n";
  }
  if (rig_ && rig_->orbit) {
    const Orbit& o = *rig_->orbit;
    out += "orbit: about " + vec_text(o.center) + " axis " + vec_text(o.axis) + ", " +
           significant(o.start_angle) + " -> " + significant(o.end_angle) + " degrees over frames " +
           std::to_string(o.start_frame) + "-" + std::to_string(o.end_frame) +
           (o.ease.is_linear() ? "" : ", " + o.ease.name) + "\n";
  }
  return out;
}

std::string Timeline::content_hash() const { return json_sha1(doc_.root()); }

}  // namespace bulbfarm
