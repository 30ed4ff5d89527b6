#include "base/temp_path.h"

#include <unistd.h>

#include <filesystem>

namespace bulbfarm {

std::string temp_path_for(const std::string& path) {
  namespace fs = std::filesystem;
  const fs::path p(path);
  const fs::path dir = p.parent_path().empty() ? fs::path(".") : p.parent_path();
  std::string name = ".";  // appended, not "." + ...: GCC 12 gives a false -Wrestrict for the latter
  name += p.filename().string();
  name += ".tmp-" + std::to_string(::getpid());
  return (dir / name).string();
}

bool is_temp_name(const std::string& name) {
  return !name.empty() && name[0] == '.' && name.find(".tmp-") != std::string::npos;
}

bool is_temp_name_of(const std::string& name, int pid) {
  const std::string suffix = ".tmp-" + std::to_string(pid);
  return is_temp_name(name) && name.size() > suffix.size() &&
         name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0;
}

}  // namespace bulbfarm
