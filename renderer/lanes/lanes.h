// The lane types every kernel is written against. A kernel is a template on F, the lane type: `float` or
// `double` (one ray, the readable reference) or Simd<D> (one Highway vector of rays). Kernels use only the
// operators and the free functions below, so one source serves every width. Each op here is exact (IEEE
// add/sub/mul/div/sqrt, min/max/select/floor) and nothing is fused, so every width gives identical bits.
//
// Re-included once per SIMD target (Highway's foreach_target), hence the toggle guard and HWY_NAMESPACE.
#if defined(BULBFARM_KERNEL_LANES_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef BULBFARM_KERNEL_LANES_H_
#undef BULBFARM_KERNEL_LANES_H_
#else
#define BULBFARM_KERNEL_LANES_H_
#endif

#include <bit>
#include <cmath>
#include <cstdint>
#include <type_traits>

#include <hwy/highway.h>

HWY_BEFORE_NAMESPACE();
namespace bulbfarm::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

// ---- one ray: float or double ------------------------------------------------------------------------
// clang-format off
// (one-line definitions read best as a table)
// min/max mirror x86 minps/maxps (second operand when unordered or equal) so scalar matches SIMD bitwise.
template <class T, std::enable_if_t<std::is_floating_point_v<T>, int> = 0>
HWY_INLINE T min(T a, T b) { return a < b ? a : b; }
template <class T, std::enable_if_t<std::is_floating_point_v<T>, int> = 0>
HWY_INLINE T max(T a, T b) { return a > b ? a : b; }
template <class T, std::enable_if_t<std::is_floating_point_v<T>, int> = 0>
HWY_INLINE T select(bool m, T a, T b) { return m ? a : b; }
template <class T, std::enable_if_t<std::is_floating_point_v<T>, int> = 0>
HWY_INLINE T abs(T a) { return std::fabs(a); }
template <class T, std::enable_if_t<std::is_floating_point_v<T>, int> = 0>
HWY_INLINE T sqrt(T a) { return std::sqrt(a); }
template <class T, std::enable_if_t<std::is_floating_point_v<T>, int> = 0>
HWY_INLINE T floor(T a) { return std::floor(a); }
HWY_INLINE bool any(bool m) { return m; }
HWY_INLINE bool all(bool m) { return m; }
HWY_INLINE size_t count_true(bool m) { return m ? 1 : 0; }
// clang-format on

// The IEEE-754 layout the bit-level helpers below work on, for T = float or double.
template <class T>
struct FloatBits {
  using U = std::conditional_t<sizeof(T) == 4, uint32_t, uint64_t>;
  using S = std::make_signed_t<U>;
  static constexpr int kMant = sizeof(T) == 4 ? 23 : 52;
  static constexpr S kBias = sizeof(T) == 4 ? 127 : 1023;
  static constexpr U kMantMask = (U{1} << kMant) - 1;
  static constexpr U kExponentMask = static_cast<U>(2 * kBias + 1) << kMant;
  static constexpr U kTwiceBias = static_cast<U>(2 * kBias) << kMant;
};

// x = m * 2^e with m in [1, 2), for finite x > 0 (normal numbers); e is returned as an integer-valued T.
template <class T, std::enable_if_t<std::is_floating_point_v<T>, int> = 0>
HWY_INLINE T split_exponent(T x, T* exponent) {
  using B = FloatBits<T>;
  const typename B::U bits = std::bit_cast<typename B::U>(x);
  *exponent = static_cast<T>(static_cast<typename B::S>(bits >> B::kMant) - B::kBias);
  return std::bit_cast<T>((bits & B::kMantMask) | (static_cast<typename B::U>(B::kBias) << B::kMant));
}
// 2^n for an integer-valued n inside the normal exponent range.
template <class T, std::enable_if_t<std::is_floating_point_v<T>, int> = 0>
HWY_INLINE T pow2i(T n) {
  using B = FloatBits<T>;
  return std::bit_cast<T>(static_cast<typename B::U>(static_cast<typename B::S>(n) + B::kBias) << B::kMant);
}

