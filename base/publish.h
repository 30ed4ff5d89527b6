// Publishing a file: it is written under its temporary name in the same directory (temp_path.h), then
// renamed onto its path, so that no reader ever sees half a file under the real name. The one way every
// file of a job reaches its place: frames, records, job.json, reports, videos.
#pragma once

#include <functional>
#include <string>

namespace bulbfarm {

enum class Durability {
  kRenamed,  // in place once renamed; a power loss may still lose its bytes (a frame: resume re-proves it)
  kSynced,   // the file and then its directory fsync'd before returning (what the farm's bookkeeping needs)
};

// `write` writes the file at the path it is given, the temporary one. `path` is followed through symbolic
// links, so that a link keeps naming the published file. On any failure the temporary file is removed and
// the error passed on; a failure of the publication itself is Error(kFailure) "cannot write PATH: reason".
void publish_with(const std::string& path, const std::function<void(const std::string& temp)>& write,
                  Durability durability);

// `contents` as the whole file, published with publish_with.
void publish_bytes(const std::string& path, const std::string& contents, Durability durability);

}  // namespace bulbfarm
