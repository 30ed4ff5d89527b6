// Numbers as text, one way each, for messages, reports and files alike.
#pragma once

#include <string>

namespace bulbfarm {

// The shortest text that reads back as the same double ("0.1", "1e-12", "180"); "NaN", "Infinity" and
// "-Infinity" (JSON's own spelling, which a scene's error messages quote) for the others.
std::string shortest(double v);

// Up to `digits` significant digits, as printf's %g ("0.333", "1.5e-07", "inf", "nan").
std::string significant(double v, int digits = 6);

// `decimals` digits after the point, as printf's %.Nf ("12.5").
std::string fixed(double v, int decimals);

}  // namespace bulbfarm
