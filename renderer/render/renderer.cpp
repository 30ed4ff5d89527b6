// render_frame: Scene -> KernelScene, camera rays per tile, the chosen kernel, then the shared scalar
// compose step (materials, Blinn-Phong, fog, background) and the film. Tiles run in parallel under TBB;
// each tile's pixels depend only on the scene, so thread count and order never change the result.
#include "renderer/render/renderer.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <mutex>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "base/error.h"
#include "base/measure.h"
#include "renderer/proxies/proxy_bvh.h"
#include "renderer/render/cell_shell.h"
#include "renderer/render/kernels.h"

namespace bulbfarm {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int kTile = 16;  // tile edge in pixels; rays are batched per tile
constexpr int kBlock = 4;  // 4x4 pixel blocks: one AVX-512 float vector, two AVX2, four SSE4

// Rigid transform with uniform scale: x_world = t + s * R x_local.
struct Similarity {
  double r[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  Vec3d t;
  double s = 1;

  Vec3d apply_rotation(Vec3d v) const {
    return {r[0] * v.x + r[1] * v.y + r[2] * v.z, r[3] * v.x + r[4] * v.y + r[5] * v.z,
            r[6] * v.x + r[7] * v.y + r[8] * v.z};
  }
  Similarity then(const Similarity& child) const {  // this ∘ child
    Similarity c;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        c.r[i * 3 + j] =
            r[i * 3] * child.r[j] + r[i * 3 + 1] * child.r[3 + j] + r[i * 3 + 2] * child.r[6 + j];
    c.t = t + apply_rotation(child.t) * s;
    c.s = s * child.s;
    return c;
  }
  bool identity() const {
    static const double id[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
    return std::equal(r, r + 9, id) && t == Vec3d{} && s == 1;
  }
};

Similarity to_similarity(const Transform& tf) {
  const double ax = tf.rotation.x * kPi / 180, ay = tf.rotation.y * kPi / 180, az = tf.rotation.z * kPi / 180;
  const double cx = std::cos(ax), sx = std::sin(ax), cy = std::cos(ay), sy = std::sin(ay);
  const double cz = std::cos(az), sz = std::sin(az);
  // R = Rz * Ry * Rx: X first, then Y, then Z.
  Similarity m;
  const double rx[9] = {1, 0, 0, 0, cx, -sx, 0, sx, cx};
  const double ry[9] = {cy, 0, sy, 0, 1, 0, -sy, 0, cy};
  const double rz[9] = {cz, -sz, 0, sz, cz, 0, 0, 0, 1};
  double ryx[9];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      ryx[i * 3 + j] = ry[i * 3] * rx[j] + ry[i * 3 + 1] * rx[3 + j] + ry[i * 3 + 2] * rx[6 + j];
    }
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      m.r[i * 3 + j] = rz[i * 3] * ryx[j] + rz[i * 3 + 1] * ryx[3 + j] + rz[i * 3 + 2] * ryx[6 + j];
  m.t = tf.position;
  m.s = tf.scale;
  return m;
}

template <class T>
Affine<T> inverse_affine(const Similarity& w) {
  Affine<T> a;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) a.m[i * 3 + j] = static_cast<T>(w.r[j * 3 + i] / w.s);  // R^T / s
  a.t[0] = static_cast<T>(w.t.x);
  a.t[1] = static_cast<T>(w.t.y);
  a.t[2] = static_cast<T>(w.t.z);
  a.scale = static_cast<T>(w.s);
  a.identity = w.identity();
  return a;
}

BoundSphere enclosing(const std::vector<BoundSphere>& spheres) {
  // Centre at the mean of the centres, radius reaching every sphere: simple and always conservative.
  BoundSphere b{{0, 0, 0}, 0};
  for (const auto& s : spheres)
    for (int i = 0; i < 3; ++i) b.center[i] += s.center[i] / spheres.size();
  for (const auto& s : spheres) {
    const double dx = s.center[0] - b.center[0], dy = s.center[1] - b.center[1],
                 dz = s.center[2] - b.center[2];
    b.radius = std::max(b.radius, std::sqrt(dx * dx + dy * dy + dz * dz) + s.radius);
  }
  return b;
}

struct SceneBuilder {
  KernelScene& ks;
  std::vector<const Material*>& materials;

