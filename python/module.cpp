// The _bulbfarm extension module; python/bulbfarm/__init__.py is its public face (docs/python.md).
#include "base/build_info.h"
#include "farm/process.h"
#include "python/bindings.h"
#include "renderer/render/build_fingerprint.h"
#include "renderer/render/renderer.h"

PYBIND11_MODULE(_bulbfarm, m) {
  using namespace bulbfarm;
  // The workers a job spawns, its Slurm tasks and its page are the build's executables, not python3.
  farm::set_tools_dir(BULBFARM_TOOLS_DIR);
  python::register_error_translator();
  m.attr("__version__") = version();
  m.attr("build") = build_fingerprint(best_simd_target(), "auto");
  m.attr("tools_dir") = BULBFARM_TOOLS_DIR;
  m.def("simd_targets", &available_simd_targets, "The SIMD paths this CPU runs, best first, and 'scalar'.");
  python::bind_timeline(m);
  python::bind_render(m);
  python::bind_job(m);
}
