// Film -> EXR / PNG / pixel hash. See image_io.h for the contract; the decisions that are not obvious:
//
// - Canonical pixels (what the hash covers): all ten Film channels, in Film::kChannels order, as float, with
//   R,G,B,A rounded through half exactly as the EXR stores them. film_pixel_hash and exr_pixel_hash both
//   build this form (the EXR side reorders channels by name, since OpenEXR stores them sorted), then hash it
//   with OIIO's computePixelHashSHA1 at a fixed block size; the result does not depend on the thread count.
// - PNG: the Film is premultiplied and its RGB already holds the background (at alpha 0), so the default
//   PNG is the film over black, opaque: exactly the rendered picture. DisplayOptions::matte makes a cut-out
//   instead: display transforms are non-linear and PNG alpha is straight by definition, so colour is
//   un-premultiplied (where alpha > 0) before OCIO and the PNG carries the coverage as straight alpha.
// - Files are written to "<dir>/.<name>.tmp-<pid>" and renamed into place: no reader sees half a file.

#include "renderer/image/image_io.h"

#include <OpenColorIO/OpenColorIO.h>
#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <OpenImageIO/imageio.h>
#include <unistd.h>

#include <Imath/half.h>
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <map>
#include <mutex>

#include "renderer/core/error.h"

