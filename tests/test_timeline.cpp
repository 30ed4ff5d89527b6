// Timelines: interpolation (exact at keys, continuous, log-linear zoom, easing, step), camera rigs that never
// flip, the bad-input matrix (every message with file:line:col and pointer), and `bulbfarm check`/`render`
// on the example timelines.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "base/error.h"
#include "renderer/scene/scene_json.h"
#include "renderer/timeline/interpolate.h"
#include "renderer/timeline/timeline.h"
#include "tests/support/test_support.h"

namespace bulbfarm {
namespace {

namespace fs = std::filesystem;

const std::string kTimelines = std::string(BULBFARM_SOURCE_DIR) + "/timelines";
const std::string kBad = std::string(BULBFARM_TEST_DATA) + "/timelines/bad";
const std::string kBadSemantic = std::string(BULBFARM_TEST_DATA) + "/timelines/bad-semantic";

// A small scene with frames [0, last] and `animation` (tracks, zoom, orbit) spliced in.
std::string timeline_text(const std::string& animation, int last = 100) {
  return R"({
  "version": 1,
  "output": {"width": 64, "height": 36, "samples": 1, "fps": 30, "frames": [0, )" +
         std::to_string(last) + R"(]},
  "camera": {"position": [0, 0, -4], "target": [0, 0, 0], "up": [0, 1, 0], "fov": 40},
  "objects": [{"type": "mandelbulb", "power": 8, "iterations": 10}],
  "lights": [{"type": "directional", "direction": [-1, -1, 1], "intensity": 1, "shadows": true}],
  )" + animation +
         "\n}\n";
}

Timeline make(const std::string& animation, int last = 100) {
  return Timeline::from_text(timeline_text(animation, last), "test.json");
}

Vec3d unit(const Vec3d& a) {
  const double l = length(a);
  return {a.x / l, a.y / l, a.z / l};
}
Vec3d right_vector(const Camera& c) { return unit(cross(c.target - c.position, c.up)); }

// ---- interpolation ----------------------------------------------------------------------------------------

const char* kAllInterps[] = {"step", "linear", "smooth", "smooth_clamped", "exponential"};

TEST(Timeline, ValuesAreExactAtKeys) {
  for (const char* interp : kAllInterps) {
    SCOPED_TRACE(interp);
    const Timeline t = make(std::string(R"("tracks": [
      {"path": "/camera/position", "interp": ")") +
                            interp + R"(", "keys": [
        {"frame": 0, "value": [0.1, 0.3, -4]},
        {"frame": 17, "value": [1.7, 0.7, -3.3]},
        {"frame": 40, "value": [0.3, 2.9, -1.1]},
        {"frame": 100, "value": [2.5, 0.2, -5.5]}]},
      {"path": "/camera/fov", "interp": ")" +
                            interp + R"(", "keys": [
        {"frame": 0, "value": 40}, {"frame": 33, "value": 12.25}, {"frame": 77, "value": 61}]}])");
    const Scene s0 = t.evaluate(0), s17 = t.evaluate(17), s40 = t.evaluate(40), s100 = t.evaluate(100);
    EXPECT_EQ(s0.camera.position, (Vec3d{0.1, 0.3, -4}));
    EXPECT_EQ(s17.camera.position, (Vec3d{1.7, 0.7, -3.3}));
    EXPECT_EQ(s40.camera.position, (Vec3d{0.3, 2.9, -1.1}));
    EXPECT_EQ(s100.camera.position, (Vec3d{2.5, 0.2, -5.5}));
    EXPECT_EQ(t.evaluate(33).camera.fov, 12.25);
    EXPECT_EQ(t.evaluate(77).camera.fov, 61);
    // Outside the keys the end values hold.
    EXPECT_EQ(t.evaluate(90).camera.fov, 61);
    EXPECT_EQ(t.evaluate(1000).camera.position, (Vec3d{2.5, 0.2, -5.5}));
  }
}

TEST(Timeline, ValueIsContinuousAcrossKeys) {
  for (const char* interp : {"linear", "smooth", "smooth_clamped", "exponential"}) {
    SCOPED_TRACE(interp);
    const Timeline t = make(std::string(R"("tracks": [{"path": "/camera/fov", "interp": ")") + interp +
                            R"(", "keys": [{"frame": 0, "value": 40}, {"frame": 10, "value": 20},
                               {"frame": 45, "value": 70}, {"frame": 50, "value": 65}]}])");
    for (double key : {10.0, 45.0}) {
      const double at = t.track_value("/camera/fov", key)[0];
      for (double h : {1e-3, 1e-6}) {
        EXPECT_NEAR(t.track_value("/camera/fov", key - h)[0], at, 20 * h);
        EXPECT_NEAR(t.track_value("/camera/fov", key + h)[0], at, 20 * h);
      }
    }
  }
}

