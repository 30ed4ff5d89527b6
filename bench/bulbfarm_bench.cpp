// bulbfarm_bench: the same benchmark as `bulbfarm bench` (renderer/render/benchmark.h), as its own program.
// The peak-RSS figure runs the bulbfarm binary as a child: by default the one next to this build
// (../app/bulbfarm), or --bulbfarm PATH.
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <string>

#include "renderer/core/error.h"
#include "renderer/render/benchmark.h"

namespace {

const char* kUsage =
    "usage: bulbfarm_bench [--json] [--quick] [--scene FILE] [--frame N] [--width W --height H]\n"
    "                      [--repetitions N] [--bulbfarm PATH] [--no-rss]\n";

int to_int(const std::string& flag, const char* value, long lowest = 1, long highest = 16384) {
  char* end = nullptr;
  const long v = value ? std::strtol(value, &end, 10) : 0;
  if (!value || *end != '\0' || v < lowest || v > highest)
    throw bulbfarm::bad_input(
        flag + " needs a whole number from " + std::to_string(lowest) + " to " + std::to_string(highest),
        kUsage);
  return static_cast<int>(v);
}

}  // namespace

int main(int argc, char** argv) {
  try {
    bulbfarm::BenchOptions options;
    bool json = false, rss = true;
    for (int i = 1; i < argc; ++i) {
      const std::string a = argv[i];
      const char* next = i + 1 < argc ? argv[i + 1] : nullptr;
      if (a == "--json")
        json = true;
      else if (a == "--quick")
        options.quick = true;
      else if (a == "--no-rss")
        rss = false;
      else if (a == "--scene" && next)
        options.scene_path = argv[++i];
      else if (a == "--bulbfarm" && next)
        options.render_exe = argv[++i];
      else if (a == "--frame")
        options.frame = to_int(a, next, 0, 1000000000), ++i;
      else if (a == "--width")
        options.width = to_int(a, next), ++i;
      else if (a == "--height")
        options.height = to_int(a, next), ++i;
      else if (a == "--repetitions")
        options.repetitions = to_int(a, next), ++i;
      else if (a == "--help" || a == "-h") {
        std::fputs(kUsage, stdout);
        return 0;
      } else {
        throw bulbfarm::bad_input("unknown argument '" + a + "'", kUsage);
      }
    }
    if (!rss) {
      options.render_exe.clear();
    } else if (options.render_exe.empty()) {
      namespace fs = std::filesystem;
      const fs::path self = fs::read_symlink("/proc/self/exe");
      const fs::path sibling = self.parent_path().parent_path() / "app" / "bulbfarm";
      if (!fs::exists(sibling))
        throw bulbfarm::bad_input(
            "cannot find the bulbfarm binary at " + sibling.string() + " for the peak-RSS figure",
            "pass --bulbfarm PATH, or --no-rss to skip that figure");
      options.render_exe = sibling.string();
    }
    options.progress = [](const std::string& line) { std::fprintf(stderr, "bench: %s\n", line.c_str()); };
    const nlohmann::ordered_json report = bulbfarm::run_benchmark(options);
    if (json)
      std::printf("%s\n", report.dump(2).c_str());
    else
      std::fputs(bulbfarm::format_benchmark(report).c_str(), stdout);
    return 0;
  } catch (const bulbfarm::Error& e) {
    std::fprintf(stderr, "bulbfarm_bench: %s\n", e.format().c_str());
    return static_cast<int>(e.code());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bulbfarm_bench: error: %s\n", e.what());
    return 1;
  }
}
