// Knighty's kaleidoscopic IFS: reflect z into one cell of a symmetry group (abs folds and plane folds),
// rotate, scale about a vertex. The group's planes come from Mandelbulber2's presets. Distance
// (|z| - 2) / dr. Mandelbulber2: kaleidoscopic_ifs (id 10, KaleidoscopicIfsIteration), whose defaults
// enable no plane (a point): its presets are what people use, and `planes` names them.
#ifndef BULBFARM_SHAPES_FORMULAS_KALEIDOSCOPIC_IFS_H_
#define BULBFARM_SHAPES_FORMULAS_KALEIDOSCOPIC_IFS_H_

#include "renderer/shapes/formula.h"

namespace bulbfarm {

struct KaleidoscopicIfs {
  static constexpr FormulaInfo kInfo{
      "kaleidoscopic_ifs",
      "Kaleidoscopic IFS",
      "Knighty's kaleidoscopic IFS with an octahedral, Menger, icosahedral or dodecahedral symmetry.",
      "kaleidoscopic_ifs (id 10, KaleidoscopicIfsIteration)",
      10,
      Derivative::kIfs,
      false,
      12,
      100};
  enum Planes : int { kOctahedral, kMenger, kIcosahedral, kDodecahedral };
  int planes = kOctahedral;
  double scale = 2;
  Vec3d offset{1, 0, 0};
  Vec3d rotation{0, 0, 0};
  // Derived by prepare(): the preset's plane normals (unit) and the rotation about the offset.
  Vec3d normal[3];
  int normals = 0;
  bool fold_abs = true;
  Rotation3 rotation_matrix;

  static constexpr auto params() {
    using S = KaleidoscopicIfs;
    return std::array{
        Param<S>{
            "planes",
            &S::planes,
            0,
            3,
            "the symmetry: Mandelbulber2's octahedron, Menger sponge, icosahedron or dodecahedron preset",
            "",
            {"octahedral", "menger", "icosahedral", "dodecahedral"}},
        Param<S>{"scale", &S::scale, 1.01, 10, "the IFS scale about the offset vertex", "IFS_scale"},
        Param<S>{"offset", &S::offset, -10, 10, "the vertex the scale is taken about", "IFS_offset"},
        Param<S>{"rotation",
                 &S::rotation,
                 -360,
                 360,
                 "a rotation about the offset after the folds (degrees)",
                 "IFS_rotation",
                 {},
                 true},
    };
  }
  void prepare() {
    const double phi = (1 + std::sqrt(5.0)) / 2, phi2 = phi * phi;
    auto unit = [](Vec3d v) {
      const double n = std::sqrt(v.x * v.x + v.y * v.y + v.z * v.z);
      return Vec3d{v.x / n, v.y / n, v.z / n};
    };
    normals = 0;
    fold_abs = true;
    switch (planes) {
      case kOctahedral:
      case kMenger:
        normal[normals++] = unit({1, -1, 0});
        normal[normals++] = unit({1, 0, -1});
        normal[normals++] = unit({0, 1, -1});
        break;
      case kIcosahedral:
        normal[normals++] = unit({-phi2, 1, phi});
        normal[normals++] = unit({phi, -phi2, 1});
        break;
      default:
        normal[normals++] = unit({phi2, 1, -phi});
        normal[normals++] = unit({-phi, phi2, 1});
        normal[normals++] = unit({1, -phi, phi2});
    }
    // Mandelbulber2 applies IFS_rotation with its components' roles swapped (SetRotation3: z, y, x).
    rotation_matrix = Rotation3::xyz_degrees({rotation.z, rotation.y, rotation.x});
  }
  double bound_radius(const Vec3d*) const {
    return std::sqrt(offset.x * offset.x + offset.y * offset.y + offset.z * offset.z) * 1.5 + 1.0;
  }
};

}  // namespace bulbfarm
#endif

#if defined(BULBFARM_SHAPES_FORMULAS_KALEIDOSCOPIC_IFS_KERNEL_) == defined(HWY_TARGET_TOGGLE)
#ifdef BULBFARM_SHAPES_FORMULAS_KALEIDOSCOPIC_IFS_KERNEL_
#undef BULBFARM_SHAPES_FORMULAS_KALEIDOSCOPIC_IFS_KERNEL_
#else
#define BULBFARM_SHAPES_FORMULAS_KALEIDOSCOPIC_IFS_KERNEL_
#endif
#include "renderer/shapes/formula.h"
HWY_BEFORE_NAMESPACE();
namespace bulbfarm::HWY_NAMESPACE {

template <class F>
HWY_INLINE void iterate(const KaleidoscopicIfs& f, Orbit<F>& o) {
  Vec3<F> z = o.z;
  if (f.fold_abs) z = Vec3<F>(abs(z.x), abs(z.y), abs(z.z));
  // Each plane folds z to the side where z.n >= 0 (a reflection where z.n < 0).
  for (int i = 0; i < f.normals; ++i) {
    const Vec3<F> n = lane<F>(f.normal[i]);
    const F t = dot(z, n);
    z = z - n * (lane<F>(2) * min(t, lane<F>(0)));
  }
  const Vec3<F> offset = lane<F>(f.offset);
  if (!f.rotation_matrix.identity) z = rotate(f.rotation_matrix, z - offset) + offset;
  const F s = lane<F>(f.scale), s1 = lane<F>(f.scale - 1);
  z = z * s;
  if (f.planes == KaleidoscopicIfs::kMenger) {
    z.x = z.x - offset.x * s1;
    z.y = z.y - offset.y * s1;
    z.z = select(z.z > lane<F>(0.5) * offset.z * s1, z.z - offset.z * s1, z.z);
  } else {
    z = z - offset * s1;
  }
  o.z = z;
  o.dr = o.dr * abs(s);
}

}  // namespace bulbfarm::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();
#endif
