// Output options (output.exr, output.passes, output.png) and the frame bookkeeping they feed, with real
// libraries and tools as independent readers: exrheader (OpenEXR's) and OpenImageIO read every compression
// and pass selection back; the pixel hash of each file is recomputed from what OIIO reads; one corrupted
// byte of pixel data is found by `verify` and `resume` for every compression; a job written by bulbfarm
// 0.2 (tests/data/farm/v1-job) still verifies; bad values exit 2 naming the field, with did-you-mean.
#include <gtest/gtest.h>

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <OpenImageIO/imageio.h>

#include <Imath/half.h>
#include <algorithm>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "base/error.h"
#include "base/json_doc.h"
#include "renderer/image/image_io.h"
#include "renderer/render/renderer.h"
#include "renderer/scene/scene_json.h"
#include "renderer/timeline/timeline.h"
#include "tests/support/test_support.h"

namespace bulbfarm {
namespace {

namespace fs = std::filesystem;
using test::quote;
using test::TempDir;

constexpr ExrCompression kAllCompressions[] = {
    ExrCompression::kNone, ExrCompression::kRle,  ExrCompression::kZips, ExrCompression::kZip,
    ExrCompression::kPiz,  ExrCompression::kB44a, ExrCompression::kDwaa, ExrCompression::kDwab};

// exrheader's word for each method ("compression (type compression): ...").
const char* exrheader_name(ExrCompression c) {
  switch (c) {
    case ExrCompression::kNone:
      return "none";
    case ExrCompression::kRle:
      return "run-length encoding";
    case ExrCompression::kZips:
      return "zip, individual scanlines";
    case ExrCompression::kZip:
      return "zip, multi-scanline blocks";
    case ExrCompression::kPiz:
      return "piz";
    case ExrCompression::kB44a:
      return "b44a";
    case ExrCompression::kDwaa:
      return "dwa, small scanline blocks";
    case ExrCompression::kDwab:
      return "dwa, medium scanline blocks";
  }
  return "?";
}

// Smooth colour (so the lossy methods have something they can keep), steps exact in half, iterations not;
// the interior pass's period exact in half, its attraction not.
Film test_film(int w = 48, int h = 40, bool interior = true) {
  Film film(w, h, interior);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const bool hit = (x - 24) * (x - 24) + (y - 20) * (y - 20) < 300;
      film.at(Film::kR, x, y) = hit ? 0.2f + 0.01f * x : 0.05f;
      film.at(Film::kG, x, y) = hit ? 0.3f + 0.005f * y : 0.07f;
      film.at(Film::kB, x, y) = hit ? 0.1f : 0.2f;
      film.at(Film::kA, x, y) = hit ? 1.0f : 0.0f;
      film.at(Film::kZ, x, y) = hit ? 2.0f + 0.001f * (x + w * y) : std::numeric_limits<float>::infinity();
      film.at(Film::kNX, x, y) = hit ? 0.01f * (x - 24) : 0.0f;
      film.at(Film::kNY, x, y) = hit ? 0.01f * (y - 20) : 0.0f;
      film.at(Film::kNZ, x, y) = hit ? -0.9f : 0.0f;
      film.at(Film::kSteps, x, y) = static_cast<float>(3 + x % 17 + y % 5);
      film.at(Film::kIterations, x, y) = static_cast<float>(40000 + 13 * x * y);  // not exact in half
      if (!interior) continue;
      film.at(Film::kInteriorPeriod, x, y) = hit ? static_cast<float>(1 + (x / 8) % 5) : 0.0f;
      film.at(Film::kInteriorAttraction, x, y) = hit ? 0.001f * (x * y % 997) : 0.0f;
    }
  return film;
}

FrameMetadata metadata() {
  FrameMetadata meta;
  meta.frame = 7;
  meta.scene_hash = "0123456789abcdef0123456789abcdef01234567";
  meta.build_fingerprint = "bulbfarm test build";
  return meta;
}

struct PassSelection {
  const char* label;
  PassStorage z, n, steps, iterations, interior;
};
constexpr PassStorage kOff = PassStorage::kOff, kAuto = PassStorage::kAuto, kHalf = PassStorage::kHalf,
                      kFloat = PassStorage::kFloat;
const PassSelection kSelections[] = {
    {"RGBA only", kOff, kOff, kOff, kOff, kOff},
    {"Z float", kFloat, kOff, kOff, kOff, kOff},
    {"Z and N half", kHalf, kHalf, kOff, kOff, kOff},
    {"the default: Z and interior auto", kAuto, kOff, kOff, kOff, kAuto},
    {"all auto", kAuto, kAuto, kAuto, kAuto, kAuto},
    {"all float", kFloat, kFloat, kFloat, kFloat, kFloat},
    {"counts and interior half", kOff, kOff, kHalf, kHalf, kHalf},
};

ExrSettings settings_for(ExrCompression compression, const PassSelection& passes) {
  ExrSettings s;
  s.compression = compression;
  s.passes[static_cast<int>(Pass::kZ)] = passes.z;
  s.passes[static_cast<int>(Pass::kN)] = passes.n;
  s.passes[static_cast<int>(Pass::kSteps)] = passes.steps;
  s.passes[static_cast<int>(Pass::kIterations)] = passes.iterations;
  s.passes[static_cast<int>(Pass::kInterior)] = passes.interior;
  return s;
}

// What the file must store of channel c: written by kAuto as half only where every value is exact.
ChannelType expected_type(const PassSelection& passes, int c) {
  if (c <= Film::kA) return ChannelType::kHalf;
  const PassStorage storage = c == Film::kZ            ? passes.z
                              : c <= Film::kNZ         ? passes.n
                              : c == Film::kSteps      ? passes.steps
                              : c == Film::kIterations ? passes.iterations
                                                       : passes.interior;
  switch (storage) {
    case PassStorage::kOff:
      return ChannelType::kOmitted;
    case PassStorage::kHalf:
      return ChannelType::kHalf;
    case PassStorage::kFloat:
      return ChannelType::kFloat;
    case PassStorage::kAuto:  // the interior pass's two channels share one type, as N's three do
      return c == Film::kSteps ? ChannelType::kHalf : ChannelType::kFloat;
  }
  return ChannelType::kOmitted;
}

TEST(OutputOptions, EveryCompressionAndPassSelectionRoundTrips) {
  TempDir dir;
  const Film film = test_film();
  for (const ExrCompression compression : kAllCompressions)
    for (const PassSelection& passes : kSelections) {
      SCOPED_TRACE(std::string(compression_name(compression)) + ", " + passes.label);
      const std::string path = dir.file("frame.exr");
      const WrittenExr written = write_exr(film, metadata(), path, settings_for(compression, passes));

      // exrheader: the method and exactly the channels asked for, with the storage asked for.
      const auto header = test::run("exrheader " + quote(path));
      ASSERT_EQ(header.exit_code, 0) << header.err;
      EXPECT_NE(
          header.out.find(std::string("compression (type compression): ") + exrheader_name(compression)),
          std::string::npos)
          << header.out;
      for (int c = 0; c < Film::kChannelCount; ++c) {
        const ChannelType want = expected_type(passes, c);
        const std::string line = "\n    " + std::string(Film::kChannels[c]) + ", ";
        if (want == ChannelType::kOmitted) {
          EXPECT_EQ(header.out.find(line), std::string::npos) << Film::kChannels[c] << "\n" << header.out;
          continue;
        }
        const char* bits = want == ChannelType::kHalf ? "16-bit floating-point" : "32-bit floating-point";
        EXPECT_NE(header.out.find(line + bits), std::string::npos) << Film::kChannels[c] << "\n"
                                                                   << header.out;
        EXPECT_EQ(written.layout[c], want) << Film::kChannels[c];
      }

      // OIIO reads the same channels; the pixel hash of what it reads (image_io.h, version 2) is the one
      // write_exr returned and exr_pixel_hash recomputes; lossless methods return the film's values.
      auto in = OIIO::ImageInput::open(path);
      ASSERT_TRUE(in) << OIIO::geterror();
      const OIIO::ImageSpec spec = in->spec();
      std::vector<float> stored(static_cast<size_t>(spec.width) * spec.height * spec.nchannels);
      ASSERT_TRUE(in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, stored.data()));
      std::vector<int> hashed;
      for (int c = 0; c < Film::kChannelCount; ++c)
        if (spec.channelindex(Film::kChannels[c]) >= 0) hashed.push_back(c);
      const size_t pixels = static_cast<size_t>(spec.width) * spec.height;
      std::vector<float> canonical(pixels * hashed.size());
      int mismatches = 0;
      for (size_t i = 0; i < pixels; ++i)
        for (size_t k = 0; k < hashed.size(); ++k) {
          const int c = hashed[k];
          const float v = stored[i * spec.nchannels + spec.channelindex(Film::kChannels[c])];
          canonical[i * hashed.size() + k] = v;
          const float original = film.planes[c][i];
          const float expected =
              written.layout[c] == ChannelType::kHalf ? static_cast<float>(Imath::half(original)) : original;
          if (!(v == expected)) ++mismatches;
        }
      if (!is_lossy(compression)) {
        EXPECT_EQ(mismatches, 0);
      }
      OIIO::ImageBuf buf(
          OIIO::ImageSpec(spec.width, spec.height, static_cast<int>(hashed.size()), OIIO::TypeDesc::FLOAT),
          canonical.data());
      const std::string independent =
          OIIO::ImageBufAlgo::computePixelHashSHA1(buf, "", OIIO::ROI::All(), /*blocksize=*/0);
      EXPECT_EQ(written.pixel_sha1, independent);
      EXPECT_EQ(exr_pixel_hash(path), independent);
      EXPECT_EQ(exr_seal(path, written.pixel_sha1), written.seal);
      if (!is_lossy(compression)) {
        EXPECT_EQ(film_pixel_hash(film, written.layout), written.pixel_sha1);
      }
    }
}