  // Emits the node's program (see KernelNode), folding into its parent by `fold` (with the parent's blend
  // radius `parent_smooth`); returns its world bound.
  BoundSphere emit(const Object& obj, const Similarity& parent, int depth, KernelNode::Fold fold,
                   double parent_smooth) {
    // parse_scene refuses such scenes with the place in the file; this guards scenes built in code.
    if (depth >= kMaxCsgNesting)
      throw failure("the scene nests objects deeper than " + std::to_string(kMaxCsgNesting) + " levels");
    const Similarity world = parent.then(to_similarity(obj.transform));
    if (const auto* shape = std::get_if<ShapeParams>(&obj.node)) {
      KernelNode n;
      n.kind = KernelNode::kShape;
      n.fold = fold;
      n.smooth_d = parent_smooth;
      n.smooth_f = static_cast<float>(parent_smooth);
      n.shape = *shape;
      // (A palette inherited from a CSG node reaches every leaf; only formulas with cycles use it.)
      if (auto* f = std::get_if<Fractal>(&n.shape);
          f && f->interior_power > 0 && !obj.material.interior_palette.empty()) {
        f->colour_cut = true;
        ks.colours_cut_faces = true;
      }
      n.xf_f = inverse_affine<float>(world);
      n.xf_d = inverse_affine<double>(world);
      n.object_d = static_cast<double>(materials.size());
      n.object_f = static_cast<float>(materials.size());
      materials.push_back(&obj.material);
      ks.program.push_back(n);
      const double r = std::visit([](const auto& s) { return s.bound_radius(); }, *shape);
      return {{world.t.x, world.t.y, world.t.z}, r * world.s};
    }
    const Csg& csg = std::get<Csg>(obj.node);
    KernelNode open;
    open.kind = KernelNode::kOpen;
    ks.program.push_back(open);
    KernelNode::Fold child_fold = KernelNode::kUnion;
    switch (csg.op) {
      case CsgOp::kUnion:
        child_fold = KernelNode::kUnion;
        break;
      case CsgOp::kIntersection:
        child_fold = KernelNode::kIntersection;
        break;
      case CsgOp::kDifference:
        child_fold = KernelNode::kDifference;
        break;
      case CsgOp::kSmoothUnion:
        child_fold = KernelNode::kSmoothUnion;
        break;
    }
    const double smooth = csg.smoothness * world.s;
    std::vector<BoundSphere> child_bounds;
    bool first_colours_cuts = false;  // a difference's first operand is a fractal with an interior palette
    for (size_t i = 0; i < csg.children.size(); ++i) {
      child_bounds.push_back(
          emit(csg.children[i], world, depth + 1, i == 0 ? KernelNode::kFirst : child_fold, smooth));
      const KernelNode& last = ks.program.back();  // the operand's leaf, or its closing node
      if (i == 0 && csg.op == CsgOp::kDifference && last.kind == KernelNode::kShape)
        if (const auto* f = std::get_if<Fractal>(&last.shape)) first_colours_cuts = f->colour_cut;
      if (i > 0 && first_colours_cuts) ks.program.back().marks_cut = true;
    }
    KernelNode close;
    close.kind = KernelNode::kClose;
    close.fold = fold;
    close.smooth_d = parent_smooth;
    close.smooth_f = static_cast<float>(parent_smooth);
    ks.program.push_back(close);
    switch (csg.op) {
      case CsgOp::kIntersection:
        return *std::min_element(child_bounds.begin(), child_bounds.end(),
                                 [](const auto& a, const auto& b) { return a.radius < b.radius; });
      case CsgOp::kDifference:
        return child_bounds.front();
      case CsgOp::kSmoothUnion: {
        BoundSphere b = enclosing(child_bounds);
        b.radius += smooth;  // the blend can bulge by at most k/4; k is a safe margin
        return b;
      }
      case CsgOp::kUnion:
        break;
    }
    return enclosing(child_bounds);
  }

