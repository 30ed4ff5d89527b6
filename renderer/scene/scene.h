// The scene of one frame as plain values (the FrameDesc of DESIGN.md). Everything here is in double and in
// world units; the renderer converts to its own precision. Parsed from JSON by scene_json.cpp, produced per
// frame by the timeline, consumed by render/renderer.cpp. No behaviour lives here.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "base/vec3d.h"
#include "renderer/shapes/registry.h"

namespace bulbfarm {

// How a frame's EXR is written (output.exr, output.passes). R, G, B, A are always written, as half. The
// defaults are chosen by measurement on the main job (docs/farm.md, "Output options").
enum class ExrCompression { kNone, kRle, kZips, kZip, kPiz, kB44a, kDwaa, kDwab };
// A pass's storage: kAuto is half where half holds every value of the frame exactly (the integer counts
// steps and iterations up to 2048), float otherwise; Z and N are never exact in half, so kAuto keeps them
// float unless half is asked for.
enum class PassStorage { kOff, kAuto, kHalf, kFloat };
// The optional passes, in the order of their channels in Film::kChannels. The interior pass is written only
// by frames that colour cut faces by period (their films have its planes); elsewhere asking for it is a
// no-op.
enum class Pass { kZ, kN, kSteps, kIterations, kInterior };
constexpr int kPassCount = 5;
constexpr const char* kPassNames[kPassCount] = {"Z", "N", "steps", "iterations", "interior"};

// The default passes (issue 25's decision): Z and, where the frame has it, the interior pass. bulbfarm 0.3
// wrote every pass by default; jobs it made keep that default (farm/job.h, default_passes).
// How each pass is stored, indexed by Pass.
using PassSet = std::array<PassStorage, kPassCount>;
constexpr PassSet kDefaultPasses = {PassStorage::kAuto, PassStorage::kOff, PassStorage::kOff,
                                    PassStorage::kOff, PassStorage::kAuto};
constexpr PassSet kAllPasses = {PassStorage::kAuto, PassStorage::kAuto, PassStorage::kAuto,
                                PassStorage::kAuto, PassStorage::kAuto};

constexpr int kDefaultZipLevel = 1;  // bulbfarm's, not OpenEXR's 4 (below)

struct ExrSettings {
  // The default, ZIP at zlib level 1, measured on the main job's frames with the default passes: 0.66 of
  // RLE's size for 0.1 s more a frame, where OpenEXR's level 4 saves another 4% for 0.04 s (docs/farm.md).
  ExrCompression compression = ExrCompression::kZip;
  // zip, zips: zlib level 1-9; dwaa, dwab: OpenEXR's DWA quantisation level (> 0, larger is smaller and
  // coarser). 0: the method's default, kDefaultZipLevel for zlib, OpenEXR's 45 for DWA. Other methods have
  // no level.
  double level = 0;
  PassSet passes = kDefaultPasses;
  // Whether output.passes named the passes, and output.exr the method (false: the defaults above, which a
  // job made before them replaces by bulbfarm 0.3's: farm/job.cpp).
  bool passes_given = false;
  bool compression_given = false;
  friend bool operator==(const ExrSettings&, const ExrSettings&) = default;
};

struct OutputSettings {
  int width = 1280;
  int height = 720;
  int samples = 1;  // samples per pixel
  double fps = 30;
  int first_frame = 0;  // output.frames = [first, last], inclusive
  int last_frame = 0;
  std::string name = "frame";  // frame file stem: frames/NAME.####.exr
  ExrSettings exr;
  bool png = true;  // the display-referred PNG beside each EXR (the video is made from the EXRs without)
  // output.display_transform: the PNG's display transform. "lut", through tables baked once per job from the
  // OCIO processor (within a code value, renderer/image/display_lut.h); "exact", the processor itself;
  // "auto" (the default), the tables where the job is large enough to pay for baking them.
  enum class DisplayTransform { kAuto, kTables, kExact };
  DisplayTransform display_transform = DisplayTransform::kAuto;
};

// Baking the tables costs 0.08 s a process and saves 0.028 s a 1280x720 frame (bulbfarm_bench_display_lut);
// with a bake in each worker they pay from about 8 such frames. The choice goes by the timeline's
// output.frames (not a run's --frames, nor the frames one process renders), so every PNG of a timeline,
// whichever process or command renders it, goes through the same transform.
inline constexpr long long kDisplayTablesFromPixels = 8LL * 1280 * 720;

inline bool uses_display_tables(const OutputSettings& o) {
  if (o.display_transform != OutputSettings::DisplayTransform::kAuto)
    return o.display_transform == OutputSettings::DisplayTransform::kTables;
  const long long frames = static_cast<long long>(o.last_frame) - o.first_frame + 1;
  return frames * o.width * o.height >= kDisplayTablesFromPixels;
}

struct Camera {
  Vec3d position{0, 0, -3};
  Vec3d target{0, 0, 0};
  Vec3d up{0, 1, 0};
  double fov = 40;      // vertical, degrees
  double exposure = 0;  // stops: every scene-linear value is scaled by 2^exposure
};

// A length that shades, in one of four units. The renderer resolves every Length once per frame
// (build_kernel_scene) from the frame's view distance: the scene DE at the camera position, which is
// continuous along a camera path, so relative lengths never jump from one frame to the next.
//   world:    world units
//   relative: a multiple of the view distance (follows a zoom: scale the scene about the camera and
//             the picture stays the same)
//   pixels:   pixel footprints at the shading point's own hit distance (t x pixel angle)
//   hit:      a fraction of the shading point's hit distance
// pixels and hit vary per pixel; fields that need one length for the whole frame accept only world and
// relative (scene_json.cpp says which).
struct Length {
  enum class Unit { kWorld, kRelative, kPixels, kHit };
  Unit unit = Unit::kWorld;
  double value = 0;
  static Length world(double v) { return {Unit::kWorld, v}; }
  static Length relative(double v) { return {Unit::kRelative, v}; }
  static Length hit(double v) { return {Unit::kHit, v}; }
  friend bool operator==(const Length&, const Length&) = default;
};

// kSky is a hemisphere light: the background gradient seen in the direction of the normal, scaled by
// ambient occlusion; it keeps the form of shadowed regions readable.
enum class LightType { kDirectional, kPoint, kSky };

// Where a directional light's direction is given: world axes, or camera axes (x right, y up, z into the
// view), so that a key light follows the camera through a flight or a zoom.
enum class LightSpace { kWorld, kCamera };

struct Light {
  LightType type = LightType::kDirectional;
  LightSpace space = LightSpace::kWorld;
  Vec3d direction{-0.5, -1, 0.5};  // directional: the direction the light travels
  Vec3d position{0, 3, 0};         // point
  Vec3d color{1, 1, 1};            // scene-linear Rec.709
  double intensity = 1;
  bool shadows = true;
  double softness = 0;  // 0: hard shadows; > 0: penumbra width (larger is softer); scale-free already
  // Point lights: intensity is the irradiance at this distance (falloff (falloff_distance / d)^2).
  Length falloff_distance = Length::world(1);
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
  // A fractal's cut faces (its clip plane, or the operands a difference takes from it when it comes
  // first): the colour of period k is interior_palette[(k - 1) mod size], darkened toward the component's
  // wall by the attraction rate; empty: the faces take the palette.
  std::vector<Vec3d> interior_palette;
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
  double density = 0;  // per world unit; 0 disables (unless distance is set)
  // Instead of density: transmittance exp(-t / distance), world or relative (follows a zoom).
  std::optional<Length> distance;
  Vec3d color{0.30, 0.42, 0.62};
};

// kMixed: a float march relative to the camera, each DE iterating in double until float's rounding is
// harmless at the point's epsilon (kernel/scene_de.h); kAuto: float, and mixed (or double where the scene
// cannot march camera-relative) once epsilon nears float's resolution at the camera's focus.
enum class Precision { kAuto, kFloat, kMixed, kDouble };

// render.proxies: how rays meet the objects (kernel_scene.h: KernelProxies). kAuto decides from the scene
// alone, never from timing, so that a frame stays a pure function of its input.
enum class Proxies { kAuto, kOff, kBounds, kCells };

struct RenderSettings {
  double detail = 1.0;           // epsilon = detail * t * pixel angle (in pixel footprints)
  double epsilon_floor = 1e-12;  // epsilon never goes below this
  int max_steps = 300;
  Length max_distance = Length::world(100);  // world or relative
  int refine_steps = 4;                      // steps toward the epsilon surface after a hit, against banding
  double relaxation = 1.0;     // step factor: 1 classic, (1, 2) over-relaxation, below 1 shorter steps
  double normal_offset = 0.5;  // central-difference offset, in units of epsilon at the hit
  int ao_samples = 5;          // 0 disables ambient occlusion
  Length ao_radius = Length::hit(0.02);  // AO reach; a bare number in the file is a fraction of the hit
  double ao_strength = 1.0;
  Vec3d ambient{0.12, 0.14, 0.18};  // constant ambient light, scaled by AO
  int shadow_steps = 160;
  // How far shadow rays look for occluders; unset: to the edge of the scene's bounds.
  std::optional<Length> shadow_reach;
  Precision precision = Precision::kAuto;
  Proxies proxies = Proxies::kAuto;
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
