#include "tasks/batch_env.h"

#include <gtest/gtest.h>

#include <cstring>
#include <limits>
#include <vector>

#include "agents/nn/rng.h"
#include "tasks/registry.h"

namespace ocean::tasks {
namespace {

std::vector<std::unique_ptr<Env>> make_envs(const Family& family, int n) {
  const TaskSet set = family.sample_tasks(0);
  std::vector<std::unique_ptr<Env>> envs;
  for (int i = 0; i < n; ++i) envs.push_back(family.make_env(set.train[i % set.train.size()]));
  return envs;
}

// Steps a batch on 2 threads and the same envs one by one, for `steps` steps with the same
// actions; every observation, reward and flag must be the same bytes.
void expect_batch_equals_sequential(const std::string& name, const nlohmann::json& params, int n,
                                    int steps) {
  const auto family = make_family(name, params);
  BatchEnv batch(make_envs(*family, n), 2);
  std::vector<std::unique_ptr<Env>> sequential = make_envs(*family, n);
  const int obs_dim = batch.obs_dim(), act_dim = batch.act_dim();
  std::vector<float> obs(static_cast<size_t>(n) * obs_dim), actions(n * act_dim);
  const uint64_t seed = 100;
  batch.reset(seed);
  for (int i = 0; i < n; ++i) sequential[i]->reset(seed + i, obs.data() + i * obs_dim);
  ASSERT_EQ(std::memcmp(obs.data(), batch.obs(), obs.size() * sizeof(float)), 0);
  Rng rng(1);
  for (int t = 0; t < steps; ++t) {
    for (float& a : actions) a = static_cast<float>(rng.uniform(-1, 1));
    for (int i = 0; i < n; ++i) {
      if (batch.terminated()[i] || batch.truncated()[i]) {
        batch.reset_env(i, seed + 1000 + i);
        sequential[i]->reset(seed + 1000 + i, obs.data() + i * obs_dim);
      }
    }
    batch.step(actions.data());
    for (int i = 0; i < n; ++i) {
      const StepResult r =
          sequential[i]->step(actions.data() + i * act_dim, obs.data() + i * obs_dim);
      ASSERT_EQ(std::memcmp(&r.reward, batch.rewards() + i, sizeof(float)), 0) << name << t;
      ASSERT_EQ(r.terminated, batch.terminated()[i] != 0);
      ASSERT_EQ(r.truncated, batch.truncated()[i] != 0);
    }
    ASSERT_EQ(std::memcmp(obs.data(), batch.obs(), obs.size() * sizeof(float)), 0) << name << t;
  }
}

TEST(BatchEnv, EqualsSequentialBitForBit) {
  expect_batch_equals_sequential("point-robot", {}, 5, 45);
  expect_batch_equals_sequential("cheetah-multi-vel", {}, 4, 60);
#ifdef OCEAN_TASKS_WITH_HUMANOID
  expect_batch_equals_sequential("humanoid-multi-direc", {}, 2, 15);
#endif
}

TEST(BatchEnv, ReportsANonFiniteActionAfterSteppingTheOthers) {
  const auto family = make_family("point-robot");
  BatchEnv batch(make_envs(*family, 3), 2);
  batch.reset(0);
  std::vector<float> actions(6, 0.5f);
  actions[3] = std::numeric_limits<float>::quiet_NaN();  // env 1
  EXPECT_THROW(batch.step(actions.data()), std::invalid_argument);
  EXPECT_EQ(batch.env(0).info().episode_step, 1);
  EXPECT_EQ(batch.env(1).info().episode_step, 0);
  EXPECT_EQ(batch.env(2).info().episode_step, 1);
}

TEST(BatchEnv, RejectsMixedShapes) {
  std::vector<std::unique_ptr<Env>> envs = make_envs(*make_family("point-robot"), 1);
  envs.push_back(std::move(make_envs(*make_family("cheetah-vel"), 1).front()));
  EXPECT_THROW(BatchEnv(std::move(envs), 2), std::invalid_argument);
}

}  // namespace
}  // namespace ocean::tasks
