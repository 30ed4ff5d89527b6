#include "renderer/image/look.h"

#include <cmath>

namespace bulbfarm {
namespace {

double srgb_decode(double v) { return v <= 0.04045 ? v / 12.92 : std::pow((v + 0.055) / 1.055, 2.4); }

}  // namespace

LumaPlane display_luminance(const Film& film, const DisplayOptions& display) {
  const std::vector<float> rgb = display_rgb(film, display);
  LumaPlane out;
  out.width = film.width;
  out.height = film.height;
  out.y.resize(static_cast<size_t>(film.width) * film.height);
  for (size_t i = 0; i < out.y.size(); ++i)
    out.y[i] = static_cast<float>(0.2126 * srgb_decode(rgb[i * 3]) + 0.7152 * srgb_decode(rgb[i * 3 + 1]) +
                                  0.0722 * srgb_decode(rgb[i * 3 + 2]));
  return out;
}

double gradient_coherence(const LumaPlane& luma, const PixelRect& r) {
  double jxx = 0, jxy = 0, jyy = 0;
  // Central differences need both neighbours: the rectangle's border pixels use the ones inside the image.
  for (int y = std::max(r.y0, 1); y < std::min(r.y1, luma.height - 1); ++y)
    for (int x = std::max(r.x0, 1); x < std::min(r.x1, luma.width - 1); ++x) {
      const double gx = 0.5 * (luma.at(x + 1, y) - luma.at(x - 1, y));
      const double gy = 0.5 * (luma.at(x, y + 1) - luma.at(x, y - 1));
      jxx += gx * gx;
      jxy += gx * gy;
      jyy += gy * gy;
    }
  const double trace = jxx + jyy;
  if (!(trace > 0)) return 0;
  return std::sqrt((jxx - jyy) * (jxx - jyy) + 4 * jxy * jxy) / trace;
}

FrameLook measure_look(const Film& film, const DisplayOptions& display) {
  const LumaPlane luma = display_luminance(film, display);
  FrameLook look;
  const size_t n = luma.y.size();
  size_t dark = 0;
  double alpha = 0;
  for (size_t i = 0; i < n; ++i) {
    dark += luma.y[i] < kDarkLuminance;
    alpha += film.planes[Film::kA][i];
  }
  look.coverage = n ? alpha / static_cast<double>(n) : 0;
  look.dark_fraction = n ? static_cast<double>(dark) / static_cast<double>(n) : 0;
  look.coherence = gradient_coherence(luma, {0, 0, luma.width, luma.height});
  return look;
}

}  // namespace bulbfarm
