// The context agent: belief from context, z per trajectory (PEARL) or redrawn every k steps
// (Stochastic PEARL), training on one z per task whatever the rollouts do, the per-context KL
// (OCEAN's --unitkl), a finite training step, and a bit-exact save/load.
#include "baselines/context_agent.h"

#include <gtest/gtest.h>

namespace ocean {
namespace {

ContextAgentConfig small(int z_resample_every) {
  ContextAgentConfig c;
  c.obs_dim = 2;
  c.act_dim = 2;
  c.global = LatentSpace::from_json(
      nlohmann::json::parse(R"([{"family":"gaussian","groups":1,"dim":3}])"));
  c.z_resample_every = z_resample_every;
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
  ContextAgent agent(small(0), rng);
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

// The steps (act calls) of a 10-step trajectory at which z changed.
std::vector<int> z_changes(int z_resample_every) {
  Rng rng(1);
  ContextAgent agent(small(z_resample_every), rng);
  agent.start_trajectory(rng);
  const float obs[2] = {0.1f, 0.2f};
  float act[2];
  std::vector<int> changes;
  nn::Mat before = agent.z();
  for (int t = 0; t < 10; ++t) {
    agent.act(obs, t % 2 == 0, rng, act);  // deterministic actions resample too
    if (agent.z() != before) changes.push_back(t);
    before = agent.z();
    EXPECT_LE(std::abs(act[0]), 1.f);
  }
  return changes;
}

TEST(ContextAgent, PearlKeepsZForATrajectoryStochasticPearlResamples) {
  EXPECT_EQ(z_changes(0), std::vector<int>{});                             // PEARL
  EXPECT_EQ(z_changes(1), (std::vector<int>{1, 2, 3, 4, 5, 6, 7, 8, 9}));  // every step
  // OCEAN's --resample_in_traj with temp_res 4: a new z after steps 3 and 7 (util.py).
  EXPECT_EQ(z_changes(4), (std::vector<int>{4, 8}));
}

MetaBatch random_batch() {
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
  return batch;
}

// Neither the paper nor OCEAN's code redraws z per transition in training: Stochastic PEARL
// trains exactly as PEARL does (one z per task, tiled over its rows).
TEST(ContextAgent, StochasticPearlTrainsOnOneZPerTaskAsPearlDoes) {
  const MetaBatch batch = random_batch();
  std::vector<std::string> saved;
  for (int every : {0, 1}) {
    Rng rng(3);
    ContextAgent agent(small(every), rng);
    agent.train(batch, rng);
    agent.train(batch, rng);
    BinaryWriter w;
    agent.save(w);
    saved.push_back(w.bytes());
  }
  EXPECT_EQ(saved[0], saved[1]);
}

// OCEAN's --unitkl: the KL on each context's own posterior, summed, instead of on the product.
TEST(ContextAgent, UnitKlSumsTheKlOfEachContextsFactor) {
  const MetaBatch batch = random_batch();
  Rng rng(3);
  ContextAgent agent(small(0), rng);
  nn::Tape<float> t;
  GlobalEncoder& enc = agent.global_encoder();
  const double aggregate =
      t.scalar(enc.posteriors(t, batch.context, 2, 4, GlobalKl::kAggregate).kl);
  const double unit = t.scalar(enc.posteriors(t, batch.context, 2, 4, GlobalKl::kEachContext).kl);
  // Each context on its own is a one-factor product: 8 tasks of 1 context.
  const double each = t.scalar(enc.posteriors(t, batch.context, 8, 1, GlobalKl::kAggregate).kl);
  EXPECT_NEAR(unit, each, 1e-5 * std::abs(each));
  EXPECT_GT(std::abs(unit - aggregate), 1e-3);
}

TEST(ContextAgent, TrainStepIsFiniteAndSaveLoadIsExact) {
  for (int s : {0, 1}) {
    Rng rng(3);
    ContextAgent agent(small(s), rng);
    const MetaBatch batch = random_batch();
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
