// Film -> files and hashes. Scene-linear EXR with passes through OpenEXR; display-referred PNG through
// OpenColorIO with the project's config (config/ocio/config.ocio) or the user's $OCIO, written by libpng.
// Files are published atomically: written to a temporary name in the same directory, then renamed.
#pragma once

#include <string>
#include <vector>

#include "renderer/render/film.h"

namespace bulbfarm {

struct DisplayOptions {
  std::string display;  // empty: the config's default display ("sRGB")
  std::string view;     // empty: the display's default view ("ACES SDR")
  // false: the picture as rendered: the premultiplied film over black, opaque (alpha 255). The renderer puts
  //        the background into RGB with alpha 0, so this is the one that shows the background.
  // true:  a cut-out: colour un-premultiplied, alpha = the film's coverage (PNG alpha is straight).
  bool matte = false;
};

// Path of the OCIO config in use: $OCIO if set, else the project's own.
std::string ocio_config_path();

// Threads that writing (EXR compression, PNG colour conversion) and hashing may use; 0 (the default): all
// cores. A farm worker given N render threads passes N, so that workers x threads stays the machine's core
// count. Call before the first image is written: OpenEXR's pool is sized once.
void set_image_threads(int threads);

// EXR: half R,G,B,A; float Z, N.X, N.Y, N.Z, steps, iterations; chromaticities (Rec.709), framesPerSecond,
// and bulbfarm:frame, bulbfarm:sceneHash, bulbfarm:build attributes. Throws Error on I/O failure.
void write_exr(const Film& film, const FrameMetadata& meta, const std::string& path);

// PNG, 8-bit sRGB-encoded RGBA via OCIO (scene-linear -> display/view), tagged sRGB. Unknown display or
// view: Error(kBadInput) listing the available ones; missing or broken OCIO config: Error(kFailure).
void write_png(const Film& film, const DisplayOptions& display, const std::string& path);

// The film as write_png shows it (over black, opaque), before 8-bit rounding: display-encoded R, G, B in
// [0, 1], interleaved, rows top to bottom. For measuring what a frame looks like (renderer/image/look.h).
std::vector<float> display_rgb(const Film& film, const DisplayOptions& display = {});

// Writes whichever the extension says (.exr or .png); anything else is bad input.
void write_image(const Film& film, const FrameMetadata& meta, const DisplayOptions& display,
                 const std::string& path);

// The pixel hash: part of the file format contract (records, golden files and `bulbfarm verify` compare
// it), so it is defined here in full and never changes silently. It is the SHA-1, as 40 upper-case hex
// digits, of these bytes:
//   rows top to bottom, in each row pixels left to right, for each pixel the ten channels in
//   Film::kChannels order (R, G, B, A, Z, N.X, N.Y, N.Z, steps, iterations), each as a little-endian
//   IEEE float32; R, G, B and A first rounded to half (round to nearest even, as the EXR stores them;
//   the other channels as stored, float).
// Nothing else (no size, no attributes). Equivalently: OIIO's computePixelHashSHA1(buf, "", ROI::All(),
// blocksize 0) of the interleaved float buffer. From an EXR, in Python (Debian: python3-openimageio and
// python3-numpy, under /usr/bin/python3):
//   import OpenImageIO as oiio, hashlib, numpy as np
//   names = ["R", "G", "B", "A", "Z", "N.X", "N.Y", "N.Z", "steps", "iterations"]
//   exr = oiio.ImageInput.open(path); spec = exr.spec()
//   pixels = exr.read_image(0, 0, 0, spec.nchannels, "float")[:, :, [spec.channelindex(n) for n in names]]
//   print(hashlib.sha1(np.ascontiguousarray(pixels, "<f4").tobytes()).hexdigest().upper())
// (R, G, B, A are halves in the file, so reading them as float is exact.) Both functions below stream
// the image in strips of rows; the result depends neither on the strip size nor on the thread count.
// Before this definition, bulbfarm 0.1.0 used OIIO's block-wise hash (blocks of 64 rows): the same digest
// for images up to 64 rows tall, a different one for taller images.
std::string film_pixel_hash(const Film& film);
// The same hash, read back from an EXR written by write_exr (channels by name; other channels are ignored).
// Unreadable: Error(kFailure); one of the ten channels missing: Error(kBadInput).
std::string exr_pixel_hash(const std::string& path);

}  // namespace bulbfarm