// One-sided difference quotients on both sides of `frame`.
std::pair<double, double> slopes(const Timeline& t, const std::string& path, double frame, size_t c = 0) {
  const double h = 1e-5;
  const double at = t.track_value(path, frame)[c];
  return {(at - t.track_value(path, frame - h)[c]) / h, (t.track_value(path, frame + h)[c] - at) / h};
}

TEST(Timeline, SmoothHasContinuousSlopeAcrossUnevenKeys) {
  const std::string keys = R"("keys": [{"frame": 0, "value": [0, 0, -4]}, {"frame": 7, "value": [2, 1, -3]},
       {"frame": 50, "value": [2.5, -1, -1]}, {"frame": 56, "value": [-1, 0.5, -6]}, {"frame": 100, "value": [0, 3, -4]}])";
  const Timeline smooth =
      make(R"("tracks": [{"path": "/camera/position", "interp": "smooth", )" + keys + "}]");
  const Timeline linear =
      make(R"("tracks": [{"path": "/camera/position", "interp": "linear", )" + keys + "}]");
  for (double key : {7.0, 50.0, 56.0}) {
    for (size_t c = 0; c < 3; ++c) {
      SCOPED_TRACE("key " + std::to_string(key) + " component " + std::to_string(c));
      const auto [left, right] = slopes(smooth, "/camera/position", key, c);
      EXPECT_NEAR(left, right, 1e-3 * (1 + std::fabs(left)));
    }
  }
  // The same check sees the kinks of linear interpolation: it is not vacuous.
  const auto [left, right] = slopes(linear, "/camera/position", 7, 0);
  EXPECT_GT(std::fabs(left - right), 0.1);
}

TEST(Timeline, SmoothReproducesConstantVelocity) {
  // Keys on one straight line at one speed but uneven spacing: smooth must not wobble.
  const Timeline t = make(R"("tracks": [{"path": "/camera/fov", "interp": "smooth", "keys": [
      {"frame": 0, "value": 10}, {"frame": 3, "value": 13}, {"frame": 40, "value": 50}, {"frame": 41, "value": 51},
      {"frame": 90, "value": 100}]}])");
  for (double f = 0; f <= 90; f += 0.5) EXPECT_NEAR(t.track_value("/camera/fov", f)[0], 10 + f, 1e-9) << f;
}

TEST(Timeline, SmoothClampedDoesNotOvershoot) {
  // y holds at 1 between frames 30 and 60 while x and z move: the unclamped spline swings y past 1 there.
  const std::string keys =
      R"("keys": [{"frame": 0, "value": [0, 0, -4]}, {"frame": 30, "value": [3, 1, -4.5]},
      {"frame": 60, "value": [6, 1, -3]}, {"frame": 90, "value": [6, 4, -4]}, {"frame": 91, "value": [5, 4.2, -4]}])";
  const Timeline clamped =
      make(R"("tracks": [{"path": "/camera/position", "interp": "smooth_clamped", )" + keys + "}]");
  const Timeline smooth =
      make(R"("tracks": [{"path": "/camera/position", "interp": "smooth", )" + keys + "}]");
  const double frames[] = {0, 30, 60, 90, 91};
  double smooth_overshoot = 0;
  for (size_t k = 0; k + 1 < std::size(frames); ++k) {
    const std::vector<double> a = clamped.track_value("/camera/position", frames[k]);
    const std::vector<double> b = clamped.track_value("/camera/position", frames[k + 1]);
    for (double f = frames[k]; f <= frames[k + 1]; f += 0.125) {
      const std::vector<double> v = clamped.track_value("/camera/position", f);
      const std::vector<double> s = smooth.track_value("/camera/position", f);
      for (size_t c = 0; c < 3; ++c) {
        const double lo = std::min(a[c], b[c]), hi = std::max(a[c], b[c]);
        EXPECT_GE(v[c], lo - 1e-12) << "frame " << f << " component " << c;
        EXPECT_LE(v[c], hi + 1e-12) << "frame " << f << " component " << c;
        smooth_overshoot = std::max({smooth_overshoot, s[c] - hi, lo - s[c]});
      }
    }
  }
  EXPECT_GT(smooth_overshoot, 0.05);  // the unclamped spline does overshoot on these keys
  // Clamped is still smooth where every component keeps going one way: slope continuous at frame 30 for x.
  const auto [left, right] = slopes(clamped, "/camera/position", 30, 0);
  EXPECT_NEAR(left, right, 1e-3 * (1 + std::fabs(left)));
}

