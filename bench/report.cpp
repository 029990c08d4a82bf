#include "bench/report.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>
#include <tuple>
#include <utility>

#include "agents/nn/serialize.h"
#include "bench/stats.h"
#include "bench/sweep.h"

namespace ocean::bench {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;

constexpr int kOk = 0, kRunError = 1, kUsageError = 2;
constexpr double kLevel = 0.95;
constexpr int kCurveResamples = 2000;
constexpr size_t kLastN = 10;
// One pair of runs gives P(A > B) 0 or 1 and an interval that is a point: no verdict.
constexpr const char* kOneSeedVerdict = "none (one seed: no interval)";
const char* const kColors[] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e",
                               "#9467bd", "#8c564b", "#e377c2", "#17becf"};

const char* const kUsage =
    "usage: ocean report SWEEP_DIR|RUN_DIR|FOLDER_OF_RUNS... [--metric test_return] [--by k1,k2]\n"
    "                    [--diff GROUP_A,GROUP_B] [--out DIR] [--title TEXT] [--lines G1,G2]\n"
    "                    [--curves G1,G2]\n"
    "                    [--claim A>B|A=B ...] [--page [--spec SPEC.json]] [--across KEY]\n"
    "  groups runs by sweep axes or config keys (default: the sweep's axes but seed, else agent);\n"
    "  writes DIR/METRIC.md, DIR/METRIC.json (the same numbers) and DIR/METRIC.svg (+ .png with\n"
    "  rsvg-convert; DIR: beside the first path) and prints the Markdown. --lines: groups drawn\n"
    "  as dashed lines at their final value (a baseline's converged value); the references,\n"
    "  standing still (zero-action) and the oracle (sac-oracle), are unless --curves names\n"
    "  them; with zero-action and sac-oracle groups the table says each\n"
    "  group's gain over standing still and the fraction of the oracle's gain it closes.\n"
    "  --claim (repeatable; B may be best(X,Y)): a verdict from the interval of P(A > B);\n"
    "  pending while a run of A or B has not reached its num_iterations.\n"
    "  --page: also DIR/README.md (DIR/spec.json, the sweep log, verdicts, DIR/reading.md, the\n"
    "  figure, the tables, DIR/paper.md) and DIR/verdicts.json: a claim folder's page;\n"
    "  --spec: the sweep spec the page shows, for a folder whose spec is not DIR/spec.json\n"
    "  --across KEY (e.g. task): one folder per task; each task's final values normalised\n"
    "  between its zero-action (0) and sac-oracle (1) runs; per group the IQM pooled over the\n"
    "  tasks and per --claim P(A > B) over them, with stratified intervals (rliable's\n"
    "  aggregates); writes DIR/METRIC-across-KEY.md and .json.\n";

ReportRun read_run(const fs::path& dir, const Json& labels) {
  ReportRun r;
  r.dir = dir.string();
  r.labels = labels;
  std::ifstream in(dir / "config.json");
  if (!in) throw std::invalid_argument(r.dir + ": no config.json");
  try {
    r.config = Json::parse(in);
  } catch (const Json::exception& e) {  // parse_error, or out_of_range for 1e999
    throw std::invalid_argument((dir / "config.json").string() + ": invalid JSON: " + e.what());
  }
  if (fs::exists(dir / "metrics.csv")) r.metrics = read_metrics_csv((dir / "metrics.csv").string());
  return r;
}

// The label of a run under key `key`: its sweep axis label, else its config value.
std::string key_value(const ReportRun& r, const std::string& key) {
  if (r.labels.contains(key)) return r.labels[key].get<std::string>();
  if (!r.config.contains(key))
    throw std::invalid_argument(r.dir + ": no sweep axis or config key '" + key + "' to group by");
  const Json& v = r.config[key];
  return v.is_string() ? v.get<std::string>() : v.dump();
}

// (env_steps, value) of the evaluations of `metric` in a run (rows where it is finite).
std::vector<std::pair<double, double>> points(const ReportRun& r, const std::string& metric) {
  std::vector<std::pair<double, double>> out;
  bool has_column = false;
  for (const Row& row : r.metrics) {
    const auto it = row.find(metric);
    if (it == row.end()) continue;
    has_column = true;
    const auto x = row.find("env_steps");
    if (std::isfinite(it->second)) out.emplace_back(x == row.end() ? 0.0 : x->second, it->second);
  }
  if (!has_column)
    throw std::invalid_argument(r.dir + "/metrics.csv: no column '" + metric + "'" +
                                (r.metrics.empty() ? " (no rows yet)" : ""));
  return out;
}

// (iteration, value) of the last row of a run that has `metric`, finite or not.
std::optional<std::pair<double, double>> last_evaluation(const ReportRun& r,
                                                         const std::string& metric) {
  for (auto row = r.metrics.rbegin(); row != r.metrics.rend(); ++row)
    if (const auto it = row->find(metric); it != row->end()) {
      const auto i = row->find("iteration");
      return std::make_pair(i == row->end() ? 0.0 : i->second, it->second);
    }
  return std::nullopt;
}

bool all_finite(std::span<const double> x) {
  return std::all_of(x.begin(), x.end(), [](double v) { return std::isfinite(v); });
}

// The resampling stream of one interval, named by what it describes ("final ocean"): a group's
// interval then depends on its own runs only, not on which other groups the report was given
// or their order. FNV-1a of the name, mixed into the report's fixed seed.
Rng stream(uint64_t seed, const std::string& what) {
  uint64_t h = 1469598103934665603ull;
  for (const unsigned char ch : what) h = (h ^ ch) * 1099511628211ull;
  return Rng(seed ^ h);
}

// The bootstrap intervals of the report, or (nan, nan) over values that are not all finite (a
// diverged run's): no interval can be drawn from them.
const Interval kNoInterval{std::nan(""), std::nan("")};
Interval interval_of_mean(std::span<const double> x, int resamples, Rng& rng) {
  return all_finite(x) ? bootstrap_mean(x, kLevel, resamples, rng) : kNoInterval;
}
Interval interval_of_difference(std::span<const double> a, std::span<const double> b, int resamples,
                                Rng& rng) {
  return all_finite(a) && all_finite(b) ? bootstrap_mean_difference(a, b, kLevel, resamples, rng)
                                        : kNoInterval;
}

std::string fmt(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f", v);
  return buf;
}

// "1 seed", "3 seeds".
std::string seeds(size_t n) {
  return std::to_string(n) + (n == 1 ? " seed" : " seeds");
}

std::string interval(const Interval& ci) {
  return std::string("[").append(fmt(ci.low)).append(", ").append(fmt(ci.high)).append("]");
}

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream in(s);
  for (std::string part; std::getline(in, part, ',');)
    if (!part.empty()) out.push_back(part);
  return out;
}

// Tick values covering [lo, hi]: about n steps of 1, 2 or 5 times a power of ten.
std::vector<double> ticks(double lo, double hi, int n) {
  const double raw = (hi - lo) / n, mag = std::pow(10.0, std::floor(std::log10(raw)));
  const double step = raw / mag < 1.5   ? mag
                      : raw / mag < 3.5 ? 2 * mag
                      : raw / mag < 7.5 ? 5 * mag
                                        : 10 * mag;
  std::vector<double> out;
  for (double t = std::ceil(lo / step) * step; t <= hi + 1e-9 * step; t += step) out.push_back(t);
  return out;
}

std::string tick_label(double v) {
  char buf[32];
  if (std::abs(v) >= 1e4)
    std::snprintf(buf, sizeof buf, "%.0fk", v / 1000);
  else
    std::snprintf(buf, sizeof buf, "%g", std::abs(v) < 1e-12 ? 0.0 : v);
  return buf;
}

