// JSON -> Scene: good scenes give the expected values and defaults; each kind of bad input gives a
// bad-input error naming file:line:column, the JSON pointer of the field, and what is wrong.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "renderer/scene/scene_json.h"

namespace bulbfarm {
namespace {

const std::string kData = BULBFARM_TEST_DATA;
const std::string kScenes = kData + "/scenes";
const std::string kTimelines = std::string(BULBFARM_SOURCE_DIR) + "/timelines";

Scene load(const std::string& path) { return parse_scene(JsonDoc::parse_file(path)); }
Scene from_text(const std::string& text) { return parse_scene(JsonDoc::parse_text(text, "s.json")); }

struct Expected {
  int line, column;
  std::string pointer;
  std::string message;    // a substring of the message
  std::string hint = {};  // a substring of the hint; empty: not checked
};

void expect_error(const Error& e, const Expected& x) {
  EXPECT_EQ(e.code(), ExitCode::kBadInput) << e.format();
  EXPECT_EQ(e.where().line, x.line) << e.format();
  EXPECT_EQ(e.where().column, x.column) << e.format();
  EXPECT_EQ(e.pointer(), x.pointer) << e.format();
  EXPECT_NE(std::string(e.what()).find(x.message), std::string::npos) << e.format();
  if (!x.hint.empty()) {
    EXPECT_NE(e.hint().find(x.hint), std::string::npos) << e.format();
  }
}

template <class F>
void expect_bad(F&& parse, const Expected& x, const std::string& file = "s.json") {
  try {
    parse();
    ADD_FAILURE() << "no error; expected: " << x.message;
  } catch (const Error& e) {
    EXPECT_EQ(e.where().file, file);
    expect_error(e, x);
  }
}

void expect_bad_text(const std::string& text, const Expected& x) {
  SCOPED_TRACE(text);
  expect_bad([&] { from_text(text); }, x);
}

// ---- good scenes

TEST(SceneJson, MinimalSceneTakesEveryDefault) {
  const Scene s = load(kScenes + "/minimal.json");
  const Scene defaults;
  EXPECT_EQ(s.source, kScenes + "/minimal.json");
  EXPECT_EQ(s.output.width, defaults.output.width);
  EXPECT_EQ(s.output.height, defaults.output.height);
  EXPECT_EQ(s.output.samples, defaults.output.samples);
  EXPECT_EQ(s.output.fps, defaults.output.fps);
  EXPECT_EQ(s.output.first_frame, 0);
  EXPECT_EQ(s.output.last_frame, 0);
  EXPECT_EQ(s.output.name, "frame");
  EXPECT_EQ(s.camera.position, defaults.camera.position);
  EXPECT_EQ(s.camera.fov, defaults.camera.fov);
  ASSERT_EQ(s.objects.size(), 1u);
  const Object& o = s.objects[0];
  EXPECT_EQ(o.type, "mandelbulb");
  ASSERT_TRUE(std::holds_alternative<ShapeParams>(o.node));
  const Fractal& fractal = std::get<Fractal>(std::get<ShapeParams>(o.node));
  ASSERT_NE(fractal.single<Mandelbulb>(), nullptr);
  EXPECT_EQ(fractal.single<Mandelbulb>()->power, 8);
  EXPECT_EQ(fractal.iterations, 12);
  EXPECT_EQ(fractal.bailout, 2);
  EXPECT_EQ(fractal.single<Mandelbulb>()->form, BulbForm::kAuto);
  EXPECT_EQ(o.transform.scale, 1);
  EXPECT_EQ(o.material.color, Material{}.color);
  EXPECT_TRUE(o.material.palette.empty());
  // No "lights" key: a key light that follows the camera, with shadows, and a sky fill.
  ASSERT_EQ(s.lights.size(), 2u);
  EXPECT_EQ(s.lights[0].type, LightType::kDirectional);
  EXPECT_EQ(s.lights[0].space, LightSpace::kCamera);
  EXPECT_TRUE(s.lights[0].shadows);
  EXPECT_EQ(s.lights[1].type, LightType::kSky);
  EXPECT_FALSE(s.render.shadow_reach);
  EXPECT_EQ(s.camera.exposure, 0);
  EXPECT_EQ(s.fog.density, 0);
  EXPECT_EQ(s.render.max_steps, defaults.render.max_steps);
  EXPECT_EQ(s.render.precision, Precision::kAuto);
}

TEST(SceneJson, FullSceneReadsEveryField) {
  const Scene s = load(kScenes + "/full.json");
  EXPECT_EQ(s.output.width, 320);
  EXPECT_EQ(s.output.height, 180);
  EXPECT_EQ(s.output.samples, 2);
  EXPECT_EQ(s.output.fps, 24);
  EXPECT_EQ(s.output.first_frame, 5);
  EXPECT_EQ(s.output.last_frame, 29);
  EXPECT_EQ(s.output.name, "full-test");
  EXPECT_EQ(s.camera.target, (Vec3d{0, 0.1, 0}));
  EXPECT_EQ(s.camera.fov, 35.5);
  ASSERT_EQ(s.objects.size(), 2u);

  const Object& julia_object = s.objects[0];
  const Fractal& julia = std::get<Fractal>(std::get<ShapeParams>(julia_object.node));
  EXPECT_TRUE(julia.julia);
  EXPECT_EQ(julia.iterations, 10);
  EXPECT_EQ(julia.bailout, 4);
  EXPECT_EQ(julia.single<Mandelbulb>()->form, BulbForm::kTrig);
  EXPECT_EQ(julia.c, (Vec3d{-0.2, 0.6, 0.2}));
  EXPECT_EQ(julia_object.transform.position, (Vec3d{0.1, 0.2, 0.3}));
  EXPECT_EQ(julia_object.transform.rotation, (Vec3d{10, 20, 30}));
  EXPECT_EQ(julia_object.transform.scale, 1.5);
  const Material& m = julia_object.material;
  EXPECT_EQ(m.color, (Vec3d{0.9, 0.1, 0.1}));
  ASSERT_EQ(m.palette.size(), 2u);
  EXPECT_EQ(m.palette[1], (Vec3d{0, 1, 0}));
  EXPECT_EQ(m.trap_scale, 2);
  EXPECT_EQ(m.diffuse, 0.7);
  EXPECT_EQ(m.ks, 0.2);
  EXPECT_EQ(m.shininess, 16);

  const Fractal& box = std::get<Fractal>(std::get<ShapeParams>(s.objects[1].node));
  EXPECT_EQ(box.single<Mandelbox>()->scale, -1.5);
  EXPECT_EQ(box.single<Mandelbox>()->min_radius, 0.25);
  EXPECT_EQ(box.iterations, 15);
  EXPECT_EQ(box.bailout, 50);

  EXPECT_TRUE(s.lights.empty());  // "lights": [] means no lights
  EXPECT_EQ(s.background.top, (Vec3d{1, 1, 1}));
  EXPECT_EQ(s.fog.density, 0.05);
  EXPECT_EQ(s.fog.color, (Vec3d{0.5, 0.5, 0.6}));
  const RenderSettings& r = s.render;
  EXPECT_EQ(r.detail, 2);
  EXPECT_EQ(r.epsilon_floor, 1e-9);
  EXPECT_EQ(r.max_steps, 500);
  EXPECT_EQ(r.max_distance, Length::world(50));
  EXPECT_EQ(r.refine_steps, 8);
  EXPECT_EQ(r.relaxation, 1.3);
  EXPECT_EQ(r.normal_offset, 0.25);
  EXPECT_EQ(r.ao_samples, 0);
  EXPECT_EQ(r.ao_radius, Length::hit(0.05));  // a bare number: a fraction of the hit distance
  EXPECT_EQ(r.ao_strength, 0.5);
  EXPECT_EQ(r.ambient, (Vec3d{0.2, 0.2, 0.2}));
  EXPECT_EQ(r.shadow_steps, 100);
  EXPECT_EQ(r.precision, Precision::kDouble);
}

TEST(SceneJson, CsgTreeWithInheritedMaterials) {
  const Scene s = load(kScenes + "/csg.json");
  ASSERT_EQ(s.objects.size(), 3u);
  const Csg& difference = std::get<Csg>(s.objects[0].node);
  EXPECT_EQ(difference.op, CsgOp::kDifference);
  ASSERT_EQ(difference.children.size(), 2u);
  EXPECT_EQ(std::get<Box>(std::get<ShapeParams>(difference.children[0].node)).half_size,
            (Vec3d{0.8, 0.8, 0.8}));
  EXPECT_EQ(std::get<Sphere>(std::get<ShapeParams>(difference.children[1].node)).radius, 1.0);
  // Children take the node's material and may override single fields.
  EXPECT_EQ(difference.children[0].material.color, (Vec3d{0.2, 0.5, 0.9}));
  EXPECT_EQ(difference.children[1].material.color, (Vec3d{0.2, 0.5, 0.9}));
  EXPECT_EQ(difference.children[1].material.ks, 0.9);
  EXPECT_EQ(difference.children[0].material.ks, Material{}.ks);

  const Csg& smooth = std::get<Csg>(s.objects[1].node);
  EXPECT_EQ(smooth.op, CsgOp::kSmoothUnion);
  EXPECT_EQ(smooth.smoothness, 0.2);
  EXPECT_EQ(s.objects[1].transform.rotation, (Vec3d{0, 45, 0}));
  EXPECT_EQ(s.objects[1].transform.scale, 0.5);
  EXPECT_EQ(smooth.children[1].transform.position, (Vec3d{0.4, 0, 0}));

  const Csg& intersection = std::get<Csg>(s.objects[2].node);
  EXPECT_EQ(intersection.op, CsgOp::kIntersection);
  EXPECT_EQ(
      std::get<Fractal>(std::get<ShapeParams>(intersection.children[0].node)).single<Mandelbulb>()->power, 3);

  ASSERT_EQ(s.lights.size(), 2u);
  EXPECT_EQ(s.lights[0].softness, 0.1);
  EXPECT_EQ(s.lights[1].type, LightType::kPoint);
  EXPECT_EQ(s.lights[1].position, (Vec3d{0, 3, -2}));
  EXPECT_EQ(s.lights[1].intensity, 4);
  EXPECT_FALSE(s.lights[1].shadows);
}

TEST(SceneJson, StillIsThePaperFigureSetUp) {
  const Scene s = load(kTimelines + "/still.json");
  EXPECT_EQ(s.output.width, 1280);
  EXPECT_EQ(s.output.height, 720);
  EXPECT_EQ(s.output.samples, 4);
  ASSERT_EQ(s.objects.size(), 1u);
  EXPECT_EQ(std::get<Fractal>(std::get<ShapeParams>(s.objects[0].node)).single<Mandelbulb>()->power, 8);
  ASSERT_EQ(s.lights.size(), 1u);
  EXPECT_EQ(s.lights[0].type, LightType::kDirectional);
  EXPECT_TRUE(s.lights[0].shadows);
  EXPECT_GT(s.render.ao_samples, 0);
  // The bulb (radius about 1.2) fills most of the frame: its angular size is a large part of the fov.
  const Vec3d d{s.camera.position.x - s.camera.target.x, s.camera.position.y - s.camera.target.y,
                s.camera.position.z - s.camera.target.z};
  const double distance = std::sqrt(d.x * d.x + d.y * d.y + d.z * d.z);
  const double bulb_degrees = 2 * std::atan(1.2 / distance) * 180 / M_PI;
  EXPECT_GT(bulb_degrees / s.camera.fov, 0.8);
  EXPECT_LT(bulb_degrees / s.camera.fov, 1.1);
}

TEST(SceneJson, TimelineKeysAreAcceptedAndIgnored) {
  const Scene s = from_text(R"({"version": 1, "tracks": [{"path": "/x"}], "zoom": {"a": 1}, "orbit": {},
                                "objects": [{"type": "sphere"}]})");
  EXPECT_EQ(std::string(kTimelineKeys[0]), "version");
  EXPECT_EQ(std::string(kTimelineKeys[3]), "orbit");
  EXPECT_EQ(kTimelineKeys[4], nullptr);
  EXPECT_EQ(s.objects.size(), 1u);
}

TEST(SceneJson, IntegerFieldsTakeWholeFloats) {
  // A timeline interpolating an integer field can produce 720.0; that is still an integer.
  const Scene s = from_text(R"({"output": {"width": 64.0, "height": 36}, "objects": [{"type": "sphere"}]})");
  EXPECT_EQ(s.output.width, 64);
}

TEST(SceneJson, ParseObjectAlone) {
  const JsonDoc doc = JsonDoc::parse_text(R"({"x": {"type": "box", "half_size": [1, 2, 3]}})", "o.json");
  const Object o = parse_object(doc, "/x");
  EXPECT_EQ(o.type, "box");
  EXPECT_EQ(std::get<Box>(std::get<ShapeParams>(o.node)).half_size, (Vec3d{1, 2, 3}));
}

TEST(SceneJson, DescribeSummarisesTheScene) {
  const std::string text = describe_scene(load(kScenes + "/csg.json"));
  for (const char* part :
       {"resolution: 64x36, 1 sample per pixel", "frames: 0..0 (1 frame", "fov 45",
        "objects (3):", "  difference of 2", "    box: half_size (0.8, 0.8, 0.8)", "    sphere: radius 1",
        "  smooth_union of 2, smoothness 0.2", "scale 0.5", "mandelbulb: power 3, form auto, iterations 12",
        "lights (2):", "point, position (0, 3, -2)", "shadows soft (0.1)", "shadows off", "fog: off",
        "ambient occlusion: 5 samples"}) {
    EXPECT_NE(text.find(part), std::string::npos) << "missing '" << part << "' in:\n" << text;
  }
  const std::string still = describe_scene(load(kTimelines + "/still.json"));
  EXPECT_NE(still.find("resolution: 1280x720, 4 samples per pixel"), std::string::npos) << still;
  EXPECT_NE(still.find("mandelbulb: power 8"), std::string::npos) << still;
  EXPECT_NE(still.find("palette of 3"), std::string::npos) << still;
}

TEST(SceneJson, Sha1IsCanonical) {
  // Known SHA-1 of the text "{}".
  EXPECT_EQ(json_sha1(Json::object()), "BF21A9E8FBC5A3846FB05B4FA0859E0917B2202F");
  const Json a = JsonDoc::parse_text(R"({"b": [1, 2.5], "a": {"y": true, "x": null}})", "a.json").root();
  const Json b = JsonDoc::parse_text(R"({ "a": {"x": null, "y": true},
                                          "b": [1, 2.5] })",
                                     "b.json")
                     .root();
  EXPECT_EQ(json_sha1(a), json_sha1(b));
  const Json c = JsonDoc::parse_text(R"({"b": [1, 2.50001], "a": {"y": true, "x": null}})", "c.json").root();
  EXPECT_NE(json_sha1(a), json_sha1(c));
  EXPECT_EQ(json_sha1(a).size(), 40u);
}

