// The job directory's files are JSON written by bulbfarm but read as untrusted input; their messages name
// the file themselves and need only what the parser found, not its exception's name.
#pragma once

#include <string>

#include "base/json_doc.h"

namespace bulbfarm::farm {

// e.what() without nlohmann's "[json.exception.parse_error.101] " prefix: "FILE is not valid JSON: parse
// error at line 3, column 1: ..." reads as a sentence about FILE.
inline std::string json_error_text(const Json::exception& e) {
  std::string text = e.what();
  const size_t end = text.find("] ");
  if (text.rfind("[json.exception.", 0) == 0 && end != std::string::npos) text.erase(0, end + 2);
  return text;
}

}  // namespace bulbfarm::farm
