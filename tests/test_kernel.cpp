// The distance estimators and the scene DE on every kernel path: lower bounds, known points, CSG,
// and bitwise identity between the scalar reference and each SIMD target.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "renderer/render/kernels.h"
#include "renderer/scene/scene.h"

namespace bulbfarm {
namespace {

Scene scene_of(ShapeParams shape) {
  Scene s;
  Object o;
  o.type = "test";
  o.node = std::move(shape);
  s.objects.push_back(std::move(o));
  return s;
}

Fractal bulb(double power, int iterations = 10, int form = BulbForm::kAuto) {
  Mandelbulb b;
  b.power = power;
  b.form = form;
  return make_fractal(b, iterations);
}

struct Points {
  std::vector<double> x, y, z;
  void add(double a, double b, double c) {
    x.push_back(a);
    y.push_back(b);
    z.push_back(c);
  }
};

std::vector<double> de_f64(const KernelEntry& k, const KernelScene& ks, const Points& p) {
  std::vector<double> d(p.x.size());
  k.de_f64(ks, p.x.data(), p.y.data(), p.z.data(), d.size(), d.data());
  return d;
}

std::vector<float> de_f32(const KernelEntry& k, const KernelScene& ks, const Points& p) {
  std::vector<float> x(p.x.begin(), p.x.end()), y(p.y.begin(), p.y.end()), z(p.z.begin(), p.z.end());
  std::vector<float> d(x.size());
  k.de_f32(ks, x.data(), y.data(), z.data(), d.size(), d.data());
  return d;
}

double de_at(const KernelScene& ks, double x, double y, double z) {
  Points p;
  p.add(x, y, z);
  return de_f64(kernel_entries().back(), ks, p)[0];
}

struct NamedShape {
  const char* name;
  ShapeParams shape;
};

std::vector<NamedShape> fractals() {
  Fractal julia = bulb(8);
  julia.julia = true;
  julia.c = {-0.2, 0.6, 0.2};
  julia.finish();
  return {{"bulb2", bulb(2)}, {"bulb3", bulb(3)},
          {"bulb8", bulb(8)}, {"bulb8trig", bulb(8, 10, BulbForm::kTrig)},
          {"julia8", julia},  {"mandelbox", make_fractal(Mandelbox{})}};
}

// The DE is a lower bound: from any point on a ray, the DE never exceeds the distance to the first
// surface point along that ray, found by fine stepping (surface: DE below a tiny threshold). Tolerance:
// 2% of the true distance plus 1e-3 absolute. The absolute part is a third of a pixel footprint at the
// still's framing; right at the surface the bulb's DE is known to overshoot by that order (seen: 3.6e-3
// at 3.0e-3), which the marcher's epsilon and refinement absorb.
TEST(DistanceEstimator, IsALowerBoundAlongRays) {
  for (const auto& f : fractals()) {
    const KernelScene ks = build_kernel_scene(scene_of(f.shape));
    const double bound = ks.bounds[0].radius;
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(-1, 1);
    int rays_hit = 0, violations = 0;
    double worst = 0;
    for (int ray = 0; ray < 40; ++ray) {
      // Origin on a sphere outside the bound, aimed near the centre.
      double ox = u(rng), oy = u(rng), oz = u(rng);
      const double on = std::sqrt(ox * ox + oy * oy + oz * oz) + 1e-9;
      ox = ox / on * (bound + 0.3);
      oy = oy / on * (bound + 0.3);
      oz = oz / on * (bound + 0.3);
      double dx = -ox + 0.3 * u(rng), dy = -oy + 0.3 * u(rng), dz = -oz + 0.3 * u(rng);
      const double dn = std::sqrt(dx * dx + dy * dy + dz * dz);
      dx /= dn;
      dy /= dn;
      dz /= dn;
      const double step = 2e-4, threshold = 1e-4;
      double hit_t = -1;
      std::vector<std::pair<double, double>> samples;  // (t, DE) along the way
      for (double t = 0; t < 2 * (bound + 0.3); t += step) {
        const double d = de_at(ks, ox + dx * t, oy + dy * t, oz + dz * t);
        if (samples.size() < 400 && static_cast<int>(t / step) % 25 == 0) samples.emplace_back(t, d);
        if (d < threshold) {
          hit_t = t;
          break;
        }
      }
      if (hit_t < 0) continue;
      ++rays_hit;
      for (const auto& [t, d] : samples) {
        if (t >= hit_t) break;
        const double truth = hit_t - t;
        const double excess = d - (truth * 1.02 + 1e-3 + step + threshold);
        if (truth > 0.02) worst = std::max(worst, d / truth);
        if (excess > 0) {
          ++violations;
          ADD_FAILURE() << f.name << ": DE " << d << " at distance " << truth << " from the surface";
        }
      }
    }
    EXPECT_GT(rays_hit, 5) << f.name << ": too few rays hit to test anything";
    EXPECT_EQ(violations, 0) << f.name << ": DE exceeded the true distance; worst ratio " << worst;
  }
}

TEST(DistanceEstimator, KnownInsideAndOutsidePoints) {
  const KernelScene b8 = build_kernel_scene(scene_of(bulb(8)));
  EXPECT_LT(de_at(b8, 0, 0, 0), 0.0) << "the origin is inside the power-8 bulb";
  EXPECT_LT(de_at(b8, 0.3, 0.2, 0.1), 0.0);
  EXPECT_GT(de_at(b8, 0, 0, 2), 0.5) << "far outside";
  EXPECT_GT(de_at(b8, 1.5, 0, 0), 0.2);
  const KernelScene box = build_kernel_scene(scene_of(make_fractal(Mandelbox{})));
  EXPECT_LT(de_at(box, 0, 0, 0), 1e-3) << "the origin is in the Mandelbox";
  EXPECT_GT(de_at(box, 20, 0, 0), 5.0);
  const KernelScene b2 = build_kernel_scene(scene_of(bulb(2)));
  // On the z axis the power-2 bulb is the real map x -> x^2 + c: bounded for c in [-2, 1/4].
  EXPECT_LT(de_at(b2, 0, 0, -1), 1e-6) << "the whipped-cream bulb contains (0, 0, -1)";
  EXPECT_LT(de_at(b2, 0, 0, 0.2), 1e-6);
  EXPECT_GT(de_at(b2, 0, 0, 0.5), 0.0) << "c = 0.5 > 1/4 escapes";
  EXPECT_GT(de_at(b2, 0, 0, 2.5), 0.3);
}

TEST(DistanceEstimator, IsPositiveOnEveryBoundingSphere) {
  for (const auto& f : fractals()) {
    const KernelScene ks = build_kernel_scene(scene_of(f.shape));
    const double r = ks.bounds[0].radius;
    std::mt19937 rng(3);
    std::normal_distribution<double> n;
    for (int i = 0; i < 500; ++i) {
      double x = n(rng), y = n(rng), z = n(rng);
      const double l = std::sqrt(x * x + y * y + z * z);
      EXPECT_GT(de_at(ks, x / l * r, y / l * r, z / l * r), 0.0) << f.name << " pokes out of its bound";
    }
  }
}

// The Mandelbulb of `power` in one of its forms, as a kernel scene.
KernelScene bulb_in_form(double power, int form) {
  return build_kernel_scene(scene_of(bulb(power, 10, form)));
}

// The polynomial form against the trig form (double, the scalar path) at `count` random points.
void expect_polynomial_matches_trig(double power, int count, unsigned seed) {
  const KernelScene kp = bulb_in_form(power, BulbForm::kPolynomial),
                    kt = bulb_in_form(power, BulbForm::kTrig);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.3, 1.3);
  for (int i = 0; i < count; ++i) {
    const double x = u(rng), y = u(rng), z = u(rng);
    const double a = de_at(kp, x, y, z), b = de_at(kt, x, y, z);
    EXPECT_NEAR(a, b, 1e-9 + 1e-6 * std::fabs(a)) << "power " << power << " at " << x << "," << y << "," << z;
  }
}

TEST(DistanceEstimator, TrigAndPolynomialFormsAgree) { expect_polynomial_matches_trig(8, 2000, 11); }

// Other integer powers take the generic repeated-squaring loop instead of power 8's closed form.
TEST(DistanceEstimator, PolynomialMatchesTrigForOtherIntegerPowers) {
  for (double power : {2.0, 3.0, 5.0, 7.0, 9.0, 12.0}) expect_polynomial_matches_trig(power, 500, 12);
}

// The generic loop normalises (x + iy)^n by its magnitude rho^n, whose square underflows float near the
// axis (below rho ~ 0.008 at power 9): the azimuth must survive there too.
TEST(DistanceEstimator, OtherIntegerPowersAreAccurateNearTheAxisInFloat) {
  for (double power : {3.0, 5.0, 9.0, 12.0}) {
    const KernelScene kp = bulb_in_form(power, BulbForm::kPolynomial),
                      kt = bulb_in_form(power, BulbForm::kTrig);
    Points p;
    for (double rho : {3e-3, 3e-4, 1e-5, 1e-8})
      for (double z : {-0.7, 0.3, 0.9}) p.add(rho * 0.6, rho * 0.8, z);
    const auto d32 = de_f32(kernel_entries().back(), kp, p);
    for (size_t i = 0; i < p.x.size(); ++i) {
      const double ref = de_at(kt, p.x[i], p.y[i], p.z[i]);
      EXPECT_NEAR(d32[i], ref, 1e-7 + 1e-5 * std::fabs(ref))
          << "power " << power << " at rho " << std::hypot(p.x[i], p.y[i]) << ", z " << p.z[i];
    }
  }
}

// Power 8's closed form divides by (x^2 + y^2)^4: near the z axis it must neither overflow nor lose the
// azimuthal term, in float as in double (it rescales x, y by a power of two first).
TEST(DistanceEstimator, PowerEightIsAccurateNearTheAxis) {
  const KernelScene kp = bulb_in_form(8, BulbForm::kPolynomial), kt = bulb_in_form(8, BulbForm::kTrig);
  Points p;
  for (double rho : {1e-3, 1e-6, 1e-12, 1e-20, 1e-30, 0.0})
    for (double z : {-1.15, -0.7, 0.3, 0.9, 1.2}) p.add(rho * 0.6, rho * 0.8, z);
  const auto d32 = de_f32(kernel_entries().back(), kp, p);
  const auto d64 = de_f64(kernel_entries().back(), kp, p);
  for (size_t i = 0; i < p.x.size(); ++i) {
    const double ref = de_at(kt, p.x[i], p.y[i], p.z[i]);
    EXPECT_TRUE(std::isfinite(d32[i]) && std::isfinite(d64[i])) << i;
    EXPECT_NEAR(d64[i], ref, 1e-9 + 1e-6 * std::fabs(ref)) << "double at rho " << std::hypot(p.x[i], p.y[i]);
    EXPECT_NEAR(d32[i], ref, 1e-5 + 1e-4 * std::fabs(ref)) << "float at rho " << std::hypot(p.x[i], p.y[i]);
  }
}

TEST(Csg, CombinesLikeThePaper) {
  auto sphere_at = [](double x, double r) {
    Object o;
    o.type = "sphere";
    o.node = ShapeParams{Sphere{r}};
    o.transform.position = {x, 0, 0};
    return o;
  };
  auto csg_scene = [&](CsgOp op) {
    Scene s;
    Object o;
    o.type = "csg";
    Csg c;
    c.op = op;
    c.smoothness = 0.5;
    c.children = {sphere_at(-0.5, 1), sphere_at(0.5, 1)};
    o.node = c;
    s.objects.push_back(o);
    return build_kernel_scene(s);
  };
  const auto da = [](double x) { return std::fabs(x + 0.5) - 1; };  // on the x axis
  const auto db = [](double x) { return std::fabs(x - 0.5) - 1; };
  const KernelScene un = csg_scene(CsgOp::kUnion), in = csg_scene(CsgOp::kIntersection);
  const KernelScene diff = csg_scene(CsgOp::kDifference), smooth = csg_scene(CsgOp::kSmoothUnion);
  for (double x = -3; x <= 3; x += 0.25) {
    EXPECT_NEAR(de_at(un, x, 0, 0), std::min(da(x), db(x)), 1e-12) << x;
    EXPECT_NEAR(de_at(in, x, 0, 0), std::max(da(x), db(x)), 1e-12) << x;
    EXPECT_NEAR(de_at(diff, x, 0, 0), std::max(da(x), -db(x)), 1e-12) << x;
    const double s = de_at(smooth, x, 0, 0);
    EXPECT_LE(s, std::min(da(x), db(x)) + 1e-12) << x;
    EXPECT_GE(s, std::min(da(x), db(x)) - 0.5 / 4 - 1e-12) << x;
  }
  // Far from the seam the smooth union is the plain union.
  EXPECT_NEAR(de_at(smooth, 3, 0, 0), db(3), 1e-12);
}

Object sphere_object(double x, double y, double z, double r) {
  Object o;
  o.type = "sphere";
  o.node = ShapeParams{Sphere{r}};
  o.transform.position = {x, y, z};
  return o;
}

Object csg_object(CsgOp op, std::vector<Object> children) {
  Object o;
  o.type = "csg";
  Csg c;
  c.op = op;
  c.children = std::move(children);
  o.node = std::move(c);
  return o;
}

// The evaluation once kept every operand of a node, and every root, on a 16-entry stack at once: 17 objects
// side by side wrote past its end. Any count and fan-out must combine exactly like the paper's min/max.
TEST(Csg, AnyNumberOfRootsAndOperandsCombine) {
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> u(-2, 2), ur(0.05, 0.4);
  struct Ball {
    double x, y, z, r;
    double at(double px, double py, double pz) const {
      return std::sqrt((px - x) * (px - x) + (py - y) * (py - y) + (pz - z) * (pz - z)) - r;
    }
  };
  std::vector<Ball> balls(200);
  for (Ball& b : balls) b = {u(rng), u(rng), u(rng), ur(rng)};
  const auto objects = [&](size_t first, size_t count) {
    std::vector<Object> out;
    for (size_t i = first; i < first + count; ++i)
      out.push_back(sphere_object(balls[i].x, balls[i].y, balls[i].z, balls[i].r));
    return out;
  };
  Scene roots17, roots200, union40, difference30, nested;
  roots17.objects = objects(0, 17);
  roots200.objects = objects(0, 200);
  union40.objects = {csg_object(CsgOp::kUnion, objects(0, 40))};
  difference30.objects = {csg_object(CsgOp::kDifference, objects(0, 30))};
  // Fan-out at every level of a nesting as deep as allowed, plus 20 roots beside it.
  Object deep = csg_object(CsgOp::kUnion, objects(0, 10));
  for (int level = 1; level < kMaxCsgNesting - 1; ++level) {
    std::vector<Object> children = objects(10 + level, 3);
    children.push_back(std::move(deep));
    deep = csg_object(CsgOp::kUnion, std::move(children));
  }
  nested.objects = objects(100, 20);
  nested.objects.push_back(std::move(deep));

  const auto union_of = [&](const std::vector<size_t>& which, double x, double y, double z) {
    double d = 1e300;
    for (size_t i : which) d = std::min(d, balls[i].at(x, y, z));
    return d;
  };
  const auto range = [](size_t first, size_t count) {
    std::vector<size_t> out;
    for (size_t i = first; i < first + count; ++i) out.push_back(i);
    return out;
  };
  std::vector<size_t> nested_balls = range(0, 10);
  for (int level = 1; level < kMaxCsgNesting - 1; ++level)
    for (size_t i = 10 + level; i < 13 + static_cast<size_t>(level); ++i) nested_balls.push_back(i);
  for (size_t i : range(100, 20)) nested_balls.push_back(i);

  const KernelScene k17 = build_kernel_scene(roots17), k200 = build_kernel_scene(roots200);
  const KernelScene k40 = build_kernel_scene(union40), kdiff = build_kernel_scene(difference30);
  const KernelScene knested = build_kernel_scene(nested);
  Points p;
  for (int i = 0; i < 301; ++i) p.add(u(rng), u(rng), u(rng));
  for (size_t i = 0; i < p.x.size(); ++i) {
    const double x = p.x[i], y = p.y[i], z = p.z[i];
    EXPECT_NEAR(de_at(k17, x, y, z), union_of(range(0, 17), x, y, z), 1e-12) << i;
    EXPECT_NEAR(de_at(k200, x, y, z), union_of(range(0, 200), x, y, z), 1e-12) << i;
    EXPECT_NEAR(de_at(k40, x, y, z), union_of(range(0, 40), x, y, z), 1e-12) << i;
    double diff = balls[0].at(x, y, z);
    for (size_t j = 1; j < 30; ++j) diff = std::max(diff, -balls[j].at(x, y, z));
    EXPECT_NEAR(de_at(kdiff, x, y, z), diff, 1e-12) << i;
    EXPECT_NEAR(de_at(knested, x, y, z), union_of(nested_balls, x, y, z), 1e-12) << i;
  }
  for (const KernelScene* ks : {&k17, &k200, &k40, &kdiff, &knested}) {
    const auto ref32 = de_f32(kernel_entries().back(), *ks, p);
    const auto ref64 = de_f64(kernel_entries().back(), *ks, p);
    for (const auto& e : kernel_entries()) {
      EXPECT_EQ(std::memcmp(de_f32(e, *ks, p).data(), ref32.data(), ref32.size() * sizeof(float)), 0)
          << e.name;
      EXPECT_EQ(std::memcmp(de_f64(e, *ks, p).data(), ref64.data(), ref64.size() * sizeof(double)), 0)
          << e.name;
    }
  }
}

// A scene built in code (not parsed, so never checked) that nests deeper than the kernel evaluates is
// refused, not overrun.
TEST(Csg, NestingDeeperThanTheLimitIsRefusedByTheBuilder) {
  Object o = sphere_object(0, 0, 0, 1);
  for (int level = 1; level < kMaxCsgNesting; ++level) o = csg_object(CsgOp::kUnion, {o});
  Scene at_limit;
  at_limit.objects = {o};
  EXPECT_NEAR(de_at(build_kernel_scene(at_limit), 0, 0, 3), 2, 1e-12);
  Scene beyond;
  beyond.objects = {csg_object(CsgOp::kUnion, {o})};
  EXPECT_THROW(build_kernel_scene(beyond), Error);
}

TEST(Transform, ScalesAndMovesDistances) {
  Scene s = scene_of(Sphere{1});
  s.objects[0].transform.position = {1, 2, 3};
  s.objects[0].transform.scale = 2;
  s.objects[0].transform.rotation = {30, 40, 50};
  const KernelScene ks = build_kernel_scene(s);
  EXPECT_NEAR(de_at(ks, 1, 2, 3), -2, 1e-12);
  EXPECT_NEAR(de_at(ks, 1, 2, 8), 3, 1e-12);
  EXPECT_NEAR(ks.bounds[0].radius, 2, 1e-12);
}

// Every SIMD target gives the same bits as the scalar reference, in float and in double.
TEST(KernelPaths, DistanceEstimatesAreBitwiseIdentical) {
  const auto& entries = kernel_entries();
  ASSERT_GE(entries.size(), 1u);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.6, 1.6);
  Points p;
  for (int i = 0; i < 3001; ++i) p.add(u(rng), u(rng), u(rng));  // odd count: a partial last packet
  for (const auto& f : fractals()) {
    const KernelScene ks = build_kernel_scene(scene_of(f.shape));
    const auto ref32 = de_f32(entries.back(), ks, p);
    const auto ref64 = de_f64(entries.back(), ks, p);
    for (const auto& e : entries) {
      const auto d32 = de_f32(e, ks, p);
      const auto d64 = de_f64(e, ks, p);
      int diff32 = 0, diff64 = 0;
      for (size_t i = 0; i < d32.size(); ++i) {
        diff32 += std::memcmp(&d32[i], &ref32[i], sizeof(float)) != 0;
        diff64 += std::memcmp(&d64[i], &ref64[i], sizeof(double)) != 0;
      }
      EXPECT_EQ(diff32, 0) << f.name << " float on " << e.name;
      EXPECT_EQ(diff64, 0) << f.name << " double on " << e.name;
    }
  }
}

TEST(KernelPaths, ScalarIsAlwaysAvailableAndLast) {
  EXPECT_EQ(kernel_entries().back().name, "scalar");
  for (const auto& e : kernel_entries()) EXPECT_EQ(e.name.rfind(e.isa, 0), 0u) << e.name << " on " << e.isa;
  EXPECT_EQ(&find_kernel("scalar"), &kernel_entries().back());
  EXPECT_EQ(&find_kernel("auto"), &kernel_entries().front());
  EXPECT_THROW(find_kernel("NEON9000"), Error);
}

}  // namespace
}  // namespace bulbfarm
