// One frame of a timeline outside any job: what `bulbfarm render` and Python's bulbfarm.render() do (the
// same code, so the same pixels, hash and files). Nothing is written until write_still.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "renderer/image/image_io.h"
#include "renderer/render/film.h"
#include "renderer/render/renderer.h"
#include "renderer/scene/scene.h"
#include "renderer/timeline/timeline.h"

namespace bulbfarm::farm {

struct StillRequest {
  int frame = -1;                          // -1: the timeline's first frame
  int width = 0, height = 0, samples = 0;  // 0: the scene's
  std::string proxies;                     // empty: the scene's render.proxies
  int threads = 0;                         // 0: all cores
  std::string simd = "auto";
  const std::atomic<bool>* cancel = nullptr;  // RenderOptions::cancel
  std::string frame_option = "--frame";       // what a hint calls the frame: the caller's option
};

struct Still {
  int frame = 0;
  Scene scene;
  Film film;
  FrameMetadata meta;  // what its files carry: the edited scene's hash, the build that rendered it
  RenderStats stats;
};

// Throws Error(kBadInput) for a frame outside output.frames or a bad override (the values the CLI's options
// range-check), whatever render_frame throws otherwise. The overrides edit the frame's JSON, not the Scene,
// so that the scene hash is the one of the scene rendered (the same as a file asking for that size itself).
Still render_still(const Timeline& timeline, const StillRequest& request);

// The display transform a still's PNG goes through (empty names: the OCIO config's defaults), its tables
// cached in the user's cache directory ($XDG_CACHE_HOME/bulbfarm, else ~/.cache/bulbfarm). A bad display or
// view is refused here (Error(kBadInput)), before any render, even when no PNG will be written.
DisplayOptions still_display(const std::string& display, const std::string& view);

// Writes the still to `path` (.exr with the scene's output.exr settings, or .png through `display`, with
// the tables or the exact processor as the scene chooses). Returns the pixel hash of what the file stores
// (write_image).
std::string write_still(const Still& still, const DisplayOptions& display, const std::string& path);
// The RGBA8 bytes the still's PNG would store (rows top to bottom), through the same transform.
std::vector<uint8_t> still_display_codes(const Still& still, const DisplayOptions& display);

}  // namespace bulbfarm::farm