std::string escape(const std::string& s) {
  std::string out;
  for (char c : s)
    out += c == '<' ? "&lt;" : c == '>' ? "&gt;" : c == '&' ? "&amp;" : std::string(1, c);
  return out;
}

void write_text(const fs::path& path, const std::string& text) {
  nn::write_file_atomic(path.string(), [&](std::ostream& out) { out << text; });
}

}  // namespace

std::vector<ReportRun> load_runs(std::span<const std::string> paths) {
  std::vector<ReportRun> runs;
  for (const std::string& p : paths) {
    const fs::path path(p);
    if (fs::exists(path / "sweep.json")) {
      const Sweep sweep = open_sweep(p);
      for (const SweepRun& r : sweep.runs)
        runs.push_back(read_run(path / "runs" / r.name, r.labels));
    } else if (fs::exists(path / "metrics.csv") || fs::exists(path / "config.json")) {
      runs.push_back(read_run(path, Json::object()));
    } else if (fs::is_directory(path)) {
      std::vector<fs::path> dirs;
      for (const auto& e : fs::directory_iterator(path))
        if (e.is_directory() && fs::exists(e.path() / "metrics.csv")) dirs.push_back(e.path());
      if (dirs.empty())
        throw std::invalid_argument(p + ": holds no run folders (no */metrics.csv)");
      std::sort(dirs.begin(), dirs.end());
      for (const fs::path& d : dirs) runs.push_back(read_run(d, Json::object()));
    } else {
      throw std::invalid_argument(p + ": not a sweep folder, run folder or folder of runs");
    }
  }
  return runs;
}

std::vector<ReportGroup> group_runs(const std::vector<ReportRun>& runs,
                                    const ReportOptions& options) {
  std::vector<std::string> by = options.by;
  if (by.empty() && !runs.empty()) {
    for (const auto& [axis, label] : runs.front().labels.items())
      if (axis != "seed") by.push_back(axis);
    if (by.empty()) by.push_back("agent");
  }
  std::vector<ReportGroup> groups;
  for (const ReportRun& r : runs) {
    std::string name;
    for (const std::string& key : by) name += (name.empty() ? "" : ", ") + key_value(r, key);
    auto g = std::find_if(groups.begin(), groups.end(),
                          [&](const ReportGroup& x) { return x.name == name; });
    if (g == groups.end()) g = groups.insert(groups.end(), ReportGroup{name, {}, {}, {}});
    const auto pts = points(r, options.metric);
    if (const auto last = last_evaluation(r, options.metric);
        last && !std::isfinite(last->second)) {
      // Diverged: its last evaluation is what it reports (and flags), never an earlier one.
      g->runs.push_back(&r);
      g->final_values.push_back(last->second);
      g->last10.push_back(last->second);
      continue;
    }
    if (pts.empty()) continue;  // no evaluation yet: listed as unfinished, not averaged
    g->runs.push_back(&r);
    g->final_values.push_back(pts.back().second);
    double sum = 0;
    const size_t n = std::min(kLastN, pts.size());
    for (size_t i = pts.size() - n; i < pts.size(); ++i) sum += pts[i].second;
    g->last10.push_back(sum / double(n));
  }
  std::erase_if(groups, [](const ReportGroup& g) { return g.runs.empty(); });
  return groups;
}

std::array<std::vector<double>, 2> paired_by_seed(const ReportGroup& a, const ReportGroup& b,
                                                  bool a_within_b) {
  auto by_seed = [](const ReportGroup& g) {
    std::map<std::string, size_t> at;
    for (size_t i = 0; i < g.runs.size(); ++i)
      at[g.runs[i]->config.value("seed", Json()).dump()] = i;
    return at.size() == g.runs.size() ? at : std::map<std::string, size_t>{};
  };
  const auto sa = by_seed(a), sb = by_seed(b);
  std::array<std::vector<double>, 2> d;
  for (const auto& [seed, i] : sa)
    if (const auto j = sb.find(seed); j != sb.end()) {
      d[0].push_back(a.final_values[i] - b.final_values[j->second]);
      d[1].push_back(a.last10[i] - b.last10[j->second]);
    }
  const bool same = d[0].size() == sa.size() && d[0].size() == sb.size();
  const bool within = a_within_b && !d[0].empty() && d[0].size() == sa.size();
  if (!same && !within && d[0].size() < 2) return {};  // one shared seed of several
  return d;
}

const ReportGroup* group_of_agent(const std::vector<ReportGroup>& groups,
                                  const std::string& agent) {
  for (const ReportGroup& g : groups)
    if (!g.runs.empty() && std::all_of(g.runs.begin(), g.runs.end(), [&](const ReportRun* r) {
          return r->config.value("agent", "") == agent;
        }))
      return &g;
  return nullptr;
}

namespace {

std::pair<int, int> iterations(const ReportRun* r) {  // {done, target}
  const int target = r->config.value("num_iterations", 0);
  const int done = r->metrics.empty() || !r->metrics.back().count("iteration")
                       ? 0
                       : int(r->metrics.back().at("iteration"));
  return {done, target};
}

bool unfinished(const ReportRun* r) {
  return iterations(r).first < iterations(r).second;
}

// "DIR: K of N iterations" for each run of `g` short of its num_iterations.
void add_unfinished(const ReportGroup& g, std::vector<std::string>& out) {
  for (const ReportRun* r : g.runs) {
    const auto [done, target] = iterations(r);
    if (done < target)
      out.push_back(r->dir + ": " + std::to_string(done) + " of " + std::to_string(target) +
                    " iterations");
  }
}

// A claim's verdict from the interval of P(A > B): "A>B" (kind '>') reproduced above 0.5, not
// reproduced below, inconclusive holding it; "A=B" inconclusive holding 0.5, else not reproduced.
std::string verdict_of(char kind, const Interval& ci) {
  if (kind == '>')
    return ci.low > 0.5 ? "reproduced" : ci.high < 0.5 ? "not reproduced" : "inconclusive";
  return ci.low <= 0.5 && 0.5 <= ci.high ? "inconclusive" : "not reproduced";
}

// "A>B" or "A=B" split into {kind, A, B}; an error naming the claim otherwise.
std::tuple<char, std::string, std::string> parse_claim(const std::string& text) {
  const size_t at = text.find_first_of(">=");
  if (at == std::string::npos || at == 0 || at + 1 == text.size())
    throw std::invalid_argument("claim '" + text + "': expected A>B or A=B (B may be best(X,Y))");
  return {text[at], text.substr(0, at), text.substr(at + 1)};
}

}  // namespace

