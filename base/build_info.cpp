#include "base/build_info.h"

namespace bulbfarm {

std::string version() { return BULBFARM_VERSION; }

}  // namespace bulbfarm
