// Film -> EXR / PNG / pixel hash, checked with the real libraries and tools (OIIO, OCIO, exrheader,
// ociocheck). OpenImageIO is linked here only, as a reader independent of the code under test.
#include "renderer/image/image_io.h"

#include <gtest/gtest.h>

#include <OpenColorIO/OpenColorIO.h>
#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <OpenImageIO/imageio.h>

#include <Imath/half.h>
#include <array>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <map>
#include <optional>

#include "base/error.h"
#include "base/sha1.h"
#include "tests/support/test_support.h"

namespace bulbfarm {
namespace {

namespace fs = std::filesystem;
namespace OCIO = OCIO_NAMESPACE;
using test::TempDir;

const std::string kProjectConfig = BULBFARM_SOURCE_DIR "/config/ocio/config.ocio";
// The tests use the project config unless they set $OCIO themselves, whatever the caller's environment says.
const bool kOcioUnset = (unsetenv("OCIO"), true);

// Sets an environment variable for one test and puts the old value back.
class ScopedEnv {
 public:
  ScopedEnv(const char* name, const std::optional<std::string>& value) : name_(name) {
    if (const char* old = std::getenv(name)) old_ = old;
    if (value)
      setenv(name, value->c_str(), 1);
    else
      unsetenv(name);
  }
  ~ScopedEnv() {
    if (old_)
      setenv(name_, old_->c_str(), 1);
    else
      unsetenv(name_);
  }