TEST(Timeline, StepHoldsUntilTheNextKey) {
  const Timeline t = make(R"("tracks": [
      {"path": "/camera/fov", "interp": "step", "keys": [{"frame": 0, "value": 40}, {"frame": 20, "value": 25},
        {"frame": 21, "value": 30}]},
      {"path": "/lights/0/shadows", "keys": [{"frame": 0, "value": true}, {"frame": 50, "value": false}]}])");
  for (int f = 0; f < 20; ++f) EXPECT_EQ(t.evaluate(f).camera.fov, 40) << f;
  EXPECT_EQ(t.evaluate(20).camera.fov, 25);
  for (int f = 21; f <= 100; f += 7) EXPECT_EQ(t.evaluate(f).camera.fov, 30) << f;
  EXPECT_TRUE(t.evaluate(49).lights[0].shadows);
  EXPECT_FALSE(t.evaluate(50).lights[0].shadows);
}

TEST(Timeline, EasingEndpointsAndShape) {
  for (const char* name : kEaseNames) {
    Ease e;
    ASSERT_TRUE(Ease::named(name, &e)) << name;
    EXPECT_EQ(e.apply(0), 0) << name;
    EXPECT_EQ(e.apply(1), 1) << name;
    double previous = 0;
    for (double u = 0.01; u < 1; u += 0.01) {
      const double v = e.apply(u);
      EXPECT_GT(v, previous) << name << " is monotone, u=" << u;
      previous = v;
    }
  }
  Ease in, out, in_out;
  Ease::named("ease-in", &in);
  Ease::named("ease-out", &out);
  Ease::named("ease-in-out", &in_out);
  EXPECT_LT(in.apply(0.1), 0.1);                                                   // starts slow
  EXPECT_GT(out.apply(0.1), 0.1);                                                  // starts fast
  EXPECT_NEAR(in_out.apply(0.5), 0.5, 1e-12);                                      // symmetric
  EXPECT_LT(in.apply(0.01) / 0.01, 0.1);                                           // zero slope at the start
  EXPECT_NEAR(Ease::cubic_bezier(0.25, 0.25, 0.75, 0.75).apply(0.3), 0.3, 1e-12);  // the diagonal is linear
  // Through a timeline: an eased segment is exact at both keys and slow at its start.
  const Timeline t = make(R"("tracks": [{"path": "/camera/fov", "ease": "ease-in-out",
      "keys": [{"frame": 0, "value": 40}, {"frame": 100, "value": 20}]}])");
  EXPECT_EQ(t.evaluate(0).camera.fov, 40);
  EXPECT_EQ(t.evaluate(100).camera.fov, 20);
  EXPECT_LT(40 - t.track_value("/camera/fov", 1)[0], 0.2 * 0.01 * 20);
}

TEST(Timeline, ExponentialIsLogLinear) {
  const Timeline t = make(R"("tracks": [{"path": "/camera/fov", "interp": "exponential",
      "keys": [{"frame": 0, "value": 60}, {"frame": 100, "value": 0.0006}]}])");
  const double expected = std::pow(0.0006 / 60, 1.0 / 100);
  for (int f = 0; f < 100; ++f) {
    const double ratio = t.evaluate(f + 1).camera.fov / t.evaluate(f).camera.fov;
    EXPECT_NEAR(ratio, expected, 1e-12) << f;
  }
}

