// A zoom worth watching: lengths relative to the view distance scale exactly with the scene, lights that
// follow the camera and a sky fill, exposure, shadow reach, zoom.target_pixel, and the zoom finder (its
// output passes `check`, is the same for the same seed, keeps the fractal's edge in view, and refuses bad
// options naming them).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "base/error.h"
#include "renderer/image/look.h"
#include "renderer/render/renderer.h"
#include "renderer/scene/scene_json.h"
#include "renderer/timeline/timeline.h"
#include "renderer/zoom/find_zoom.h"
#include "tests/support/test_support.h"

namespace bulbfarm {
namespace {

const std::string kSource = BULBFARM_SOURCE_DIR;

Scene scene_from(const std::string& text) { return parse_scene(JsonDoc::parse_text(text, "test.json")); }

// A bulb and a sphere lit by every kind of light, with every length of the scene relative to the view.
const char* const kRelativeScene = R"({
  "output": {"width": 96, "height": 54, "samples": 1},
  "camera": {"position": [2.2, -1.6, 1.1], "target": [0.1, 0, 0], "up": [0, 0, 1], "fov": 40},
  "objects": [
    {"type": "mandelbulb", "iterations": 8},
    {"type": "sphere", "radius": 0.3, "transform": {"position": [0.6, -1.1, 0.2]}}
  ],
  "lights": [
    {"type": "directional", "space": "camera", "direction": [0.4, -0.5, 0.7], "intensity": 1.5, "softness": 0.1},
    {"type": "point", "position": [1.5, -1.5, 1.5], "intensity": 2, "falloff_distance": {"relative": 1.2}},
    {"type": "sky", "intensity": 0.6}
  ],
  "fog": {"distance": {"relative": 6}},
  "render": {"ao_radius": {"relative": 0.05}, "shadow_reach": {"relative": 0.8}, "max_distance": {"relative": 20},
             "precision": "double"}
})";

// The scene scaled by s about the camera: the picture must not change when every length is relative.
Scene scaled_about_camera(Scene scene, double s) {
  const Vec3d c = scene.camera.position;
  auto about = [&](const Vec3d& p) {
    return Vec3d{c.x + s * (p.x - c.x), c.y + s * (p.y - c.y), c.z + s * (p.z - c.z)};
  };
  for (Object& o : scene.objects) {
    o.transform.position = about(o.transform.position);
    o.transform.scale *= s;
  }
  for (Light& l : scene.lights) l.position = about(l.position);
  scene.camera.target = about(scene.camera.target);
  return scene;
}

struct Difference {
  double mean = 0;       // mean |difference| over R, G, B
  double over_2pct = 0;  // share of pixels with a channel off by more than 0.02
};
Difference compare(const Film& a, const Film& b) {
  Difference d;
  const size_t n = static_cast<size_t>(a.width) * a.height;
  for (size_t i = 0; i < n; ++i) {
    double worst = 0;
    for (int c = 0; c < 3; ++c) {
      const double e = std::fabs(a.planes[c][i] - b.planes[c][i]);
      d.mean += e / (3.0 * n);
      worst = std::max(worst, e);
    }
    d.over_2pct += worst > 0.02 ? 1.0 / n : 0;
  }
  return d;
}

// Tolerance: the scaled copy is computed from other coordinates, so rounding differs and a few silhouette
// pixels may flip; the mean error stays below 1e-3 and at most 1% of pixels differ by more than 0.02.
TEST(RelativeLengths, AScaledSceneGivesTheSamePicture) {
  const Scene scene = scene_from(kRelativeScene);
  const Scene small = scaled_about_camera(scene, 1e-3);
  RenderStats a_stats, b_stats;
  const Film a = render_frame(scene, 0, RenderOptions{}, &a_stats);
  const Film b = render_frame(small, 0, RenderOptions{}, &b_stats);
  EXPECT_NEAR(b_stats.view_distance / a_stats.view_distance, 1e-3, 1e-9);
  const Difference d = compare(a, b);
  EXPECT_LT(d.mean, 1e-3);
  EXPECT_LT(d.over_2pct, 0.01);
  EXPECT_GT(measure_look(a).coverage, 0.2) << "the test must look at surface";
}

