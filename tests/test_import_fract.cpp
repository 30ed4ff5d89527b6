// import-fract: each fixture of tests/data/fract translated to exact JSON that bulbfarm's own parser accepts
// (a plain Mandelbulb, a Mandelbox with parameters and decimal commas, a hybrid, a Julia quaternion, a
// kaleidoscopic IFS preset, keyframes), the refusals named at FILE:LINE:COL with the key, and the command
// line: --out and --force, `check` on what it writes, and Mandelbulber2's own examples when the Debian
// package is installed.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "base/error.h"
#include "renderer/timeline/import_fract.h"
#include "renderer/timeline/timeline.h"
#include "tests/support/test_support.h"

namespace bulbfarm {
namespace {

namespace fs = std::filesystem;
using test::bulbfarm;
using test::CommandResult;
using test::quote;

const std::string kFract = std::string(BULBFARM_TEST_DATA) + "/fract";
const std::string kExamples = "/usr/share/mandelbulber2/examples";

// Objects compared without regard to their members' order.
void expect_json(const Json& got, const std::string& expected) {
  EXPECT_EQ(nlohmann::json::parse(got.dump()), nlohmann::json::parse(expected)) << pretty_json(got);
}

FractImport import_fixture(const std::string& name) { return import_fract_file(kFract + "/" + name); }

// What `bulbfarm check` reads: the result must pass it.
Timeline accepted(const FractImport& imported) {
  return Timeline::from_text(pretty_json(imported.timeline), "imported.json");
}

std::string fract_text(const std::string& main, const std::string& fractal_1 = "",
                       const std::string& version = "2.20") {
  return "# Mandelbulber settings file\n# version " + version +
         "\n# only modified parameters\n[main_parameters]\n" + main + "[fractal_1]\n" + fractal_1;
}

// The error import_fract_text throws for `text`, formatted as the CLI prints it.
std::string refusal(const std::string& text, const std::string& name = "test.fract") {
  try {
    (void)import_fract_text(text, name);
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ExitCode::kBadInput) << e.format();
    return e.format();
  }
  ADD_FAILURE() << "imported without an error:\n" << text;
  return "";
}

const char* kDefaultLight =
    R"({"type": "directional", "space": "camera", "direction": [0.5, -0.707106781187, 0.5],
                                "color": [1, 1, 1], "intensity": 1, "shadows": true})";

TEST(ImportFract, PlainMandelbulbWithCameraSizeIterationsDetailAndLight) {
  const FractImport r = import_fixture("mandelbulb.fract");
  // fov 0.8 is 2 atan(0.4) = 43.60 degrees vertically; the light at alpha 30, beta 60 relative to the camera
  // travels away from (sin 30 cos 60, -cos 30 cos 60, sin 60) in Mandelbulber2's camera axes (x right,
  // y forward, z up), which are bulbfarm's x, z, y; colour 8000 (hex, of ffff) is sRGB 0.5, linear 0.214.
  expect_json(r.timeline, R"({
    "output": {"width": 320, "height": 240},
    "camera": {"position": [1.5, -2.5, 1], "target": [0, 0, 0], "up": [0, 0, 1], "fov": 43.6028189727},
    "objects": [{"type": "mandelbulb_latitude", "power": 8, "iterations": 20}],
    "lights": [{"type": "directional", "space": "camera",
                "direction": [-0.25, -0.866025403784, 0.433012701892],
                "color": [1, 0.214048202298, 0], "intensity": 1.5, "shadows": false}],
    "render": {"detail": 0.5, "relaxation": 0.8, "max_distance": 20}
  })");
  EXPECT_NEAR(r.timeline["camera"]["fov"].get<double>(), 2 * std::atan(0.4) * 180 / 3.14159265358979, 1e-9);
  ASSERT_EQ(r.warnings.size(), 1u);
  EXPECT_EQ(r.warnings[0], kFract +
                               "/mandelbulb.fract:5: warning: key background_color_1 (background setting) "
                               "is not translated");
  EXPECT_EQ(r.summary, "mandelbulb_latitude, 320x240, 1 warning");
  const Timeline t = accepted(r);
  EXPECT_EQ(t.first_frame(), 0);
  EXPECT_EQ(t.last_frame(), 0);
}