ReportSummary summarize_report(const std::vector<ReportGroup>& groups,
                               const ReportOptions& options) {
  ReportSummary s;
  s.metric = options.metric;
  s.resamples = options.resamples;
  // Fixed seeds (2020; 2021 for rliable's IQM and P(A > B)) and one stream per interval: the
  // same runs give the same report, and a group's intervals are its own.
  for (const ReportGroup& g : groups) {
    ReportSummary::Group row{
        g.name, {}, g.final_values, mean(g.final_values), {}, mean(g.last10), {}, 0, {}};
    for (const ReportRun* r : g.runs) row.seeds.push_back(r->config.value("seed", Json()));
    Rng final_rng = stream(2020, "final " + g.name), last10_rng = stream(2020, "last10 " + g.name);
    row.final_ci = interval_of_mean(g.final_values, options.resamples, final_rng);
    row.last10_ci = interval_of_mean(g.last10, options.resamples, last10_rng);
    row.iqm = iqm(g.final_values);
    row.iqm_ci = kNoInterval;
    if (all_finite(g.final_values)) {
      const std::vector<std::vector<double>> one_task = {g.final_values};
      Rng rliable = stream(2021, "iqm " + g.name);
      row.iqm_ci = bootstrap_aggregate_iqm(one_task, kLevel, options.resamples, rliable);
    }
    for (size_t i = 0; i < g.runs.size(); ++i)
      if (!std::isfinite(g.final_values[i])) {
        const auto last = last_evaluation(*g.runs[i], options.metric);
        s.diverged.push_back(g.runs[i]->dir + ": " + options.metric + " " + fmt(g.final_values[i]) +
                             " at iteration " + std::to_string(long(last ? last->first : 0)));
      }
    s.groups.push_back(std::move(row));
  }
  const ReportGroup* still = group_of_agent(groups, "zero-action");
  const ReportGroup* oracle = group_of_agent(groups, "sac-oracle");
  // Over the seeds a group shares with standing still where paired_by_seed pairs them, a group of
  // one seed among standing still's included (standing still's return depends on the task set,
  // and so on the seed), else the difference of the means.
  const auto over_still = [&](const ReportGroup& g) {
    const auto paired = paired_by_seed(g, *still, true);
    return paired[0].empty() ? mean(g.final_values) - mean(still->final_values) : mean(paired[0]);
  };
  for (size_t k = 0; k < s.groups.size() && still != nullptr; ++k) {
    s.groups[k].vs_still = over_still(groups[k]);
    if (oracle != nullptr) s.groups[k].of_oracle = s.groups[k].vs_still / over_still(*oracle);
  }
  std::vector<std::string> diff = options.diff;
  if (diff.empty() && groups.size() == 2) diff = {groups[0].name, groups[1].name};
  if (diff.size() == 2) {
    const ReportGroup* ab[2] = {nullptr, nullptr};
    for (int k = 0; k < 2; ++k)
      for (const ReportGroup& g : groups)
        if (g.name == diff[size_t(k)]) ab[k] = &g;
    for (int k = 0; k < 2; ++k)
      if (ab[k] == nullptr)
        throw std::invalid_argument("--diff: no group named '" + diff[size_t(k)] + "'");
    ReportSummary::Difference d;
    d.a = diff[0], d.b = diff[1];
    d.seeds = ab[0]->runs.size(), d.seeds_b = ab[1]->runs.size();
    d.final = mean(ab[0]->final_values) - mean(ab[1]->final_values);
    d.last10 = mean(ab[0]->last10) - mean(ab[1]->last10);
    const std::string pair = diff[0] + " - " + diff[1];
    Rng final_rng = stream(2020, "final " + pair), last10_rng = stream(2020, "last10 " + pair);
    d.final_ci = interval_of_difference(ab[0]->final_values, ab[1]->final_values, options.resamples,
                                        final_rng);
    d.last10_ci =
        interval_of_difference(ab[0]->last10, ab[1]->last10, options.resamples, last10_rng);
    s.difference = d;
    if (all_finite(ab[0]->final_values) && all_finite(ab[1]->final_values)) {
      const std::vector<TaskRuns> task = {{ab[0]->final_values, ab[1]->final_values}};
      ReportSummary::Improvement im{diff[0], diff[1], probability_of_improvement(task), {}, "", 0};
      Rng rliable = stream(2021, "P " + diff[0] + " > " + diff[1]);
      im.ci = bootstrap_probability_of_improvement(task, kLevel, options.resamples, rliable);
      const bool one_seed = std::min(ab[0]->runs.size(), ab[1]->runs.size()) < 2;
      im.verdict = one_seed           ? std::string(kOneSeedVerdict)
                   : im.ci.low > 0.5  ? diff[0] + " > " + diff[1]
                   : im.ci.high < 0.5 ? diff[0] + " < " + diff[1]
                                      : "inconclusive";
      im.seeds_needed = seeds_needed(ab[0]->final_values, ab[1]->final_values);
      s.improvement = im;
    }
    const auto paired = paired_by_seed(*ab[0], *ab[1], ab[1] == still);
    if (!paired[0].empty()) {
      ReportSummary::Difference p;
      p.a = diff[0], p.b = diff[1], p.seeds = paired[0].size(), p.by_seed = true;
      p.final = mean(paired[0]), p.last10 = mean(paired[1]);
      Rng paired_final = stream(2020, "paired final " + pair);
      Rng paired_last10 = stream(2020, "paired last10 " + pair);
      p.final_ci = interval_of_mean(paired[0], options.resamples, paired_final);
      p.last10_ci = interval_of_mean(paired[1], options.resamples, paired_last10);
      s.paired = p;
    }
  }
  // Each claim, and each group against standing still, with the numbers `--diff A,B` alone gives
  // (the same streams), so a claim's figures do not depend on the other claims.
  auto alone = [&](const std::string& a, const std::string& b) {
    ReportOptions o = options;
    o.diff = {a, b};
    o.claims.clear();
    return summarize_report(groups, o);
  };
  const auto unfinished_in = [&](const std::string& a, const std::string& b) {
    int n = 0;
    for (const ReportGroup& g : groups)
      if (g.name == a || g.name == b)
        for (const ReportRun* r : g.runs) n += unfinished(r);
    return n;
  };
  for (const std::string& text : options.claims) {
    ReportSummary::Claim c;
    c.text = text;
    std::tie(c.kind, c.a, c.b) = parse_claim(text);
    if (c.b.rfind("best(", 0) == 0 && c.b.back() == ')') {  // the highest mean final of the list
      const ReportGroup* best = nullptr;
      for (const std::string& name : split(c.b.substr(5, c.b.size() - 6)))
        for (const ReportGroup& g : groups)
          if (g.name == name && (!best || mean(g.final_values) > mean(best->final_values)))
            best = &g;
      if (best == nullptr) throw std::invalid_argument("claim '" + text + "': no group of " + c.b);
      c.b = best->name;
    }
    const ReportSummary one = alone(c.a, c.b);
    c.paired = one.paired;
    c.improvement = one.improvement;
    size_t fewest = SIZE_MAX;  // seeds of the smaller of the two groups
    for (const ReportGroup& g : groups)
      if (g.name == c.a || g.name == c.b) fewest = std::min(fewest, g.final_values.size());
    if (const int n = unfinished_in(c.a, c.b); n > 0) {  // no verdict on agents still training
      c.verdict = "pending (" + std::to_string(n) + (n == 1 ? " run" : " runs") + " unfinished)";
    } else if (fewest < 2) {
      c.verdict = kOneSeedVerdict;
    } else if (!c.improvement) {
      c.verdict = "none (a diverged run)";
    } else {
      c.verdict = verdict_of(c.kind, c.improvement->ci);
    }
    s.claims.push_back(std::move(c));
  }
  if (still != nullptr && !options.claims.empty())
    for (const ReportGroup& g : groups) {
      if (&g == still) continue;
      const ReportSummary one = alone(g.name, still->name);
      if (one.paired)
        s.vs_still.push_back(*one.paired);
      else if (one.difference)
        s.vs_still.push_back(*one.difference);
    }
  for (const ReportGroup& g : groups) add_unfinished(g, s.unfinished);
  return s;
}

