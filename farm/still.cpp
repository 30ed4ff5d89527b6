#include "farm/still.h"

#include <cstdlib>

#include "base/error.h"
#include "renderer/render/build_fingerprint.h"
#include "renderer/scene/limits.h"
#include "renderer/scene/scene_json.h"

namespace bulbfarm::farm {
namespace {

// The user's cache for derived data that a one-off render would otherwise rebuild every time (the display
// tables); empty (no cache) if neither variable is set.
std::string user_cache_dir() {
  if (const char* xdg = std::getenv("XDG_CACHE_HOME"); xdg && *xdg == '/')
    return std::string(xdg) + "/bulbfarm";
  if (const char* home = std::getenv("HOME"); home && *home == '/')
    return std::string(home) + "/.cache/bulbfarm";
  return {};
}

void check_override(const char* name, int value, int max) {
  if (value < 0 || value > max)
    throw bad_input(std::string(name) + " must be 1-" + std::to_string(max) +
                    " (0 or none: the scene's), got " + std::to_string(value));
}

}  // namespace

Still render_still(const Timeline& timeline, const StillRequest& request) {
  check_override("width", request.width, kMaxImageSide);
  check_override("height", request.height, kMaxImageSide);
  check_override("samples", request.samples, kMaxSamples);
  if (request.threads < 0)
    throw bad_input("threads must be 0 (all cores) or more, got " + std::to_string(request.threads));
  if (!request.proxies.empty() && request.proxies != "auto" && request.proxies != "off" &&
      request.proxies != "bounds" && request.proxies != "cells")
    throw bad_input("proxies must be auto, off, bounds or cells, got '" + request.proxies + "'");
  Still still;
  still.frame = request.frame >= 0 ? request.frame : timeline.first_frame();
  // As `run --frames` does: a frame past the timeline's keys would render its last pose without a word.
  if (still.frame < timeline.first_frame() || still.frame > timeline.last_frame())
    throw bad_input("frame " + std::to_string(still.frame) + " is outside the timeline's output.frames [" +
                        std::to_string(timeline.first_frame()) + ", " +
                        std::to_string(timeline.last_frame()) + "]",
                    "choose " + request.frame_option + " within " + std::to_string(timeline.first_frame()) +
                        "-" + std::to_string(timeline.last_frame()));
  Json scene_json;
  still.scene = timeline.evaluate_edited(
      still.frame,
      [&](Json& j) {
        for (const auto& [key, value] :
             {std::pair{"width", request.width}, std::pair{"height", request.height},
              std::pair{"samples", request.samples}})
          if (value > 0) j["output"][key] = value;
        if (!request.proxies.empty()) j["render"]["proxies"] = request.proxies;
      },
      &scene_json);
  RenderOptions options{request.threads, request.simd};
  options.cancel = request.cancel;
  still.film = render_frame(still.scene, still.frame, options, &still.stats);
  still.meta.frame = still.frame;
  still.meta.fps = still.scene.output.fps;
  still.meta.scene_hash = json_sha1(scene_json);
  still.meta.build_fingerprint = build_fingerprint(still.stats.simd_target, still.stats.precision);
  return still;
}

DisplayOptions still_display(const std::string& display, const std::string& view) {
  DisplayOptions options{display, view};
  options.lut_cache = user_cache_dir();
  // Refused before the render, and also where the output is an EXR, which has no display transform to use
  // it (issue 27: it was ignored without a word).
  if (!display.empty() || !view.empty()) check_display(options);
  return options;
}

namespace {
// The tables or the exact processor, as the scene's output asks.
DisplayOptions as_scene_chooses(const Still& still, DisplayOptions display) {
  display.exact = !uses_display_tables(still.scene.output);
  return display;
}
}  // namespace

std::string write_still(const Still& still, const DisplayOptions& display, const std::string& path) {
  return write_image(still.film, still.meta, as_scene_chooses(still, display), path, still.scene.output.exr);
}

std::vector<uint8_t> still_display_codes(const Still& still, const DisplayOptions& display) {
  return display_codes(still.film, as_scene_chooses(still, display));
}

}  // namespace bulbfarm::farm