// ---- the bad-input matrix, from files (the CLI tests reuse these fixtures)

struct BadFile {
  const char* file;
  Expected expected;
};

// The leaf of csg_too_deep.json: under 16 unions.
std::string deep_pointer() {
  std::string p = "/objects/0";
  for (int i = 0; i < 16; ++i) p += "/objects/0";
  return p;
}
const std::string kDeepPointer = deep_pointer();

TEST(SceneJson, BadFixtureFiles) {
  const BadFile cases[] = {
      {"not_json.json", {1, 1, "", "unexpected 'this'; expected a value"}},
      {"truncated.json", {4, 38, "/objects/0", "unexpected end of file", "truncated"}},
      {"unknown_field.json", {3, 28, "/objects/0/powr", "unknown field 'powr'", "did you mean 'power'?"}},
      {"wrong_type.json", {2, 23, "/output/width", "expected an integer, got a string"}},
      {"zero_width.json", {2, 23, "/output/width", "must be between 1 and 16384, got 0"}},
      {"negative_height.json", {2, 37, "/output/height", "must be between 1 and 16384, got -36"}},
      {"negative_radius.json", {2, 44, "/objects/0/radius", "must be > 0, got -1"}},
      {"nan.json", {2, 47, "/objects/0/power", "NaN and Infinity are not JSON numbers"}},
      {"power_low.json", {3, 37, "/objects/0/power", "must be between 2 and 64, got 1.5"}},
      {"empty_objects.json", {3, 14, "/objects", "objects must not be empty"}},
      {"unknown_type.json",
       {3, 14, "/objects/0/type", "unknown object type 'mandelbub'", "did you mean 'mandelbulb'?"}},
      {"bad_csg.json", {3, 39, "/objects/0/objects", "this difference needs at least 2 objects"}},
      {"duplicate_key.json", {3, 3, "/objects", "duplicate key 'objects'", "line 2, column 3"}},
      {"bad_utf8.json", {2, 26, "", "invalid UTF-8: byte 0xE9", "UTF-8"}},
      {"camera_degenerate.json",
       {2, 47, "/camera/target", "the camera target is the same point as its position"}},
      {"frames_reversed.json", {2, 29, "/output/frames/1", "the last frame (5) is before the first (10)"}},
      {"frames_too_large.json",
       {2, 25, "/output/frames/0", "frame numbers go up to 9999999, got 2147483640"}},
      {"csg_too_deep.json", {19, 5, kDeepPointer, "nested 17 levels deep; at most 16 are supported"}},
      {"too_many_lights.json", {12, 5, "/lights/8", "9 lights; at most 8 are supported"}},
  };
  for (const BadFile& c : cases) {
    SCOPED_TRACE(c.file);
    const std::string path = kScenes + "/bad/" + c.file;
    expect_bad([&] { load(path); }, c.expected, path);
  }
}

