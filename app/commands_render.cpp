// `bulbfarm render` (one frame to an EXR or PNG) and `bulbfarm check` (validate, summarise).
#include <cstdio>
#include <filesystem>
#include <string>

#include "app/commands.h"
#include "base/error.h"
#include "farm/still.h"
#include "renderer/image/image_io.h"
#include "renderer/scene/limits.h"
#include "renderer/shapes/fractal.h"
#include "renderer/timeline/timeline.h"

namespace bulbfarm::cli {
namespace {

struct RenderArgs {
  std::string file;
  int frame = -1;  // -1: the timeline's first frame
  std::string out;
  int threads = 0;
  int width = 0, height = 0, samples = 0;
  std::string simd = "auto";
  std::string proxies;  // empty: the scene's render.proxies
  std::string display, view;
};

void run_render(const RenderArgs& a) {
  const Timeline timeline = Timeline::load(a.file);
  const DisplayOptions display = farm::still_display(a.display, a.view);
  farm::StillRequest request;
  request.frame = a.frame;
  request.width = a.width;
  request.height = a.height;
  request.samples = a.samples;
  request.proxies = a.proxies;
  request.threads = a.threads;
  request.simd = a.simd;
  const std::string out = a.out.empty() ? std::filesystem::path(a.file).stem().string() + ".png" : a.out;
  set_image_threads(a.threads);
  const farm::Still still = farm::render_still(timeline, request);
  const std::string stored_hash = farm::write_still(still, display, out);
  const Scene& scene = still.scene;
  const RenderStats& stats = still.stats;
  std::printf("rendered frame %d (%dx%d, %d spp) in %.2f s [%s, %s, proxies %s] -> %s\n", still.frame,
              scene.output.width, scene.output.height, scene.output.samples, stats.seconds,
              stats.simd_target.c_str(), stats.precision.c_str(), stats.proxies.c_str(), out.c_str());
  // The render's own hash (all ten channels, as golden files and `compare` know it), and, for an EXR written
  // with other output options, the hash of what that file stores (what a job's record would hold).
  // write_image returns that very hash for a PNG (hashing the film again costs a tenth of a small render).
  const std::string render_hash = image_extension(out) == ".png" ? stored_hash : film_pixel_hash(still.film);
  std::printf("pixel sha1 %s\n", render_hash.c_str());
  if (stored_hash != render_hash) std::printf("file pixel sha1 %s (%s)\n", stored_hash.c_str(), out.c_str());
}

// The formula library as a table for people, or as JSON (the catalogue the scene reference is made from).
void run_formulas(bool json) {
  const Json catalog = formula_catalog();
  if (json) {
    std::printf("%s\n", pretty_json(catalog).c_str());
    return;
  }
  for (const Json& f : catalog) {
    std::printf("%s: %s (DE %s%s%s)\n", f["name"].get<std::string>().c_str(),
                f["doc"].get<std::string>().c_str(), f["derivative"].get<std::string>().c_str(),
                f["julia"].get<bool>() ? ", Julia mode" : "", f["interior"].get<bool>() ? ", interior" : "");
    if (f.contains("mandelbulber2"))
      std::printf("  Mandelbulber2: %s\n", f["mandelbulber2"].get<std::string>().c_str());
    std::printf("  iterations %d, bailout %g by default\n", f["iterations"].get<int>(),
                f["bailout"].get<double>());
    for (const Json& p : f["parameters"])
      std::printf("  %-14s %-8s default %s: %s\n", p["name"].get<std::string>().c_str(),
                  p["type"].get<std::string>().c_str(), p["default"].dump().c_str(),
                  p["doc"].get<std::string>().c_str());
  }
  std::printf(
      "Every fractal object also takes iterations, bailout, julia, c and bound_radius; a \"hybrid\" "
      "takes a \"sequence\" of {\"formula\", \"iterations\", \"start\", \"stop\", ...parameters} and "
      "repeat_from.\n");
}

}  // namespace

void add_render_commands(CLI::App& app) {
  auto args = std::make_shared<RenderArgs>();
  CLI::App* render = app.add_subcommand("render", "Render one frame of a scene or timeline to an EXR or PNG");
  render->add_option("file", args->file, "Scene or timeline JSON")->required();
  render->add_option("--frame", args->frame, "Frame number (default: the first frame)")
      ->check(cli::kNonNegative);
  render->add_option("--out", args->out,
                     "Output image: .exr (scene-linear, passes) or .png (display) (default: FILE's stem + "
                     ".png, in the current directory)");
  render->add_option("--threads", args->threads, "Render threads; 0, the default: all cores")
      ->check(cli::kNonNegative);
  render->add_option("--width", args->width, "Override output.width (default: the scene's)")
      ->check(CLI::Range(1, kMaxImageSide));
  render->add_option("--height", args->height, "Override output.height (default: the scene's)")
      ->check(CLI::Range(1, kMaxImageSide));
  render->add_option("--samples", args->samples, "Override output.samples (default: the scene's)")
      ->check(CLI::Range(1, kMaxSamples));
  render->add_option(
      "--simd", args->simd,
      "SIMD path: auto (the default: the best this CPU runs), scalar, or a target name (see --version)");
  render
      ->add_option("--proxies", args->proxies,
                   "Override render.proxies: auto, off, bounds or cells (default: the scene's)")
      ->check(CLI::IsMember({"auto", "off", "bounds", "cells"}));
  render->add_option("--display", args->display, "OCIO display for PNG output (default: sRGB)");
  render->add_option("--view", args->view, "OCIO view for PNG output (default: ACES SDR)");
  render->callback([args] { run_render(*args); });

  auto formulas_json = std::make_shared<bool>(false);
  CLI::App* formulas =
      app.add_subcommand("formulas", "List the fractal formulas with their parameters and defaults");
  auto formulas_schema = std::make_shared<bool>(false);
  formulas->add_flag("--json", *formulas_json, "Print the catalogue as JSON");
  formulas->add_flag("--schema", *formulas_schema,
                     "Print the JSON Schema of fractal objects (timelines/schema's generated $defs)");
  formulas->callback([formulas_json, formulas_schema] {
    if (*formulas_schema)
      std::printf("%s\n", pretty_json(fractal_schema()).c_str());
    else
      run_formulas(*formulas_json);
  });

  auto check_file = std::make_shared<std::string>();
  CLI::App* check = app.add_subcommand("check", "Validate a scene or timeline and print a summary");
  check->add_option("file", *check_file, "Scene or timeline JSON")->required();
  check->callback([check_file] {
    const Timeline timeline = Timeline::load(*check_file);
    std::printf("%s: ok\n%s", check_file->c_str(), timeline.describe().c_str());
  });
}

}  // namespace bulbfarm::cli
