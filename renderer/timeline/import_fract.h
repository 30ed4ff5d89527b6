// `bulbfarm import-fract`: translates a Mandelbulber2 (2.20 and earlier) settings file, a .fract, into a
// bulbfarm timeline that frames the same picture: the formula or hybrid with its parameters (mapped through
// the formula catalogue's mandelbulber2_key entries, so that the import follows the registry), iterations,
// bailout and Julia constant, the camera, the image size, the detail and step settings, the main light, and
// the keyframed camera and formula parameters as tracks.
//
// What would change the shape and has no bulbfarm counterpart (a formula bulbfarm lacks, a formula key it
// does not map, interior mode, a fisheye, ...) is refused with Error(kBadInput) at FILE:LINE:COL of the
// .fract. What only changes the look (colours, materials, fog, glow, ...) is listed as warnings. The result
// is checked with bulbfarm's own parser before it is returned; a value bulbfarm refuses is reported at the
// .fract line it came from.
#pragma once

#include <string>
#include <vector>

#include "base/json_doc.h"

namespace bulbfarm {

struct FractImport {
  Json timeline;                      // a scene, or a timeline ("version": 1 and "tracks") if keyframed
  std::vector<std::string> warnings;  // "FILE:LINE: warning: ..." in file order, one per setting
  std::string summary;                // one line for people: the formula, size, frames, tracks
};

// `file_name` names the text in messages. Throws Error(kBadInput) with the .fract location.
FractImport import_fract_text(const std::string& text, const std::string& file_name);
// Reads `path` (Error(kBadInput) if it cannot be read) and imports it.
FractImport import_fract_file(const std::string& path);

}  // namespace bulbfarm