TEST(SceneJson, MissingFile) {
  try {
    load(kScenes + "/bad/does_not_exist.json");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ExitCode::kBadInput);
    EXPECT_EQ(std::string(e.what()),
              "cannot open " + kScenes + "/bad/does_not_exist.json: No such file or directory");
    EXPECT_FALSE(e.hint().empty());
  }
}

// ---- NaN and Inf cannot be written in JSON, but a timeline substitutes values into the document.

TEST(SceneJson, SubstitutedNonFiniteValuesAreRejectedAtTheirField) {
  const std::string text =
      "{\"objects\": [{\"type\": \"mandelbulb\",\n \"power\": 8}],\n \"camera\": {\"fov\": 40}}";
  {
    JsonDoc doc = JsonDoc::parse_text(text, "s.json");
    doc.root()["objects"][0]["power"] = std::numeric_limits<double>::quiet_NaN();
    expect_bad([&] { parse_scene(doc); }, {2, 11, "/objects/0/power", "expected a finite number, got NaN"});
  }
  {
    JsonDoc doc = JsonDoc::parse_text(text, "s.json");
    doc.root()["camera"]["position"] = Json::array({0, std::numeric_limits<double>::infinity(), -3});
    // The substituted value has no position of its own: the nearest ancestor's (the camera object) is used.
    expect_bad([&] { parse_scene(doc); },
               {3, 12, "/camera/position/1", "expected a finite number, got Infinity"});
    // A timeline can give it the position of the key it came from.
    doc.set_location("/camera/position", {"s.json", 40, 7});
    expect_bad([&] { parse_scene(doc); }, {40, 7, "/camera/position/1", "got Infinity"});
  }
  {
    JsonDoc doc = JsonDoc::parse_text(text, "s.json");
    doc.root()["objects"][0]["power"] = 1.0;
    expect_bad([&] { parse_scene(doc); }, {2, 11, "/objects/0/power", "must be between 2 and 64, got 1"});
  }
}

