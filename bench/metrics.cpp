#include "bench/metrics.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <stdexcept>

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

nlohmann::json row_to_json(const Row& row) {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& [k, v] : row)
    j[k] = std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(format_value(v));
  return j;
}

Row row_from_json(const nlohmann::json& j) {
  if (!j.is_object()) throw std::invalid_argument("a row is not an object");
  Row row;
  for (const auto& [k, v] : j.items()) {
    if (v.is_number()) {
      row[k] = v.get<double>();
    } else if (v == "nan" || v == "inf" || v == "-inf") {
      const std::string s = v.get<std::string>();
      row[k] = s == "nan" ? std::nan("") : s == "inf" ? HUGE_VAL : -HUGE_VAL;
    } else {
      throw std::invalid_argument("'" + k + "' is " + v.dump(-1).substr(0, 40) +
                                  ", not a number, \"nan\", \"inf\" or \"-inf\"");
    }
  }
  return row;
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

// Splits one CSV line at commas (MetricsLog writes no quoted fields).
std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> fields;
  std::stringstream in(line);
  std::string field;
  while (std::getline(in, field, ',')) fields.push_back(field);
  if (!line.empty() && line.back() == ',') fields.emplace_back();
  return fields;
}

}  // namespace

std::vector<Row> read_metrics_csv(const std::string& path) {
  if (std::filesystem::is_directory(path))
    throw std::runtime_error(path + ": is a folder, not a metrics file");
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open metrics file");
  std::string line;
  // A line ending in CRLF (the file went through an editor or tool of another platform) is
  // read as if it ended in LF.
  auto next_line = [&] {
    if (!std::getline(in, line)) return false;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    return true;
  };
  if (!next_line()) return {};
  const std::vector<std::string> names = split_csv(line);
  std::vector<Row> rows;
  for (int n = 2; next_line(); ++n) {
    const std::vector<std::string> fields = split_csv(line);
    if (fields.size() != names.size())
      throw std::runtime_error(path + ": line " + std::to_string(n) + " has " +
                               std::to_string(fields.size()) + " fields, the header " +
                               std::to_string(names.size()));
    Row& row = rows.emplace_back();
    for (size_t i = 0; i < names.size(); ++i) {
      if (fields[i].empty()) continue;
      char* end = nullptr;
      const double v = std::strtod(fields[i].c_str(), &end);
      if (end == fields[i].c_str() || *end != '\0')
        throw std::runtime_error(path + ": line " + std::to_string(n) + ": '" + fields[i] +
                                 "' in column '" + names[i] + "' is not a number");
      row[names[i]] = v;
    }
  }
  return rows;
}

namespace {
// The rows of timing.csv for iterations 1..last, in order; an unreadable file or row gives
// fewer rows (timing is wall clock, informative only, and not checkpointed).
std::vector<Row> timing_rows(const std::string& path, size_t last) {
  std::vector<Row> rows;
  try {
    for (Row& r : read_metrics_csv(path)) {
      const auto it = r.find("iteration");
      if (rows.size() == last || it == r.end() || it->second != double(rows.size() + 1)) break;
      rows.push_back(std::move(r));
    }
  } catch (const std::runtime_error&) {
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
  timing_ = timing_rows(dir_ + "/timing.csv", metrics_.size());
}

void MetricsLog::write() const {
  write_csv(dir_ + "/metrics.csv", metrics_);
  write_csv(dir_ + "/timing.csv", timing_);
  nn::write_file_atomic(dir_ + "/metrics.jsonl", [&](std::ostream& out) {
    for (const Row& r : metrics_) out << row_to_json(r).dump() << "\n";
  });
}

}  // namespace ocean::bench
