#include "renderer/core/error.h"

namespace bulbfarm {

std::string Error::format() const {
  // Built with append() only: GCC 12 warns falsely (-Wrestrict) on "literal" + std::string chains here.
  std::string out;
  if (!where_.file.empty()) {
    out.append(where_.file);
    if (where_.line > 0) {
      out.append(":").append(std::to_string(where_.line));
      out.append(":").append(std::to_string(where_.column));
    }
    out.append(": ");
  }
  out.append("error: ");
  if (!pointer_.empty()) out.append("at ").append(pointer_).append(": ");
  out.append(what());
  if (!hint_.empty()) out.append("\n  hint: ").append(hint_);
  return out;
}

}  // namespace bulbfarm
