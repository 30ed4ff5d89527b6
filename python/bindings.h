// The parts of the _bulbfarm module, one per file (module.cpp puts them together).
#pragma once

#include "python/convert.h"
#include "renderer/timeline/timeline.h"

namespace bulbfarm::python {

void bind_timeline(py::module_& m);  // py_timeline.cpp
// A timeline of Python values (dicts, lists, numbers, strings), as its JSON would be; its errors' lines and
// columns point into that JSON indented by two. In py_timeline.cpp.
Timeline timeline_from_dict(const py::handle& d, const std::string& name);
void bind_render(py::module_& m);  // py_render.cpp
void bind_job(py::module_& m);     // py_job.cpp

}  // namespace bulbfarm::python