 private:
  const char* name_;
  std::optional<std::string> old_;
};

// Every channel distinct and position-dependent, so a swapped or shifted channel is caught.
Film patterned_film(int w = 64, int h = 36) {
  Film film(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const float a = (x + y) % 5 == 0 ? 0.0f : 0.25f + 0.75f * x / (w - 1);
      film.at(Film::kR, x, y) = 0.9f * a * x / w;
      film.at(Film::kG, x, y) = 0.5f * a * y / h;
      film.at(Film::kB, x, y) = 0.1f * a;
      film.at(Film::kA, x, y) = a;
      film.at(Film::kZ, x, y) = a > 0 ? 1.0f + 0.01f * (x + w * y) : std::numeric_limits<float>::infinity();
      film.at(Film::kNX, x, y) = a > 0 ? std::cos(0.1f * x) : 0.0f;
      film.at(Film::kNY, x, y) = a > 0 ? std::sin(0.1f * x) : 0.0f;
      film.at(Film::kNZ, x, y) = a > 0 ? -0.3f + 0.001f * y : 0.0f;
      film.at(Film::kSteps, x, y) = static_cast<float>(3 * x + y);
      film.at(Film::kIterations, x, y) = static_cast<float>(100000 + 7 * x * y);  // beyond half's range
    }
  return film;
}

// Values that stress the half rounding: negative, above 1, above half's max (becomes inf), tiny (denormal
// or flushed), exact ties between two halves, infinities in Z.
Film awkward_film() {
  Film film = patterned_film(17, 9);  // odd sizes: no row or block alignment luck
  const float awkward[] = {
      -0.75f,    3.5f,  70000.0f, -1e-7f,   1e-9f,   1.0f + 1.0f / 2048.0f, 1.0f + 3.0f / 2048.0f,
      0.333333f, 1e30f, -0.0f,    65504.0f, 65519.0f};
  int k = 0;
  for (int y = 0; y < film.height; ++y)
    for (int x = 0; x < film.width; ++x, ++k) {
      for (int c = Film::kR; c <= Film::kA; ++c) film.at(Film::Channel(c), x, y) = awkward[(k + c) % 12];
      film.at(Film::kZ, x, y) = k % 3 == 0 ? std::numeric_limits<float>::infinity() : 1e-3f * k - 0.5f;
      film.at(Film::kNX, x, y) = 1e-40f * k;  // float denormals survive the float channels
      film.at(Film::kSteps, x, y) = 16777217.0f + k;
    }
  return film;
}

// Taller than every strip the writers and hashes use (32 and 64 rows) and not a multiple of either, wider
// than a SIMD register: strip boundaries and the last, short strip are all exercised.
Film tall_film() {
  Film film = patterned_film(37, 150);
  for (int y = 0; y < film.height; ++y)
    for (int x = 0; x < film.width; ++x) film.at(Film::kNZ, x, y) = 0.001f * y - 0.0001f * x;
  return film;
}

// The canonical interleaved buffer of the hash definition in image_io.h, built independently.
std::vector<float> canonical_pixels(const Film& film) {
  const size_t n = static_cast<size_t>(film.width) * film.height;
  std::vector<float> pixels(n * Film::kBaseChannelCount);
  for (size_t i = 0; i < n; ++i)
    for (int c = 0; c < Film::kBaseChannelCount; ++c) {
      const float v = film.planes[c][i];
      pixels[i * Film::kBaseChannelCount + c] = c <= Film::kA ? static_cast<float>(Imath::half(v)) : v;
    }
  return pixels;
}

std::string oiio_whole_image_sha1(int width, int height, std::vector<float>& pixels) {
  OIIO::ImageBuf buf(OIIO::ImageSpec(width, height, Film::kBaseChannelCount, OIIO::TypeDesc::FLOAT),
                     pixels.data());
  return OIIO::ImageBufAlgo::computePixelHashSHA1(buf, "", OIIO::ROI::All(), /*blocksize=*/0);
}

FrameMetadata metadata(int frame = 12, double fps = 30) {
  FrameMetadata meta;
  meta.frame = frame;
  meta.fps = fps;
  meta.scene_hash = "0123456789abcdef0123456789abcdef01234567";
  meta.build_fingerprint = "bulbfarm 0.1.0 test build";
  return meta;
}

Film grey_film(float value, float alpha = 1.0f, int w = 8, int h = 4) {
  Film film(w, h);
  for (int c = Film::kR; c <= Film::kB; ++c) std::fill(film.planes[c].begin(), film.planes[c].end(), value);
  std::fill(film.planes[Film::kA].begin(), film.planes[Film::kA].end(), alpha);
  return film;
}

struct Png {
  OIIO::ImageSpec spec;
  std::vector<uint8_t> pixels;  // RGBA, straight alpha, as stored
  uint8_t at(int x, int y, int c) const { return pixels[(static_cast<size_t>(y) * spec.width + x) * 4 + c]; }
};

Png read_png(const std::string& path) {
  OIIO::ImageSpec config;
  config.attribute("oiio:UnassociatedAlpha", 1);  // the values as stored, not premultiplied by OIIO
  auto in = OIIO::ImageInput::open(path, &config);
  if (!in) throw std::runtime_error("cannot open " + path + ": " + OIIO::geterror());
  Png png;
  png.spec = in->spec();
  png.pixels.resize(static_cast<size_t>(png.spec.width) * png.spec.height * png.spec.nchannels);
  if (!in->read_image(0, 0, 0, png.spec.nchannels, OIIO::TypeDesc::UINT8, png.pixels.data()))
    throw std::runtime_error("cannot read " + path + ": " + in->geterror());
  return png;
}

// PNG chunk type -> data of its first occurrence.
std::map<std::string, std::string> png_chunks(const std::string& bytes) {
  std::map<std::string, std::string> chunks;
  for (size_t at = 8; at + 12 <= bytes.size();) {
    const auto byte = [&](size_t i) {
      return static_cast<uint32_t>(static_cast<unsigned char>(bytes[at + i]));
    };
    const size_t length = byte(0) << 24 | byte(1) << 16 | byte(2) << 8 | byte(3);
    chunks.emplace(bytes.substr(at + 4, 4), bytes.substr(at + 8, length));
    at += 12 + length;
  }
  return chunks;
}

std::vector<std::string> directory_entries(const std::string& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  return names;
}

template <class F>
Error expect_error(F&& f) {
  try {
    f();
  } catch (const Error& e) {
    return e;
  }
  ADD_FAILURE() << "expected a bulbfarm::Error";
  return Error(ExitCode::kOk, "");
}

// ----------------------------------------------------------------------------------------------- OCIO config

TEST(OcioConfig, PassesOciocheck) {
  const auto r = test::run("ociocheck --iconfig " + test::quote(kProjectConfig));
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_EQ((r.out + r.err).find("ERROR"), std::string::npos) << r.out << r.err;
  EXPECT_EQ((r.out + r.err).find("WARNING"), std::string::npos) << r.out << r.err;
  EXPECT_NE(r.out.find("(sRGB, ACES SDR)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("(sRGB, Un-tone-mapped)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("Linear Rec.709 (sRGB) (scene_linear)"), std::string::npos) << r.out;
}

TEST(OcioConfig, ColourSpacesAndAliasesAreColorimetric) {
  const auto config = OCIO::Config::CreateFromFile(kProjectConfig.c_str());
  const auto convert = [&](const char* from, const char* to, float r, float g, float b) {
    std::array<float, 3> rgb{r, g, b};
    config->getProcessor(from, to)->getDefaultCPUProcessor()->applyRGB(rgb.data());
    return rgb;
  };
  const auto expect_near = [](std::array<float, 3> got, std::array<float, 3> want, const char* what) {
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(got[i], want[i], 2e-4) << what << " component " << i;
  };
  // Rec.709 primaries in AP1 and AP0 (the published ACES matrices), sRGB encoding of mid grey.
  expect_near(convert("linear", "ACEScg", 1, 0, 0), {0.6131f, 0.0702f, 0.0206f}, "linear -> ACEScg");
  expect_near(convert("lin_rec709", "ACES2065-1", 1, 0, 0), {0.4396f, 0.0898f, 0.0175f}, "lin_rec709 -> AP0");
  expect_near(convert("scene_linear", "sRGB", 0.18f, 0.18f, 0.18f), {0.4614f, 0.4614f, 0.4614f}, "-> sRGB");
  expect_near(convert("sRGB", "linear", 0.4614f, 0.4614f, 0.4614f), {0.18f, 0.18f, 0.18f}, "sRGB -> linear");
  expect_near(convert("linear", "srgb_display", 0.18f, 0.18f, 0.18f), {0.4614f, 0.4614f, 0.4614f}, "display");
  expect_near(convert("linear", "CIE-XYZ-D65", 1, 1, 1), {0.9505f, 1.0f, 1.0891f}, "white is D65");
  expect_near(convert("raw", "ACEScg", 0.3f, -2.0f, 7.0f), {0.3f, -2.0f, 7.0f}, "data is never converted");
  EXPECT_STREQ(config->getColorSpace("linear")->getName(), "Linear Rec.709 (sRGB)");
  EXPECT_STREQ(config->getColorSpace("srgb_display")->getName(), "sRGB - Display");
  EXPECT_STREQ(config->getColorSpace(OCIO::ROLE_SCENE_LINEAR)->getName(), "Linear Rec.709 (sRGB)");
  EXPECT_STREQ(config->getColorSpace(OCIO::ROLE_RENDERING)->getName(), "Linear Rec.709 (sRGB)");
  EXPECT_STREQ(config->getColorSpace(OCIO::ROLE_DATA)->getName(), "Raw");
  EXPECT_STREQ(config->getDefaultDisplay(), "sRGB");
  EXPECT_STREQ(config->getDefaultView("sRGB"), "ACES SDR");
}

TEST(OcioConfig, PathIsOcioEnvOrTheProjectConfig) {
  {
    ScopedEnv env("OCIO", std::nullopt);
    EXPECT_EQ(ocio_config_path(), kProjectConfig);
  }
  {
    ScopedEnv env("OCIO", "/some/where/studio.ocio");
    EXPECT_EQ(ocio_config_path(), "/some/where/studio.ocio");
  }
}

TEST(OcioConfig, MissingOrBrokenConfigIsAFailureNamingThePath) {
  TempDir dir;
  const Film film = grey_film(0.18f);
  {
    ScopedEnv env("OCIO", dir.file("absent.ocio"));
    const Error e = expect_error([&] { write_png(film, {}, dir.file("a.png")); });
    EXPECT_EQ(e.code(), ExitCode::kFailure);
    EXPECT_NE(std::string(e.what()).find(dir.file("absent.ocio")), std::string::npos) << e.what();
    EXPECT_NE(e.hint().find("OCIO"), std::string::npos) << e.hint();
  }
  {
    test::write_file(dir.file("broken.ocio"), "ocio_profile_version: 2.1\nroles: [this is not a map\n");
    ScopedEnv env("OCIO", dir.file("broken.ocio"));
    const Error e = expect_error([&] { write_png(film, {}, dir.file("b.png")); });
    EXPECT_EQ(e.code(), ExitCode::kFailure);
    EXPECT_NE(std::string(e.what()).find(dir.file("broken.ocio")), std::string::npos) << e.what();
  }
  EXPECT_EQ(directory_entries(dir.path()), std::vector<std::string>{"broken.ocio"});  // no PNG, no temp file
}

TEST(OcioConfig, EnvConfigIsUsed) {
  // A copy of the project config with the display renamed: only $OCIO can make "Studio" a valid display.
  TempDir dir;
  std::string text = test::read_file(kProjectConfig);
  for (const std::string from : {"  sRGB:\n", "active_displays: [sRGB]"}) {
    const auto at = text.find(from);
    ASSERT_NE(at, std::string::npos);
    std::string to = from;
    to.replace(to.find("sRGB"), 4, "Studio");
    text.replace(at, from.size(), to);
  }
  test::write_file(dir.file("studio.ocio"), text);
  const Film film = grey_film(0.18f);
  EXPECT_EQ(expect_error([&] {
              write_png(film, {"Studio", ""}, dir.file("x.png"));
            }).code(),
            ExitCode::kBadInput);
  ScopedEnv env("OCIO", dir.file("studio.ocio"));
  write_png(film, {"Studio", "Un-tone-mapped"}, dir.file("studio.png"));
  EXPECT_EQ(read_png(dir.file("studio.png")).at(0, 0, 0), 118);
}

// ----------------------------------------------------------------------------------------------------- EXR

void expect_exr_round_trip(const Film& film) {
  TempDir dir;
  write_exr(film, metadata(), dir.file("frame.exr"));

  auto in = OIIO::ImageInput::open(dir.file("frame.exr"));
  ASSERT_TRUE(in) << OIIO::geterror();
  const OIIO::ImageSpec spec = in->spec();
  ASSERT_EQ(spec.width, film.width);
  ASSERT_EQ(spec.height, film.height);
  ASSERT_EQ(spec.nchannels, Film::kBaseChannelCount);
  std::vector<float> pixels(static_cast<size_t>(spec.width) * spec.height * spec.nchannels);
  ASSERT_TRUE(in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, pixels.data()));

  for (int c = 0; c < Film::kBaseChannelCount; ++c) {
    const int index = spec.channelindex(Film::kChannels[c]);
    ASSERT_GE(index, 0) << Film::kChannels[c];
    const bool half = c <= Film::kA;
    EXPECT_EQ(spec.channelformat(index), half ? OIIO::TypeDesc::HALF : OIIO::TypeDesc::FLOAT)
        << Film::kChannels[c];
    int mismatches = 0;
    for (int y = 0; y < film.height; ++y)
      for (int x = 0; x < film.width; ++x) {
        const float stored = pixels[(static_cast<size_t>(y) * spec.width + x) * spec.nchannels + index];
        const float written = film.at(Film::Channel(c), x, y);
        const float expected = half ? static_cast<float>(Imath::half(written)) : written;
        if (!(stored == expected)) ++mismatches;  // inf == inf holds; the film has no NaN
      }
    EXPECT_EQ(mismatches, 0) << Film::kChannels[c];
  }
}

TEST(Exr, RoundTripsEveryChannelByName) {
  {
    SCOPED_TRACE("patterned");
    expect_exr_round_trip(patterned_film());
  }
  {
    SCOPED_TRACE("awkward values");
    expect_exr_round_trip(awkward_film());
  }
  {
    SCOPED_TRACE("several strips");
    expect_exr_round_trip(tall_film());
  }
}

TEST(Exr, CarriesStandardAndBulbfarmAttributes) {
  TempDir dir;
  write_exr(patterned_film(), metadata(42, 30), dir.file("a.exr"));
  write_exr(patterned_film(), metadata(1, 29.97), dir.file("ntsc.exr"));

  auto in = OIIO::ImageInput::open(dir.file("a.exr"));
  ASSERT_TRUE(in) << OIIO::geterror();
  const OIIO::ImageSpec& spec = in->spec();
  const OIIO::ParamValue* chroma = spec.find_attribute("chromaticities");
  ASSERT_NE(chroma, nullptr);
  ASSERT_EQ(chroma->type().basetype, OIIO::TypeDesc::FLOAT);
  ASSERT_EQ(chroma->type().numelements() * chroma->type().aggregate, 8u);
  const float* xy = static_cast<const float*>(chroma->data());
  const float rec709[8] = {0.64f, 0.33f, 0.30f, 0.60f, 0.15f, 0.06f, 0.3127f, 0.3290f};
  for (int i = 0; i < 8; ++i) EXPECT_FLOAT_EQ(xy[i], rec709[i]) << i;

  const OIIO::ParamValue* fps = spec.find_attribute("framesPerSecond", OIIO::TypeRational);
  ASSERT_NE(fps, nullptr);
  EXPECT_EQ(static_cast<const int*>(fps->data())[0], 30);
  EXPECT_EQ(static_cast<const int*>(fps->data())[1], 1);
  EXPECT_EQ(spec.get_int_attribute("bulbfarm:frame", -1), 42);
  EXPECT_EQ(spec.get_string_attribute("bulbfarm:sceneHash"), metadata().scene_hash);
  EXPECT_EQ(spec.get_string_attribute("bulbfarm:build"), metadata().build_fingerprint);
  EXPECT_EQ(spec.get_string_attribute("compression"), "zip");

  auto ntsc = OIIO::ImageInput::open(dir.file("ntsc.exr"));
  ASSERT_TRUE(ntsc) << OIIO::geterror();
  const OIIO::ParamValue* rate = ntsc->spec().find_attribute("framesPerSecond", OIIO::TypeRational);
  ASSERT_NE(rate, nullptr);
  EXPECT_EQ(static_cast<const int*>(rate->data())[0], 30000);
  EXPECT_EQ(static_cast<const int*>(rate->data())[1], 1001);
}

TEST(Exr, ExrheaderListsChannelsChromaticitiesAndFrameRate) {
  TempDir dir;
  write_exr(patterned_film(), metadata(), dir.file("frame.exr"));
  const auto r = test::run("exrheader " + test::quote(dir.file("frame.exr")));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const std::string channel : {"R", "G", "B", "A", "Z", "N.X", "N.Y", "N.Z", "steps", "iterations"}) {
    EXPECT_NE(r.out.find("\n    " + channel + ", "), std::string::npos) << channel << "\n" << r.out;
  }
  EXPECT_NE(r.out.find("R, 16-bit floating-point"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("Z, 32-bit floating-point"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("chromaticities (type chromaticities)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("framesPerSecond (type rational): 30/1"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("zip"), std::string::npos) << r.out;
  for (const std::string channel : {"R", "G", "B", "A"})
    EXPECT_NE(r.out.find("\n    " + channel + ", 16-bit floating-point"), std::string::npos) << channel;
  for (const std::string channel : {"Z", "N.X", "N.Y", "N.Z", "steps", "iterations"})
    EXPECT_NE(r.out.find("\n    " + channel + ", 32-bit floating-point"), std::string::npos) << channel;
  EXPECT_NE(r.out.find("compression (type compression): zip"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("bulbfarm:frame (type int): 12\n"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("bulbfarm:sceneHash (type string): \"" + metadata().scene_hash + "\""),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("bulbfarm:build (type string): \"" + metadata().build_fingerprint + "\""),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("red   (0.64 0.33)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("white (0.3127 0.329)"), std::string::npos) << r.out;
}

TEST(Exr, PublishesAtomicallyAndReplaces) {
  TempDir dir;
  write_exr(patterned_film(), metadata(1), dir.file("frame.exr"));
  write_exr(patterned_film(), metadata(2), dir.file("frame.exr"));
  EXPECT_EQ(directory_entries(dir.path()), std::vector<std::string>{"frame.exr"});
  auto in = OIIO::ImageInput::open(dir.file("frame.exr"));
  ASSERT_TRUE(in);
  EXPECT_EQ(in->spec().get_int_attribute("bulbfarm:frame"), 2);
}

TEST(Exr, UnwritableDestinationIsAFailureAndLeavesNoTempFile) {
  TempDir dir;
  const Film film = patterned_film();
  // The parent directory does not exist: the temp file cannot even be created.
  const Error missing = expect_error([&] { write_exr(film, metadata(), dir.file("no/such/dir/frame.exr")); });
  EXPECT_EQ(missing.code(), ExitCode::kFailure);
  EXPECT_NE(std::string(missing.what()).find(dir.file("no/such/dir/frame.exr")), std::string::npos)
      << missing.what();
  // The destination is a directory: the temp file is written, the rename fails, the temp must go.
  fs::create_directory(dir.file("frame.exr"));
  const Error blocked = expect_error([&] { write_exr(film, metadata(), dir.file("frame.exr")); });
  EXPECT_EQ(blocked.code(), ExitCode::kFailure);
  EXPECT_NE(std::string(blocked.what()).find(dir.file("frame.exr")), std::string::npos) << blocked.what();
  EXPECT_EQ(directory_entries(dir.path()), std::vector<std::string>{"frame.exr"});
  EXPECT_TRUE(fs::is_empty(dir.file("frame.exr")));
  // The same for a PNG.
  const Error png = expect_error([&] { write_png(film, {}, dir.file("frame.exr/../no/x.png")); });
  EXPECT_EQ(png.code(), ExitCode::kFailure);
  EXPECT_EQ(directory_entries(dir.path()), std::vector<std::string>{"frame.exr"});
}

// ----------------------------------------------------------------------------------------------- pixel hash

TEST(PixelHash, EqualsTheHashOfTheWrittenExr) {
  TempDir dir;
  for (const Film& film : {patterned_film(), awkward_film(), tall_film()}) {
    write_exr(film, metadata(), dir.file("frame.exr"));
    const std::string hash = film_pixel_hash(film);
    EXPECT_EQ(hash.size(), 40u) << hash;
    EXPECT_EQ(exr_pixel_hash(dir.file("frame.exr")), hash);
  }
}

TEST(PixelHash, IsOiiosWholeImageSha1OfTheCanonicalPixels) {
  // The definition in image_io.h, checked against an implementation that shares no code with ours.
  for (const Film& film : {patterned_film(), awkward_film(), tall_film(), patterned_film(1, 1)}) {
    std::vector<float> canonical = canonical_pixels(film);
    EXPECT_EQ(film_pixel_hash(film), oiio_whole_image_sha1(film.width, film.height, canonical))
        << film.width << "x" << film.height;
  }
}

TEST(PixelHash, ExrHashEqualsOiiosHashOfTheFileReadByName) {
  TempDir dir;
  for (const Film& film : {awkward_film(), tall_film()}) {
    write_exr(film, metadata(), dir.file("frame.exr"));
    auto in = OIIO::ImageInput::open(dir.file("frame.exr"));
    ASSERT_TRUE(in) << OIIO::geterror();
    const OIIO::ImageSpec spec = in->spec();
    std::vector<float> stored(static_cast<size_t>(spec.width) * spec.height * spec.nchannels);
    ASSERT_TRUE(in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, stored.data()));
    std::vector<float> ordered(static_cast<size_t>(spec.width) * spec.height * Film::kBaseChannelCount);
    for (size_t i = 0; i < static_cast<size_t>(spec.width) * spec.height; ++i)
      for (int c = 0; c < Film::kBaseChannelCount; ++c)
        ordered[i * Film::kBaseChannelCount + c] =
            stored[i * spec.nchannels + spec.channelindex(Film::kChannels[c])];
    EXPECT_EQ(exr_pixel_hash(dir.file("frame.exr")), oiio_whole_image_sha1(spec.width, spec.height, ordered));
  }
}

TEST(PixelHash, IsAHashOfWhatTheExrStores) {
  // Changes below half precision in RGBA are not in the file, so they are not in the hash; Z is float.
  Film film = patterned_film();
  const std::string hash = film_pixel_hash(film);
  film.at(Film::kR, 10, 10) = std::nextafter(film.at(Film::kR, 10, 10), 1.0f);
  EXPECT_EQ(film_pixel_hash(film), hash);
  film.at(Film::kZ, 10, 10) = std::nextafter(film.at(Film::kZ, 10, 10), 1e9f);
  EXPECT_NE(film_pixel_hash(film), hash);
}

TEST(PixelHash, ChangesWhenOnePixelOfAnyChannelChanges) {
  const Film base = patterned_film();
  const std::string hash = film_pixel_hash(base);
  EXPECT_EQ(film_pixel_hash(base), hash);  // deterministic
  for (int c = 0; c < Film::kBaseChannelCount; ++c) {
    Film changed = base;
    changed.at(Film::Channel(c), 63, 35) += 0.5f;  // the last pixel: the last hash block
    EXPECT_NE(film_pixel_hash(changed), hash) << Film::kChannels[c];
  }
  Film swapped = base;
  std::swap(swapped.planes[Film::kNX], swapped.planes[Film::kNY]);
  EXPECT_NE(film_pixel_hash(swapped), hash);
}

TEST(PixelHash, ExrWithoutOurChannelsIsRejected) {
  TempDir dir;
  OIIO::ImageSpec spec(4, 4, 3, OIIO::TypeDesc::HALF);
  auto out = OIIO::ImageOutput::create(dir.file("rgb.exr"));
  ASSERT_TRUE(out);
  ASSERT_TRUE(out->open(dir.file("rgb.exr"), spec));
  std::vector<float> zeros(4 * 4 * 3, 0.0f);
  ASSERT_TRUE(out->write_image(OIIO::TypeDesc::FLOAT, zeros.data()));
  ASSERT_TRUE(out->close());
  const Error e = expect_error([&] { exr_pixel_hash(dir.file("rgb.exr")); });
  EXPECT_EQ(e.code(), ExitCode::kBadInput);
  EXPECT_NE(std::string(e.what()).find("'A'"), std::string::npos) << e.what();
  EXPECT_EQ(expect_error([&] { exr_pixel_hash(dir.file("absent.exr")); }).code(), ExitCode::kFailure);
}

// ----------------------------------------------------------------------------------------------------- PNG

TEST(Png, IsEightBitRgbaTaggedSrgb) {
  TempDir dir;
  write_png(patterned_film(), {}, dir.file("frame.png"));
  const Png png = read_png(dir.file("frame.png"));
  EXPECT_EQ(png.spec.width, 64);
  EXPECT_EQ(png.spec.height, 36);
  EXPECT_EQ(png.spec.nchannels, 4);
  EXPECT_EQ(png.spec.format, OIIO::TypeDesc::UINT8);
  EXPECT_EQ(png.spec.alpha_channel, 3);
  EXPECT_EQ(png.spec.get_string_attribute("oiio:ColorSpace"), "sRGB");
  // The tag viewers read is the sRGB chunk (rendering intent), not OIIO's own text attribute.
  const auto chunks = png_chunks(test::read_file(dir.file("frame.png")));
  ASSERT_TRUE(chunks.count("sRGB")) << "no sRGB chunk";
  EXPECT_EQ(chunks.at("sRGB").size(), 1u);
  ASSERT_TRUE(chunks.count("gAMA"));  // the fallback for readers without sRGB support: 1/2.2, not 1.0
  EXPECT_EQ(chunks.at("gAMA"), std::string("\x00\x00\xb1\x8f", 4));
  EXPECT_TRUE(chunks.count("cHRM"));
  EXPECT_EQ(png.spec.get_string_attribute("bulbfarm:display"), "sRGB");
  EXPECT_EQ(png.spec.get_string_attribute("bulbfarm:view"), "ACES SDR");
  EXPECT_EQ(directory_entries(dir.path()), std::vector<std::string>{"frame.png"});
}

TEST(Png, BlackStaysBlackAndAlphaIsKept) {
  TempDir dir;
  for (const std::string view : {"ACES SDR", "Un-tone-mapped", "Raw"}) {
    write_png(grey_film(0.0f), {"sRGB", view}, dir.file("black.png"));
    const Png png = read_png(dir.file("black.png"));
    for (int c = 0; c < 3; ++c) EXPECT_EQ(png.at(3, 2, c), 0) << view;
    EXPECT_EQ(png.at(3, 2, 3), 255) << view;
  }
  write_png(grey_film(0.0f, 0.0f), {"", "", true}, dir.file("empty.png"));
  EXPECT_EQ(read_png(dir.file("empty.png")).at(0, 0, 3), 0);
}

TEST(Png, UntonemappedViewIsThePlainSrgbEncoding) {
  TempDir dir;
  const struct {
    float linear;
    int code;
  } cases[] = {{0.18f, 118}, {1.0f, 255}, {4.0f, 255}, {0.0031308f, 10}, {0.5f, 188}, {-1.0f, 0}};
  for (const auto& c : cases) {
    write_png(grey_film(c.linear), {"sRGB", "Un-tone-mapped"}, dir.file("grey.png"));
    const Png png = read_png(dir.file("grey.png"));
    for (int ch = 0; ch < 3; ++ch) EXPECT_NEAR(png.at(0, 0, ch), c.code, 1) << c.linear;
  }
}

TEST(Png, AcesSdrIsTheDefaultAndTonemaps) {
  TempDir dir;
  const Film film = grey_film(0.18f);
  write_png(film, {}, dir.file("default.png"));
  write_png(film, {"sRGB", "ACES SDR"}, dir.file("aces.png"));
  write_png(film, {"sRGB", "Un-tone-mapped"}, dir.file("plain.png"));
  const Png by_default = read_png(dir.file("default.png")), aces = read_png(dir.file("aces.png")),
            plain = read_png(dir.file("plain.png"));
  EXPECT_EQ(by_default.pixels, aces.pixels);
  EXPECT_GT(std::abs(int(aces.at(0, 0, 1)) - int(plain.at(0, 0, 1))), 5);
  // The ACES tone curve keeps highlights below white where the plain encoding clips.
  write_png(grey_film(4.0f), {}, dir.file("bright.png"));
  const Png bright = read_png(dir.file("bright.png"));
  EXPECT_LT(bright.at(0, 0, 1), 255);
  EXPECT_GT(bright.at(0, 0, 1), aces.at(0, 0, 1));
}

TEST(Png, ByDefaultIsTheFilmOverBlackOpaque) {
  // The renderer's background sits in RGB at alpha 0: it must show. Partial coverage is already blended.
  TempDir dir;
  write_png(grey_film(0.18f, 0.0f), {"sRGB", "Un-tone-mapped"}, dir.file("sky.png"));
  write_png(grey_film(0.09f, 0.5f), {"sRGB", "Un-tone-mapped"}, dir.file("edge.png"));
  const Png sky = read_png(dir.file("sky.png")), edge = read_png(dir.file("edge.png"));
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(sky.at(0, 0, c), 118, 1);
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(edge.at(0, 0, c), 84, 1);  // sRGB encoding of 0.09
  EXPECT_EQ(sky.at(0, 0, 3), 255);
  EXPECT_EQ(edge.at(0, 0, 3), 255);
}

TEST(Png, MatteStoresPremultipliedColourStraight) {
  TempDir dir;
  write_png(grey_film(0.18f), {"sRGB", "Un-tone-mapped", true}, dir.file("opaque.png"));
  write_png(grey_film(0.09f, 0.5f), {"sRGB", "Un-tone-mapped", true}, dir.file("half.png"));
  const Png opaque = read_png(dir.file("opaque.png")), half = read_png(dir.file("half.png"));
  for (int c = 0; c < 3; ++c) EXPECT_EQ(half.at(0, 0, c), opaque.at(0, 0, c));
  EXPECT_EQ(opaque.at(0, 0, 3), 255);
  EXPECT_EQ(half.at(0, 0, 3), 128);
}

TEST(Png, EveryRowOfATallImageIsInItsPlace) {
  // A vertical ramp through the plain sRGB encoding: a strip written twice, skipped or shifted shows.
  TempDir dir;
  Film film = tall_film();
  for (int y = 0; y < film.height; ++y)
    for (int x = 0; x < film.width; ++x) {
      const float v = static_cast<float>(y) / (film.height - 1);
      for (int c = Film::kR; c <= Film::kB; ++c) film.at(Film::Channel(c), x, y) = v;
      film.at(Film::kA, x, y) = 1.0f;
    }
  write_png(film, {"sRGB", "Raw"}, dir.file("ramp.png"));
  const Png png = read_png(dir.file("ramp.png"));
  ASSERT_EQ(png.spec.height, film.height);
  for (int y = 0; y < film.height; ++y) {
    const int want = static_cast<int>(std::lround(255.0 * y / (film.height - 1)));
    EXPECT_NEAR(png.at(film.width - 1, y, 1), want, 1) << "row " << y;
    EXPECT_EQ(png.at(0, y, 1), png.at(film.width - 1, y, 1)) << "row " << y;
  }
}

TEST(Png, LibpngErrorsAreFailuresAndLeaveNoTempFile) {
  // libpng refuses rows wider than a million pixels by default: its error path (the longjmp) must turn
  // into an Error naming the file, with nothing left behind.
  TempDir dir;
  const Film film = grey_film(0.18f, 1.0f, 1000001, 1);
  const Error e = expect_error([&] { write_png(film, {}, dir.file("wide.png")); });
  EXPECT_EQ(e.code(), ExitCode::kFailure);
  EXPECT_NE(std::string(e.what()).find(dir.file("wide.png")), std::string::npos) << e.what();
  EXPECT_NE(std::string(e.what()).find("libpng"), std::string::npos) << e.what();
  EXPECT_TRUE(fs::is_empty(dir.path()));
}

TEST(Png, UnknownDisplayOrViewIsBadInputListingTheChoices) {
  TempDir dir;
  const Film film = grey_film(0.18f);
  const Error view = expect_error([&] { write_png(film, {"sRGB", "Filmic"}, dir.file("x.png")); });
  EXPECT_EQ(view.code(), ExitCode::kBadInput);
  EXPECT_NE(std::string(view.what()).find("Filmic"), std::string::npos) << view.what();
  EXPECT_NE(view.hint().find("'ACES SDR', 'Un-tone-mapped', 'Raw'"), std::string::npos) << view.hint();
  const Error display = expect_error([&] { write_png(film, {"P3", ""}, dir.file("x.png")); });
  EXPECT_EQ(display.code(), ExitCode::kBadInput);
  EXPECT_NE(display.hint().find("'sRGB'"), std::string::npos) << display.hint();
  EXPECT_TRUE(fs::is_empty(dir.path()));
}

// ---------------------------------------------------------------------------------------------------- SHA-1

TEST(Sha1, KnownDigestsInBothCasesAndInPieces) {
  // FIPS 180-4 examples.
  EXPECT_EQ(sha1_digest("abc", HexCase::kLower), "a9993e364706816aba3e25717850c26c9cd0d89d");
  EXPECT_EQ(sha1_digest("abc", HexCase::kUpper), "A9993E364706816ABA3E25717850C26C9CD0D89D");
  EXPECT_EQ(sha1_digest("", HexCase::kLower), "da39a3ee5e6b4b0d3255bfef95601890afd80709");
  const std::string text = "abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq";
  Sha1 pieces;
  for (size_t at = 0; at < text.size(); at += 7) pieces.update(std::string_view(text).substr(at, 7));
  pieces.update(nullptr, 0);
  EXPECT_EQ(pieces.finish(HexCase::kLower), "84983e441c3bd26ebaae4aa1f95129e5e54670f1");
  EXPECT_EQ(expect_error([&] { pieces.update("more"); }).code(), ExitCode::kFailure);
}

// --------------------------------------------------------------------------------------------- write_image

TEST(WriteImage, DispatchesOnTheExtension) {
  TempDir dir;
  const Film film = patterned_film();
  write_image(film, metadata(), {}, dir.file("a.exr"));
  write_image(film, metadata(), {}, dir.file("b.PNG"));
  EXPECT_EQ(exr_pixel_hash(dir.file("a.exr")), film_pixel_hash(film));
  EXPECT_EQ(read_png(dir.file("b.PNG")).spec.format, OIIO::TypeDesc::UINT8);
  const Error e = expect_error([&] { write_image(film, metadata(), {}, dir.file("c.tiff")); });
  EXPECT_EQ(e.code(), ExitCode::kBadInput);
  EXPECT_NE(e.hint().find(".exr"), std::string::npos) << e.hint();
  EXPECT_FALSE(fs::exists(dir.file("c.tiff")));
}

// Every channel past R, G, B, A belongs to one pass (a job's disk estimate counts them per pass).
TEST(ImageIo, PassChannelCountsCoverEveryChannelPastRgba) {
  const int expected[kPassCount] = {1, 3, 1, 1, 2};  // Z; N.X, N.Y, N.Z; steps; iterations; interior's two
  int total = 0;
  for (int p = 0; p < kPassCount; ++p) {
    EXPECT_EQ(pass_channel_count(static_cast<Pass>(p)), expected[p]) << kPassNames[p];
    total += pass_channel_count(static_cast<Pass>(p));
  }
  EXPECT_EQ(total, Film::kChannelCount - 4);
}

}  // namespace
}  // namespace bulbfarm
