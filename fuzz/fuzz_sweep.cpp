// A sweep spec, as `ocean sweep SPEC.json` reads it (axes expanded into runs, each run's config
// checked, nothing written). The input is sections split by a line "----": spec.json, then
// preset.json (seed specs name it as their preset; a mutated spec may name anything).
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "bench/sweep.h"
#include "fuzz/sections.h"

namespace {

const std::filesystem::path& folder() {
  return ocean::fuzz::scratch_folder("ocean_fuzz_sweep");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::vector<std::string> sections = ocean::fuzz::split_sections(data, size, 2);
  std::ofstream(folder() / "spec.json", std::ios::binary) << sections[0];
  std::ofstream(folder() / "preset.json", std::ios::binary) << sections[1];
  try {
    const ocean::bench::Sweep sweep = ocean::bench::load_sweep_spec(
        (folder() / "spec.json").string(), (folder() / "sweep").string());
    if (sweep.runs.empty()) __builtin_trap();  // an empty axis is an error, not an empty sweep
    if (std::filesystem::exists(folder() / "sweep")) __builtin_trap();  // reading wrote nothing
  } catch (const std::invalid_argument&) {
  } catch (const std::runtime_error&) {
  }
  return 0;
}