// 2^-e where 2^e <= |x| < 2^(e+1): a power-of-two scale that brings |x| into [1, 2), straight from the
// exponent bits (no conversions, so it is short on a dependency chain). For |x| below the normal range it
// gives 2^(bias); 2^-e itself must be a normal number (|x| < 2^127 in float).
template <class T, std::enable_if_t<std::is_floating_point_v<T>, int> = 0>
HWY_INLINE T inverse_pow2_floor(T x) {
  using B = FloatBits<T>;
  return std::bit_cast<T>(
      static_cast<typename B::U>(B::kTwiceBias - (std::bit_cast<typename B::U>(x) & B::kExponentMask)));
}

// ---- a vector of rays ---------------------------------------------------------------------------------
template <class D>
struct SimdMask {
  hn::Mask<D> m;
  friend HWY_INLINE SimdMask operator&(SimdMask a, SimdMask b) { return {hn::And(a.m, b.m)}; }
  friend HWY_INLINE SimdMask operator|(SimdMask a, SimdMask b) { return {hn::Or(a.m, b.m)}; }
  friend HWY_INLINE SimdMask operator!(SimdMask a) { return {hn::Not(a.m)}; }
};

template <class D>
struct Simd {
  using T = hn::TFromD<D>;
  using Mask = SimdMask<D>;
  hn::Vec<D> v;

  Simd() = default;  // trivial, so compiler-generated constructors of aggregates never call across targets
  HWY_INLINE Simd(hn::Vec<D> raw) : v(raw) {}
  // Implicit from the element type only: a double literal must be written as F(...) so that the float
  // scalar kernel never silently computes in double (-Wdouble-promotion catches the scalar side).
  HWY_INLINE Simd(T s) : v(hn::Set(D(), s)) {}

  static constexpr size_t lanes() { return hn::MaxLanes(D()); }
  static HWY_INLINE Simd load(const T* p) { return {hn::LoadU(D(), p)}; }
  HWY_INLINE void store(T* p) const { hn::StoreU(v, D(), p); }

  friend HWY_INLINE Simd operator+(Simd a, Simd b) { return {hn::Add(a.v, b.v)}; }
  friend HWY_INLINE Simd operator-(Simd a, Simd b) { return {hn::Sub(a.v, b.v)}; }
  friend HWY_INLINE Simd operator*(Simd a, Simd b) { return {hn::Mul(a.v, b.v)}; }
  friend HWY_INLINE Simd operator/(Simd a, Simd b) { return {hn::Div(a.v, b.v)}; }
  friend HWY_INLINE Simd operator-(Simd a) { return {hn::Neg(a.v)}; }
  HWY_INLINE Simd& operator+=(Simd b) { return *this = *this + b; }
  HWY_INLINE Simd& operator-=(Simd b) { return *this = *this - b; }
  HWY_INLINE Simd& operator*=(Simd b) { return *this = *this * b; }
  friend HWY_INLINE Mask operator<(Simd a, Simd b) { return {hn::Lt(a.v, b.v)}; }
  friend HWY_INLINE Mask operator<=(Simd a, Simd b) { return {hn::Le(a.v, b.v)}; }
  friend HWY_INLINE Mask operator>(Simd a, Simd b) { return {hn::Gt(a.v, b.v)}; }
  friend HWY_INLINE Mask operator>=(Simd a, Simd b) { return {hn::Ge(a.v, b.v)}; }
  friend HWY_INLINE Mask operator==(Simd a, Simd b) { return {hn::Eq(a.v, b.v)}; }
};

template <class D>
HWY_INLINE Simd<D> min(Simd<D> a, Simd<D> b) {
  return {hn::Min(a.v, b.v)};
}
template <class D>
HWY_INLINE Simd<D> max(Simd<D> a, Simd<D> b) {
  return {hn::Max(a.v, b.v)};
}
template <class D>
HWY_INLINE Simd<D> select(SimdMask<D> m, Simd<D> a, Simd<D> b) {
  return {hn::IfThenElse(m.m, a.v, b.v)};
}
template <class D>
HWY_INLINE Simd<D> abs(Simd<D> a) {
  return {hn::Abs(a.v)};
}
template <class D>
HWY_INLINE Simd<D> sqrt(Simd<D> a) {
  return {hn::Sqrt(a.v)};
}
template <class D>
HWY_INLINE Simd<D> floor(Simd<D> a) {
  return {hn::Floor(a.v)};
}
template <class D>
HWY_INLINE bool any(SimdMask<D> m) {
  return !hn::AllFalse(D(), m.m);
}
template <class D>
HWY_INLINE bool all(SimdMask<D> m) {
  return hn::AllTrue(D(), m.m);
}
template <class D>
HWY_INLINE size_t count_true(SimdMask<D> m) {
  return hn::CountTrue(D(), m.m);
}

