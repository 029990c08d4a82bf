// SAC with no latent: its networks see exactly obs_dim inputs, a training step is finite and
// changes the policy, the belief calls change nothing, and save/load is bit-exact.
#include "baselines/sac_agent.h"

#include <gtest/gtest.h>

#include <cmath>

namespace ocean {
namespace {

SacAgentConfig small(int obs_dim) {
  SacAgentConfig c;
  c.obs_dim = obs_dim;
  c.act_dim = 2;
  c.sac.net_size = 16;
  c.sac.net_depth = 2;
  return c;
}

MetaBatch random_batch(int obs_dim, uint64_t seed) {
  MetaBatch b;
  b.tasks = 2;
  b.context_rows = 4;
  b.rl_rows = 8;
  b.context.setZero(8, obs_dim + 3);
  b.rl.resize(16, obs_dim, 2);
  Rng data(seed);
  for (nn::Mat* m : {&b.rl.obs, &b.rl.act, &b.rl.reward, &b.rl.next_obs})
    for (Eigen::Index i = 0; i < m->size(); ++i) m->data()[i] = float(data.uniform(-1, 1));
  b.rl.terminal.setZero();
  return b;
}

TEST(SacAgent, TrainStepIsFiniteMovesThePolicyAndSaveLoadIsExact) {
  for (const Critic critic : {Critic::kV, Critic::kTwinQ}) {
    SacAgentConfig c = small(4);  // e.g. a 2-D robot and its 2-D goal
    c.sac.critic = critic;
    Rng rng(3);
    SacAgent agent(c, rng);
    EXPECT_EQ(agent.context_dim(), 4 + 2 + 1);
    const float obs[4] = {0.1f, -0.2f, 0.5f, 0.3f};
    float before[2], after[2];
    Rng act(7);
    agent.act(obs, true, act, before);
    const TrainStats stats = agent.train(random_batch(4, 5), rng);
    for (const char* k : {"qf_loss", "policy_loss"}) {
      ASSERT_TRUE(stats.count(k)) << k;
      EXPECT_TRUE(std::isfinite(stats.at(k))) << k;
    }
    // No belief: the belief calls leave the deterministic action as it was.
    agent.act(obs, true, act, after);
    agent.reset_belief();
    agent.infer_posterior(nn::Mat::Zero(3, 7));
    agent.start_trajectory(act);
    float again[2];
    agent.act(obs, true, act, again);
    EXPECT_EQ(after[0], again[0]);
    EXPECT_EQ(after[1], again[1]);
    EXPECT_NE(before[0], after[0]) << "a training step moves the policy";

    BinaryWriter w;
    agent.save(w);
    Rng other(99);
    SacAgent copy(c, other);
    BinaryReader r(w.bytes().data(), w.bytes().size(), "agent");
    copy.load(r);
    EXPECT_TRUE(r.done());
    float copied[2];
    copy.act(obs, true, act, copied);
    EXPECT_EQ(copied[0], after[0]);
    BinaryWriter w2;
    copy.save(w2);
    EXPECT_EQ(w.bytes(), w2.bytes());
  }
}

}  // namespace
}  // namespace ocean
