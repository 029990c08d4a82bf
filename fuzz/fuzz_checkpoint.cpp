// A checkpoint, loaded into a run of fuzz/checkpoint_run.json made at start-up (scripts/fuzz.sh
// seeds the corpus with that run's checkpoint.bin). The first byte picks the mode: even, the rest is the file as it is (the frame's checks); odd,
// the rest is a payload that gets a valid frame, so mutations reach the payload's own checks.
#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <sstream>
#include <memory>
#include <stdexcept>
#include <string>

#include "bench/checkpoint.h"
#include "bench/trainer.h"

namespace {
std::unique_ptr<ocean::bench::Trainer> run;
}

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  ocean::bench::Config c = ocean::bench::load_config(OCEAN_FUZZ_DIR "/checkpoint_run.json");
  c.run_dir = (std::filesystem::temp_directory_path() /
               ("ocean_fuzz_checkpoint_" + std::to_string(getpid())))
                  .string();
  std::filesystem::remove_all(c.run_dir);
  run = std::make_unique<ocean::bench::Trainer>(c);
  std::ostringstream progress;
  run->run(progress);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  const std::string_view rest(reinterpret_cast<const char*>(data) + 1, size - 1);
  const std::string bytes = data[0] % 2 ? ocean::bench::frame_checkpoint(rest) : std::string(rest);
  try {
    run->load_checkpoint_bytes(bytes, "input");
  } catch (const std::runtime_error&) {
  }
  return 0;
}