  // Emits a top-level object as roots (KernelRoot): the object itself, or each child of a union, whose
  // distances are the same either way. Returns its world bound, as emit does.
  BoundSphere emit_root(const Object& obj, const Similarity& parent, int depth) {
    const auto* csg = std::get_if<Csg>(&obj.node);
    if (csg && csg->op == CsgOp::kUnion) {
      if (depth >= kMaxCsgNesting)
        throw failure("the scene nests objects deeper than " + std::to_string(kMaxCsgNesting) + " levels");
      const Similarity world = parent.then(to_similarity(obj.transform));
      std::vector<BoundSphere> child_bounds;
      for (const Object& child : csg->children) child_bounds.push_back(emit_root(child, world, depth + 1));
      return enclosing(child_bounds);
    }
    KernelRoot root;
    root.begin = static_cast<uint32_t>(ks.program.size());
    root.proxy = emit(obj, parent, depth, ks.program.empty() ? KernelNode::kFirst : KernelNode::kUnion, 0);
    root.end = static_cast<uint32_t>(ks.program.size());
    if (const auto* shape = std::get_if<ShapeParams>(&obj.node)) {
      std::visit(
          [&root](const auto& leaf) {
            if constexpr (requires { leaf.bound_box(); }) {
              const std::optional<Vec3d> box = leaf.bound_box();
              if (!box) return;
              const Vec3d h = *box;
              root.box = true;
              const double half[3] = {h.x, h.y, h.z};
              for (int i = 0; i < 3; ++i) {
                root.box_half_d[i] = half[i];
                root.box_half_f[i] = static_cast<float>(half[i]);
              }
            }
          },
          *shape);
    }
    ks.roots.push_back(root);
    return root.proxy;
  }
};

// The camera's axes: forward into the view, right, and up (orthonormal).
struct CameraBasis {
  Vec3d forward, right, up;
};
CameraBasis camera_basis(const Camera& cam) {
  CameraBasis b;
  b.forward = normalized(cam.target - cam.position);
  b.right = normalized(cross(b.forward, cam.up));
  b.up = cross(b.right, b.forward);
  return b;
}

double pixel_angle_of(const Scene& scene) {
  return 2 * std::tan(scene.camera.fov * kPi / 360) / scene.output.height;
}

// A Length of scene.h for this frame: world + per_t * (the shading point's hit distance).
struct ResolvedLength {
  double world = 0, per_t = 0;
};
ResolvedLength resolve(const Length& l, double view_distance, double pixel_angle) {
  switch (l.unit) {
    case Length::Unit::kWorld:
      return {l.value, 0};
    case Length::Unit::kRelative:
      return {l.value * view_distance, 0};
    case Length::Unit::kPixels:
      return {0, l.value * pixel_angle};
    case Length::Unit::kHit:
      return {0, l.value};
  }
  return {l.value, 0};
}
// Per-frame fields take only world and relative lengths (scene_json.cpp refuses the others).
double resolve_world(const Length& l, double view_distance) { return resolve(l, view_distance, 0).world; }

// The view distance that relative lengths multiply (scene.h: Length): the scene DE at the camera, in
// double on the scalar path, so that every SIMD path and thread count of the frame agrees on it.
double measure_view_distance(const KernelScene& ks, const Vec3d& eye) {
  double d = 0;
  kernel_entries().back().de_f64(ks, &eye.x, &eye.y, &eye.z, 1, &d);
  return std::max(std::abs(d), ks.settings.eps_floor);
}

// render.proxies for a scene of these roots. auto: proxies pay where a step would otherwise evaluate
// several roots, or where a box holds a root more tightly than the bound rays start from; a single
// sphere-bound root's proxy is that bound, and two roots measured even (timelines/csg.json, bulbfarm
// bench --proxies). Over-relaxation takes steps the proxies' entries would have to cut, so it keeps them
// off.
constexpr size_t kAutoProxiesMinRoots = 3;
KernelProxies resolve_proxies(const RenderSettings& rs, const std::vector<KernelRoot>& roots) {
  if (rs.relaxation != 1) return KernelProxies::kOff;  // parse_scene refuses "bounds" with it, by name
  switch (rs.proxies) {
    case Proxies::kOff:
      return KernelProxies::kOff;
    case Proxies::kBounds:
      return KernelProxies::kBounds;
    case Proxies::kCells:
      return KernelProxies::kCells;
    case Proxies::kAuto:
      break;
  }
  const bool pays = roots.size() >= kAutoProxiesMinRoots ||
                    std::any_of(roots.begin(), roots.end(), [](const KernelRoot& r) { return r.box; });
  return pays ? KernelProxies::kBounds : KernelProxies::kOff;
}

// Up to the next power of 2^(1/4): a conservative value that stays the same while the input moves a
// little, so that shells keyed by it are found in the cache.
double quantized_up(double v) { return std::exp2(std::ceil(4 * std::log2(v)) / 4); }

// render.proxies "cells": each root that is a fractal leaf gets its shell of cells (cell_shell.h),
// in the leaf's frame, within its bounds' cube. The shell's halo is one epsilon at max_distance, the largest
// any ray of the frame has: a cell is empty when DE(centre) / kCellSafety exceeds its half-diagonal plus
// the halo, and the factor covers how far the DE overestimates (cell_shell.h), so every point of an
// empty cell has a DE above the halo. It depends on the resolution, detail and max_distance, not on the
// camera, and is rounded up (quantized_up) so that a relative max_distance keeps finding its shell.
void attach_cells(KernelScene& ks, double halo_epsilons) {
  const KernelSettings& set = ks.settings;
  const double eps_max = set.eps_per_t * set.max_distance + set.eps_floor;
  for (KernelRoot& root : ks.roots) {
    const KernelNode& leaf = ks.program[root.begin];
    if (root.end != root.begin + 1 || leaf.kind != KernelNode::kShape || !shape_has_cells(leaf.shape))
      continue;
    const double scale = leaf.xf_d.scale;  // world distance = local distance x scale
    const double halo = quantized_up(eps_max / scale);
    const double bound = root.box
                             ? std::max({root.box_half_d[0], root.box_half_d[1], root.box_half_d[2]})
                             : std::visit([](const auto& shape) { return shape.bound_radius(); }, leaf.shape);
    bool built = false;
    // The cube holds the epsilon surface as the bounds' box and sphere do, grown as they are at most.
    root.cells = cell_shell(leaf.shape, bound + halo_epsilons * halo, halo,
                            quantized_up(set.max_distance / scale), &built);
    if (built) {
      ++ks.cell_shells_built;
      ks.cell_build_seconds += root.cells->build_seconds;
    }
  }
}

}  // namespace

