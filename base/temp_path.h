// The temporary name every published file is written under before its rename: "<dir>/.<name>.tmp-<pid>".
// One definition, because the farm's sweep of leftovers (is_temp_name) must recognise the names the image
// writers and the farm's own publish_file both use.
#pragma once

#include <string>

namespace bulbfarm {

std::string temp_path_for(const std::string& path);
bool is_temp_name(const std::string& file_name);
// Whether `file_name` is a temporary name written by process `pid`.
bool is_temp_name_of(const std::string& file_name, int pid);

}  // namespace bulbfarm