TEST(Timeline, ZoomIsLogLinearAlongAFixedDirection) {
  const Timeline t =
      make(R"("zoom": {"target": [0.1, 0.2, -1.0], "start_distance": 4, "end_distance": 4e-6})", 299);
  const Vec3d target{0.1, 0.2, -1.0};
  const double expected = std::pow(1e-6, 1.0 / 299);
  const Vec3d direction0 = unit(t.evaluate(0).camera.position - target);
  double previous = 0;
  for (int f = 0; f <= 299; ++f) {
    const Camera c = t.evaluate(f).camera;
    EXPECT_EQ(c.target, target);
    const double d = length(c.position - target);
    if (f > 0) {
      EXPECT_NEAR(d / previous, expected, 1e-9) << f;
    }
    EXPECT_GT(dot(unit(c.position - target), direction0), 1 - 1e-9) << f;
    previous = d;
  }
  EXPECT_NEAR(length(t.evaluate(0).camera.position - target), 4, 1e-12);
  EXPECT_NEAR(length(t.evaluate(299).camera.position - target), 4e-6, 1e-15);
  // The default direction comes from the scene's camera.
  EXPECT_GT(dot(direction0, unit(Vec3d{0, 0, -4} - target)), 1 - 1e-12);
}

TEST(Timeline, ZoomEaseKeepsTheEnds) {
  const Timeline t = make(R"("zoom": {"target": [0, 0, -1], "start_distance": 2, "end_distance": 0.002,
      "start_frame": 10, "end_frame": 90, "ease": "ease-in-out"})");
  auto distance = [&](int f) { return length(t.evaluate(f).camera.position - Vec3d{0, 0, -1}); };
  EXPECT_NEAR(distance(0), 2, 1e-12);
  EXPECT_NEAR(distance(10), 2, 1e-12);
  EXPECT_NEAR(distance(90), 0.002, 1e-15);
  EXPECT_NEAR(distance(100), 0.002, 1e-15);
  EXPECT_NEAR(distance(50), std::sqrt(2 * 0.002), 1e-9);  // ease-in-out is symmetric: half way in log space
  EXPECT_GT(distance(11) / distance(10), distance(51) / distance(50));  // starts slower than the middle
}

TEST(Timeline, IntegerValuesAreRounded) {
  const Timeline t = make(R"("tracks": [{"path": "/objects/0/iterations",
      "keys": [{"frame": 0, "value": 10}, {"frame": 100, "value": 30}]}])");
  const Json j = t.evaluate_json(33);
  EXPECT_TRUE(j["objects"][0]["iterations"].is_number_integer());
  EXPECT_EQ(j["objects"][0]["iterations"].get<int>(), 17);  // 10 + 20 * 0.33 = 16.6
  // Camera coordinates written as integers in the file stay continuous.
  const Timeline p = make(R"("tracks": [{"path": "/camera/position",
      "keys": [{"frame": 0, "value": [0, 0, -4]}, {"frame": 100, "value": [0, 0, -3]}]}])");
  EXPECT_DOUBLE_EQ(p.evaluate(50).camera.position.z, -3.5);
}

TEST(Timeline, TimeKeysUseFps) {
  const Timeline t = make(R"("tracks": [{"path": "/camera/fov",
      "keys": [{"time": 0, "value": 40}, {"time": 1.5, "value": 10}, {"time": 3.3, "value": 30}]}])");
  EXPECT_EQ(t.evaluate(45).camera.fov, 10);
  EXPECT_EQ(t.evaluate(99).camera.fov, 30);
  EXPECT_NEAR(t.track_value("/camera/fov", 22.5)[0], 25, 1e-12);
}

TEST(Timeline, EvaluatedJsonAndHashes) {
  const Timeline t = make(R"("tracks": [{"path": "/camera/fov", "keys": [{"frame": 0, "value": 40},
      {"frame": 50, "value": 30}]}])");
  const Json j = t.evaluate_json(25);
  EXPECT_FALSE(j.contains("tracks"));
  EXPECT_EQ(j["camera"]["fov"].get<double>(), 35);
  EXPECT_NE(json_sha1(t.evaluate_json(10)), json_sha1(t.evaluate_json(11)));
  EXPECT_EQ(json_sha1(t.evaluate_json(60)), json_sha1(t.evaluate_json(61)));  // held after the last key
  EXPECT_EQ(t.content_hash(), make(R"("tracks": [{"path": "/camera/fov", "keys": [{"frame": 0, "value": 40},
      {"frame": 50, "value": 30}]}])")
                                  .content_hash());
  EXPECT_NE(t.content_hash(), make(R"("tracks": [{"path": "/camera/fov", "keys": [{"frame": 0, "value": 40},
      {"frame": 50, "value": 31}]}])")
                                  .content_hash());
}

