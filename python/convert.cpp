#include "python/convert.h"

#include <exception>

namespace bulbfarm::python {

py::object to_python(const Json& value) { return py::module_::import("json").attr("loads")(value.dump()); }

Json from_python(const py::handle& value) {
  // allow_nan=False: NaN and Infinity are not JSON, and the timeline's parser would refuse the text anyway.
  const std::string text =
      py::module_::import("json").attr("dumps")(value, py::arg("allow_nan") = false).cast<std::string>();
  return Json::parse(text);
}

std::string path_of(const py::handle& path) {
  if (py::isinstance<py::str>(path)) return path.cast<std::string>();
  const py::object fspath = py::module_::import("os").attr("fspath");
  return fspath(path).cast<std::string>();  // TypeError for anything that is not a path
}

namespace {

void raise_as_python(const Error& e) {
  if (e.code() == ExitCode::kInterrupted) {
    // A KeyboardInterrupt already pending (the signal that stopped the render) is the one to raise.
    if (!PyErr_Occurred()) PyErr_SetString(PyExc_KeyboardInterrupt, e.what());
    return;
  }
  const char* name = e.code() == ExitCode::kBadInput       ? "TimelineError"
                     : e.code() == ExitCode::kFramesFailed ? "FramesFailed"
                                                           : "Failure";
  const py::object type = py::module_::import("bulbfarm._errors").attr(name);
  const py::object error =
      type(e.format(), py::arg("code") = static_cast<int>(e.code()), py::arg("hint") = e.hint(),
           py::arg("file") = e.where().file, py::arg("line") = e.where().line,
           py::arg("column") = e.where().column, py::arg("pointer") = e.pointer());
  PyErr_SetObject(type.ptr(), error.ptr());
}

}  // namespace

void register_error_translator() {
  py::register_local_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const Error& e) {
      raise_as_python(e);
    }
  });
}

}  // namespace bulbfarm::python