template <class D>
HWY_INLINE Simd<D> split_exponent(Simd<D> x, Simd<D>* exponent) {
  using B = FloatBits<hn::TFromD<D>>;
  const hn::RebindToSigned<D> di;
  const auto bits = hn::BitCast(di, x.v);
  const auto e = hn::Sub(hn::ShiftRight<B::kMant>(bits), hn::Set(di, B::kBias));
  *exponent = Simd<D>{hn::ConvertTo(D(), e)};
  const auto mant = hn::And(bits, hn::Set(di, static_cast<typename B::S>(B::kMantMask)));
  return {hn::BitCast(D(), hn::Or(mant, hn::Set(di, B::kBias << B::kMant)))};
}
template <class D>
HWY_INLINE Simd<D> pow2i(Simd<D> n) {
  using B = FloatBits<hn::TFromD<D>>;
  const hn::RebindToSigned<D> di;
  const auto i = hn::Add(hn::ConvertTo(di, n.v), hn::Set(di, B::kBias));
  return {hn::BitCast(D(), hn::ShiftLeft<B::kMant>(i))};
}
template <class D>
HWY_INLINE Simd<D> inverse_pow2_floor(Simd<D> x) {
  using B = FloatBits<hn::TFromD<D>>;
  const hn::RebindToUnsigned<D> du;
  const auto e = hn::And(hn::BitCast(du, x.v), hn::Set(du, B::kExponentMask));
  return {hn::BitCast(D(), hn::Sub(hn::Set(du, B::kTwiceBias), e))};
}

// ---- two vectors of rays in lockstep -------------------------------------------------------------------
// Every operation is issued for two independent vectors. One vector's DE is a long dependency chain
// (square roots, a division, squarings) that leaves the FP pipes idle; a second chain in the same
// instruction stream fills them (NOTES: two interleaved 8-lane packets gave 1.46x). The price is a
// wider packet: all 2N rays step until the last one finishes. Used where registers suffice (AVX2, AVX3).
template <class D>
struct Simd2Mask {
  hn::Mask<D> a, b;
  friend HWY_INLINE Simd2Mask operator&(Simd2Mask x, Simd2Mask y) {
    return {hn::And(x.a, y.a), hn::And(x.b, y.b)};
  }
  friend HWY_INLINE Simd2Mask operator|(Simd2Mask x, Simd2Mask y) {
    return {hn::Or(x.a, y.a), hn::Or(x.b, y.b)};
  }
  friend HWY_INLINE Simd2Mask operator!(Simd2Mask x) { return {hn::Not(x.a), hn::Not(x.b)}; }
};

template <class D>
struct Simd2 {
  using T = hn::TFromD<D>;
  using Mask = Simd2Mask<D>;
  using V = hn::Vec<D>;
  V a, b;

  Simd2() = default;
  HWY_INLINE Simd2(V x, V y) : a(x), b(y) {}
  HWY_INLINE Simd2(T s) : a(hn::Set(D(), s)), b(a) {}  // see Simd(T)

  static constexpr size_t lanes() { return 2 * hn::MaxLanes(D()); }
  static HWY_INLINE Simd2 load(const T* p) {
    return {hn::LoadU(D(), p), hn::LoadU(D(), p + hn::MaxLanes(D()))};
  }
  HWY_INLINE void store(T* p) const {
    hn::StoreU(a, D(), p);
    hn::StoreU(b, D(), p + hn::MaxLanes(D()));
  }

