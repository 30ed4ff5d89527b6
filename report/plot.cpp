#include "report/plot.h"

#include <algorithm>
#include <cmath>

#include "base/format.h"
#include "base/markup.h"

namespace bulbfarm::report {

using markup::escape;
using markup::number;
using markup::url_path;

namespace {

// Indexed by FrameMark: the CSS class (the page's colours) and the words a tooltip uses.
struct MarkText {
  const char* css;
  const char* label;
};
constexpr MarkText kMarks[] = {
    {"done", "done"},     {"retried", "done after a retry"}, {"timed-out", "done after a timed-out attempt"},
    {"failed", "failed"}, {"rendering", "rendering"},        {"pending", "not rendered yet"}};

}  // namespace

const char* mark_class(FrameMark m) { return kMarks[static_cast<int>(m)].css; }
const char* mark_label(FrameMark m) { return kMarks[static_cast<int>(m)].label; }

namespace {

// The smallest 1, 2 or 5 times a power of ten that makes about four steps up to `top`.
double nice_step(double top) {
  if (!(top > 0)) return 1;
  const double raw = top / 4;
  const double power = std::pow(10.0, std::floor(std::log10(raw)));
  for (const double m : {1.0, 2.0, 5.0, 10.0})
    if (m * power >= raw) return m * power;
  return 10 * power;
}

}  // namespace

std::string svg_plot(const std::string& id, const std::string& title, const std::string& unit,
                     const std::vector<PlotPoint>& points, bool integers) {
  // A fixed coordinate system; CSS scales the element to the column's width.
  const double width = 480, height = 214, left = 52, right = 14, top = 22, bottom = 34;
  const double plot_w = width - left - right, plot_h = height - top - bottom;
  double max_value = 0;
  int first = 0, last = 0;
  for (size_t i = 0; i < points.size(); ++i) {
    if (points[i].has_value) max_value = std::max(max_value, points[i].value);
    first = i == 0 ? points[i].frame : std::min(first, points[i].frame);
    last = i == 0 ? points[i].frame : std::max(last, points[i].frame);
  }
  const double step = integers ? std::max(1.0, nice_step(max_value)) : nice_step(max_value);
  // Whole numbers (attempts) get room above the usual 1, so a retry stands out from the line.
  const double y_top = std::max(integers ? 2 : step, std::ceil(max_value / step) * step);
  const auto x_of = [&](int frame) {
    return last == first ? left + plot_w / 2 : left + plot_w * (frame - first) / double(last - first);
  };
  const auto y_of = [&](double v) { return top + plot_h * (1 - v / y_top); };

  std::string s = "<svg class=\"plot\" id=\"" + escape(id) + "\" viewBox=\"0 0 " + fixed(width, 1) + " " +
                  fixed(height, 1) + "\" role=\"img\" aria-label=\"" + escape(title) + "\">";
  s += "<title>" + escape(title) + "</title>";
  // Grid and y labels.
  for (double v = 0; v <= y_top + step / 2; v += step) {
    const std::string y = fixed(y_of(v), 1);
    s += "<line class=\"grid\" x1=\"" + fixed(left, 1) + "\" x2=\"" + fixed(width - right, 1) + "\" y1=\"" +
         y + "\" y2=\"" + y + "\"/>";
    s += "<text class=\"tick\" x=\"" + fixed(left - 6, 1) + "\" y=\"" + y +
         "\" dy=\"0.32em\" text-anchor=\"end\">" + escape(number(v, 4)) + "</text>";
  }
  // X labels at round frame numbers (about six), or the one frame.
  const int span = last - first;
  if (!points.empty()) {
    const int x_step = span == 0 ? 1 : std::max(1, static_cast<int>(nice_step(span * 4.0 / 6)));
    for (int frame = (first + x_step - 1) / x_step * x_step; frame <= last; frame += x_step)
      s += "<text class=\"tick\" x=\"" + fixed(x_of(frame), 1) + "\" y=\"" + fixed(height - bottom + 16, 1) +
           "\" text-anchor=\"middle\">" + std::to_string(frame) + "</text>";
  }
  s += "<text class=\"unit\" x=\"" + fixed(width - right, 1) + "\" y=\"" + fixed(height - 4, 1) +
       "\" text-anchor=\"end\">frame</text>";
  // The line through the frames that have values, in frame order.
  std::vector<PlotPoint> sorted = points;
  std::sort(sorted.begin(), sorted.end(),
            [](const PlotPoint& a, const PlotPoint& b) { return a.frame < b.frame; });
  std::string line;
  for (const PlotPoint& p : sorted)
    if (p.has_value) line += fixed(x_of(p.frame), 1) + "," + fixed(y_of(p.value), 1) + " ";
  if (!line.empty()) s += "<polyline class=\"series\" points=\"" + line + "\"/>";
  // One mark per frame.
  const double r = sorted.size() > 150 ? 1.8 : sorted.size() > 60 ? 2.4 : 3.2;
  for (const PlotPoint& p : sorted) {
    const std::string cls = std::string("pt ") + mark_class(p.mark);
    const std::string tip = "frame " + std::to_string(p.frame) + ": " +
                            (p.has_value ? number(p.value, 4) + " " + unit : std::string("no value")) + " (" +
                            mark_label(p.mark) + ")";
    const std::string data = " data-frame=\"" + std::to_string(p.frame) + "\"";
    const std::string x = fixed(x_of(p.frame), 1);
    if (p.has_value) {
      const double rr = p.mark == FrameMark::kDone ? r : r + 1.6;
      s += "<circle class=\"" + cls + "\"" + data + " cx=\"" + x + "\" cy=\"" + fixed(y_of(p.value), 1) +
           "\" r=\"" + fixed(rr, 1) + "\"><title>" + escape(tip) + "</title></circle>";
    } else {
      // No value (failed, or not rendered yet): a cross on the axis, so the frame still has its mark.
      const double y = top + plot_h, d = r + 1.5;
      s += "<path class=\"" + cls + "\"" + data + " d=\"M" + fixed(x_of(p.frame) - d, 1) + "," +
           fixed(y - d, 1) + "l" + fixed(2 * d, 1) + "," + fixed(2 * d, 1) + "m0," + fixed(-2 * d, 1) + "l" +
           fixed(-2 * d, 1) + "," + fixed(2 * d, 1) + "\"><title>" + escape(tip) + "</title></path>";
    }
  }
  s += "</svg>";
  return s;
}

}  // namespace bulbfarm::report