TEST(ImportFract, MandelboxParametersDecimalCommasBailoutAndWorldLight) {
  const FractImport r = import_fixture("mandelbox.fract");
  // The folding limit 0,8 comes with Mandelbulber2's folding value 2, which bulbfarm's default (0: twice the
  // limit) is not; the main rotation is off (its switch is not set), so it is not translated.
  expect_json(r.timeline, std::string(R"({
    "output": {"width": 800, "height": 600},
    "camera": {"position": [0, -9.5, 0], "target": [0, 0, 0], "up": [0, 0, 1], "fov": 53.1301023542},
    "objects": [{"type": "mandelbox", "scale": -1.5, "fold_limit": 0.8, "folding_value": 2,
                 "offset": [0.1, 0, 0], "iterations": 30, "bailout": 50}],
    "lights": [{"type": "directional", "space": "world", "direction": [0.5, 0.5, -0.707106781187],
                "color": [1, 1, 1], "intensity": 1, "shadows": true}],
    "render": {"detail": 1, "max_distance": 50}
  })"));
  const std::string file = kFract + "/mandelbox.fract";
  EXPECT_EQ(r.warnings,
            (std::vector<std::string>{
                file + ":9: warning: key keyframe_last_to_render (animation setting) is not translated",
                file + ":14: warning: [fractal_1] key mandelbox_color (colour setting) is not translated",
                file + ":17: warning: [fractal_1] mandelbox_rotation_main has no effect in Mandelbulber2 "
                       "while its switch is off: not translated"}));
  (void)accepted(r);
}

TEST(ImportFract, HybridKeepsTheSlotsInUseAndMapsRepeatFrom) {
  const FractImport r = import_fixture("hybrid.fract");
  // Slots 1, 3 and 5 are in use (2 is empty, 4 is switched off: its unknown key does not matter); repeat_from
  // 3 counts Mandelbulber2's nine slots from 1, and is our second slot, index 1.
  expect_json(r.timeline["objects"], R"([{
    "type": "hybrid",
    "sequence": [{"formula": "mandelbox", "iterations": 2, "scale": 2.5},
                 {"formula": "mandelbulb_latitude", "start": 1, "stop": 40, "power": 6},
                 {"formula": "menger_sponge", "scale": 2.8}],
    "repeat_from": 1,
    "iterations": 60
  }])");
  EXPECT_FALSE(r.timeline["objects"][0].contains("bailout")) << "the default: the largest of the formulas'";
  EXPECT_TRUE(r.warnings.empty());
  EXPECT_EQ(r.summary, "hybrid mandelbox + mandelbulb_latitude + menger_sponge, 800x600, 0 warnings");
  const Scene scene = accepted(r).evaluate(0);
  ASSERT_EQ(scene.objects.size(), 1u);
}

TEST(ImportFract, RepeatFromPastTheLastSlotInUseIsRefused) {
  const std::string e =
      refusal(fract_text("hybrid_fractal_enable true;\nformula_1 8;\nformula_2 2;\nrepeat_from 5;\n"));
  EXPECT_NE(e.find("test.fract:8:1: error: repeat_from 5 is after the last formula slot in use (slot 2)"),
            std::string::npos)
      << e;
}

TEST(ImportFract, JuliaQuaternion) {
  const FractImport r = import_fixture("julia_quaternion.fract");
  expect_json(r.timeline, std::string(R"({
    "output": {"width": 800, "height": 600},
    "camera": {"position": [0.07, 0.61, -0.3], "target": [0.29, 0.94, -0.27],
               "up": [-0.1277753, 0.2555506, 0.958314], "fov": 53.1301023542},
    "objects": [{"type": "quaternion", "iterations": 12, "julia": true, "c": [0.5, -0.8, -0.78]}],
    "lights": [)") + kDefaultLight +
                              R"(],
    "render": {"detail": 1, "max_distance": 50}
  })");
  EXPECT_TRUE(r.warnings.empty());
  EXPECT_TRUE(accepted(r).evaluate(0).objects.size() == 1);
}

TEST(ImportFract, JuliaModeOnAFormulaThatAddsNoConstantIsAWarning) {
  const FractImport r =
      import_fract_text(fract_text("formula_1 7;\njulia_mode true;\njulia_c 1 0 0;\n"), "t.fract");
  EXPECT_FALSE(r.timeline["objects"][0].contains("julia"));
  ASSERT_EQ(r.warnings.size(), 1u);
  EXPECT_EQ(r.warnings[0],
            "t.fract:6: warning: julia_mode has no effect: no formula in use adds the constant c");
}

