// The formula library: one include and one entry in FormulaParams per formula. Everything that lists
// formulas (the parser, `check`, `bulbfarm formulas`, the scene reference, the fuzzer, import-fract) reads
// this variant; the kernel dispatches on it. Not include-guarded as a whole: each formula header is
// re-included per SIMD target for its kernel section.
#include "renderer/shapes/formulas/amazing_surf.h"
#include "renderer/shapes/formulas/benesi.h"
#include "renderer/shapes/formulas/bristorbrot.h"
#include "renderer/shapes/formulas/ides.h"
#include "renderer/shapes/formulas/kaleidoscopic_ifs.h"
#include "renderer/shapes/formulas/lkmitch.h"
#include "renderer/shapes/formulas/makin3d2.h"
#include "renderer/shapes/formulas/mandelbox.h"
#include "renderer/shapes/formulas/mandelbulb.h"
#include "renderer/shapes/formulas/mandelbulb_latitude.h"
#include "renderer/shapes/formulas/mandelbulb_multi.h"
#include "renderer/shapes/formulas/mandelbulb_power2.h"
#include "renderer/shapes/formulas/menger_sponge.h"
#include "renderer/shapes/formulas/pseudo_kleinian.h"
#include "renderer/shapes/formulas/quaternion.h"
#include "renderer/shapes/formulas/quick_dudley.h"
#include "renderer/shapes/formulas/riemann_sphere.h"
#include "renderer/shapes/formulas/sierpinski3d.h"
#include "renderer/shapes/formulas/xenodreambuie.h"

#ifndef BULBFARM_SHAPES_FORMULAS_H_
#define BULBFARM_SHAPES_FORMULAS_H_
#include <variant>

namespace bulbfarm {

// The order is the library's order in listings; a formula's index is not stored anywhere.
using FormulaParams =
    std::variant<Mandelbulb, MandelbulbLatitude, MandelbulbPower2, MandelbulbMulti, Xenodreambuie, Quaternion,
                 Bristorbrot, Benesi, QuickDudley, Lkmitch, Makin3d2, Ides, RiemannSphere, Mandelbox,
                 AmazingSurf, MengerSponge, Sierpinski3d, KaleidoscopicIfs, PseudoKleinian>;

}  // namespace bulbfarm
#endif