  friend HWY_INLINE Simd2 operator+(Simd2 x, Simd2 y) { return {hn::Add(x.a, y.a), hn::Add(x.b, y.b)}; }
  friend HWY_INLINE Simd2 operator-(Simd2 x, Simd2 y) { return {hn::Sub(x.a, y.a), hn::Sub(x.b, y.b)}; }
  friend HWY_INLINE Simd2 operator*(Simd2 x, Simd2 y) { return {hn::Mul(x.a, y.a), hn::Mul(x.b, y.b)}; }
  friend HWY_INLINE Simd2 operator/(Simd2 x, Simd2 y) { return {hn::Div(x.a, y.a), hn::Div(x.b, y.b)}; }
  friend HWY_INLINE Simd2 operator-(Simd2 x) { return {hn::Neg(x.a), hn::Neg(x.b)}; }
  HWY_INLINE Simd2& operator+=(Simd2 y) { return *this = *this + y; }
  HWY_INLINE Simd2& operator-=(Simd2 y) { return *this = *this - y; }
  HWY_INLINE Simd2& operator*=(Simd2 y) { return *this = *this * y; }
  friend HWY_INLINE Mask operator<(Simd2 x, Simd2 y) { return {hn::Lt(x.a, y.a), hn::Lt(x.b, y.b)}; }
  friend HWY_INLINE Mask operator<=(Simd2 x, Simd2 y) { return {hn::Le(x.a, y.a), hn::Le(x.b, y.b)}; }
  friend HWY_INLINE Mask operator>(Simd2 x, Simd2 y) { return {hn::Gt(x.a, y.a), hn::Gt(x.b, y.b)}; }
  friend HWY_INLINE Mask operator>=(Simd2 x, Simd2 y) { return {hn::Ge(x.a, y.a), hn::Ge(x.b, y.b)}; }
  friend HWY_INLINE Mask operator==(Simd2 x, Simd2 y) { return {hn::Eq(x.a, y.a), hn::Eq(x.b, y.b)}; }
};

template <class D>
HWY_INLINE Simd2<D> min(Simd2<D> x, Simd2<D> y) {
  return {hn::Min(x.a, y.a), hn::Min(x.b, y.b)};
}
template <class D>
HWY_INLINE Simd2<D> max(Simd2<D> x, Simd2<D> y) {
  return {hn::Max(x.a, y.a), hn::Max(x.b, y.b)};
}
template <class D>
HWY_INLINE Simd2<D> select(Simd2Mask<D> m, Simd2<D> x, Simd2<D> y) {
  return {hn::IfThenElse(m.a, x.a, y.a), hn::IfThenElse(m.b, x.b, y.b)};
}
template <class D>
HWY_INLINE Simd2<D> abs(Simd2<D> x) {
  return {hn::Abs(x.a), hn::Abs(x.b)};
}
template <class D>
HWY_INLINE Simd2<D> sqrt(Simd2<D> x) {
  return {hn::Sqrt(x.a), hn::Sqrt(x.b)};
}
template <class D>
HWY_INLINE Simd2<D> floor(Simd2<D> x) {
  return {hn::Floor(x.a), hn::Floor(x.b)};
}
template <class D>
HWY_INLINE bool any(Simd2Mask<D> m) {
  return !hn::AllFalse(D(), hn::Or(m.a, m.b));
}
template <class D>
HWY_INLINE bool all(Simd2Mask<D> m) {
  return hn::AllTrue(D(), hn::And(m.a, m.b));
}
template <class D>
HWY_INLINE size_t count_true(Simd2Mask<D> m) {
  return hn::CountTrue(D(), m.a) + hn::CountTrue(D(), m.b);
}
template <class D>
HWY_INLINE Simd2<D> split_exponent(Simd2<D> x, Simd2<D>* exponent) {
  Simd<D> ea, eb;
  const Simd<D> ma = split_exponent(Simd<D>{x.a}, &ea), mb = split_exponent(Simd<D>{x.b}, &eb);
  *exponent = {ea.v, eb.v};
  return {ma.v, mb.v};
}
template <class D>
HWY_INLINE Simd2<D> pow2i(Simd2<D> n) {
  return {pow2i(Simd<D>{n.a}).v, pow2i(Simd<D>{n.b}).v};
}

