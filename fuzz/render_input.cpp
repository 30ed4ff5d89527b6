#include "fuzz/render_input.h"

#include <cmath>
#include <exception>
#include <string>

#include "base/error.h"
#include "renderer/image/image_io.h"
#include "renderer/render/renderer.h"
#include "renderer/timeline/timeline.h"

namespace bulbfarm::fuzz {
namespace {

// The first pixel that is not a picture, or "".
std::string film_defect(const Film& film) {
  for (int c = 0; c < Film::kChannelCount; ++c)
    for (int y = 0; y < film.height && film.has(static_cast<Film::Channel>(c)); ++y)
      for (int x = 0; x < film.width; ++x) {
        const float v = film.at(static_cast<Film::Channel>(c), x, y);
        const bool ok = c == Film::kZ   ? (v >= 0)  // +inf is a miss; NaN fails >= 0
                        : c <= Film::kB ? (std::isfinite(v) && v >= 0)
                        : c == Film::kA || c == Film::kInteriorAttraction ? (v >= 0 && v <= 1)
                        : c >= Film::kSteps ? (std::isfinite(v) && v >= 0)  // counts, period
                                            : std::isfinite(v);
        if (!ok)
          return std::string(Film::kChannels[c]) + " is " + std::to_string(v) + " at pixel (" +
                 std::to_string(x) + ", " + std::to_string(y) + ")";
      }
  return "";
}

}  // namespace

RenderVerdict check_and_render(const RandomTimeline& input) {
  RenderVerdict verdict;
  Scene scene;
  try {
    scene = Timeline::from_text(input.text, "fuzz-render.json").evaluate(input.frame);
  } catch (const Error& e) {
    if (input.valid) verdict.failure = std::string("check refused a valid timeline: ") + e.what();
    return verdict;
  }
  if (!input.valid) {
    verdict.failure = "check accepted a timeline that breaks a limit (" + input.breaks + ")";
    return verdict;
  }
  std::string reference, reference_target;
  for (const std::string& target : available_simd_targets()) {
    const std::string where = "on " + target + " at frame " + std::to_string(input.frame);
    try {
      const Film film = render_frame(scene, input.frame, RenderOptions{1, target});
      if (const std::string defect = film_defect(film); !defect.empty()) {
        verdict.failure = defect + " " + where;
        return verdict;
      }
      const std::string hash = film_pixel_hash(film);
      if (reference.empty()) {
        reference = hash, reference_target = target;
      } else if (hash != reference) {
        verdict.failure = "pixels differ between " + reference_target + " and " + target;
        return verdict;
      }
    } catch (const std::exception& e) {
      verdict.failure = std::string("render threw for a scene check accepted, ") + where + ": " + e.what();
      return verdict;
    }
  }
  verdict.rendered = true;
  return verdict;
}

RenderVerdict run_render_input(const uint8_t* data, size_t size) {
  Choices choices(data, size);
  return check_and_render(random_timeline(choices));
}

}  // namespace bulbfarm::fuzz
