// Keyframe interpolation, independent of JSON: a Curve is a list of keys (frame, value as a flat vector of
// doubles) with one interpolation and one ease per segment (the segment that starts at the key).
//  - step: holds the key's value until the next key.
//  - linear: straight line.
//  - smooth: cubic Hermite segments whose tangents come from a centripetal Catmull-Rom through the keys (knot
//    spacing sqrt|P[i+1] - P[i]|, so a camera path never loops or cusps), rescaled to frame time so that
//    value and slope are continuous across keys even when keys are unevenly spaced. End keys use a natural
//    end.
//  - smooth_clamped: the same with the tangents limited per component (0 where a component turns, at most 3x
//    the neighbouring secant slopes, Fritsch-Carlson) so the curve never leaves the range of its two keys.
//  - exponential: linear in log space per component (constant ratio per frame), for distances and scales.
// The ease remaps the segment's 0..1 parameter first (cubic-bezier as in CSS), so ease-in-out on a step-free
// segment starts and stops with zero slope.
#pragma once

#include <array>
#include <string>
#include <vector>

namespace bulbfarm {

enum class Interp { kStep, kLinear, kSmooth, kSmoothClamped, kExponential };

const char* interp_name(Interp interp);
// False for an unknown name.
bool parse_interp(const std::string& name, Interp* interp);
// Names accepted by parse_interp, for messages and the schema.
inline constexpr const char* kInterpNames[] = {"step", "linear", "smooth", "smooth_clamped", "exponential"};

// A cubic-bezier timing function from (0, 0) to (1, 1) with control points (x1, y1), (x2, y2); x1, x2 in
// [0, 1] so that x is monotone (y may overshoot, as in CSS).
struct Ease {
  std::string name = "linear";  // "linear", "ease-in", "ease-out", "ease-in-out" or "cubic-bezier"
  std::array<double, 4> control{0, 0, 1, 1};
  bool is_linear() const { return name == "linear"; }
  // Maps u in [0, 1] to the eased parameter; exact at 0 and 1.
  double apply(double u) const;

  // False for an unknown name.
  static bool named(const std::string& name, Ease* ease);
  static Ease cubic_bezier(double x1, double y1, double x2, double y2);
};
inline constexpr const char* kEaseNames[] = {"linear", "ease-in", "ease-out", "ease-in-out"};

// y of the cubic bezier (0,0) (x1,y1) (x2,y2) (1,1) at the point whose x is `x` (x clamped to [0, 1]).
double cubic_bezier_y_at_x(double x1, double y1, double x2, double y2, double x);

// log-linear interpolation of one component; a and b non-zero and of one sign. Exact at u = 0 and 1.
double exponential_lerp(double a, double b, double u);

class Curve {
 public:
  struct Key {
    double frame = 0;
    std::vector<double> value;        // every key has the same number of components
    Interp interp = Interp::kLinear;  // of the segment that starts here (ignored on the last key)
    Ease ease;
  };

  // Keys must have strictly increasing frames and equal sizes (the caller validates and says where).
  explicit Curve(std::vector<Key> keys);

  const std::vector<Key>& keys() const { return keys_; }
  // The value at `frame`; before the first key and after the last the end values hold.
  // *segment (if given) receives the index of the key whose segment produced the value.
  std::vector<double> evaluate(double frame, size_t* segment = nullptr) const;

 private:
  void compute_tangents();
  std::vector<Key> keys_;
  std::vector<std::vector<double>> tangents_;  // per key, per component: d value / d frame (smooth only)
};

}  // namespace bulbfarm
