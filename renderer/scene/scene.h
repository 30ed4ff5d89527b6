// The scene of one frame as plain values (the FrameDesc of DESIGN.md). Everything here is in double and in
// world units; the renderer converts to its own precision. Parsed from JSON by scene_json.cpp, produced per
// frame by the timeline, consumed by render/renderer.cpp. No behaviour lives here.
#pragma once

#include <array>
#include <string>
#include <variant>
#include <vector>

#include "renderer/core/vec3d.h"
#include "renderer/shapes/registry.h"

namespace bulbfarm {

struct OutputSettings {
  int width = 1280;
  int height = 720;
  int samples = 1;  // samples per pixel
  double fps = 30;
  int first_frame = 0;  // output.frames = [first, last], inclusive
  int last_frame = 0;
  std::string name = "frame";  // frame file stem: frames/NAME.####.exr
};

struct Camera {
  Vec3d position{0, 0, -3};
  Vec3d target{0, 0, 0};
  Vec3d up{0, 1, 0};
  double fov = 40;  // vertical, degrees
};

enum class LightType { kDirectional, kPoint };

struct Light {
  LightType type = LightType::kDirectional;
  Vec3d direction{-0.5, -1, 0.5};  // directional: the direction the light travels
  Vec3d position{0, 3, 0};         // point
  Vec3d color{1, 1, 1};            // scene-linear Rec.709
  double intensity = 1;
  bool shadows = true;
  double softness = 0;  // 0: hard shadows; > 0: penumbra width (larger is softer)
};

struct Transform {
  Vec3d position{0, 0, 0};
  Vec3d rotation{0, 0, 0};  // degrees, applied X then Y then Z
  double scale = 1;         // uniform
};

struct Material {
  Vec3d color{0.8, 0.55, 0.35};  // used when the palette is empty
  std::vector<Vec3d> palette;    // sampled by the orbit trap, evenly spaced over [0, 1]
  double trap_scale = 1;         // orbit trap value t maps to palette position t * trap_scale (wrapped)
  double diffuse = 0.8;          // kd
  double ks = 0.4;               // specular coefficient
  double shininess = 32;
};

enum class CsgOp { kUnion, kIntersection, kDifference, kSmoothUnion };

struct Object;

struct Csg {
  CsgOp op = CsgOp::kUnion;
  double smoothness = 0.1;  // smooth union blend radius k, in the node's local units
  std::vector<Object> children;
};

// A node of the object tree: a leaf shape (one of the registry's ShapeParams) or a CSG combination.
struct Object {
  std::string type;  // the JSON "type", kept for messages and `check`
  Transform transform;
  Material material;  // leaves only; a CSG node's children carry their own
  std::variant<ShapeParams, Csg> node;
};

struct Background {
  Vec3d top{0.30, 0.42, 0.62};
  Vec3d bottom{0.03, 0.03, 0.05};
};

struct Fog {
  double density = 0;  // per world unit; 0 disables
  Vec3d color{0.30, 0.42, 0.62};
};

enum class Precision { kAuto, kFloat, kDouble };

struct RenderSettings {
  double detail = 1.0;           // epsilon = detail * t * pixel angle (in pixel footprints)
  double epsilon_floor = 1e-12;  // epsilon never goes below this
  int max_steps = 300;
  double max_distance = 100;
  int refine_steps = 4;        // steps toward the epsilon surface after a hit, against banding
  double relaxation = 1.0;     // over-relaxation factor for sphere tracing (1 = classic)
  double normal_offset = 0.5;  // central-difference offset, in units of epsilon at the hit
  int ao_samples = 5;          // 0 disables ambient occlusion
  double ao_radius = 0.02;     // AO reach as a fraction of the hit distance (keeps its look in a zoom)
  double ao_strength = 1.0;
  Vec3d ambient{0.12, 0.14, 0.18};  // sky light, scaled by AO
  int shadow_steps = 160;
  Precision precision = Precision::kAuto;
};

struct Scene {
  std::string source;  // file it came from, for messages
  OutputSettings output;
  Camera camera;
  std::vector<Object> objects;  // an implicit union
  std::vector<Light> lights;
  Background background;
  Fog fog;
  RenderSettings render;
};

}  // namespace bulbfarm
