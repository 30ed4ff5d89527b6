// The formula interface. A formula is one header in renderer/shapes/formulas/ plus one line in
// renderer/shapes/formulas.h. The header declares:
//  - a plain struct of its parameters with `static constexpr FormulaInfo kInfo` and `static constexpr
//    auto params()`, the table that the parser, `check`, `bulbfarm formulas`, the scene reference, the
//    fuzzer and `import-fract` all read (nothing else names a formula's fields);
//  - optionally `void validate(JsonReader&) const` for rules across fields, and `double bound_radius()`;
//  - optionally `double interior_power() const`: the n of a power map z -> z^n + c, whose iterate's
//    derivative is n |z|^(n-1) in the conformal approximation the log DE makes. A formula with one can be
//    drawn from inside ("interior": true; fractal_orbit.h's interior estimate);
//  - in its kernel section (re-included per SIMD target), `iterate(const S&, Orbit<F>&)`: one iteration
//    written once on the lane type F, which updates z and the running derivative dr. The orbit loop, the
//    addition of c, bailout, orbit trap and the distance estimate are the Fractal's (fractal.h).
#ifndef BULBFARM_SHAPES_FORMULA_H_
#define BULBFARM_SHAPES_FORMULA_H_

#include <array>
#include <cmath>
#include <cstdint>
#include <variant>

#include "base/vec3d.h"