TEST(OutputOptions, LevelsAreAppliedWhereOpenExrHasThem) {
  TempDir dir;
  const Film film = test_film(96, 64);
  const auto size_with = [&](ExrCompression c, double level) {
    ExrSettings s = settings_for(c, kSelections[3]);
    s.level = level;
    const WrittenExr w = write_exr(film, metadata(), dir.file("level.exr"), s);
    EXPECT_EQ(exr_pixel_hash(dir.file("level.exr")), w.pixel_sha1);
    return fs::file_size(dir.file("level.exr"));
  };
  // DWA's level is its quantisation: a much coarser level must give a smaller file.
  EXPECT_LT(size_with(ExrCompression::kDwaa, 2000), size_with(ExrCompression::kDwaa, 5));
  // zlib's level changes the bytes, never the pixels (checked inside), and 9 is no larger than 1.
  EXPECT_LE(size_with(ExrCompression::kZip, 9), size_with(ExrCompression::kZip, 1));
  // No level is bulbfarm's zlib level 1 (the measured default), not OpenEXR's 4.
  EXPECT_EQ(size_with(ExrCompression::kZip, 0), size_with(ExrCompression::kZip, 1));
  EXPECT_NE(size_with(ExrCompression::kZip, 0), size_with(ExrCompression::kZip, 4));
}

