// Runs the built `ocean` program (its path comes from the build as OCEAN_BINARY).
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>

namespace {

struct Result {
  int exit_code = -1;  // the program's exit status
  std::string out;     // what it printed on stdout
};

Result run_ocean(const std::string& args) {
  const std::string command = std::string(OCEAN_BINARY) + " " + args + " 2>/dev/null";
  Result result;
  std::FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) return result;
  char buffer[4096];
  size_t n;
  while ((n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0) result.out.append(buffer, n);
  const int status = pclose(pipe);
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return result;
}

TEST(OceanMain, DescribePrintsEachRobotAsJson) {
  for (const char* robot : {"half-cheetah", "point-robot"}) {
    const Result result = run_ocean(std::string("describe ") + robot);
    EXPECT_EQ(result.exit_code, 0) << robot;
    const nlohmann::json j = nlohmann::json::parse(result.out);
    EXPECT_EQ(j["robot"], robot);
  }
}

TEST(OceanMain, UnknownRobotIsAUsageError) {
  const Result result = run_ocean("describe unicorn");
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_TRUE(result.out.empty());
}

}  // namespace