TEST(ImportFract, KaleidoscopicIfsPresetsFromThePlaneKeys) {
  const FractImport r = import_fixture("kifs_menger.fract");
  expect_json(r.timeline["objects"], R"([{"type": "kaleidoscopic_ifs", "planes": "menger", "scale": 3,
                                          "offset": [1, 1, 1], "rotation": [0, 0, 30], "iterations": 15}])");
  (void)accepted(r);

  const std::string octahedron =
      "IFS_abs_x true;\nIFS_abs_y true;\nIFS_abs_z true;\nIFS_direction_5 1 -1 0;\nIFS_direction_6 1 0 -1;\n"
      "IFS_direction_7 0 1 -1;\nIFS_enabled_5 true;\nIFS_enabled_6 true;\nIFS_enabled_7 true;\n";
  const FractImport octa =
      import_fract_text(fract_text("formula_1 10;\n", octahedron + "IFS_rotation 0 0 30;\n"), "o.fract");
  EXPECT_EQ(octa.timeline["objects"][0]["planes"], "octahedral");
  EXPECT_FALSE(octa.timeline["objects"][0].contains("rotation")) << "IFS_rotation_enabled is off";
  // Files up to 2.06 had the rotation switched on when loaded.
  const FractImport old = import_fract_text(
      fract_text("formula_1 10;\n", octahedron + "IFS_rotation 0 0 30;\n", "2.05"), "o.fract");
  expect_json(old.timeline["objects"][0]["rotation"], "[0, 0, 30]");

  const double phi = (1 + std::sqrt(5.0)) / 2;
  std::ostringstream ico;
  ico.precision(17);
  ico << "IFS_abs_x true;\nIFS_abs_y true;\nIFS_abs_z true;\nIFS_direction_3 " << -phi * phi << " 1 " << phi
      << ";\nIFS_direction_4 " << phi << " " << -phi * phi
      << " 1;\nIFS_enabled_3 true;\nIFS_enabled_4 true;\n";
  EXPECT_EQ(
      import_fract_text(fract_text("formula_1 10;\n", ico.str()), "i.fract").timeline["objects"][0]["planes"],
      "icosahedral");

  // Planes of no preset, a plane's own rotation, and no plane at all are refused by their key.
  std::string e = refusal(fract_text("formula_1 10;\n", octahedron + "IFS_direction_6 1 1 -1;\n"));
  EXPECT_NE(e.find("test.fract:13:1: error: the enabled IFS planes are not one of Mandelbulber2's presets"),
            std::string::npos)
      << e;
  e = refusal(fract_text("formula_1 10;\n", octahedron + "IFS_rotations_6 0 5 0;\n"));
  EXPECT_NE(e.find("test.fract:16:1: error: IFS_rotations_6 0 5 0 departs from the presets"),
            std::string::npos)
      << e;
  e = refusal(fract_text("formula_1 10;\n", octahedron.substr(octahedron.find("IFS_direction_5"))));
  EXPECT_NE(e.find("test.fract:6:1: error: [fractal_1]: IFS_abs_x is off"), std::string::npos) << e;
  e = refusal(fract_text("formula_1 10;\n", "IFS_scale 3;\n"));
  EXPECT_NE(e.find("test.fract:6:1: error: [fractal_1]: no IFS plane is enabled"), std::string::npos) << e;
  e = refusal(fract_text("formula_1 10;\n"));
  EXPECT_NE(e.find("test.fract:6:1: error: [fractal_1]: no IFS plane is enabled"), std::string::npos) << e;
}