namespace bulbfarm {

namespace OCIO = OCIO_NAMESPACE;
namespace fs = std::filesystem;

namespace {

constexpr int kHashBlockRows = 64;  // part of the hash definition: never change it

void check_film(const Film& film) {
  if (film.width <= 0 || film.height <= 0) throw failure("cannot write an empty film");
  const size_t n = static_cast<size_t>(film.width) * film.height;
  for (const auto& plane : film.planes)
    if (plane.size() != n) throw failure("film planes do not match its size (internal error)");
}

// ---------------------------------------------------------------------------------------------------------
// Atomic publication.

std::string temp_path_for(const std::string& path) {
  const fs::path p(path);
  const fs::path dir = p.parent_path().empty() ? fs::path(".") : p.parent_path();
  std::string name = ".";  // appended, not "." + ...: GCC 12 gives a false -Wrestrict for the latter
  name += p.filename().string();
  name += ".tmp-" + std::to_string(::getpid());
  return (dir / name).string();
}

// Runs write(temp) and renames the temp file onto `path`; on any failure the temp file is removed.
void publish_atomically(const std::string& path, const std::function<void(const std::string&)>& write) {
  if (fs::path(path).filename().empty()) throw bad_input("output path '" + path + "' has no file name");
  const std::string temp = temp_path_for(path);
  try {
    write(temp);
    std::error_code ec;
    fs::rename(temp, path, ec);
    if (ec)
      throw failure("cannot write " + path + ": " + ec.message(), "check that the path is not a directory");
  } catch (...) {
    std::error_code ignored;
    fs::remove(temp, ignored);
    throw;
  }
}

// One OIIO ImageOutput session; every failure names the final path and carries OIIO's own message.
void write_with_oiio(const char* format, const std::string& temp, const std::string& final_path,
                     const OIIO::ImageSpec& spec, OIIO::TypeDesc pixel_type, const void* pixels) {
  const std::string hint = "check that the directory exists, is writable and the disk is not full";
  auto out = OIIO::ImageOutput::create(format);
  if (!out)
    throw failure("cannot write " + final_path + ": no OIIO " + format + " writer: " + OIIO::geterror());
  if (!out->open(temp, spec)) throw failure("cannot write " + final_path + ": " + out->geterror(), hint);
  if (!out->write_image(pixel_type, pixels)) {
    const std::string why = out->geterror();
    out->close();
    throw failure("cannot write " + final_path + ": " + why, hint);
  }
  if (!out->close()) throw failure("cannot write " + final_path + ": " + out->geterror(), hint);
}

// ---------------------------------------------------------------------------------------------------------
// Canonical pixels and the hash.

float through_half(float v) {
  return static_cast<float>(Imath::half(v));
}

bool rounds_through_half(int channel) {
  return channel <= Film::kA;
}

// planes[c] gives channel c (Film order) of pixel i at planes[c][i].
std::string hash_canonical(int width, int height, const std::function<float(int channel, size_t i)>& value) {
  const size_t n = static_cast<size_t>(width) * height;
  std::vector<float> pixels(n * Film::kChannelCount);
  for (size_t i = 0; i < n; ++i)
    for (int c = 0; c < Film::kChannelCount; ++c) {
      const float v = value(c, i);
      pixels[i * Film::kChannelCount + c] = rounds_through_half(c) ? through_half(v) : v;
    }
  OIIO::ImageSpec spec(width, height, Film::kChannelCount, OIIO::TypeDesc::FLOAT);
  OIIO::ImageBuf buf(spec, pixels.data());
  return OIIO::ImageBufAlgo::computePixelHashSHA1(buf, "", OIIO::ROI::All(), kHashBlockRows, 0);
}

// ---------------------------------------------------------------------------------------------------------
// EXR attributes.

// EXR stores the frame rate as a rational: integers as N/1, NTSC rates (23.976, 29.97, ...) as N*1000/1001,
// anything else as the nearest fraction with a denominator up to 1000.
std::pair<int, int> fps_as_rational(double fps) {
  if (!(fps > 0) || !std::isfinite(fps) || fps > 1e6)
    throw bad_input("frame rate " + std::to_string(fps) + " is not a positive number");
  if (std::abs(fps - std::round(fps)) < 1e-6) return {static_cast<int>(std::lround(fps)), 1};
  const double ntsc = fps * 1001.0 / 1000.0;
  if (std::abs(ntsc - std::round(ntsc)) < 1e-3) return {static_cast<int>(std::lround(ntsc)) * 1000, 1001};
  long h0 = 0, h1 = 1, k0 = 1, k1 = 0;
  double x = fps;
  for (int i = 0; i < 32; ++i) {
    const long a = static_cast<long>(std::floor(x));
    const long h2 = a * h1 + h0, k2 = a * k1 + k0;
    if (k2 > 1000) break;
    h0 = h1, h1 = h2, k0 = k1, k1 = k2;
    const double frac = x - static_cast<double>(a);
    if (frac < 1e-9) break;
    x = 1.0 / frac;
  }
  return {static_cast<int>(h1), static_cast<int>(k1)};
}

// ---------------------------------------------------------------------------------------------------------
// OCIO.

std::string config_hint(const std::string& path) {
  return "check it with `ociocheck --iconfig " + path +
         "`; set $OCIO to a valid config, or unset it to use the project's config/ocio/config.ocio";
}

// Configs are loaded once per path (frames of a job reuse them); OCIO configs are safe to share read-only.
OCIO::ConstConfigRcPtr load_config(const std::string& path) {
  static std::mutex mutex;
  static std::map<std::string, OCIO::ConstConfigRcPtr> cache;
  std::lock_guard lock(mutex);
  if (auto it = cache.find(path); it != cache.end()) return it->second;
  std::error_code ec;
  if (!fs::is_regular_file(path, ec))
    throw failure("OCIO config " + path + " does not exist", config_hint(path));
  try {
    OCIO::ConstConfigRcPtr config = OCIO::Config::CreateFromFile(path.c_str());
    config->validate();
    cache.emplace(path, config);
    return config;
  } catch (const OCIO::Exception& e) {
    throw failure("cannot use OCIO config " + path + ": " + e.what(), config_hint(path));
  }
}

std::string join(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + ("'" + n + "'");
  return out;
}

struct ResolvedDisplay {
  std::string display, view;
};

ResolvedDisplay resolve_display(const OCIO::Config& config, const DisplayOptions& options,
                                const std::string& config_path) {
  std::vector<std::string> displays;
  for (int i = 0; i < config.getNumDisplays(); ++i) displays.emplace_back(config.getDisplay(i));
  ResolvedDisplay r;
  r.display = options.display.empty() ? config.getDefaultDisplay() : options.display;
  if (std::find(displays.begin(), displays.end(), r.display) == displays.end())
    throw bad_input("unknown display '" + r.display + "' in OCIO config " + config_path,
                    "available displays: " + join(displays));
  std::vector<std::string> views;
  for (int i = 0; i < config.getNumViews(r.display.c_str()); ++i)
    views.emplace_back(config.getView(r.display.c_str(), i));
  r.view = options.view.empty() ? config.getDefaultView(r.display.c_str()) : options.view;
  if (std::find(views.begin(), views.end(), r.view) == views.end())
    throw bad_input(
        "unknown view '" + r.view + "' for display '" + r.display + "' in OCIO config " + config_path,
        "available views: " + join(views));
  return r;
}

std::string lower_extension(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext;
}

uint8_t to_8bit(float v) {
  if (!(v > 0.0f)) return 0;  // also NaN
  if (v >= 1.0f) return 255;
  return static_cast<uint8_t>(std::lround(v * 255.0f));
}

}  // namespace

std::string ocio_config_path() {
  if (const char* env = std::getenv("OCIO"); env && *env) return env;
  // An installed bulbfarm (<prefix>/bin/bulbfarm) finds its config in <prefix>/share/bulbfarm/ocio.
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path installed =
        exe.parent_path().parent_path() / "share" / "bulbfarm" / "ocio" / "config.ocio";
    if (fs::is_regular_file(installed, ec)) return installed.string();
  }
  return BULBFARM_SOURCE_DIR "/config/ocio/config.ocio";
}

