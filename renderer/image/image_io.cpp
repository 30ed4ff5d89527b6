// Film -> EXR / PNG / pixel hash. See image_io.h for the contract; the decisions that are not obvious:
//
// - Straight to the format libraries (OpenEXR, libpng, libcrypto), not through OpenImageIO: OIIO drags
//   about 250 shared libraries into every process (most of a small render's start-up time, ~130 MB RSS).
// - No full-size copies of the film: the EXR's float channels are written from the film's planes as they
//   are, and its half channels, the PNG and the pixel hashes go through strips of rows, so memory stays
//   the film plus a few MB.
// - PNG: the Film is premultiplied and its RGB already holds the background (at alpha 0), so the default
//   PNG is the film over black, opaque: exactly the rendered picture. DisplayOptions::matte makes a cut-out
//   instead: display transforms are non-linear and PNG alpha is straight by definition, so colour is
//   un-premultiplied (where alpha > 0) before OCIO and the PNG carries the coverage as straight alpha.
// - libpng reports errors by longjmp. Every libpng call runs inside a small guarded function whose frame
//   holds only trivially destructible objects, so the jump never skips a C++ destructor; the C++ code
//   (OCIO, buffers) runs between those calls.
// - Files are written to "<dir>/.<name>.tmp-<pid>" and renamed into place: no reader sees half a file.

#include "renderer/image/image_io.h"

#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfIO.h>
#include <ImfInputFile.h>
#include <ImfIntAttribute.h>
#include <ImfOutputFile.h>
#include <ImfStandardAttributes.h>
#include <ImfStringAttribute.h>
#include <ImfThreading.h>
#include <OpenColorIO/OpenColorIO.h>
#include <fcntl.h>
#include <png.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <tbb/parallel_pipeline.h>
#include <tbb/task_arena.h>
#include <unistd.h>

#include <Imath/half.h>
#include <algorithm>
#include <atomic>
#include <bit>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <csetjmp>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <functional>
#include <future>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string_view>
#include <thread>
#include <type_traits>
#include <utility>

#include "base/error.h"
#include "base/publish.h"
#include "base/sha1.h"
#include "base/temp_path.h"
#include "renderer/image/display_lut.h"
#include "renderer/image/exr_memory.h"