TEST(Timeline, PlainSceneIsAStillTimeline) {
  const Timeline t = Timeline::load(kTimelines + "/still.json");
  EXPECT_EQ(json_sha1(t.evaluate_json(t.first_frame())), json_sha1(t.evaluate_json(t.last_frame())));
  EXPECT_NE(t.describe().find("animation: none"), std::string::npos);
}

TEST(Timeline, DescribeListsFramesAndTracks) {
  const Timeline t = make(R"("tracks": [{"path": "/camera/position", "interp": "smooth", "keys": [
      {"frame": 0, "value": [0, 0, -4]}, {"frame": 100, "value": [1, 0, -4]}, {"frame": 299, "value": [2, 0, -4]}]}])",
                          299);
  const std::string d = t.describe();
  EXPECT_NE(d.find("/camera/position: 3 keys, frames 0-299, smooth"), std::string::npos) << d;
  EXPECT_NE(d.find("300 frames, 10 s at 30 fps"), std::string::npos) << d;
  EXPECT_NE(d.find("64x36"), std::string::npos) << d;
}

// ---- cameras that never flip ------------------------------------------------------------------------------

void expect_no_flip(const Timeline& t, double min_dot) {
  Vec3d previous = right_vector(t.evaluate(t.first_frame()).camera);
  for (int f = t.first_frame() + 1; f <= t.last_frame(); ++f) {
    const Vec3d right = right_vector(t.evaluate(f).camera);
    EXPECT_GT(dot(previous, right), min_dot) << "frame " << f;
    previous = right;
  }
}

TEST(Timeline, KeyedOrbitThrough360DegreesNeverFlips) {
  // Eight keys around a circle (closed), smooth: the right vector turns steadily, never reverses.
  std::string keys;
  for (int k = 0; k <= 8; ++k) {
    const double a = k * M_PI / 4;
    keys += std::string(k ? ", " : "") + "{\"frame\": " + std::to_string(k * 30) + ", \"value\": [" +
            std::to_string(3 * std::sin(a)) + ", 0.8, " + std::to_string(-3 * std::cos(a)) + "]}";
  }
  const Timeline t =
      make(R"("tracks": [{"path": "/camera/position", "interp": "smooth", "keys": [)" + keys + "]}]", 240);
  expect_no_flip(t, std::cos(5 * M_PI / 180));  // at most 5 degrees per frame for 1.5 degrees of orbit
  // It does go all the way round.
  EXPECT_LT(dot(right_vector(t.evaluate(0).camera), right_vector(t.evaluate(120).camera)), -0.99);
}

TEST(Timeline, OrbitHelperOverThePolesNeverFlips) {
  // An orbit about a horizontal axis passes over both poles; it turns the up vector with the camera.
  const Timeline t = make(R"("orbit": {"center": [0, 0, 0], "axis": [1, 0, 0], "end_angle": 360})", 240);
  expect_no_flip(t, std::cos(5 * M_PI / 180));
  const Camera c0 = t.evaluate(0).camera, c60 = t.evaluate(60).camera, c240 = t.evaluate(240).camera;
  EXPECT_NEAR(length(c60.position - c0.target), 4, 1e-12);
  EXPECT_NEAR(c60.position.y, 4, 1e-9);  // a quarter turn about +x takes -z to +y
  EXPECT_NEAR(c240.position.z, -4, 1e-9);
}

// An orbit turns the whole rig, so however far it turns per frame the camera does not flip; the check once
// compared right vectors frame to frame and refused 720 degrees in 3 frames (found by the render fuzzer).
TEST(Timeline, AFastOrbitIsNotAFlip) {
  for (int last : {1, 2, 3, 5}) {
    SCOPED_TRACE(last);
    const Timeline t = make(R"("orbit": {"axis": [0, 1, 0], "end_angle": -720})", last);
    EXPECT_NEAR(dot(right_vector(t.evaluate(0).camera), right_vector(t.evaluate(last).camera)), 1, 1e-9);
  }
}

TEST(Timeline, ExampleOrbitNeverFlips) {
  const Timeline t = Timeline::load(kTimelines + "/orbit.json");
  expect_no_flip(t, std::cos(10 * M_PI / 180));
}

// ---- bad input --------------------------------------------------------------------------------------------

struct BadCase {
  const char* file;       // under bad/ or bad-semantic/
  const char* marker;     // text in the file; '|' marks the reported position (else its start)
  const char* pointer;    // expected JSON pointer
  const char* message;    // expected in the message
  const char* hint = "";  // expected in the hint
};

