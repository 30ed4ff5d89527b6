// Every shape the scene can name: the analytic shapes, and the fractals, whose formulas are listed in
// formulas.h (a new formula is one new file in formulas/ plus one line there). Each alternative is a
// plain parameter struct with bound_radius(); its distance estimator lives in the same file, in the
// per-SIMD-target kernel section.
#pragma once

#include <variant>

#include "renderer/shapes/box.h"
#include "renderer/shapes/fractal.h"
#include "renderer/shapes/sphere.h"

namespace bulbfarm {

using ShapeParams = std::variant<Sphere, Box, Fractal>;

}  // namespace bulbfarm