TEST(OutputOptions, PixelHashVersionsAgreeOnFilesWithAllTenChannels) {
  TempDir dir;
  const Film film = test_film(48, 40, /*interior=*/false);
  // The full layout of bulbfarm 0.2 (every pass float) and every pass auto (bulbfarm 0.3's default,
  // lossless): both hash, under every version, to film_pixel_hash(film), the hash golden files and records
  // have always held: auto only picks half where half is exact, and the hash is over decoded values.
  ExrSettings all_auto;
  all_auto.passes = kAllPasses;
  for (const ExrSettings& s : {legacy_exr_settings(), all_auto}) {
    const WrittenExr w = write_exr(film, metadata(), dir.file("full.exr"), s);
    EXPECT_EQ(w.pixel_sha1, film_pixel_hash(film));
    for (const int version : {1, 2, 3})
      EXPECT_EQ(exr_pixel_hash(dir.file("full.exr"), version), film_pixel_hash(film)) << version;
  }
  // Version 1 is defined over all ten channels: a file without a pass cannot have a version-1 hash.
  write_exr(film, metadata(), dir.file("rgba.exr"), settings_for(ExrCompression::kRle, kSelections[0]));
  try {
    exr_pixel_hash(dir.file("rgba.exr"), 1);
    ADD_FAILURE() << "a version-1 hash of an EXR without Z";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ExitCode::kBadInput);
    EXPECT_NE(std::string(e.what()).find("'Z'"), std::string::npos) << e.what();
  }
  EXPECT_NE(exr_pixel_hash(dir.file("rgba.exr"), 2), film_pixel_hash(film));
  EXPECT_EQ(exr_pixel_hash(dir.file("rgba.exr"), 3), exr_pixel_hash(dir.file("rgba.exr"), 2));

  // Version 3 hashes the interior pass too; version 2 never knew it, and reads such a file as its ten.
  const Film with_interior = test_film();
  const WrittenExr w = write_exr(with_interior, metadata(), dir.file("interior.exr"), all_auto);
  EXPECT_NE(w.layout[Film::kInteriorPeriod], ChannelType::kOmitted);
  EXPECT_EQ(exr_pixel_hash(dir.file("interior.exr"), 3), w.pixel_sha1);
  EXPECT_EQ(w.pixel_sha1, film_pixel_hash(with_interior, w.layout));
  EXPECT_EQ(exr_pixel_hash(dir.file("interior.exr"), 2), film_pixel_hash(with_interior));
  EXPECT_NE(exr_pixel_hash(dir.file("interior.exr"), 2), w.pixel_sha1);
}