AcrossSummary summarize_across(const std::vector<ReportRun>& runs, const ReportOptions& options,
                               const std::string& key) {
  AcrossSummary s;
  s.key = key;
  s.metric = options.metric;
  s.resamples = options.resamples;
  std::vector<std::vector<ReportRun>> split_runs;  // per stratum, in order of first appearance
  for (const ReportRun& r : runs) {
    const std::string name = key_value(r, key);
    auto at = std::find_if(s.strata.begin(), s.strata.end(),
                           [&](const AcrossSummary::Stratum& t) { return t.name == name; });
    if (at == s.strata.end()) {
      s.strata.push_back({name, 0, 0});
      split_runs.emplace_back();
      at = s.strata.end() - 1;
    }
    split_runs[size_t(at - s.strata.begin())].push_back(r);
  }
  std::vector<std::vector<ReportGroup>> groups;
  for (size_t t = 0; t < s.strata.size(); ++t) {
    groups.push_back(group_runs(split_runs[t], options));
    AcrossSummary::Stratum& st = s.strata[t];
    const ReportGroup* still = group_of_agent(groups[t], "zero-action");
    const ReportGroup* oracle = group_of_agent(groups[t], "sac-oracle");
    if (still == nullptr || oracle == nullptr)
      throw std::invalid_argument(key + " " + st.name + ": no " +
                                  (still ? "sac-oracle" : "zero-action") +
                                  " run to normalise its scores by (--across needs standing still "
                                  "and the oracle for every " +
                                  key + ")");
    st.still = mean(still->final_values);
    st.oracle = mean(oracle->final_values);
    if (!(st.oracle > st.still))
      throw std::invalid_argument(key + " " + st.name + ": the oracle (" + fmt(st.oracle) +
                                  ") is not above standing still (" + fmt(st.still) +
                                  "): no scale to normalise by");
  }
  // Per group name, the normalised final values of each stratum that has the group, and those
  // strata's names.
  const auto normalised = [&](const std::string& name) {
    std::vector<std::vector<double>> per;
    std::vector<std::string> in;
    for (size_t t = 0; t < s.strata.size(); ++t)
      for (const ReportGroup& g : groups[t])
        if (g.name == name) {
          std::vector<double> x;
          for (double v : g.final_values)
            x.push_back((v - s.strata[t].still) / (s.strata[t].oracle - s.strata[t].still));
          per.push_back(std::move(x));
          in.push_back(s.strata[t].name);
        }
    return std::pair{per, in};
  };
  std::vector<std::string> seen;
  for (const auto& per_stratum : groups)
    for (const ReportGroup& g : per_stratum) {
      if (std::find(seen.begin(), seen.end(), g.name) != seen.end()) continue;
      seen.push_back(g.name);
      const auto [per, in] = normalised(g.name);
      if (per.size() < s.strata.size()) {
        std::string where;
        for (const std::string& t : in) where += (where.empty() ? "" : ", ") + t;
        s.left_out.push_back(g.name + " (only " + where + ")");
        continue;
      }
      AcrossSummary::Group row{g.name, {}, aggregate_iqm(per), kNoInterval, 0};
      std::vector<double> pooled;
      bool finite = true;
      for (const auto& x : per) {
        row.runs.push_back(x.size());
        pooled.insert(pooled.end(), x.begin(), x.end());
        finite = finite && all_finite(x);
      }
      row.mean = mean(pooled);
      Rng rliable = stream(2021, "iqm " + g.name);
      if (finite) row.iqm_ci = bootstrap_aggregate_iqm(per, kLevel, options.resamples, rliable);
      s.groups.push_back(std::move(row));
    }
  for (const std::string& text : options.claims) {
    AcrossSummary::Claim c;
    char kind = '>';
    c.text = text;
    std::tie(kind, c.a, c.b) = parse_claim(text);
    if (c.b.rfind("best(", 0) == 0)
      throw std::invalid_argument("claim '" + text + "': best(...) is per task; name the group");
    const std::vector<std::vector<double>> a = normalised(c.a).first, b = normalised(c.b).first;
    if (a.size() < s.strata.size() || b.size() < s.strata.size())
      throw std::invalid_argument("claim '" + text + "': no group '" +
                                  (a.size() < s.strata.size() ? c.a : c.b) + "' in every " + key);
    std::vector<TaskRuns> tasks;
    bool finite = true, one_seed = true;
    for (size_t t = 0; t < a.size(); ++t) {
      tasks.push_back({a[t], b[t]});
      finite = finite && all_finite(a[t]) && all_finite(b[t]);
      one_seed = one_seed && std::min(a[t].size(), b[t].size()) < 2;
    }
    std::vector<std::string> unfinished;
    for (const auto& per_stratum : groups)
      for (const ReportGroup& g : per_stratum)
        if (g.name == c.a || g.name == c.b) add_unfinished(g, unfinished);
    c.ci = kNoInterval;
    if (finite) {
      c.probability = probability_of_improvement(tasks);
      Rng rliable = stream(2021, "P " + c.a + " > " + c.b);
      c.ci = bootstrap_probability_of_improvement(tasks, kLevel, options.resamples, rliable);
    }
    const size_t n = unfinished.size();
    c.verdict = n > 0
                    ? "pending (" + std::to_string(n) + (n == 1 ? " run" : " runs") + " unfinished)"
                : one_seed ? "none (one seed per " + key + ": no interval)"
                : !finite  ? "none (a diverged run)"
                           : verdict_of(kind, c.ci);
    s.claims.push_back(std::move(c));
  }
  for (const auto& per_stratum : groups)
    for (const ReportGroup& g : per_stratum) add_unfinished(g, s.unfinished);
  return s;
}

std::string across_markdown(const AcrossSummary& s) {
  std::ostringstream md;
  md << "Across `" << s.key << "` (" << s.strata.size() << "): each " << s.key << "'s final `"
     << s.metric
     << "` normalised between its standing still (0) and its oracle (1); the IQM of the "
        "normalised scores pooled over them, P(A > B) the mean over them of each one's "
        "probability; 95% stratified-bootstrap intervals (runs redrawn within each "
     << s.key << ", " << s.resamples << " resamples), as rliable's aggregates.\n\n";
  md << "| " << s.key << " | standing still | oracle |\n|---|---|---|\n";
  for (const AcrossSummary::Stratum& t : s.strata)
    md << "| " << t.name << " | " << fmt(t.still) << " | " << fmt(t.oracle) << " |\n";
  md << "\n| group | runs per " << s.key
     << " | IQM (normalised) | 95% CI | mean (normalised) |\n|---|---|---|---|---|\n";
  for (const AcrossSummary::Group& g : s.groups) {
    std::string runs;
    for (size_t n : g.runs) runs += (runs.empty() ? "" : ", ") + std::to_string(n);
    md << "| " << g.name << " | " << runs << " | " << fmt(g.iqm) << " | " << interval(g.iqm_ci)
       << " | " << fmt(g.mean) << " |\n";
  }
  if (!s.claims.empty()) {
    md << "\n| claim | P(A > B) | 95% CI | verdict |\n|---|---|---|---|\n";
    for (const AcrossSummary::Claim& c : s.claims)
      md << "| " << c.text << " | " << fmt(c.probability) << " | " << interval(c.ci) << " | "
         << c.verdict << " |\n";
  }
  if (!s.left_out.empty()) {
    md << "\nLeft out (not in every " << s.key << "): ";
    for (size_t i = 0; i < s.left_out.size(); ++i) md << (i ? "; " : "") << s.left_out[i];
    md << ".\n";
  }
  if (!s.unfinished.empty()) {
    md << "\nUnfinished runs:\n";
    for (const std::string& u : s.unfinished) md << "- " << u << "\n";
  }
  return md.str();
}