// ---- the same matrix and more, inline: every rule the parser spells out

TEST(SceneJson, TopLevelErrors) {
  expect_bad_text("[1]", {1, 1, "", "expected the scene (a JSON object), got an array"});
  expect_bad_text("{}", {1, 1, "", "missing field 'objects'", "at least one object"});
  expect_bad_text(R"({"objects": {"type": "sphere"}})",
                  {1, 13, "/objects", "expected an array, got an object"});
  expect_bad_text(R"({"objects": [{"type": "sphere"}], "light": []})",
                  {1, 35, "/light", "unknown field 'light'", "did you mean 'lights'?"});
  expect_bad_text(R"({"objects": [{"type": "sphere"}], "qqq": 1})",
                  {1, 35, "/qqq", "unknown field 'qqq'", "known fields:"});
  expect_bad_text(R"({"objects": [1]})",
                  {1, 14, "/objects/0", "expected a scene object (a JSON object), got a number"});
}

TEST(SceneJson, AnUnknownCameraFieldIsReportedBeforeWhatItsDefaultImplies) {
  // Issue 27: "positon" left the default position [0, 0, -3], on the up axis [0, 0, 1], and the error
  // blamed the up vector.
  expect_bad_text(R"({"camera": {"positon": [2, 0, 0], "up": [0, 0, 1]}, "objects": [{"type": "sphere"}]})",
                  {1, 13, "/camera/positon", "unknown field 'positon'", "did you mean 'position'?"});
}