namespace bulbfarm {

namespace OCIO = OCIO_NAMESPACE;
namespace fs = std::filesystem;

namespace {

// The canonical bytes are little-endian float32; on a little-endian machine that is the memory as is.
static_assert(std::endian::native == std::endian::little, "the pixel hash streams floats as stored");

// PNG zlib settings, measured on 1280x720 frames of timelines/still.json (with and without AO and shadows)
// and zoom-in.json frame 200 (CPU time of write_png; OCIO alone is ~90 ms of it): no row filter compressed
// better than every filter and libpng's adaptive choice on all three (rendered noise defeats prediction),
// and costs nothing. Level 3 compresses 3-8% better than level 1 for the same time; level 6 is another
// 7-11% smaller but doubles zlib's time, and zlib is the serial stage of write_png's pipeline.
constexpr int kPngZlibLevel = 3;
constexpr int kPngFilters = PNG_FILTER_NONE;

const char* const kWriteHint = "check that the directory exists, is writable and the disk is not full";

void check_film(const Film& film) {
  if (film.width <= 0 || film.height <= 0) throw failure("cannot write an empty film");
  const size_t n = static_cast<size_t>(film.width) * film.height;
  for (int c = 0; c < Film::kChannelCount; ++c) {
    const size_t size = film.planes[c].size();
    const bool optional = c >= Film::kBaseChannelCount && size == 0;
    if (size != n && !optional) throw failure("film planes do not match its size (internal error)");
  }
  if (film.has(Film::kInteriorPeriod) != film.has(Film::kInteriorAttraction))
    throw failure("a film has half of the interior pass (internal error)");
}

// Rows per strip when streaming the film (PNG, film hash): a strip's buffers stay around a megabyte.
constexpr int kStripRows = 32;
// EXR strips: a multiple of the 16 scanlines OpenEXR's ZIP puts in one block, so a block is compressed or
// decompressed once, and enough blocks per writePixels()/readPixels() call (four) to keep OpenEXR's
// threads busy on this project's two cores.
constexpr int kExrStripRows = 64;

// ---------------------------------------------------------------------------------------------------------
// Canonical pixels and the hash.

float through_half(float v) { return static_cast<float>(Imath::half(v)); }

bool rounds_through_half(int channel) { return channel <= Film::kA; }

// Hashes `pixels` interleaved pixels of `channels` floats each, whose first four are R, G, B, A, after
// rounding R, G, B, A through half in place (a no-op where they came from half).
void hash_canonical_strip(Sha1& sha, float* strip, size_t pixels, int channels) {
  for (size_t i = 0; i < pixels; ++i) {
    float* p = strip + i * channels;
    for (int c = Film::kR; c <= Film::kA; ++c) p[c] = through_half(p[c]);
  }
  sha.update(strip, pixels * channels * sizeof(float));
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

// ---------------------------------------------------------------------------------------------------------
// EXR.

// OpenEXR's own thread pool (de)compresses the 16-row ZIP blocks in parallel: writing a 1280x720 frame
// took 130-140 ms with two threads against 210 ms with none (when the second core was free). Sized once,
// on first use: resizing the global pool while another thread writes is not safe.
std::atomic<int> image_threads{0};

int threads_for_images() {
  const int n = image_threads.load();
  return n > 0 ? n : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

int exr_threads() {
  static const int threads = [] {
    const int n = threads_for_images();
    Imf::setGlobalThreadCount(n);
    return n;
  }();
  return threads;
}

// Writes `bytes` to `temp`, checking every step (a short write, a full disk at close).
void write_bytes(const std::string& temp, const std::string& final_path, std::string_view bytes) {
  const auto fail = [&](int err) {
    throw failure("cannot write " + final_path + ": " + std::strerror(err), kWriteHint);
  };
  std::FILE* file = std::fopen(temp.c_str(), "wbe");
  if (!file) fail(errno);
  const size_t written = std::fwrite(bytes.data(), 1, bytes.size(), file);
  const int write_errno = written == bytes.size() ? 0 : (errno ? errno : EIO);
  if (std::fclose(file) != 0 && !write_errno) fail(errno);
  if (write_errno) fail(write_errno);
}

Imf::Compression imf_compression(ExrCompression compression) {
  switch (compression) {
    case ExrCompression::kNone:
      return Imf::NO_COMPRESSION;
    case ExrCompression::kRle:
      return Imf::RLE_COMPRESSION;
    case ExrCompression::kZips:
      return Imf::ZIPS_COMPRESSION;
    case ExrCompression::kZip:
      return Imf::ZIP_COMPRESSION;
    case ExrCompression::kPiz:
      return Imf::PIZ_COMPRESSION;
    case ExrCompression::kB44a:
      return Imf::B44A_COMPRESSION;
    case ExrCompression::kDwaa:
      return Imf::DWAA_COMPRESSION;
    case ExrCompression::kDwab:
      return Imf::DWAB_COMPRESSION;
  }
  return Imf::ZIP_COMPRESSION;
}

}  // namespace

void set_exr_compression(Imf::Header& header, const ExrSettings& settings) {
  header.compression() = imf_compression(settings.compression);
  if (settings.compression == ExrCompression::kZip || settings.compression == ExrCompression::kZips)
    header.zipCompressionLevel() = settings.level > 0 ? static_cast<int>(settings.level) : kDefaultZipLevel;
  else if (settings.level > 0 &&
           (settings.compression == ExrCompression::kDwaa || settings.compression == ExrCompression::kDwab))
    header.dwaCompressionLevel() = static_cast<float>(settings.level);
}

namespace {

// The passes' channels: Z is one, N three (N.X, N.Y, N.Z), steps and iterations one each, interior two.
Pass pass_of_channel(int channel) {
  if (channel == Film::kZ) return Pass::kZ;
  if (channel <= Film::kNZ) return Pass::kN;
  if (channel >= Film::kInteriorPeriod) return Pass::kInterior;
  return channel == Film::kSteps ? Pass::kSteps : Pass::kIterations;
}

}  // namespace

int pass_channel_count(Pass pass) {
  int n = 0;
  for (int c = Film::kZ; c < Film::kChannelCount; ++c) n += pass_of_channel(c) == pass;
  return n;
}

namespace {

bool plane_exact_in_half(const Film& film, int channel) {
  const auto& plane = film.planes[channel];
  return std::all_of(plane.begin(), plane.end(), [](float v) { return through_half(v) == v; });
}

// ---------------------------------------------------------------------------------------------------------
// PNG through libpng.
//
// libpng reports an error by calling the error callback, which must not return: ours records the message
// and longjmps back into the guarded function that made the libpng call. Those functions (png_begin,
// png_rows, png_end) and the callbacks hold only trivially destructible objects, so the jump skips no
// destructor; the session they share is plain data owned by a C++ frame above them.

struct PngSession {
  png_structp png = nullptr;
  png_infop info = nullptr;
  std::FILE* file = nullptr;
  int write_errno = 0;  // errno of a failed fwrite: a more useful message than libpng's
  char message[256] = "";
  char warning[256] = "";  // libpng explains some errors in a warning just before ("Invalid IHDR data")
};
static_assert(std::is_trivially_destructible_v<PngSession>);

struct PngSettings {
  int width, height;
  int zlib_level;
  int filters;
  png_text* text;
  int text_count;
};
static_assert(std::is_trivially_destructible_v<PngSettings>);

void png_on_error(png_structp png, png_const_charp message) {
  auto* session = static_cast<PngSession*>(png_get_error_ptr(png));
  std::snprintf(session->message, sizeof session->message, "%s", message);
  png_longjmp(png, 1);
}

void png_on_warning(png_structp png, png_const_charp message) {
  auto* session = static_cast<PngSession*>(png_get_error_ptr(png));
  std::snprintf(session->warning, sizeof session->warning, "%s", message);
}

void png_on_write(png_structp png, png_bytep data, size_t size) {
  auto* session = static_cast<PngSession*>(png_get_io_ptr(png));
  if (std::fwrite(data, 1, size, session->file) != size) {
    session->write_errno = errno;
    png_error(png, "write failed");
  }
}

void png_on_flush(png_structp) {}  // the file is flushed once, by fclose

[[gnu::noinline]] bool png_begin(PngSession& s, const PngSettings& settings) {
  if (setjmp(png_jmpbuf(s.png))) return false;
  png_set_write_fn(s.png, &s, png_on_write, png_on_flush);
  png_set_IHDR(s.png, s.info, static_cast<png_uint_32>(settings.width),
               static_cast<png_uint_32>(settings.height), 8, PNG_COLOR_TYPE_RGB_ALPHA, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  // sRGB plus the gAMA (1/2.2) and cHRM fallbacks for readers that do not know the sRGB chunk.
  png_set_sRGB_gAMA_and_cHRM(s.png, s.info, PNG_sRGB_INTENT_ABSOLUTE);
  png_set_text(s.png, s.info, settings.text, settings.text_count);
  png_set_compression_level(s.png, settings.zlib_level);
  png_set_filter(s.png, PNG_FILTER_TYPE_BASE, settings.filters);
  png_write_info(s.png, s.info);
  return true;
}

[[gnu::noinline]] bool png_rows(PngSession& s, png_bytepp rows, int count) {
  if (setjmp(png_jmpbuf(s.png))) return false;
  png_write_rows(s.png, rows, static_cast<png_uint_32>(count));
  return true;
}

[[gnu::noinline]] bool png_end(PngSession& s) {
  if (setjmp(png_jmpbuf(s.png))) return false;
  png_write_end(s.png, s.info);
  return true;
}

// Owns the session's libpng structures and file; the guarded functions above only borrow them.
class PngWriter {
 public:
  PngWriter(const std::string& temp, const std::string& final_path) : final_path_(final_path) {
    s_.file = std::fopen(temp.c_str(), "wbe");
    if (!s_.file) fail_errno(errno);
    s_.png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &s_, png_on_error, png_on_warning);
    if (s_.png) s_.info = png_create_info_struct(s_.png);
    if (!s_.png || !s_.info) {
      release();  // a constructor that throws gets no destructor call
      throw failure("cannot write " + final_path_ + ": libpng is out of memory");
    }
  }
  ~PngWriter() { release(); }
  PngWriter(const PngWriter&) = delete;
  PngWriter& operator=(const PngWriter&) = delete;

  void begin(const PngSettings& settings) {
    if (!png_begin(s_, settings)) fail();
  }
  void rows(png_bytepp rows, int count) {
    if (!png_rows(s_, rows, count)) fail();
  }
  void end() {
    if (!png_end(s_)) fail();
    std::FILE* file = std::exchange(s_.file, nullptr);
    if (std::fclose(file) != 0) fail_errno(errno);
  }

 private:
  void release() {
    png_destroy_write_struct(&s_.png, s_.info ? &s_.info : nullptr);
    if (s_.file) std::fclose(std::exchange(s_.file, nullptr));
  }
  [[noreturn]] void fail() {
    if (s_.write_errno) fail_errno(s_.write_errno);
    std::string why = s_.message;
    if (*s_.warning) why += std::string(" (") + s_.warning + ")";
    throw failure("cannot write " + final_path_ + ": libpng: " + why,
                  "libpng writes at most 1000000 pixels a side; write a .exr for larger frames");
  }
  [[noreturn]] void fail_errno(int err) {
    throw failure("cannot write " + final_path_ + ": " + std::strerror(err), kWriteHint);
  }

  PngSession s_;
  std::string final_path_;
};

}  // namespace

void set_image_threads(int threads) { image_threads.store(std::max(0, threads)); }

std::string ocio_config_path() {
  if (const char* env = std::getenv("OCIO"); env && *env) return env;
  // bulbfarm runs from its build tree (there is no install step): the config is the source tree's.
  return BULBFARM_SOURCE_DIR "/config/ocio/config.ocio";
}

ExrSettings legacy_exr_settings() {
  ExrSettings legacy;
  legacy.compression = ExrCompression::kZip;
  legacy.level = 4;  // OpenEXR's default, which 0.2 used
  for (PassStorage& storage : legacy.passes) storage = PassStorage::kFloat;
  legacy.passes[static_cast<int>(Pass::kInterior)] = PassStorage::kOff;  // 0.2 had no interior pass
  return legacy;
}

bool is_lossy(ExrCompression compression) {
  return compression == ExrCompression::kB44a || compression == ExrCompression::kDwaa ||
         compression == ExrCompression::kDwab;
}

ExrLayout exr_layout(const Film& film, const ExrSettings& settings) {
  ExrLayout layout{};
  for (int c = 0; c < Film::kChannelCount; ++c) {
    if (rounds_through_half(c)) {
      layout[c] = ChannelType::kHalf;
      continue;
    }
    if (!film.has(static_cast<Film::Channel>(c))) continue;  // kOmitted: a pass this frame does not have
    switch (settings.passes[static_cast<int>(pass_of_channel(c))]) {
      case PassStorage::kOff:
        layout[c] = ChannelType::kOmitted;
        break;
      case PassStorage::kHalf:
        layout[c] = ChannelType::kHalf;
        break;
      case PassStorage::kFloat:
        layout[c] = ChannelType::kFloat;
        break;
      case PassStorage::kAuto:
        break;  // decided below, per pass
    }
  }
  // kAuto decides per pass, not per channel: N's three channels share one type.
  for (int p = 0; p < kPassCount; ++p) {
    if (settings.passes[p] != PassStorage::kAuto) continue;
    bool exact = true, present = false;
    for (int c = Film::kZ; c < Film::kChannelCount; ++c)
      if (static_cast<int>(pass_of_channel(c)) == p && film.has(static_cast<Film::Channel>(c))) {
        present = true;
        exact = exact && plane_exact_in_half(film, c);
      }
    if (!present) continue;
    for (int c = Film::kZ; c < Film::kChannelCount; ++c)
      if (static_cast<int>(pass_of_channel(c)) == p)
        layout[c] = exact ? ChannelType::kHalf : ChannelType::kFloat;
  }
  return layout;
}

namespace {

// The film an EXR was written from, to compare its decoded pixels with (write_exr, lossless methods).
struct ExpectedPixels {
  const Film& film;
  const ExrLayout& layout;
  size_t mismatches = 0;
};

// Counts the values of a decoded strip (rows from `first_row`, interleaved `stored` channels) that are not
// bit for bit the film's values as the layout stores them. Bits, not ==: inf and NaN must match too.
void compare_strip(ExpectedPixels& expected, const float* strip, size_t first_pixel, size_t pixels,
                   const std::vector<int>& stored) {
  const size_t channels = stored.size();
  for (size_t k = 0; k < channels; ++k) {
    const int c = stored[k];
    const float* plane = expected.film.planes[c].data() + first_pixel;
    const bool half = expected.layout[c] == ChannelType::kHalf;
    for (size_t i = 0; i < pixels; ++i) {
      const float want = half ? through_half(plane[i]) : plane[i];
      if (std::bit_cast<uint32_t>(want) != std::bit_cast<uint32_t>(strip[i * channels + k]))
        ++expected.mismatches;
    }
  }
}

// Pixel hash of an open EXR (see image_io.h): the stored channels of Film::kChannels, read by name as float
// into the canonical interleaved layout, one strip of rows at a time (the slices' origin is the strip's first
// pixel). `name` is for messages. With `expected`, the decoded values are also compared with its film (in the
// same pass: a second hash of the film would cost as much again).
std::string hash_exr_pixels(Imf::InputFile& in, const std::string& name, int version,
                            ExpectedPixels* expected = nullptr) {
  const Imf::Header& header = in.header();
  std::vector<int> stored;
  // Versions 1 and 2 knew only the ten base channels (a file of theirs has no others).
  const int known = version <= 2 ? Film::kBaseChannelCount : Film::kChannelCount;
  for (int c = 0; c < known; ++c) {
    if (header.channels().findChannel(Film::kChannels[c])) {
      stored.push_back(c);
    } else if (version == 1 || rounds_through_half(c)) {
      throw bad_input(name + " has no channel '" + std::string(Film::kChannels[c]) + "'",
                      version == 1 ? "its record holds a version-1 pixel hash, defined over all ten channels"
                                   : "pixel hashes are defined for EXRs with R, G, B and A");
    }
  }
  const Imath::Box2i window = header.dataWindow();
  const int64_t width = static_cast<int64_t>(window.max.x) - window.min.x + 1;
  const int height = window.max.y - window.min.y + 1;
  if (width <= 0 || height <= 0) throw bad_input(name + " has an empty data window");
  const int channels = static_cast<int>(stored.size());
  const int strip = std::min(height, kExrStripRows);
  const size_t pixel_bytes = channels * sizeof(float);
  std::vector<float> pixels(static_cast<size_t>(width) * strip * channels);
  Sha1 sha;
  for (int y0 = window.min.y; y0 <= window.max.y; y0 += strip) {
    const int count = std::min(strip, window.max.y - y0 + 1);
    Imf::FrameBuffer frame_buffer;
    for (int i = 0; i < channels; ++i)
      frame_buffer.insert(Film::kChannels[stored[i]],
                          Imf::Slice::Make(Imf::FLOAT, pixels.data() + i, Imath::V2i(window.min.x, y0), width,
                                           count, pixel_bytes, pixel_bytes * static_cast<size_t>(width)));
    in.setFrameBuffer(frame_buffer);
    in.readPixels(y0, y0 + count - 1);
    if (expected)
      compare_strip(*expected, pixels.data(), static_cast<size_t>(y0 - window.min.y) * width,
                    static_cast<size_t>(width) * count, stored);
    hash_canonical_strip(sha, pixels.data(), static_cast<size_t>(width) * count, channels);
  }
  return sha.finish(HexCase::kUpper);
}

}  // namespace

WrittenExr write_exr(const Film& film, const FrameMetadata& meta, const std::string& path,
                     const ExrSettings& settings) {
  check_film(film);
  const auto [fps_num, fps_den] = fps_as_rational(meta.fps);
  WrittenExr written;
  written.layout = exr_layout(film, settings);
  const ExrLayout& layout = written.layout;

  Imf::Header header(film.width, film.height);
  set_exr_compression(header, settings);
  for (int c = 0; c < Film::kChannelCount; ++c)
    if (layout[c] != ChannelType::kOmitted)
      header.channels().insert(Film::kChannels[c],
                               Imf::Channel(layout[c] == ChannelType::kHalf ? Imf::HALF : Imf::FLOAT));
  // Linear Rec.709 / sRGB primaries, D65 white.
  Imf::addChromaticities(header, Imf::Chromaticities(Imath::V2f(0.64f, 0.33f), Imath::V2f(0.30f, 0.60f),
                                                     Imath::V2f(0.15f, 0.06f), Imath::V2f(0.3127f, 0.3290f)));
  Imf::addFramesPerSecond(header, Imf::Rational(fps_num, static_cast<unsigned int>(fps_den)));
  header.insert("bulbfarm:frame", Imf::IntAttribute(meta.frame));
  header.insert("bulbfarm:sceneHash", Imf::StringAttribute(meta.scene_hash));
  header.insert("bulbfarm:build", Imf::StringAttribute(meta.build_fingerprint));

  // OpenEXR does not convert between a slice's type and the file's on output, so half channels go through
  // a strip of halves (rounded by Imath::half, the same rounding the pixel hash uses); float channels are
  // written straight from the film's planes.
  std::vector<int> halves;
  for (int c = 0; c < Film::kChannelCount; ++c)
    if (layout[c] == ChannelType::kHalf) halves.push_back(c);
  const size_t width = static_cast<size_t>(film.width);
  const int strip = std::min(film.height, kExrStripRows);
  const size_t half_count = halves.size();
  std::vector<Imath::half> strip_halves(width * strip * half_count);
  const size_t half_pixel = half_count * sizeof(Imath::half);
  Imf::FrameBuffer frame_buffer;
  const Imath::Box2i window = header.dataWindow();
  for (int c = 0; c < Film::kChannelCount; ++c)
    if (layout[c] == ChannelType::kFloat)
      frame_buffer.insert(Film::kChannels[c], Imf::Slice::Make(Imf::FLOAT, film.planes[c].data(), window,
                                                               sizeof(float), sizeof(float) * width));

  const int threads = exr_threads();
  // Room for the pixels uncompressed (compressed blocks are stored raw where compression would grow them)
  // plus the header and the offset table.
  size_t pixel_bytes = 0;
  for (ChannelType type : layout)
    pixel_bytes += type == ChannelType::kHalf ? 2 : type == ChannelType::kFloat ? 4 : 0;
  MemoryOStream encoded(pixel_bytes * width * film.height + 16 * film.height + 65536);
  try {
    {
      Imf::OutputFile out(encoded, header, threads);
      for (int y0 = 0; y0 < film.height; y0 += strip) {
        const int count = std::min(strip, film.height - y0);
        const size_t first = static_cast<size_t>(y0) * width, n = count * width;
        for (size_t h = 0; h < half_count; ++h) {
          const float* plane = film.planes[halves[h]].data() + first;
          for (size_t i = 0; i < n; ++i) strip_halves[i * half_count + h] = Imath::half(plane[i]);
          frame_buffer.insert(Film::kChannels[halves[h]],
                              Imf::Slice::Make(Imf::HALF, strip_halves.data() + h, Imath::V2i(0, y0),
                                               film.width, count, half_pixel, half_pixel * width));
        }
        out.setFrameBuffer(frame_buffer);
        out.writePixels(count);
      }
    }  // ~OutputFile writes the line offset table
    MemoryIStream decode(encoded.bytes());
    Imf::InputFile in(decode, threads);
    ExpectedPixels expected{film, layout};
    const bool lossless = !is_lossy(settings.compression);
    written.pixel_sha1 = hash_exr_pixels(in, path, kPixelHashVersion, lossless ? &expected : nullptr);
    // A lossless file must hold the film exactly as its layout stores it (the record describes the file,
    // and this proves the file is the render).
    if (expected.mismatches > 0)
      throw failure("the EXR encoded for " + path + " decodes to other pixels than the rendered film (" +
                    std::to_string(expected.mismatches) + " values differ)");
  } catch (const Error&) {
    throw;
  } catch (const std::exception& e) {  // Iex::BaseExc is a std::exception
    throw failure("cannot write " + path + ": " + e.what(), kWriteHint);
  }
  Sha1 seal;
  seal.update(encoded.bytes().data(), encoded.bytes().size());
  seal.update(written.pixel_sha1);
  written.seal = seal.finish(HexCase::kLower);
  publish_with(
      path,
      [&](const std::string& temp) {
        write_bytes(temp, path, {encoded.bytes().data(), encoded.bytes().size()});
      },
      Durability::kRenamed);
  return written;
}

Film read_exr_rgba(const std::string& path) {
  try {
    Imf::InputFile in(path.c_str(), exr_threads());
    const Imath::Box2i window = in.header().dataWindow();
    const int width = window.max.x - window.min.x + 1, height = window.max.y - window.min.y + 1;
    if (width <= 0 || height <= 0) throw bad_input(path + " has an empty data window");
    Film film(width, height);
    Imf::FrameBuffer frame_buffer;
    for (int c = Film::kR; c <= Film::kA; ++c) {
      if (!in.header().channels().findChannel(Film::kChannels[c]))
        throw bad_input(path + " has no channel '" + std::string(Film::kChannels[c]) + "'");
      frame_buffer.insert(Film::kChannels[c], Imf::Slice::Make(Imf::FLOAT, film.planes[c].data(), window,
                                                               sizeof(float), sizeof(float) * width));
    }
    in.setFrameBuffer(frame_buffer);
    in.readPixels(window.min.y, window.max.y);
    return film;
  } catch (const Error&) {
    throw;
  } catch (const std::exception& e) {
    throw failure("cannot read " + path + ": " + e.what());
  }
}

namespace {

// scene_linear -> the display and view asked for, on the CPU.
struct DisplayProcessor {
  std::string config_path;
  ResolvedDisplay target;
  OCIO::ConstProcessorRcPtr processor;
  OCIO::ConstCPUProcessorRcPtr cpu;
};

// The processor's tables, baked once per process for each config, display and view (a job's frames share
// them), or loaded from `cache_dir`; null where the tables' self-check found them too far from the processor.
// A cache file that cannot be written costs the next process a bake, nothing else: it is never an error.
std::shared_ptr<const DisplayLut> display_lut(const DisplayProcessor& p, const std::string& cache_dir) {
  static std::mutex mutex;
  static std::map<std::string, std::shared_ptr<const DisplayLut>> cache;
  const std::string id = p.processor->getCacheID();
  std::lock_guard lock(mutex);
  auto [it, inserted] = cache.try_emplace(id);
  if (!inserted) return it->second;
  const std::string file =
      cache_dir.empty() ? ""
                        : cache_dir + "/display-" + sha1_digest(id, HexCase::kLower).substr(0, 16) + ".lut";
  std::optional<DisplayLut> lut;
  if (!file.empty()) {
    // Mapped, not read: 11 MB copied once (into the tables), not three times.
    const int fd = ::open(file.c_str(), O_RDONLY | O_CLOEXEC);
    struct stat st {};
    if (fd >= 0 && ::fstat(fd, &st) == 0 && st.st_size > 0) {
      void* map = ::mmap(nullptr, static_cast<size_t>(st.st_size), PROT_READ, MAP_PRIVATE, fd, 0);
      if (map != MAP_FAILED) {
        lut = DisplayLut::deserialize({static_cast<const char*>(map), static_cast<size_t>(st.st_size)},
                                      p.processor);
        ::munmap(map, static_cast<size_t>(st.st_size));
      }
    }
    if (fd >= 0) ::close(fd);
  }
  if (!lut) {
    try {
      lut = DisplayLut::bake(p.processor);
    } catch (const OCIO::Exception&) {
      return nullptr;  // a chain OCIO cannot evaluate in parts: the exact processor it is
    }
    if (!file.empty()) {
      try {
        std::error_code ec;
        fs::create_directories(cache_dir, ec);
        const std::string bytes = lut->serialize();
        publish_bytes(file, bytes, Durability::kRenamed);
      } catch (const Error&) {
      }
    }
  }
  if (lut->checked_error() <= DisplayLut::kMaxCheckedError)
    it->second = std::make_shared<const DisplayLut>(std::move(*lut));
  return it->second;
}

DisplayProcessor display_processor(const DisplayOptions& display) {
  DisplayProcessor p;
  p.config_path = ocio_config_path();
  const OCIO::ConstConfigRcPtr config = load_config(p.config_path);
  p.target = resolve_display(*config, display, p.config_path);
  try {
    auto transform = OCIO::DisplayViewTransform::Create();
    transform->setSrc(OCIO::ROLE_SCENE_LINEAR);
    transform->setDisplay(p.target.display.c_str());
    transform->setView(p.target.view.c_str());
    p.processor = config->getProcessor(transform);
    p.cpu = p.processor->getDefaultCPUProcessor();
  } catch (const OCIO::Exception& e) {
    throw failure("OCIO config " + p.config_path + " cannot convert scene_linear to display '" +
                      p.target.display + "' view '" + p.target.view + "': " + e.what(),
                  config_hint(p.config_path));
  }
  return p;
}

// The RGBA8 bytes of `n` pixels of `film` from pixel `first` on, as write_png stores them; `rgba` is
// scratch for 4n floats. `what` names the file for errors.
void to_display_codes(const Film& film, const DisplayOptions& display, const DisplayProcessor& processor,
                      const DisplayLut* lut, size_t first, size_t n, float* rgba, uint8_t* bytes,
                      const std::string& what) {
  // Over black: the premultiplied colour as is. Matte: straight colour (the transform is non-linear).
  for (size_t i = 0; i < n; ++i) {
    const float coverage = film.planes[Film::kA][first + i];
    const float alpha = display.matte ? std::clamp(coverage, 0.0f, 1.0f) : 1.0f;
    const float scale = display.matte && coverage > 0.0f ? 1.0f / coverage : 1.0f;
    for (int c = 0; c < 3; ++c) rgba[i * 4 + c] = film.planes[c][first + i] * scale;
    rgba[i * 4 + 3] = alpha;
    bytes[i * 4 + 3] = to_8bit(alpha);  // as given, whatever the processor does to the fourth channel
  }
  try {
    if (lut) {
      lut->apply(rgba, n, bytes);
    } else {
      OCIO::PackedImageDesc desc(rgba, static_cast<long>(n), 1, 4);
      processor.cpu->apply(desc);
      for (size_t i = 0; i < n; ++i)
        for (int c = 0; c < 3; ++c) bytes[i * 4 + c] = to_8bit(rgba[i * 4 + c]);
    }
  } catch (const OCIO::Exception& e) {  // one error type leaves this module
    throw failure("OCIO could not convert the pixels for " + what + ": " + e.what(),
                  config_hint(processor.config_path));
  }
}

}  // namespace

void check_display(const DisplayOptions& display) { display_processor(display); }

std::vector<uint8_t> display_codes(const Film& film, const DisplayOptions& display) {
  check_film(film);
  const DisplayProcessor processor = display_processor(display);
  const std::shared_ptr<const DisplayLut> lut =
      display.exact ? nullptr : display_lut(processor, display.lut_cache);
  const size_t n = static_cast<size_t>(film.width) * film.height;
  std::vector<uint8_t> bytes(n * 4);
  const size_t strip = static_cast<size_t>(film.width) * kStripRows;
  std::vector<float> rgba(strip * 4);
  for (size_t first = 0; first < n; first += strip)
    to_display_codes(film, display, processor, lut.get(), first, std::min(strip, n - first), rgba.data(),
                     bytes.data() + first * 4, "the display codes");
  return bytes;
}

std::string display_lut_description(const DisplayOptions& display) {
  const std::shared_ptr<const DisplayLut> lut = display_lut(display_processor(display), display.lut_cache);
  return lut ? lut->describe() : "none: the tables' self-check failed, the exact processor is used";
}

std::vector<float> display_rgb(const Film& film, const DisplayOptions& display) {
  check_film(film);
  const DisplayProcessor p = display_processor(display);
  const size_t n = static_cast<size_t>(film.width) * film.height;
  std::vector<float> rgb(n * 3);
  for (size_t i = 0; i < n; ++i)
    for (int c = 0; c < 3; ++c) rgb[i * 3 + c] = film.planes[c][i];
  OCIO::PackedImageDesc desc(rgb.data(), film.width, film.height, 3);
  try {
    p.cpu->apply(desc);
  } catch (const OCIO::Exception& e) {
    throw failure(std::string("OCIO could not convert the pixels: ") + e.what(), config_hint(p.config_path));
  }
  for (float& v : rgb) v = std::clamp(v, 0.0f, 1.0f);
  return rgb;
}

void write_png(const Film& film, const DisplayOptions& display, const std::string& path) {
  check_film(film);
  const DisplayProcessor processor = display_processor(display);
  const ResolvedDisplay& target = processor.target;
  const std::shared_ptr<const DisplayLut> lut =
      display.exact ? nullptr : display_lut(processor, display.lut_cache);

  // libpng copies the text into its own structures; png_text's fields are not const-qualified.
  std::string keys[2] = {"bulbfarm:display", "bulbfarm:view"};
  std::string values[2] = {target.display, target.view};
  png_text text[2] = {};
  for (int i = 0; i < 2; ++i) {
    text[i].compression = PNG_TEXT_COMPRESSION_NONE;
    text[i].key = keys[i].data();
    text[i].text = values[i].data();
    text[i].text_length = values[i].size();
  }
  const PngSettings settings{film.width, film.height, kPngZlibLevel, kPngFilters, text, 2};

  const size_t width = static_cast<size_t>(film.width);
  // A pipeline over strips of rows: the OCIO transform (most of the time) runs on several strips at once
  // while libpng compresses the finished ones in order. The ring holds one buffer per token in flight:
  // strip k reuses the buffer of strip k - tokens, which has left the pipeline before k can enter it,
  // because tokens are returned in order by the last (serial, in-order) stage.
  struct Strip {
    std::vector<float> rgba;
    std::vector<uint8_t> bytes;
    std::vector<png_bytep> rows;
    int y0 = 0, count = 0;
  };
  const int strip = std::min(film.height, kStripRows);
  const int strips = (film.height + strip - 1) / strip;
  const int tokens = std::clamp(2 * threads_for_images(), 1, strips);
  std::vector<Strip> ring(tokens);
  for (Strip& st : ring) {
    st.rgba.resize(width * strip * 4);
    st.bytes.resize(width * strip * 4);
    for (int r = 0; r < strip; ++r) st.rows.push_back(st.bytes.data() + r * width * 4);
  }

  const auto convert = [&](Strip* st) {
    to_display_codes(film, display, processor, lut.get(), static_cast<size_t>(st->y0) * width,
                     st->count * width, st->rgba.data(), st->bytes.data(), path);
    return st;
  };

  publish_with(
      path,
      [&](const std::string& temp) {
        PngWriter png(temp, path);
        png.begin(settings);
        int next = 0;
        const auto take_strip = [&](tbb::flow_control& control) -> Strip* {
          if (next == strips) {
            control.stop();
            return nullptr;
          }
          Strip* st = &ring[next % tokens];
          st->y0 = next * strip;
          st->count = std::min(strip, film.height - st->y0);
          ++next;
          return st;
        };
        const auto compress = [&](Strip* st) { png.rows(st->rows.data(), st->count); };
        tbb::task_arena arena(threads_for_images());
        arena.execute([&] {
          tbb::parallel_pipeline(
              tokens, tbb::make_filter<void, Strip*>(tbb::filter_mode::serial_in_order, take_strip) &
                          tbb::make_filter<Strip*, Strip*>(tbb::filter_mode::parallel, convert) &
                          tbb::make_filter<Strip*, void>(tbb::filter_mode::serial_in_order, compress));
        });
        png.end();
      },
      Durability::kRenamed);
}

std::string image_extension(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext;
}

std::string write_image(const Film& film, const FrameMetadata& meta, const DisplayOptions& display,
                        const std::string& path, const ExrSettings& exr) {
  const std::string ext = image_extension(path);
  if (ext == ".exr") return write_exr(film, meta, path, exr).pixel_sha1;
  if (ext == ".png") {
    // The film's hash (37 MB of SHA-1 at 720p) on a thread of its own while the PNG is written: its zlib
    // stage is serial, so a second core would otherwise idle through most of it.
    if (threads_for_images() < 2) {
      write_png(film, display, path);
      return film_pixel_hash(film);
    }
    std::future<std::string> hash = std::async(std::launch::async, [&] { return film_pixel_hash(film); });
    try {
      write_png(film, display, path);
    } catch (...) {
      hash.wait();  // it reads the film, which the caller may free once this returns
      throw;
    }
    return hash.get();
  }
  throw bad_input(
      "cannot write '" + path + "': unsupported image type '" + ext + "'",
      "use a .exr file (scene-linear, with passes) or a .png file (display-referred, 8-bit sRGB)");
}

std::string film_pixel_hash(const Film& film) {
  return film_pixel_hash(film, exr_layout(film, legacy_exr_settings()));
}

std::string film_pixel_hash(const Film& film, const ExrLayout& layout) {
  check_film(film);
  std::vector<int> stored;
  for (int c = 0; c < Film::kChannelCount; ++c)
    if (layout[c] != ChannelType::kOmitted || rounds_through_half(c)) stored.push_back(c);
  const int channels = static_cast<int>(stored.size());
  const size_t width = static_cast<size_t>(film.width);
  const int strip = std::min(film.height, kStripRows);
  std::vector<float> pixels(width * strip * channels);
  Sha1 sha;
  for (int y0 = 0; y0 < film.height; y0 += strip) {
    const size_t first = static_cast<size_t>(y0) * width;
    const size_t n = std::min(strip, film.height - y0) * width;
    for (int i = 0; i < channels; ++i) {
      const float* plane = film.planes[stored[i]].data() + first;
      float* out = pixels.data() + i;
      if (layout[stored[i]] == ChannelType::kHalf)
        for (size_t k = 0; k < n; ++k) out[k * channels] = through_half(plane[k]);
      else
        for (size_t k = 0; k < n; ++k) out[k * channels] = plane[k];
    }
    hash_canonical_strip(sha, pixels.data(), n, channels);
  }
  return sha.finish(HexCase::kUpper);
}

std::string exr_seal(const std::string& path, const std::string& pixel_sha1) {
  std::FILE* file = std::fopen(path.c_str(), "rbe");
  if (!file) throw failure("cannot read " + path + ": " + std::strerror(errno));
  Sha1 seal;
  std::vector<char> buffer(1 << 20);
  size_t n;
  while ((n = std::fread(buffer.data(), 1, buffer.size(), file)) > 0) seal.update(buffer.data(), n);
  const bool failed = std::ferror(file) != 0;
  std::fclose(file);
  if (failed) throw failure("cannot read " + path);
  seal.update(pixel_sha1);
  return seal.finish(HexCase::kLower);
}

std::string exr_pixel_hash(const std::string& path, int version) {
  try {
    Imf::InputFile in(path.c_str(), exr_threads());
    return hash_exr_pixels(in, path, version);
  } catch (const Error&) {
    throw;
  } catch (const std::exception& e) {  // Iex::BaseExc is a std::exception
    throw failure("cannot read " + path + ": " + e.what());
  }
}

}  // namespace bulbfarm
