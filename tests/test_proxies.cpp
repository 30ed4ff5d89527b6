// Proxies (render.proxies): conservative (no surface outside a proxy; coverage the same as without them but
// at silhouettes), a frame still a pure function of its input (threads, SIMD paths, the BVH or not), and
// scenes of many objects.
#include <gtest/gtest.h>

#include <functional>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "fuzz/random_scene.h"
#include "renderer/image/image_io.h"
#include "renderer/render/cell_shell.h"
#include "renderer/render/kernels.h"
#include "renderer/render/renderer.h"
#include "renderer/timeline/timeline.h"
#include "tests/support/test_support.h"

namespace bulbfarm {
namespace {

using test::bulbfarm;
using test::CommandResult;
using test::quote;
using test::TempDir;
using test::write_file;

const std::string kTimelines = std::string(BULBFARM_SOURCE_DIR) + "/timelines/";

// Every example timeline but the deep zooms, whose frames past the first are what test_zoom looks at.
const char* const kExamples[] = {"still",          "csg",   "julia-field", "mandelbox-flight",
                                 "mandelbox-view", "orbit", "power-morph", "bulb-view"};

Scene example(const std::string& name, int frame_index, int width, int height, Proxies proxies) {
  const Timeline t = Timeline::load(kTimelines + name + ".json");
  const int frame = t.first_frame() + frame_index * (t.last_frame() - t.first_frame()) / 2;
  Scene s = t.evaluate(frame);
  s.output.width = width;
  s.output.height = height;
  s.output.samples = 1;
  s.render.proxies = proxies;
  return s;
}

const char* name_of(Proxies p) {
  return p == Proxies::kOff      ? "off"
         : p == Proxies::kBounds ? "bounds"
         : p == Proxies::kCells  ? "cells"
                                 : "auto";
}

bool covered(const Film& f, int x, int y) {
  return f.planes[Film::kA][static_cast<size_t>(y) * f.width + x] > 0;
}

// Whether (x, y) is at a silhouette of f: a pixel of its 5x5 neighbourhood has the other coverage.
bool on_silhouette(const Film& f, int x, int y) {
  for (int dy = -2; dy <= 2; ++dy)
    for (int dx = -2; dx <= 2; ++dx) {
      const int nx = x + dx, ny = y + dy;
      if (nx >= 0 && ny >= 0 && nx < f.width && ny < f.height && covered(f, nx, ny) != covered(f, x, y))
        return true;
    }
  return false;
}

// At the examples' own 1280x720 (silhouette pixels are a share of the image that halves as its size doubles).
TEST(Proxies, CoverageIsTheSameButAtSilhouettes) {
  for (const char* name : kExamples)
    for (const Proxies mode : {Proxies::kBounds, Proxies::kCells}) {
      const int frame = 1;
      SCOPED_TRACE(std::string(name) + " frame " + std::to_string(frame) + " " + name_of(mode));
      const Scene off = example(name, frame, 1280, 720, Proxies::kOff);
      const Scene on = example(name, frame, 1280, 720, mode);
      const Film a = render_frame(off, 0, RenderOptions{0});
      const Film b = render_frame(on, 0, RenderOptions{0});
      int changed = 0, inside = 0;
      for (int y = 0; y < a.height; ++y)
        for (int x = 0; x < a.width; ++x)
          if (covered(a, x, y) != covered(b, x, y)) {
            ++changed;
            if (!on_silhouette(a, x, y) && !on_silhouette(b, x, y)) ++inside;
          }
      const double share = static_cast<double>(changed) / (a.width * a.height);
      std::printf("%s frame %d, %s: %d pixels (%.4f%%) changed coverage\n", name, frame, name_of(mode),
                  changed, 100 * share);
      EXPECT_LE(share, 1e-4);
      EXPECT_EQ(inside, 0) << "pixels whose coverage changed away from any silhouette";
    }
}

// A shell's cells on the grid of its finest level, for quick tests of whether a point is in a cell.
struct CellGrid {
  double half = 0, voxel = 0;
  int n = 1 << kCellDepth;
  std::vector<bool> filled;
  explicit CellGrid(const CellShell& shell) : half(shell.root_half), filled(size_t(n) * n * n) {
    voxel = 2 * half / n;
    for (size_t c = 0; c < shell.count; ++c) {
      const double* b = &shell.boxes_d[6 * c];
      int lo[3], hi[3];
      for (int a = 0; a < 3; ++a) {
        lo[a] = static_cast<int>(std::lround((b[a] + half) / voxel));
        hi[a] = static_cast<int>(std::lround((b[3 + a] + half) / voxel));
      }
      for (int z = lo[2]; z < hi[2]; ++z)
        for (int y = lo[1]; y < hi[1]; ++y)
          for (int x = lo[0]; x < hi[0]; ++x) filled[(size_t(z) * n + y) * n + x] = true;
    }
  }
  // Whether the point (in the shell's frame) is in a cell, its faces included.
  bool holds(const double q[3]) const {
    int lo[3], hi[3];
    for (int a = 0; a < 3; ++a) {
      const double u = (q[a] + half) / voxel;
      lo[a] = std::max(0, static_cast<int>(std::floor(u - 1e-9)));
      hi[a] = std::min(n - 1, static_cast<int>(std::floor(u + 1e-9)));
      if (lo[a] > hi[a]) return false;
    }
    for (int z = lo[2]; z <= hi[2]; ++z)
      for (int y = lo[1]; y <= hi[1]; ++y)
        for (int x = lo[0]; x <= hi[0]; ++x)
          if (filled[(size_t(z) * n + y) * n + x]) return true;
    return false;
  }
};

// Along probe rays, no point outside every root's proxy is within epsilon of a surface: the proxies hold
// every surface the march could find, so jumping the gaps between them skips nothing. A root's proxy is
// its sphere, and its box and its cells where it has them.
int surface_outside_proxies(const Scene& scene, int rays_x, int rays_y, int samples_per_ray) {
  const KernelScene ks = build_kernel_scene(scene);
  std::vector<std::unique_ptr<CellGrid>> grids;
  for (const KernelRoot& r : ks.roots)
    grids.push_back(r.cells ? std::make_unique<CellGrid>(*r.cells) : nullptr);
  const KernelEntry& scalar = kernel_entries().back();
  const double reach = ks.settings.max_distance;
  int found = 0;
  std::vector<double> x, y, z, t_of;
  for (int j = 0; j < rays_y; ++j)
    for (int i = 0; i < rays_x; ++i) {
      const Vec3d d = pixel_direction(scene, (i + 0.5) * scene.output.width / rays_x,
                                      (j + 0.5) * scene.output.height / rays_y);
      const Vec3d o = scene.camera.position;
      for (int s = 0; s < samples_per_ray; ++s) {
        const double t = reach * (s + 0.5) / samples_per_ray;
        const Vec3d p{o.x + d.x * t, o.y + d.y * t, o.z + d.z * t};
        bool in_a_proxy = false;
        for (size_t ri = 0; ri < ks.roots.size(); ++ri) {
          const KernelRoot& r = ks.roots[ri];
          const double dx = p.x - r.proxy.center[0], dy = p.y - r.proxy.center[1],
                       dz = p.z - r.proxy.center[2];
          bool in = std::sqrt(dx * dx + dy * dy + dz * dz) <= r.proxy.radius;
          const Affine<double>& a = ks.program[r.begin].xf_d;
          const double rel[3] = {p.x - a.t[0], p.y - a.t[1], p.z - a.t[2]};
          double q[3];
          for (int i = 0; i < 3; ++i)
            q[i] = a.m[3 * i] * rel[0] + a.m[3 * i + 1] * rel[1] + a.m[3 * i + 2] * rel[2];
          if (r.box)  // and inside its box, in the leaf's frame
            for (int i = 0; i < 3; ++i) in = in && std::abs(q[i]) <= r.box_half_d[i];
          if (grids[ri]) in = in && grids[ri]->holds(q);
          in_a_proxy = in_a_proxy || in;
        }
        if (in_a_proxy) continue;
        x.push_back(p.x);
        y.push_back(p.y);
        z.push_back(p.z);
        t_of.push_back(t);
      }
    }
  std::vector<double> de(x.size());
  scalar.de_f64(ks, x.data(), y.data(), z.data(), x.size(), de.data());
  for (size_t i = 0; i < de.size(); ++i)
    if (de[i] < epsilon_at(scene, t_of[i])) ++found;
  return found;
}

TEST(Proxies, NoSurfaceOutsideTheProxiesOfTheExamples) {
  for (const char* name : kExamples)
    for (int frame : {0, 2})
      for (const Proxies mode : {Proxies::kBounds, Proxies::kCells}) {
        SCOPED_TRACE(std::string(name) + " frame " + std::to_string(frame) + " " + name_of(mode));
        const Scene s = example(name, frame, 1280, 720, mode);
        EXPECT_EQ(surface_outside_proxies(s, 24, 14, 2000), 0);
      }
}

Scene random_scene(uint64_t seed, const std::string& dir) {
  fuzz::Choices choices(seed);
  const fuzz::RandomTimeline rt = fuzz::random_timeline(choices);
  const std::string path = dir + "/seed-" + std::to_string(seed) + ".json";
  write_file(path, rt.text);
  return Timeline::load(path).evaluate(rt.frame);
}

// Whether every fractal of the object iterates at most 24 times, bulbs in the polynomial form.
bool cheap_fractal(const Object& o) {
  if (const auto* csg = std::get_if<Csg>(&o.node))
    return std::all_of(csg->children.begin(), csg->children.end(), cheap_fractal);
  const auto* f = std::get_if<Fractal>(&std::get<ShapeParams>(o.node));
  if (!f) return true;
  const auto* bulb = f->single<Mandelbulb>();
  return f->iterations <= 24 && (!bulb || bulb->polynomial());
}
bool cheap_fractals(const Scene& s) { return std::all_of(s.objects.begin(), s.objects.end(), cheap_fractal); }

TEST(Proxies, NoSurfaceOutsideTheProxiesOfRandomScenes) {
  const TempDir dir;
  int tested = 0, with_cells = 0;
  for (uint64_t seed = 0; seed < 400 && tested < 40; ++seed) {
    Scene s;
    try {
      s = random_scene(seed, dir.path());
    } catch (const Error&) {
      continue;  // a timeline made invalid on purpose
    }
    // The generator's objects, transforms and CSG, seen at a sane epsilon: its 1-pixel-high images and
    // large details make epsilons of a tenth of the distance, where every fractal is its DE's blob, far
    // outside any bound.
    s.output.width = 320;
    s.output.height = 180;
    s.render.detail = std::min(s.render.detail, 2.0);
    s.render.relaxation = 1;
    s.render.proxies = Proxies::kBounds;
    if (build_kernel_scene(s).roots.size() < 2) continue;
    std::string types;
    std::function<void(const Object&)> list = [&](const Object& o) {
      types += o.type + " ";
      if (const auto* csg = std::get_if<Csg>(&o.node))
        for (const Object& c : csg->children) list(c);
    };
    for (const Object& o : s.objects) list(o);
    SCOPED_TRACE("seed " + std::to_string(seed) + ": " + types);
    ++tested;
    EXPECT_EQ(surface_outside_proxies(s, 16, 9, 1000), 0);
    // And with cells where the fractals are cheap: a shell decides up to 300,000 cells with the scalar DE,
    // which for a fractal of hundreds of iterations (or the trig form) takes seconds.
    if (!cheap_fractals(s)) continue;
    ++with_cells;
    s.render.proxies = Proxies::kCells;
    EXPECT_EQ(surface_outside_proxies(s, 16, 9, 1000), 0) << "cells";
  }
  EXPECT_GE(tested, 30);
  EXPECT_GE(with_cells, 6);  // 7 of the generator's first 40 scenes of two roots or more
}

std::string hash_of(const Scene& s, int threads, const std::string& simd, size_t bvh_min_roots) {
  RenderOptions o(threads, simd);
  o.proxy_bvh_min_roots = bvh_min_roots;
  RenderStats stats;
  const std::string h = film_pixel_hash(render_frame(s, 0, o, &stats));
  if (s.render.proxies != Proxies::kAuto) {
    EXPECT_EQ(stats.proxies, name_of(s.render.proxies));
  }
  EXPECT_EQ(stats.proxy_bvh, s.render.proxies != Proxies::kOff && stats.proxy_roots >= bvh_min_roots);
  return h;
}

// With proxies, threads, SIMD paths and the BVH change no pixel (double precision included).
TEST(Proxies, FrameIsAPureFunctionOfItsInput) {
  for (const Precision precision : {Precision::kFloat, Precision::kDouble}) {
    Scene s = example("julia-field", 1, 128, 72, Proxies::kAuto);
    s.render.precision = precision;
    const std::string reference = hash_of(s, 1, "scalar", SIZE_MAX);
    for (const std::string& simd : available_simd_targets())
      for (int threads : {1, 2, 7})
        for (size_t bvh : {size_t{1}, SIZE_MAX}) {
          SCOPED_TRACE(simd + " threads " + std::to_string(threads) + (bvh == 1 ? " bvh" : " no bvh"));
          EXPECT_EQ(hash_of(s, threads, simd, bvh), reference);
        }
  }
}

// Several roots with box proxies (Mandelboxes and a box, turned and scaled) under a soft shadow: root by
// root marching, box intervals and the soft shadows' proxy intervals on every path.
TEST(Proxies, BoxProxiesAreAPureFunctionOfTheirInput) {
  Scene s = example("mandelbox-flight", 0, 96, 54, Proxies::kAuto);
  ASSERT_FALSE(s.lights.empty());
  ASSERT_GT(s.lights[0].softness, 0);
  const Object box_fractal = s.objects[0];
  s.objects.clear();
  for (int i = 0; i < 3; ++i) {
    Object o = box_fractal;
    o.transform.position = {-5.0 + 5 * i, 0, 1.5 * i};
    o.transform.rotation = {10.0 * i, 0, 25.0 * i};
    o.transform.scale = 0.35;
    s.objects.push_back(o);
  }
  Object floor;
  floor.type = "box";
  Box slab;
  slab.half_size = {9, 9, 0.2};
  floor.node = ShapeParams(slab);
  floor.transform.position = {0, 0, -3};
  s.objects.push_back(floor);
  for (const Proxies mode : {Proxies::kBounds, Proxies::kCells}) {
    s.render.proxies = mode;
    const std::string reference = hash_of(s, 1, "scalar", SIZE_MAX);
    for (const std::string& simd : available_simd_targets())
      for (int threads : {1, 7})
        for (size_t bvh : {size_t{1}, SIZE_MAX}) {
          SCOPED_TRACE(simd + " threads " + std::to_string(threads) + (bvh == 1 ? " bvh" : " no bvh") + " " +
                       name_of(mode));
          EXPECT_EQ(hash_of(s, threads, simd, bvh), reference);
        }
    EXPECT_EQ(surface_outside_proxies(s, 16, 9, 2000), 0);
  }
}

// A single root with cells (the march jumps the gaps between its runs of cells, shadow rays end at the last
// exit) and many (each root several candidates): every thread count and SIMD path, in float and double.
// The shells are built afresh inside each thread count's render (the first SIMD path's), not only taken
// from the cache.
TEST(Cells, FrameIsAPureFunctionOfItsInput) {
  const std::vector<std::string> targets = available_simd_targets();
  for (const char* name : {"still", "julia-field"})
    for (const Precision precision : {Precision::kFloat, Precision::kDouble}) {
      Scene s = example(name, 1, 128, 72, Proxies::kCells);
      s.render.precision = precision;
      clear_cell_shell_cache();
      const std::string reference = hash_of(s, 1, "scalar", SIZE_MAX);
      for (const std::string& simd : targets)
        for (int threads : {1, 2, 7}) {
          SCOPED_TRACE(std::string(name) + " " + simd + " threads " + std::to_string(threads) +
                       (precision == Precision::kDouble ? " double" : " float"));
          if (simd == targets.front()) {
            clear_cell_shell_cache();
            const uint64_t built = cell_shell_builds();
            EXPECT_EQ(hash_of(s, threads, simd, 1), reference);
            EXPECT_GT(cell_shell_builds(), built);
          } else {
            EXPECT_EQ(hash_of(s, threads, simd, 1), reference);
          }
        }
    }
}

// A shell's decisions are each a pure function of the cell: the same cells on 1 and 2 threads.
TEST(Cells, TheShellDoesNotDependOnThreads) {
  Fractal julia = make_fractal(Mandelbulb{});
  julia.julia = true;
  julia.finish();
  const ShapeParams shapes[] = {ShapeParams(make_fractal(Mandelbulb{})), ShapeParams(julia)};
  for (const ShapeParams& shape : shapes) {
    const std::vector<double> one = build_cell_boxes(shape, 1.6, 0.01, 1);
    EXPECT_GT(one.size(), 6u * 1000);  // many cells, not the root's cube
    EXPECT_EQ(build_cell_boxes(shape, 1.6, 0.01, 2), one);
  }
}

// A camera-only animation builds its shell once; a changed shape parameter builds another.
TEST(Cells, ShellsAreCachedAcrossFramesWhileTheShapeStays) {
  const Timeline t = Timeline::load(kTimelines + "mandelbox-flight.json");
  auto frame = [&](int f, double scale) {
    Scene s = t.evaluate(f);
    s.output.width = 48;
    s.output.height = 27;
    s.render.proxies = Proxies::kCells;
    std::get<Fractal>(std::get<ShapeParams>(s.objects[0].node)).single<Mandelbox>()->scale = scale;
    RenderStats stats;
    render_frame(s, 0, RenderOptions{1}, &stats);
    EXPECT_EQ(stats.proxies, "cells");
    EXPECT_EQ(stats.cell_roots, 1u);
    EXPECT_GT(stats.cells, 0u);
    return stats.cell_shells_built;
  };
  clear_cell_shell_cache();
  const uint64_t before = cell_shell_builds();
  EXPECT_EQ(frame(0, 2.03125), 1u);
  EXPECT_EQ(frame(100, 2.03125), 0u);
  EXPECT_EQ(frame(239, 2.03125), 0u);
  EXPECT_EQ(cell_shell_builds(), before + 1);
  EXPECT_EQ(frame(100, 2.0625), 1u);
  EXPECT_EQ(cell_shell_builds(), before + 2);
}

// The safety factor (cell_shell.h): over cells of every size near the surfaces of the examples' fractals
// and of fuzzed parameters, DE(centre) / (half-diagonal + the least DE in the cell, or 0) stays below it,
// so a cell the shell drops has no point within its halo.
TEST(Cells, TheSafetyFactorCoversTheDe) {
  std::vector<ShapeParams> shapes;
  for (const char* name : {"mandelbox-flight", "mandelbox-view", "still", "julia-field", "power-morph"})
    for (int frame : {0, 1, 2}) {
      const Scene s = example(name, frame, 64, 36, Proxies::kOff);
      for (const Object& o : s.objects)
        if (const auto* shape = std::get_if<ShapeParams>(&o.node); shape && shape_has_cells(*shape))
          shapes.push_back(*shape);
    }
  std::mt19937_64 rng(13);
  std::uniform_real_distribution<double> unit(0, 1);
  for (int i = 0; i < 12; ++i) {  // fuzzed parameters within what the parser accepts
    Mandelbox b;
    b.scale = (unit(rng) < 0.5 ? -1 : 1) * (1.3 + 2.5 * unit(rng));
    b.min_radius = 0.2 + 0.5 * unit(rng);
    b.fixed_radius = b.min_radius + 0.6 * unit(rng);
    shapes.push_back(ShapeParams(make_fractal(b, 4 + static_cast<int>(12 * unit(rng)))));
    Mandelbulb bulb;
    bulb.power = kCellMinPower + 9 * unit(rng);
    Fractal j = make_fractal(bulb, 4 + static_cast<int>(12 * unit(rng)));
    j.julia = true;
    j.c = {unit(rng) - 0.5, unit(rng) - 0.5, unit(rng) - 0.5};
    j.finish();
    shapes.push_back(ShapeParams(j));
  }
  constexpr int kCells = 2000, kPoints = 64;
  double worst = 0;
  for (const ShapeParams& shape : shapes) {
    ASSERT_TRUE(shape_has_cells(shape));
    KernelScene ks;
    KernelNode node;
    node.shape = shape;
    ks.program.push_back(node);
    const double bound = std::visit([](const auto& sh) { return sh.bound_radius(); }, shape);
    std::vector<double> x, y, z, half;
    for (int n = 0; n < kCells; ++n) {
      const double c[3] = {bound * (2 * unit(rng) - 1), bound * (2 * unit(rng) - 1),
                           bound * (2 * unit(rng) - 1)};
      const double h = bound / 4 * std::exp2(-7 * unit(rng));  // cells of every level
      half.push_back(h);
      for (int k = 0; k <= kPoints; ++k) {  // the centre, then points of the cell
        const double f = k == 0 ? 0 : 1;
        x.push_back(c[0] + f * h * (2 * unit(rng) - 1));
        y.push_back(c[1] + f * h * (2 * unit(rng) - 1));
        z.push_back(c[2] + f * h * (2 * unit(rng) - 1));
      }
    }
    std::vector<double> d(x.size());
    // Every path gives the scalar path's values; the widest is the quickest.
    kernel_entries().front().de_f64(ks, x.data(), y.data(), z.data(), x.size(), d.data());
    for (int n = 0; n < kCells; ++n) {
      const double* dc = &d[static_cast<size_t>(n) * (kPoints + 1)];
      const double least = *std::min_element(dc + 1, dc + kPoints + 1);
      worst = std::max(worst, dc[0] / (std::sqrt(3.0) * half[n] + std::max(least, 0.0)));
    }
  }
  std::printf(
      "DE(centre) / (half-diagonal + least DE in the cell): at most %.3f over %zu shapes (safety %.1f)\n",
      worst, shapes.size(), kCellSafety);
  EXPECT_LT(worst, kCellSafety);
}

// A scene of many objects side by side (once a crash at 17), through the BVH and without it.
TEST(Proxies, ManyObjectsRenderTheSameWithAndWithoutTheBvh) {
  Scene s = example("still", 0, 160, 90, Proxies::kBounds);
  s.objects.clear();
  for (int i = 0; i < 400; ++i) {
    Object o;
    o.type = "sphere";
    Sphere sphere;
    sphere.radius = 0.04 + 0.01 * (i % 5);
    o.node = ShapeParams(sphere);
    o.transform.position = {(i % 20 - 9.5) * 0.12, (i / 20 - 9.5) * 0.12, 0.1 * std::sin(i)};
    s.objects.push_back(o);
  }
  const std::string brute = hash_of(s, 2, "auto", SIZE_MAX);
  EXPECT_EQ(hash_of(s, 2, "auto", 1), brute);
  EXPECT_EQ(hash_of(s, 1, "scalar", 1), brute);
  Scene off = s;
  off.render.proxies = Proxies::kOff;
  RenderStats stats;
  const Film a = render_frame(off, 0, RenderOptions{2}, &stats);
  EXPECT_EQ(stats.proxies, "off");
  // Spheres' bounds are exact, and off clips there the epsilon halo where a ray counts as a hit; the
  // proxies hold it (see build_kernel_scene), so silhouettes may grow by up to a pixel footprint.
  const Film b = render_frame(s, 0, RenderOptions{2});
  int lost = 0, away_from_silhouettes = 0;
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x) {
      lost += covered(a, x, y) && !covered(b, x, y);
      away_from_silhouettes += covered(a, x, y) != covered(b, x, y) && !on_silhouette(a, x, y);
    }
  EXPECT_EQ(lost, 0);
  EXPECT_EQ(away_from_silhouettes, 0);
}

// auto decides from the scene: one sphere-bound root keeps proxies off (its bound is where rays start
// anyway), and two (where they measured even); three and more turn them on, and so does a root whose box
// holds it more tightly than its sphere (a Mandelbox); over-relaxation keeps them off.
TEST(Proxies, AutoDecidesFromTheScene) {
  RenderStats stats;
  render_frame(example("still", 0, 32, 18, Proxies::kAuto), 0, RenderOptions{1}, &stats);
  EXPECT_EQ(stats.proxies, "off");
  render_frame(example("mandelbox-flight", 0, 32, 18, Proxies::kAuto), 0, RenderOptions{1}, &stats);
  EXPECT_EQ(stats.proxies, "bounds");
  render_frame(example("csg", 0, 32, 18, Proxies::kAuto), 0, RenderOptions{1}, &stats);
  EXPECT_EQ(stats.proxies, "off");
  render_frame(example("julia-field", 0, 32, 18, Proxies::kAuto), 0, RenderOptions{1}, &stats);
  EXPECT_EQ(stats.proxies, "bounds");
  EXPECT_GE(stats.proxy_roots, 50u);
  Scene relaxed = example("julia-field", 0, 32, 18, Proxies::kAuto);
  relaxed.render.relaxation = 1.4;
  render_frame(relaxed, 0, RenderOptions{1}, &stats);
  EXPECT_EQ(stats.proxies, "off");
}

// Proxies cut the work of a scene of many objects: far fewer roots evaluated per sample.
TEST(Proxies, ManyObjectsEvaluateFewRootsPerStep) {
  RenderStats off, on;
  const Scene field = example("julia-field", 0, 160, 90, Proxies::kOff);
  render_frame(field, 0, RenderOptions{2}, &off);
  render_frame(example("julia-field", 0, 160, 90, Proxies::kBounds), 0, RenderOptions{2}, &on);
  const double per_step_off = static_cast<double>(off.object_evaluations) / off.de_evaluations;
  const double per_step_on = static_cast<double>(on.object_evaluations) / on.de_evaluations;
  EXPECT_EQ(per_step_off, static_cast<double>(build_kernel_scene(field).roots.size()));
  EXPECT_LT(per_step_on, 3.0);
  EXPECT_LT(on.object_evaluations * 5, off.object_evaluations);
}

TEST(Proxies, CheckNamesTheFieldOfABadChoice) {
  const TempDir dir;
  const std::string path = dir.path() + "/relaxed.json";
  write_file(path, R"({"version": 1, "objects": [{"type": "sphere"}, {"type": "box"}],
    "render": {"relaxation": 1.3, "proxies": "bounds"}})");
  const CommandResult relaxed = bulbfarm("check " + quote(path));
  EXPECT_EQ(relaxed.exit_code, 2);
  EXPECT_NE(relaxed.err.find("/render/proxies"), std::string::npos) << relaxed.err;
  write_file(path, R"({"version": 1, "objects": [{"type": "sphere"}], "render": {"proxies": "bound"}})");
  const CommandResult typo = bulbfarm("check " + quote(path));
  EXPECT_EQ(typo.exit_code, 2);
  EXPECT_NE(typo.err.find("bounds"), std::string::npos) << typo.err;
  write_file(path, R"({"version": 1, "objects": [{"type": "sphere"}], "render": {"proxies": "cell"}})");
  const CommandResult cell = bulbfarm("check " + quote(path));
  EXPECT_EQ(cell.exit_code, 2);
  EXPECT_NE(cell.err.find("cells"), std::string::npos) << cell.err;
  write_file(path, R"({"version": 1, "objects": [{"type": "mandelbox"}], "render": {"proxies": "cells"}})");
  const CommandResult cells = bulbfarm("check " + quote(path));
  EXPECT_EQ(cells.exit_code, 0) << cells.err;
  EXPECT_NE(cells.out.find("proxies cells"), std::string::npos) << cells.out;
  const CommandResult ok = bulbfarm("check " + quote(kTimelines + "julia-field.json"));
  EXPECT_EQ(ok.exit_code, 0) << ok.err;
  EXPECT_NE(ok.out.find("proxies auto"), std::string::npos) << ok.out;
}

}  // namespace
}  // namespace bulbfarm
