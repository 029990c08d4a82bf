// The trainer's on-policy branch with RL2: reproducible metrics and a resume equal to an
// uninterrupted run, episodes that end early (the humanoid falls) kept out of the loss, and the
// learning test. (A non-finite loss: baselines/rl2_agent_test.cpp.) The same for ProMP and
// E-MAML: their phases (pre- and post-update episodes on the same tasks), reproducible and
// resumable, and ProMP's learning test on the point robot.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "bench/trainer.h"

namespace ocean::bench {
namespace {

namespace fs = std::filesystem;

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

Config tiny(const std::string& name) {
  Config c;
  c.agent = "rl2";
  c.task = "point-robot";
  c.task_params = {{"train_tasks", 4}, {"test_tasks", 2}};
  c.rl2_hidden = 8;
  c.rl2_trials = 4;
  c.rl2_epochs = 2;
  c.rl2_minibatch = 2;
  c.episodes_per_trial = 2;
  c.num_iterations = 3;
  c.num_steps_per_eval = 40;
  c.checkpoint_every = 1;
  c.run_dir = (fs::temp_directory_path() / ("ocean_on_policy_test_" + name)).string();
  fs::remove_all(c.run_dir);
  return c;
}

TEST(OnPolicy, SameSeedSameMetricsAndResumeEqualsAnUninterruptedRun) {
  Config whole = tiny("whole"), again = tiny("again"), split = tiny("split");
  split.rl2_baseline = again.rl2_baseline = whole.rl2_baseline = "recurrent";
  std::ostringstream log;
  Trainer(whole).run(log);
  Trainer(again).run(log);
  Trainer(split).run(log, /*stop_after=*/2);
  std::unique_ptr<Trainer> resumed = Trainer::resume(split.run_dir);
  EXPECT_EQ(resumed->iteration(), 2);
  resumed->run(log);
  const std::string m = slurp(fs::path(whole.run_dir) / "metrics.csv");
  EXPECT_EQ(m, slurp(fs::path(again.run_dir) / "metrics.csv"));
  EXPECT_EQ(m, slurp(fs::path(split.run_dir) / "metrics.csv"));
  const auto& last = resumed->metrics().metrics().back();
  // Two 20-step episodes per trial, four trials per iteration; the shared columns and RL2's.
  EXPECT_EQ(last.at("env_steps"), 3 * 4 * 2 * 20);
  EXPECT_EQ(last.at("train_steps"), 3 * 2 * 2);
  for (const char* k : {"test_return", "test_return_traj0", "test_return_traj1",
                        "test_return_mean_action", "test_return_mean_action_traj1",
                        "train_trial_return", "policy_loss", "value_loss", "entropy"})
    EXPECT_TRUE(last.count(k) && std::isfinite(last.at(k))) << k;
  EXPECT_FALSE(last.count("test_return_traj2"));  // evaluation: the 2-episode trial it trains on
  EXPECT_NE(log.str().find("iter 3/3"), std::string::npos);
}

// The humanoid falls well within 60 steps: its trials are shorter than their row slots, the
// env steps count only real steps, and the update on the masked trials is finite.
TEST(OnPolicy, EpisodesThatEndEarlyAreMasked) {
  Config c = tiny("humanoid");
  c.task = "humanoid-multi-direc";
  c.task_params = {{"train_tasks", 2}, {"test_tasks", 1}, {"max_steps", 60}, {"jitter", 5}};
  c.max_path_length = 60;
  c.rl2_trials = 2;
  c.num_iterations = 1;
  c.num_steps_per_eval = 120;
  Trainer t(c);
  std::ostringstream log;
  t.run(log);
  const auto& m = t.metrics().metrics().back();
  EXPECT_LT(m.at("env_steps"), 2 * 2 * 60);
  EXPECT_GT(m.at("env_steps"), 2 * 2);
  EXPECT_TRUE(std::isfinite(m.at("policy_loss")));
  EXPECT_TRUE(std::isfinite(m.at("approx_kl")));
  // Evaluated on the trial it trains on: 2 episodes, however early they fall (120 evaluation
  // steps would hold several fallen episodes).
  EXPECT_TRUE(m.count("test_return_traj1"));
  EXPECT_FALSE(m.count("test_return_traj2"));
}

// The learning test of the RL2 issue, on the two-stage point robot of
// results/presets/two-stage-point-robot.json (seed 1; goal (1, 0) or (-1, 0), possibly jumping
// to the other side at step 20 of 40; standing still scores -40, straight to each active goal
// -14.0) with the RL2 settings of results/studies/two_stage_point_robot/rl2/spec.json (the preset's
// shared lr 1e-3 and gamma 0.9; 32 two-episode trials per iteration, 5 epochs of minibatches of 8
// trials), 60 iterations (153,600 env steps). RL2 must end above -24 and 6 above the same RL2
// with its reward input zeroed, which cannot tell the tasks apart. Measured with the trial
// scored as RL2 trains (sampled actions, the trial's last episode): -21.67 against -33.56 (the
// mean action over 600 steps' episodes gave -17.89 against -38.73).
double final_return(bool reward_input) {
  Config c = load_config(OCEAN_PRESETS_DIR "/two-stage-point-robot.json");
  for (const char* o : {"agent=rl2", "episodes_per_trial=2", "rl2_trials=32", "rl2_epochs=5",
                        "rl2_minibatch=8", "num_iterations=60"})
    apply_override(c, o);
  c.rl2_reward_input = reward_input;
  c.run_dir =
      (fs::temp_directory_path() / ("ocean_rl2_learning_" + std::to_string(int(reward_input))))
          .string();
  fs::remove_all(c.run_dir);
  validate(c);
  Trainer t(c);
  std::ostringstream log;
  t.run(log);
  return t.metrics().metrics().back().at("test_return");
}

TEST(OnPolicy, Rl2LearnsTheTwoStagePointRobotFromItsRewardInput) {
  const double with = final_return(true), without = final_return(false);
  std::printf("two-stage point robot, seed 1: RL2 %.3f, RL2 with the reward input zeroed %.3f\n",
              with, without);
  EXPECT_GT(with, -24.0);
  EXPECT_GT(with, without + 6.0);
}

// ---- ProMP and E-MAML ----

Config tiny_maml(const std::string& agent, const std::string& name) {
  Config c;
  c.agent = agent;
  c.task = "point-robot";
  c.task_params = {{"train_tasks", 4}, {"test_tasks", 2}};
  c.meta_batch = 2;
  c.maml_rollouts = 3;
  c.maml_hidden = 8;
  c.num_iterations = 3;
  c.checkpoint_every = 1;
  c.run_dir = (fs::temp_directory_path() / ("ocean_on_policy_test_" + agent + name)).string();
  fs::remove_all(c.run_dir);
  return c;
}

TEST(OnPolicy, MamlAgentsRunTheirPhasesReproduciblyAndResumeEqualsAnUninterruptedRun) {
  for (const char* agent : {"promp", "emaml"}) {
    SCOPED_TRACE(agent);
    Config whole = tiny_maml(agent, "whole"), again = tiny_maml(agent, "again"),
           split = tiny_maml(agent, "split");
    std::ostringstream log;
    Trainer(whole).run(log);
    Trainer(again).run(log);
    Trainer(split).run(log, /*stop_after=*/2);
    std::unique_ptr<Trainer> resumed = Trainer::resume(split.run_dir);
    resumed->run(log);
    const std::string m = slurp(fs::path(whole.run_dir) / "metrics.csv");
    EXPECT_EQ(m, slurp(fs::path(again.run_dir) / "metrics.csv"));
    EXPECT_EQ(m, slurp(fs::path(split.run_dir) / "metrics.csv"));
    const auto& last = resumed->metrics().metrics().back();
    // Per iteration: 2 tasks x 3 one-episode trials of 20 steps, before and after adapting.
    EXPECT_EQ(last.at("env_steps"), 3 * 2 * 2 * 3 * 20);
    EXPECT_EQ(last.at("train_steps"), 3 * (std::string(agent) == "promp" ? 5 : 1));
    for (const char* k :
         {"test_return", "test_return_step0", "test_return_step1", "train_return_step0",
          "train_return_step1", "train_trial_return", "loss_before", "loss_after", "action_std"})
      EXPECT_TRUE(last.count(k) && std::isfinite(last.at(k))) << k;
    // Evaluation: 3 episodes with theta, the inner step, 3 with theta'; scored on the last 3.
    EXPECT_TRUE(last.count("test_return_traj5"));
    EXPECT_FALSE(last.count("test_return_traj6"));
    EXPECT_NEAR(last.at("test_return"), last.at("test_return_step1"), 1e-9);
    EXPECT_EQ(last.at("train_trial_return"), last.at("train_return_step1"));
    EXPECT_FALSE(last.count("test_return_mean_action"));
  }
}

// ProMP's learning test on the point robot with a goal per task (results/presets/
// maml-point-robot.json, seed 1: goals on the half circle, -distance per step, 20-step episodes;
// standing still scores -20): 20 tasks x 10 rollouts per iteration, 150 iterations (1.2M env
// steps, about 8 s of one core per run). On the test tasks after training, ProMP's post-update
// return (10 episodes after its inner step) must beat its pre-update return by 2, and the
// post-update return of the same ProMP trained with no inner step (maml_inner_lr 0: one
// multi-task policy, unadapted) by 2. Measured: pre-update -15.735, post-update -7.618, without
// the inner step -12.646. The first-order variant is printed, not tested: on this task it adapts
// as well (pre -13.010, post -7.199), as first-order MAML does on 2-D navigation.
struct MamlScores {
  double pre, post;
};

MamlScores maml_scores(const std::vector<std::string>& overrides, const std::string& name) {
  Config c = load_config(OCEAN_PRESETS_DIR "/maml-point-robot.json");
  for (const std::string& o : overrides) apply_override(c, o);
  c.run_dir = (fs::temp_directory_path() / ("ocean_maml_learning_" + name)).string();
  fs::remove_all(c.run_dir);
  validate(c);
  Trainer t(c);
  std::ostringstream log;
  t.run(log);
  const auto& m = t.metrics().metrics().back();
  return {m.at("test_return_step0"), m.at("test_return_step1")};
}

TEST(OnPolicy, PrompLearnsToAdaptOnThePointRobot) {
  const MamlScores promp = maml_scores({}, "promp");
  const MamlScores unadapted = maml_scores({"maml_inner_lr=0"}, "unadapted");
  const MamlScores first_order = maml_scores({"maml_first_order=true"}, "first_order");
  std::printf(
      "point robot, seed 1, test tasks: ProMP pre-update %.3f, post-update %.3f; trained "
      "without the inner step %.3f; first-order ProMP pre-update %.3f, post-update %.3f\n",
      promp.pre, promp.post, unadapted.post, first_order.pre, first_order.post);
  EXPECT_GT(promp.post, promp.pre + 2.0);
  EXPECT_GT(promp.post, unadapted.post + 2.0);
}

}  // namespace
}  // namespace ocean::bench