KernelScene build_kernel_scene(const Scene& scene, std::vector<const Material*>* materials) {
  if (scene.objects.empty()) throw bad_input("the scene has no objects");
  KernelScene ks_out;
  std::vector<const Material*> local;
  SceneBuilder builder{ks_out, materials ? *materials : local};
  for (const Object& obj : scene.objects) ks_out.bounds.push_back(builder.emit_root(obj, Similarity{}, 0));
  const double pixel_angle = pixel_angle_of(scene);
  const RenderSettings& rs = scene.render;
  KernelSettings& ks = ks_out.settings;
  ks.eps_per_t = rs.detail * pixel_angle;
  ks.eps_floor = rs.epsilon_floor;
  const double view = measure_view_distance(ks_out, scene.camera.position);
  ks.view_distance = view;
  ks.max_steps = rs.max_steps;
  ks.max_distance = resolve_world(rs.max_distance, view);
  ks.refine_steps = rs.refine_steps;
  // A scene at the classic step takes the shortest step any of its formulas asks for (FormulaInfo).
  ks.relaxation = rs.relaxation;
  if (rs.relaxation == 1)
    for (const KernelNode& node : ks_out.program)
      if (const auto* f = node.kind == KernelNode::kShape ? std::get_if<Fractal>(&node.shape) : nullptr)
        ks.relaxation = std::min(ks.relaxation, f->step_factor());
  ks.normal_offset = rs.normal_offset;
  ks.ao_samples = rs.ao_samples;
  const ResolvedLength ao = resolve(rs.ao_radius, view, pixel_angle);
  ks.ao_world = ao.world;
  ks.ao_per_t = ao.per_t;
  ks.ao_strength = rs.ao_strength;
  ks.shadow_steps = rs.shadow_steps;
  if (rs.shadow_reach) {
    const ResolvedLength reach = resolve(*rs.shadow_reach, view, pixel_angle);
    ks.shadow_world = reach.world;
    ks.shadow_per_t = reach.per_t;
  }
  ks_out.proxies = resolve_proxies(rs, ks_out.roots);
  if (ks_out.proxies != KernelProxies::kOff) {
    // A ray hits where the DE is below epsilon, which reaches past a surface by epsilon times how much the
    // DE underestimates there (up to 3x seen outside a Mandelbox's corners): each proxy grows by
    // kHaloEpsilons times the largest epsilon a primary ray can have inside it,
    // R' = R + h (eps_per_t (distance + R') + floor), and never by more than that at max_distance, where
    // every march ends.
    constexpr double kHaloEpsilons = 4;
    const double e = kHaloEpsilons * ks.eps_per_t, floor = kHaloEpsilons * ks.eps_floor;
    if (ks_out.proxies == KernelProxies::kCells) attach_cells(ks_out, kHaloEpsilons);
    for (KernelRoot& root : ks_out.roots) {
      BoundSphere& b = root.proxy;
      const Vec3d centre{b.center[0], b.center[1], b.center[2]};
      const double at_the_end = b.radius + e * ks.max_distance + floor;
      const double distance = length(centre - scene.camera.position);
      const double grown =
          e < 1 ? std::min(at_the_end, (b.radius + e * distance + floor) / (1 - e)) : at_the_end;
      if (root.box) {  // the box grows by as much, in its leaf's units
        const double local = (grown - b.radius) / ks_out.program[root.begin].xf_d.scale;
        for (int i = 0; i < 3; ++i) {
          root.box_half_d[i] += local;
          root.box_half_f[i] = static_cast<float>(root.box_half_d[i]);
        }
      }
      b.radius = grown;
    }
    ks_out.bounds.clear();  // rays start at the first proxy they meet
    for (const KernelRoot& root : ks_out.roots) ks_out.bounds.push_back(root.proxy);
  }
  const CameraBasis camera = camera_basis(scene.camera);
  for (const Light& l : scene.lights) {
    KernelLight kl;
    kl.directional = l.type == LightType::kDirectional;
    const Vec3d travel =
        l.space == LightSpace::kCamera
            ? camera.right * l.direction.x + camera.up * l.direction.y + camera.forward * l.direction.z
            : l.direction;
    const Vec3d to = normalized(travel * -1);
    kl.to_light[0] = to.x;
    kl.to_light[1] = to.y;
    kl.to_light[2] = to.z;
    kl.position[0] = l.position.x;
    kl.position[1] = l.position.y;
    kl.position[2] = l.position.z;
    kl.shadows = l.shadows && l.type != LightType::kSky;
    kl.softness = l.softness;
    ks_out.lights.push_back(kl);
  }
  // parse_scene refuses more with the place in the file; this guards scenes built in code.
  if (ks_out.lights.size() > static_cast<size_t>(kMaxLights))
    throw failure("the scene has " + std::to_string(ks_out.lights.size()) + " lights; at most " +
                  std::to_string(kMaxLights) + " are supported");

  return ks_out;
}