// ------------------------------------------------------------------------------------------ farm, via CLI

const std::string kSmall = std::string(BULBFARM_TEST_DATA) + "/farm/small.json";

// small.json with `output` merged in.
std::string timeline_with_output(const TempDir& dir, const Json& output, const std::string& name = "t.json") {
  return test::small_timeline(dir, Json{{"output", output}}, name);
}

// Offset of a byte in the middle of the first chunk's compressed pixel data of a scanline EXR: past the
// header (attributes end with an empty name) and the line offset table, whose first entry is the chunk's
// offset; the chunk starts with its y (4 bytes) and its data size (4 bytes).
size_t pixel_byte_offset(const std::string& bytes, int chunks) {
  size_t at = 8;  // magic number and version
  while (bytes.at(at) != '\0') {
    at = bytes.find('\0', at) + 1;  // name
    at = bytes.find('\0', at) + 1;  // type
    int32_t size = 0;
    std::memcpy(&size, bytes.data() + at, 4);
    at += 4 + static_cast<size_t>(size);
  }
  ++at;
  uint64_t first_chunk = 0;
  std::memcpy(&first_chunk, bytes.data() + at, 8);
  EXPECT_GE(first_chunk, at + 8 * static_cast<size_t>(chunks));
  int32_t data_size = 0;
  std::memcpy(&data_size, bytes.data() + first_chunk + 4, 4);
  EXPECT_GT(data_size, 0);
  return first_chunk + 8 + static_cast<size_t>(data_size) / 2;
}

TEST(OutputOptions, OneCorruptedPixelByteIsFoundByVerifyAndResumeWithEveryCompression) {
  for (const ExrCompression compression : kAllCompressions) {
    const std::string name = compression_name(compression);
    SCOPED_TRACE(name);
    TempDir dir;
    const std::string timeline = timeline_with_output(dir, Json{{"exr", {{"compression", name}}}});
    const std::string job = dir.file("job");
    auto r = test::bulbfarm("run " + quote(timeline) + " --job " + quote(job) +
                            " --frames 0 --workers 1 --no-video");
    ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
    r = test::bulbfarm("verify " + quote(job));
    ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
    EXPECT_NE(r.out.find("0 EXRs decoded and re-hashed, 1 proven by their bytes"), std::string::npos)
        << r.out;

    const std::string exr = job + "/frames/small.0000.exr";
    std::string bytes = test::read_file(exr);
    const std::string original = bytes;
    // Chunks of 1 (none, rle, zips), 16 (zip), 32 (piz, b44a, dwaa) or
    // 256 (dwab) rows.
    const int rows = Json::parse(test::read_file(kSmall))["output"]["height"].get<int>();
    const int per_chunk = compression == ExrCompression::kZip    ? 16
                          : compression == ExrCompression::kDwab ? 256
                          : compression == ExrCompression::kPiz || compression == ExrCompression::kB44a ||
                                  compression == ExrCompression::kDwaa
                              ? 32
                              : 1;
    const size_t at = pixel_byte_offset(bytes, (rows + per_chunk - 1) / per_chunk);
    bytes[at] = static_cast<char>(bytes[at] ^ 0x5A);
    test::write_file(exr, bytes);

    for (const char* depth : {"", " --deep"}) {
      r = test::bulbfarm("verify " + quote(job) + depth);
      EXPECT_EQ(r.exit_code, 3) << depth << "\n" << r.out << r.err;
      EXPECT_NE(r.out.find("small.0000.exr: EXR"), std::string::npos) << r.out;
    }
    r = test::bulbfarm("resume " + quote(job) + " --workers 1 --no-video");
    EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
    EXPECT_NE((r.out + r.err).find("1 frame"), std::string::npos) << r.out << r.err;
    r = test::bulbfarm("verify " + quote(job) + " --deep");
    EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
    EXPECT_NE(test::read_file(exr), bytes) << "resume must have rendered the frame again";
  }
}