TEST(ImportFract, KeyframesBecomeTracksOfCameraFovAndFormulaParameters) {
  const FractImport r = import_fixture("keyframes.fract");
  // Keyframe k is frame 50 k (frames_per_keyframe); Akima and Catmull-Rom become smooth; camera_top never
  // changes, so it needs no track; the background colour is not translated.
  expect_json(r.timeline["output"], R"({"width": 800, "height": 600, "fps": 25, "frames": [0, 100]})");
  EXPECT_EQ(r.timeline["version"], 1);
  expect_json(r.timeline["tracks"], R"([
    {"path": "/camera/position", "interp": "smooth",
     "keys": [{"frame": 0, "value": [3, -6, 2]}, {"frame": 50, "value": [2, -5, 1.5]},
              {"frame": 100, "value": [1.5, -4, 1]}]},
    {"path": "/camera/target", "interp": "linear",
     "keys": [{"frame": 0, "value": [0, 0, 0]}, {"frame": 50, "value": [0, 0, 0]},
              {"frame": 100, "value": [0.1, 0, 0]}]},
    {"path": "/camera/fov", "interp": "linear",
     "keys": [{"frame": 0, "value": 53.1301023542}, {"frame": 50, "value": 43.6028189727},
              {"frame": 100, "value": 43.6028189727}]},
    {"path": "/objects/0/power", "interp": "smooth",
     "keys": [{"frame": 0, "value": 8}, {"frame": 50, "value": 6}, {"frame": 100, "value": 4}]}
  ])");
  expect_json(r.timeline["camera"]["up"], "[-0.1277753, 0.2555506, 0.958314]");
  const std::string file = kFract + "/keyframes.fract";
  EXPECT_EQ(
      r.warnings,
      (std::vector<std::string>{
          file + ":13: warning: [keyframes] column main_background_color_1 is not translated",
          file +
              ":13: warning: [keyframes]: Akima and Catmull-Rom curves become bulbfarm's smooth curves: the "
              "keys are the same, the frames between them close"}));
  const Timeline t = accepted(r);
  EXPECT_EQ(t.last_frame(), 100);
  EXPECT_EQ(t.fps(), 25);
  EXPECT_EQ(t.track_value("/objects/0/power", 50), std::vector<double>{6});
  EXPECT_NEAR(t.track_value("/camera/fov", 75)[0], 43.6028189727, 1e-9);
}

TEST(ImportFract, KeyframedParameterOfAHybridSlot) {
  const std::string text = fract_text("hybrid_fractal_enable true;\nformula_1 8;\nformula_2 2;\n") +
                           "[keyframes]\nframe;fractal1_power;fractal0_mandelbox_scale\n0;8;2\n1;4;2\n"
                           "interpolation;morphLinear;morphLinear\n";
  const FractImport r = import_fract_text(text, "h.fract");
  expect_json(r.timeline["tracks"], R"([{"path": "/objects/0/sequence/1/power", "interp": "linear",
                                          "keys": [{"frame": 0, "value": 8}, {"frame": 100, "value": 4}]}])");
  EXPECT_EQ(r.timeline["objects"][0]["sequence"][0]["scale"], 2) << "a constant column sets the value";
  (void)accepted(r);
}

TEST(ImportFract, FramesOfAFlightAreKeysOneFrameApart) {
  const std::string text =
      fract_text("formula_1 7;\n") +
      "[frames]\nframe;main_camera_x;main_camera_y;main_camera_z;main_aux_light_intensity_1\n"
      "0;3;-6;2;1\n1;3;-5.5;2;1\n2;3;-5;2;1\n";
  const FractImport r = import_fract_text(text, "f.fract");
  expect_json(r.timeline["tracks"], R"([{"path": "/camera/position", "interp": "linear",
                                          "keys": [{"frame": 0, "value": [3, -6, 2]},
                                                   {"frame": 1, "value": [3, -5.5, 2]},
                                                   {"frame": 2, "value": [3, -5, 2]}]}])");
  expect_json(r.timeline["output"]["frames"], "[0, 2]");
  EXPECT_EQ(r.warnings,
            std::vector<std::string>{"f.fract:8: warning: [frames] column main_aux_light_intensity_1 is not "
                                     "translated"});
  (void)accepted(r);
}

struct BadFile {
  const char* file;
  const char* where;  // what follows the file name: ":LINE:COL: error: ..." or ": error: ..."
};

