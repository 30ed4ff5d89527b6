// The parts of the _bulbfarm module, one per file (module.cpp puts them together).
#pragma once

#include "python/convert.h"

namespace bulbfarm::python {

void bind_timeline(py::module_& m);  // py_timeline.cpp
void bind_render(py::module_& m);    // py_render.cpp
void bind_job(py::module_& m);       // py_job.cpp

}  // namespace bulbfarm::python
