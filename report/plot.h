// Per-frame plots for the job report, drawn as inline SVG by bulbfarm itself: no script, no font file, no
// network, so the page works from file:// offline. Every frame of the job has exactly one mark in every
// plot (a frame without a value is marked on the axis), so a missing point always means a bug.
#pragma once

#include <string>
#include <vector>

namespace bulbfarm::report {

// How a frame ended, as the plots and the contact sheet mark it.
enum class FrameMark { kDone, kRetried, kTimedOut, kFailed, kRendering, kPending };
const char* mark_class(FrameMark m);  // "done", "retried", "timed-out", "failed", "rendering", "pending"
const char* mark_label(FrameMark m);  // "done", "retried", "timed out (retried)", "failed", ...

struct PlotPoint {
  int frame = 0;
  bool has_value = false;  // false: drawn on the axis as "no value" (failed or not rendered yet)
  double value = 0;
  FrameMark mark = FrameMark::kDone;
};

// An SVG element (class "plot", one element with a data-frame attribute per point) titled `title`, with a
// y axis from 0 in `unit` (whole steps if `integers`). `id` becomes the element's id.
std::string svg_plot(const std::string& id, const std::string& title, const std::string& unit,
                     const std::vector<PlotPoint>& points, bool integers = false);

}  // namespace bulbfarm::report