const BadCase kBadCases[] = {
    {"bad/unknown-track-key.json", "|\"intrep\"", "/tracks/0/intrep", "intrep", "interp"},
    {"bad/unknown-key-key.json", "|\"vaule\"", "/tracks/0/keys/1/vaule", "vaule", "value"},
    {"bad/unknown-top-level-key.json", "|\"trakcs\"", "/trakcs", "trakcs", "tracks"},
    {"bad/version-missing.json", "|{", "", "needs \"version\": 1"},
    {"bad/version-2.json", "\"version\": |2", "/version", "unsupported timeline version 2"},
    {"bad/keys-not-array.json", "\"keys\": |{", "/tracks/0/keys", "array"},
    {"bad/frame-string.json", "\"frame\": |\"10\"", "/tracks/0/keys/0/frame", ""},
    {"bad/unknown-interp.json", "\"interp\": |\"cubic\"", "/tracks/0/interp", "cubic"},
    {"bad/ease-x-out-of-range.json", "\"ease\": |[1.5", "/tracks/0/keys/0/ease",
     "x1 and x2 must be in [0, 1]"},
    {"bad/frame-and-time.json", "|{\"frame\": 0, \"time\"", "/tracks/0/keys/0", "not both"},
    {"bad/key-without-value.json", "|{\"frame\": 0}", "/tracks/0/keys/0", "needs a \"value\""},
    {"bad/path-not-a-pointer.json", "\"path\": |\"camera/fov\"", "/tracks/0/path", "not a JSON pointer"},
    {"bad/path-into-output.json", "\"path\": |\"/output/width\"", "/tracks/0/path",
     "output cannot be animated"},
    {"bad/negative-time.json", "\"time\": |-1", "/tracks/0/keys/0/time", "outside output.frames [0, 59]"},
    {"bad/zoom-without-end.json", "\"zoom\": |{", "/zoom", "end_distance"},
    {"bad-semantic/frame-outside-range.json", "\"frame\": |60", "/tracks/0/keys/1/frame",
     "key frame 60 is outside output.frames [0, 59]"},
    {"bad-semantic/frames-not-increasing.json", "\"frame\": |20", "/tracks/0/keys/2/frame",
     "key frames must increase: frame 20 does not come after frame 30"},
    {"bad-semantic/path-missing-member.json", "\"path\": |\"/camera/fvo\"", "/tracks/0/path",
     "path /camera/fvo does not exist: /camera has no \"fvo\"", "fov"},
    {"bad-semantic/path-missing-index.json", "\"path\": |\"/objects/2/power\"", "/tracks/0/path",
     "/objects has 1 element, no index 2"},
    {"bad-semantic/path-through-number.json", "\"path\": |\"/camera/fov/x\"", "/tracks/0/path",
     "/camera/fov is a number, it has no \"x\""},
    {"bad-semantic/value-wrong-shape.json", "|[0, -3]", "/tracks/0/keys/1/value",
     "wrong shape: /camera/position is an array of 3 numbers, this is an array of 2 numbers"},
    {"bad-semantic/infinite-after-evaluation.json", "\"value\": |1,", "/tracks/0/keys/0/value",
     "/lights/0/intensity evaluates to inf at frame"},
    {"bad-semantic/exponential-through-zero.json", "\"value\": [|0, 0, -4]", "/tracks/0/keys/0/value/0",
     "exponential interpolation needs non-zero values of one sign"},
    {"bad-semantic/boolean-linear.json", "\"interp\": |\"linear\"", "/tracks/0/interp", "it can only step"},
    {"bad-semantic/zoom-and-position-track.json", "\"path\": |\"/camera/position\"", "/tracks/0/path",
     "the zoom drives /camera/position"},
    {"bad-semantic/two-tracks-one-value.json", "\"path\": |\"/camera/position/2\"", "/tracks/1/path",
     "already animated by the track at /tracks/0"},
    {"bad-semantic/integer-with-fraction.json", "|12.5", "/tracks/0/keys/1/value", "takes an integer"},
    {"bad-semantic/range-between-keys.json", "\"value\": |2", "/objects/0/power",
     "(at frame 1, animated by the track at /tracks/0)"},
    {"bad-semantic/camera-flip.json", "\"tracks\": [\n    |{", "/tracks/0",
     "the camera flips between frames 29 and 30"},
    {"bad/output-unknown-compression.json", "\"compression\": |\"dwaaa\"", "/output/exr/compression",
     "'dwaaa' is not one of", "did you mean 'dwaa'?"},
    {"bad/output-unknown-pass.json", "|\"normals\"", "/output/passes/1", "unknown pass 'normals'",
     "the passes are"},
    {"bad/output-zip-level-out-of-range.json", "\"level\": |0", "/output/exr/level", "between 1 and 9"},
    {"bad-semantic/output-level-for-piz.json", "\"level\": |3", "/output/exr/level",
     "compression 'piz' has no level", "remove \"level\""},
    {"bad-semantic/output-zip-level-fraction.json", "\"level\": |4.5", "/output/exr/level",
     "expected an integer"},
};