template <class D>
HWY_INLINE Simd2<D> inverse_pow2_floor(Simd2<D> x) {
  return {inverse_pow2_floor(Simd<D>{x.a}).v, inverse_pow2_floor(Simd<D>{x.b}).v};
}

// ---- traits -------------------------------------------------------------------------------------------
template <class F>
struct LaneTraits {
  using T = F;
  using Mask = bool;
  static constexpr size_t kLanes = 1;
  static HWY_INLINE F load(const T* p) { return *p; }
  static HWY_INLINE void store(F v, T* p) { *p = v; }
};
template <class D>
struct LaneTraits<Simd<D>> {
  using T = hn::TFromD<D>;
  using Mask = SimdMask<D>;
  static constexpr size_t kLanes = hn::MaxLanes(D());
  static HWY_INLINE Simd<D> load(const T* p) { return Simd<D>::load(p); }
  static HWY_INLINE void store(Simd<D> v, T* p) { v.store(p); }
};
template <class D>
struct LaneTraits<Simd2<D>> {
  using T = hn::TFromD<D>;
  using Mask = Simd2Mask<D>;
  static constexpr size_t kLanes = 2 * hn::MaxLanes(D());
  static HWY_INLINE Simd2<D> load(const T* p) { return Simd2<D>::load(p); }
  static HWY_INLINE void store(Simd2<D> v, T* p) { v.store(p); }
};
template <class F>
using Elem = typename LaneTraits<F>::T;
template <class F>
using MaskOf = typename LaneTraits<F>::Mask;

template <class F>
HWY_INLINE F clamp(F x, F lo, F hi) {
  return min(max(x, lo), hi);
}
// 1.0 where m, else 0.0: turns a lane mask into something that can be stored or summed.
template <class F>
HWY_INLINE F ones_where(MaskOf<F> m) {
  return select(m, F(Elem<F>(1)), F(Elem<F>(0)));
}

// ---- a float lane type's lanes in double (mixed precision) ----------------------------------------------
// DoubleLanes<F>::W holds lanes of F in double: `part(v, i)` widens part i of v (exactly), `join` rounds
// kParts of them back to F (to nearest). A vector of floats splits into two vectors of doubles in lockstep
// (Simd2), so the double work keeps two dependency chains in flight, as the x2 kernels do.
template <class F>
struct DoubleLanes {  // one ray
  using W = double;
  static constexpr size_t kParts = 1;
  static HWY_INLINE W part(F v, size_t) { return static_cast<double>(v); }
  static HWY_INLINE F join(const W* w) { return static_cast<float>(w[0]); }
};
#if HWY_TARGET != HWY_SCALAR  // one-lane Highway has no halves (and no kernel: per_target/trace.cpp)
template <class D>
struct DoubleLanes<Simd<D>> {
  using Dd = hn::Repartition<double, D>;
  using W = Simd2<Dd>;
  static constexpr size_t kParts = 1;
  static HWY_INLINE W part(Simd<D> v, size_t) {
    const hn::Half<D> dh;
    return {hn::PromoteTo(Dd(), hn::LowerHalf(dh, v.v)), hn::PromoteTo(Dd(), hn::UpperHalf(dh, v.v))};
  }
  static HWY_INLINE Simd<D> join(const W* w) {
    const hn::Rebind<float, Dd> dh;
    return {hn::Combine(D(), hn::DemoteTo(dh, w[0].b), hn::DemoteTo(dh, w[0].a))};
  }
};
template <class D>
struct DoubleLanes<Simd2<D>> {
  using Half = DoubleLanes<Simd<D>>;
  using W = typename Half::W;
  static constexpr size_t kParts = 2;
  static HWY_INLINE W part(Simd2<D> v, size_t i) { return Half::part(Simd<D>{i == 0 ? v.a : v.b}, 0); }
  static HWY_INLINE Simd2<D> join(const W* w) { return {Half::join(w).v, Half::join(w + 1).v}; }
};
#endif

}  // namespace bulbfarm::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#endif  // toggle guard
