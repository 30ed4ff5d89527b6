// bulbfarm.render() and bulbfarm.Frame: one frame through farm/still.h, the code `bulbfarm render` runs, so
// the same pixels, hash and files. A Frame owns its film; its arrays view the film's planes (no copy).
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <optional>
#include <thread>
#include <vector>

#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include "farm/still.h"
#include "python/bindings.h"
#include "renderer/image/image_io.h"
#include "renderer/timeline/timeline.h"

namespace bulbfarm::python {
namespace {

struct Frame {
  farm::Still still;
  std::optional<std::string> pixel_hash;  // computed when first asked for
};

// Runs `work` on a thread of its own with the GIL released, so that other Python threads run meanwhile and
// so that this thread can look for signals every 20 ms (Python runs signal handlers on the main thread
// only, and not while C++ holds it). A KeyboardInterrupt sets `cancel`, which stops the render within a
// tile; the KeyboardInterrupt is then raised here, after the work has ended and nothing is half done.
void run_interruptibly(std::atomic<bool>& cancel, const std::function<void()>& work) {
  std::exception_ptr thrown;
  PyObject *type = nullptr, *value = nullptr, *traceback = nullptr;  // the pending KeyboardInterrupt
  {
    py::gil_scoped_release release;
    std::mutex mutex;
    std::condition_variable finished_cv;
    bool finished = false;
    std::thread worker([&] {
      try {
        work();
      } catch (...) {
        thrown = std::current_exception();
      }
      std::lock_guard lock(mutex);
      finished = true;
      finished_cv.notify_one();
    });
    std::unique_lock lock(mutex);
    while (!finished_cv.wait_for(lock, std::chrono::milliseconds(20), [&] { return finished; })) {
      if (type) continue;
      lock.unlock();
      {
        py::gil_scoped_acquire acquire;
        if (PyErr_CheckSignals() != 0) {
          PyErr_Fetch(&type, &value, &traceback);
          cancel = true;
        }
      }
      lock.lock();
    }
    lock.unlock();
    worker.join();
  }
  if (type) {
    PyErr_Restore(type, value, traceback);
    throw py::error_already_set();
  }
  if (thrown) std::rethrow_exception(thrown);
}

std::shared_ptr<const Timeline> timeline_of(const py::object& source) {
  if (py::isinstance<Timeline>(source)) return source.cast<std::shared_ptr<Timeline>>();
  if (py::isinstance<py::dict>(source))
    return std::make_shared<Timeline>(timeline_from_dict(source, "<dict>"));
  const std::string path = path_of(source);
  py::gil_scoped_release release;  // a long timeline's validation evaluates every frame
  return std::make_shared<Timeline>(Timeline::load(path));
}

// The film's planes first..first+channels-1 as one read-only H x W (x C) float32 array whose base is the
// Frame: the planes lie one after another in the film's block (film.h), a constant channel stride.
py::object plane_view(const py::object& self, Film::Channel first, int channels) {
  const Film& film = self.cast<Frame&>().still.film;
  if (!film.has(first)) return py::none();
  const py::ssize_t w = film.width, h = film.height, plane = w * h;
  for (int c = 1; c < channels; ++c)
    if (film.planes[first + c].data() != film.planes[first].data() + c * plane)
      throw failure("the film's planes are not one block (internal error)");
  std::vector<py::ssize_t> shape = {h, w}, strides = {w * 4, 4};
  if (channels > 1) {
    shape.push_back(channels);
    strides.push_back(plane * 4);
  }
  py::array view(py::dtype::of<float>(), shape, strides, film.planes[first].data(), self);
  view.attr("setflags")(py::arg("write") = false);  // the frame's pixels are its hash's
  return view;
}

py::dict stats_of(const RenderStats& s) {
  py::dict d;
  d["seconds"] = s.seconds;
  d["rays"] = s.rays;
  d["de_evaluations"] = s.de_evaluations;
  d["de_iterations"] = s.de_iterations;
  d["object_evaluations"] = s.object_evaluations;
  d["simd"] = s.simd_target;
  d["precision"] = s.precision;
  d["proxies"] = s.proxies;
  d["view_distance"] = s.view_distance;
  return d;
}

std::unique_ptr<Frame> render(const py::object& source, std::optional<int> frame, std::optional<int> width,
                              std::optional<int> height, std::optional<int> samples, int threads,
                              const std::string& simd, std::optional<std::string> proxies) {
  const std::shared_ptr<const Timeline> timeline = timeline_of(source);
  farm::StillRequest request;
  request.frame = frame.value_or(-1);
  if (frame && *frame < 0) throw bad_input("frame must be 0 or more, got " + std::to_string(*frame));
  // None is the scene's value; 0 would mean the same to render_still, so it is refused as the CLI does.
  for (const auto& [name, value] :
       {std::pair{"width", width}, std::pair{"height", height}, std::pair{"samples", samples}})
    if (value && *value < 1)
      throw bad_input(std::string(name) + " must be 1 or more (None: the scene's), got " +
                      std::to_string(*value));
  request.width = width.value_or(0);
  request.height = height.value_or(0);
  request.samples = samples.value_or(0);
  request.threads = threads;
  request.simd = simd;
  request.proxies = proxies.value_or("");
  request.frame_option = "frame=";
  auto result = std::make_unique<Frame>();
  std::atomic<bool> cancel{false};
  request.cancel = &cancel;
  run_interruptibly(cancel, [&] { result->still = farm::render_still(*timeline, request); });
  return result;
}

}  // namespace

void bind_render(py::module_& m) {
  py::class_<Frame>(m, "Frame",
                    "A rendered frame. Its arrays view the film (float32, rows top to bottom, read-only): "
                    "copy one to change it.")
      .def_property_readonly(
          "frame", [](const Frame& f) { return f.still.frame; }, "The frame number.")
      .def_property_readonly(
          "width", [](const Frame& f) { return f.still.film.width; }, "Width in pixels.")
      .def_property_readonly(
          "height", [](const Frame& f) { return f.still.film.height; }, "Height in pixels.")
      .def_property_readonly(
          "rgba", [](const py::object& self) { return plane_view(self, Film::kR, 4); },
          "H x W x 4: scene-linear Rec.709 RGB premultiplied by alpha (coverage).")
      .def_property_readonly(
          "depth", [](const py::object& self) { return plane_view(self, Film::kZ, 1); },
          "H x W: the camera distance of each pixel's first sample (inf where it missed).")
      .def_property_readonly(
          "normal", [](const py::object& self) { return plane_view(self, Film::kNX, 3); },
          "H x W x 3: the world normal of each pixel's first sample (0 where it missed).")
      .def_property_readonly(
          "steps", [](const py::object& self) { return plane_view(self, Film::kSteps, 1); },
          "H x W: sphere-tracing steps summed over the pixel's samples.")
      .def_property_readonly(
          "iterations", [](const py::object& self) { return plane_view(self, Film::kIterations, 1); },
          "H x W: fractal iterations summed over the pixel's samples.")
      .def_property_readonly(
          "interior", [](const py::object& self) { return plane_view(self, Film::kInteriorPeriod, 2); },
          "H x W x 2: period and attraction on cut faces coloured by period (docs/interior.md); None in "
          "frames without them.")
      .def_property_readonly(
          "pixel_hash",
          [](Frame& f) {
            if (!f.pixel_hash) {
              std::string hash;
              {
                py::gil_scoped_release release;
                hash = film_pixel_hash(f.still.film);
              }
              f.pixel_hash = hash;  // with the GIL: two threads may ask at once
            }
            return *f.pixel_hash;
          },
          "The pixel hash `bulbfarm render` prints (SHA-1 of every channel; docs/regression.md).")
      .def_property_readonly(
          "stats", [](const Frame& f) { return stats_of(f.still.stats); },
          "What the render did: seconds, rays, DE evaluations and iterations, the SIMD path, precision, "
          "proxies.")
      .def(
          "write",
          [](const Frame& f, const py::object& path, std::optional<std::string> display,
             std::optional<std::string> view) {
            const std::string out = path_of(path);
            py::gil_scoped_release release;
            const DisplayOptions options = farm::still_display(display.value_or(""), view.value_or(""));
            return farm::write_still(f.still, options, out);
          },
          py::arg("path"), py::arg("display") = py::none(), py::arg("view") = py::none(),
          "Writes an EXR (scene-linear, the scene's passes and compression) or a PNG (through the OCIO "
          "display and view; None: the config's defaults) as `bulbfarm render --out` does. Returns the "
          "pixel hash of what the file stores.")
      .def(
          "display",
          [](const Frame& f, std::optional<std::string> display, std::optional<std::string> view) {
            std::vector<uint8_t> codes;
            {
              py::gil_scoped_release release;
              codes = farm::still_display_codes(f.still,
                                                farm::still_display(display.value_or(""), view.value_or("")));
            }
            const py::ssize_t w = f.still.film.width, h = f.still.film.height;
            py::array_t<uint8_t> rgb({h, w, py::ssize_t{3}});
            uint8_t* out = rgb.mutable_data();
            for (py::ssize_t i = 0; i < w * h; ++i)
              for (int c = 0; c < 3; ++c) out[i * 3 + c] = codes[static_cast<size_t>(i) * 4 + c];
            return rgb;
          },
          py::arg("display") = py::none(), py::arg("view") = py::none(),
          "H x W x 3 uint8: the PNG's sRGB-encoded R, G, B (the picture over black), through the OCIO "
          "display and view (None: the config's defaults, sRGB and ACES SDR).")
      .def("__repr__", [](const Frame& f) {
        return "<bulbfarm.Frame " + std::to_string(f.still.frame) + " " + std::to_string(f.still.film.width) +
               "x" + std::to_string(f.still.film.height) + ">";
      });

  m.def("render", &render, py::arg("timeline"), py::arg("frame") = py::none(), py::arg("width") = py::none(),
        py::arg("height") = py::none(), py::arg("samples") = py::none(), py::arg("threads") = 0,
        py::arg("simd") = "auto", py::arg("proxies") = py::none(),
        "Renders one frame of a timeline (a Timeline, a path or a dict) as `bulbfarm render` does; "
        "frame None is the first. width, height, samples and proxies None: the scene's. threads 0: all "
        "cores. The GIL is released while it renders; Ctrl-C stops it within a tile and raises "
        "KeyboardInterrupt.");
}

}  // namespace bulbfarm::python