TEST(OutputOptions, AJobWrittenByBulbfarm02StillVerifies) {
  TempDir dir;
  const std::string job = dir.file("job");
  fs::copy(std::string(BULBFARM_TEST_DATA) + "/farm/v1-job", job, fs::copy_options::recursive);
  auto r = test::bulbfarm("verify " + quote(job));
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("2 EXRs decoded and re-hashed"), std::string::npos) << r.out;  // no seals to use
  r = test::bulbfarm("status " + quote(job));
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("2 done, 0 failed, 0 not done"), std::string::npos) << r.out;
  const std::string record = test::read_file(job + "/records/v1.0000.json");
  r = test::bulbfarm("resume " + quote(job) + " --workers 1 --no-video");
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_EQ(test::read_file(job + "/records/v1.0000.json"), record) << "a done frame is not rendered again";

  // Its frames are checked as strictly as ever: a changed pixel of an old EXR is found.
  const std::string exr = job + "/frames/v1.0001.exr";
  std::string bytes = test::read_file(exr);
  const size_t at = pixel_byte_offset(bytes, 1);  // ZIP, 16 rows: one chunk
  bytes[at] = static_cast<char>(bytes[at] ^ 0x5A);
  test::write_file(exr, bytes);
  r = test::bulbfarm("verify " + quote(job));
  EXPECT_EQ(r.exit_code, 3) << r.out << r.err;
  EXPECT_NE(r.out.find("v1.0001.exr: EXR"), std::string::npos) << r.out;
}

// The channels of an EXR, in the file's (alphabetical) order, as exrheader lists them.
std::vector<std::string> exr_channels(const std::string& path) {
  auto in = OIIO::ImageInput::open(path);
  EXPECT_TRUE(in) << path;
  if (!in) return {};
  std::vector<std::string> names = in->spec().channelnames;
  std::sort(names.begin(), names.end());
  return names;
}

// A new job writes R, G, B, A and Z where its timeline names no passes, records pixel hash version 3, and
// says so in job.json. A job made before (job.json without default_passes) keeps bulbfarm 0.3's defaults,
// every pass (but interior) in RLE, so that the frames it renders on resume are like the ones it already
// has, and they verify.
TEST(OutputOptions, NewJobsWriteRgbaAndZAndOldJobsKeepTheirPasses) {
  TempDir dir;
  const std::string job = dir.file("job");
  auto r = test::bulbfarm("run " + quote(kSmall) + " --job " + quote(job) +
                          " --frames 0-1 --workers 1 --no-video");
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  const std::vector<std::string> rgbaz = {"A", "B", "G", "R", "Z"};
  EXPECT_EQ(exr_channels(job + "/frames/small.0000.exr"), rgbaz);
  EXPECT_EQ(Json::parse(test::read_file(job + "/records/small.0000.json"))["pixel_hash_version"], 3);
  Json job_json = Json::parse(test::read_file(job + "/job.json"));
  EXPECT_EQ(job_json["default_passes"], Json({"Z", "interior"}));

  // As bulbfarm 0.3 left it: no default_passes. Frame 1 is rendered again, with every pass.
  job_json.erase("default_passes");
  test::write_file(job + "/job.json", job_json.dump(2));
  fs::remove(job + "/records/small.0001.json");
  r = test::bulbfarm("resume " + quote(job) + " --workers 1 --no-video");
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  const std::vector<std::string> ten = {"A", "B", "G", "N.X", "N.Y", "N.Z", "R", "Z", "iterations", "steps"};
  EXPECT_EQ(exr_channels(job + "/frames/small.0001.exr"), ten);
  EXPECT_EQ(exr_channels(job + "/frames/small.0000.exr"), rgbaz) << "a done frame is left alone";
  r = test::bulbfarm("verify " + quote(job) + " --deep");
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  r = test::bulbfarm("status " + quote(job));
  EXPECT_NE(r.out.find("EXR rle, RGBA half, Z auto, N auto, steps auto, iterations auto; PNG"),
            std::string::npos)
      << r.out;
  const auto header = test::run("exrheader " + quote(job + "/frames/small.0001.exr"));
  EXPECT_NE(
      header.out.find(std::string("compression (type compression): ") + exrheader_name(ExrCompression::kRle)),
      std::string::npos)
      << header.out;
}

