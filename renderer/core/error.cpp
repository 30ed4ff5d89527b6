#include "renderer/core/error.h"

namespace bulbfarm {

std::string Error::format() const {
  std::string out;
  if (!where_.file.empty()) {
    out += where_.file;
    if (where_.line > 0) out += ":" + std::to_string(where_.line) + ":" + std::to_string(where_.column);
    out += ": ";
  }
  out += "error: ";
  if (!pointer_.empty()) out += "at " + pointer_ + ": ";
  out += what();
  if (!hint_.empty()) out += "\n  hint: " + hint_;
  return out;
}

}  // namespace bulbfarm
