#include "tasks/env.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

namespace ocean::tasks {
namespace {

// A 1-D integrator: obs = (position, noise drawn at reset), reward = the active goal minus the
// clipped action, so a test can read back what the base class passed to advance().
class LineEnv final : public Env {
 public:
  LineEnv(Task task, bool restarts) : Env({2, 1, 6}, 1, std::move(task), restarts) {}

 private:
  void reset_physics(Rng& rng, float* obs) override {
    x_ = 0;
    obs[0] = 0;
    obs[1] = static_cast<float>(rng.uniform());
  }
  Transition advance(const double* action, std::span<const double> goal, float* obs) override {
    x_ += action[0];
    obs[0] = static_cast<float>(x_);
    return {goal[0] * 100 + action[0], x_ > 10};
  }
  double x_ = 0;
};

Task task() {
  return {"line", {}, {{1}, {2}, {3}}, {2, 4}};
}

TEST(Env, ClipsActionsToTheUnitBox) {
  LineEnv env(task(), true);
  float obs[2];
  env.reset(0, obs);
  const float big = 7, small = -0.5f, low = -3;
  EXPECT_FLOAT_EQ(env.step(&big, obs).reward, 101);
  EXPECT_FLOAT_EQ(obs[0], 1);
  EXPECT_FLOAT_EQ(env.step(&small, obs).reward, 99.5f);
  EXPECT_FLOAT_EQ(env.step(&low, obs).reward, 199);
  EXPECT_FLOAT_EQ(obs[0], -0.5f);
}

TEST(Env, RejectsNonFiniteActionsNamingTaskAndStep) {
  LineEnv env(task(), true);
  float obs[2];
  env.reset(0, obs);
  const float zero = 0, nan = std::numeric_limits<float>::quiet_NaN();
  env.step(&zero, obs);
  try {
    env.step(&nan, obs);
    FAIL();
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("line"), std::string::npos) << what;
    EXPECT_NE(what.find("step 1"), std::string::npos) << what;
  }
  EXPECT_EQ(env.info().episode_step, 1);  // nothing changed
}

TEST(Env, TruncatesAtMaxStepsAndRefusesToGoOn) {
  LineEnv env(task(), true);
  float obs[2];
  const float a = 0.1f;
  EXPECT_THROW(env.step(&a, obs), std::logic_error);
  env.reset(0, obs);
  for (int t = 0; t < 5; ++t) {
    const StepResult r = env.step(&a, obs);
    EXPECT_FALSE(r.truncated || r.terminated);
  }
  const StepResult last = env.step(&a, obs);
  EXPECT_TRUE(last.truncated);
  EXPECT_FALSE(last.terminated);
  EXPECT_THROW(env.step(&a, obs), std::logic_error);
}

TEST(Env, ScheduleSwitchesAtTheSwitchStepsAndRestartsEachEpisode) {
  LineEnv env(task(), true);
  float obs[2];
  const float zero = 0;
  for (int episode = 0; episode < 2; ++episode) {
    env.reset(episode, obs);
    EXPECT_EQ(env.info().stage, 0);
    const int expected[6] = {0, 0, 1, 1, 2, 2};
    for (int t = 0; t < 6; ++t) {
      EXPECT_FLOAT_EQ(env.step(&zero, obs).reward, 100.0f * (expected[t] + 1));
      EXPECT_EQ(env.info().stage, expected[t]);
      EXPECT_EQ(env.info().goal[0], expected[t] + 1);
    }
  }
}

// The oracle's view: the observation before each step ends with the goal that step is rewarded
// for, across both switches, on both schedules; the robot's part is unchanged.
TEST(Env, ObservedGoalIsTheGoalOfTheNextStepAcrossSwitches) {
  for (const bool restarts : {true, false}) {
    LineEnv env(task(), restarts);
    EXPECT_EQ(env.obs_dim(), 2);
    env.set_observe_goal(true);
    ASSERT_EQ(env.obs_dim(), 3);
    float obs[3];
    const float zero = 0;
    int switches = 0;
    env.reset(0, obs);
    EXPECT_THROW(env.set_observe_goal(false), std::logic_error);
    for (int t = 0; t < 6; ++t) {
      const float observed = obs[2];
      const StepResult s = env.step(&zero, obs);
      EXPECT_FLOAT_EQ(observed * 100, s.reward) << "step " << t;
      EXPECT_FLOAT_EQ(obs[0], 0.0f);
      if (obs[2] != observed) ++switches;
    }
    EXPECT_EQ(switches, 2) << "the goal switched at steps 2 and 4";
  }
}

TEST(Env, ReferenceScheduleRunsOnAcrossEpisodesUntilSetTask) {
  LineEnv env(Task{"line", {}, {{1}, {2}, {3}}, {4, 8}}, false);
  float obs[2];
  const float zero = 0;
  std::vector<int> stages;
  for (int episode = 0; episode < 3; ++episode) {
    env.reset(episode, obs);
    for (int t = 0; t < 6; ++t) {
      env.step(&zero, obs);
      stages.push_back(env.info().stage);
    }
  }
  const std::vector<int> expected = {0, 0, 0, 0, 1, 1, 1, 1, 2, 2, 2, 2, 2, 2, 2, 2, 2, 2};
  EXPECT_EQ(stages, expected);
  env.set_task(env.task());
  env.reset(0, obs);
  env.step(&zero, obs);
  EXPECT_EQ(env.info().stage, 0);
}

TEST(Env, ResetSeedDrivesTheRng) {
  LineEnv env(task(), true);
  float a[2], b[2], c[2];
  env.reset(5, a);
  env.reset(6, b);
  env.reset(5, c);
  EXPECT_EQ(a[1], c[1]);
  EXPECT_NE(a[1], b[1]);
}

}  // namespace
}  // namespace ocean::tasks