TEST(ImportFract, BadFilesAreRefusedAtTheirLineNamingTheKey) {
  const std::string not_fract =
      ": error: not a Mandelbulber2 settings file (the first line must contain 'Mandelbulber settings file')";
  const BadFile cases[] = {
      {"not_fract.png", not_fract.c_str()},
      {"not_fract.json", not_fract.c_str()},
      {"empty.fract", not_fract.c_str()},
      {"missing_formula.fract",
       ":6:1: error: formula_1 is Mandelbulber2 formula 16, which bulbfarm does not have"},
      {"interior_mode.fract", ":6:1: error: interior_mode true renders the inside of the fractal"},
      {"unknown_fractal_key.fract",
       ":8:1: error: [fractal_1] mandelbox_scale is not a Mandelbulber2 parameter that bulbfarm's "
       "mandelbulb_latitude translates"},
      {"fisheye.fract", ":6:1: error: perspective_type fish_eye is not translated"},
      {"newer_version.fract", ":2:3: error: the file was written by Mandelbulber2 2.21"},
  };
  for (const BadFile& c : cases) {
    SCOPED_TRACE(c.file);
    const std::string path = kFract + "/bad/" + c.file;
    try {
      (void)import_fract_file(path);
      ADD_FAILURE() << "imported";
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), ExitCode::kBadInput);
      EXPECT_EQ(e.format().rfind(path + c.where, 0), 0u) << e.format();
    }
  }
  try {
    (void)import_fract_file("/nonexistent/x.fract");
    ADD_FAILURE() << "imported";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ExitCode::kBadInput);
    EXPECT_EQ(e.format().rfind("/nonexistent/x.fract: error: cannot read the file", 0), 0u) << e.format();
  }
  try {
    (void)import_fract_file(kFract + "/bad/missing_formula.fract");
  } catch (const Error& e) {
    EXPECT_NE(e.hint().find("'bulbfarm formulas'"), std::string::npos) << e.hint();
    EXPECT_NE(e.hint().find("8 mandelbox"), std::string::npos) << e.hint();
  }
}

TEST(ImportFract, ShapeSettingsAreRefusedAndLookSettingsWarned) {
  for (const char* line :
       {"fractal_constant_factor 1 1 0.9;", "initial_waxis 0.5;", "fractal_rotation 0 90 0;",
        "box_folding true;", "boolean_operators true;", "limits_enabled true;",
        "iteration_threshold_mode true;", "delta_DE_method 1;", "delta_DE_function 2;",
        "constant_DE_threshold true;", "sweet_spot_vertical_angle 5;", "dont_add_c_constant_1 true;",
        "primitive_plane_1_enabled true;"}) {
    SCOPED_TRACE(line);
    const std::string e = refusal(fract_text(std::string(line) + "\n"));
    EXPECT_NE(e.find("test.fract:5:1: error: "), std::string::npos) << e;
  }
  // At their defaults they change nothing ("all parameters" files list them all).
  const FractImport r = import_fract_text(
      fract_text(
          "fractal_constant_factor 1 1 1;\ninterior_mode false;\nrepeat 0 0 0;\nformula_weight_1 1;\n"),
      "t.fract");
  EXPECT_TRUE(r.warnings.empty());
  // In hybrids, the per-slot bailout test and weight count too.
  EXPECT_NE(refusal(fract_text("hybrid_fractal_enable true;\nformula_weight_1 0.5;\n"))
                .find("formula_weight_1 0.5"),
            std::string::npos);
  EXPECT_NE(refusal(fract_text("hybrid_fractal_enable true;\ncheck_for_bailout_1 false;\n"))
                .find("check_for_bailout_1"),
            std::string::npos);
  // Compatibility rules: before 2.20 delta_DE_function counts only with a forced method; up to 2.04 the
  // constant factor was one number.
  EXPECT_NO_THROW(import_fract_text(fract_text("delta_DE_function 2;\n", "", "2.09"), "t.fract"));
  EXPECT_NO_THROW(import_fract_text(fract_text("fractal_constant_factor 1;\n", "", "2.04"), "t.fract"));
  EXPECT_NE(refusal(fract_text("fractal_constant_factor 0,9;\n", "", "2.04")).find("fractal_constant_factor"),
            std::string::npos);

  const FractImport look = import_fract_text(
      fract_text("glow_intensity 2;\nmat1_specular 3;\nlegacy_coordinate_system true;\nsome_new_key 1;\n"),
      "t.fract");
  EXPECT_EQ(look.warnings, (std::vector<std::string>{
                               "t.fract:5: warning: key glow_intensity (glow setting) is not translated",
                               "t.fract:6: warning: key mat1_specular (material setting) is not translated",
                               "t.fract:7: warning: legacy_coordinate_system true: Mandelbulber2 shows this "
                               "view mirrored top to bottom; bulbfarm renders it unmirrored (flip its frames "
                               "vertically to compare)",
                               "t.fract:8: warning: key some_new_key is not translated"}));
}

