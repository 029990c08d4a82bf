#pragma once
// `ocean report`: tables and learning curves of runs, grouped by sweep axes or config keys. Per
// group: the number of seeds, the mean final value and the mean of the last 10 evaluations,
// each with a 95% percentile-bootstrap interval over seeds, the interquartile mean (rliable)
// and the per-seed values; between two groups the difference with its interval and the
// probability of improvement P(A > B) with its stratified bootstrap interval, the verdict it
// gives and the seeds the observed effect would need; an SVG of the mean curves with interval
// bands (and a PNG when rsvg-convert is on PATH). Reads run folders, never writes into them.

#include <array>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "bench/metrics.h"
#include "bench/stats.h"

namespace ocean::bench {

/// One run as the report sees it.
struct ReportRun {
  std::string dir;
  nlohmann::json labels = nlohmann::json::object();  // sweep axis -> label (empty: no sweep)
  nlohmann::json config;                             // its config.json
  std::vector<Row> metrics;                          // its metrics.csv
};

/// The runs of each path: a sweep folder (sweep.json), a run folder (metrics.csv), or a folder
/// whose sub-folders are run folders. Throws std::invalid_argument naming a path that is none.
std::vector<ReportRun> load_runs(std::span<const std::string> paths);
/// Leaves out the runs of a sweep still under way: those with no rows yet, and those with no
/// evaluation of `metric` yet while another run has one (if no run has it, all are kept, so that
/// grouping names the missing column). Returns {no rows, not yet evaluated} counts.
std::array<size_t, 2> drop_runs_under_way(std::vector<ReportRun>& runs, const std::string& metric);

struct ReportOptions {
  std::string metric = "test_return";  // the column reported
  std::vector<std::string> by;         // group keys (empty: the sweep axes but seed, else agent)
  std::vector<std::string> diff;       // two group names: their difference (default: the only two)
  std::string title;                   // the plot's title (default: the metric)
  int resamples = 10000;               // bootstrap resamples of the tables (curves use 2000)
};

/// A group of runs (its seeds).
struct ReportGroup {
  std::string name;
  std::vector<const ReportRun*> runs;
  // Per run: the last evaluation, the last 10's mean; both the last value when it is not finite
  // (a diverged run).
  std::vector<double> final_values, last10;
};

/// The runs grouped by `options.by` (in order of first appearance).
std::vector<ReportGroup> group_runs(const std::vector<ReportRun>& runs,
                                    const ReportOptions& options);
/// Per seed that both groups ran exactly once (the same seed gives the same task set): a's
/// final values minus b's, and the same of the last-10 means; empty unless the seeds match.
std::array<std::vector<double>, 2> paired_by_seed(const ReportGroup& a, const ReportGroup& b);
/// The numbers of a report, every interval drawn once, so that its Markdown and JSON agree.
struct ReportSummary {
  struct Group {
    std::string name;
    std::vector<nlohmann::json> seeds;  // each run's seed (null if its config has none)
    std::vector<double> final_values;
    double final_mean = 0;
    Interval final_ci;
    double last10_mean = 0;
    Interval last10_ci;
    double iqm = 0;  // interquartile mean of the final values, its bootstrap interval
    Interval iqm_ci;
  };
  // P(a > b) of the final values (rliable), its stratified bootstrap interval, the verdict it
  // gives ("a > b" above 0.5, "a < b" below, "inconclusive" holding it) and the seeds per group
  // the observed mean difference would need (two-sided 5% test at power 0.8).
  struct Improvement {
    std::string a, b;
    double probability = 0;
    Interval ci;
    std::string verdict;
    double seeds_needed = 0;
  };
  struct Difference {  // a - b, each group resampled on its own or paired by seed
    std::string a, b;
    size_t seeds = 0;
    double final = 0;
    Interval final_ci;
    double last10 = 0;
    Interval last10_ci;
  };
  std::string metric;
  int resamples = 0;
  std::vector<Group> groups;
  std::optional<Difference> difference, paired;  // of options.diff (or the only two groups)
  std::optional<Improvement> improvement;        // of the same two groups
  std::vector<std::string> unfinished;           // "DIR: K of N iterations"
  std::vector<std::string> diverged;  // "DIR: METRIC nan at iteration K" (last value not finite)
};
ReportSummary summarize_report(const std::vector<ReportGroup>& groups,
                               const ReportOptions& options);
/// The Markdown report (tables, difference, paired difference, unfinished runs).
std::string report_markdown(const ReportSummary& summary);
std::string report_markdown(const std::vector<ReportGroup>& groups, const ReportOptions& options);
/// The same numbers as JSON (`ocean report` writes METRIC.json beside METRIC.md).
nlohmann::json report_json(const ReportSummary& summary);
/// The SVG plot: per group the mean over seeds against env_steps, with a 95% bootstrap band.
std::string report_svg(const std::vector<ReportGroup>& groups, const ReportOptions& options);

/// `ocean report PATH... [--metric M] [--by k1,k2] [--diff A,B] [--out DIR] [--title T]`.
int report_command(std::span<char*> args);

}  // namespace ocean::bench