// The same test with world lengths fails: this is what relative lengths are for.
TEST(RelativeLengths, WorldLengthsDoNotScale) {
  Scene scene = scene_from(kRelativeScene);
  const double view = view_distance(scene);
  scene.render.ao_radius = Length::world(0.05 * view);
  scene.render.shadow_reach = Length::world(0.8 * view);
  scene.fog.distance = Length::world(6 * view);
  scene.lights[1].falloff_distance = Length::world(1.2 * view);
  const Film a = render_frame(scene, 0, RenderOptions{});
  EXPECT_EQ(film_pixel_hash(a), film_pixel_hash(render_frame(scene_from(kRelativeScene), 0, RenderOptions{})))
      << "world lengths equal to the resolved relative ones give the same frame";
  const Film b = render_frame(scaled_about_camera(scene, 1e-3), 0, RenderOptions{});
  EXPECT_GT(compare(a, b).over_2pct, 0.05);
}

TEST(RelativeLengths, PixelAndHitUnitsFollowEachPoint) {
  Scene a = scene_from(kRelativeScene);
  Scene b = a;
  a.render.ao_radius = Length::hit(0.02);
  const double pixel_angle = 2 * std::tan(a.camera.fov * M_PI / 360) / a.output.height;
  b.render.ao_radius = Length{Length::Unit::kPixels, 0.02 / pixel_angle};
  EXPECT_LT(compare(render_frame(a, 0, RenderOptions{}), render_frame(b, 0, RenderOptions{})).mean, 1e-6);
}

TEST(Lengths, BadFormsAreRefusedNamingTheField) {
  auto expect_bad = [](const std::string& extra, const std::string& pointer, const std::string& says) {
    try {
      scene_from(R"({"objects": [{"type": "sphere"}], )" + extra + "}");
      ADD_FAILURE() << "accepted: " << extra;
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), ExitCode::kBadInput);
      EXPECT_EQ(e.pointer(), pointer) << e.format();
      EXPECT_NE(e.format().find(says), std::string::npos) << e.format();
    }
  };
  expect_bad(R"("render": {"ao_radius": {"relative": 0.1, "world": 1}})", "/render/ao_radius/relative",
             "one unit");
  expect_bad(R"("render": {"shadow_reach": {}})", "/render/shadow_reach", "needs a unit");
  expect_bad(R"("render": {"shadow_reach": {"relativ": 2}})", "/render/shadow_reach/relativ", "relative");
  expect_bad(R"("fog": {"distance": {"pixels": 3}})", "/fog/distance/pixels", "whole frame");
  expect_bad(R"("fog": {"distance": 3, "density": 0.1})", "/fog/distance", "both");
  expect_bad(R"("render": {"max_distance": {"relative": -1}})", "/render/max_distance/relative",
             "must be > 0");
  expect_bad(R"("lights": [{"type": "sky", "direction": [0, 1, 0]}])", "/lights/0/direction", "sky light");
  expect_bad(R"("lights": [{"type": "point", "space": "camera"}])", "/lights/0/space", "directional");
  expect_bad(R"("camera": {"exposure": 40})", "/camera/exposure", "40");
}

TEST(Lights, ACameraSpaceLightFollowsTheCamera) {
  // A sphere seen from two sides: with a light fixed to the camera both views are the same picture.
  Scene a = scene_from(R"({"output": {"width": 48, "height": 48}, "objects": [{"type": "sphere"}],
    "camera": {"position": [0, 0, -3], "up": [0, 1, 0]}, "background": {"top": [0.2, 0.2, 0.2], "bottom": [0.2, 0.2, 0.2]},
    "lights": [{"type": "directional", "space": "camera", "direction": [0.3, -0.4, 1]}]})");
  Scene b = a;
  b.camera.position = {3, 0, 0};
  EXPECT_LT(compare(render_frame(a, 0, RenderOptions{}), render_frame(b, 0, RenderOptions{})).mean, 1e-5);
  Scene world = a;
  world.lights[0].space = LightSpace::kWorld;
  Scene world_b = world;
  world_b.camera.position = {3, 0, 0};
  EXPECT_GT(compare(render_frame(world, 0, RenderOptions{}), render_frame(world_b, 0, RenderOptions{})).mean,
            0.01)
      << "a world light does not follow";
}

TEST(Lights, TheSkyLightsWhatTheKeyLightLeavesInShadow) {
  Scene key = scene_from(R"({"output": {"width": 48, "height": 48}, "objects": [{"type": "sphere"}],
    "lights": [{"type": "directional", "direction": [0, 0, 1]}]})");  // lights the far side only
  Scene with_sky = key;
  Light sky;
  sky.type = LightType::kSky;
  sky.shadows = false;
  with_sky.lights.push_back(sky);
  const Film a = render_frame(key, 0, RenderOptions{}), b = render_frame(with_sky, 0, RenderOptions{});
  const int cx = 24, cy = 24;  // the sphere's centre faces the camera, away from the key light
  EXPECT_GT(b.at(Film::kG, cx, cy), a.at(Film::kG, cx, cy) + 0.02);
}

