// A config file with `extends` and `key=value` overrides, as `ocean train` reads them. The input
// is sections split by a line "----": config.json, base.json (which config.json may extend, as
// may base.json itself), then one override per line.
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "bench/config.h"
#include "fuzz/sections.h"
#include "ocean/latent_space.h"
#include "tasks/registry.h"

namespace {

const std::filesystem::path& folder() {
  return ocean::fuzz::scratch_folder("ocean_fuzz_config");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::vector<std::string> sections = ocean::fuzz::split_sections(data, size, 2);
  std::ofstream(folder() / "config.json", std::ios::binary) << sections[0];
  std::ofstream(folder() / "base.json", std::ios::binary) << sections[1];
  try {
    ocean::bench::Config c = ocean::bench::load_config((folder() / "config.json").string());
    for (size_t s = 2; s < sections.size(); ++s) {
      std::istringstream lines(sections[s]);
      for (std::string line; std::getline(lines, line);) ocean::bench::apply_override(c, line);
    }
    ocean::bench::validate(c);
    ocean::LatentSpace::from_json(c.latent, "latent");
    ocean::LatentSpace::from_json(c.local_latent, "local_latent");
    ocean::tasks::make_family(c.task, c.task_params);
  } catch (const std::invalid_argument&) {
  } catch (const std::runtime_error&) {
  }
  return 0;
}
