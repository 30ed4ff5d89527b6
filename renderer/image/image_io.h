// Film -> files and hashes. Scene-linear EXR with passes through OpenEXR; display-referred PNG through
// OpenColorIO with the project's config (config/ocio/config.ocio) or the user's $OCIO, written by libpng.
// Files are published atomically: written to a temporary name in the same directory, then renamed.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "renderer/render/film.h"
#include "renderer/scene/scene.h"

namespace bulbfarm {

struct DisplayOptions {
  std::string display;  // empty: the config's default display ("sRGB")
  std::string view;     // empty: the display's default view ("ACES SDR")
  // false: the picture as rendered: the premultiplied film over black, opaque (alpha 255). The renderer puts
  //        the background into RGB with alpha 0, so this is the one that shows the background.
  // true:  a cut-out: colour un-premultiplied, alpha = the film's coverage (PNG alpha is straight).
  bool matte = false;
  // false: the display transform through tables baked once per process from the processor (DisplayLut:
  //        within a code value of it, at a fraction of its cost); true: the OCIO processor per pixel.
  bool exact = false;
  // A directory for the baked tables (a job's cache/, or the user's cache for `bulbfarm render`), named by
  // the OCIO processor's cache ID, so that a process loads them (~10 ms) instead of baking them (~70 ms).
  // Empty: baked in memory, once per process. A missing, unreadable or altered file is baked again.
  std::string lut_cache{};
};

// Path of the OCIO config in use: $OCIO if set, else the project's own.
std::string ocio_config_path();

// Threads that writing (EXR compression, PNG colour conversion) and hashing may use; 0 (the default): all
// cores. A farm worker given N render threads passes N, so that workers x threads stays the machine's core
// count. Call before the first image is written: OpenEXR's pool is sized once.
void set_image_threads(int threads);

// What one EXR stores of each Film channel (Film::kChannels order).
enum class ChannelType { kOmitted, kHalf, kFloat };
using ExrLayout = std::array<ChannelType, Film::kChannelCount>;

// bulbfarm 0.2's EXR, before output options: ZIP (zlib level 4), R,G,B,A half, the six other channels float.
// The default of write_exr, and the layout film_pixel_hash(film) hashes.
ExrSettings legacy_exr_settings();
// The layout write_exr uses for `film` under `settings`: R,G,B,A half; a pass's channels omitted, half or
// float as asked; PassStorage::kAuto is half where half holds every value of that pass in this frame
// exactly (so the decision is a pure function of the frame), float otherwise.
ExrLayout exr_layout(const Film& film, const ExrSettings& settings);
// The Film channels a pass writes: Z one, N three (N.X, N.Y, N.Z), steps and iterations one each, interior
// two.
int pass_channel_count(Pass pass);
// Whether the compression can change a value: b44a (half channels), dwaa and dwab.
bool is_lossy(ExrCompression compression);

// What write_exr published, both computed from the very bytes it renamed into place.
struct WrittenExr {
  ExrLayout layout{};
  std::string pixel_sha1;  // the pixel hash (below) of the file's decoded pixels, kPixelHashVersion
  std::string seal;        // exr_seal (below) of the file's bytes and pixel_sha1
};

// EXR: half R,G,B,A plus the passes `settings` asks for; chromaticities (Rec.709), framesPerSecond, and
// bulbfarm:frame, bulbfarm:sceneHash, bulbfarm:build attributes. The file is encoded in memory, decoded
// again from those bytes (the returned pixel hash describes the file, not the film; with a lossless method
// the decoded values must also be the film's, bit for bit as the layout stores them), then published.
// Throws Error on I/O failure, and if a lossless file does not decode to the film.
WrittenExr write_exr(const Film& film, const FrameMetadata& meta, const std::string& path,
                     const ExrSettings& settings = legacy_exr_settings());

// PNG, 8-bit sRGB-encoded RGBA via OCIO (scene-linear -> display/view, through its DisplayLut unless
// display.exact or the tables' self-check failed), tagged sRGB. Unknown display or
// view: Error(kBadInput) listing the available ones; missing or broken OCIO config: Error(kFailure).
void write_png(const Film& film, const DisplayOptions& display, const std::string& path);

// Checks that `display` names a display and view of the OCIO config, as write_png would (the same errors),
// for callers that must refuse a bad --display or --view before rendering, or when no PNG is written.
void check_display(const DisplayOptions& display);

// The RGBA8 bytes write_png stores for `film` under `display` (rows top to bottom): for comparing the
// display tables with the exact processor (tests, bulbfarm_bench_output).
std::vector<uint8_t> display_codes(const Film& film, const DisplayOptions& display = {});
// How the tables for `display` were baked, with their self-check (DisplayLut::describe()).
std::string display_lut_description(const DisplayOptions& display = {});

// The film as write_png shows it (over black, opaque), before 8-bit rounding: display-encoded R, G, B in
// [0, 1], interleaved, rows top to bottom. For measuring what a frame looks like (renderer/image/look.h).
std::vector<float> display_rgb(const Film& film, const DisplayOptions& display = {});

// The extension of `path` in lower case, with its dot (".exr", ".png"): what write_image goes by.
std::string image_extension(const std::string& path);

// Writes whichever the extension says (.exr with `exr`, or .png); anything else is bad input. Returns the
// pixel hash of what the file stores (an EXR's, kPixelHashVersion), or of the film's full layout for a PNG.
std::string write_image(const Film& film, const FrameMetadata& meta, const DisplayOptions& display,
                        const std::string& path, const ExrSettings& exr = legacy_exr_settings());

// An EXR's R, G, B, A (straight from the file, as scene-linear floats) as a Film whose other planes are zero:
// enough for write_png, to make the video's frames from EXRs when the job writes no PNGs.
Film read_exr_rgba(const std::string& path);

// The pixel hash: part of the file format contract (records, golden files, `bulbfarm compare` and
// `bulbfarm verify` compare it), so it is defined here in full and never changes silently. Records say which
// version they hold (farm/record.h, "pixel_hash_version"; a record without it holds version 1).
//
// Version 3 (bulbfarm 0.4: the interior pass; RGBA and Z by default): the SHA-1, as 40 upper-case hex
// digits, of these bytes:
//   rows top to bottom, in each row pixels left to right, for each pixel the channels of Film::kChannels
//   that the file stores (R, G, B, A always; then whichever of Z, N.X, N.Y, N.Z, steps, iterations,
//   interior.period, interior.attraction it has), in that order, each as the little-endian IEEE float32 of
//   the value the file decodes to; R, G, B and A rounded to half (round to nearest even) first.
// So it is defined over what the file stores: a half pass hashes its half values, and a lossy compression
// (b44a, dwaa, dwab) hashes the decoded pixels, not the film that was given to the encoder. Decoding is a
// pure function of the file's bytes, so the same file always has the same hash on every machine.
//
// Version 2 (bulbfarm 0.3, with output options): the same, over the first ten of those channels only (no
// interior pass existed). On every file without the interior channels (every file of bulbfarm 0.3) versions
// 2 and 3 are the same bytes and so the same digest. The version moved on so that a bulbfarm 0.3 reading
// a 0.4 record says it does not know the version, instead of calling a file with an interior pass corrupt.
//
// Nothing else is hashed (no size, no attributes, no compression). Equivalently: OIIO's
// computePixelHashSHA1(buf, "", ROI::All(), blocksize 0) of the interleaved float buffer of those channels.
// From an EXR, in Python (Debian: python3-openimageio and python3-numpy, under /usr/bin/python3):
//   import OpenImageIO as oiio, hashlib, numpy as np
//   exr = oiio.ImageInput.open(path); spec = exr.spec()
//   names = [n for n in ["R", "G", "B", "A", "Z", "N.X", "N.Y", "N.Z", "steps", "iterations",
//                        "interior.period", "interior.attraction"] if n in spec.channelnames]
//   pixels = exr.read_image(0, 0, 0, spec.nchannels, "float")[:, :, [spec.channelindex(n) for n in names]]
//   print(hashlib.sha1(np.ascontiguousarray(pixels, "<f4").tobytes()).hexdigest().upper())
// (the half channels are exact as float). The functions below stream the image in strips of rows; the
// result depends neither on the strip size nor on the thread count. Before version 1, bulbfarm 0.1.0 used
// OIIO's block-wise hash (blocks of 64 rows): the same digest for images up to 64 rows tall.
//
// The file's bytes are hashed too, in the seal below, but only to prove cheaply that a file is still the
// one whose pixels were hashed at publication: file bytes are not reproducible (attributes name the build),
// so they are never an identity across builds or machines.
constexpr int kPixelHashVersion = 3;

// The seal of an EXR and its pixel hash: the SHA-1 (40 lower-case hex digits) of the file's bytes followed
// by the 40 characters of `pixel_sha1`; in a shell, `(cat FILE; printf %s PIXEL_SHA1) | sha1sum`. write_exr
// computes it from the bytes it decoded for the pixel hash, so an unchanged file with an unchanged record
// reproduces it, and a change to either (a truncated or altered file, an edited pixel hash) does not.
// Throws Error(kFailure) if the file cannot be read.
std::string exr_seal(const std::string& path, const std::string& pixel_sha1);

// The hash of `film` as an EXR of `layout` stores it losslessly; with no layout, the full layout of
// legacy_exr_settings() (the version-1 hash of a render, pinned by the golden tests).
std::string film_pixel_hash(const Film& film);
std::string film_pixel_hash(const Film& film, const ExrLayout& layout);
// The hash of an EXR's decoded pixels (channels by name; channels not in Film::kChannels are ignored).
// Unreadable or truncated: Error(kFailure); R, G, B or A missing (version 1: any of the ten):
// Error(kBadInput). `version` is 1, 2 or 3.
std::string exr_pixel_hash(const std::string& path, int version = kPixelHashVersion);

}  // namespace bulbfarm
