// The program's version names a commit: seven hex digits (and "+changes" for a build of changed
// sources), or "unknown" outside a git checkout.
#include "bench/version.h"

#include <gtest/gtest.h>

#include <regex>
#include <string>

namespace ocean::bench {
namespace {

TEST(Version, NamesACommit) {
  const std::string v = program_version();
  EXPECT_TRUE(std::regex_match(v, std::regex("[0-9a-f]{7}(\\+changes)?|unknown"))) << v;
}

}  // namespace
}  // namespace ocean::bench