namespace {

struct Frame {
  KernelScene kernel;
  std::vector<const Material*> materials;
  std::vector<Vec3d> to_light;     // directional lights: unit vector toward the light (world)
  std::vector<double> falloff_r2;  // point lights: falloff_distance^2 (world)
  double fog_density = 0;          // per world unit
  double gain = 1;                 // 2^exposure
  Vec3d eye, forward, right, up;
  double tan_half_fov = 0, aspect = 1;
  bool use_double = false;  // the tracer's lanes are double
  bool mixed = false;       // float lanes on a camera-relative scene (make_camera_relative)
};

// Whether the float march can run camera-relative (KernelScene::camera_relative) on this scene: every
// position it compares with the scene's must be relative. Several roots under proxies are compared point
// by point with their proxies (Tracer::de_near), and a cut face's colour is an interior estimate at the
// absolute point (Tracer::cut_face_code): those stay in double.
bool can_march_camera_relative(const KernelScene& ks) {
  return !ks.colours_cut_faces && (ks.proxies == KernelProxies::kOff || ks.roots.size() == 1);
}

// Makes ks camera-relative about `eye`. Centres rounded to float move by up to 2^-24 of their distance
// from the camera, so each bound and proxy grows by 8 times that (a ray must never start past a surface
// that a tight bound, a sphere's, touches). A root's box and cells only narrow where rays march: dropped.
void make_camera_relative(KernelScene& ks, const Vec3d& eye) {
  ks.camera_relative = true;
  const double origin[3] = {eye.x, eye.y, eye.z};
  std::copy(origin, origin + 3, ks.origin);
  const auto relative = [&](BoundSphere& b) {
    for (int i = 0; i < 3; ++i) b.center[i] -= origin[i];
    const double distance = length(Vec3d{b.center[0], b.center[1], b.center[2]});
    b.radius += 8 * 0x1p-24 * (distance + b.radius);
  };
  for (BoundSphere& b : ks.bounds) relative(b);
  for (KernelRoot& root : ks.roots) {
    relative(root.proxy);
    root.box = false;
    root.cells = nullptr;
  }
  for (KernelLight& l : ks.lights)
    for (int i = 0; i < 3; ++i) l.position[i] -= origin[i];
}

Frame build_frame(const Scene& scene) {
  Frame f;
  f.kernel = build_kernel_scene(scene, &f.materials);
  const double view = f.kernel.settings.view_distance;
  for (const KernelLight& l : f.kernel.lights)
    f.to_light.push_back({l.to_light[0], l.to_light[1], l.to_light[2]});
  for (const Light& l : scene.lights) {
    const double r0 = resolve_world(l.falloff_distance, view);
    f.falloff_r2.push_back(r0 * r0);
  }
  f.fog_density = scene.fog.distance ? 1 / resolve_world(*scene.fog.distance, view) : scene.fog.density;
  f.gain = std::exp2(scene.camera.exposure);
  const Camera& cam = scene.camera;
  f.eye = cam.position;
  const CameraBasis basis = camera_basis(cam);
  f.forward = basis.forward;
  f.right = basis.right;
  f.up = basis.up;
  f.tan_half_fov = std::tan(cam.fov * kPi / 360);
  f.aspect = static_cast<double>(scene.output.width) / scene.output.height;

  const KernelSettings& ks = f.kernel.settings;
  const RenderSettings& rs = scene.render;
  // Float carries ~7 digits of a coordinate: once epsilon near the camera's focus drops below ~64 float
  // ulps of the coordinates, switch to double (deep zooms).
  const double focus = length(cam.target - cam.position);
  const double coord = std::max({1.0, length(cam.position), length(cam.target)});
  const double eps_at_focus = std::max(ks.eps_per_t * focus, ks.eps_floor);
  const bool float_ok = eps_at_focus > 64 * std::numeric_limits<float>::epsilon() * coord;
  // Beyond float, auto marches in float relative to the camera with the DE's first iterations in double
  // (mixed) where the scene allows it, and in double elsewhere.
  const bool mixed = rs.precision == Precision::kMixed || (rs.precision == Precision::kAuto && !float_ok);
  if (mixed && can_march_camera_relative(f.kernel)) {
    make_camera_relative(f.kernel, f.eye);
    f.mixed = true;
  } else {
    f.use_double = rs.precision == Precision::kDouble || mixed;
  }
  return f;
}

// The primary ray through the point (u, v) of the image, in [0, 1] from the top left corner.
Vec3d ray_direction(const Frame& f, double u, double v) {
  const double x = (2 * u - 1) * f.tan_half_fov * f.aspect;
  const double y = (1 - 2 * v) * f.tan_half_fov;
  return normalized(f.forward + (f.right * x + f.up * y));
}

// Deterministic per-sample random numbers: a hash of (frame, pixel, sample), never global state.
// One 64-bit finaliser (splitmix64's) over the packed key; its two halves give the two offsets.
uint64_t sample_hash(int frame, int x, int y, int sample) {
  uint64_t h = static_cast<uint64_t>(static_cast<uint32_t>(frame)) * 0x9E3779B97F4A7C15ull;
  h ^= (static_cast<uint64_t>(static_cast<uint32_t>(y)) << 40) ^
       (static_cast<uint64_t>(static_cast<uint32_t>(x)) << 16) ^
       static_cast<uint64_t>(static_cast<uint32_t>(sample));
  h ^= h >> 30;
  h *= 0xBF58476D1CE4E5B9ull;
  h ^= h >> 27;
  h *= 0x94D049BB133111EBull;
  h ^= h >> 31;
  return h;
}
double unit(uint32_t bits) { return (bits >> 8) * (1.0 / 16777216.0); }
// Tent reconstruction filter of radius 1 pixel, importance-sampled: offsets follow its density, so
// every sample weighs the same and no sample crosses into another tile's pixels.
double tent(double u) { return u < 0.5 ? std::sqrt(2 * u) - 1 : 1 - std::sqrt(2 - 2 * u); }

Vec3d palette_color(const Material& m, double trap) {
  if (m.palette.empty()) return m.color;
  if (m.palette.size() == 1) return m.palette[0];
  double x = trap * m.trap_scale;
  x -= std::floor(x);
  const double pos = x * (m.palette.size() - 1);
  const size_t i = std::min(static_cast<size_t>(pos), m.palette.size() - 2);
  const double f = pos - i;
  return m.palette[i] * (1 - f) + m.palette[i + 1] * f;
}

// What the tracer leaves in a cut face's trap (kernel/trace.h: cut_face_code, -(1 + period + rate)):
// the period of the cycle (0: none found) and its attraction rate.
struct CutFaceOrbit {
  double period, rate;
};
CutFaceOrbit decode_cut_face(double code) {
  const double v = -code - 1;  // period + rate
  const double period = std::floor(v);
  return {period, v - period};
}
bool is_cut_face(double trap) { return trap < kCutFaceTrap + 0.5; }

// A cut face's colour: the period's colour, from full at the component's centre to a quarter at its wall;
// no cycle found (the set's boundary region, where orbits have not settled) is near black.
Vec3d cut_face_color(const Material& m, double code) {
  const auto [period, rate] = decode_cut_face(code);
  if (period < 1) return {0.03, 0.03, 0.03};
  const size_t k = static_cast<size_t>(period - 1) % m.interior_palette.size();
  return m.interior_palette[k] * (1 - 0.75 * rate);
}

struct Sample {
  Vec3d rgb;
  double alpha;
};

// The background gradient seen in direction dir (bottom to top along world y).
Vec3d background(const Scene& scene, Vec3d dir) {
  const double v = 0.5 * (dir.y + 1);
  return scene.background.bottom * (1 - v) + scene.background.top * v;
}

template <class T>
Sample compose_linear(const Scene& scene, const Frame& f, const GBuffer<T>& g, size_t i, Vec3d dir) {
  if (g.hit[i] == T(0)) return {background(scene, dir), 0};
  const double t = g.t[i];
  const Vec3d p = f.eye + dir * t;
  const Vec3d n{g.nx[i], g.ny[i], g.nz[i]};
  const size_t obj = std::min(static_cast<size_t>(g.object[i]), f.materials.size() - 1);
  const Material& m = *f.materials[obj];
  const Vec3d albedo = is_cut_face(g.trap[i]) && !m.interior_palette.empty() ? cut_face_color(m, g.trap[i])
                                                                             : palette_color(m, g.trap[i]);
  Vec3d c = hadamard(scene.render.ambient, albedo) * g.ao[i];
  for (size_t li = 0; li < scene.lights.size(); ++li) {
    const Light& light = scene.lights[li];
    if (light.type == LightType::kSky) {  // diffuse only, from the background the normal faces
      const Vec3d sky = hadamard(light.color * (light.intensity * g.ao[i]), background(scene, n));
      c = c + hadamard(sky, albedo * m.diffuse);
      continue;
    }
    Vec3d l;
    double falloff = 1;
    if (light.type == LightType::kDirectional) {
      l = f.to_light[li];
    } else {
      const Vec3d delta = light.position - p;
      const double dist2 = std::max(dot(delta, delta), 1e-30);
      l = delta * (1 / std::sqrt(dist2));
      falloff = f.falloff_r2[li] / dist2;
    }
    const double ndotl = dot(n, l);
    if (ndotl <= 0) continue;
    const Vec3d radiance = light.color * (light.intensity * falloff * g.visibility[li][i]);
    // Blinn-Phong (paper 3.4 uses the reflected vector; the half vector is the standard variant).
    const Vec3d h = normalized(l - dir);
    const double spec = m.ks * std::pow(std::max(dot(n, h), 0.0), m.shininess);
    c = c + hadamard(radiance, albedo * (m.diffuse * ndotl) + Vec3d{spec, spec, spec});
  }
  if (f.fog_density > 0) {
    const double keep = std::exp(-f.fog_density * t);
    c = c * keep + scene.fog.color * (1 - keep);
  }
  return {c, 1};
}

template <class T>
Sample compose(const Scene& scene, const Frame& f, const GBuffer<T>& g, size_t i, Vec3d dir) {
  const Sample s = compose_linear(scene, f, g, i, dir);
  return {s.rgb * f.gain, s.alpha};
}

// Per-thread buffers, reused from tile to tile (a tile's contents never depend on what was there before).
template <class T>
struct TileScratch {
  std::vector<std::pair<int, int>> pixels;
  std::vector<Vec3d> dirs;
  RayBatch<T> rays;
  GBuffer<T> g;
};

template <class T>
void render_tile(const Scene& scene, const Frame& f, const KernelEntry& k, int frame, int x0, int y0,
                 Film& film, KernelCounters& counters) {
  const int w = scene.output.width, h = scene.output.height, spp = scene.output.samples;
  const int x1 = std::min(x0 + kTile, w), y1 = std::min(y0 + kTile, h);
  thread_local TileScratch<T> scratch;
  // Ray order: sample-major, then 4x4 pixel blocks, then pixels within a block (coherent packets).
  auto& pixels = scratch.pixels;
  pixels.clear();
  for (int by = y0; by < y1; by += kBlock)
    for (int bx = x0; bx < x1; bx += kBlock)
      for (int y = by; y < std::min(by + kBlock, y1); ++y)
        for (int x = bx; x < std::min(bx + kBlock, x1); ++x) pixels.emplace_back(x, y);
  const size_t np = pixels.size();
  RayBatch<T>& rays = scratch.rays;
  rays.resize(np * spp);
  std::vector<Vec3d>& dirs = scratch.dirs;
  dirs.resize(np * spp);
  for (int s = 0; s < spp; ++s) {
    for (size_t i = 0; i < np; ++i) {
      const auto [x, y] = pixels[i];
      double jx = 0, jy = 0;
      if (spp > 1) {
        const uint64_t hsh = sample_hash(frame, x, y, s);
        jx = tent(unit(static_cast<uint32_t>(hsh)));
        jy = tent(unit(static_cast<uint32_t>(hsh >> 32)));
      }
      const Vec3d d = ray_direction(f, (x + 0.5 + jx) / w, (y + 0.5 + jy) / h);
      const size_t j = s * np + i;
      dirs[j] = d;
      const Vec3d origin = f.mixed ? Vec3d{0, 0, 0} : f.eye;  // a camera-relative scene's rays start at 0
      rays.ox[j] = static_cast<T>(origin.x);
      rays.oy[j] = static_cast<T>(origin.y);
      rays.oz[j] = static_cast<T>(origin.z);
      rays.dx[j] = static_cast<T>(d.x);
      rays.dy[j] = static_cast<T>(d.y);
      rays.dz[j] = static_cast<T>(d.z);
    }
  }
  GBuffer<T>& g = scratch.g;
  g.resize(rays.count, scene.lights.size());
  if constexpr (sizeof(T) == 4)
    k.trace_f32(f.kernel, rays, g, counters);
  else
    k.trace_f64(f.kernel, rays, g, counters);

  for (size_t i = 0; i < np; ++i) {
    const auto [x, y] = pixels[i];
    double r = 0, gr = 0, b = 0, a = 0, steps = 0, iters = 0;
    for (int s = 0; s < spp; ++s) {
      const size_t j = s * np + i;
      const Sample smp = compose(scene, f, g, j, dirs[j]);
      r += smp.rgb.x;
      gr += smp.rgb.y;
      b += smp.rgb.z;
      a += smp.alpha;
      steps += g.steps[j];
      iters += g.iterations[j];
    }
    const double inv = 1.0 / spp;
    film.at(Film::kR, x, y) = static_cast<float>(r * inv);
    film.at(Film::kG, x, y) = static_cast<float>(gr * inv);
    film.at(Film::kB, x, y) = static_cast<float>(b * inv);
    film.at(Film::kA, x, y) = static_cast<float>(a * inv);
    const bool hit0 = g.hit[i] != T(0);
    film.at(Film::kZ, x, y) = hit0 ? static_cast<float>(g.t[i]) : std::numeric_limits<float>::infinity();
    film.at(Film::kNX, x, y) = static_cast<float>(g.nx[i]);
    film.at(Film::kNY, x, y) = static_cast<float>(g.ny[i]);
    film.at(Film::kNZ, x, y) = static_cast<float>(g.nz[i]);
    film.at(Film::kSteps, x, y) = static_cast<float>(steps);
    film.at(Film::kIterations, x, y) = static_cast<float>(iters);
    if (film.has(Film::kInteriorPeriod)) {
      CutFaceOrbit orbit{0, 0};
      if (hit0 && is_cut_face(g.trap[i])) {
        orbit = decode_cut_face(g.trap[i]);
        if (orbit.period < 1) orbit = {0, 1};  // no cycle found: at the wall, as far as the pass can say
      }
      film.at(Film::kInteriorPeriod, x, y) = static_cast<float>(orbit.period);
      film.at(Film::kInteriorAttraction, x, y) = static_cast<float>(orbit.rate);
    }
  }
}

}  // namespace