TEST(Lights, ExposureScalesEveryValueByPowersOfTwo) {
  Scene a = scene_from(
      R"({"output": {"width": 32, "height": 32}, "objects": [{"type": "mandelbulb", "iterations": 6}]})");
  Scene b = a;
  b.camera.exposure = 1;
  const Film fa = render_frame(a, 0, RenderOptions{}), fb = render_frame(b, 0, RenderOptions{});
  for (size_t i = 0; i < fa.planes[Film::kR].size(); ++i) {
    ASSERT_EQ(fb.planes[Film::kR][i], 2 * fa.planes[Film::kR][i]);
    ASSERT_EQ(fb.planes[Film::kA][i], fa.planes[Film::kA][i]);
  }
}

TEST(Lights, ExposureAndRelativeLengthsCanBeKeyed) {
  const Timeline t =
      Timeline::from_text(R"({"version": 1, "output": {"width": 32, "height": 18, "frames": [0, 10]},
    "camera": {"exposure": 0}, "objects": [{"type": "sphere"}], "render": {"shadow_reach": {"relative": 2}},
    "tracks": [{"path": "/camera/exposure", "keys": [{"frame": 0, "value": -1}, {"frame": 10, "value": 1}]},
               {"path": "/render/shadow_reach/relative", "keys": [{"frame": 0, "value": 1}, {"frame": 10, "value": 3}]}]})",
                          "keyed.json");
  EXPECT_EQ(t.evaluate(5).camera.exposure, 0);
  EXPECT_EQ(t.evaluate(10).render.shadow_reach, Length::relative(3));
}

TEST(Shadows, AReachShorterThanTheOccluderLetsTheLightThrough) {
  // A small sphere under a big one, lit from above: shadowed, unless the reach stops short of the big one.
  Scene s = scene_from(R"({"output": {"width": 48, "height": 48},
    "camera": {"position": [0, 0, -6], "target": [0, -1, 0]},
    "objects": [{"type": "sphere", "radius": 0.4, "transform": {"position": [0, -1, 0]}},
                {"type": "sphere", "radius": 1, "transform": {"position": [0, 2, 0]}}],
    "lights": [{"type": "directional", "direction": [0, -1, 0]}], "render": {"ao_samples": 0}})");
  const Film shadowed = render_frame(s, 0, RenderOptions{});
  s.render.shadow_reach = Length::world(0.5);
  const Film lit = render_frame(s, 0, RenderOptions{});
  // The top of the small sphere, seen from the front: a pixel a little above its centre.
  const int x = 24, y = 21;
  ASSERT_GT(shadowed.at(Film::kA, x, y), 0.5f);
  EXPECT_GT(lit.at(Film::kG, x, y), shadowed.at(Film::kG, x, y) + 0.1);
}

TEST(ZoomTargetPixel, TheTargetIsWhereThatPixelsRayMeetsTheSurface) {
  const std::string text = R"({"version": 1, "output": {"width": 64, "height": 36, "frames": [0, 10]},
    "camera": {"position": [0, 0, -4], "target": [0, 0, 0]},
    "objects": [{"type": "sphere", "radius": 1}],
    "zoom": {"target_pixel": [40, 20], "end_distance": 0.01}})";
  const Timeline t = Timeline::from_text(text, "zoom.json");
  const Scene end = t.evaluate(10);
  const Vec3d p = end.camera.target;
  EXPECT_NEAR(std::sqrt(p.x * p.x + p.y * p.y + p.z * p.z), 1.0, 1e-3) << "on the sphere";
  EXPECT_LT(p.x, 0) << "right of centre: looking along +z with y up, the camera's right is -x";
  EXPECT_LT(p.y, 0) << "below the centre row";

  auto expect_bad = [](const std::string& timeline, const std::string& says) {
    try {
      Timeline::from_text(timeline, "zoom.json");
      ADD_FAILURE() << "accepted";
    } catch (const Error& e) {
      EXPECT_EQ(e.pointer(), "/zoom/target_pixel") << e.format();
      EXPECT_NE(e.format().find(says), std::string::npos) << e.format();
    }
  };
  std::string miss = text;
  miss.replace(miss.find("[40, 20]"), 8, "[1, 1]");
  expect_bad(miss, "meets no surface");
  std::string outside = text;
  outside.replace(outside.find("[40, 20]"), 8, "[64, 0]");
  expect_bad(outside, "outside");
}

