// The learning test of the OCEAN issue: on a tiny two-stage point-robot task (the goal is
// (1, 0) or (-1, 0) and may jump to the other side at step 20 of 40), OCEAN's local latent
// follows the goal within an episode, which PEARL's per-trajectory z cannot. Evaluation: one
// episode per test task from the prior belief (online adaptation only). Seed 1; margin 5 (the
// same setting measured -20.9 for OCEAN w/o Global and -36.0 for PEARL, about 40 s and 12 s).
#include <gtest/gtest.h>

#include <filesystem>
#include <sstream>

#include "bench/trainer.h"

namespace ocean::bench {
namespace {

Config two_stage(const std::string& agent) {
  Config c;
  c.agent = agent;
  c.task = "point-robot-multi-goal";
  c.task_params = {{"train_tasks", 16}, {"test_tasks", 8}, {"left_right", true}, {"stages", 2}};
  c.seed = 1;
  c.product = "weighted";
  c.net_size = c.encoder_size = c.local_hidden = 32;
  c.net_depth = c.encoder_depth = 2;
  c.temporal_resolution = 1;
  c.lr = 1e-3;
  c.gamma = 0.9;
  c.reward_scale = 100;
  c.num_iterations = 40;
  c.num_initial_steps = 200;
  c.num_tasks_sample = 5;
  c.num_steps_prior = 80;
  c.num_extra_rl_steps_posterior = 80;
  c.num_train_steps_per_itr = 200;
  c.meta_batch = 8;
  c.batch_size = 160;
  c.embedding_batch_size = 32;
  c.num_steps_per_eval = 40;  // one episode: the belief never leaves the prior for PEARL
  c.num_eval_train_tasks = 0;
  c.eval_every = 40;
  c.checkpoint_every = 0;
  c.run_dir = (std::filesystem::temp_directory_path() / ("ocean_vs_pearl_" + agent)).string();
  std::filesystem::remove_all(c.run_dir);
  return c;
}

double final_return(const std::string& agent) {
  Trainer t(two_stage(agent));
  std::ostringstream log;
  t.run(log);
  return t.metrics().metrics().back().at("test_return");
}

TEST(OceanVsPearl, LocalLatentFollowsTheMovingGoal) {
  const double ocean = final_return("ocean-no-global");
  const double pearl = final_return("pearl");
  std::printf("two-stage point robot, seed 1: OCEAN w/o Global %.3f, PEARL %.3f\n", ocean, pearl);
  EXPECT_GT(ocean, pearl + 5.0);
}

}  // namespace
}  // namespace ocean::bench