TEST(SceneJson, OutputErrors) {
  const std::string tail = R"(, "objects": [{"type": "sphere"}]})";
  expect_bad_text(R"({"output": {"width": 16385})" + tail, {1, 22, "/output/width", "between 1 and 16384"});
  expect_bad_text(R"({"output": {"height": 2.5})" + tail,
                  {1, 23, "/output/height", "expected an integer, got 2.5"});
  expect_bad_text(R"({"output": {"samples": 0})" + tail,
                  {1, 24, "/output/samples", "between 1 and 1024, got 0"});
  expect_bad_text(R"({"output": {"samples": 1025})" + tail, {1, 24, "/output/samples", "between 1 and 1024"});
  expect_bad_text(R"({"output": {"fps": 0})" + tail, {1, 20, "/output/fps", "must be > 0, got 0"});
  expect_bad_text(R"({"output": {"frames": [-1, 3]})" + tail,
                  {1, 24, "/output/frames/0", "first frame must be >= 0"});
  expect_bad_text(R"({"output": {"frames": [1]})" + tail, {1, 23, "/output/frames", "2 integers"});
  expect_bad_text(R"({"output": {"frames": [0, 10000000]})" + tail,
                  {1, 27, "/output/frames/1", "frame numbers go up to 9999999, got 10000000"});
  expect_bad_text(R"({"output": {"frames": [0, 1.5]})" + tail,
                  {1, 27, "/output/frames/1", "expected an integer, got 1.5"});
  expect_bad_text(R"({"output": {"name": "../x"})" + tail,
                  {1, 21, "/output/name", "not a usable file name stem"});
  expect_bad_text(R"({"output": {"widht": 64})" + tail,
                  {1, 13, "/output/widht", "unknown field 'widht'", "did you mean 'width'?"});
  expect_bad_text(R"({"output": 5)" + tail,
                  {1, 12, "/output", "expected the output settings (a JSON object), got a number"});
}