ZoomPlanOptions small_plan(uint64_t seed) {
  ZoomPlanOptions o;
  o.depth = 1e-3;
  o.frames = 16;
  o.seed = seed;
  o.probe_width = 128;
  o.probe_height = 72;
  return o;
}

TEST(FindZoom, ThePlanPassesCheckAndIsTheSameForTheSameSeed) {
  const Timeline view = Timeline::load(kSource + "/timelines/bulb-view.json");
  const std::string a = plan_zoom(view, small_plan(7)).dump(2);
  EXPECT_EQ(plan_zoom(view, small_plan(7)).dump(2), a);
  const Timeline plan = Timeline::from_text(a, "plan.json");
  EXPECT_EQ(plan.first_frame(), 0);
  EXPECT_EQ(plan.last_frame(), 15);
  // It zooms: the last frame's camera is 1000 times nearer its target than the first's.
  auto distance = [](const Scene& s) {
    const Vec3d d{s.camera.position.x - s.camera.target.x, s.camera.position.y - s.camera.target.y,
                  s.camera.position.z - s.camera.target.z};
    return std::sqrt(d.x * d.x + d.y * d.y + d.z * d.z);
  };
  EXPECT_NEAR(distance(plan.evaluate(15)) / distance(plan.evaluate(0)), 1e-3, 1e-6);
  // Iterations ramp with depth: 10 + log(1000) / log(8), rounded up.
  const Scene last = plan.evaluate(15);  // kept: a reference into a temporary Scene dangles (ASan)
  const Fractal& bulb = std::get<Fractal>(std::get<ShapeParams>(last.objects[0].node));
  EXPECT_EQ(bulb.iterations, 14);
}

TEST(FindZoom, AFractalWithDefaultIterationsGetsItsRampToo) {
  // Issue 27: without `iterations` in the scene, the planned track's path did not exist and the plan
  // failed its own check ("please report this").
  Json scene = Json::parse(test::read_file(kSource + "/timelines/bulb-view.json"));
  scene["objects"][0].erase("iterations");
  const Timeline view = Timeline::from_text(scene.dump(), "no-iterations.json");
  const Timeline plan = Timeline::from_text(plan_zoom(view, small_plan(7)).dump(2), "plan.json");
  const Scene first = plan.evaluate(0), last = plan.evaluate(15);
  const Fractal& start = std::get<Fractal>(std::get<ShapeParams>(first.objects[0].node));
  const Fractal& end = std::get<Fractal>(std::get<ShapeParams>(last.objects[0].node));
  EXPECT_EQ(start.iterations,
            std::get<Fractal>(std::get<ShapeParams>(view.evaluate(0).objects[0].node)).iterations);
  EXPECT_GT(end.iterations, start.iterations);
}

// Past about 1e-10 the default epsilon floor (1e-12) would hold the last frames' epsilon above their
// pixels: the plan lowers it, for its probes (without which the main job's zoom lost the surface at level
// 17 of 20) and in the timeline, and keeps a floor that is not in the way.
TEST(FindZoom, ADeepZoomLowersAnEpsilonFloorInItsWay) {
  const Timeline main_job = Timeline::load(kSource + "/timelines/zoom-in.json");
  ZoomPlanOptions o = small_plan(1);
  o.depth = 1e-12;
  o.probe_width = 64;
  o.probe_height = 36;
  ZoomPlanReport report;
  o.report = &report;
  const Timeline plan = Timeline::from_text(plan_zoom(main_job, o).dump(2), "plan.json");
  EXPECT_DOUBLE_EQ(report.scene_floor, 1e-12);
  const Scene last = plan.evaluate(15);
  EXPECT_EQ(last.render.epsilon_floor, report.lowered_floor);
  // A hundred times below the last frame's epsilon at the output's size, so not in its way.
  Scene unfloored = last;
  unfloored.render.epsilon_floor = 0;
  const double distance = length(last.camera.target - last.camera.position);
  EXPECT_LE(last.render.epsilon_floor, epsilon_at(unfloored, distance) / 100);
  EXPECT_GT(last.render.epsilon_floor, epsilon_at(unfloored, distance) / 1000);

  ZoomPlanReport shallow;
  o.depth = 1e-3;
  o.report = &shallow;
  const Timeline kept = Timeline::from_text(plan_zoom(main_job, o).dump(2), "plan.json");
  EXPECT_EQ(shallow.lowered_floor, 0);
  EXPECT_EQ(kept.evaluate(15).render.epsilon_floor, 1e-12);
}

