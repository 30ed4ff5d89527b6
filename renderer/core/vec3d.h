// The plain double-precision vector of scene descriptions (kernels have their own lane-typed Vec3).
#pragma once

namespace bulbfarm {

struct Vec3d {
  double x = 0, y = 0, z = 0;
  friend bool operator==(const Vec3d&, const Vec3d&) = default;
};

}  // namespace bulbfarm
