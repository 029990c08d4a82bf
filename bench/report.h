#pragma once
// `ocean report`: tables and learning curves of runs, grouped by sweep axes or config keys. Per
// group: the number of seeds, the mean final value and the mean of the last 10 evaluations,
// each with a 95% percentile-bootstrap interval over seeds, the interquartile mean (rliable)
// and the per-seed values; between two groups the difference with its interval and the
// probability of improvement P(A > B) with its stratified bootstrap interval, the verdict it
// gives and the seeds the observed effect would need; an SVG of the mean curves with interval
// bands (and a PNG when rsvg-convert is on PATH). Reads run folders, never writes into them.

#include <array>
#include <cmath>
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
  // Groups drawn as horizontal lines at their mean final value (dashed, with its interval as a
  // band) instead of curves: a baseline's converged value beside the curves. The references
  // (groups whose runs are all agent zero-action, standing still, or all sac-oracle) are drawn
  // so unless named in `curves`.
  std::vector<std::string> lines;
  std::vector<std::string> curves;  // reference groups drawn as curves (e.g. the oracle's)
  // Claims to judge, each "A>B" (A above B) or "A=B" (about equal); B may be "best(X,Y,...)",
  // the one of X, Y, ... with the highest mean final value.
  std::vector<std::string> claims;
  int resamples = 10000;  // bootstrap resamples of the tables (curves use 2000)
};

/// A group of runs (its seeds).
struct ReportGroup {
  std::string name;
  std::vector<const ReportRun*> runs;
  // Per run: the last evaluation, the last 10's mean; both the last value when it is not finite
  // (a diverged run).
  std::vector<double> final_values, last10;
};

/// The group whose runs all have config `agent` equal to `agent`, or nullptr (the first if many).
const ReportGroup* group_of_agent(const std::vector<ReportGroup>& groups, const std::string& agent);

/// The runs grouped by `options.by` (in order of first appearance).
std::vector<ReportGroup> group_runs(const std::vector<ReportRun>& runs,
                                    const ReportOptions& options);
/// Per seed that both groups ran exactly once (the same seed gives the same task set): a's
/// final values minus b's, and the same of the last-10 means. All seeds when the two ran the same
/// seeds, else the seeds they share when they share at least two (so the oracle's seeds 0-2 pair
/// with standing still's 0-4), or with `a_within_b` when every seed of a is one of b's (one seed
/// too: how a group is set against standing still); empty otherwise, or when a group repeats a
/// seed.
std::array<std::vector<double>, 2> paired_by_seed(const ReportGroup& a, const ReportGroup& b,
                                                  bool a_within_b = false);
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
    // Against the references, when the report has them (NaN otherwise): final mean minus
    // standing still's (the zero-action group), and the fraction of the oracle's gain over
    // standing still it closes, (final - still) / (oracle - still) (the sac-oracle group).
    double vs_still = std::nan("");
    double of_oracle = std::nan("");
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
    size_t seeds = 0;    // pairs when by_seed, else a's seeds
    size_t seeds_b = 0;  // b's seeds (unpaired; 0 when by_seed)
    bool by_seed = false;
    double final = 0;
    Interval final_ci;
    double last10 = 0;
    Interval last10_ci;
  };
  // A claim's verdict, read off the interval of P(A > B): "A>B" is reproduced when it lies above
  // 0.5, not reproduced below, inconclusive when it holds 0.5; "A=B" is inconclusive
  // (consistent with the claim) when it holds 0.5, not reproduced otherwise. Each claim's
  // numbers are what `--diff A,B` alone would give.
  struct Claim {
    std::string text, a, b;  // as written; the groups compared (best(...) resolved)
    char kind = '>';
    std::optional<Difference> paired;
    std::optional<Improvement> improvement;
    std::string verdict;  // reproduced, not reproduced, inconclusive, or why there is none
  };
  std::string metric;
  int resamples = 0;
  std::vector<Group> groups;
  std::vector<Claim> claims;
  // Each other group minus standing still: paired by seed where the two ran the same seeds, else
  // the difference of their means (e.g. standing still at one seed, the learners at five).
  std::vector<Difference> vs_still;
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
/// A claim folder's page (README.md): the title, how it was made, the sweep spec (`spec`, by
/// default DIR/spec.json), the sweep's log, the verdicts and each group against standing still,
/// DIR/reading.md, the figure, the tables, DIR/paper.md. `command` is the command line that made
/// it.
std::string report_page(const ReportSummary& summary, const ReportOptions& options,
                        const std::string& dir, const std::string& sweep_dir,
                        const std::string& command, const std::string& spec = "");
/// Across tasks (`ocean report --across KEY`): the runs split into strata by config KEY (one
/// per task), each stratum's final values normalised between its standing still (0, the
/// zero-action group's mean) and its oracle (1, the sac-oracle group's mean), so that the tasks'
/// scales compare; per group found in every stratum the IQM of the normalised scores pooled over
/// the strata and its stratified bootstrap interval (rliable's aggregate IQM), and per claim
/// P(A > B) averaged over the strata with its stratified interval and a verdict as
/// summarize_report gives one (B may not be best(...) here).
struct AcrossSummary {
  std::string key, metric;
  int resamples = 0;
  struct Stratum {
    std::string name;
    double still = 0, oracle = 0;  // the raw means that map to 0 and 1
  };
  std::vector<Stratum> strata;
  struct Group {
    std::string name;
    std::vector<size_t> runs;  // per stratum
    double iqm = 0;
    Interval iqm_ci;
    double mean = 0;  // of the normalised scores pooled over strata
  };
  std::vector<Group> groups;
  std::vector<std::string> left_out;  // groups missing from a stratum: "NAME (in T1, T2)"
  struct Claim {
    std::string text, a, b;
    double probability = 0;
    Interval ci;
    std::string verdict;
  };
  std::vector<Claim> claims;
  std::vector<std::string> unfinished;  // "DIR: K of N iterations"
};
AcrossSummary summarize_across(const std::vector<ReportRun>& runs, const ReportOptions& options,
                               const std::string& key);
std::string across_markdown(const AcrossSummary& summary);
nlohmann::json across_json(const AcrossSummary& summary);

/// `word` quoted for a shell command line (bare when nothing in it needs quoting).
std::string shell_word(const std::string& word);
/// The SVG plot: per group the mean over seeds against env_steps, with a 95% bootstrap band.
std::string report_svg(const std::vector<ReportGroup>& groups, const ReportOptions& options);

/// `ocean report PATH... [--metric M] [--by k1,k2] [--diff A,B] [--out DIR] [--title T]`.
int report_command(std::span<char*> args);

}  // namespace ocean::bench
