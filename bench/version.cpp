#include "bench/version.h"

#include "ocean_version.h"  // generated at build time (cmake/version.cmake)

namespace ocean::bench {

const char* program_version() {
  return OCEAN_VERSION;
}

}  // namespace ocean::bench