TEST(FindZoom, ItsFramesKeepTheEdgeOfTheFractalInView) {
  const Timeline view = Timeline::load(kSource + "/timelines/bulb-view.json");
  ZoomPlanOptions o = small_plan(3);
  ZoomPlanReport report;
  o.report = &report;
  const Timeline plan = Timeline::from_text(plan_zoom(view, o).dump(), "plan.json");
  EXPECT_TRUE(report.watchable) << "the search found a path of watchable views";
  EXPECT_GT(report.probes, 0);
  for (int f = 0; f <= plan.last_frame(); f += 3) {
    Scene s = plan.evaluate(f);
    s.output.width = 128;
    s.output.height = 72;
    s.output.samples = 1;
    const double coverage = measure_look(render_frame(s, f, RenderOptions{})).coverage;
    EXPECT_GE(coverage, 0.2) << "frame " << f;
    EXPECT_LE(coverage, 0.9) << "frame " << f;
  }
}

// A Julia bulb in smooth union with a sphere, the camera aimed near the sphere's edge: find-zoom planned a
// zoom into the sphere's flat edge, frames of plain blue against the sky (issue 27).
constexpr const char* kJuliaBesideASphere = R"({
  "output": {"width": 640, "height": 360, "frames": [0, 0]},
  "camera": {"position": [0.4, 0.3, -3.2], "target": [1.0, 0.3, 0], "fov": 40},
  "objects": [{"type": "smooth_union", "smoothness": 0.15, "objects": [
    {"type": "julia", "power": 8, "c": [0.35, 0.2, -0.3], "iterations": 10},
    {"type": "sphere", "radius": 0.55, "transform": {"position": [1.0, 0.0, 0.0]}}]}]
})";

// A frame of a plan as `look` sees it: at 160x90.
FrameLook look_at(const Json& plan, int frame) {
  Scene s = Timeline::from_text(plan.dump(), "plan.json").evaluate(frame);
  s.output.width = 160;
  s.output.height = 90;
  return measure_look(render_frame(s, frame, RenderOptions{}));
}

// The highest coherence over every 4th frame of a plan.
double worst_coherence(const Json& plan) {
  const int last = plan["output"]["frames"][1].get<int>();
  double worst = 0;
  for (int f = 0; f <= last; f += 4) {
    const FrameLook look = look_at(plan, f);
    EXPECT_GE(look.coverage, 0.2) << "frame " << f;
    EXPECT_LE(look.coverage, 0.9) << "frame " << f;
    worst = std::max(worst, look.coherence);
  }
  return worst;
}

TEST(FindZoom, ItZoomsIntoTheFractalNotThePlainShapeBesideIt) {
  const Timeline view = Timeline::from_text(kJuliaBesideASphere, "julia-sphere.json");
  ZoomPlanOptions o;
  o.depth = 1e-3;
  o.frames = 40;
  const Json plan = plan_zoom(view, o);
  EXPECT_LT(worst_coherence(plan), 0.65);
  // The planned end is on the Julia: the sphere alone is far from it, at the scale of the last view.
  Scene end = Timeline::from_text(plan.dump(), "plan.json").evaluate(o.frames - 1);
  const double final_distance = std::sqrt(std::pow(end.camera.target.x - end.camera.position.x, 2) +
                                          std::pow(end.camera.target.y - end.camera.position.y, 2) +
                                          std::pow(end.camera.target.z - end.camera.position.z, 2));
  std::get<Csg>(end.objects[0].node).children.erase(std::get<Csg>(end.objects[0].node).children.begin());
  end.camera.position = end.camera.target;
  EXPECT_GT(view_distance(end), 0.1 * final_distance) << "the zoom ends on the sphere";
  // --allow-plain lets the regions lie on the sphere; the search still takes only watchable views, and the
  // sphere's edge (one flat gradient) is not one, so the path stays watchable.
  o.allow_plain = true;
  ZoomPlanReport report;
  o.report = &report;
  const Json plain = plan_zoom(view, o);
  EXPECT_TRUE(report.watchable);
  EXPECT_LT(worst_coherence(plain), 0.65);
}

