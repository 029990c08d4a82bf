#include "bench/metrics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

namespace ocean::bench {
namespace {

std::string temp_dir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("ocean_metrics_test_" + name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir.string();
}

// read_metrics_csv is MetricsLog's writer inverted: same rows, a missing field stays missing.
TEST(MetricsLog, ReadBackGivesTheRowsWritten) {
  const std::string dir = temp_dir("roundtrip");
  MetricsLog log(dir);
  log.append({{"iteration", 1}, {"test_return", -20.25}}, {{"iteration", 1}});
  log.append({{"iteration", 2}, {"kl", 0.1}, {"test_return", std::nan("")}}, {{"iteration", 2}});
  const std::vector<Row> rows = read_metrics_csv(dir + "/metrics.csv");
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].at("test_return"), -20.25);
  EXPECT_EQ(rows[0].count("kl"), 0u);
  EXPECT_EQ(rows[1].at("kl"), 0.1);
  EXPECT_TRUE(std::isnan(rows[1].at("test_return")));
}

TEST(MetricsLog, MalformedFileIsAnErrorNamingFileAndLine) {
  const std::string path = temp_dir("bad") + "/metrics.csv";
  std::ofstream(path) << "iteration,test_return\n1,-3\n2,oops\n";
  try {
    read_metrics_csv(path);
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path + ": line 3"), std::string::npos) << e.what();
  }
  EXPECT_THROW(read_metrics_csv(path + ".missing"), std::runtime_error);
}

}  // namespace
}  // namespace ocean::bench
