// The OCEAN agent: a finite-difference check of its whole loss (paper eq. 7) through the VRNN,
// a Dirichlet global block and a categorical local block; causality of the local latents in
// training; the drawn RL rows get their steps' latents; trajectories that ended early (padding
// changes nothing, a task still gives batch_size rows drawn from its real steps);
// the online local belief's reset and refresh schedule.
#include "ocean/ocean_agent.h"

#include <gtest/gtest.h>

#include <tuple>

namespace ocean {
namespace {

OceanAgentConfig tiny(bool with_global, int tr) {
  OceanAgentConfig c;
  c.obs_dim = 2;
  c.act_dim = 2;
  if (with_global)
    c.global = LatentSpace::from_json(
        nlohmann::json::parse(R"([{"family":"dirichlet","groups":2,"dim":3}])"));
  c.encoder_size = 8;
  c.encoder_depth = 1;
  c.local.latent = LatentSpace::from_json(
      nlohmann::json::parse(R"([{"family":"categorical","groups":2,"dim":3}])"));
  c.local.hidden = 8;
  c.local.temporal_resolution = tr;
  c.kl_lambda = 0.5;
  c.sac.net_size = 8;
  c.sac.net_depth = 1;
  return c;
}

// One trajectory per task whose every step is an RL row (rl_index: the identity).
MetaBatch trajectory_batch(int tasks, int length, uint64_t seed) {
  MetaBatch b;
  b.tasks = tasks;
  b.context_rows = 4;
  b.rl_rows = length;
  b.trajectory_length = length;
  b.trajectories_per_task = 1;
  for (int r = 0; r < tasks * length; ++r) b.rl_index.push_back(r);
  b.context.resize(tasks * 4, 5);
  b.rl.resize(tasks * length, 2, 2);
  Rng rng(seed);
  for (nn::Mat* m :
       {&b.context, &b.rl.obs, &b.rl.act, &b.rl.reward, &b.rl.next_obs, &b.rl.task_reward})
    for (Eigen::Index i = 0; i < m->size(); ++i) m->data()[i] = float(rng.uniform(-1, 1));
  b.rl.terminal.setZero();
  return b;
}

// Directional finite differences in float32 (the agent trains in float): d/dh L(theta + h v) at
// h = 0 by a central difference with h = 3e-3, against grad . v, for a random direction v over
// one group of parameters. The loss is ~25, so float32 rounding (~1.5e-6 per evaluation) puts
// ~5e-4 of noise into the quotient, about 0.3% of these derivatives; ReLU kinks crossed by the
// step add about as much (measured: the quotient moves by ~1% between h = 1e-3 and 1e-2).
// Tolerance: 3% of |grad . v|. Every op below is checked in double in agents/nn and agents/dist;
// this test checks that the agent wires them into the right loss.
TEST(OceanAgent, LossGradientMatchesFiniteDifferences) {
  Rng init(1);
  OceanAgent agent(tiny(true, 2), init);
  agent.global_space()->set_inverse_cdf_gammas(true);  // noise smooth in alpha (implicit grads)
  const MetaBatch batch = trajectory_batch(2, 6, 2);
  auto loss = [&] {
    Rng rng(3);
    TrainStats stats;
    return double(agent.tape().scalar(agent.record_loss(batch, rng, stats)));
  };
  nn::ParamList<float> params = agent.loss_params();
  // Freshly initialised critics end in U(+-3e-3) weights, which hide the encoders' gradients
  // below float32 resolution: give their last layers visible weights.
  for (nn::Param<float>* p : params)
    if (p->name.rfind("qf", 0) == 0 && p->name.find(".1.") != std::string::npos) p->value *= 300.f;
  for (nn::Param<float>* p : params) p->zero_grad();
  {
    Rng rng(3);
    TrainStats stats;
    agent.tape().backward(agent.record_loss(batch, rng, stats));
    EXPECT_GT(stats.at("kl_global"), 0.0);
    EXPECT_GT(stats.at("kl_local"), 0.0);
  }
  // Groups: global encoder, local encoder (VRNN), Q networks.
  auto group_of = [](const std::string& name) {
    return name.rfind("encoder", 0) == 0 ? 0 : name.rfind("local", 0) == 0 ? 1 : 2;
  };
  for (int group = 0; group < 3; ++group) {
    Rng dir(10 + group);
    double analytic = 0;
    std::vector<std::pair<nn::Param<float>*, nn::Mat>> dirs;
    for (nn::Param<float>* p : params) {
      if (group_of(p->name) != group) continue;
      nn::Mat v(p->value.rows(), p->value.cols());
      for (Eigen::Index i = 0; i < v.size(); ++i) v.data()[i] = float(dir.uniform(-1, 1));
      analytic += double((p->grad.array() * v.array()).sum());
      dirs.emplace_back(p, v);
    }
    ASSERT_FALSE(dirs.empty());
    auto difference = [&](float h) {
      for (auto& [p, v] : dirs) p->value += h * v;
      const double up = loss();
      for (auto& [p, v] : dirs) p->value -= 2 * h * v;
      const double down = loss();
      for (auto& [p, v] : dirs) p->value += h * v;
      return (up - down) / (2 * double(h));
    };
    const double numeric = difference(3e-3f);
    std::printf("group %d: directional derivative %.6g by finite differences, %.6g by backward\n",
                group, numeric, analytic);
    EXPECT_NEAR(numeric, analytic, 0.03 * std::abs(analytic) + 1e-4)
        << "group " << group << " (0 global encoder, 1 local encoder, 2 critics)";
    EXPECT_GT(std::abs(analytic), 1e-3) << "group " << group;
  }
}

TEST(OceanAgent, LocalLatentAtStepTIgnoresLaterTransitions) {
  Rng init(4);
  OceanAgent agent(tiny(false, 2), init);
  MetaBatch batch = trajectory_batch(1, 8, 5);
  auto z_rows = [&] {
    Rng rng(6);
    TrainStats stats;
    agent.record_loss(batch, rng, stats);
    return nn::Mat(agent.tape().value(agent.tape_z()));
  };
  const nn::Mat a = z_rows();
  ASSERT_EQ(a.rows(), 8);
  const int t0 = 5;  // change every transition at steps >= t0
  batch.rl.obs.bottomRows(8 - t0).array() += 1.f;
  batch.rl.reward.bottomRows(8 - t0).array() -= 2.f;
  batch.rl.task_reward.bottomRows(8 - t0).array() -= 2.f;
  batch.rl.next_obs.bottomRows(8 - t0).array() += 1.f;
  const nn::Mat b = z_rows();
  EXPECT_EQ(a.topRows(t0 + 1), b.topRows(t0 + 1));  // steps 0..t0 unchanged
  EXPECT_NE(a.row(6), b.row(6));                    // step 6 uses block [4, 6)
}

// The RL rows are drawn steps of the trajectories: each row's z is the local encoder's entry
// for that step (and the task's global z), whichever rows are drawn and in whatever order.
TEST(OceanAgent, DrawnRowsGetTheLatentsOfTheirSteps) {
  Rng init(12);
  OceanAgent agent(tiny(true, 2), init);
  const MetaBatch all = trajectory_batch(2, 8, 13);
  auto z_of = [&](const MetaBatch& b) {
    Rng rng(14);
    TrainStats stats;
    agent.record_loss(b, rng, stats);
    return nn::Mat(agent.tape().value(agent.tape_z()));
  };
  const nn::Mat every = z_of(all);
  MetaBatch drawn = all;
  drawn.rl_rows = 3;
  drawn.rl_index = {7, 0, 7, 8, 15, 9};  // task 0: steps 7, 0, 7; task 1: steps 0, 7, 1
  const nn::Mat z = z_of(drawn);
  ASSERT_EQ(z.rows(), 6);
  for (int n = 0; n < 6; ++n) EXPECT_EQ(z.row(n), every.row(drawn.rl_index[size_t(n)])) << n;
  MetaBatch foreign = drawn;
  foreign.rl_index[0] = 8;  // task 1's step in task 0's rows
  EXPECT_THROW(z_of(foreign), std::invalid_argument);
}

TEST(OceanAgent, PaddingAfterAnEarlyEndChangesNothing) {
  for (const int tr : {1, 2}) {
    Rng init(3);
    OceanAgent agent(tiny(true, tr), init);
    MetaBatch batch = trajectory_batch(2, 6, 9);
    batch.trajectory_lengths = {6, 3};  // task 1's trajectory ended after 3 steps
    batch.rl_index = {0, 1, 2, 3, 4, 5, 6, 7, 8, 8, 6, 7};  // task 1: its valid steps only
    batch.rl.terminal(6 + 2, 0) = 1.f;
    auto loss = [&](const MetaBatch& b) {
      Rng rng(11);
      TrainStats stats;
      const nn::Var l = agent.record_loss(b, rng, stats);
      return std::tuple{agent.tape().scalar(l), agent.tape().value(agent.tape_z()).rows(),
                        stats.at("kl_local")};
    };
    const auto [base, rows, kl] = loss(batch);
    EXPECT_EQ(rows, 6 + 6) << "tr " << tr;  // batch_size rows per task, even after a fall
    MetaBatch padding = batch;
    padding.rl_index[11] = 9;  // a drawn row in the padding is refused
    EXPECT_THROW(loss(padding), std::invalid_argument) << "tr " << tr;
    MetaBatch garbage = batch;
    for (int r = 6 + 3; r < 12; ++r) {
      garbage.rl.obs.row(r).setConstant(50.f);
      garbage.rl.reward(r, 0) = -1e3f;
      garbage.rl.task_reward(r, 0) = 7.f;
    }
    EXPECT_EQ(std::get<0>(loss(garbage)), base) << "tr " << tr;
    MetaBatch full = batch;
    full.trajectory_lengths = {6, 6};  // counting the padding's blocks would change the KL
    EXPECT_NE(std::get<2>(loss(full)), kl) << "tr " << tr;
    MetaBatch no_end = batch;
    no_end.rl.terminal(6 + 2, 0) = 0.f;  // the last real step's terminal flag is used
    EXPECT_NE(std::get<0>(loss(no_end)), base) << "tr " << tr;
  }
}

TEST(OceanAgent, OnlineBeliefResetsEachEpisodeAndRefreshesEveryTrSteps) {
  const int tr = 3;
  Rng init(7);
  OceanAgent agent(tiny(true, tr), init);
  const float obs[2] = {0.1f, -0.2f}, act[2] = {0.3f, 0.4f}, next[2] = {0.2f, 0.1f};
  auto episode = [&](uint64_t seed) {
    Rng rng(seed);
    agent.start_trajectory(rng);
    std::vector<nn::Mat> zs{agent.z_local()};
    for (int t = 0; t < 10; ++t) {
      float a[2];
      agent.act(obs, false, rng, a);
      agent.observe(obs, act, 0.5f * t, next, false, rng);
      zs.push_back(agent.z_local());
    }
    return zs;
  };
  const std::vector<nn::Mat> first = episode(8);
  for (int t = 1; t <= 10; ++t) {  // zs[t]: after t transitions
    if (t % tr == 0)
      EXPECT_NE(first[t], first[t - 1]) << "refresh after " << t << " steps";
    else
      EXPECT_EQ(first[t], first[t - 1]) << "no refresh after " << t << " steps";
  }
  // A new episode starts from the prior again: the same noise gives the same sequence.
  EXPECT_EQ(episode(8), first);
}

}  // namespace
}  // namespace ocean
