// The _reports extension module: `bulbfarm compare` and `bulbfarm report` in Python. Both link OpenImageIO
// (~250 shared libraries), so bulbfarm/__init__.py imports this module on their first call only.
#include <pybind11/stl.h>

#include "compare/compare.h"
#include "python/convert.h"
#include "report/job_report.h"

namespace bulbfarm::python {
namespace {

std::string compare(const py::object& a, const py::object& b, double fail, double fail_percent, double warn,
                    double warn_percent, double hard_fail, const std::string& channels,
                    const py::object& diff_dir, int threads) {
  compare::Options options;
  options.thresholds = {fail, fail_percent, warn, warn_percent, hard_fail};
  compare::check_thresholds(options.thresholds);
  options.channels = compare::parse_channels(channels);
  if (!diff_dir.is_none()) options.diff_dir = path_of(diff_dir);
  if (threads < 0) throw bad_input("threads must be 0 (all cores) or more, got " + std::to_string(threads));
  options.threads = threads;
  const std::string a_path = path_of(a), b_path = path_of(b);
  py::gil_scoped_release release;
  const compare::Side side_a = compare::open_side(a_path), side_b = compare::open_side(b_path);
  const std::vector<compare::FrameResult> results = compare::compare_sides(side_a, side_b, options);
  return compare::to_json(results, side_a, side_b, options);
}

py::dict report(const std::string& dir, const py::object& out, bool verify, const py::object& golden) {
  report::ReportOptions options;
  options.job_dir = dir;
  if (!out.is_none()) options.out = path_of(out);
  options.verify = verify;
  if (!golden.is_none()) options.golden = path_of(golden);
  report::ReportSummary s;
  {
    py::gil_scoped_release release;
    s = report::write_report(options);
  }
  py::dict d;
  d["page"] = s.page;
  d["frames"] = s.frames;
  d["done"] = s.done;
  d["failed"] = s.failed;
  d["thumbnails_made"] = s.thumbnails_made;
  d["problems"] = s.problems;
  return d;
}

}  // namespace
}  // namespace bulbfarm::python

PYBIND11_MODULE(_reports, m) {
  using namespace bulbfarm::python;
  register_error_translator();
  m.def("compare", &compare, py::arg("a"), py::arg("b"), py::arg("fail"), py::arg("fail_percent"),
        py::arg("warn"), py::arg("warn_percent"), py::arg("hard_fail"), py::arg("channels"),
        py::arg("diff_dir"), py::arg("threads"), "The JSON report of `bulbfarm compare A B --json`.");
  m.def("report", &report, py::arg("dir"), py::arg("out"), py::arg("verify"), py::arg("golden"),
        "Writes a job's page as `bulbfarm report` does; returns its summary.");
}