TEST(ImportFract, AValueBulbfarmRefusesIsReportedAtItsFractLine) {
  const std::string e = refusal(fract_text("N 5000;\n"));
  EXPECT_NE(e.find("test.fract:5:3: error: bulbfarm refuses the translated value (at /objects/0/iterations"),
            std::string::npos)
      << e;
  const std::string up = refusal(fract_text("camera 0 0 5;\ncamera_top 0 0 1;\n"));
  EXPECT_NE(
      up.find("test.fract:6:12: error: bulbfarm refuses the translated value (at /camera/up of the scene): "
              "the up vector is parallel to the view direction"),
      std::string::npos)
      << up;
  const std::string bad_number = refusal(fract_text("fov abc;\n"));
  EXPECT_NE(bad_number.find("test.fract:5:5: error: fov: expected a number, got 'abc'"), std::string::npos)
      << bad_number;
  const std::string bad_row =
      refusal(fract_text("formula_1 2;\n") + "[keyframes]\nframe;main_fov\n0;1\n3;1\n");
  EXPECT_NE(bad_row.find("test.fract:10:1: error: row 3 of [keyframes] should be row 1"), std::string::npos)
      << bad_row;
}

TEST(ImportFract, KeysOnlyAnotherFormulaReadsDoNotMatter) {
  // Files saved after 2.06 often carry IFS_rotation_enabled in every slot, those converted from version 1
  // mandelbox_generalized_fold_type: only the kaleidoscopic IFS reads IFS_*, only the generalized fold box
  // the fold type.
  const FractImport bulb = import_fract_text(
      fract_text(
          "", "IFS_rotation_enabled true;\nIFS_offset 1 1 1;\nmandelbox_generalized_fold_type 1;\npower 7;\n",
          "2.09"),
      "t.fract");
  expect_json(bulb.timeline["objects"],
              R"([{"type": "mandelbulb_latitude", "power": 7, "iterations": 250}])");
  EXPECT_TRUE(bulb.warnings.empty());
  // Keys other formulas read too are refused: the file does not say which formula they were meant for.
  EXPECT_NE(refusal(fract_text("", "mandelbox_scale 2;\n")).find("[fractal_1] mandelbox_scale"),
            std::string::npos);
  // A rotation switch of the slot's own formula turns its value on.
  const FractImport box = import_fract_text(
      fract_text("formula_1 8;\n",
                 "mandelbox_main_rotation_enabled true;\nmandelbox_rotation_main 10 0 0;\n"),
      "t.fract");
  expect_json(box.timeline["objects"][0]["rotation"], "[10, 0, 0]");
  (void)accepted(box);
  // The per-axis fold rotations, which bulbfarm does not carry, do nothing while their switch is off.
  const FractImport off =
      import_fract_text(fract_text("formula_1 8;\n", "mandelbox_rotation_neg_1 5 0 0;\n"), "t.fract");
  EXPECT_EQ(off.warnings,
            std::vector<std::string>{"t.fract:7: warning: [fractal_1] mandelbox_rotation_neg_1 has no "
                                     "effect in Mandelbulber2 while its switch is off: not translated"});
  EXPECT_NE(
      refusal(fract_text("formula_1 8;\n",
                         "mandelbox_rotation_neg_1 5 0 0;\nmandelbox_rotations_enabled true;\n"))
          .find(
              "test.fract:7:1: error: [fractal_1] mandelbox_rotation_neg_1 is not a Mandelbulber2 parameter"),
      std::string::npos);
}

// -----------------------------------------------------------------------------------------------------------
// The command line.