void write_exr(const Film& film, const FrameMetadata& meta, const std::string& path) {
  check_film(film);
  const auto [fps_num, fps_den] = fps_as_rational(meta.fps);

  OIIO::ImageSpec spec(film.width, film.height, Film::kChannelCount, OIIO::TypeDesc::FLOAT);
  spec.channelnames.assign(std::begin(Film::kChannels), std::end(Film::kChannels));
  spec.channelformats.resize(Film::kChannelCount, OIIO::TypeDesc::FLOAT);
  for (int c = 0; c < Film::kChannelCount; ++c)
    if (rounds_through_half(c)) spec.channelformats[c] = OIIO::TypeDesc::HALF;
  spec.alpha_channel = Film::kA;
  spec.z_channel = Film::kZ;
  spec.attribute("compression", "zip");
  // Linear Rec.709 / sRGB primaries, D65 white: red, green, blue, white (x, y).
  const float chromaticities[8] = {0.64f, 0.33f, 0.30f, 0.60f, 0.15f, 0.06f, 0.3127f, 0.3290f};
  spec.attribute("chromaticities", OIIO::TypeDesc(OIIO::TypeDesc::FLOAT, 8), chromaticities);
  const int fps[2] = {fps_num, fps_den};
  spec.attribute("framesPerSecond", OIIO::TypeRational, fps);
  spec.attribute("bulbfarm:frame", meta.frame);
  spec.attribute("bulbfarm:sceneHash", meta.scene_hash);
  spec.attribute("bulbfarm:build", meta.build_fingerprint);

  const size_t n = static_cast<size_t>(film.width) * film.height;
  std::vector<float> interleaved(n * Film::kChannelCount);
  for (size_t i = 0; i < n; ++i)
    for (int c = 0; c < Film::kChannelCount; ++c)
      interleaved[i * Film::kChannelCount + c] = film.planes[c][i];

  publish_atomically(path, [&](const std::string& temp) {
    write_with_oiio("openexr", temp, path, spec, OIIO::TypeDesc::FLOAT, interleaved.data());
  });
}

