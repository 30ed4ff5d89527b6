#include "renderer/image/look.h"

#include <algorithm>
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

FilmDifference film_difference(const Film& a, const Film& b, bool display) {
  std::vector<float> rgb_a, rgb_b;
  if (display) {
    rgb_a = display_rgb(a);
    rgb_b = display_rgb(b);
  }
  auto rgb = [&](const Film& f, const std::vector<float>& shown, int x, int y, int c) {
    return static_cast<double>(display ? shown[3 * (static_cast<size_t>(y) * f.width + x) + c]
                                       : f.at(static_cast<Film::Channel>(Film::kR + c), x, y));
  };
  FilmDifference d;
  size_t over = 0, mismatch = 0;
  std::vector<double> angles;
  for (int y = 0; y < a.height; ++y) {
    for (int x = 0; x < a.width; ++x) {
      double worst = 0;
      for (int c = 0; c < 3; ++c) {
        const double e = std::fabs(rgb(a, rgb_a, x, y, c) - rgb(b, rgb_b, x, y, c));
        d.mean_rgb += e / 3;
        worst = std::max(worst, e);
      }
      over += worst > 0.02;
      const bool ha = a.at(Film::kA, x, y) > 0.5f, hb = b.at(Film::kA, x, y) > 0.5f;
      mismatch += ha != hb;
      const double za = static_cast<double>(a.at(Film::kZ, x, y)),
                   zb = static_cast<double>(b.at(Film::kZ, x, y));
      if (ha && hb && std::fabs(za - zb) <= 1e-3 * zb) {  // one sheet: a grazing pixel may meet another
        double dot = 0;
        for (Film::Channel c : {Film::kNX, Film::kNY, Film::kNZ})
          dot += static_cast<double>(a.at(c, x, y)) * static_cast<double>(b.at(c, x, y));
        angles.push_back(std::acos(std::clamp(dot, -1.0, 1.0)) * 180 / M_PI);
      }
    }
  }
  const double n = static_cast<double>(a.width) * a.height;
  d.mean_rgb /= n;
  d.over_0_02 = over / n;
  d.coverage = mismatch / n;
  std::sort(angles.begin(), angles.end());
  if (!angles.empty()) {
    d.angle_p999 = angles[angles.size() * 999 / 1000];
    d.angle_max = angles.back();
  }
  return d;
}

}  // namespace bulbfarm