nlohmann::json across_json(const AcrossSummary& s) {
  const auto ci = [](const Interval& i) { return Json::array({i.low, i.high}); };
  Json j = {{"key", s.key},
            {"metric", s.metric},
            {"level", kLevel},
            {"resamples", s.resamples},
            {"strata", Json::array()},
            {"groups", Json::array()},
            {"claims", Json::array()},
            {"left_out", s.left_out},
            {"unfinished", s.unfinished}};
  for (const AcrossSummary::Stratum& t : s.strata)
    j["strata"].push_back({{"name", t.name}, {"still", t.still}, {"oracle", t.oracle}});
  for (const AcrossSummary::Group& g : s.groups)
    j["groups"].push_back({{"name", g.name},
                           {"runs", g.runs},
                           {"iqm", g.iqm},
                           {"iqm_ci", ci(g.iqm_ci)},
                           {"mean", g.mean}});
  for (const AcrossSummary::Claim& c : s.claims)
    j["claims"].push_back({{"claim", c.text},
                           {"a", c.a},
                           {"b", c.b},
                           {"probability", c.probability},
                           {"ci", ci(c.ci)},
                           {"verdict", c.verdict}});
  return j;
}

std::string report_markdown(const ReportSummary& s) {
  std::ostringstream md;
  md << "`" << s.metric << "`: final = the last evaluation, last-10 = the mean of the last "
     << kLastN << " evaluations; 95% percentile-bootstrap intervals of the mean over seeds ("
     << s.resamples << " resamples).\n\n";
  const bool refs = !s.groups.empty() && !std::isnan(s.groups.front().vs_still);
  const bool oracle = refs && !std::isnan(s.groups.front().of_oracle);
  md << "| group | seeds | final | 95% CI | last-10 | 95% CI | IQM (final) | 95% CI | "
     << (refs ? "vs still | " : "") << (oracle ? "of oracle gain | " : "")
     << "per seed: final (seed) |\n"
     << "|---|---|---|---|---|---|---|---|" << (refs ? "---|" : "") << (oracle ? "---|" : "")
     << "---|\n";
  size_t fewest = SIZE_MAX;
  for (const ReportSummary::Group& g : s.groups) {
    fewest = std::min(fewest, g.seeds.size());
    std::string per_seed;
    for (size_t i = 0; i < g.seeds.size(); ++i)
      per_seed += (i ? ", " : "") + fmt(g.final_values[i]) + " (" + g.seeds[i].dump() + ")";
    md << "| " << g.name << " | " << g.seeds.size() << " | " << fmt(g.final_mean) << " | "
       << interval(g.final_ci) << " | " << fmt(g.last10_mean) << " | " << interval(g.last10_ci)
       << " | " << fmt(g.iqm) << " | " << interval(g.iqm_ci) << " | ";
    if (refs) md << fmt(g.vs_still) << " | ";
    if (oracle) md << fmt(g.of_oracle) << " | ";
    md << per_seed << " |\n";
  }
  if (refs)
    md << "\nvs still = final minus standing still's (the zero-action group), seed by seed over "
          "the seeds the two share where they ran the same seeds, share at least two or standing "
          "still ran every seed of the group (a seed's runs share its task set), else the "
          "difference of the means"
       << (oracle ? "; of oracle gain = (final - still) / (oracle - still), the fraction of the "
                    "oracle's gain over standing still a group closes"
                  : "")
       << ".\n";
  if (const auto& d = s.difference)
    md << "\nDifference " << d->a << " - " << d->b
       << " (each group's seeds resampled on their own): final " << fmt(d->final) << " "
       << interval(d->final_ci) << ", last-10 " << fmt(d->last10) << " " << interval(d->last10_ci)
       << ".\n";
  if (const auto& p = s.paired)
    md << "\nPaired by seed (" << seeds(p->seeds) << "; a seed's runs share its task "
       << "set): " << p->a << " - " << p->b << " final " << fmt(p->final) << " "
       << interval(p->final_ci) << ", last-10 " << fmt(p->last10) << " " << interval(p->last10_ci)
       << ".\n";
  if (const auto& im = s.improvement) {
    md << "\nProbability of improvement P(" << im->a << " > " << im->b
       << ") = " << fmt(im->probability) << " " << interval(im->ci)
       << " (final values over all pairs of seeds, stratified bootstrap): " << im->verdict;
    if (im->verdict == "inconclusive")
      md << (std::isnan(im->seeds_needed)
                 ? std::string("; too few seeds to estimate how many it would need")
                 : "; the observed difference of means would need " +
                       (std::isinf(im->seeds_needed) ? std::string("infinitely many")
                                                     : std::to_string(long(im->seeds_needed))) +
                       " seeds per group (two-sided 5% test, power 0.8)");
    md << ".\n";
  }
  if (!s.diverged.empty()) {
    md << "\nDiverged runs (their last evaluation is not finite; it is their final and last-10 "
          "value, and their group's mean and intervals are not numbers):";
    for (const std::string& d : s.diverged) md << "\n- DIVERGED " << d;
    md << "\n";
  }
  if (!s.unfinished.empty()) {
    md << "\nUnfinished runs (their last evaluation so far is counted):";
    for (const std::string& u : s.unfinished) md << "\n- " << u;
    md << "\n";
  }
  if (fewest < 10)
    md << "\nWith " << seeds(fewest) << " a percentile-bootstrap interval is too narrow (it never "
       << "reaches past the seeds' range; for normal seeds it covers about 0.75 of the time at 3 "
       << "seeds, 0.90 at 10): read it as a spread, not as a test.\n";
  return md.str();
}

std::string report_markdown(const std::vector<ReportGroup>& groups, const ReportOptions& options) {
  return report_markdown(summarize_report(groups, options));
}

nlohmann::json report_json(const ReportSummary& s) {
  const auto ci = [](const Interval& i) { return Json::array({i.low, i.high}); };
  Json j = {{"metric", s.metric},         {"level", kLevel},
            {"resamples", s.resamples},   {"groups", Json::array()},
            {"unfinished", s.unfinished}, {"diverged", s.diverged}};
  for (const ReportSummary::Group& g : s.groups) {
    Json per_seed = Json::array();
    for (size_t i = 0; i < g.seeds.size(); ++i)
      if (std::isfinite(g.final_values[i]))
        per_seed.push_back({{"seed", g.seeds[i]}, {"final", g.final_values[i]}});
      else  // "nan", "inf" or "-inf", as metrics.jsonl writes them, and flagged
        per_seed.push_back(
            {{"seed", g.seeds[i]}, {"final", format_value(g.final_values[i])}, {"diverged", true}});
    j["groups"].push_back({{"name", g.name},
                           {"seeds", g.seeds.size()},
                           {"final", g.final_mean},
                           {"final_ci", ci(g.final_ci)},
                           {"last10", g.last10_mean},
                           {"last10_ci", ci(g.last10_ci)},
                           {"iqm", g.iqm},
                           {"iqm_ci", ci(g.iqm_ci)},
                           {"vs_still", std::isnan(g.vs_still) ? Json() : Json(g.vs_still)},
                           {"of_oracle", std::isnan(g.of_oracle) ? Json() : Json(g.of_oracle)},
                           {"per_seed", per_seed}});
  }
  const auto diff = [&](const std::optional<ReportSummary::Difference>& d) {
    if (!d) return Json();
    return Json{{"a", d->a},
                {"b", d->b},
                {"seeds", d->seeds},
                {"seeds_b", d->seeds_b},
                {"by_seed", d->by_seed},
                {"final", d->final},
                {"final_ci", ci(d->final_ci)},
                {"last10", d->last10},
                {"last10_ci", ci(d->last10_ci)}};
  };
  j["difference"] = diff(s.difference);
  j["paired"] = diff(s.paired);
  const auto improvement = [&](const std::optional<ReportSummary::Improvement>& im) {
    if (!im) return Json();
    return Json{{"a", im->a},
                {"b", im->b},
                {"probability", im->probability},
                {"ci", ci(im->ci)},
                {"verdict", im->verdict},
                {"seeds_needed", std::isnan(im->seeds_needed)   ? Json()
                                 : std::isinf(im->seeds_needed) ? Json("inf")
                                                                : Json(im->seeds_needed)}};
  };
  j["claims"] = Json::array();
  for (const ReportSummary::Claim& c : s.claims)
    j["claims"].push_back({{"claim", c.text},
                           {"a", c.a},
                           {"b", c.b},
                           {"kind", std::string(1, c.kind)},
                           {"paired", diff(c.paired)},
                           {"improvement", improvement(c.improvement)},
                           {"verdict", c.verdict}});
  j["vs_still"] = Json::array();
  for (const auto& d : s.vs_still) j["vs_still"].push_back(diff(d));
  j["improvement"] = improvement(s.improvement);
  return j;
}

