// The image tier: two files' chosen channels through ImageBufAlgo::compare, with idiff's verdict, and the
// heat map of the difference.
#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "base/error.h"
#include "base/publish.h"
#include "compare/compare.h"

namespace bulbfarm::compare {

namespace {

using OIIO::ImageBuf;
using OIIO::ImageSpec;
using OIIO::TypeDesc;
namespace IBA = OIIO::ImageBufAlgo;

std::string join_names(const std::vector<std::string>& names) {
  std::string s;
  for (const auto& n : names) s += (s.empty() ? "" : ", ") + n;
  return s;
}

std::string size_text(const ImageSpec& spec) {
  return std::to_string(spec.width) + "x" + std::to_string(spec.height);
}

// Reads every channel of the first subimage as float, without OIIO's shared ImageCache: a long sequence
// would otherwise keep tiles of every frame it has seen.
struct Pixels {
  ImageSpec spec;
  std::vector<float> data;
};

Pixels read_pixels(const std::string& path) {
  auto in = OIIO::ImageInput::open(path);
  if (!in) throw failure("cannot read " + path + ": " + OIIO::geterror());
  Pixels p;
  p.spec = in->spec();
  p.data.resize(static_cast<size_t>(p.spec.width) * p.spec.height * p.spec.nchannels);
  if (!in->read_image(0, 0, 0, p.spec.nchannels, TypeDesc::FLOAT, p.data.data()))
    throw failure("cannot read the pixels of " + path + ": " + in->geterror());
  return p;
}

// The chosen channels, in the order asked for, as one float buffer: compare() then reports the largest
// error's channel as an index into `channels`.
ImageBuf select_channels(const Pixels& p, const std::string& path, const std::vector<std::string>& channels) {
  std::vector<int> index;
  for (const auto& name : channels) {
    const int i = p.spec.channelindex(name);
    if (i < 0)
      throw bad_input(
          "unknown channel '" + name + "' in --channels: " + path + " has " + join_names(p.spec.channelnames),
          "name channels as the file does, e.g. --channels R,G,B,A or --channels Z");
    index.push_back(i);
  }
  ImageSpec spec(p.spec.width, p.spec.height, static_cast<int>(channels.size()), TypeDesc::FLOAT);
  spec.channelnames = channels;
  ImageBuf buf(spec);
  auto* out = static_cast<float*>(buf.localpixels());
  const size_t pixels = static_cast<size_t>(p.spec.width) * p.spec.height;
  const size_t n = channels.size(), stride = p.spec.nchannels;
  for (size_t px = 0; px < pixels; ++px)
    for (size_t c = 0; c < n; ++c) out[px * n + c] = p.data[px * stride + index[c]];
  return buf;
}

// idiff's rule (OIIO 2.4 idiff.cpp): fail on more failing pixels than --fail-percent allows or a largest
// error above --hard-fail; otherwise warn on more warning pixels than --warn-percent allows.
Verdict judge(const ImageStats& s, const Thresholds& t) {
  const double pixels = static_cast<double>(s.pixels);
  if (s.over_fail > t.fail_percent / 100.0 * pixels || s.max_error > t.hard_fail) return Verdict::kFail;
  if (s.over_warn > t.warn_percent / 100.0 * pixels) return Verdict::kWarn;
  return Verdict::kPass;
}

// The per-pixel largest channel error, scaled so that the frame's largest error is the top of the colour
// map (inferno: dark is no error), with the title drawn in the corner when the frame is wide enough for
// text to leave the picture readable. The title is also the PNG's description.
void write_heat_map(const ImageBuf& a, const ImageBuf& b, double max_error, const std::string& path,
                    const std::string& title) {
  ImageBuf error = IBA::maxchan(IBA::absdiff(a, b, {}, 1), {}, 1);
  if (max_error > 0) error = IBA::mul(error, static_cast<float>(1.0 / max_error), {}, 1);
  ImageBuf heat = IBA::color_map(error, 0, "inferno", {}, 1);
  if (heat.has_error()) throw failure("cannot make the heat map " + path + ": " + heat.geterror());
  // The caption says what the top of the map is worth: without it, heat maps of two frames cannot be
  // read against each other.
  char scale[64];
  std::snprintf(scale, sizeof scale, "  (top of the map: error %.3g)", max_error);
  const std::string caption = title + scale;
  const int width = heat.spec().width;
  if (width >= 256) {
    const int size = std::clamp(width / 60, 12, 32);
    const float white[3] = {1, 1, 1};
    // No font (a machine without DejaVu) costs the caption only: the file name and description still
    // carry the title.
    if (!IBA::render_text(heat, size / 2, size + size / 2, caption, size, "DejaVuSans", white,
                          IBA::TextAlignX::Left, IBA::TextAlignY::Baseline, 1))
      (void)heat.geterror();
  }
  heat.specmod().attribute("ImageDescription", caption);
  publish_with(
      path,
      [&](const std::string& temp) {
        if (!heat.write(temp, TypeDesc::UINT8, "png"))
          throw failure("cannot write the heat map " + path + ": " + heat.geterror());
      },
      Durability::kRenamed);
}

}  // namespace

int exr_frame_attribute(const std::string& path) {
  auto in = OIIO::ImageInput::open(path);
  if (!in) throw failure("cannot read " + path + ": " + OIIO::geterror());
  return in->spec().get_int_attribute("bulbfarm:frame", -1);
}

std::vector<std::string> image_channels(const std::string& path) {
  auto in = OIIO::ImageInput::open(path);
  if (!in) throw failure("cannot read " + path + ": " + OIIO::geterror());
  return in->spec().channelnames;
}

ImageComparison compare_images(const std::string& a_path, const std::string& b_path,
                               const std::vector<std::string>& channels, const Thresholds& t,
                               const std::string& diff_png, const std::string& title) {
  const Pixels pa = read_pixels(a_path);
  const Pixels pb = read_pixels(b_path);
  ImageComparison result;
  result.a_size = size_text(pa.spec);
  result.b_size = size_text(pb.spec);
  if (pa.spec.width != pb.spec.width || pa.spec.height != pb.spec.height) {
    result.size_mismatch = true;
    result.stats.verdict = Verdict::kFail;
    return result;
  }
  const ImageBuf a = select_channels(pa, a_path, channels);
  const ImageBuf b = select_channels(pb, b_path, channels);
  // One thread per comparison: the caller compares frames in parallel.
  const IBA::CompareResults cr =
      IBA::compare(a, b, static_cast<float>(t.fail), static_cast<float>(t.warn), 0.0f, 0.0f, {}, 1);
  // OIIO 2.4 sets `error` whenever some pixel fails, too: only without failing pixels does it mean that
  // the comparison itself went wrong.
  if (cr.error && cr.nfail == 0)
    throw failure("cannot compare " + a_path + " with " + b_path + ": " + OIIO::geterror());
  ImageStats& s = result.stats;
  s.width = pa.spec.width;
  s.height = pa.spec.height;
  s.max_error = cr.maxerror;
  s.mean_error = cr.meanerror;
  s.rms_error = cr.rms_error;
  s.psnr = cr.PSNR;
  s.max_x = cr.maxx;
  s.max_y = cr.maxy;
  if (cr.maxc >= 0 && cr.maxc < static_cast<int>(channels.size())) s.max_channel = channels[cr.maxc];
  s.pixels = static_cast<uint64_t>(s.width) * s.height;
  s.over_fail = cr.nfail;
  s.over_warn = cr.nwarn;
  s.verdict = judge(s, t);
  if (!diff_png.empty() && s.verdict != Verdict::kPass) write_heat_map(a, b, s.max_error, diff_png, title);
  return result;
}

}  // namespace bulbfarm::compare
