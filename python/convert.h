// What both extension modules share: JSON to and from Python values, paths, and bulbfarm::Error raised as
// bulbfarm's Python exceptions (python/bulbfarm/_errors.py), so Python sees the CLI's errors.
#pragma once

#include <string>

#include <pybind11/pybind11.h>

#include "base/error.h"
#include "base/json_doc.h"

namespace bulbfarm::python {

namespace py = pybind11;

// Through Python's json module, so numbers keep every digit both ways and key order is kept.
py::object to_python(const Json& value);
Json from_python(const py::handle& value);  // TypeError (from json.dumps) for what JSON cannot hold

// A str or an os.PathLike as a path; TypeError otherwise.
std::string path_of(const py::handle& path);

// Makes bulbfarm::Error, thrown by anything a binding calls, raise in Python: exit 2 as TimelineError (a
// ValueError), 1 as Failure, 3 as FramesFailed, each carrying code, hint, file, line, column and pointer;
// 130 (interrupted) as KeyboardInterrupt.
void register_error_translator();

}  // namespace bulbfarm::python
