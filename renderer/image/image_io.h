// Film -> files and hashes. Scene-linear EXR with passes through OpenImageIO; display-referred PNG through
// OpenColorIO with the project's config (config/ocio/config.ocio) or the user's $OCIO. Files are published
// atomically: written to a temporary name in the same directory, then renamed.
#pragma once

#include <string>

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

// EXR: half R,G,B,A; float Z, N.X, N.Y, N.Z, steps, iterations; chromaticities (Rec.709), framesPerSecond,
// and bulbfarm:frame, bulbfarm:sceneHash, bulbfarm:build attributes. Throws Error on I/O failure.
void write_exr(const Film& film, const FrameMetadata& meta, const std::string& path);

// PNG, 8-bit sRGB-encoded RGBA via OCIO (scene-linear -> display/view), tagged sRGB. Unknown display or
// view: Error(kBadInput) listing the available ones; missing or broken OCIO config: Error(kFailure).
void write_png(const Film& film, const DisplayOptions& display, const std::string& path);

// Writes whichever the extension says (.exr or .png); anything else is bad input.
void write_image(const Film& film, const FrameMetadata& meta, const DisplayOptions& display,
                 const std::string& path);

// SHA-1 of the pixels exactly as the EXR stores them (RGBA rounded to half), channels in Film order,
// computed with OIIO's computePixelHashSHA1 at a fixed block size. Equal to exr_pixel_hash(file) of the EXR.
std::string film_pixel_hash(const Film& film);
// The same hash, read back from an EXR written by write_exr. Throws Error if unreadable or channels missing.
std::string exr_pixel_hash(const std::string& path);

}  // namespace bulbfarm
