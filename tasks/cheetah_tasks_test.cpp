#include "tasks/cheetah_tasks.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <set>
#include <vector>

#include "tasks/rewards.h"

namespace ocean::tasks {
namespace {

// The cheetah in free flight 1 m above its start height, level, moving forward at vx m/s: nothing
// acts on it along x, so one step measures vx.
void launch(CheetahEnv& env, double vx, float* obs) {
  std::array<double, sim::kCheetahDof> qpos{}, qvel{};
  qpos[1] = 1.0;
  qvel[0] = vx;
  env.reset(0, obs);
  env.set_state(qpos.data(), qvel.data(), obs);
}

TEST(Cheetah, VelocityRewardOfAKnownVelocity) {
  const auto family = make_cheetah_vel_family({});
  Task task = family->sample_tasks(0).train[0];
  task.goals[0] = {1.5};
  auto env = family->make_env(task);
  auto& cheetah = dynamic_cast<CheetahEnv&>(*env);
  float obs[kCheetahObsDim];
  launch(cheetah, 2.0, obs);
  EXPECT_FLOAT_EQ(obs[8], 2.0f);  // qvel[0]
  const std::vector<float> zero(6, 0.0f);
  const StepResult r = env->step(zero.data(), obs);
  EXPECT_NEAR(cheetah.forward_velocity(), 2.0, 1e-4);
  EXPECT_NEAR(r.reward, -0.5, 1e-4);
  const std::vector<float> half(6, 0.5f);
  const StepResult r2 = env->step(half.data(), obs);
  const std::vector<double> a(6, 0.5);
  EXPECT_FLOAT_EQ(r2.reward,
                  static_cast<float>(cheetah_vel_reward(cheetah.forward_velocity(), 1.5, a)));
}

TEST(Cheetah, DirectionRewardOfAKnownVelocity) {
  const auto family = make_cheetah_dir_family({});
  const TaskSet set = family->sample_tasks(0);
  ASSERT_EQ(set.train.size(), 2u);
  for (const Task& task : set.train) {
    auto env = family->make_env(task);
    float obs[kCheetahObsDim];
    launch(dynamic_cast<CheetahEnv&>(*env), -1.0, obs);
    const std::vector<float> zero(6, 0.0f);
    EXPECT_NEAR(env->step(zero.data(), obs).reward, -task.goals[0][0], 1e-4);
  }
}

TEST(Cheetah, ObservationLayoutAndResetNoise) {
  const auto family = make_cheetah_fwd_back_family({});
  EXPECT_EQ(family->dims().obs_dim, 20);
  EXPECT_EQ(family->dims().act_dim, 6);
  EXPECT_EQ(family->dims().max_steps, 500);
  auto env = family->make_env(family->sample_tasks(0).train[0]);
  float obs[kCheetahObsDim];
  env->reset(3, obs);
  for (int i = 0; i < 8; ++i) EXPECT_LE(std::abs(obs[i]), 0.1 + 1e-5) << i;  // qpos[1:] noise
  EXPECT_EQ(obs[18], 0.0f);                                                  // torso com y
  EXPECT_NEAR(obs[19], 0.7, 0.2);                                            // torso com z
  float again[kCheetahObsDim];
  env->reset(3, again);
  EXPECT_TRUE(std::equal(obs, obs + kCheetahObsDim, again));
  env->reset(4, again);
  EXPECT_FALSE(std::equal(obs, obs + kCheetahObsDim, again));
}

TEST(Cheetah, PaperCountsAndSchedules) {
  for (const auto& family : {make_cheetah_multi_vel_family({}), make_cheetah_multi_direc_family({}),
                             make_cheetah_multi_direc_complex_family({})}) {
    const TaskSet set = family->sample_tasks(7);
    EXPECT_EQ(set.train.size(), 50u);
    EXPECT_EQ(set.test.size(), 10u);
    const double jitter = family->params()["jitter"];
    for (const Task& t : set.train) {
      ASSERT_EQ(t.goals.size(), 3u);
      ASSERT_EQ(t.switch_steps.size(), 2u);
      EXPECT_LE(std::abs(t.switch_steps[0] - 500.0 / 3), jitter + 0.5);
      EXPECT_LE(std::abs(t.switch_steps[1] - 1000.0 / 3), jitter + 0.5);
    }
    EXPECT_EQ(nlohmann::json(family->sample_tasks(7)).dump(), nlohmann::json(set).dump());
  }
  EXPECT_EQ(make_cheetah_vel_family({})->sample_tasks(0).train.size(), 100u);
  EXPECT_EQ(make_cheetah_vel_family({})->sample_tasks(0).test.size(), 30u);
}

TEST(Cheetah, MultiVelMixesSignsWhenLowIsNegative) {
  const auto family = make_cheetah_multi_vel_family({{"low", -1.0}, {"high", 3.0}});
  for (const Task& t : family->sample_tasks(1).train) {
    int positive = 0;
    for (const auto& g : t.goals) {
      EXPECT_GE(g[0], -1.0);
      EXPECT_LT(g[0], 3.0);
      positive += g[0] > 0;
    }
    EXPECT_GT(positive, 0);
    EXPECT_LT(positive, 3);
  }
  const auto positive = make_cheetah_multi_vel_family({{"low", 0.0}, {"high", 5.0}});
  for (const Task& t : positive->sample_tasks(1).train) {
    for (const auto& g : t.goals) EXPECT_GE(g[0], 0.0);
  }
}

std::vector<double> order_of(const Task& t) {
  std::vector<double> order;
  for (const auto& g : t.goals) order.push_back(g[0]);
  return order;
}

TEST(Cheetah, ComplexTestOrdersNeverAppearInTraining) {
  for (int stages : {2, 3}) {
    const auto family = make_cheetah_multi_direc_complex_family({{"stages", stages}});
    const TaskSet set = family->sample_tasks(11);
    std::set<std::vector<double>> train, test;
    for (const Task& t : set.train) train.insert(order_of(t));
    for (const Task& t : set.test) test.insert(order_of(t));
    for (const auto& order : test) EXPECT_EQ(train.count(order), 0u);
    EXPECT_EQ(train.size() + test.size(), static_cast<size_t>(1 << stages));
  }
  const auto custom = make_cheetah_multi_direc_complex_family({{"held_out", {{1, 1, 1}}}});
  for (const Task& t : custom->sample_tasks(0).test) {
    EXPECT_EQ(order_of(t), std::vector<double>({1, 1, 1}));
  }
  EXPECT_THROW(make_cheetah_multi_direc_complex_family({{"held_out", {{1, 2, 1}}}}),
               std::invalid_argument);
  EXPECT_THROW(make_cheetah_multi_direc_complex_family({{"held_out", {{1, 1}}}}),
               std::invalid_argument);
}

// OCEAN's own lists: test [1, -1] and [1, -1, -1] only, train the six others, both 2- and
// 3-stage tasks, a 2-stage task switching once near step 250.
TEST(Cheetah, ComplexWithOceansListsDrawsThem) {
  const auto family = make_cheetah_multi_direc_complex_family({{"orders", "ocean"}});
  const TaskSet set = family->sample_tasks(5);
  ASSERT_EQ(set.train.size(), 50u);
  ASSERT_EQ(set.test.size(), 10u);
  std::set<std::vector<double>> train, test;
  for (const Task& t : set.train) {
    train.insert(order_of(t));
    ASSERT_EQ(t.switch_steps.size() + 1, t.goals.size());
    if (t.goals.size() == 2) {
      EXPECT_NEAR(t.switch_steps[0], 250, 25);
    }
  }
  for (const Task& t : set.test) test.insert(order_of(t));
  const std::set<std::vector<double>> ocean_train = {{-1, 1},    {-1, 1, -1}, {-1, -1, 1},
                                                     {-1, 1, 1}, {1, -1, 1},  {1, 1, -1}};
  const std::set<std::vector<double>> ocean_test = {{1, -1}, {1, -1, -1}};
  EXPECT_EQ(train, ocean_train);  // 50 draws from 6 lists: every one appears
  EXPECT_EQ(test, ocean_test);
  EXPECT_THROW(make_cheetah_multi_direc_complex_family({{"orders", "ocean"}, {"stages", 2}}),
               std::invalid_argument);
  EXPECT_THROW(make_cheetah_multi_direc_complex_family({{"orders", "ocan"}}),
               std::invalid_argument);
}

TEST(Cheetah, PlainMultiDirecDrawsEveryOrder) {
  const auto family = make_cheetah_multi_direc_family({});
  std::set<std::vector<double>> orders;
  for (const Task& t : family->sample_tasks(0).train) orders.insert(order_of(t));
  EXPECT_EQ(orders.size(), 8u);
}

}  // namespace
}  // namespace ocean::tasks