std::vector<std::string> available_simd_targets() {
  std::vector<std::string> names;
  for (const auto& e : kernel_entries()) names.push_back(e.name);
  return names;
}

std::string best_simd_target() { return kernel_entries().front().name; }

// The scene's frame without proxies, for questions about the camera and precision, which proxies do not
// change: "cells" would build shells here (check, timeline loading), outside any render's thread budget.
namespace {
Frame frame_without_proxies(const Scene& scene) {
  Scene plain = scene;
  plain.render.proxies = Proxies::kOff;
  return build_frame(plain);
}
}  // namespace

KernelScene frame_kernel_scene(const Scene& scene) { return build_frame(scene).kernel; }

bool renders_in_double(const Scene& scene) {
  const Frame f = frame_without_proxies(scene);
  return f.use_double || f.mixed;
}

std::string frame_precision(const Scene& scene) {
  const Frame f = frame_without_proxies(scene);
  return f.mixed ? "mixed" : f.use_double ? "double" : "float";
}

double view_distance(const Scene& scene) {
  return frame_without_proxies(scene).kernel.settings.view_distance;
}

double epsilon_at(const Scene& scene, double t) {
  return std::max(scene.render.detail * pixel_angle_of(scene) * t, scene.render.epsilon_floor);
}

Vec3d pixel_direction(const Scene& scene, double x, double y) {
  return ray_direction(frame_without_proxies(scene), x / scene.output.width, y / scene.output.height);
}

