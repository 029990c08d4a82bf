// `ocean report` on synthetic run folders: grouping, the table's numbers, the difference, the
// SVG's curves, and errors naming the file.
#include "bench/report.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <tuple>

namespace ocean::bench {
namespace {

namespace fs = std::filesystem;

// An empty folder `name` under the system's temporary directory (removed first if there).
fs::path fresh_folder(const std::string& name) {
  const fs::path root = fs::temp_directory_path() / name;
  fs::remove_all(root);
  return root;
}

// A run folder: config.json (agent, seed, num_iterations) and metrics.csv with `returns`.
void write_run(const fs::path& dir, const std::string& agent, int seed,
               const std::vector<double>& returns, int num_iterations,
               const std::string& task = "t") {
  fs::create_directories(dir);
  std::ofstream(dir / "config.json") << nlohmann::json{
      {"agent", agent},
      {"seed", seed},
      {"num_iterations", num_iterations},
      {"task", task}}.dump();
  std::ofstream csv(dir / "metrics.csv");
  csv << "env_steps,iteration,test_return\n";
  for (size_t i = 0; i < returns.size(); ++i)
    csv << 100 * (i + 1) << "," << i + 1 << "," << returns[i] << "\n";
}

fs::path runs_folder() {
  const fs::path root = fresh_folder("ocean_report_test");
  // Two agents, three seeds each; twelve evaluations; pearl's last value is 10 + seed,
  // ocean's 20 + seed; the last 10 of ocean's average 15 + seed.
  for (int seed = 0; seed < 3; ++seed) {
    std::vector<double> p(12, 0.0), o(12, 0.0);
    p.back() = 10 + seed;
    for (int i = 2; i < 12; ++i) o[size_t(i)] = 15 + seed + (i == 11 ? 5 : i == 10 ? -5 : 0);
    write_run(root / "runs" / ("pearl-s" + std::to_string(seed)), "pearl", seed, p, 12);
    write_run(root / "runs" / ("ocean-s" + std::to_string(seed)), "ocean", seed, o, 12);
  }
  return root;
}

TEST(Report, GroupsByConfigKeyWithMeansIntervalsAndTheDifference) {
  const fs::path root = runs_folder();
  const std::vector<std::string> paths = {(root / "runs").string()};
  const std::vector<ReportRun> runs = load_runs(paths);
  ASSERT_EQ(runs.size(), 6u);
  ReportOptions options;
  options.by = {"agent"};
  options.resamples = 2000;
  const std::vector<ReportGroup> groups = group_runs(runs, options);
  ASSERT_EQ(groups.size(), 2u);
  EXPECT_EQ(groups[0].name, "ocean");  // folders are read in name order
  EXPECT_EQ(groups[0].final_values, (std::vector<double>{20, 21, 22}));
  EXPECT_EQ(groups[0].last10, (std::vector<double>{15, 16, 17}));
  EXPECT_EQ(groups[1].last10, (std::vector<double>{1, 1.1, 1.2}));
  const std::string md = report_markdown(groups, options);
  EXPECT_NE(md.find("| ocean | 3 | 21.00 | ["), std::string::npos) << md;
  EXPECT_NE(md.find("| pearl | 3 | 11.00 | ["), std::string::npos) << md;
  EXPECT_NE(md.find("20.00 (0), 21.00 (1), 22.00 (2)"), std::string::npos) << md;
  EXPECT_NE(md.find("Difference ocean - pearl"), std::string::npos) << md;
  EXPECT_NE(md.find("final 10.00 ["), std::string::npos) << md;  // 21 - 11
  // Paired by seed every difference is 10 (final) and 15 + s - (1 + s / 10) (last-10).
  const auto paired = paired_by_seed(groups[0], groups[1]);
  EXPECT_EQ(paired[0], (std::vector<double>{10, 10, 10}));
  EXPECT_NEAR(paired[1][2], 17 - 1.2, 1e-12);
  EXPECT_NE(md.find("Paired by seed (3 seeds; a seed's runs share its task set): ocean - pearl "
                    "final 10.00 [10.00, 10.00]"),
            std::string::npos)
      << md;
  EXPECT_EQ(md.find("Unfinished"), std::string::npos) << md;
  // Every ocean seed (20, 21, 22) beats every pearl seed (10, 11, 12): P = 1 in every
  // resample, so the verdict is ocean > pearl; with three seeds the IQM is the mean.
  EXPECT_NE(md.find("P(ocean > pearl) = 1.00 [1.00, 1.00]"), std::string::npos) << md;
  EXPECT_NE(md.find("stratified bootstrap): ocean > pearl."), std::string::npos) << md;
  EXPECT_NE(md.find("| 21.00 | [20.00, 22.00] | 20.00 (0)"), std::string::npos) << md;

  // The JSON holds the numbers of the same summary (the same resampled intervals).
  const ReportSummary summary = summarize_report(groups, options);
  EXPECT_EQ(report_markdown(summary), md);
  const nlohmann::json j = report_json(summary);
  ASSERT_EQ(j["groups"].size(), 2u);
  EXPECT_EQ(j["groups"][0]["name"], "ocean");
  EXPECT_EQ(j["groups"][0]["seeds"], 3);
  EXPECT_DOUBLE_EQ(j["groups"][0]["final"].get<double>(), 21);
  EXPECT_DOUBLE_EQ(j["groups"][0]["final_ci"][0].get<double>(), summary.groups[0].final_ci.low);
  EXPECT_EQ(j["groups"][0]["per_seed"][2], (nlohmann::json{{"seed", 2}, {"final", 22.0}}));
  EXPECT_EQ(j["paired"]["a"], "ocean");
  EXPECT_EQ(j["paired"]["seeds"], 3);
  EXPECT_DOUBLE_EQ(j["paired"]["final"].get<double>(), 10);
  EXPECT_DOUBLE_EQ(j["paired"]["final_ci"][1].get<double>(), 10);
  EXPECT_NEAR(j["paired"]["last10"].get<double>(), 14.9, 1e-12);  // 15 + s - (1 + s / 10)
  EXPECT_TRUE(j["unfinished"].empty());
  EXPECT_EQ(j["improvement"]["verdict"], "ocean > pearl");
  EXPECT_DOUBLE_EQ(j["improvement"]["probability"].get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(j["groups"][1]["iqm"].get<double>(), 11.0);

  const std::string svg = report_svg(groups, options);
  size_t curves = 0;
  for (size_t at = svg.find("class=\"mean\""); at != std::string::npos;
       at = svg.find("class=\"mean\"", at + 1))
    ++curves;
  EXPECT_EQ(curves, 2u);
  EXPECT_NE(svg.find("ocean (3 seeds)"), std::string::npos);
}

// A group's intervals come from its own resampling stream: giving the report another group, or
// the same groups in another order, leaves them as they were (they used to shift a little).
TEST(Report, AGroupsIntervalsAreItsOwn) {
  const fs::path root = runs_folder();
  const std::vector<std::string> paths = {(root / "runs").string()};
  const std::vector<ReportRun> runs = load_runs(paths);
  ReportOptions options;
  options.by = {"agent"};
  options.resamples = 500;
  const std::vector<ReportGroup> both = group_runs(runs, options);
  ASSERT_EQ(both.size(), 2u);
  const ReportSummary together = summarize_report(both, options);
  const ReportSummary alone = summarize_report({both[1]}, options);
  const ReportSummary reversed = summarize_report({both[1], both[0]}, options);
  const auto same = [](const Interval& a, const Interval& b) {
    return a.low == b.low && a.high == b.high;
  };
  const ReportSummary::Group& pearl = together.groups[1];
  ASSERT_EQ(pearl.name, "pearl");
  EXPECT_LT(pearl.final_ci.low, pearl.final_ci.high);  // 10, 11, 12: a real interval
  for (const ReportSummary* s : {&alone, &reversed}) {
    const ReportSummary::Group& g = s->groups[0];
    ASSERT_EQ(g.name, "pearl");
    EXPECT_TRUE(same(g.final_ci, pearl.final_ci));
    EXPECT_TRUE(same(g.last10_ci, pearl.last10_ci));
    EXPECT_TRUE(same(g.iqm_ci, pearl.iqm_ci));
  }
  EXPECT_TRUE(same(reversed.groups[1].final_ci, together.groups[0].final_ci));
}

// The figure's title shrinks to fit its width: a short one at 14, a 120-character one smaller
// (it used to run past both edges of the 760-wide figure), a very long one at the floor of 8.
TEST(Report, ALongTitleGetsASmallerFontToFitTheFigure) {
  const fs::path root = runs_folder();
  const std::vector<std::string> paths = {(root / "runs").string()};
  const std::vector<ReportRun> runs = load_runs(paths);
  ReportOptions options;
  options.by = {"agent"};
  options.resamples = 100;
  const std::vector<ReportGroup> groups = group_runs(runs, options);
  auto font_of_title = [&](const std::string& title) {
    options.title = title;
    const std::string svg = report_svg(groups, options);
    const size_t at = svg.find("text-anchor=\"middle\" font-size=\"");
    EXPECT_NE(at, std::string::npos);
    return std::stod(svg.substr(at + 32));
  };
  EXPECT_DOUBLE_EQ(font_of_title("short"), 14.0);
  const double mid = font_of_title(std::string(120, 'x'));
  EXPECT_LT(mid, 14.0);
  EXPECT_LE(0.55 * mid * 120, 740.0 + 1e-9);
  EXPECT_DOUBLE_EQ(font_of_title(std::string(400, 'x')), 8.0);
}

// Overlapping groups: P(A > B) holds 0.5 in its interval, the verdict is inconclusive and the
// report says how many seeds the observed difference would need; one clearly below reads B > A.
TEST(Report, ProbabilityOfImprovementVerdicts) {
  const fs::path root = fresh_folder("ocean_report_poi_test");
  const std::vector<double> a = {1, 4, 2, 5, 3}, b = {2, 3, 1, 6, 2.5};
  for (int seed = 0; seed < 5; ++seed) {
    write_run(root / "runs" / ("a-s" + std::to_string(seed)), "a", seed, {a[size_t(seed)]}, 1);
    write_run(root / "runs" / ("b-s" + std::to_string(seed)), "b", seed, {b[size_t(seed)]}, 1);
    write_run(root / "runs" / ("c-s" + std::to_string(seed)), "c", seed, {-10.0 - seed}, 1);
  }
  ReportOptions options;
  options.by = {"agent"};
  options.resamples = 2000;
  options.diff = {"a", "b"};
  const std::vector<std::string> paths = {(root / "runs").string()};
  const std::vector<ReportRun> runs = load_runs(paths);  // the groups point into it
  const std::vector<ReportGroup> groups = group_runs(runs, options);
  const ReportSummary s = summarize_report(groups, options);
  ASSERT_TRUE(s.improvement);
  EXPECT_DOUBLE_EQ(s.improvement->probability, probability_of_improvement(a, b));
  EXPECT_EQ(s.improvement->verdict, "inconclusive");
  EXPECT_DOUBLE_EQ(s.improvement->seeds_needed, seeds_needed(a, b));
  EXPECT_NE(report_markdown(s).find("seeds per group (two-sided 5% test, power 0.8)"),
            std::string::npos);
  options.diff = {"c", "a"};
  const ReportSummary below = summarize_report(groups, options);
  EXPECT_EQ(below.improvement->verdict, "c < a");
  EXPECT_DOUBLE_EQ(below.improvement->probability, 0.0);
}

TEST(Report, UnfinishedRunsAreNamed) {
  const fs::path root = runs_folder();
  write_run(root / "runs" / "pearl-s9", "pearl", 9, {1, 2, 3}, 12);
  const std::vector<std::string> paths = {(root / "runs").string()};
  const std::vector<ReportRun> runs = load_runs(paths);
  ReportOptions options;
  options.resamples = 200;
  const std::string md = report_markdown(group_runs(runs, options), options);
  EXPECT_NE(md.find("pearl-s9: 3 of 12 iterations"), std::string::npos) << md;
  EXPECT_NE(md.find("| pearl | 4 |"), std::string::npos) << md;
}

// A claim on agents still training gets no verdict: its numbers are shown, its verdict is pending;
// nor does a claim with one seed of either agent (one pair of runs gives P(A > B) 0 or 1), nor the
// difference of the two groups.
TEST(Report, AClaimOnUnfinishedRunsIsPending) {
  const fs::path root = fresh_folder("ocean_report_test_pending");
  write_run(root / "runs" / "pearl-s0", "pearl", 0, {1, 2, 3}, 3);
  write_run(root / "runs" / "ocean-s0", "ocean", 0, {5, 6, 7}, 3);
  write_run(root / "runs" / "ocean-s1", "ocean", 1, {5, 6}, 3);
  ReportOptions options;
  options.resamples = 50;
  options.claims = {"ocean>pearl"};
  const std::vector<std::string> paths = {(root / "runs").string()};
  const ReportSummary s = summarize_report(group_runs(load_runs(paths), options), options);
  ASSERT_EQ(s.claims.size(), 1u);
  EXPECT_EQ(s.claims[0].verdict, "pending (1 run unfinished)");
  write_run(root / "runs" / "ocean-s1", "ocean", 1, {5, 6, 7}, 3);
  const ReportSummary done = summarize_report(group_runs(load_runs(paths), options), options);
  EXPECT_EQ(done.claims[0].verdict, "none (one seed: no interval)");
  ASSERT_TRUE(done.improvement);  // two groups: their difference too, with no verdict either
  EXPECT_DOUBLE_EQ(done.improvement->probability, 1.0);
  EXPECT_EQ(done.improvement->verdict, "none (one seed: no interval)");
  write_run(root / "runs" / "pearl-s1", "pearl", 1, {1, 2, 4}, 3);
  const ReportSummary two = summarize_report(group_runs(load_runs(paths), options), options);
  EXPECT_EQ(two.claims[0].verdict, "reproduced");
  EXPECT_EQ(two.improvement->verdict, "ocean > pearl");
}

TEST(Report, OneSeedIsOneSeed) {
  const fs::path root = fresh_folder("ocean_report_test_one");
  write_run(root / "runs" / "pearl-s0", "pearl", 0, {1, 2, 3}, 3);
  const std::vector<std::string> paths = {(root / "runs").string()};
  const std::vector<ReportRun> runs = load_runs(paths);
  ReportOptions options;
  options.resamples = 50;
  const std::vector<ReportGroup> groups = group_runs(runs, options);
  EXPECT_NE(report_markdown(groups, options).find("With 1 seed a percentile"), std::string::npos);
  const std::string svg = report_svg(groups, options);
  EXPECT_NE(svg.find("pearl (1 seed)"), std::string::npos) << svg;
  EXPECT_EQ(svg.find("1 seeds"), std::string::npos);
}

// A line whose run is short of its num_iterations says so in the legend: its value is the last
// evaluation so far, not a final one.
TEST(Report, AnUnfinishedLineSaysSo) {
  const fs::path root = fresh_folder("ocean_report_test_unfinished_line");
  write_run(root / "runs" / "pearl-0", "pearl", 0, {10, 20, 35}, 3);
  write_run(root / "runs" / "rl2-0", "rl2", 0, {10, 15, 30}, 3);
  write_run(root / "runs" / "rl2-1", "rl2", 1, {10, 15}, 3);
  const std::vector<std::string> paths = {(root / "runs").string()};
  const std::vector<ReportRun> runs = load_runs(paths);
  ReportOptions options;
  options.resamples = 50;
  options.lines = {"rl2"};
  const std::string svg = report_svg(group_runs(runs, options), options);
  EXPECT_NE(svg.find("rl2 (2 seeds, unfinished, last 22.50)"), std::string::npos) << svg;
  EXPECT_EQ(svg.find("rl2 (2 seeds, final"), std::string::npos) << svg;
  fs::remove_all(root);
}

// With standing still (zero-action, here one iteration) and the oracle among the groups, the
// table says each group's gain over standing still and the fraction of the oracle's gain it
// closes; standing still and the groups named by --lines are dashed lines, not curves.
TEST(Report, ReferencesAreLinesAndColumns) {
  const fs::path root = fresh_folder("ocean_report_test_refs");
  for (int seed = 0; seed < 2; ++seed) {
    write_run(root / "runs" / ("still-" + std::to_string(seed)), "zero-action", seed, {10}, 1);
    write_run(root / "runs" / ("oracle-" + std::to_string(seed)), "sac-oracle", seed, {10, 50, 110},
              3);
    write_run(root / "runs" / ("pearl-" + std::to_string(seed)), "pearl", seed, {10, 20, 35}, 3);
    write_run(root / "runs" / ("rl2-" + std::to_string(seed)), "rl2", seed, {10, 15, 30}, 3);
  }
  const std::vector<std::string> paths = {(root / "runs").string()};
  const std::vector<ReportRun> runs = load_runs(paths);
  ReportOptions options;
  options.resamples = 50;
  options.lines = {"rl2"};
  const std::vector<ReportGroup> groups = group_runs(runs, options);
  const ReportSummary s = summarize_report(groups, options);
  for (const auto& g : s.groups) {
    if (g.name == "pearl") {
      EXPECT_DOUBLE_EQ(g.vs_still, 25);
      EXPECT_DOUBLE_EQ(g.of_oracle, 0.25);
    }
    if (g.name == "zero-action") {
      EXPECT_DOUBLE_EQ(g.of_oracle, 0);
    }
    if (g.name == "sac-oracle") {
      EXPECT_DOUBLE_EQ(g.of_oracle, 1);
    }
  }
  const std::string md = report_markdown(s);
  EXPECT_NE(md.find("| vs still | of oracle gain |"), std::string::npos) << md;
  EXPECT_NE(md.find("| 25.00 | 0.25 |"), std::string::npos) << md;
  const nlohmann::json json = report_json(s);
  for (const auto& g : json["groups"]) {
    if (g["name"] == "pearl") {
      EXPECT_EQ(g["of_oracle"], 0.25);
    }
  }
  const std::string svg = report_svg(groups, options);
  const auto count = [](const std::string& text, const std::string& what) {
    size_t n = 0;
    for (size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
    return n;
  };
  EXPECT_EQ(count(svg, "class=\"reference\""), 3u);  // zero-action (one iteration), oracle, rl2
  EXPECT_EQ(count(svg, "class=\"mean\""), 1u);       // pearl
  // Two standing-still groups (grouped by seed here): both are lines, and so are the oracle's.
  ReportOptions by_seed = options;
  by_seed.by = {"agent", "seed"};
  by_seed.lines.clear();
  EXPECT_EQ(count(report_svg(group_runs(runs, by_seed), by_seed), "class=\"reference\""), 4u);
  // --curves draws a reference as a curve.
  ReportOptions oracle_curve = options;
  oracle_curve.curves = {"sac-oracle"};
  const std::string svg3 = report_svg(groups, oracle_curve);
  EXPECT_EQ(count(svg3, "class=\"reference\""), 2u);
  EXPECT_EQ(count(svg3, "class=\"mean\""), 2u);
  EXPECT_NE(svg.find("rl2 (2 seeds, final 30.00)"), std::string::npos) << svg;
  // Claims: a verdict each, read off P(A > B); best(...) picks the higher mean final.
  options.claims = {"pearl>rl2", "pearl=rl2", "sac-oracle>best(rl2,pearl)", "rl2>pearl"};
  const ReportSummary judged = summarize_report(groups, options);
  ASSERT_EQ(judged.claims.size(), 4u);
  EXPECT_EQ(judged.claims[0].verdict, "reproduced");
  EXPECT_EQ(judged.claims[1].verdict, "not reproduced");
  EXPECT_EQ(judged.claims[2].b, "pearl");
  EXPECT_EQ(judged.claims[2].verdict, "reproduced");
  EXPECT_EQ(judged.claims[3].verdict, "not reproduced");
  ASSERT_TRUE(judged.claims[0].paired);
  EXPECT_DOUBLE_EQ(judged.claims[0].paired->final, 5);
  EXPECT_EQ(judged.vs_still.size(), 3u);  // every group but standing still
  std::ofstream(root / "reading.md") << "What the numbers say.\n";
  const std::string page =
      report_page(judged, options, root.string(), (root / "runs").string(), "ocean report X");
  for (const char* part :
       {"Made by `ocean report X`", "## Verdicts", "| `pearl>rl2` | pearl > rl2 | 2 |",
        "**reproduced**", "did it learn anything?", "What the numbers say.", "(no sweep log)"})
    EXPECT_NE(page.find(part), std::string::npos) << part << "\n" << page;
  // A spec elsewhere than DIR/spec.json is shown and named when given.
  std::ofstream(root / "other.json") << R"({"preset": "p.json", "dir": "sweep"})"
                                     << "\n";
  const std::string elsewhere =
      report_page(judged, options, root.string(), (root / "runs").string(), "ocean report X",
                  (root / "other.json").string());
  EXPECT_NE(elsewhere.find("`ocean sweep " + (root / "other.json").string() + "`"),
            std::string::npos)
      << elsewhere;
  EXPECT_NE(elsewhere.find(R"("preset": "p.json")"), std::string::npos) << elsewhere;
  EXPECT_EQ(page.find(R"("preset": "p.json")"), std::string::npos) << page;
  options.claims = {"pearl"};
  EXPECT_THROW(summarize_report(groups, options), std::invalid_argument);
  options.claims.clear();
  // Without the references the table has no such columns.
  std::vector<ReportRun> plain;
  for (const ReportRun& r : runs)
    if (r.config["agent"] == "pearl") plain.push_back(r);
  const std::string md2 = report_markdown(group_runs(plain, options), options);
  EXPECT_EQ(md2.find("vs still"), std::string::npos) << md2;
}

// Standing still at one seed (as the claim sweeps run it) and the learners at three: every group
// is still set against it, by the difference of the means (no seed set in common to pair by),
// and the table says so; a group that ran standing still's seeds is paired.
TEST(Report, EveryGroupIsSetAgainstStandingStillWhateverItsSeeds) {
  const fs::path root = fresh_folder("ocean_report_test_still_seeds");
  write_run(root / "runs" / "still-0", "zero-action", 0, {10}, 1);
  write_run(root / "runs" / "oracle-0", "sac-oracle", 0, {10, 100}, 2);
  for (int seed = 0; seed < 3; ++seed)  // finals 20, 21, 22: 11 over standing still on average
    write_run(root / "runs" / ("pearl-" + std::to_string(seed)), "pearl", seed, {10, 20.0 + seed},
              2);
  const std::vector<ReportRun> runs = load_runs(std::vector<std::string>{(root / "runs").string()});
  ReportOptions options;
  options.resamples = 50;
  options.claims = {"pearl>sac-oracle"};  // vs_still is made with the claims
  const std::vector<ReportGroup> groups = group_runs(runs, options);
  const ReportSummary s = summarize_report(groups, options);
  ASSERT_EQ(s.vs_still.size(), 2u);
  for (const auto& v : s.vs_still) {
    if (v.a == "pearl") {
      EXPECT_FALSE(v.by_seed);
      EXPECT_EQ(v.seeds, 3u);
      EXPECT_EQ(v.seeds_b, 1u);
      EXPECT_DOUBLE_EQ(v.final, 11);
      EXPECT_GE(v.final_ci.low, 10);  // standing still's one value: only pearl's seeds vary
      EXPECT_LE(v.final_ci.high, 12);
    } else {
      EXPECT_EQ(v.a, "sac-oracle");
      EXPECT_TRUE(v.by_seed);
      EXPECT_EQ(v.seeds, 1u);
      EXPECT_DOUBLE_EQ(v.final, 90);
    }
  }
  const std::string page =
      report_page(s, options, root.string(), (root / "runs").string(), "ocean report X");
  EXPECT_NE(page.find("| pearl | 3 vs 1 | 11.00 |"), std::string::npos) << page;
  EXPECT_NE(page.find("| sac-oracle | 1 pair | 90.00 |"), std::string::npos) << page;
  EXPECT_EQ(report_json(s)["vs_still"].size(), 2u);
}

// Standing still's return depends on the task set (Multi-Vel: -|v - goal|), so the oracle at seeds
// 0-2 is set against standing still at the same seeds, not against the mean of its seeds 0-4: here
// 100 over it on every seed, where the means would say 90. One shared seed of several pairs
// nothing, except a group of one seed against standing still (ProMP's seed 0 beside standing
// still's 0-4): 7 over it on its seed, where the means would say -3.
TEST(Report, StandingStillPairsOnTheSeedsAGroupShares) {
  const fs::path root = fresh_folder("ocean_report_test_shared_seeds");
  for (int seed = 0; seed < 5; ++seed) {
    const double still = -10.0 * seed;  // the seed's task set sets standing still's return
    write_run(root / "runs" / ("still-" + std::to_string(seed)), "zero-action", seed, {still}, 1);
    write_run(root / "runs" / ("pearl-" + std::to_string(seed)), "pearl", seed, {still, still + 20},
              2);
    if (seed < 3)
      write_run(root / "runs" / ("oracle-" + std::to_string(seed)), "sac-oracle", seed,
                {still, still + 100}, 2);
    if (seed == 4 || seed == 2)  // shares seed 2 only with the oracle, seeds 2 and 4 with still
      write_run(root / "runs" / ("sac-" + std::to_string(seed)), "sac", seed, {still, still + 5},
                2);
    if (seed == 3) write_run(root / "runs" / "promp-3", "promp", seed, {still, still + 7}, 2);
  }
  const std::vector<ReportRun> runs = load_runs(std::vector<std::string>{(root / "runs").string()});
  ReportOptions options;
  options.resamples = 50;
  options.claims = {"pearl>sac-oracle"};
  const std::vector<ReportGroup> groups = group_runs(runs, options);
  const ReportGroup* oracle = group_of_agent(groups, "sac-oracle");
  const ReportGroup* still = group_of_agent(groups, "zero-action");
  const ReportGroup* sac = group_of_agent(groups, "sac");
  const ReportGroup* promp = group_of_agent(groups, "promp");
  ASSERT_TRUE(oracle && still && sac && promp);
  EXPECT_EQ(paired_by_seed(*oracle, *still)[0], (std::vector<double>{100, 100, 100}));
  EXPECT_TRUE(paired_by_seed(*sac, *oracle)[0].empty());        // seed 2 alone
  EXPECT_TRUE(paired_by_seed(*sac, *oracle, true)[0].empty());  // seed 4 is not the oracle's
  EXPECT_EQ(paired_by_seed(*sac, *still)[0], (std::vector<double>{5, 5}));
  EXPECT_TRUE(paired_by_seed(*promp, *still)[0].empty());  // one shared seed of five
  EXPECT_EQ(paired_by_seed(*promp, *still, true)[0], (std::vector<double>{7}));
  EXPECT_TRUE(paired_by_seed(*still, *promp, true)[0].empty());  // still's seeds are not promp's
  const ReportSummary s = summarize_report(groups, options);
  for (const auto& g : s.groups) {
    if (g.name == "sac-oracle") {
      EXPECT_DOUBLE_EQ(g.vs_still, 100) << "the means say 90";
    } else if (g.name == "pearl") {
      EXPECT_DOUBLE_EQ(g.of_oracle, 0.2);
    } else if (g.name == "sac") {
      EXPECT_DOUBLE_EQ(g.vs_still, 5) << "the means say -5";
    } else if (g.name == "promp") {
      EXPECT_DOUBLE_EQ(g.vs_still, 7) << "the means say -3";
    }
  }
  for (const auto& v : s.vs_still) {
    EXPECT_TRUE(v.by_seed) << v.a;
    if (v.a == "sac-oracle") {
      EXPECT_EQ(v.seeds, 3u);
      EXPECT_DOUBLE_EQ(v.final, 100);
    } else if (v.a == "promp") {
      EXPECT_EQ(v.seeds, 1u);
      EXPECT_DOUBLE_EQ(v.final, 7);
    }
  }
  // The claim pearl (0-4) > the oracle (0-2) is paired on seeds 0-2: -80 each.
  const ReportSummary one = [&] {
    ReportOptions o = options;
    o.claims.clear();
    o.diff = {"pearl", "sac-oracle"};
    return summarize_report(groups, o);
  }();
  ASSERT_TRUE(one.paired.has_value());
  EXPECT_EQ(one.paired->seeds, 3u);
  EXPECT_DOUBLE_EQ(one.paired->final, -80);
}

// The page's "Made by" line is a command a reader can paste: each word quoted as the shell needs.
TEST(Report, ShellWordsQuoteWhatTheShellReads) {
  EXPECT_EQ(shell_word("--page"), "--page");
  EXPECT_EQ(shell_word("results/x/sweep"), "results/x/sweep");
  EXPECT_EQ(shell_word("ocean>best(pearl,rl2)"), "'ocean>best(pearl,rl2)'");
  EXPECT_EQ(shell_word("the paper's protocol"), "\"the paper's protocol\"");
  EXPECT_EQ(shell_word("a \"b\" $c `d` \\e'"), "\"a \\\"b\\\" \\$c \\`d\\` \\\\e'\"");
  EXPECT_EQ(shell_word(""), "''");
}

TEST(Report, RunsUnderWayWithoutAnEvaluationAreLeftOutUnlessNoRunHasOne) {
  const fs::path root = runs_folder();
  // One run started but not yet evaluated (rows without test_return), one not started at all.
  fs::create_directories(root / "runs" / "pearl-s7");
  std::ofstream(root / "runs" / "pearl-s7" / "config.json")
      << R"({"agent": "pearl", "seed": 7, "num_iterations": 12, "task": "t"})";
  std::ofstream(root / "runs" / "pearl-s7" / "metrics.csv") << "env_steps,iteration\n100,1\n";
  write_run(root / "runs" / "pearl-s8", "pearl", 8, {}, 12);
  const std::vector<std::string> paths = {(root / "runs").string()};
  std::vector<ReportRun> runs = load_runs(paths);
  ASSERT_EQ(runs.size(), 8u);
  std::vector<ReportRun> copy = runs;
  EXPECT_EQ(drop_runs_under_way(copy, "test_return"), (std::array<size_t, 2>{1, 1}));
  ASSERT_EQ(copy.size(), 6u);
  for (const ReportRun& r : copy) EXPECT_EQ(r.dir.find("pearl-s7"), std::string::npos) << r.dir;
  // A metric no run has (a typo): only the empty run goes, so grouping names the column.
  EXPECT_EQ(drop_runs_under_way(runs, "test_retrun"), (std::array<size_t, 2>{1, 0}));
  EXPECT_EQ(runs.size(), 7u);
}

TEST(Report, AMissingMetricOrPathIsAnErrorNamingIt) {
  const fs::path root = runs_folder();
  const std::vector<std::string> paths = {(root / "runs").string()};
  const std::vector<ReportRun> runs = load_runs(paths);
  ReportOptions options;
  options.metric = "test_retrun";
  try {
    group_runs(runs, options);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("metrics.csv: no column 'test_retrun'"), std::string::npos)
        << e.what();
  }
  options.metric = "test_return";
  options.by = {"colour"};
  EXPECT_THROW(group_runs(runs, options), std::invalid_argument);
  const std::vector<std::string> nothing = {(root / "nothing").string()};
  EXPECT_THROW(load_runs(nothing), std::invalid_argument);
}

// Across tasks: each task's finals normalised between its standing still (0) and its oracle
// (1), the IQM pooled over tasks, P(A > B) averaged over them; known answers on made-up runs.
TEST(Report, AcrossTasksNormalisesByStillAndOracleAndPoolsTheIqm) {
  const fs::path root = fresh_folder("ocean_report_test_across");
  // Task a: still 0, oracle 100; task b: still -10, oracle 10. OCEAN's normalised scores are
  // 0.5, 0.6, 0.7 on both, PEARL's 0.1, 0.2, 0.3 on a and 0, 0.1, 0.2 on b.
  for (const auto& [task, still, oracle] : {std::tuple{"a", 0.0, 100.0}, {"b", -10.0, 10.0}}) {
    const fs::path runs = root / task;
    const double scale = oracle - still;
    write_run(runs / "still", "zero-action", 0, {still}, 1, task);
    write_run(runs / "oracle", "sac-oracle", 0, {oracle}, 1, task);
    for (int seed = 0; seed < 3; ++seed) {
      const double pearl = std::string(task) == "a" ? 0.1 + 0.1 * seed : 0.1 * seed;
      write_run(runs / ("ocean-" + std::to_string(seed)), "ocean", seed,
                {still + (0.5 + 0.1 * seed) * scale}, 1, task);
      write_run(runs / ("pearl-" + std::to_string(seed)), "pearl", seed, {still + pearl * scale}, 1,
                task);
    }
  }
  write_run(root / "a" / "rl2", "rl2", 0, {40}, 1, "a");  // on one task only: left out
  const std::vector<std::string> paths = {(root / "a").string(), (root / "b").string()};
  const std::vector<ReportRun> runs = load_runs(paths);
  ReportOptions options;
  options.by = {"agent"};
  options.resamples = 2000;
  options.claims = {"ocean>pearl", "pearl>ocean", "ocean=pearl"};
  const AcrossSummary s = summarize_across(runs, options, "task");
  ASSERT_EQ(s.strata.size(), 2u);
  EXPECT_EQ(s.strata[1].name, "b");
  EXPECT_DOUBLE_EQ(s.strata[1].still, -10);
  EXPECT_DOUBLE_EQ(s.strata[1].oracle, 10);
  std::map<std::string, AcrossSummary::Group> by_name;
  for (const AcrossSummary::Group& g : s.groups) by_name[g.name] = g;
  ASSERT_EQ(by_name.size(), 4u);
  EXPECT_NEAR(by_name["zero-action"].iqm, 0, 1e-12);
  EXPECT_NEAR(by_name["sac-oracle"].iqm, 1, 1e-12);
  // OCEAN pooled: 0.5 0.5 0.6 0.6 0.7 0.7, the middle half 0.5 0.6 0.6 0.7.
  EXPECT_NEAR(by_name["ocean"].iqm, 0.6, 1e-12);
  EXPECT_NEAR(by_name["ocean"].mean, 0.6, 1e-12);
  EXPECT_EQ(by_name["ocean"].runs, (std::vector<size_t>{3, 3}));
  EXPECT_LE(by_name["ocean"].iqm_ci.low, 0.6);
  EXPECT_GE(by_name["ocean"].iqm_ci.low, 0.5);
  EXPECT_GE(by_name["ocean"].iqm_ci.high, 0.6);
  EXPECT_LE(by_name["ocean"].iqm_ci.high, 0.7);
  // PEARL pooled: 0 0.1 0.1 0.2 0.2 0.3, the middle half 0.1 0.1 0.2 0.2.
  EXPECT_NEAR(by_name["pearl"].iqm, 0.15, 1e-12);
  ASSERT_EQ(s.left_out, (std::vector<std::string>{"rl2 (only a)"}));
  ASSERT_EQ(s.claims.size(), 3u);
  EXPECT_DOUBLE_EQ(s.claims[0].probability, 1);
  EXPECT_EQ(s.claims[0].verdict, "reproduced");
  EXPECT_DOUBLE_EQ(s.claims[1].probability, 0);
  EXPECT_EQ(s.claims[1].verdict, "not reproduced");
  EXPECT_EQ(s.claims[2].verdict, "not reproduced");
  const std::string md = across_markdown(s);
  EXPECT_NE(md.find("| ocean | 3, 3 | 0.60 | ["), std::string::npos) << md;
  EXPECT_NE(md.find("| ocean>pearl | 1.00 | [1.00, 1.00] | reproduced |"), std::string::npos) << md;
  EXPECT_EQ(across_json(s)["groups"].size(), 4u);

  // A task without its oracle, and best(...) (per task), are errors naming the problem; an
  // unfinished run makes the claims on its group pending.
  const auto error_of = [&](const std::vector<ReportRun>& r, const ReportOptions& o) {
    try {
      summarize_across(r, o, "task");
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  ReportOptions best = options;
  best.claims = {"ocean>best(pearl,rl2)"};
  EXPECT_NE(error_of(runs, best).find("best(...) is per task"), std::string::npos);
  fs::remove_all(root / "b" / "oracle");
  EXPECT_EQ(error_of(load_runs(paths), options),
            "task b: no sac-oracle run to normalise its scores by (--across needs standing still "
            "and the oracle for every task)");
  write_run(root / "b" / "oracle", "sac-oracle", 0, {10}, 1, "b");
  write_run(root / "b" / "ocean-0", "ocean", 0, {0}, 2, "b");
  const AcrossSummary pending = summarize_across(load_runs(paths), options, "task");
  EXPECT_EQ(pending.claims[0].verdict, "pending (1 run unfinished)");
}

// A run whose last test_return is nan or inf diverged: it is reported with that value and
// flagged, never with an earlier finite row (which `ocean report` used to take).
TEST(Report, ADivergedRunIsReportedAsDivergedWithItsLastValue) {
  const fs::path root = fresh_folder("ocean_report_test_diverged");
  write_run(root / "runs" / "a-s0", "pearl", 0, {1, 2, 3}, 3);
  write_run(root / "runs" / "a-s1", "pearl", 1, {1, 2, std::nan("")}, 3);
  write_run(root / "runs" / "b-s0", "ocean", 0, {1, 5, 6}, 3);
  write_run(root / "runs" / "b-s1", "ocean", 1, {1, 5, INFINITY}, 3);
  const std::vector<std::string> paths = {(root / "runs").string()};
  const std::vector<ReportRun> runs = load_runs(paths);
  ReportOptions options;
  options.by = {"agent"};
  options.resamples = 200;
  const std::vector<ReportGroup> groups = group_runs(runs, options);
  ASSERT_EQ(groups.size(), 2u);
  EXPECT_EQ(groups[0].final_values[0], 3);
  EXPECT_TRUE(std::isnan(groups[0].final_values[1]));  // not 2, the row before
  EXPECT_TRUE(std::isinf(groups[1].final_values[1]));
  const ReportSummary s = summarize_report(groups, options);
  ASSERT_EQ(s.diverged.size(), 2u);
  EXPECT_EQ(s.diverged[0], (root / "runs" / "a-s1").string() + ": test_return nan at iteration 3");
  EXPECT_EQ(s.diverged[1], (root / "runs" / "b-s1").string() + ": test_return inf at iteration 3");
  const std::string md = report_markdown(s);
  EXPECT_NE(md.find("- DIVERGED " + s.diverged[0]), std::string::npos) << md;
  EXPECT_NE(md.find("| pearl | 2 | nan |"), std::string::npos) << md;
  EXPECT_NE(md.find("3.00 (0), nan (1)"), std::string::npos) << md;
  const nlohmann::json j = report_json(s);
  EXPECT_EQ(j["diverged"].size(), 2u);
  EXPECT_EQ(j["groups"][0]["per_seed"][1],
            (nlohmann::json{{"seed", 1}, {"final", "nan"}, {"diverged", true}}));
  EXPECT_FALSE(report_svg(groups, options).empty());
}

// The legend is drawn last, on a white box, in a corner that no curve runs through: a curve
// falling from the top left to the bottom right leaves the top right free.
TEST(Report, TheLegendSitsInACornerTheCurvesLeaveFree) {
  const fs::path root = fresh_folder("ocean_report_test_legend");
  for (int seed = 0; seed < 2; ++seed) {
    std::vector<double> falling;
    for (int i = 0; i < 40; ++i) falling.push_back(100.0 - 2.5 * i + seed);
    write_run(root / "runs" / ("pearl-" + std::to_string(seed)), "pearl", seed, falling, 40);
  }
  const std::vector<ReportRun> runs = load_runs(std::vector<std::string>{(root / "runs").string()});
  ReportOptions options;
  options.resamples = 50;
  const std::string svg = report_svg(group_runs(runs, options), options);
  const size_t at = svg.find("<rect class=\"legend\" x=\"");
  ASSERT_NE(at, std::string::npos) << svg;
  EXPECT_GT(at, svg.rfind("class=\"mean\""));  // over the curves, not under them
  const double x = std::stod(svg.substr(at + std::string("<rect class=\"legend\" x=\"").size()));
  const double y = std::stod(svg.substr(svg.find("y=\"", at) + 3));
  EXPECT_GT(x, 380) << svg;  // the right half of a 760-wide figure
  EXPECT_LT(y, 230) << svg;  // the top half of a 460-high one
  EXPECT_NE(svg.find(">pearl (2 seeds)</text>"), std::string::npos) << svg;
  // Flat curves at the bottom and the oracle's line at the top: the legend goes between them.
  const fs::path low = fresh_folder("ocean_report_test_legend_low");
  for (int seed = 0; seed < 2; ++seed)
    write_run(low / "runs" / ("pearl-" + std::to_string(seed)), "pearl", seed,
              std::vector<double>(40, 0.0 + seed), 40);
  write_run(low / "runs" / "oracle-0", "sac-oracle", 0, {100}, 1);
  const std::string svg2 = report_svg(
      group_runs(load_runs(std::vector<std::string>{(low / "runs").string()}), options), options);
  const size_t at2 = svg2.find("<rect class=\"legend\" x=\"");
  ASSERT_NE(at2, std::string::npos) << svg2;
  const double y2 = std::stod(svg2.substr(svg2.find("y=\"", at2) + 3));
  const double h2 = std::stod(svg2.substr(svg2.find("height=\"", at2) + 8));
  const size_t line = svg2.find("class=\"reference\"");
  ASSERT_NE(line, std::string::npos) << svg2;
  const double oracle_y = std::stod(svg2.substr(svg2.find("y1=\"", line) + 4));
  EXPECT_GT(y2, oracle_y) << svg2;  // below the oracle's line (near the top, 40)
  EXPECT_LT(y2 + h2, 380) << svg2;  // above the curves (near the bottom, 410)
  EXPECT_NE(svg2.find("sac-oracle (1 seed, final 100.00)"), std::string::npos) << svg2;
}

}  // namespace
}  // namespace ocean::bench
