#pragma once
// Shared by the fuzz targets whose input is several files: the input split into sections at
// lines "----" (at least `min_sections`, the missing ones empty), and a scratch folder of this
// process to write them into.
#include <unistd.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

namespace ocean::fuzz {

inline std::vector<std::string> split_sections(const uint8_t* data, size_t size,
                                               size_t min_sections) {
  std::vector<std::string> sections(1);
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  for (std::string line; std::getline(in, line);) {
    if (line == "----")
      sections.emplace_back();
    else
      sections.back() += line + "\n";
  }
  sections.resize(std::max(sections.size(), min_sections));
  return sections;
}

/// A folder of this process under the temp directory, made on first use (one per process: a
/// fuzz target is a process of its own).
inline const std::filesystem::path& scratch_folder(const char* name) {
  static const std::filesystem::path dir = [name] {
    auto d = std::filesystem::temp_directory_path() /
             (std::string(name) + "_" + std::to_string(getpid()));
    std::filesystem::create_directories(d);
    return d;
  }();
  return dir;
}

}  // namespace ocean::fuzz