TEST(ImportFractCli, WritesATimelineThatPassesCheckAndNeverOverwritesWithoutForce) {
  test::TempDir dir;
  const std::string out = dir.file("bulb.json");
  const std::string in = kFract + "/mandelbulb.fract";
  CommandResult r = bulbfarm("import-fract " + quote(in) + " --out " + quote(out));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, "wrote " + out + " from " + in + ": mandelbulb_latitude, 320x240, 1 warning\n");
  EXPECT_EQ(r.err, "bulbfarm: import-fract: 1 warning:\n  " + in +
                       ":5: warning: key background_color_1 (background setting) is not translated\n");
  EXPECT_EQ(nlohmann::json::parse(test::read_file(out)),
            nlohmann::json::parse(import_fract_file(in).timeline.dump()));
  const CommandResult check = bulbfarm("check " + quote(out));
  EXPECT_EQ(check.exit_code, 0) << check.err;

  test::write_file(out, "mine\n");
  r = bulbfarm("import-fract " + quote(in) + " --out " + quote(out));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find(out + " exists"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("--force"), std::string::npos) << r.err;
  EXPECT_EQ(test::read_file(out), "mine\n") << "left as it was";

  r = bulbfarm("import-fract " + quote(kFract + "/keyframes.fract") + " --out " + quote(out) + " --force");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(bulbfarm("check " + quote(out)).exit_code, 0);
  std::vector<std::string> left;
  for (const auto& e : fs::directory_iterator(dir.path())) left.push_back(e.path().filename().string());
  EXPECT_EQ(left, std::vector<std::string>{"bulb.json"}) << "no temporary file left";
}

TEST(ImportFractCli, BadInputExitsTwoNamingFileLineAndKeyAndWritesNothing) {
  test::TempDir dir;
  const std::string out = dir.file("x.json");
  for (const char* file : {"missing_formula.fract", "interior_mode.fract", "not_fract.png"}) {
    SCOPED_TRACE(file);
    const std::string in = kFract + "/bad/" + file;
    const CommandResult r = bulbfarm("import-fract " + quote(in) + " --out " + quote(out));
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_EQ(r.err.rfind("bulbfarm: " + in + ":", 0), 0u) << r.err;
    EXPECT_NE(r.err.find("  hint: "), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(out));
  }
  EXPECT_EQ(bulbfarm("import-fract " + quote(kFract + "/mandelbulb.fract")).exit_code, 2)
      << "--out is required";
}

// Mandelbulber2's examples (Debian package mandelbulber2): those that use only what bulbfarm translates
// import and pass check; the others are refused with the reason.
TEST(ImportFractCli, MandelbulberExamples) {
  ASSERT_TRUE(fs::exists(kExamples)) << kExamples << " is missing: scripts/setup.sh installs mandelbulber2";
  struct Example {
    const char* file;
    const char* expect;  // part of stdout (imported) or of stderr (refused)
    int exit_code;
  };
  const Example examples[] = {
      {"mandelbulb001.fract", "mandelbulb_latitude, 1920x1080", 0},
      {"mandelbox001.fract", "mandelbox, 1920x1080", 0},
      {"pseudo kleinian 002.fract", "pseudo_kleinian, 1920x1080", 0},
      {"keyframe_anim_mandelbox_boxes.fract", "mandelbox, 1280x720, frames 0-2800, 3 tracks", 0},
      {"aexion001.fract", ":21:1: error: formula_1 is Mandelbulber2 formula 19, which bulbfarm does not have",
       2},
      {"hybrid002.fract",
       ":25:17: error: bulbfarm refuses the translated value (at /objects/0/sequence/0/scale", 2},
  };
  test::TempDir dir;
  for (const Example& x : examples) {
    SCOPED_TRACE(x.file);
    const std::string in = kExamples + "/" + x.file, out = dir.file("example.json");
    const CommandResult r = bulbfarm("import-fract " + quote(in) + " --out " + quote(out) + " --force");
    EXPECT_EQ(r.exit_code, x.exit_code) << r.err;
    EXPECT_NE((x.exit_code == 0 ? r.out : r.err).find(x.expect), std::string::npos) << r.out << r.err;
    if (x.exit_code == 0) {
      const CommandResult check = bulbfarm("check " + quote(out));
      EXPECT_EQ(check.exit_code, 0) << check.err;
    }
  }
  const FractImport box = import_fract_file(kExamples + "/mandelbox001.fract");
  expect_json(box.timeline["objects"], R"([{"type": "mandelbox", "scale": -1.73, "iterations": 250}])");
  expect_json(box.timeline["camera"]["position"],
              "[1.344614394034239, -1.649955541384339, 1.337101246967557]");
}

}  // namespace
}  // namespace bulbfarm