TEST(SceneJson, CameraErrors) {
  const std::string tail = R"(, "objects": [{"type": "sphere"}]})";
  expect_bad_text(R"({"camera": {"fov": 0})" + tail, {1, 20, "/camera/fov", "must be > 0, got 0"});
  expect_bad_text(R"({"camera": {"fov": 179})" + tail, {1, 20, "/camera/fov", "below 179"});
  expect_bad_text(R"({"camera": {"position": [0, 5, 0], "up": [0, 2, 0]})" + tail,
                  {1, 42, "/camera/up", "parallel to the view direction"});
  expect_bad_text(R"({"camera": {"up": [0, 0, 0]})" + tail, {1, 19, "/camera/up", "the up vector is zero"});
  expect_bad_text(R"({"camera": {"position": [0, 0]})" + tail,
                  {1, 25, "/camera/position", "expected 3 numbers [x, y, z], got an array of 2"});
  expect_bad_text(R"({"camera": {"target": "origin"})" + tail,
                  {1, 23, "/camera/target", "expected an array of 3 numbers [x, y, z], got a string"});
}

TEST(SceneJson, ObjectErrors) {
  auto scene = [](const std::string& object) { return R"({"objects": [)" + object + "]}"; };
  // Column 14 is where the object starts.
  expect_bad_text(scene(R"({"power": 8})"), {1, 14, "/objects/0", "missing field 'type'", "mandelbulb"});
  expect_bad_text(scene(R"({"type": 3})"), {1, 23, "/objects/0/type", "expected a string, got a number"});
  expect_bad_text(scene(R"({"type": "cube"})"),
                  {1, 23, "/objects/0/type", "unknown object type 'cube'",
                   "the object types are: sphere, box, mandelbulb, mandelbulb_latitude"});
  expect_bad_text(scene(R"({"type": "Sphere"})"),
                  {1, 23, "/objects/0/type", "unknown object type", "did you mean 'sphere'?"});
  expect_bad_text(scene(R"({"type": "sphere", "power": 8})"),
                  {1, 33, "/objects/0/power", "unknown field 'power'",
                   "known fields: type, transform, material, radius"});
  expect_bad_text(scene(R"({"type": "mandelbulb", "iterations": 0})"),
                  {1, 51, "/objects/0/iterations", "between 1 and 1000, got 0"});
  expect_bad_text(scene(R"({"type": "mandelbulb", "power": 2.5, "form": "polynomial"})"),
                  {1, 59, "/objects/0/form", "needs an integer power"});
  expect_bad_text(
      scene(R"({"type": "mandelbulb", "form": "trg"})"),
      {1, 45, "/objects/0/form", "'trg' is not one of auto, trig, polynomial", "did you mean 'trig'?"});
  expect_bad_text(scene(R"({"type": "box", "half_size": [1, 0, 1]})"),
                  {1, 43, "/objects/0/half_size", "> 0"});
  expect_bad_text(scene(R"({"type": "mandelbox", "scale": 1})"), {1, 45, "/objects/0/scale", "|scale| > 1"});
  expect_bad_text(scene(R"({"type": "sphere", "transform": {"scale": 0}})"),
                  {1, 56, "/objects/0/transform/scale", "must be > 0, got 0"});
  expect_bad_text(
      scene(R"({"type": "sphere", "transform": {"rotaton": [0, 1, 0]}})"),
      {1, 47, "/objects/0/transform/rotaton", "unknown field 'rotaton'", "did you mean 'rotation'?"});
  expect_bad_text(scene(R"({"type": "sphere", "material": {"color": [1, -1, 0]}})"),
                  {1, 59, "/objects/0/material/color/1", "colour components must be >= 0, got -1"});
  expect_bad_text(scene(R"({"type": "sphere", "material": {"palette": []}})"),
                  {1, 57, "/objects/0/material/palette", "palette must not be empty"});
  expect_bad_text(scene(R"({"type": "sphere", "material": {"palette": [[1, 1]]}})"),
                  {1, 58, "/objects/0/material/palette/0", "expected a colour [r, g, b]"});
  expect_bad_text(scene(R"({"type": "sphere", "material": {"shininess": -4}})"),
                  {1, 59, "/objects/0/material/shininess", "must be > 0, got -4"});
  expect_bad_text(scene(R"({"type": "sphere", "material": {"colour": [1, 1, 1]}})"),
                  {1, 46, "/objects/0/material/colour", "unknown field 'colour'", "did you mean 'color'?"});
}

