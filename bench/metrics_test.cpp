#include "bench/metrics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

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

// A checkpoint keeps its metrics history as JSON rows: a NaN or an infinity must come back as
// itself (as a plain JSON dump it became null, and the checkpoint no longer loaded).
TEST(RowJson, NonFiniteValuesRoundTrip) {
  const Row row = {{"a", -1.5}, {"b", std::nan("")}, {"c", HUGE_VAL}, {"d", -HUGE_VAL}};
  const nlohmann::json j = nlohmann::json::parse(row_to_json(row).dump());
  EXPECT_EQ(j["b"], "nan");
  const Row back = row_from_json(j);
  EXPECT_EQ(back.at("a"), -1.5);
  EXPECT_TRUE(std::isnan(back.at("b")));
  EXPECT_EQ(back.at("c"), HUGE_VAL);
  EXPECT_EQ(back.at("d"), -HUGE_VAL);
  EXPECT_EQ(row_to_json({{"x", 0.1}}).dump(), nlohmann::json(Row{{"x", 0.1}}).dump());
  try {
    row_from_json(nlohmann::json::parse(R"({"a": 1, "kl": null})"));
    FAIL() << "expected an error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'kl' is null"), std::string::npos) << e.what();
  }
  EXPECT_THROW(row_from_json(nlohmann::json::array()), std::invalid_argument);
}

// A metrics.csv whose lines end in CRLF (it went through another platform's tools) reads as
// the same rows; the error used to blame a valid number ("'-3\r' ... is not a number").
TEST(MetricsLog, CrlfLineEndingsReadAsLf) {
  const std::string path = temp_dir("crlf") + "/metrics.csv";
  std::ofstream(path, std::ios::binary) << "iteration,test_return\r\n1,-3\r\n2,nan\r\n";
  const std::vector<Row> rows = read_metrics_csv(path);
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].at("test_return"), -3);
  EXPECT_TRUE(std::isnan(rows[1].at("test_return")));
  EXPECT_THROW(read_metrics_csv(temp_dir("crlf")), std::runtime_error);  // a folder
}

}  // namespace
}  // namespace ocean::bench
