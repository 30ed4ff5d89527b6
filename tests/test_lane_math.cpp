// The kernels' own transcendental functions (lanes/lane_math.h) against libm, on the scalar lane types:
// every SIMD width runs the same code (test_kernel checks the bitwise identity), so this bounds them all.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include <hwy/highway.h>

#include "renderer/lanes/lane_math.h"

namespace bulbfarm {
namespace {

namespace lm = bulbfarm::HWY_NAMESPACE;

// Relative error of `got` against a double (or long double) reference, with an absolute floor for
// values near zero.
template <class T>
double rel_error(T got, long double ref, double floor) {
  return static_cast<double>(std::fabs(static_cast<long double>(got) - ref) /
                             std::fmax(std::fabs(ref), static_cast<long double>(floor)));
}

template <class T>
double tolerance() {
  return sizeof(T) == 4 ? 4e-7 : 2e-15;  // a few ulp
}

template <class T>
void expect_log_exp_pow_accurate() {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> exponent(-60, 60), unit(0.05, 5);
  for (int i = 0; i < 20000; ++i) {
    const T x = static_cast<T>(std::exp2(exponent(rng)) * unit(rng));
    EXPECT_LT(rel_error(lm::log(x), std::log(static_cast<long double>(x)), 1e-3), tolerance<T>()) << x;
    const T y = static_cast<T>(exponent(rng) / 4);
    EXPECT_LT(rel_error(lm::exp(y), std::exp(static_cast<long double>(y)), 0), 2 * tolerance<T>()) << y;
    const T base = static_cast<T>(unit(rng)), power = static_cast<T>(unit(rng) * 3);
    EXPECT_LT(rel_error(lm::pow(base, power), std::pow(static_cast<long double>(base), power), 0),
              8 * tolerance<T>())
        << base << "^" << power;
  }
  // Around 1, where log's relative error is hardest to keep.
  for (int i = -2000; i <= 2000; ++i) {
    const T x = static_cast<T>(1 + i * 1e-4);
    if (x == T(1)) continue;
    EXPECT_LT(rel_error(lm::log(x), std::log(static_cast<long double>(x)), 0), 8 * tolerance<T>()) << x;
  }
  EXPECT_EQ(lm::log(T(1)), T(0));
}

template <class T>
void expect_trig_accurate() {
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> angle(-60, 60), coord(-3, 3), unit(-1, 1);
  for (int i = 0; i < 20000; ++i) {
    const T a = static_cast<T>(angle(rng));
    T s, c;
    lm::sincos(a, &s, &c);
    // Absolute error: near a zero of sin or cos the relative error of the reduced argument dominates.
    EXPECT_LT(std::fabs(s - std::sin(static_cast<long double>(a))), 2 * tolerance<T>()) << a;
    EXPECT_LT(std::fabs(c - std::cos(static_cast<long double>(a))), 2 * tolerance<T>()) << a;
    const T y = static_cast<T>(coord(rng)), x = static_cast<T>(coord(rng));
    EXPECT_LT(std::fabs(lm::atan2(y, x) - std::atan2(static_cast<long double>(y), x)), 4 * tolerance<T>())
        << y << "," << x;
    const T u = static_cast<T>(unit(rng));
    EXPECT_LT(std::fabs(lm::acos(u) - std::acos(static_cast<long double>(u))), 8 * tolerance<T>()) << u;
  }
  EXPECT_EQ(lm::atan2(T(0), T(0)), T(0));
}

TEST(LaneMath, LogExpPowMatchLibmInFloat) { expect_log_exp_pow_accurate<float>(); }
TEST(LaneMath, LogExpPowMatchLibmInDouble) { expect_log_exp_pow_accurate<double>(); }
TEST(LaneMath, TrigMatchesLibmInFloat) { expect_trig_accurate<float>(); }
TEST(LaneMath, TrigMatchesLibmInDouble) { expect_trig_accurate<double>(); }

}  // namespace
}  // namespace bulbfarm
