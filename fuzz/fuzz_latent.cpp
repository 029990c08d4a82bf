// The latent-space spec (the `latent` and `local_latent` keys): JSON text -> LatentSpace.
#include <cstdint>
#include <string>

#include "ocean/latent_space.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const nlohmann::json spec =
      nlohmann::json::parse(data, data + size, nullptr, /*allow_exceptions=*/false);
  if (spec.is_discarded()) return 0;
  try {
    const ocean::LatentSpace space = ocean::LatentSpace::from_json(spec);
    // What the agents size their networks from, and the spec written back.
    if (space.output_width() <= 0 || space.sample_width() <= 0) __builtin_trap();
    if (ocean::LatentSpace::from_json(space.to_json()).to_json() != space.to_json())
      __builtin_trap();
  } catch (const std::invalid_argument&) {
  }
  return 0;
}