TEST(FindZoomCli, ASceneWithoutAFractalInViewIsExit2UnlessPlainShapesAreAllowed) {
  test::TempDir dir;
  const std::string out = " --depth 1e-2 --frames 4 --out " + test::quote(dir.file("z.json"));
  auto find = [&](const std::string& scene, const std::string& options = "") {
    test::write_file(dir.file("s.json"), scene);
    std::filesystem::remove(dir.file("z.json"));
    return test::bulbfarm("find-zoom " + test::quote(dir.file("s.json")) + out + options);
  };
  const std::string sphere =
      R"({"camera": {"position": [0, 0, -3], "target": [0.5, 0, 0]}, "objects": [{"type": "sphere"}]})";
  auto r = find(sphere);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("the scene has no fractal to zoom into"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("--allow-plain"), std::string::npos) << r.err;
  EXPECT_EQ(find(sphere, " --allow-plain").exit_code, 0);
  // A fractal, but behind the camera: the sphere is all it sees.
  const std::string behind = R"({"camera": {"position": [0, 0, -3], "target": [0.5, 0, 0]},
      "objects": [{"type": "sphere"}, {"type": "mandelbulb", "transform": {"position": [0, 0, -8]}}]})";
  r = find(behind);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("no fractal in view"), std::string::npos) << r.err;
  EXPECT_EQ(find(behind, " --allow-plain").exit_code, 0);
  // Inside the fractal there is no view: planning crashed on 0/0 scales (a random scene of the render
  // fuzzer's generator found it).
  r = find(
      R"({"camera": {"position": [0, 0, 0.1], "target": [0.5, 0, 0]}, "objects": [{"type": "mandelbulb"}]})");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("the camera is inside a surface"), std::string::npos) << r.err;
}

TEST(FindZoomCli, BadOptionsExit2NamingThem) {
  test::TempDir dir;
  const std::string view = test::quote(kSource + "/timelines/bulb-view.json");
  const std::string out = " --out " + test::quote(dir.file("z.json"));
  auto expect = [&](const std::string& args, const std::string& says) {
    const auto r = test::bulbfarm("find-zoom " + args + out);
    EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.err;
    EXPECT_NE(r.err.find(says), std::string::npos) << r.err;
  };
  expect(view + " --depth 0", "--depth");
  expect(view + " --depth -1", "--depth");
  expect(view + " --depth 2", "--depth");
  expect(view + " --frames 1", "--frames");
  const std::string away = dir.file("away.json");
  test::write_file(
      away,
      R"({"camera": {"position": [0, 0, -3], "target": [0, 0, -6]}, "objects": [{"type": "mandelbulb"}]})");
  expect(test::quote(away) + " --depth 1e-3", "no surface in view");

  const auto ok = test::bulbfarm("find-zoom " + view + " --depth 1e-2 --frames 4" + out);
  ASSERT_EQ(ok.exit_code, 0) << ok.err;
  EXPECT_EQ(test::bulbfarm("check " + test::quote(dir.file("z.json"))).exit_code, 0);
  const auto again = test::bulbfarm("find-zoom " + view + " --depth 1e-2 --frames 4" + out);
  EXPECT_EQ(again.exit_code, 2) << "an existing timeline is not replaced without --force";
  EXPECT_NE(again.err.find("--force"), std::string::npos) << again.err;
}

TEST(LookCli, ByDefaultItLooksAtFramesSpreadOverTheTimelineAndItsLast) {
  // A fixed --every 30 showed a 24-frame timeline's frame 0 alone, and "render 0.00 s in all" (issue 27,
  // defect 13).
  test::TempDir dir;
  test::small_timeline(dir, Json{{"output", {{"frames", {0, 23}}}}}, "t.json");
  auto rows = [&](const std::string& options) {
    const auto r =
        test::bulbfarm("look " + test::quote(dir.file("t.json")) + " --width 32 --height 18" + options);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    std::vector<int> frames;
    std::istringstream lines(r.out);
    for (std::string line; std::getline(lines, line);)
      if (int f = 0; std::sscanf(line.c_str(), "%d", &f) == 1) frames.push_back(f);
    EXPECT_EQ(r.out.find("render 0.00 s"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("surface: the camera's distance to the nearest surface"), std::string::npos)
        << r.out;
    return frames;
  };
  EXPECT_EQ(rows(""), (std::vector<int>{0, 3, 6, 9, 12, 15, 18, 21, 23}));
  EXPECT_EQ(rows(" --every 10"), (std::vector<int>{0, 10, 20, 23}));
  EXPECT_EQ(rows(" --every 30"), (std::vector<int>{0, 23}));
}

}  // namespace
}  // namespace bulbfarm