// 1-based line and column of the marker's '|' (or start) in `text`.
std::pair<int, int> marker_position(const std::string& text, const std::string& marker) {
  const size_t bar = marker.find('|');
  const std::string needle =
      bar == std::string::npos ? marker : marker.substr(0, bar) + marker.substr(bar + 1);
  const size_t at = text.find(needle);
  if (at == std::string::npos) return {-1, -1};
  const size_t pos = at + (bar == std::string::npos ? 0 : bar);
  int line = 1, column = 1;
  for (size_t i = 0; i < pos; ++i) {
    if (text[i] == '\n') {
      ++line;
      column = 1;
    } else {
      ++column;
    }
  }
  return {line, column};
}

TEST(TimelineBadInput, EachNamesFileLineColumnPointerAndProblem) {
  for (const BadCase& c : kBadCases) {
    SCOPED_TRACE(c.file);
    const std::string path = std::string(BULBFARM_TEST_DATA) + "/timelines/" + c.file;
    const auto [line, column] = marker_position(test::read_file(path), c.marker);
    ASSERT_GT(line, 0) << "marker not in file: " << c.marker;
    try {
      Timeline::load(path);
      ADD_FAILURE() << "loaded without error";
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), ExitCode::kBadInput);
      EXPECT_EQ(e.where().file, path);
      EXPECT_EQ(e.where().line, line) << e.format();
      EXPECT_EQ(e.where().column, column) << e.format();
      EXPECT_EQ(e.pointer(), c.pointer) << e.format();
      EXPECT_NE(std::string(e.what()).find(c.message), std::string::npos) << e.format();
      EXPECT_NE(e.hint().find(c.hint), std::string::npos) << e.format();
    }
  }
}

TEST(TimelineBadInput, EveryBadFileIsInTheMatrix) {
  size_t files = 0;
  for (const std::string& dir : {kBad, kBadSemantic}) {
    for (const auto& entry : fs::directory_iterator(dir)) {
      ++files;
      const std::string name = fs::path(dir).filename().string() + "/" + entry.path().filename().string();
      bool listed = name == "bad/truncated.json" || name == "bad/not-utf8.json";
      for (const BadCase& c : kBadCases) listed = listed || name == c.file;
      EXPECT_TRUE(listed) << name;
    }
  }
  EXPECT_EQ(files, std::size(kBadCases) + 2);
}

TEST(TimelineBadInput, NotJsonAndNotUtf8AndMissingFile) {
  for (const char* name : {"truncated.json", "not-utf8.json"}) {
    SCOPED_TRACE(name);
    try {
      Timeline::load(kBad + "/" + name);
      ADD_FAILURE() << "loaded without error";
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), ExitCode::kBadInput);
      EXPECT_EQ(e.where().file, kBad + "/" + name);
      EXPECT_GT(e.where().line, 1) << e.format();
      EXPECT_GT(e.where().column, 0) << e.format();
    }
  }
  try {
    Timeline::load(kBad + "/not-utf8.json");
  } catch (const Error& e) {
    EXPECT_EQ(e.where().line, 9) << e.format();  // the line of the Latin-1 byte
    EXPECT_NE(std::string(e.what()).find("UTF-8"), std::string::npos) << e.format();
  }
  try {
    Timeline::load(kBad + "/no-such-file.json");
    ADD_FAILURE() << "loaded a missing file";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ExitCode::kBadInput);
    EXPECT_NE(e.format().find("no-such-file.json"), std::string::npos) << e.format();
  }
}

