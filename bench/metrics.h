#pragma once
// Per-iteration metrics of a run: metrics.csv and metrics.jsonl hold only what a seed
// determines (returns, losses, KL, counts), so a resumed run's files equal an uninterrupted
// run's byte for byte; timing.csv holds wall-clock figures (time split, steps/s), which don't.

#include <map>
#include <nlohmann/json_fwd.hpp>
#include <string>
#include <vector>

namespace ocean::bench {

/// One row: metric name -> value, in name order.
using Row = std::map<std::string, double>;

class MetricsLog {
 public:
  /// Writes into `dir` (which must exist).
  explicit MetricsLog(std::string dir) : dir_(std::move(dir)) {}

  /// Appends a row of deterministic metrics and one of timings; rewrites the files atomically.
  void append(const Row& metrics, const Row& timing);
  /// Replaces the history by a checkpoint's metrics; the timing rows of those iterations come
  /// from the folder's timing.csv (wall clock is not checkpointed). Writes nothing.
  void restore(std::vector<Row> metrics);
  /// Rewrites metrics.csv, metrics.jsonl and timing.csv from the history (atomically).
  void write() const;
  const std::vector<Row>& metrics() const { return metrics_; }
  const std::vector<Row>& timing() const { return timing_; }

 private:
  std::string dir_;
  std::vector<Row> metrics_, timing_;
};

/// Reads a metrics.csv or timing.csv written by MetricsLog: one Row per line, an empty field
/// left out of its row. Throws std::runtime_error naming the file when it is missing or malformed.
std::vector<Row> read_metrics_csv(const std::string& path);

/// A row as JSON (metrics.jsonl, a checkpoint's metrics history): finite values as numbers,
/// the others as the strings "nan", "inf" and "-inf" (JSON has no numbers for them).
nlohmann::json row_to_json(const Row& row);
/// The inverse of row_to_json; throws std::invalid_argument naming the key of any other value.
Row row_from_json(const nlohmann::json& j);

/// Formats a value for CSV: shortest exact form for doubles ("%.17g"), integers as integers.
std::string format_value(double v);

}  // namespace ocean::bench