TEST(SceneJson, CsgErrors) {
  auto scene = [](const std::string& object) { return R"({"objects": [)" + object + "]}"; };
  expect_bad_text(scene(R"({"type": "union"})"), {1, 14, "/objects/0", "this union needs \"objects\""});
  expect_bad_text(scene(R"({"type": "union", "objects": []})"),
                  {1, 43, "/objects/0/objects", "this union needs at least 1 object, got 0"});
  expect_bad_text(scene(R"({"type": "intersection", "objects": [{"type": "box"}]})"),
                  {1, 50, "/objects/0/objects", "this intersection needs at least 2 objects, got 1"});
  expect_bad_text(
      scene(R"({"type": "difference", "objects": [{"type": "box"}, {"type": "spere"}]})"),
      {1, 75, "/objects/0/objects/1/type", "unknown object type 'spere'", "did you mean 'sphere'?"});
  expect_bad_text(scene(R"({"type": "union", "smoothness": 0.1, "objects": [{"type": "box"}]})"),
                  {1, 32, "/objects/0/smoothness", "unknown field 'smoothness'"});
  expect_bad_text(scene(R"({"type": "smooth_union", "smoothness": 0, "objects": [{"type": "box"}]})"),
                  {1, 53, "/objects/0/smoothness", "must be > 0, got 0"});
  expect_bad_text(scene(R"({"type": "union", "radius": 1, "objects": [{"type": "box"}]})"),
                  {1, 32, "/objects/0/radius", "unknown field 'radius'"});
}