std::optional<double> cast_ray(const Scene& scene, const Vec3d& origin, const Vec3d& dir, double epsilon) {
  // Proxies off: their halo is sized for the frame's epsilon and camera, and this ray has its own.
  Scene plain = scene;
  plain.render.proxies = Proxies::kOff;
  KernelScene ks = build_kernel_scene(plain);
  ks.settings.eps_per_t = 0;  // epsilon(t) = max(0 * t, floor): the same everywhere along the ray
  ks.settings.eps_floor = epsilon;
  ks.settings.max_steps = 100000;
  ks.settings.relaxation = 1;
  ks.settings.ao_samples = 0;
  ks.lights.clear();
  RayBatch<double> ray;
  ray.resize(1);
  ray.ox[0] = origin.x;
  ray.oy[0] = origin.y;
  ray.oz[0] = origin.z;
  const Vec3d d = normalized(dir);
  ray.dx[0] = d.x;
  ray.dy[0] = d.y;
  ray.dz[0] = d.z;
  GBuffer<double> g;
  g.resize(1, 0);
  KernelCounters counters;
  kernel_entries().back().trace_f64(ks, ray, g, counters);
  if (g.hit[0] == 0) return std::nullopt;
  return g.t[0];
}

Film render_frame(const Scene& scene, int frame, const RenderOptions& options, RenderStats* stats) {
  const auto start = std::chrono::steady_clock::now();
  const KernelEntry& kernel = find_kernel(options.simd);
  const int threads = options.threads > 0 ? options.threads : tbb::this_task_arena::max_concurrency();
  tbb::task_arena arena(threads);
  Frame f;
  // In the arena: shells of cells are built with the render's threads (cell_shell.h).
  arena.execute([&] { f = build_frame(scene); });
  f.kernel.settings.time_primary_march = options.time_primary_march;
  f.kernel.settings.record_primary_march = options.record_primary_march;
  const int w = scene.output.width, h = scene.output.height;
  // Every tile writes all of its pixels; the interior pass's planes where cut faces are coloured by period.
  Film film = Film::uninitialized(w, h, f.kernel.colours_cut_faces);
  const int tiles_x = (w + kTile - 1) / kTile, tiles_y = (h + kTile - 1) / kTile;
  std::mutex counters_mutex;
  KernelCounters total;
  const int tile_count = tiles_x * tiles_y;
  const int report_every = std::max(1, tile_count / 50);
  std::atomic<int> tiles_done{0};
  if (options.record_primary_march && f.kernel.proxies != KernelProxies::kOff && f.kernel.roots.size() > 1)
    throw failure("recording the primary march needs render.proxies off for a scene of several objects");
  if (options.record_primary_march && threads != 1)
    throw failure("recording the primary march needs one render thread (asked for " +
                  std::to_string(threads) + ")");
  double proxy_build_seconds = 0;
  arena.execute([&] {
    // Built in the arena, so that Embree's (TBB) threads are the render's.
    if (f.kernel.proxies != KernelProxies::kOff && f.kernel.roots.size() >= options.proxy_bvh_min_roots) {
      const auto build_start = std::chrono::steady_clock::now();
      f.kernel.bvh = std::make_shared<const ProxyBvh>(root_proxies(f.kernel),
                                                      length(f.eye) + f.kernel.settings.max_distance);
      proxy_build_seconds = seconds_since(build_start);
    }
    tbb::parallel_for(tbb::blocked_range<int>(0, tile_count, 1), [&](const tbb::blocked_range<int>& range) {
      KernelCounters local;
      for (int tile = range.begin(); tile != range.end(); ++tile) {
        if (options.cancel && options.cancel->load(std::memory_order_relaxed)) break;
        const int x0 = (tile % tiles_x) * kTile, y0 = (tile / tiles_x) * kTile;
        if (f.use_double)
          render_tile<double>(scene, f, kernel, frame, x0, y0, film, local);
        else
          render_tile<float>(scene, f, kernel, frame, x0, y0, film, local);
        const int done = tiles_done.fetch_add(1) + 1;
        if (options.progress && done % report_every == 0)
          options.progress(static_cast<double>(done) / tile_count);
      }
      std::lock_guard lock(counters_mutex);
      total.add(local);  // integer sums: order does not matter
    });
  });
  if (options.cancel && options.cancel->load())
    throw Error(ExitCode::kInterrupted, "the render was interrupted");
  if (stats) {
    stats->rays = static_cast<uint64_t>(w) * h * scene.output.samples;
    stats->de_evaluations = total.de_evaluations;
    stats->object_evaluations = total.object_evaluations;
    stats->de_iterations = total.de_iterations;
    stats->primary_de_iterations = total.primary_de_iterations;
    stats->lane_slots = total.lane_slots;
    stats->primary_march_seconds = static_cast<double>(total.primary_march_ns) * 1e-9;
    stats->simd_target = kernel.name;
    stats->precision = f.mixed ? "mixed" : f.use_double ? "double" : "float";
    stats->view_distance = f.kernel.settings.view_distance;
    stats->proxies = f.kernel.proxies == KernelProxies::kOff      ? "off"
                     : f.kernel.proxies == KernelProxies::kBounds ? "bounds"
                                                                  : "cells";
    for (const KernelRoot& root : f.kernel.roots)
      if (root.cells) {
        ++stats->cell_roots;
        stats->cells += root.cells->count;
        stats->cell_bytes += root.cells->bytes;
      }
    stats->cell_shells_built = f.kernel.cell_shells_built;
    stats->cell_build_seconds = f.kernel.cell_build_seconds;
    stats->proxy_roots = f.kernel.proxies == KernelProxies::kOff ? 0 : f.kernel.roots.size();
    stats->proxy_bvh = f.kernel.bvh != nullptr;
    stats->proxy_build_seconds = proxy_build_seconds;
    stats->seconds = seconds_since(start);
  }
  return film;
}

}  // namespace bulbfarm
