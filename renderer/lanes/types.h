// Small value types shared by all kernels, templated on the lane type F (see lanes.h).
#if defined(BULBFARM_KERNEL_TYPES_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef BULBFARM_KERNEL_TYPES_H_
#undef BULBFARM_KERNEL_TYPES_H_
#else
#define BULBFARM_KERNEL_TYPES_H_
#endif

#include "renderer/lanes/lanes.h"

HWY_BEFORE_NAMESPACE();
namespace bulbfarm::HWY_NAMESPACE {

template <class F>
struct Vec3 {
  F x, y, z;
  HWY_INLINE Vec3() : x(F(Elem<F>(0))), y(F(Elem<F>(0))), z(F(Elem<F>(0))) {}
  HWY_INLINE Vec3(F a, F b, F c) : x(a), y(b), z(c) {}
  friend HWY_INLINE Vec3 operator+(const Vec3& a, const Vec3& b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
  friend HWY_INLINE Vec3 operator-(const Vec3& a, const Vec3& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
  friend HWY_INLINE Vec3 operator-(const Vec3& a) { return {-a.x, -a.y, -a.z}; }
  friend HWY_INLINE Vec3 operator*(const Vec3& a, F s) { return {a.x * s, a.y * s, a.z * s}; }
};

template <class F>
HWY_INLINE F dot(const Vec3<F>& a, const Vec3<F>& b) {
  return a.x * b.x + a.y * b.y + a.z * b.z;
}
template <class F>
HWY_INLINE F length(const Vec3<F>& a) {
  return sqrt(dot(a, a));
}
template <class F>
HWY_INLINE Vec3<F> select(MaskOf<F> m, const Vec3<F>& a, const Vec3<F>& b) {
  return {select(m, a.x, b.x), select(m, a.y, b.y), select(m, a.z, b.z)};
}
// p + d * t, the point on a ray.
template <class F>
HWY_INLINE Vec3<F> along(const Vec3<F>& p, const Vec3<F>& d, F t) {
  return {p.x + d.x * t, p.y + d.y * t, p.z + d.z * t};
}

// What a distance estimator returns per lane: a lower bound on the distance to the surface, the orbit trap
// (for colouring), how many fractal iterations it spent, and which leaf object (as a float id) is nearest.
template <class F>
struct DeSample {
  F d;
  F trap;
  F iterations;
  F object;
};

template <class F>
HWY_INLINE DeSample<F> select(MaskOf<F> m, const DeSample<F>& a, const DeSample<F>& b) {
  return {select(m, a.d, b.d), select(m, a.trap, b.trap), select(m, a.iterations, b.iterations),
          select(m, a.object, b.object)};
}

}  // namespace bulbfarm::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#endif  // toggle guard