TEST(SceneJson, LightErrors) {
  auto scene = [](const std::string& light) {
    return R"({"objects": [{"type": "sphere"}], "lights": [)" + light + "]}";
  };
  // Column 46 is where the light starts.
  expect_bad_text(scene(R"({"type": "spot"})"),
                  {1, 55, "/lights/0/type", "'spot' is not one of directional, point"});
  expect_bad_text(scene(R"({"direction": [0, 0, 0]})"), {1, 60, "/lights/0/direction", "must not be zero"});
  expect_bad_text(scene(R"({"intensity": -1})"), {1, 60, "/lights/0/intensity", "must be >= 0, got -1"});
  expect_bad_text(scene(R"({"softness": -0.5})"), {1, 59, "/lights/0/softness", "must be >= 0, got -0.5"});
  expect_bad_text(scene(R"({"shadows": 1})"),
                  {1, 58, "/lights/0/shadows", "expected true or false, got a number"});
  expect_bad_text(scene(R"({"type": "point", "direction": [0, 1, 0]})"),
                  {1, 77, "/lights/0/direction", "a point light has no direction"});
  expect_bad_text(scene(R"({"position": [0, 1, 0]})"),
                  {1, 59, "/lights/0/position", "a directional light has no position"});
  expect_bad_text(scene(R"({"colr": [1, 1, 1]})"),
                  {1, 47, "/lights/0/colr", "unknown field 'colr'", "did you mean 'color'?"});
  expect_bad_text(scene(R"("sun")"), {1, 46, "/lights/0", "expected a light (a JSON object), got a string"});
}

TEST(SceneJson, RenderBackgroundFogErrors) {
  const std::string head = R"({"objects": [{"type": "sphere"}], )";
  // Column 34 is where the key starts.
  expect_bad_text(head + R"("render": {"max_steps": 0}})",
                  {1, 59, "/render/max_steps", "between 1 and 100000"});
  expect_bad_text(head + R"("render": {"relaxation": 2}})", {1, 60, "/render/relaxation", "below 2"});
  expect_bad_text(head + R"("render": {"relaxation": 0.01}})",
                  {1, 60, "/render/relaxation", "between 0.05 and 2"});
  expect_bad_text(head + R"("render": {"refine_steps": 65}})",
                  {1, 62, "/render/refine_steps", "between 0 and 64"});
  expect_bad_text(head + R"("render": {"ao_samples": -1}})",
                  {1, 60, "/render/ao_samples", "between 0 and 64"});
  expect_bad_text(head + R"("render": {"detail": 0}})", {1, 56, "/render/detail", "must be > 0"});
  expect_bad_text(head + R"("render": {"epsilon_floor": -1e-9}})",
                  {1, 63, "/render/epsilon_floor", "must be > 0"});
  expect_bad_text(head + R"("render": {"precision": "half"}})",
                  {1, 59, "/render/precision", "'half' is not one of auto, float, mixed, double"});
  expect_bad_text(head + R"("render": {"max_step": 10}})",
                  {1, 46, "/render/max_step", "unknown field 'max_step'", "did you mean 'max_steps'?"});
  expect_bad_text(head + R"("fog": {"density": -0.1}})", {1, 54, "/fog/density", "must be >= 0, got -0.1"});
  expect_bad_text(head + R"("background": {"top": [0, 0]}})",
                  {1, 57, "/background/top", "expected a colour [r, g, b]"});
}

}  // namespace
}  // namespace bulbfarm
