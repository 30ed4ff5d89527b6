#include "report/thumbnail.h"

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>

#include "base/error.h"
#include "base/publish.h"

namespace bulbfarm::report {

std::string make_thumbnail(const std::string& png_path, const std::string& jpg_path, int width) {
  OIIO::ImageBuf src(png_path);
  if (!src.read(0, 0, true, OIIO::TypeDesc::FLOAT)) return "cannot read " + png_path + ": " + src.geterror();
  const OIIO::ImageSpec& spec = src.spec();
  if (spec.width <= 0 || spec.height <= 0 || spec.nchannels < 1) return png_path + " has no pixels";
  const int w = std::min(width, spec.width);
  const int h = std::max(1, static_cast<int>(static_cast<long long>(spec.height) * w / spec.width));
  // JPEG has no alpha: keep the colour channels (a grey PNG becomes grey RGB).
  const int rgb[3] = {0, spec.nchannels >= 3 ? 1 : 0, spec.nchannels >= 3 ? 2 : 0};
  const OIIO::ImageBuf colour = OIIO::ImageBufAlgo::channels(src, 3, rgb);
  // Blackman-Harris: a smooth filter as wide as the scale needs (resize widens it when shrinking), so
  // the bulb's fine detail averages instead of aliasing into moire the way point sampling does.
  const OIIO::ImageBuf small =
      OIIO::ImageBufAlgo::resize(colour, "blackman-harris", 0, OIIO::ROI(0, w, 0, h, 0, 1, 0, 3));
  if (small.has_error()) return "cannot resize " + png_path + ": " + small.geterror();
  OIIO::ImageBuf out = small;
  out.specmod().attribute("Compression", "jpeg:88");
  try {
    publish_with(
        jpg_path,
        [&](const std::string& temp) {
          if (!out.write(temp, OIIO::TypeDesc::UINT8, "jpeg"))
            throw failure("cannot write " + jpg_path + ": " + out.geterror());
        },
        Durability::kRenamed);
  } catch (const Error& e) {
    return e.what();
  }
  return {};
}

}  // namespace bulbfarm::report
