// JSON -> Scene, strictly: unknown fields (with did-you-mean), wrong types, out-of-range values, NaN/Inf
// and empty object lists are errors that name file:line:col and the JSON pointer (see json_doc.h).
#pragma once

#include <string>

#include "base/json_doc.h"
#include "renderer/scene/scene.h"

namespace bulbfarm {

// Top-level keys that belong to the timeline layer ("version", "tracks", "zoom"); parse_scene accepts and
// ignores them so that a timeline file is also a scene file. The list ends with nullptr.
extern const char* const kTimelineKeys[];

Scene parse_scene(const JsonDoc& doc);

// Parses one object node (leaf or CSG) at `pointer`; used by parse_scene and by tests.
Object parse_object(const JsonDoc& doc, const std::string& pointer);

// Human-readable multi-line summary for `bulbfarm check`.
std::string describe_scene(const Scene& scene);
// "zips", "auto": the names output.exr.compression and output.passes take in the file.
const char* compression_name(ExrCompression compression);
const char* pass_storage_name(PassStorage storage);
// One line: "EXR zips, RGBA half, Z float; PNG on" (check, status).
std::string describe_output_files(const OutputSettings& output);

// SHA-1 (hex) of a JSON value dumped canonically (sorted keys, shortest round-trip numbers).
std::string json_sha1(const Json& value);

}  // namespace bulbfarm