namespace {

// The file's text, or "" when it does not exist.
std::string text_of(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

// `word` as one shell word: bare when it holds nothing the shell reads, else in single quotes,
// or in double quotes (\ " $ ` escaped) when it holds a single quote.
std::string shell_word(const std::string& word) {
  if (!word.empty() && word.find_first_of(" ()<>=,;&|*?[]{}~#!$`'\"\\\t\n") == std::string::npos)
    return word;
  if (word.find('\'') == std::string::npos) return "'" + word + "'";
  std::string out = "\"";
  for (char c : word) {
    if (c == '\\' || c == '"' || c == '$' || c == '`') out += '\\';
    out += c;
  }
  return out + "\"";
}

std::string report_page(const ReportSummary& s, const ReportOptions& options,
                        const std::string& dir, const std::string& sweep_dir,
                        const std::string& command, const std::string& spec) {
  std::ostringstream w;
  const fs::path d(dir);
  const fs::path spec_path = spec.empty() ? d / "spec.json" : fs::path(spec);
  w << "# " << (options.title.empty() ? s.metric : options.title) << "\n\nMade by `" << command
    << "` (the runs are `" << sweep_dir
    << "/runs/NAME/`, each with its config, task set and metrics; `ocean sweep "
    << spec_path.string()
    << "` runs what is missing, two at a time with `--jobs 2`, or on Slurm with "
       "`--backend slurm`).\n\n";
  if (const std::string text = text_of(spec_path); !text.empty())
    w << "```json\n" << text << (text.back() == '\n' ? "" : "\n") << "```\n\n";
  w << "## Machine and wall time (`" << sweep_dir << "/sweep_log.txt`)\n\n";
  std::istringstream log(text_of(fs::path(sweep_dir) / "sweep_log.txt"));
  std::string line;
  bool any = false;
  while (std::getline(log, line)) w << "    " << line << "\n", any = true;
  if (!any) w << "    (no sweep log)\n";
  if (!s.claims.empty()) {
    w << "\n## Verdicts\n\n"
      << "Final " << s.metric
      << ". The verdict reads the probability of improvement P(A > B) over all pairs of seeds "
         "(Agarwal et al. 2021, rliable) and its 95% stratified-bootstrap interval: `A>B` is "
         "reproduced when the interval lies above 0.5, not reproduced below 0.5, inconclusive "
         "when it holds 0.5 (then: the seeds per agent that the observed difference of means "
         "would need, two-sided 5% test at power 0.8); `A=B` is inconclusive (consistent) when "
         "it holds 0.5, not reproduced otherwise. Beside it the difference paired by seed (a "
         "seed's runs share its task set) with its 95% bootstrap interval over seeds."
      << (std::any_of(s.claims.begin(), s.claims.end(),
                      [](const auto& c) { return c.verdict.rfind("pending", 0) == 0; })
              ? " A claim is pending while a run of A or B is short of its iterations: no "
                "verdict on agents still training."
              : "")
      << (std::any_of(s.claims.begin(), s.claims.end(),
                      [](const auto& c) { return c.verdict.rfind("none (one seed", 0) == 0; })
              ? " With one seed of A or B there is one pair of runs, P(A > B) is 0 or 1 and its "
                "interval a point: no verdict."
              : "")
      << "\n\n| claim | as run | seeds | P(A > B) | 95% CI | final A - B (paired) | 95% CI | "
         "last-10 A "
         "- B | 95% CI | verdict | seeds needed |\n|---|---|---|---|---|---|---|---|---|---|---|\n";
    for (const ReportSummary::Claim& c : s.claims) {
      w << "| `" << c.text << "` | " << c.a << " " << c.kind << " " << c.b << " | ";
      if (c.paired)
        w << c.paired->seeds << " | ";
      else
        w << "- | ";
      if (c.improvement)
        w << fmt(c.improvement->probability) << " | " << interval(c.improvement->ci) << " | ";
      else
        w << "- | - | ";
      if (c.paired)
        w << fmt(c.paired->final) << " | " << interval(c.paired->final_ci) << " | "
          << fmt(c.paired->last10) << " | " << interval(c.paired->last10_ci) << " | ";
      else
        w << "- | - | - | - | ";
      const double n = c.improvement ? c.improvement->seeds_needed : std::nan("");
      w << "**" << c.verdict << "** | "
        << (c.verdict != "inconclusive" || std::isnan(n) ? std::string("-")
            : std::isinf(n)                              ? std::string("inf")
                                                         : std::to_string(long(n)))
        << " |\n";
    }
  }
  if (!s.vs_still.empty()) {
    w << "\nEach group against standing still (`zero-action`): did it learn anything? Paired by "
         "seed on the seeds the two share, where they ran the same seeds, share at least two or "
         "standing still ran every seed of the group (a seed's runs share its task set), else the "
         "difference of the two means, each group's seeds resampled on their own.\n\n"
         "| group | seeds | final - still | 95% CI | last-10 - still | 95% CI |\n"
         "|---|---|---|---|---|---|\n";
    for (const auto& v : s.vs_still)
      w << "| " << v.a << " | "
        << (v.by_seed ? std::to_string(v.seeds) + (v.seeds == 1 ? " pair" : " pairs")
                      : std::to_string(v.seeds) + " vs " + std::to_string(v.seeds_b))
        << " | " << fmt(v.final) << " | " << interval(v.final_ci) << " | " << fmt(v.last10) << " | "
        << interval(v.last10_ci) << " |\n";
  }
  w << "\n" << text_of(d / "reading.md");
  w << "\n## " << (s.metric == "test_return" ? std::string("Test-task return") : s.metric)
    << "\n\n![" << s.metric << " vs env steps](" << s.metric << ".svg)\n\n";
  w << report_markdown(s);
  w << "\n" << text_of(d / "paper.md");
  return w.str();
}

std::string report_svg(const std::vector<ReportGroup>& groups, const ReportOptions& options) {
  struct Curve {
    std::vector<double> x, mean, low, high;
  };
  std::vector<Curve> curves;  // bands and lines resample from each group's own stream
  // Per group: drawn as a horizontal line (its mean final value and interval) or as a curve.
  std::vector<char> as_line(groups.size(), 0);
  std::vector<double> line_y(groups.size(), 0);
  std::vector<Interval> line_ci(groups.size());
  double x0 = INFINITY, x1 = -INFINITY, y0 = INFINITY, y1 = -INFINITY;
  double lx0 = INFINITY, lx1 = -INFINITY;  // the lines' own x range, used if there is no curve
  for (size_t gi = 0; gi < groups.size(); ++gi) {
    const ReportGroup& g = groups[gi];
    const auto all_agent = [&](const char* agent) {  // e.g. one standing-still group per task
      return !g.runs.empty() && std::all_of(g.runs.begin(), g.runs.end(), [&](const ReportRun* r) {
        return r->config.value("agent", "") == agent;
      });
    };
    const auto listed = [&](const std::vector<std::string>& list) {
      return std::find(list.begin(), list.end(), g.name) != list.end();
    };
    const bool reference =
        (all_agent("zero-action") || all_agent("sac-oracle")) && !listed(options.curves);
    if ((listed(options.lines) || reference) && all_finite(g.final_values)) {
      as_line[gi] = 1;
      line_y[gi] = mean(g.final_values);
      Rng line_rng = stream(2022, "line " + g.name);
      line_ci[gi] = bootstrap_mean(g.final_values, kLevel, kCurveResamples, line_rng);
      y0 = std::min(y0, line_ci[gi].low), y1 = std::max(y1, line_ci[gi].high);
      for (const ReportRun* r : g.runs)
        for (const auto& [x, y] : points(*r, options.metric))
          lx0 = std::min(lx0, x), lx1 = std::max(lx1, x);
      curves.emplace_back();
      continue;
    }
    std::vector<std::map<double, double>> per_run;
    for (const ReportRun* r : g.runs) {
      std::map<double, double> m;
      for (const auto& [x, y] : points(*r, options.metric)) m[x] = y;
      per_run.push_back(std::move(m));
    }
    Curve c;
    Rng rng = stream(2020, "band " + g.name);
    for (const auto& [x, y] : per_run.front()) {
      std::vector<double> ys;
      for (const auto& m : per_run)
        if (const auto it = m.find(x); it != m.end()) ys.push_back(it->second);
      if (ys.size() != per_run.size()) continue;  // only x values every seed has
      const Interval ci = bootstrap_mean(ys, kLevel, kCurveResamples, rng);
      c.x.push_back(x), c.mean.push_back(mean(ys)), c.low.push_back(ci.low),
          c.high.push_back(ci.high);
      x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, ci.low),
      y1 = std::max(y1, ci.high);
    }
    curves.push_back(std::move(c));
  }
  if (!std::isfinite(x0)) x0 = lx0, x1 = lx1;  // only lines
  if (!std::isfinite(x0)) x0 = 0, x1 = 1;
  if (!(x1 > x0)) x1 = x0 + 1;
  if (!(y1 > y0)) y0 -= 1, y1 += 1;
  const double pad = 0.05 * (y1 - y0);
  y0 -= pad, y1 += pad;
  const double W = 760, H = 460, L = 70, R = 20, T = 40, B = 50;
  auto px = [&](double x) { return L + (x - x0) / (x1 - x0) * (W - L - R); };
  auto py = [&](double y) { return H - B - (y - y0) / (y1 - y0) * (H - T - B); };
  std::ostringstream s;
  char buf[128];
  auto pt = [&](double x, double y) {
    std::snprintf(buf, sizeof buf, "%.1f,%.1f ", px(x), py(y));
    return std::string(buf);
  };
  const std::string title = options.title.empty()
                                ? options.metric + ": mean over seeds, 95% bootstrap band"
                                : options.title;
  // A long title gets a smaller font (sans-serif averages about 0.55 em a character), so that
  // it fits the figure's width instead of running past both edges; 14 at most, 8 at least.
  const double title_font = std::clamp((W - 20) / (0.55 * double(title.size())), 8.0, 14.0);
  std::snprintf(buf, sizeof buf, "%.1f", title_font);
  s << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << W << "\" height=\"" << H
    << "\" font-family=\"sans-serif\" font-size=\"12\">\n"
    << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
    << "<text x=\"" << W / 2 << "\" y=\"22\" text-anchor=\"middle\" font-size=\"" << buf << "\">"
    << escape(title) << "</text>\n";
  for (double t : ticks(x0, x1, 6)) {
    std::snprintf(buf, sizeof buf, "%.1f", px(t));
    s << "<line x1=\"" << buf << "\" x2=\"" << buf << "\" y1=\"" << T << "\" y2=\"" << H - B
      << "\" stroke=\"#eee\"/>\n<text x=\"" << buf << "\" y=\"" << H - B + 16
      << "\" text-anchor=\"middle\">" << tick_label(t) << "</text>\n";
  }
  for (double t : ticks(y0, y1, 6)) {
    std::snprintf(buf, sizeof buf, "%.1f", py(t));
    s << "<line x1=\"" << L << "\" x2=\"" << W - R << "\" y1=\"" << buf << "\" y2=\"" << buf
      << "\" stroke=\"#eee\"/>\n<text x=\"" << L - 6 << "\" y=\"" << buf
      << "\" text-anchor=\"end\" dominant-baseline=\"middle\">" << tick_label(t) << "</text>\n";
  }
  s << "<rect x=\"" << L << "\" y=\"" << T << "\" width=\"" << W - L - R << "\" height=\""
    << H - T - B << "\" fill=\"none\" stroke=\"#333\"/>\n"
    << "<text x=\"" << (L + W - R) / 2 << "\" y=\"" << H - 12
    << "\" text-anchor=\"middle\">env steps</text>\n"
    << "<text transform=\"translate(16," << (T + H - B) / 2
    << ") rotate(-90)\" text-anchor=\"middle\">" << escape(options.metric) << "</text>\n";
  struct LegendItem {
    const char* color;
    bool dashed;
    std::string label;
  };
  std::vector<LegendItem> legend;
  std::vector<std::array<double, 2>> drawn;  // the plotted points, in pixels
  for (size_t g = 0; g < curves.size(); ++g) {
    const Curve& c = curves[g];
    const char* color = kColors[g % std::size(kColors)];
    if (as_line[g]) {  // a reference: dashed across the plot, its interval as a band
      std::snprintf(buf, sizeof buf, "%.1f", py(line_ci[g].high));
      const std::string top = buf;
      std::snprintf(buf, sizeof buf, "%.1f", py(line_ci[g].low) - py(line_ci[g].high));
      s << "<rect class=\"line-band\" x=\"" << L << "\" y=\"" << top << "\" width=\"" << W - L - R
        << "\" height=\"" << buf << "\" fill=\"" << color << "\" fill-opacity=\"0.12\"/>\n";
      std::snprintf(buf, sizeof buf, "%.1f", py(line_y[g]));
      s << "<line class=\"reference\" x1=\"" << L << "\" x2=\"" << W - R << "\" y1=\"" << buf
        << "\" y2=\"" << buf << "\" stroke=\"" << color
        << "\" stroke-width=\"1.8\" stroke-dasharray=\"6,4\"/>\n";
      // An unfinished run's value is its last evaluation so far, not a final one.
      const bool short_of_target =
          std::any_of(groups[g].runs.begin(), groups[g].runs.end(), unfinished);
      legend.push_back({color, true,
                        groups[g].name + " (" + seeds(groups[g].runs.size()) +
                            (short_of_target ? ", unfinished, last " : ", final ") +
                            fmt(line_y[g]) + ")"});
      for (int k = 0; k <= 60; ++k) drawn.push_back({L + (W - L - R) * k / 60, py(line_y[g])});
      continue;
    }
    std::string band, line;
    for (size_t i = 0; i < c.x.size(); ++i)
      band += pt(c.x[i], c.high[i]), line += pt(c.x[i], c.mean[i]);
    for (size_t i = c.x.size(); i-- > 0;) band += pt(c.x[i], c.low[i]);
    s << "<polygon class=\"band\" points=\"" << band << "\" fill=\"" << color
      << "\" fill-opacity=\"0.18\" stroke=\"none\"/>\n"
      << "<polyline class=\"mean\" points=\"" << line << "\" fill=\"none\" stroke=\"" << color
      << "\" stroke-width=\"1.8\"/>\n";
    legend.push_back({color, false, groups[g].name + " (" + seeds(groups[g].runs.size()) + ")"});
    for (size_t i = 0; i < c.x.size(); ++i)
      for (const double y : {c.low[i], c.mean[i], c.high[i]}) drawn.push_back({px(c.x[i]), py(y)});
  }
  // The legend goes last, on a white box, at the left or right edge of the plot where it covers
  // the fewest drawn points (the highest such place, the left first), so that no line runs
  // through its labels: in the middle when the curves lie low and reference lines run high.
  size_t longest = 0;
  for (const LegendItem& item : legend) longest = std::max(longest, item.label.size());
  const double lw = 40 + 6.6 * double(longest), lh = 8 + 16 * double(legend.size());
  double bx = L + 4, by = T + 4;
  size_t fewest = SIZE_MAX;
  for (double y = T + 4; y + lh <= H - B - 4 + 1e-9; y += 8)
    for (const double x : {L + 4, W - R - 4 - lw}) {
      const size_t n = size_t(std::count_if(drawn.begin(), drawn.end(), [&](const auto& p) {
        return p[0] >= x && p[0] <= x + lw && p[1] >= y && p[1] <= y + lh;
      }));
      if (n < fewest) bx = x, by = y, fewest = n;
    }
  if (!legend.empty()) {
    std::snprintf(buf, sizeof buf, "x=\"%.1f\" y=\"%.1f\" width=\"%.1f\" height=\"%.1f\"", bx, by,
                  lw, lh);
    s << "<rect class=\"legend\" " << buf
      << " fill=\"white\" fill-opacity=\"0.85\" stroke=\"#ccc\"/>\n";
    for (size_t i = 0; i < legend.size(); ++i) {
      const double ly = by + 12 + 16 * double(i);
      s << "<line x1=\"" << bx + 6 << "\" x2=\"" << bx + 26 << "\" y1=\"" << ly << "\" y2=\"" << ly
        << "\" stroke=\"" << legend[i].color << "\" stroke-width=\"3\""
        << (legend[i].dashed ? " stroke-dasharray=\"6,4\"" : "") << "/>\n<text x=\"" << bx + 32
        << "\" y=\"" << ly << "\" dominant-baseline=\"middle\">" << escape(legend[i].label)
        << "</text>\n";
    }
  }
  s << "</svg>\n";
  return s.str();
}

std::array<size_t, 2> drop_runs_under_way(std::vector<ReportRun>& runs, const std::string& metric) {
  const auto has_metric = [&](const ReportRun& r) {
    return std::any_of(r.metrics.begin(), r.metrics.end(),
                       [&](const Row& row) { return row.count(metric) > 0; });
  };
  const bool any = std::any_of(runs.begin(), runs.end(), has_metric);
  const size_t empty = std::erase_if(runs, [](const ReportRun& r) { return r.metrics.empty(); });
  const size_t early =
      any ? std::erase_if(runs, [&](const ReportRun& r) { return !has_metric(r); }) : 0;
  return {empty, early};
}

int report_command(std::span<char*> args) {
  std::vector<std::string> paths;
  ReportOptions options;
  std::string out, spec, across;
  bool page = false;
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string_view a = args[i];
    if (a == "--help") {
      std::fputs(kUsage, stdout);
      return kOk;
    }
    if (a == "--page") {
      page = true;
      continue;
    }
    if (a.starts_with("--")) {
      if (i + 1 >= args.size() ||
          (a != "--metric" && a != "--by" && a != "--diff" && a != "--out" && a != "--title" &&
           a != "--lines" && a != "--curves" && a != "--claim" && a != "--spec" &&
           a != "--across")) {
        std::fprintf(stderr, "ocean report: unknown or incomplete flag '%s'\n%s", args[i], kUsage);
        return kUsageError;
      }
      const std::string v = args[++i];
      if (a == "--metric") options.metric = v;
      if (a == "--by") options.by = split(v);
      if (a == "--diff") options.diff = split(v);
      if (a == "--out") out = v;
      if (a == "--title") options.title = v;
      if (a == "--lines") options.lines = split(v);
      if (a == "--curves") options.curves = split(v);
      if (a == "--claim") options.claims.push_back(v);
      if (a == "--spec") spec = v;
      if (a == "--across") across = v;
    } else {
      paths.emplace_back(a);
    }
  }
  if (paths.empty() || (!options.diff.empty() && options.diff.size() != 2) ||
      (!spec.empty() && !page)) {
    std::fputs(kUsage, stderr);
    return kUsageError;
  }
  if (!across.empty() &&
      (page || !options.diff.empty() || !options.lines.empty() || !options.curves.empty())) {
    std::fprintf(stderr, "ocean report: --across makes a table over tasks only; --%s is per task\n",
                 page                     ? "page"
                 : !options.diff.empty()  ? "diff"
                 : !options.lines.empty() ? "lines"
                                          : "curves");
    return kUsageError;
  }
  try {
    if (!spec.empty() && !fs::is_regular_file(spec))
      throw std::invalid_argument(spec + ": no such sweep spec (--spec)");
    std::vector<ReportRun> runs = load_runs(paths);
    const auto [empty, early] = drop_runs_under_way(runs, options.metric);
    if (empty > 0)
      std::fprintf(stderr, "ocean report: %zu run%s with no rows yet left out\n", empty,
                   empty == 1 ? "" : "s");
    if (early > 0)
      std::fprintf(stderr, "ocean report: %zu run%s with no evaluation of '%s' yet left out\n",
                   early, early == 1 ? "" : "s", options.metric.c_str());
    if (out.empty()) {  // beside the first path
      fs::path first = fs::path(paths.front()).lexically_normal();
      if (first.filename().empty()) first = first.parent_path();
      out = first.has_parent_path() ? first.parent_path().string() : ".";
    }
    if (!across.empty()) {
      const AcrossSummary summary = summarize_across(runs, options, across);
      const std::string base = (fs::path(out) / (options.metric + "-across-" + across)).string();
      const std::string md = across_markdown(summary);
      fs::create_directories(out);
      write_text(base + ".md", md);
      write_text(base + ".json", across_json(summary).dump(2) + "\n");
      std::fputs(md.c_str(), stdout);
      std::fprintf(stderr, "ocean report: wrote %s.md, %s.json\n", base.c_str(), base.c_str());
      return kOk;
    }
    const std::vector<ReportGroup> groups = group_runs(runs, options);
    if (groups.empty())
      throw std::invalid_argument("no run has an evaluation of '" + options.metric + "' yet");
    const ReportSummary summary = summarize_report(groups, options);
    const std::string md = report_markdown(summary);
    const fs::path base = fs::path(out) / options.metric;
    fs::create_directories(out);
    write_text(base.string() + ".md", md);
    write_text(base.string() + ".json", report_json(summary).dump(2) + "\n");
    write_text(base.string() + ".svg", report_svg(groups, options));
    std::string wrote =
        base.string() + ".md, " + base.string() + ".json, " + base.string() + ".svg";
    if (std::system("command -v rsvg-convert >/dev/null 2>&1") == 0) {
      const std::string png = base.string() + ".png";
      const std::string cmd = "rsvg-convert -o '" + png + ".tmp' '" + base.string() +
                              ".svg' && mv '" + png + ".tmp' '" + png + "'";
      if (std::system(cmd.c_str()) == 0) wrote += ", " + png;
    }
    if (page) {  // the claim folder's page and its verdicts
      std::string command = "ocean report";
      for (const char* a : args) command += " " + shell_word(a);
      write_text((fs::path(out) / "README.md").string(),
                 report_page(summary, options, out, paths.front(), command, spec));
      write_text((fs::path(out) / "verdicts.json").string(),
                 report_json(summary)["claims"].dump(2) + "\n");
      wrote += ", " + out + "/README.md, " + out + "/verdicts.json";
    }
    std::fputs(md.c_str(), stdout);
    std::fprintf(stderr, "ocean report: wrote %s\n", wrote.c_str());
    return kOk;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ocean report: %s\n", e.what());
    return kRunError;
  }
}

}  // namespace ocean::bench
