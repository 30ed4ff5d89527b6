// JSON -> Scene. Every field goes through JsonReader, so type, range and finiteness checks and the
// "unknown field" check (with did-you-mean) are uniform; cross-field rules (camera, CSG, frames) are here.
#include "renderer/scene/scene_json.h"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <utility>

#include "base/format.h"
#include "base/sha1.h"
#include "renderer/scene/limits.h"

namespace bulbfarm {

const char* const kTimelineKeys[] = {"version", "tracks", "zoom", "orbit", nullptr};

namespace {

// Appended piecewise: `"(" + std::string&&` trips GCC 12's false -Wrestrict (PR 105329).
std::string vec(const Vec3d& v) {
  std::string out("(");
  out += shortest(v.x);
  out += ", ";
  out += shortest(v.y);
  out += ", ";
  out += shortest(v.z);
  out += ")";
  return out;
}

// ---- shapes: the analytic shapes by their kType, the fractals by the formula library (fractal.h).

bool parse_shape(const std::string& type, JsonReader& r, ShapeParams& out) {
  if (type == Sphere::kType) {
    out = Sphere::parse(r);
  } else if (type == Box::kType) {
    out = Box::parse(r);
  } else if (is_fractal_type(type)) {
    out = parse_fractal(type, r);
  } else {
    return false;
  }
  return true;
}

struct CsgKind {
  const char* type;
  CsgOp op;
  size_t min_children;
};
constexpr CsgKind kCsgKinds[] = {{"union", CsgOp::kUnion, 1},
                                 {"intersection", CsgOp::kIntersection, 2},
                                 {"difference", CsgOp::kDifference, 2},
                                 {"smooth_union", CsgOp::kSmoothUnion, 1}};

std::vector<std::string> all_object_types() {
  std::vector<std::string> types = {Sphere::kType, Box::kType};
  for (const std::string& t : fractal_types()) types.push_back(t);
  for (const CsgKind& k : kCsgKinds) types.push_back(k.type);
  return types;
}

std::string join(const std::vector<std::string>& items) {
  std::string out;
  for (size_t i = 0; i < items.size(); ++i) out += (i ? ", " : "") + items[i];
  return out;
}

// ---- lengths (scene.h: Length)

struct LengthUnitName {
  const char* key;
  Length::Unit unit;
};
constexpr LengthUnitName kLengthUnits[] = {{"world", Length::Unit::kWorld},
                                           {"relative", Length::Unit::kRelative},
                                           {"pixels", Length::Unit::kPixels},
                                           {"hit", Length::Unit::kHit}};

// Which units a field takes: a per-frame field (fog, falloff, max_distance) needs one length for the whole
// frame, so the per-pixel units are refused there.
enum class LengthKind { kPerFrame, kAny };

// A bare positive number (in `bare` units) or {"UNIT": positive number} with exactly one unit.
Length parse_length(JsonReader& r, const std::string& key, Length fallback, Length::Unit bare,
                    LengthKind kind) {
  const std::string units = kind == LengthKind::kAny ? "\"world\", \"relative\", \"pixels\" or \"hit\""
                                                     : "\"world\" or \"relative\"";
  if (!r.is_object(key)) return {bare, r.positive(key, fallback.value)};
  auto obj = r.object(key, "a length");
  std::optional<Length> out;
  for (const LengthUnitName& u : kLengthUnits) {
    obj->accept(u.key);  // every unit is a known key, for finish()'s did-you-mean
    if (!obj->has(u.key)) continue;
    const bool allowed =
        kind == LengthKind::kAny || u.unit == Length::Unit::kWorld || u.unit == Length::Unit::kRelative;
    if (!allowed)
      throw obj->error(u.key,
                       "'" + key + "' needs one length for the whole frame; '" + u.key + "' varies per pixel",
                       "give it as " + units);
    if (out)
      throw obj->error(u.key, "a length has one unit; this one has two",
                       "give it as {\"UNIT\": value}, UNIT one of " + units);
    out = Length{u.unit, obj->positive(u.key, 1)};
  }
  obj->finish();
  if (!out) throw r.error(key, "a length needs a unit", "give it as {\"UNIT\": value}, UNIT one of " + units);
  return *out;
}

// ---- objects

Transform parse_transform(JsonReader& parent) {
  Transform t;
  if (auto r = parent.object("transform", "a transform")) {
    t.position = r->vec3("position", t.position);
    t.rotation = r->vec3("rotation", t.rotation);
    t.scale = r->positive("scale", t.scale);
    r->finish();
  }
  return t;
}

// A CSG node's material is the default for its children; each child may override any field.
Material parse_material(JsonReader& parent, const Material& inherited) {
  Material m = inherited;
  if (auto r = parent.object("material", "a material")) {
    m.color = r->color("color", m.color);
    if (r->has("palette")) {
      m.palette = r->colors("palette");
      if (m.palette.empty())
        throw r->error("palette", "palette must not be empty", "leave it out to use \"color\"");
    }
    r->accept("palette");
    m.trap_scale = r->positive("trap_scale", m.trap_scale);
    m.diffuse = r->number("diffuse", m.diffuse, 0);
    m.ks = r->number("ks", m.ks, 0);
    m.shininess = r->positive("shininess", m.shininess);
    if (r->has("interior_palette")) {
      m.interior_palette = r->colors("interior_palette");
      if (m.interior_palette.empty())
        throw r->error("interior_palette", "interior_palette must not be empty",
                       "give one colour per period, e.g. [[0.9, 0.5, 0.2], [0.2, 0.5, 0.9]]");
    }
    r->finish();
  }
  return m;
}

// `depth`: 0 at the top level.
Object parse_node(const JsonDoc& doc, const std::string& pointer, const Material& inherited, int depth) {
  if (depth >= kMaxCsgNesting)
    throw doc.error_at(pointer,
                       "this object is nested " + std::to_string(depth + 1) + " levels deep; at most " +
                           std::to_string(kMaxCsgNesting) + " are supported",
                       "a union takes any number of objects: flatten nested unions into one");
  JsonReader r(doc, pointer, "a scene object");
  const std::vector<std::string> types = all_object_types();
  if (!r.has("type"))
    throw doc.error_at(pointer, "missing field 'type'", "the object types are: " + join(types));
  Object object;
  object.type = r.string("type", "");
  object.transform = parse_transform(r);
  object.material = parse_material(r, inherited);

  for (const CsgKind& kind : kCsgKinds) {
    if (object.type != kind.type) continue;
    Csg csg;
    csg.op = kind.op;
    if (kind.op == CsgOp::kSmoothUnion) csg.smoothness = r.positive("smoothness", csg.smoothness);
    if (!r.has("objects"))
      throw doc.error_at(pointer, "this " + object.type + " needs \"objects\": an array of its operands");
    const std::vector<std::string> children = r.array("objects");
    if (children.size() < kind.min_children) {
      const std::string why = kind.op == CsgOp::kDifference ? " (the first minus the others)" : "";
      throw r.error("objects", "this " + object.type + " needs at least " +
                                   std::to_string(kind.min_children) +
                                   (kind.min_children == 1 ? " object" : " objects") + why + ", got " +
                                   std::to_string(children.size()));
    }
    for (const std::string& child : children)
      csg.children.push_back(parse_node(doc, child, object.material, depth + 1));
    r.finish();
    object.node = std::move(csg);
    return object;
  }

  if (!is_fractal_type(object.type) && r.has("interior"))
    throw r.error("interior", "a " + object.type + " has no inside to draw: interior applies to fractals",
                  "the formulas that have an interior: " + interior_formula_list());
  ShapeParams shape;
  if (!parse_shape(object.type, r, shape)) {
    throw r.error("type", "unknown object type '" + object.type + "'",
                  suggestion_hint(object.type, types, "the object types are"));
  }
  // An interior palette colours a fractal's cut faces (its clip's, a difference's) by its cycles: it
  // needs a formula that has them (one named on this object; one inherited from a CSG node is for the
  // fractals below it that have cycles).
  if (auto material = r.is_object("material") ? r.object("material") : std::nullopt;
      material && material->has("interior_palette")) {
    const auto* f = std::get_if<Fractal>(&shape);
    if (!f || f->interior_power <= 0)
      throw material->error("interior_palette",
                            "a " + object.type + " has no cycles to colour its cut face by",
                            "the formulas that have them: " + interior_formula_list());
  }
  r.finish();
  object.node = std::move(shape);
  return object;
}

// ---- the rest of the scene

// ---- output options

constexpr std::pair<const char*, ExrCompression> kCompressions[] = {
    {"none", ExrCompression::kNone}, {"rle", ExrCompression::kRle},  {"zips", ExrCompression::kZips},
    {"zip", ExrCompression::kZip},   {"piz", ExrCompression::kPiz},  {"b44a", ExrCompression::kB44a},
    {"dwaa", ExrCompression::kDwaa}, {"dwab", ExrCompression::kDwab}};
constexpr std::pair<const char*, PassStorage> kStorages[] = {
    {"auto", PassStorage::kAuto}, {"half", PassStorage::kHalf}, {"float", PassStorage::kFloat}};

// Beyond this DWA quantises so coarsely that the picture is gone; a typo, not a choice.
constexpr double kMaxDwaLevel = 10000;

ExrSettings parse_exr(JsonReader& output, ExrSettings exr) {
  auto r = output.object("exr", "the EXR settings");
  if (!r) return exr;
  const std::string name = r->choice("compression", compression_name(exr.compression),
                                     {"none", "rle", "zips", "zip", "piz", "b44a", "dwaa", "dwab"});
  for (const auto& [known, value] : kCompressions)
    if (name == known) exr.compression = value;
  exr.compression_given = r->has("compression");
  if (r->has("level")) {
    const bool zlib = exr.compression == ExrCompression::kZip || exr.compression == ExrCompression::kZips;
    const bool dwa = exr.compression == ExrCompression::kDwaa || exr.compression == ExrCompression::kDwab;
    if (zlib) {
      exr.level = r->integer("level", 0, 1, 9);
    } else if (dwa) {
      exr.level = r->positive("level", 0);
      if (exr.level > kMaxDwaLevel)
        throw r->error(
            "level", "a DWA level must be at most " + shortest(kMaxDwaLevel) + ", got " + shortest(exr.level),
            "OpenEXR's default is 45; larger levels are smaller files and coarser pixels");
    } else {
      throw r->error("level", "compression '" + name + "' has no level",
                     "zip and zips take a zlib level 1-9, dwaa and dwab a DWA level > 0; remove \"level\"");
    }
  }
  r->finish();
  return exr;
}

// The presets of output.passes: "beauty" R, G, B, A alone; "compositing" with Z, N and the interior pass;
// "all" every pass (bulbfarm 0.3's default).
constexpr std::pair<const char*, PassSet> kPassPresets[] = {
    {"beauty",
     {PassStorage::kOff, PassStorage::kOff, PassStorage::kOff, PassStorage::kOff, PassStorage::kOff}},
    {"compositing",
     {PassStorage::kAuto, PassStorage::kAuto, PassStorage::kOff, PassStorage::kOff, PassStorage::kAuto}},
    {"all", kAllPasses}};

// output.passes: a preset's name, an array of pass names (each stored "auto"), or an object from pass name
// to storage. Passes not named are not written; R, G, B, A always are.
void parse_passes(JsonReader& output, ExrSettings& exr) {
  if (!output.has("passes")) return;
  exr.passes_given = true;
  const std::string pointer = output.pointer() + "/passes";
  const Json& passes = output.doc().root().at(Json::json_pointer(pointer));
  if (!passes.is_string() && !passes.is_array() && !passes.is_object())
    throw output.doc().error_at(pointer, "expected a preset name, an array of pass names or an object",
                                "e.g. \"passes\": \"compositing\", [\"Z\", \"N\"] or {\"Z\": \"half\"}");
  if (passes.is_string()) {
    const std::string preset = output.choice("passes", "", {"beauty", "compositing", "all"});
    for (const auto& [name, storages] : kPassPresets)
      if (preset == name) exr.passes = storages;
    return;
  }
  const std::vector<std::string> names(std::begin(kPassNames), std::end(kPassNames));
  const auto pass_index = [&](const std::string& at, const std::string& name, bool at_key) {
    for (int p = 0; p < kPassCount; ++p)
      if (name == kPassNames[p]) return p;
    const std::string message = "unknown pass '" + name + "'";
    const std::string hint =
        suggestion_hint(name, names, "the passes are") +
        " (R, G, B and A are always written; presets: \"beauty\", \"compositing\", \"all\")";
    if (at_key) throw Error::at(output.doc().key_location(at), at, message, hint);
    throw output.doc().error_at(at, message, hint);
  };
  for (PassStorage& storage : exr.passes) storage = PassStorage::kOff;
  if (!output.is_object("passes")) {
    for (const std::string& item : output.array("passes")) {
      const Json& v = output.doc().root().at(Json::json_pointer(item));
      if (!v.is_string()) throw output.doc().error_at(item, "expected a pass name (a string)");
      PassStorage& storage = exr.passes[pass_index(item, v.get<std::string>(), false)];
      if (storage != PassStorage::kOff)
        throw output.doc().error_at(item, "pass '" + v.get<std::string>() + "' is listed twice");
      storage = PassStorage::kAuto;
    }
    return;
  }
  auto r = output.object("passes", "the passes");
  for (const auto& item : passes.items()) {
    const int p = pass_index(r->pointer() + "/" + pointer_token(item.key()), item.key(), true);
    const std::string storage = r->choice(item.key(), "auto", {"auto", "half", "float"});
    for (const auto& [known, value] : kStorages)
      if (storage == known) exr.passes[p] = value;
  }
  r->finish();
}

OutputSettings parse_output(JsonReader& top) {
  OutputSettings o;
  auto r = top.object("output", "the output settings");
  if (!r) return o;
  o.width = r->integer("width", o.width, 1, kMaxImageSide);
  o.height = r->integer("height", o.height, 1, kMaxImageSide);
  o.samples = r->integer("samples", o.samples, 1, kMaxSamples);
  o.fps = r->positive("fps", o.fps);
  const auto [first, last] = r->int_pair("frames", {o.first_frame, o.last_frame});
  if (first < 0) throw r->doc().error_at(r->pointer() + "/frames/0", "the first frame must be >= 0");
  for (const auto& [frame, index] : {std::pair{first, "0"}, std::pair{last, "1"}})
    if (frame > kMaxFrameNumber)
      throw r->doc().error_at(
          r->pointer() + "/frames/" + index,
          "frame numbers go up to " + std::to_string(kMaxFrameNumber) + ", got " + std::to_string(frame),
          "output.frames is [first, last], inclusive; number the frames from 0");
  if (last < first)
    throw r->doc().error_at(
        r->pointer() + "/frames/1",
        "the last frame (" + std::to_string(last) + ") is before the first (" + std::to_string(first) + ")",
        "output.frames is [first, last], inclusive");
  o.first_frame = first;
  o.last_frame = last;
  o.exr = parse_exr(*r, o.exr);
  parse_passes(*r, o.exr);
  o.png = r->boolean("png", o.png);
  using Transform = OutputSettings::DisplayTransform;
  static constexpr std::pair<const char*, Transform> kTransforms[] = {
      {"auto", Transform::kAuto}, {"lut", Transform::kTables}, {"exact", Transform::kExact}};
  const std::string transform = r->choice("display_transform", "auto", {"auto", "lut", "exact"});
  for (const auto& [name, value] : kTransforms)
    if (transform == name) o.display_transform = value;
  o.name = r->string("name", o.name);
  // The name becomes a file stem (frames/NAME.####.exr), so keep it to characters every file system takes.
  const bool safe =
      !o.name.empty() && o.name[0] != '.' && o.name.size() <= 100 &&
      o.name.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789._-") ==
          std::string::npos;
  if (!safe)
    throw r->error("name", "'" + o.name + "' is not a usable file name stem",
                   "use at most 100 letters, digits, '.', '_' and '-' (not starting with '.')");
  r->finish();
  return o;
}

Camera parse_camera(JsonReader& top) {
  Camera c;
  auto r = top.object("camera", "the camera");
  if (!r) return c;
  c.position = r->vec3("position", c.position);
  c.target = r->vec3("target", c.target);
  c.up = r->vec3("up", c.up);
  c.fov = r->positive("fov", c.fov);
  c.exposure = r->number("exposure", c.exposure, -30, 30);
  // Unknown fields first: a typo ("positon") leaves a default in place, and the derived checks below would
  // blame what the default implies (issue 27: "the up vector is parallel to the view direction").
  r->finish();
  if (c.fov >= 179)
    throw r->error("fov", "fov must be below 179 degrees, got " + shortest(c.fov), "fov is vertical");
  const Vec3d view = c.target - c.position;
  if (length(view) == 0)
    throw r->error(r->has("target") ? "target" : "position",
                   "the camera target is the same point as its position");
  if (length(cross(c.up, view)) <= 1e-9 * length(c.up) * length(view))
    throw r->error(
        "up", length(c.up) == 0 ? "the up vector is zero" : "the up vector is parallel to the view direction",
        "choose an up vector that is not along target - position, e.g. [0, 1, 0] or [0, 0, 1]");
  return c;
}

Light parse_light(const JsonDoc& doc, const std::string& pointer) {
  JsonReader r(doc, pointer, "a light");
  Light l;
  const std::string type = r.choice("type", "directional", {"directional", "point", "sky"});
  if (type != "directional" && r.has("space"))
    throw r.error("space", "only a directional light has a space",
                  "a point light's position is in world units; a sky light has no direction");
  if (type == "sky") {
    l.type = LightType::kSky;
    for (const char* key : {"direction", "position", "shadows", "softness", "falloff_distance"})
      if (r.has(key))
        throw r.error(key, std::string("a sky light has no '") + key + "'",
                      "it lights each point from the background in the direction of its normal, "
                      "occluded by ambient occlusion");
    l.shadows = false;
  } else if (type == "point") {
    l.type = LightType::kPoint;
    if (r.has("direction"))
      throw r.error("direction", "a point light has no direction",
                    "use \"position\", or \"type\": \"directional\"");
    l.position = r.vec3("position", l.position);
    l.falloff_distance =
        parse_length(r, "falloff_distance", l.falloff_distance, Length::Unit::kWorld, LengthKind::kPerFrame);
  } else {
    if (r.has("position"))
      throw r.error("position", "a directional light has no position",
                    "use \"direction\" (the way the light travels), or \"type\": \"point\"");
    if (r.has("falloff_distance"))
      throw r.error("falloff_distance", "a directional light does not fall off", "use a point light");
    l.space = r.choice("space", "world", {"world", "camera"}) == "camera" ? LightSpace::kCamera
                                                                          : LightSpace::kWorld;
    l.direction = r.vec3("direction", l.direction);
    if (length(l.direction) == 0) throw r.error("direction", "the light direction must not be zero");
  }
  l.color = r.color("color", l.color);
  l.intensity = r.number("intensity", l.intensity, 0);
  if (l.type != LightType::kSky) {
    l.shadows = r.boolean("shadows", l.shadows);
    l.softness = r.number("softness", l.softness, 0);
  }
  r.finish();
  return l;
}

// The lights of a scene without "lights": a key light from above the camera's left shoulder that follows
// the camera, with shadows, and a sky fill, so that the unlit side keeps its form in any framing.
std::vector<Light> default_lights() {
  Light key;
  key.space = LightSpace::kCamera;
  key.direction = {0.45, -0.55, 0.7};  // travelling right, down and into the view
  key.color = {1.0, 0.96, 0.9};
  key.intensity = 2.2;
  Light sky;
  sky.type = LightType::kSky;
  sky.shadows = false;
  sky.intensity = 0.8;
  return {key, sky};
}

RenderSettings parse_render(JsonReader& top) {
  RenderSettings s;
  auto r = top.object("render", "the render settings");
  if (!r) return s;
  s.detail = r->positive("detail", s.detail);
  s.epsilon_floor = r->positive("epsilon_floor", s.epsilon_floor);
  s.max_steps = r->integer("max_steps", s.max_steps, 1, 100000);
  s.max_distance =
      parse_length(*r, "max_distance", s.max_distance, Length::Unit::kWorld, LengthKind::kPerFrame);
  s.refine_steps = r->integer("refine_steps", s.refine_steps, 0, 64);
  // Below 1 shortens every step (for estimates that overestimate, Mandelbulber2's DE factor); above 1
  // over-relaxes with fallback.
  s.relaxation = r->number("relaxation", s.relaxation, 0.05, 2);
  if (s.relaxation >= 2)
    throw r->error("relaxation", "relaxation must be below 2, got " + shortest(s.relaxation),
                   "over-relaxation of 2 or more skips surfaces; 1.2 to 1.6 is typical");
  s.normal_offset = r->positive("normal_offset", s.normal_offset);
  s.ao_samples = r->integer("ao_samples", s.ao_samples, 0, 64);
  s.ao_radius = parse_length(*r, "ao_radius", s.ao_radius, Length::Unit::kHit, LengthKind::kAny);
  s.ao_strength = r->number("ao_strength", s.ao_strength, 0);
  s.ambient = r->color("ambient", s.ambient);
  s.shadow_steps = r->integer("shadow_steps", s.shadow_steps, 1, 100000);
  if (r->has("shadow_reach"))
    s.shadow_reach =
        parse_length(*r, "shadow_reach", Length::world(1), Length::Unit::kWorld, LengthKind::kAny);
  r->accept("shadow_reach");
  const std::string precision = r->choice("precision", "auto", {"auto", "float", "mixed", "double"});
  s.precision = precision == "float"    ? Precision::kFloat
                : precision == "mixed"  ? Precision::kMixed
                : precision == "double" ? Precision::kDouble
                                        : Precision::kAuto;
  const std::string proxies = r->choice("proxies", "auto", {"auto", "off", "bounds", "cells"});
  s.proxies = proxies == "off"      ? Proxies::kOff
              : proxies == "bounds" ? Proxies::kBounds
              : proxies == "cells"  ? Proxies::kCells
                                    : Proxies::kAuto;
  if ((s.proxies == Proxies::kBounds || s.proxies == Proxies::kCells) && s.relaxation > 1)
    throw r->error("proxies",
                   "proxies \"" + proxies + "\" cannot be used with over-relaxation (relaxation " +
                       shortest(s.relaxation) + ")",
                   "set render.relaxation to 1, or render.proxies to \"auto\" or \"off\"");
  r->finish();
  return s;
}

// ---- describe

std::string shape_summary(const Sphere& s) { return "radius " + shortest(s.radius); }
std::string shape_summary(const Box& b) { return "half_size " + vec(b.half_size); }
std::string shape_summary(const Fractal& f) { return f.summary(); }

std::string length_text(const Length& l) {
  switch (l.unit) {
    case Length::Unit::kWorld:
      return shortest(l.value);
    case Length::Unit::kRelative:
      return shortest(l.value) + " x view distance";
    case Length::Unit::kPixels:
      return shortest(l.value) + " pixel footprints";
    case Length::Unit::kHit:
      return shortest(l.value) + " x hit distance";
  }
  return shortest(l.value);
}

void describe_object(std::ostringstream& out, const Object& o, int depth) {
  const std::string indent(2 + 2 * depth, ' ');
  out << indent << o.type;
  if (const auto* shape = std::get_if<ShapeParams>(&o.node)) {
    const std::string params = std::visit([](const auto& s) { return shape_summary(s); }, *shape);
    if (!params.empty()) out << ": " << params;
  } else {
    const Csg& csg = std::get<Csg>(o.node);
    out << " of " << csg.children.size();
    if (csg.op == CsgOp::kSmoothUnion) out << ", smoothness " << shortest(csg.smoothness);
  }
  const Transform identity;
  const Transform& t = o.transform;
  if (!(t.position == identity.position) || !(t.rotation == identity.rotation) || t.scale != identity.scale)
    out << "; at " << vec(t.position) << ", rotation " << vec(t.rotation) << ", scale " << shortest(t.scale);
  out << "\n";
  if (const auto* csg = std::get_if<Csg>(&o.node)) {
    for (const Object& child : csg->children) describe_object(out, child, depth + 1);
  } else {
    const Material& m = o.material;
    out << indent << "  material: ";
    if (m.palette.empty())
      out << "color " << vec(m.color);
    else
      out << "palette of " << m.palette.size() << ", trap_scale " << shortest(m.trap_scale);
    out << ", diffuse " << shortest(m.diffuse) << ", ks " << shortest(m.ks) << ", shininess "
        << shortest(m.shininess) << "\n";
  }
}

}  // namespace

Object parse_object(const JsonDoc& doc, const std::string& pointer) {
  return parse_node(doc, pointer, Material{}, 0);
}

Scene parse_scene(const JsonDoc& doc) {
  JsonReader top(doc, "", "the scene");
  for (const char* const* key = kTimelineKeys; *key; ++key) top.accept(*key);
  Scene scene;
  scene.source = doc.file();
  scene.output = parse_output(top);
  scene.camera = parse_camera(top);

  if (!top.has("objects"))
    throw doc.error_at("", "missing field 'objects'",
                       "a scene needs at least one object, e.g. {\"type\": \"mandelbulb\"}");
  const std::vector<std::string> objects = top.array("objects");
  if (objects.empty())
    throw top.error("objects", "objects must not be empty",
                    "a scene needs at least one object, e.g. {\"type\": \"mandelbulb\"}");
  for (const std::string& p : objects) scene.objects.push_back(parse_object(doc, p));

  // No "lights" at all means the default lights (a key light on the camera and a sky fill); "lights": []
  // means ambient light only.
  if (top.has("lights")) {
    const std::vector<std::string> lights = top.array("lights");
    if (lights.size() > static_cast<size_t>(kMaxLights))
      throw doc.error_at(
          lights[kMaxLights],
          std::to_string(lights.size()) + " lights; at most " + std::to_string(kMaxLights) + " are supported",
          "each light costs a shadow march per hit: merge lights that come from one side");
    for (const std::string& p : lights) scene.lights.push_back(parse_light(doc, p));
  } else {
    top.accept("lights");
    scene.lights = default_lights();
  }

  if (auto r = top.object("background", "the background")) {
    scene.background.top = r->color("top", scene.background.top);
    scene.background.bottom = r->color("bottom", scene.background.bottom);
    r->finish();
  }
  if (auto r = top.object("fog", "the fog settings")) {
    scene.fog.density = r->number("density", scene.fog.density, 0);
    if (r->has("distance")) {
      if (r->has("density"))
        throw r->error("distance", "the fog has both a density and a distance",
                       "give one: distance is 1 / density, and can be {\"relative\": x}");
      scene.fog.distance =
          parse_length(*r, "distance", Length::world(1), Length::Unit::kWorld, LengthKind::kPerFrame);
    }
    r->accept("distance");
    scene.fog.color = r->color("color", scene.fog.color);
    r->finish();
  }
  scene.render = parse_render(top);
  top.finish();
  return scene;
}

const char* compression_name(ExrCompression compression) {
  for (const auto& [name, value] : kCompressions)
    if (value == compression) return name;
  return "?";
}

const char* pass_storage_name(PassStorage storage) {
  for (const auto& [name, value] : kStorages)
    if (value == storage) return name;
  return "off";
}

std::string describe_output_files(const OutputSettings& o) {
  std::string text = "EXR " + std::string(compression_name(o.exr.compression));
  if (o.exr.level > 0) text += " level " + shortest(o.exr.level);
  text += ", RGBA half";
  for (int p = 0; p < kPassCount; ++p)
    if (o.exr.passes[p] != PassStorage::kOff)
      text += std::string(", ") + kPassNames[p] + " " + pass_storage_name(o.exr.passes[p]) +
              (p == static_cast<int>(Pass::kInterior) ? " (where cut faces are coloured)" : "");
  const bool auto_choice = o.display_transform == OutputSettings::DisplayTransform::kAuto;
  text += !o.png                   ? "; PNG off (the video is made from the EXRs)"
          : uses_display_tables(o) ? "; PNG on (display tables)"
          : auto_choice ? "; PNG on (exact display transform: too few pixels to pay for the tables)"
                        : "; PNG on (exact display transform)";
  return text;
}

std::string describe_scene(const Scene& scene) {
  std::ostringstream out;
  const OutputSettings& o = scene.output;
  const int frames = o.last_frame - o.first_frame + 1;
  out << "resolution: " << o.width << "x" << o.height << ", " << o.samples << " sample"
      << (o.samples == 1 ? "" : "s") << " per pixel\n";
  out << "frames: " << o.first_frame << ".." << o.last_frame << " (" << frames << " frame"
      << (frames == 1 ? "" : "s") << ", " << significant(frames / o.fps, 4) << " s at " << shortest(o.fps)
      << " fps), name \"" << o.name << "\"\n";
  out << "files: " << describe_output_files(o) << "\n";
  const Camera& c = scene.camera;
  out << "camera: position " << vec(c.position) << ", target " << vec(c.target) << ", up " << vec(c.up)
      << ", fov " << shortest(c.fov);
  if (c.exposure != 0) out << ", exposure " << shortest(c.exposure) << " stops";
  out << "\n";
  out << "objects (" << scene.objects.size() << "):\n";
  for (const Object& object : scene.objects) describe_object(out, object, 0);
  out << "lights (" << scene.lights.size() << "):" << (scene.lights.empty() ? " none (ambient only)" : "")
      << "\n";
  for (const Light& l : scene.lights) {
    out << "  ";
    if (l.type == LightType::kSky) {
      out << "sky, color " << vec(l.color) << ", intensity " << shortest(l.intensity) << "\n";
      continue;
    }
    if (l.type == LightType::kDirectional)
      out << "directional, direction " << vec(l.direction)
          << (l.space == LightSpace::kCamera ? " (camera space)" : "");
    else
      out << "point, position " << vec(l.position) << ", falloff distance "
          << length_text(l.falloff_distance);
    out << ", color " << vec(l.color) << ", intensity " << shortest(l.intensity) << ", shadows ";
    if (!l.shadows)
      out << "off";
    else if (l.softness > 0)
      out << "soft (" << shortest(l.softness) << ")";
    else
      out << "hard";
    out << "\n";
  }
  out << "background: top " << vec(scene.background.top) << ", bottom " << vec(scene.background.bottom)
      << "\n";
  if (scene.fog.distance)
    out << "fog: distance " << length_text(*scene.fog.distance) << ", color " << vec(scene.fog.color) << "\n";
  else if (scene.fog.density > 0)
    out << "fog: density " << shortest(scene.fog.density) << ", color " << vec(scene.fog.color) << "\n";
  else
    out << "fog: off\n";
  const RenderSettings& r = scene.render;
  const char* precision = r.precision == Precision::kFloat    ? "float"
                          : r.precision == Precision::kMixed  ? "mixed"
                          : r.precision == Precision::kDouble ? "double"
                                                              : "auto";
  out << "render: detail " << shortest(r.detail) << ", max_steps " << r.max_steps << ", max_distance "
      << length_text(r.max_distance) << ", refine_steps " << r.refine_steps << ", relaxation "
      << shortest(r.relaxation) << ", shadow_steps " << r.shadow_steps << ", shadow_reach "
      << (r.shadow_reach ? length_text(*r.shadow_reach) : "the scene's bounds") << ", precision " << precision
      << ", proxies "
      << (r.proxies == Proxies::kOff      ? "off"
          : r.proxies == Proxies::kBounds ? "bounds"
          : r.proxies == Proxies::kCells  ? "cells"
                                          : "auto")
      << "\n";
  out << "ambient occlusion: ";
  if (r.ao_samples == 0)
    out << "off";
  else
    out << r.ao_samples << " samples, radius " << length_text(r.ao_radius) << ", strength "
        << shortest(r.ao_strength);
  out << "; ambient " << vec(r.ambient) << "\n";
  return out.str();
}

std::string json_sha1(const Json& value) {
  // nlohmann::json keeps object keys sorted, so its dump is canonical for a given value.
  const std::string canonical = nlohmann::json(value).dump();
  // Upper-case hex: the scene hashes already in job directories and EXR headers are written that way.
  return sha1_digest(canonical, HexCase::kUpper);
}

}  // namespace bulbfarm