namespace bulbfarm {

// How a formula's orbit carries its derivative, which chooses the distance estimate (fractal.h).
// The names are Mandelbulber2's DE functions, so that its rules for hybrids carry over (fractal.h).
enum class Derivative : uint8_t {
  kLog,             // a running scalar derivative of a power map: DE = 0.5 |z| ln|z| / dr
  kLinear,          // a running scale of folds and affine maps: DE = |z| / dr
  kIfs,             // a linear scale, with the IFS estimate (|z| - 2) / dr when the formula runs alone
  kPseudoKleinian,  // a linear scale, with the cylinder estimate max(rxy - size, |rxy z| / |z|) / dr
  kNone,            // no derivative carried: the delta DE (gradient of |z|) with the log estimate
};

// One parameter of a formula: its JSON name, the member it sets, its range and its one-sentence doc.
// kChoice parameters are int members holding the index of one of `choices`.
template <class S>
struct Param {
  const char* name;
  std::variant<double S::*, int S::*, bool S::*, Vec3d S::*> member;
  double min = -1e300, max = 1e300;  // inclusive; numbers, integers and each vec3 component
  const char* doc = "";
  const char* mb2_key = "";  // the Mandelbulber2 .fract key it imports from ("" when it has none)
  std::array<const char*, 6> choices{};
  bool angle = false;  // degrees (a documentation unit; Mandelbulber2 stores these in degrees too)
};

constexpr double kPi = 3.14159265358979323846;
constexpr double kDegree = kPi / 180;

// A bound for the quadratic escape-time maps (Mandelbrot-like sets lie within radius 2; a Julia set within
// the radius where |z|^2 - |c| > |z|), with a margin for the surface of a finite orbit.
inline double quadratic_bound(const Vec3d* julia_c) {
  if (!julia_c) return 2.5;
  const double cn = std::sqrt(julia_c->x * julia_c->x + julia_c->y * julia_c->y + julia_c->z * julia_c->z);
  return std::fmax(2.0, (1 + std::sqrt(1 + 4 * cn)) / 2) + 0.5;
}

struct FormulaInfo {
  const char* name;           // JSON "type" of a one-formula object, "formula" of a hybrid's slot
  const char* title;          // for people: "Menger sponge"
  const char* doc;            // one sentence
  const char* mandelbulber2;  // the Mandelbulber2 2.20 formula with the same mathematics, "" if none
  int mb2_id;                 // its formula_N number in a .fract file; -1 if none
  Derivative derivative;
  bool adds_c;     // escape-time: c (the point, or the Julia constant) is added after each iteration
  int iterations;  // default iteration count of a one-formula object
  double bailout;  // default bailout radius of a one-formula object
  // The march's step as a fraction of the estimate, where the estimate overestimates too much for full
  // steps to find the surface Mandelbulber2 draws (measured against it: scripts/mandelbulber2-match.py).
  double step_factor = 1;
};

// A rotation a formula applies per iteration, built once when the formula is prepared (never in the
// orbit loop). v' = Rz Ry Rx v: about x first, then y, then z (Mandelbulber2's SetRotation2 order).
struct Rotation3 {
  double m[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  bool identity = true;

  static Rotation3 xyz_degrees(const Vec3d& degrees) {
    constexpr double kRad = 3.14159265358979323846 / 180;
    Rotation3 r;
    const double a[3] = {degrees.x * kRad, degrees.y * kRad, degrees.z * kRad};
    for (int axis = 2; axis >= 0; --axis) {  // m = Rz * Ry * Rx, built left to right
      if (a[axis] == 0) continue;
      const double s = std::sin(a[axis]), c = std::cos(a[axis]);
      double q[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
      const int i = (axis + 1) % 3, j = (axis + 2) % 3;  // the plane it turns: (y,z), (z,x), (x,y)
      q[i * 3 + i] = c;
      q[j * 3 + j] = c;
      q[i * 3 + j] = -s;
      q[j * 3 + i] = s;
      double out[9];
      for (int row = 0; row < 3; ++row)
        for (int col = 0; col < 3; ++col)
          out[row * 3 + col] =
              r.m[row * 3] * q[col] + r.m[row * 3 + 1] * q[3 + col] + r.m[row * 3 + 2] * q[6 + col];
      for (int k = 0; k < 9; ++k) r.m[k] = out[k];
      r.identity = false;
    }
    return r;
  }
};

}  // namespace bulbfarm
#endif

#if defined(BULBFARM_SHAPES_FORMULA_KERNEL_) == defined(HWY_TARGET_TOGGLE)
#ifdef BULBFARM_SHAPES_FORMULA_KERNEL_
#undef BULBFARM_SHAPES_FORMULA_KERNEL_
#else
#define BULBFARM_SHAPES_FORMULA_KERNEL_
#endif
#include <limits>
#include <type_traits>

#include "renderer/lanes/lane_math.h"
#include "renderer/lanes/types.h"
HWY_BEFORE_NAMESPACE();
namespace bulbfarm::HWY_NAMESPACE {

// The state one iteration reads and writes. r = |z| on entry (never below 1e-30), as Mandelbulber2's
// aux.r; c is what the loop adds (the point itself, or the Julia constant); point is the point.
template <class F>
struct Orbit {
  Vec3<F> z;
  F dr;
  F r;
  Vec3<F> c;
  Vec3<F> point;
};

// How the orbit loop adds c after an iteration of a formula that adds it (a formula may overload this).
template <class F, class S>
HWY_INLINE void add_c(const S&, Orbit<F>& o) {
  o.z = o.z + o.c;
}

// How much more than the conformal n |z|^(n-1) an interior formula's iterate stretches its most
// stretched direction at z (|z| = r); 1 for a conformal map. A formula with interior_power() may overload it.
template <class F, class S>
HWY_INLINE F interior_stretch(const S&, const Vec3<F>&, F) {
  return F(static_cast<Elem<F>>(1));
}

// One iteration of the interior estimate's orbit (fractal_orbit.h): the formula's own, unless it has a
// faster form of the same map.
template <class F, class S>
HWY_INLINE void interior_iterate(const S& s, Orbit<F>& o) {
  iterate(s, o);
}

// A formula's scalar parameter as the lane type.
template <class F, class V, std::enable_if_t<std::is_arithmetic_v<V>, int> = 0>
HWY_INLINE F lane(V v) {
  return F(static_cast<Elem<F>>(v));
}
template <class F>
HWY_INLINE Vec3<F> lane(const Vec3d& v) {
  return {lane<F>(v.x), lane<F>(v.y), lane<F>(v.z)};
}

// asin(x) for x in [-1, 1], as atan2(x, sqrt((1-x)(1+x))): accurate near 0 as well as near +-1.
template <class F>
HWY_INLINE F asin(F x) {
  const F one = lane<F>(1);
  return atan2(x, sqrt(max((one - x) * (one + x), lane<F>(0))));
}

template <class F>
HWY_INLINE Vec3<F> rotate(const Rotation3& r, const Vec3<F>& v) {
  if (r.identity) return v;
  const double* m = r.m;
  return {lane<F>(m[0]) * v.x + lane<F>(m[1]) * v.y + lane<F>(m[2]) * v.z,
          lane<F>(m[3]) * v.x + lane<F>(m[4]) * v.y + lane<F>(m[5]) * v.z,
          lane<F>(m[6]) * v.x + lane<F>(m[7]) * v.y + lane<F>(m[8]) * v.z};
}

// (a + ib)^n by repeated squaring, n >= 1 uniform across lanes.
template <class F>
HWY_INLINE void complex_power(F a, F b, int n, F* re, F* im) {
  F rr = lane<F>(1), ri = lane<F>(0);
  bool started = false;
  while (n > 0) {
    if (n & 1) {
      if (started) {
        const F t = rr * a - ri * b;
        ri = rr * b + ri * a;
        rr = t;
      } else {
        rr = a;
        ri = b;
        started = true;
      }
    }
    n >>= 1;
    if (n) {
      const F t = a * a - b * b;
      b = (a + a) * b;
      a = t;
    }
  }
  *re = rr;
  *im = ri;
}

// Sorts three lanes' values so that x >= y >= z (the octant folds of IFS formulas).
template <class F>
HWY_INLINE void sort_descending(F& x, F& y, F& z) {
  F t = max(x, y);
  y = min(x, y);
  x = t;
  t = max(x, z);
  z = min(x, z);
  x = t;
  t = max(y, z);
  z = min(y, z);
  y = t;
}

template <class F>
HWY_INLINE F sign_of(F x) {  // -1 or 1 (1 at 0)
  return select(x < lane<F>(0), lane<F>(-1), lane<F>(1));
}

}  // namespace bulbfarm::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();
#endif
