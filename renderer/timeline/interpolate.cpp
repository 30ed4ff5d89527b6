#include "renderer/timeline/interpolate.h"

#include <algorithm>
#include <cmath>

namespace bulbfarm {

const char* interp_name(Interp interp) {
  switch (interp) {
    case Interp::kStep:
      return "step";
    case Interp::kLinear:
      return "linear";
    case Interp::kSmooth:
      return "smooth";
    case Interp::kSmoothClamped:
      return "smooth_clamped";
    case Interp::kExponential:
      return "exponential";
  }
  return "linear";
}

bool parse_interp(const std::string& name, Interp* interp) {
  for (Interp i :
       {Interp::kStep, Interp::kLinear, Interp::kSmooth, Interp::kSmoothClamped, Interp::kExponential}) {
    if (name == interp_name(i)) {
      *interp = i;
      return true;
    }
  }
  return false;
}

double cubic_bezier_y_at_x(double x1, double y1, double x2, double y2, double x) {
  x = std::clamp(x, 0.0, 1.0);
  auto bezier = [](double p1, double p2, double s) {
    const double r = 1 - s;
    return 3 * r * r * s * p1 + 3 * r * s * s * p2 + s * s * s;
  };
  // x(s) is monotone for x1, x2 in [0, 1]: bisection always converges, and 60 halvings reach the last bit.
  double lo = 0, hi = 1;
  for (int i = 0; i < 60; ++i) {
    const double mid = 0.5 * (lo + hi);
    (bezier(x1, x2, mid) < x ? lo : hi) = mid;
  }
  return bezier(y1, y2, 0.5 * (lo + hi));
}

Ease Ease::cubic_bezier(double x1, double y1, double x2, double y2) {
  Ease e;
  e.name = "cubic-bezier";
  e.control = {x1, y1, x2, y2};
  return e;
}

bool Ease::named(const std::string& name, Ease* ease) {
  // The CSS timing functions of the same names.
  if (name == "linear") {
    *ease = Ease{};
  } else if (name == "ease-in") {
    *ease = cubic_bezier(0.42, 0, 1, 1);
  } else if (name == "ease-out") {
    *ease = cubic_bezier(0, 0, 0.58, 1);
  } else if (name == "ease-in-out") {
    *ease = cubic_bezier(0.42, 0, 0.58, 1);
  } else {
    return false;
  }
  ease->name = name;
  return true;
}

double Ease::apply(double u) const {
  if (u <= 0) return 0;
  if (u >= 1) return 1;
  if (is_linear()) return u;
  return cubic_bezier_y_at_x(control[0], control[1], control[2], control[3], u);
}

double exponential_lerp(double a, double b, double u) {
  if (u == 0) return a;
  if (u == 1) return b;
  const double magnitude = std::exp(std::log(std::fabs(a)) * (1 - u) + std::log(std::fabs(b)) * u);
  return a < 0 ? -magnitude : magnitude;
}

Curve::Curve(std::vector<Key> keys) : keys_(std::move(keys)) { compute_tangents(); }

namespace {

bool smooth(Interp i) { return i == Interp::kSmooth || i == Interp::kSmoothClamped; }

// Tangent of a non-uniform Catmull-Rom at the middle knot of three (knot gaps dt0, dt1), for one coordinate.
double catmull_rom_tangent(double p0, double p1, double p2, double dt0, double dt1) {
  return (p1 - p0) / dt0 - (p2 - p0) / (dt0 + dt1) + (p2 - p1) / dt1;
}

}  // namespace

void Curve::compute_tangents() {
  const size_t n = keys_.size();
  const size_t dims = n ? keys_[0].value.size() : 0;
  tangents_.assign(n, std::vector<double>(dims, 0.0));
  if (n < 2) return;
  bool any_smooth = false;
  for (size_t i = 0; i + 1 < n; ++i) any_smooth = any_smooth || smooth(keys_[i].interp);
  if (!any_smooth) return;

  // Centripetal knot gaps: sqrt of the distance between successive key values.
  std::vector<double> gap(n - 1);
  double largest = 0;
  for (size_t i = 0; i + 1 < n; ++i) {
    double d2 = 0;
    for (size_t c = 0; c < dims; ++c) {
      const double d = keys_[i + 1].value[c] - keys_[i].value[c];
      d2 += d * d;
    }
    gap[i] = std::sqrt(std::sqrt(d2));
    largest = std::max(largest, gap[i]);
  }
  if (!(largest > 0) || !std::isfinite(largest)) return;  // a constant curve: every tangent is zero
  // A repeated value would make a zero gap; a tiny one keeps the formula finite and gives a zero tangent
  // there.
  for (double& g : gap) g = std::max(g, largest * 1e-12);

  auto secant = [&](size_t i, size_t c) {
    return (keys_[i + 1].value[c] - keys_[i].value[c]) / (keys_[i + 1].frame - keys_[i].frame);
  };

  // Interior keys. The frame number is interpolated by the same spline as the value, so the chain rule gives
  // d value / d frame = (d value / d t) / (d frame / d t): continuous across keys, and constant-velocity keys
  // at any spacing give a straight constant-velocity line.
  for (size_t i = 1; i + 1 < n; ++i) {
    const double frame_rate = catmull_rom_tangent(keys_[i - 1].frame, keys_[i].frame, keys_[i + 1].frame,
                                                  gap[i - 1], gap[i]);  // > 0 for increasing frames
    for (size_t c = 0; c < dims; ++c) {
      tangents_[i][c] = catmull_rom_tangent(keys_[i - 1].value[c], keys_[i].value[c], keys_[i + 1].value[c],
                                            gap[i - 1], gap[i]) /
                        frame_rate;
    }
  }
  // End keys: a natural end (zero second derivative), which makes two keys a straight line.
  for (size_t c = 0; c < dims; ++c) {
    if (n == 2) {
      tangents_[0][c] = tangents_[1][c] = secant(0, c);
    } else {
      tangents_[0][c] = 0.5 * (3 * secant(0, c) - tangents_[1][c]);
      tangents_[n - 1][c] = 0.5 * (3 * secant(n - 2, c) - tangents_[n - 2][c]);
    }
  }
  // Clamping for keys next to a smooth_clamped segment: a component that turns at a key gets a zero tangent,
  // and no tangent exceeds 3x the secant slopes beside it; inside that square a cubic Hermite is monotone
  // (Fritsch-Carlson), so a segment never leaves the range of its two keys.
  for (size_t i = 0; i < n; ++i) {
    const bool clamp_left = i > 0 && keys_[i - 1].interp == Interp::kSmoothClamped;
    const bool clamp_right = i + 1 < n && keys_[i].interp == Interp::kSmoothClamped;
    if (!clamp_left && !clamp_right) continue;
    for (size_t c = 0; c < dims; ++c) {
      double limit = INFINITY;
      bool turns = false;
      double direction = 0;
      for (size_t s : {i - 1, i}) {
        if ((s == i - 1 && i == 0) || s + 1 >= n) continue;
        const double d = secant(s, c);
        if (d == 0 || (direction != 0 && (d > 0) != (direction > 0))) turns = true;
        direction = d;
        limit = std::min(limit, 3 * std::fabs(d));
      }
      double& t = tangents_[i][c];
      if (turns || t * direction <= 0) {
        t = 0;
      } else {
        t = std::copysign(std::min(std::fabs(t), limit), direction);
      }
    }
  }
}

std::vector<double> Curve::evaluate(double frame, size_t* segment) const {
  const size_t n = keys_.size();
  if (n == 0) return {};
  if (frame <= keys_[0].frame || n == 1) {
    if (segment) *segment = 0;
    return keys_[0].value;
  }
  if (frame >= keys_[n - 1].frame) {
    if (segment) *segment = n - 1;
    return keys_[n - 1].value;
  }
  // The segment [k, k + 1] with keys_[k].frame <= frame < keys_[k + 1].frame.
  const auto after =
      std::upper_bound(keys_.begin(), keys_.end(), frame, [](double f, const Key& k) { return f < k.frame; });
  const size_t k = static_cast<size_t>(after - keys_.begin()) - 1;
  if (segment) *segment = k;
  const Key& a = keys_[k];
  const Key& b = keys_[k + 1];
  const double span = b.frame - a.frame;
  const double u = a.ease.apply((frame - a.frame) / span);

  std::vector<double> out(a.value.size());
  for (size_t c = 0; c < out.size(); ++c) {
    const double p0 = a.value[c], p1 = b.value[c];
    switch (a.interp) {
      case Interp::kStep:
        out[c] = u < 1 ? p0 : p1;
        break;
      case Interp::kLinear:
        out[c] = p0 * (1 - u) + p1 * u;  // exact at both ends, no overflow for large opposite values
        break;
      case Interp::kExponential:
        out[c] = exponential_lerp(p0, p1, u);
        break;
      case Interp::kSmooth:
      case Interp::kSmoothClamped: {
        const double r = 1 - u;
        const double h00 = (1 + 2 * u) * r * r, h10 = u * r * r, h01 = u * u * (3 - 2 * u), h11 = -u * u * r;
        out[c] = h00 * p0 + h01 * p1 + (h10 * tangents_[k][c] + h11 * tangents_[k + 1][c]) * span;
        break;
      }
    }
  }
  return out;
}

}  // namespace bulbfarm
