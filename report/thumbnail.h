// Contact-sheet thumbnails: a frame's display PNG downsampled by OpenImageIO with a proper filter, written
// once per frame version (the name holds the PNG's hash, so a re-rendered frame gets a new thumbnail and a
// browser's cache is never stale).
#pragma once

#include <string>

namespace bulbfarm::report {

// Writes `jpg_path` (through a temporary name and a rename) from `png_path`, `width` pixels wide, height
// by the frame's aspect. Returns an empty string on success, else what went wrong (the report shows it on
// the frame's card; a thumbnail is never a reason to fail the report, less still the render).
std::string make_thumbnail(const std::string& png_path, const std::string& jpg_path, int width);

}  // namespace bulbfarm::report
