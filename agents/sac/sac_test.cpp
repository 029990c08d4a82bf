// SAC: the critic loss against a hand computation, and a learning test: SAC alone (no latent)
// drives a point robot (s' = s + clip(a, -0.1, 0.1), dense reward -|s - g|) to a fixed goal.
#include "agents/sac/sac.h"

#include <gtest/gtest.h>

#include <cmath>

namespace ocean {
namespace {

using nn::Mat;

TEST(Sac, CriticLossMatchesHandComputation) {
  for (Critic critic : {Critic::kV, Critic::kTwinQ}) {
    SacConfig c{.obs_dim = 2,
                .act_dim = 1,
                .latent_dim = 1,
                .net_size = 8,
                .net_depth = 1,
                .critic = critic,
                .gamma = 0.9,
                .reward_scale = 3.0};
    Rng rng(1);
    Sac sac(c, rng);
    TransitionBatch b;
    b.resize(3, 2, 1);
    b.obs << 0.1f, 0.2f, -0.3f, 0.4f, 0.5f, -0.6f;
    b.next_obs = b.obs * 0.5f;
    b.act << 0.3f, -0.2f, 0.9f;
    b.reward << 1.f, -2.f, 0.5f;
    b.terminal << 0.f, 1.f, 0.f;
    const Mat z = Mat::Constant(3, 1, 0.7f);
    nn::Tape<float> tape;
    TrainStats stats;
    Rng noise(5);
    const nn::Var loss = sac.critic_loss(tape, b, tape.input(z), tape.input(z), noise, stats);
    // Recompute with the networks' inference path: params() lists policy, q1, q2, then V (kV).
    nn::ParamList<float> p = sac.params();
    auto mlp_eval = [&](size_t first, const Mat& in) {  // a 1-hidden-layer ReLU net
      Mat h = (in * p[first]->value).rowwise() + p[first + 1]->value.row(0);
      h = h.cwiseMax(0.f);
      return Mat((h * p[first + 2]->value).rowwise() + p[first + 3]->value.row(0));
    };
    Mat obs_a_z(3, 4);
    obs_a_z << b.obs, b.act, z;
    const Mat q1 = mlp_eval(4, obs_a_z), q2 = mlp_eval(8, obs_a_z);
    if (critic == Critic::kV) {
      Mat next_z(3, 3);
      next_z << b.next_obs, z;
      const Mat v_target = mlp_eval(16, next_z);  // target V starts as a copy of V (index 12)
      EXPECT_EQ(p[16]->value, p[12]->value);
      double expect = 0;
      for (int r = 0; r < 3; ++r) {
        const double y = 3.0 * b.reward(r, 0) + (1 - b.terminal(r, 0)) * 0.9 * v_target(r, 0);
        expect += (std::pow(q1(r, 0) - y, 2) + std::pow(q2(r, 0) - y, 2)) / 3;
      }
      EXPECT_NEAR(tape.scalar(loss), expect, 1e-4 * std::max(1.0, expect));
    } else {
      EXPECT_EQ(p[12]->value, p[4]->value);  // target Q1 starts as a copy of Q1
      EXPECT_GT(tape.scalar(loss), 0.f);
    }
    EXPECT_TRUE(std::isfinite(stats.at("qf_loss")));
  }
}

// The learning test: a 2-D point robot from (0, 0) to the fixed goal (0.5, -0.3), 20 steps.
double train_point_robot(Critic critic, int updates, uint64_t seed) {
  SacConfig c{.obs_dim = 2,
              .act_dim = 2,
              .latent_dim = 0,
              .net_size = 64,
              .net_depth = 2,
              .critic = critic,
              .lr = 1e-3,
              .gamma = 0.9,
              .reward_scale = 5.0};
  Rng rng(seed);
  Sac sac(c, rng);
  ReplayBuffer buffer(2, 2, 100000);
  const float goal[2] = {0.5f, -0.3f};
  Mat obs_z(1, 2);
  auto episode = [&](bool deterministic, bool store) {
    float s[2] = {0, 0}, a[2], next[2];
    double ret = 0;
    for (int t = 0; t < 20; ++t) {
      obs_z << s[0], s[1];
      sac.act(obs_z, deterministic, rng, a);
      for (int j = 0; j < 2; ++j) next[j] = s[j] + std::clamp(a[j], -0.1f, 0.1f);
      const float r = -std::hypot(next[0] - goal[0], next[1] - goal[1]);
      ret += r;
      if (store) buffer.add(s, a, r, next, false, t == 19);
      s[0] = next[0];
      s[1] = next[1];
    }
    return ret;
  };
  for (int e = 0; e < 10; ++e) episode(false, true);
  TransitionBatch batch;
  batch.resize(128, 2, 2);
  const Mat z(128, 0);
  nn::Tape<float> tape;
  for (int u = 0; u < updates; ++u) {
    if (u % 20 == 0) episode(false, true);
    buffer.sample(rng, 128, batch, 0);
    TrainStats stats;
    tape.clear();
    const nn::Var zv = tape.input(z);
    const nn::Var loss = sac.critic_loss(tape, batch, zv, zv, rng, stats);
    sac.zero_critic_grads();
    tape.backward(loss);
    sac.step_critics();
    sac.actor_step(batch, z, rng, stats);
  }
  return episode(true, false);
}

// Reaching the goal takes 5 steps (return about -2.1 on the way, 0 after); standing still
// scores 20 * -0.583 = -11.7. Threshold: -3.5, for each critic.
TEST(Sac, LearnsToReachAFixedPointRobotGoal) {
  const double v_return = train_point_robot(Critic::kV, 2000, 7);
  const double q_return = train_point_robot(Critic::kTwinQ, 2000, 7);
  EXPECT_GT(v_return, -3.5) << "SAC v1 (PEARL's critic)";
  EXPECT_GT(q_return, -3.5) << "SAC v2 (twin Q, learned alpha)";
}

}  // namespace
}  // namespace ocean