void write_png(const Film& film, const DisplayOptions& display, const std::string& path) {
  check_film(film);
  const std::string config_path = ocio_config_path();
  const OCIO::ConstConfigRcPtr config = load_config(config_path);
  const ResolvedDisplay target = resolve_display(*config, display, config_path);

  OCIO::ConstCPUProcessorRcPtr cpu;
  try {
    auto transform = OCIO::DisplayViewTransform::Create();
    transform->setSrc(OCIO::ROLE_SCENE_LINEAR);
    transform->setDisplay(target.display.c_str());
    transform->setView(target.view.c_str());
    cpu = config->getProcessor(transform)->getDefaultCPUProcessor();
  } catch (const OCIO::Exception& e) {
    throw failure("OCIO config " + config_path + " cannot convert scene_linear to display '" +
                      target.display + "' view '" + target.view + "': " + e.what(),
                  config_hint(config_path));
  }

  // Over black: the premultiplied colour as is. Matte: straight colour (the transform is non-linear).
  const size_t n = static_cast<size_t>(film.width) * film.height;
  std::vector<float> rgba(n * 4);
  std::vector<uint8_t> bytes(n * 4);
  for (size_t i = 0; i < n; ++i) {
    const float coverage = film.planes[Film::kA][i];
    const float alpha = display.matte ? std::clamp(coverage, 0.0f, 1.0f) : 1.0f;
    const float scale = display.matte && coverage > 0.0f ? 1.0f / coverage : 1.0f;
    for (int c = 0; c < 3; ++c) rgba[i * 4 + c] = film.planes[c][i] * scale;
    rgba[i * 4 + 3] = alpha;
    bytes[i * 4 + 3] = to_8bit(alpha);
  }
  OCIO::PackedImageDesc desc(rgba.data(), film.width, film.height, 4);
  cpu->apply(desc);
  for (size_t i = 0; i < n; ++i)
    for (int c = 0; c < 3; ++c) bytes[i * 4 + c] = to_8bit(rgba[i * 4 + c]);

  OIIO::ImageSpec spec(film.width, film.height, 4, OIIO::TypeDesc::UINT8);
  spec.channelnames = {"R", "G", "B", "A"};
  spec.alpha_channel = 3;
  // Tag the file sRGB (an sRGB chunk); without this OIIO writes gamma 1.0.
  spec.attribute("oiio:ColorSpace", "sRGB");
  // Our alpha is already straight: stop OIIO from un-premultiplying a second time.
  spec.attribute("oiio:UnassociatedAlpha", 1);
  spec.attribute("bulbfarm:display", target.display);
  spec.attribute("bulbfarm:view", target.view);

  publish_atomically(path, [&](const std::string& temp) {
    write_with_oiio("png", temp, path, spec, OIIO::TypeDesc::UINT8, bytes.data());
  });
}

void write_image(const Film& film, const FrameMetadata& meta, const DisplayOptions& display,
                 const std::string& path) {
  const std::string ext = lower_extension(path);
  if (ext == ".exr") return write_exr(film, meta, path);
  if (ext == ".png") return write_png(film, display, path);
  throw bad_input("cannot write '" + path + "': unsupported image type '" + ext + "'",
                  "use a .exr file (scene-linear, all passes) or a .png file (display-referred, 8-bit sRGB)");
}

std::string film_pixel_hash(const Film& film) {
  check_film(film);
  return hash_canonical(film.width, film.height, [&](int c, size_t i) { return film.planes[c][i]; });
}

std::string exr_pixel_hash(const std::string& path) {
  auto in = OIIO::ImageInput::open(path);
  if (!in) throw failure("cannot read " + path + ": " + OIIO::geterror());
  const OIIO::ImageSpec& spec = in->spec();
  int source_channel[Film::kChannelCount];
  for (int c = 0; c < Film::kChannelCount; ++c) {
    source_channel[c] = spec.channelindex(Film::kChannels[c]);
    if (source_channel[c] < 0)
      throw bad_input(path + " has no channel '" + std::string(Film::kChannels[c]) + "'",
                      "pixel hashes are defined for EXRs written by bulbfarm");
  }
  const int nchannels = spec.nchannels;
  const size_t n = static_cast<size_t>(spec.width) * spec.height;
  std::vector<float> pixels(n * nchannels);
  if (!in->read_image(0, 0, 0, nchannels, OIIO::TypeDesc::FLOAT, pixels.data()))
    throw failure("cannot read " + path + ": " + in->geterror());
  in->close();
  return hash_canonical(spec.width, spec.height,
                        [&](int c, size_t i) { return pixels[i * nchannels + source_channel[c]]; });
}

}  // namespace bulbfarm
