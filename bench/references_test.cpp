// The references of issue 14 under the harness, on the two-stage point robot of
// results/presets/two-stage-point-robot.json (the goal is (1, 0) or (-1, 0) and may jump to the
// other side at step 20 of 40):
//  - the oracle's extra observation is, at every step of every evaluation trajectory, the goal
//    of the stage that step is rewarded for, across the switches;
//  - standing still (zero-action) scores exactly -40: distance 1 to the active goal at each step;
//  - learning: SAC that observes the goal (sac-oracle) beats SAC that does not (sac), which can do
//    no better than wait near the origin (standing still scores -40, straight to each active goal
//    about -14).
#include <gtest/gtest.h>

#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "bench/trainer.h"

namespace ocean::bench {
namespace {

Config preset(const std::vector<std::string>& overrides) {
  Config c = load_config(OCEAN_PRESETS_DIR "/two-stage-point-robot.json");
  for (const std::string& o : overrides) apply_override(c, o);
  c.run_dir = (std::filesystem::temp_directory_path() / ("references_" + c.agent)).string();
  std::filesystem::remove_all(c.run_dir);
  validate(c);
  return c;
}

std::vector<double> split_csv(const std::string& line) {
  std::vector<double> v;
  std::stringstream in(line);
  for (std::string cell; std::getline(in, cell, ',');) v.push_back(std::stod(cell));
  return v;
}

TEST(References, OracleObservesTheActiveGoalAtEveryStep) {
  Trainer t(preset({"agent=sac-oracle"}));
  std::stringstream csv;
  t.evaluate(t.task_set().test, 1, &csv);
  std::string line;
  std::getline(csv, line);  // task,run,trajectory,step,stage,obs_0..obs_3,action_0,action_1,reward
  ASSERT_NE(line.find("obs_3,action_0"), std::string::npos) << line;
  int rows = 0, switches = 0;
  while (std::getline(csv, line)) {
    const std::vector<double> r = split_csv(line);
    const tasks::Task& task = t.task_set().test[size_t(r[0])];
    const std::vector<double>& goal = task.goals[size_t(r[4])];  // the goal this step is paid for
    ASSERT_FLOAT_EQ(r[7], float(goal[0])) << line;
    ASSERT_FLOAT_EQ(r[8], float(goal[1])) << line;
    switches += r[4] > 0 && r[3] == task.switch_steps[0];
    ++rows;
  }
  EXPECT_EQ(rows, int(t.task_set().test.size()) * t.config().num_steps_per_eval);
  EXPECT_GT(switches, 0) << "some test trajectory switches goal";
}

TEST(References, StandingStillScoresTheDistanceToEachGoal) {
  Trainer t(preset({"agent=zero-action", "num_iterations=1", "num_train_steps_per_itr=0"}));
  std::ostringstream log;
  t.run(log);
  EXPECT_DOUBLE_EQ(t.metrics().metrics().back().at("test_return"), -40.0);
}

// Seed 1; margin 5. Measured (this machine): sac-oracle -16.9, sac -31.4, with 8,000 updates.
TEST(References, OracleBeatsPlainSac) {
  auto final_return = [](const std::string& agent) {
    Trainer t(preset({"agent=" + agent}));
    std::ostringstream log;
    t.run(log);
    return t.metrics().metrics().back().at("test_return");
  };
  const double oracle = final_return("sac-oracle");
  const double sac = final_return("sac");
  std::printf("two-stage point robot, seed 1: sac-oracle %.3f, sac %.3f\n", oracle, sac);
  EXPECT_GT(oracle, sac + 5.0);
}

}  // namespace
}  // namespace ocean::bench
