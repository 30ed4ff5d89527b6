// Every shape the scene can name. A new formula is one new file in this folder plus one line here.
// Each alternative is a plain parameter struct with kType (its JSON "type"), parse(JsonReader&) and
// bound_radius(); its distance estimator lives in the same file, in the per-SIMD-target kernel section.
#pragma once

#include <variant>

#include "renderer/shapes/box.h"
#include "renderer/shapes/mandelbox.h"
#include "renderer/shapes/mandelbulb.h"
#include "renderer/shapes/sphere.h"

namespace bulbfarm {

using ShapeParams = std::variant<Sphere, Box, Mandelbulb, MandelbulbJulia, Mandelbox>;

}  // namespace bulbfarm
