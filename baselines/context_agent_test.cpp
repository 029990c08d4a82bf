// The context agent: belief from context, z per trajectory (PEARL) or per step (Stochastic
// PEARL), a finite training step that moves the encoder, and a bit-exact save/load.
#include "baselines/context_agent.h"

#include <gtest/gtest.h>

namespace ocean {
namespace {

ContextAgentConfig small(ZSampling sampling) {
  ContextAgentConfig c;
  c.obs_dim = 2;
  c.act_dim = 2;
  c.global = LatentSpace::from_json(
      nlohmann::json::parse(R"([{"family":"gaussian","groups":1,"dim":3}])"));
  c.z_sampling = sampling;
  c.encoder_size = 16;
  c.encoder_depth = 2;
  c.sac.net_size = 16;
  c.sac.net_depth = 2;
  return c;
}

nn::Mat random_context(int rows, uint64_t seed) {
  Rng rng(seed);
  nn::Mat m(rows, 5);
  for (Eigen::Index i = 0; i < m.size(); ++i) m.data()[i] = float(rng.uniform(-1, 1));
  return m;
}

TEST(ContextAgent, PosteriorFromContextDiffersFromThePrior) {
  Rng rng(1);
  ContextAgent agent(small(ZSampling::kPerTrajectory), rng);
  const nn::Mat prior_mean = agent.belief().blocks[0].a;
  EXPECT_EQ(prior_mean.cwiseAbs().maxCoeff(), 0.f);
  agent.infer_posterior(random_context(10, 2));
  EXPECT_GT((agent.belief().blocks[0].a - prior_mean).cwiseAbs().maxCoeff(), 0.f);
  // More contexts, a tighter plain product of Gaussians.
  const float var10 = agent.belief().blocks[0].b.sum();
  agent.infer_posterior(random_context(40, 2));
  EXPECT_LT(agent.belief().blocks[0].b.sum(), var10);
  agent.reset_belief();
  EXPECT_EQ(agent.belief().blocks[0].a.cwiseAbs().maxCoeff(), 0.f);
  EXPECT_THROW(agent.infer_posterior(nn::Mat::Zero(3, 4)), std::invalid_argument);
}

TEST(ContextAgent, PearlKeepsZForATrajectoryStochasticPearlResamples) {
  for (ZSampling s : {ZSampling::kPerTrajectory, ZSampling::kPerStep}) {
    Rng rng(1);
    ContextAgent agent(small(s), rng);
    agent.start_trajectory(rng);
    const float obs[2] = {0.1f, 0.2f};
    float act[2];
    const nn::Mat z0 = agent.z();
    agent.act(obs, false, rng, act);
    const nn::Mat z1 = agent.z();
    agent.act(obs, false, rng, act);
    if (s == ZSampling::kPerTrajectory) {
      EXPECT_EQ(z0, z1);
      EXPECT_EQ(z1, agent.z());
    } else {
      EXPECT_NE(z1, agent.z());
    }
    EXPECT_LE(std::abs(act[0]), 1.f);
  }
}

TEST(ContextAgent, TrainStepIsFiniteAndSaveLoadIsExact) {
  for (ZSampling s : {ZSampling::kPerTrajectory, ZSampling::kPerStep}) {
    Rng rng(3);
    ContextAgent agent(small(s), rng);
    MetaBatch batch;
    batch.tasks = 2;
    batch.context_rows = 4;
    batch.rl_rows = 8;
    batch.context = random_context(8, 4);
    batch.rl.resize(16, 2, 2);
    Rng data(5);
    for (nn::Mat* m : {&batch.rl.obs, &batch.rl.act, &batch.rl.reward, &batch.rl.next_obs})
      for (Eigen::Index i = 0; i < m->size(); ++i) m->data()[i] = float(data.uniform(-1, 1));
    batch.rl.terminal.setZero();
    const TrainStats stats = agent.train(batch, rng);
    for (const char* k : {"qf_loss", "vf_loss", "policy_loss", "kl"}) {
      ASSERT_TRUE(stats.count(k)) << k;
      EXPECT_TRUE(std::isfinite(stats.at(k))) << k;
    }
    BinaryWriter w;
    agent.save(w);
    Rng other(99);
    ContextAgent copy(small(s), other);
    BinaryReader r(w.bytes().data(), w.bytes().size(), "agent");
    copy.load(r);
    EXPECT_TRUE(r.done());
    BinaryWriter w2;
    copy.save(w2);
    EXPECT_EQ(w.bytes(), w2.bytes());
  }
}

}  // namespace
}  // namespace ocean