TEST(TimelineBadInput, ValuesThatLeaveTheirRangeBetweenKeysAreFoundAtLoad) {
  // Nothing at the keys is wrong, but an ease that dips below 0 takes the power below 2 between them.
  EXPECT_NO_THROW(make(R"("tracks": [{"path": "/objects/0/power", "keys": [{"frame": 0, "value": 2},
      {"frame": 100, "value": 8}]}])"));
  EXPECT_THROW(make(R"("tracks": [{"path": "/objects/0/power", "ease": [0.3, -0.5, 0.7, 1],
      "keys": [{"frame": 0, "value": 2}, {"frame": 100, "value": 8}]}])"),
               Error);
}

// ---- the command line on the examples ---------------------------------------------------------------------

std::vector<std::string> example_timelines() {
  std::vector<std::string> files;
  for (const auto& entry : fs::directory_iterator(kTimelines))
    if (entry.path().extension() == ".json") files.push_back(entry.path().string());
  std::sort(files.begin(), files.end());
  return files;
}

TEST(TimelineExamples, AllExamplesExist) {
  for (const char* name : {"zoom-in.json", "bulb-view.json", "mandelbox-zoom.json", "mandelbox-view.json",
                           "orbit.json", "power-morph.json", "mandelbox-flight.json", "csg.json"})
    EXPECT_TRUE(fs::exists(kTimelines + "/" + name)) << name;
}

TEST(TimelineExamples, LoadAndEvaluateEveryFrame) {
  for (const std::string& file : example_timelines()) {
    SCOPED_TRACE(file);
    const Timeline t = Timeline::load(file);
    for (int f = t.first_frame(); f <= t.last_frame(); ++f) ASSERT_NO_THROW(t.evaluate(f)) << f;
  }
}

TEST(TimelineExamples, ZoomInIsTheMainJob) {
  const Timeline t = Timeline::load(kTimelines + "/zoom-in.json");
  const Scene first = t.evaluate(t.first_frame());
  EXPECT_EQ(first.output.width, 1280);
  EXPECT_EQ(first.output.height, 720);
  EXPECT_LE(first.output.samples, 2);
  const double seconds = (t.last_frame() - t.first_frame() + 1) / t.fps();
  EXPECT_GE(seconds, 9);
  EXPECT_LE(seconds, 11);
  const Scene last = t.evaluate(t.last_frame());
  const double start = length(first.camera.position - first.camera.target);
  const double end = length(last.camera.position - last.camera.target);
  EXPECT_LE(end / start, 1.001e-4);  // a deep zoom: at least four orders of magnitude
}

TEST(TimelineCli, CheckAcceptsEveryExample) {
  for (const std::string& file : example_timelines()) {
    SCOPED_TRACE(file);
    const auto r = test::bulbfarm("check " + test::quote(file));
    EXPECT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.out.find("frames"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("resolution"), std::string::npos) << r.out;
  }
  // The main job is find-zoom's: per-frame camera keys and an iteration ramp, an ordinary timeline.
  const auto zoom = test::bulbfarm("check " + test::quote(kTimelines + "/zoom-in.json"));
  EXPECT_NE(zoom.out.find("/camera/position"), std::string::npos) << zoom.out;
  EXPECT_NE(zoom.out.find("/objects/0/iterations"), std::string::npos) << zoom.out;
}

TEST(TimelineCli, CheckRejectsABadFileWithItsLocation) {
  const std::string file = kBadSemantic + "/path-missing-member.json";
  const auto r = test::bulbfarm("check " + test::quote(file));
  EXPECT_EQ(r.exit_code, 2);
  const auto [line, column] = marker_position(test::read_file(file), "\"path\": |\"/camera/fvo\"");
  EXPECT_NE(r.err.find(file + ":" + std::to_string(line) + ":" + std::to_string(column) +
                       ": error: at /tracks/0/path"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("did you mean"), std::string::npos) << r.err;
}

TEST(TimelineCli, RenderAnyFrameOfTheZoom) {
  test::TempDir dir;
  for (int frame : {0, 150, 299}) {
    const std::string out = dir.file("zoom." + std::to_string(frame) + ".png");
    const auto r = test::bulbfarm("render " + test::quote(kTimelines + "/zoom-in.json") + " --frame " +
                                  std::to_string(frame) + " --width 64 --height 36 --samples 1 --out " +
                                  test::quote(out));
    EXPECT_EQ(r.exit_code, 0) << r.err;
    EXPECT_TRUE(fs::exists(out)) << frame;
  }
}

}  // namespace
}  // namespace bulbfarm
