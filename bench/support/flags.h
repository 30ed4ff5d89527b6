// The benchmark programs' command lines: "--flag value" pairs, each value given to its flag's handler.
#pragma once

#include <functional>
#include <map>
#include <string>

namespace bulbfarm::bench {

// An unknown flag is Error(kBadInput) with `usage` as the hint.
using FlagHandlers = std::map<std::string, std::function<void(const std::string&)>>;
void parse_flags(int argc, char** argv, const FlagHandlers& flags, const std::string& usage);
// A count that must be at least 1 (threads, repetitions, a frame step).
int at_least_one(const std::string& value);

}  // namespace bulbfarm::bench
