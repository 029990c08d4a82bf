#include "bench/metrics.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "agents/nn/serialize.h"

namespace ocean::bench {

std::string format_value(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[40];
  if (v == std::floor(v) && std::abs(v) < 1e15)
    std::snprintf(buf, sizeof buf, "%.0f", v);
  else
    std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

namespace {

void write_csv(const std::string& path, const std::vector<Row>& rows) {
  std::set<std::string> names;  // every column any row has, in name order
  for (const Row& r : rows)
    for (const auto& [k, v] : r) names.insert(k);
  nn::write_file_atomic(path, [&](std::ostream& out) {
    bool first = true;
    for (const std::string& n : names) out << (first ? "" : ",") << n, first = false;
    out << "\n";
    for (const Row& r : rows) {
      first = true;
      for (const std::string& n : names) {
        const auto it = r.find(n);
        out << (first ? "" : ",") << (it == r.end() ? "" : format_value(it->second));
        first = false;
      }
      out << "\n";
    }
  });
}

// The rows of a CSV file written by write_csv whose "iteration" is at most `last`; an unreadable
// file or row gives fewer rows (timing is wall clock, informative only).
std::vector<Row> read_csv(const std::string& path, size_t last) {
  std::ifstream in(path);
  std::string line, cell;
  std::vector<std::string> names;
  if (std::getline(in, line))
    for (std::istringstream s(line); std::getline(s, cell, ',');) names.push_back(cell);
  std::vector<Row> rows;
  while (std::getline(in, line)) {
    Row r;
    std::istringstream s(line);
    for (size_t k = 0; k < names.size() && std::getline(s, cell, ','); ++k)
      if (!cell.empty()) r[names[k]] = std::strtod(cell.c_str(), nullptr);
    const auto it = r.find("iteration");
    if (it == r.end() || !(it->second >= 1 && it->second <= double(last))) continue;
    if (size_t(it->second) != rows.size() + 1) break;  // rows in order, one per iteration
    rows.push_back(std::move(r));
  }
  return rows;
}

}  // namespace

void MetricsLog::append(const Row& metrics, const Row& timing) {
  metrics_.push_back(metrics);
  timing_.push_back(timing);
  write();
}

void MetricsLog::restore(std::vector<Row> metrics) {
  metrics_ = std::move(metrics);
  timing_ = read_csv(dir_ + "/timing.csv", metrics_.size());
}

void MetricsLog::write() const {
  write_csv(dir_ + "/metrics.csv", metrics_);
  write_csv(dir_ + "/timing.csv", timing_);
  nn::write_file_atomic(dir_ + "/metrics.jsonl", [&](std::ostream& out) {
    for (const Row& r : metrics_) {
      nlohmann::json j = nlohmann::json::object();
      for (const auto& [k, v] : r)
        j[k] = std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(format_value(v));
      out << j.dump() << "\n";
    }
  });
}

}  // namespace ocean::bench
