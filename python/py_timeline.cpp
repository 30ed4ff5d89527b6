// bulbfarm.Timeline: a parsed, validated timeline (renderer/timeline/timeline.h), as `bulbfarm check`
// loads it.
#include "python/bindings.h"

#include "renderer/timeline/timeline.h"

namespace bulbfarm::python {

Timeline timeline_from_dict(const py::handle& d, const std::string& name) {
  return Timeline::from_text(from_python(d).dump(2), name);
}

void bind_timeline(py::module_& m) {
  py::class_<Timeline, std::shared_ptr<Timeline>>(
      m, "Timeline",
      "A scene or timeline JSON, parsed and validated as `bulbfarm check` does (every frame evaluated).")
      .def_static(
          "load", [](const py::object& path) { return Timeline::load(path_of(path)); }, py::arg("path"),
          "Reads and validates a timeline file. Raises TimelineError with file, line, column and pointer.")
      .def_static(
          "from_json",
          [](const std::string& text, const std::string& name) { return Timeline::from_text(text, name); },
          py::arg("text"), py::arg("name") = "<string>",
          "Parses timeline JSON text; `name` stands for the file in error messages.")
      .def_static(
          "from_dict",
          [](const py::object& d, const std::string& name) { return timeline_from_dict(d, name); },
          py::arg("d"), py::arg("name") = "<dict>",
          "Builds a timeline from Python values (dicts, lists, numbers, strings), as its JSON would be.")
      .def_property_readonly(
          "frames",
          [](const Timeline& t) {
            return py::module_::import("builtins").attr("range")(t.first_frame(), t.last_frame() + 1);
          },
          "The frame numbers of output.frames, as a range.")
      .def_property_readonly("fps", &Timeline::fps, "Frames per second (output.fps).")
      .def_property_readonly("file", &Timeline::file, "The file it was read from (or the name given).")
      .def_property_readonly("content_hash", &Timeline::content_hash,
                             "SHA-1 of the canonical timeline JSON: a job's identity of its input.")
      .def(
          "scene", [](const Timeline& t, int frame) { return to_python(t.evaluate_json(frame)); },
          py::arg("frame"),
          "The scene at `frame` as a dict: every track, zoom and orbit substituted (outside output.frames "
          "the tracks hold their end values).")
      .def(
          "to_dict", [](const Timeline& t) { return to_python(t.doc().root()); },
          "The timeline's own JSON as a dict (tracks and all), as read.")
      .def("describe", &Timeline::describe, "The summary `bulbfarm check` prints.")
      .def("__repr__", [](const Timeline& t) {
        return "<bulbfarm.Timeline '" + t.file() + "' frames " + std::to_string(t.first_frame()) + "-" +
               std::to_string(t.last_frame()) + ">";
      });
}

}  // namespace bulbfarm::python