TEST(OutputOptions, WithoutPngsTheVideoIsMadeFromTheExrs) {
  TempDir dir;
  const std::string timeline = timeline_with_output(dir, Json{{"png", false}});
  const std::string job = dir.file("job");
  auto r = test::bulbfarm("run " + quote(timeline) + " --job " + quote(job) + " --frames 0-3 --workers 1");
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  for (const auto& entry : fs::directory_iterator(job + "/frames"))
    EXPECT_NE(entry.path().extension(), ".png") << entry.path();
  const Json record = Json::parse(test::read_file(job + "/records/small.0002.json"));
  EXPECT_EQ(record["png"], "");
  EXPECT_EQ(record["png_written"], false);
  const auto probe = test::run(
      "ffprobe -v error -count_frames -select_streams v:0 -show_entries "
      "stream=nb_read_frames -of default=nokey=1:noprint_wrappers=1 " +
      quote(job + "/video/small.mp4"));
  ASSERT_EQ(probe.exit_code, 0) << probe.err;
  EXPECT_EQ(std::stoi(probe.out), 4);
  r = test::bulbfarm("verify " + quote(job) + " --deep");
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  // No temporary PNGs are left in the video directory.
  for (const auto& entry : fs::directory_iterator(job + "/video"))
    EXPECT_EQ(entry.path().filename(), "small.mp4") << entry.path();
}

TEST(OutputOptions, CheckShowsTheOutputOptions) {
  TempDir dir;
  const std::string timeline = timeline_with_output(
      dir,
      Json{{"exr", {{"compression", "dwaa"}, {"level", 60}}}, {"passes", {{"Z", "half"}}}, {"png", false}});
  const auto r = test::bulbfarm("check " + quote(timeline));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("files: EXR dwaa level 60, RGBA half, Z half; PNG off"), std::string::npos) << r.out;
  const auto defaults = test::bulbfarm("check " + quote(kSmall));
  EXPECT_NE(
      defaults.out.find(
          "files: EXR zip, RGBA half, Z auto, interior auto (where cut faces are coloured); PNG on (exact "
          "display transform: too few pixels to pay for the tables)"),
      std::string::npos)
      << defaults.out;
  // The default's choice goes by the whole job's pixels: 8 frames of 1280x720 are enough, 7 are not.
  for (const auto& [last, expected] : {std::pair{7, "; PNG on (display tables)"},
                                       std::pair{6, "; PNG on (exact display transform: too few"}}) {
    const auto sized = test::bulbfarm(
        "check " + quote(timeline_with_output(
                       dir, Json{{"width", 1280}, {"height", 720}, {"frames", {0, last}}}, "sized.json")));
    EXPECT_NE(sized.out.find(expected), std::string::npos) << last << "\n" << sized.out;
  }
  // The presets.
  for (const auto& [preset, passes] :
       {std::pair{"beauty", "RGBA half; PNG"},
        std::pair{"compositing", "RGBA half, Z auto, N auto, interior auto"},
        std::pair{"all", "RGBA half, Z auto, N auto, steps auto, iterations auto, interior auto"}}) {
    const auto r = test::bulbfarm(
        "check " + quote(timeline_with_output(dir, Json{{"passes", preset}}, std::string(preset) + ".json")));
    EXPECT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.out.find(std::string("files: EXR zip, ") + passes), std::string::npos) << preset << "\n"
                                                                                       << r.out;
  }
  const auto tables = test::bulbfarm(
      "check " + quote(timeline_with_output(dir, Json{{"display_transform", "lut"}}, "lut.json")));
  EXPECT_NE(tables.out.find("; PNG on (display tables)"), std::string::npos) << tables.out;
  const auto exact = test::bulbfarm(
      "check " + quote(timeline_with_output(dir, Json{{"display_transform", "exact"}}, "exact.json")));
  EXPECT_NE(exact.out.find("; PNG on (exact display transform)"), std::string::npos) << exact.out;
}

// The PNG's bytes as OIIO reads them (RGBA8).
std::vector<uint8_t> png_rgba(const std::string& path) {
  auto in = OIIO::ImageInput::open(path);
  EXPECT_TRUE(in) << path;
  if (!in) return {};
  const OIIO::ImageSpec& spec = in->spec();
  std::vector<uint8_t> pixels(static_cast<size_t>(spec.width) * spec.height * spec.nchannels);
  EXPECT_TRUE(in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::UINT8, pixels.data()));
  return pixels;
}

