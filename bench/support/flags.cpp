#include "bench/support/flags.h"

#include <algorithm>
#include <cstdlib>

#include "renderer/core/error.h"

namespace bulbfarm::bench {

void parse_flags(int argc, char** argv, const FlagHandlers& flags, const std::string& usage) {
  for (int i = 1; i + 1 < argc; i += 2) {
    const auto handler = flags.find(argv[i]);
    if (handler == flags.end()) throw bad_input(std::string("unknown option ") + argv[i], usage);
    handler->second(argv[i + 1]);
  }
}

int at_least_one(const std::string& value) { return std::max(1, std::atoi(value.c_str())); }

}  // namespace bulbfarm::bench