TEST(OutputOptions, DisplayTransformChoosesTablesOrTheExactProcessor) {
  // `bulbfarm render` of one frame both ways, against the same frame's codes computed here from a render
  // of the same scene (renders are deterministic): "exact" is the processor's codes exactly, "lut" the
  // tables', which differ from it somewhere (else the option would choose nothing).
  TempDir dir;
  const std::string lut = timeline_with_output(dir, Json{{"display_transform", "lut"}}, "lut.json");
  const std::string exact = timeline_with_output(dir, Json{{"display_transform", "exact"}}, "exact.json");
  for (const std::string& t : {lut, exact})
    ASSERT_EQ(test::bulbfarm("render " + quote(t) + " --out " + quote(t + ".png")).exit_code, 0);
  const Timeline timeline = Timeline::load(lut);
  const Film film = render_frame(timeline.evaluate(timeline.first_frame()), timeline.first_frame(),
                                 RenderOptions{2}, nullptr);
  DisplayOptions options;
  options.exact = true;
  EXPECT_EQ(png_rgba(exact + ".png"), display_codes(film, options));
  options.exact = false;
  EXPECT_EQ(png_rgba(lut + ".png"), display_codes(film, options));
  EXPECT_NE(png_rgba(lut + ".png"), png_rgba(exact + ".png"));
}

struct BadOutput {
  const char* label;
  Json output;
  const char* pointer;  // the field named
  const char* message;
  const char* hint;
};

TEST(OutputOptions, BadValuesExitTwoNamingTheFieldWithDidYouMean) {
  const BadOutput cases[] = {
      {"unknown compression", Json{{"exr", {{"compression", "dwaaa"}}}}, "/output/exr/compression",
       "'dwaaa' is not one of", "did you mean 'dwaa'?"},
      {"unknown pass in an array", Json{{"passes", {"Z", "steeps"}}}, "/output/passes/1",
       "unknown pass 'steeps'", "did you mean 'steps'?"},
      {"unknown pass in an object", Json{{"passes", {{"iteratons", "half"}}}}, "/output/passes/iteratons",
       "unknown pass 'iteratons'", "did you mean 'iterations'?"},
      {"unknown storage", Json{{"passes", {{"Z", "halve"}}}}, "/output/passes/Z", "'halve' is not one of",
       "did you mean 'half'?"},
      {"unknown preset", Json{{"passes", "compositng"}}, "/output/passes", "'compositng' is not one of",
       "did you mean 'compositing'?"},
      {"passes of the wrong type", Json{{"passes", 3}}, "/output/passes",
       "expected a preset name, an array of pass names or an object", "compositing"},
      {"zlib level out of range", Json{{"exr", {{"compression", "zip"}, {"level", 12}}}}, "/output/exr/level",
       "12", "level"},
      {"DWA level out of range", Json{{"exr", {{"compression", "dwab"}, {"level", 50000}}}},
       "/output/exr/level", "at most 10000", "45"},
      {"a level where there is none", Json{{"exr", {{"compression", "piz"}, {"level", 3}}}},
       "/output/exr/level", "compression 'piz' has no level", "remove"},
      {"unknown exr field", Json{{"exr", {{"compresion", "rle"}}}}, "/output/exr/compresion",
       "unknown field 'compresion'", "did you mean 'compression'?"},
      {"png not a boolean", Json{{"png", "no"}}, "/output/png", "expected", ""},
      {"display transform not a choice", Json{{"display_transform", "exactly"}}, "/output/display_transform",
       "'exactly' is not one of", "did you mean 'exact'?"},
  };
  for (const BadOutput& c : cases) {
    SCOPED_TRACE(c.label);
    TempDir dir;
    const std::string timeline = timeline_with_output(dir, c.output);
    const auto r = test::bulbfarm("check " + quote(timeline));
    EXPECT_EQ(r.exit_code, 2) << r.out << r.err;
    EXPECT_NE(r.err.find(timeline + ":"), std::string::npos) << r.err;  // file:line:col
    EXPECT_NE(r.err.find(c.pointer), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(c.message), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(c.hint), std::string::npos) << r.err;
  }
}

}  // namespace
}  // namespace bulbfarm
