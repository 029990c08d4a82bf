// ProMP and E-MAML: the meta-gradients of their outer objectives (through the inner step, second
// order) and the Hessian-vector product of E-MAML's trust-region KL, against central
// differences in double precision on a small policy; then the agent: per-task parameters in
// collection, an outer step that lowers its loss, the trust region, the one-env evaluation's
// inner step, save / load. (The trainer's branch and the learning test: bench/on_policy_test.cpp.)
#include "baselines/maml_agent.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <tuple>

#include "agents/nn/gradcheck.h"
#include "baselines/rl2_agent.h"

namespace ocean {
namespace {

using M = nn::Matrix<double>;
using nn::Var;

MamlConfig small(MamlAlgo algo) {
  MamlConfig c;
  c.obs_dim = 3;
  c.act_dim = 2;
  c.algo = algo;
  c.hidden = 5;
  c.depth = 2;
  c.inner_lr = 0.5;  // large, so that the second-order terms matter
  c.clip = 0.2;
  c.kl_penalty = 0.3;
  return c;
}

M uniform(int r, int c, double lo, double hi, Rng& rng) {
  M m(r, c);
  nn::fill_uniform<double>(m, lo, hi, rng);
  return m;
}

// A task's samples of R rows with their "old" policy: the network's parameters perturbed by
// `shift`, so that ratios spread around 1 (some clipped) and KLs are not zero.
MamlSamples<double> samples(MamlNet<double>& net, int R, double shift, Rng& rng) {
  const int O = int(net.mean.in()), A = int(net.mean.out());
  MamlSamples<double> s;
  s.obs = uniform(R, O, -1, 1, rng);
  s.act = uniform(R, A, -1.5, 1.5, rng);
  s.adv = uniform(R, 1, -1.5, 1.5, rng);
  s.adj_reward = rng.uniform(-1, 1);
  nn::Tape<double> t;
  std::vector<Var> theta;
  for (nn::Param<double>* p : net.params())
    theta.push_back(t.input(
        p->value + uniform(int(p->value.rows()), int(p->value.cols()), -shift, shift, rng)));
  Var mean, log_std;
  maml_policy(t, net, theta, t.input(s.obs), mean, log_std);
  s.old_logp = t.value(rl2_log_prob(t, mean, t.input(s.act), log_std));
  s.old_mean = t.value(mean);
  s.old_log_std = t.value(log_std);
  return s;
}

// K + 1 phases of `tasks` tasks.
MamlPhases<double> phases(MamlNet<double>& net, int K, int tasks, Rng& rng) {
  MamlPhases<double> p(size_t(K + 1));
  for (auto& phase : p)
    for (int i = 0; i < tasks; ++i) phase.push_back(samples(net, 6 + i, 0.4, rng));
  return p;
}

// A random direction in parameter space (entries uniform in [-1, 1]).
std::vector<M> direction(const nn::ParamList<double>& ps, Rng& rng) {
  std::vector<M> v;
  for (nn::Param<double>* p : ps)
    v.push_back(uniform(int(p->value.rows()), int(p->value.cols()), -1, 1, rng));
  return v;
}

std::vector<M> grads_of(const nn::ParamList<double>& ps) {
  std::vector<M> g;
  for (nn::Param<double>* p : ps) g.push_back(p->grad);
  return g;
}

// The exact gradient of the objective's KL at theta + step v.
std::vector<M> kl_gradient_at(MamlNet<double>& net, const MamlConfig& config,
                              const MamlPhases<double>& data, const std::vector<M>& v,
                              double step) {
  const nn::ParamList<double> ps = net.params();
  for (size_t k = 0; k < ps.size(); ++k) ps[k]->value += step * v[k];
  for (nn::Param<double>* p : ps) p->zero_grad();
  nn::Tape<double> t;
  t.backward(maml_objective(t, net, config, data).kl);
  for (size_t k = 0; k < ps.size(); ++k) ps[k]->value -= step * v[k];
  return grads_of(ps);
}

struct Case {
  MamlAlgo algo;
  int inner_steps;
  const char* name;
};

class MetaGradient : public ::testing::TestWithParam<Case> {};

TEST_P(MetaGradient, MatchesCentralDifferences) {
  const Case& c = GetParam();
  Rng rng(11);
  const MamlConfig config = small(c.algo);
  MamlNet<double> net(config, rng);
  const MamlPhases<double> data = phases(net, c.inner_steps, 3, rng);
  auto loss = [&](nn::Tape<double>& t) { return maml_objective(t, net, config, data).loss; };
  const double err = nn::gradient_error(net.params(), loss);
  std::printf("%s meta-gradient (%d inner step%s) vs central differences: %.2e\n", c.name,
              c.inner_steps, c.inner_steps == 1 ? "" : "s", err);
  EXPECT_LT(err, 1e-6);

  // Not the first-order approximation: holding the inner gradient constant changes it.
  MamlConfig fo = config;
  fo.first_order = true;
  auto gradient = [&](const MamlConfig& cfg) {
    for (nn::Param<double>* p : net.params()) p->zero_grad();
    nn::Tape<double> t;
    t.backward(maml_objective(t, net, cfg, data).loss);
    std::vector<M> g;
    for (nn::Param<double>* p : net.params()) g.push_back(p->grad);
    return g;
  };
  const std::vector<M> exact = gradient(config), first = gradient(fo);
  double gap = 0, scale = 0;
  for (size_t k = 0; k < exact.size(); ++k) {
    gap = std::max(gap, (exact[k] - first[k]).cwiseAbs().maxCoeff());
    scale = std::max(scale, exact[k].cwiseAbs().maxCoeff());
  }
  EXPECT_GT(gap, 1e-2 * scale);
}

INSTANTIATE_TEST_SUITE_P(
    Objectives, MetaGradient,
    ::testing::Values(Case{MamlAlgo::kProMP, 1, "ProMP"}, Case{MamlAlgo::kEMaml, 1, "EMaml"},
                      Case{MamlAlgo::kProMP, 2, "ProMP"}, Case{MamlAlgo::kEMaml, 2, "EMaml"}),
    [](const ::testing::TestParamInfo<Case>& i) {
      return std::string(i.param.name) + "_" + std::to_string(i.param.inner_steps) + "_inner_steps";
    });

// The data exercises both sides of ProMP's clip and of the minimum.
TEST(ProMP, TheTestDataClipsSomeRatios) {
  Rng rng(11);
  const MamlConfig config = small(MamlAlgo::kProMP);
  MamlNet<double> net(config, rng);
  const MamlPhases<double> data = phases(net, 1, 3, rng);
  int clipped = 0, rows = 0;
  for (const MamlSamples<double>& s : data[1]) {
    nn::Tape<double> t;
    std::vector<Var> theta;
    for (nn::Param<double>* p : net.params()) theta.push_back(t.param(*p));
    Var mean, log_std;
    maml_policy(t, net, theta, t.input(s.obs), mean, log_std);
    const M lp = t.value(rl2_log_prob(t, mean, t.input(s.act), log_std));
    for (Eigen::Index r = 0; r < lp.rows(); ++r)
      clipped += std::abs(std::exp(lp(r, 0) - s.old_logp(r, 0)) - 1) > config.clip;
    rows += int(lp.rows());
  }
  EXPECT_GT(clipped, 0);
  EXPECT_LT(clipped, rows);
}

// H v of E-MAML's constraint KL(pi_old || pi_theta'(theta)), from the recorded gradient, against
// central differences of its exact gradient; at a theta where that gradient is not zero, so the
// Hessian's third-order part (through the inner step's second derivatives) is in it.
TEST(EMaml, KlHessianVectorProductMatchesCentralDifferences) {
  Rng rng(12);
  const MamlConfig config = small(MamlAlgo::kEMaml);
  MamlNet<double> net(config, rng);
  const MamlPhases<double> data = phases(net, 1, 3, rng);
  const nn::ParamList<double> ps = net.params();
  const std::vector<M> v = direction(ps, rng);
  nn::Tape<double> t;
  const MamlObjective o = maml_objective(t, net, config, data);
  const std::vector<Var> kl_grad = t.gradients(o.kl, o.theta);
  for (nn::Param<double>* p : ps) p->zero_grad();
  t.backward(kl_grad, v);
  const std::vector<M> hv = grads_of(ps);
  const double eps = 1e-5;
  const std::vector<M> up = kl_gradient_at(net, config, data, v, eps),
                       down = kl_gradient_at(net, config, data, v, -eps);
  double worst = 0, norm = 0;
  for (size_t k = 0; k < ps.size(); ++k) {
    const M fd = (up[k] - down[k]) / (2 * eps);
    for (Eigen::Index i = 0; i < fd.size(); ++i)
      worst = std::max(
          worst, std::abs(hv[k].data()[i] - fd.data()[i]) / std::max(1.0, std::abs(fd.data()[i])));
    norm = std::max(norm, hv[k].cwiseAbs().maxCoeff());
  }
  std::printf("E-MAML KL Hessian-vector product vs central differences of its gradient: %.2e\n",
              worst);
  EXPECT_LT(worst, 1e-7);
  EXPECT_GT(norm, 1e-3);
}

// The agent's product J^T G J v at theta_old (the last phase's "old" outputs those of theta's own
// adapted parameters, so the KL and its gradient in theta' are zero there): against central
// differences of the exact KL gradient and against the third-order product (the recorded KL
// gradient differentiated through the inner step); one and two inner steps. Away from theta_old
// it leaves out a term, and differs.
TEST(EMaml, KlCurvatureAtThetaOldMatchesCentralDifferences) {
  for (int K : {1, 2}) {
    Rng rng(19);
    const MamlConfig config = small(MamlAlgo::kEMaml);
    MamlNet<double> net(config, rng);
    MamlPhases<double> data = phases(net, K, 3, rng);
    const nn::ParamList<double> ps = net.params();
    auto set_old_to_adapted = [&] {  // the last phase sampled by theta's adapted parameters
      for (size_t i = 0; i < data[0].size(); ++i) {
        nn::Tape<double> t;
        std::vector<Var> theta, next;
        for (nn::Param<double>* p : ps) theta.push_back(t.input(p->value, true));
        for (int j = 0; j < K; ++j) {
          maml_adapt(t, net, config, theta, data[size_t(j)][i], next);
          theta = next;
        }
        MamlSamples<double>& s = data[size_t(K)][i];
        Var mean, log_std;
        maml_policy(t, net, theta, t.input(s.obs), mean, log_std);
        s.old_logp = t.value(rl2_log_prob(t, mean, t.input(s.act), log_std));
        s.old_mean = t.value(mean);
        s.old_log_std = t.value(log_std);
      }
    };
    set_old_to_adapted();
    const std::vector<M> v = direction(ps, rng);
    auto third_order = [&] {
      nn::Tape<double> t;
      const MamlObjective o = maml_objective(t, net, config, data);
      for (nn::Param<double>* p : ps) p->zero_grad();
      t.backward(t.gradients(o.kl, o.theta), v);
      return grads_of(ps);
    };
    auto worst = [&](const std::vector<M>& a, const std::vector<M>& b) {
      double w = 0;
      for (size_t k = 0; k < a.size(); ++k)
        for (Eigen::Index i = 0; i < a[k].size(); ++i)
          w = std::max(w, std::abs(a[k].data()[i] - b[k].data()[i]) /
                              std::max(1.0, std::abs(b[k].data()[i])));
      return w;
    };
    MamlKlCurvature<double> curvature;
    curvature.record(net, config, data);
    const std::vector<M> hv = curvature.product(v);
    const double eps = 1e-5;
    const std::vector<M> up = kl_gradient_at(net, config, data, v, eps),
                         down = kl_gradient_at(net, config, data, v, -eps);
    std::vector<M> fd;
    for (size_t k = 0; k < ps.size(); ++k) fd.push_back((up[k] - down[k]) / (2 * eps));
    const double err_fd = worst(hv, fd), err_exact = worst(hv, third_order());
    std::printf(
        "E-MAML J^T G J v at theta_old (%d inner step%s): vs central differences %.2e, vs "
        "the third-order product %.2e\n",
        K, K == 1 ? "" : "s", err_fd, err_exact);
    EXPECT_LT(err_fd, 1e-7);
    EXPECT_LT(err_exact, 1e-10);
    double norm = 0;
    for (const M& m : hv) norm = std::max(norm, m.cwiseAbs().maxCoeff());
    EXPECT_GT(norm, 1e-3);
    // Away from theta_old (the old outputs of other parameters) the dropped term shows.
    data = phases(net, K, 3, rng);
    curvature.record(net, config, data);
    EXPECT_GT(worst(curvature.product(v), third_order()), 1e-4);
  }
}

// A partition of the tasks: the shares add up to the whole objective, its gradient and (E-MAML)
// the Hessian-vector product of its KL; what the agent's task_chunk relies on.
TEST(MamlObjective, SharesOfAPartitionOfTheTasksAddUpToTheWhole) {
  for (const Case& c : {Case{MamlAlgo::kProMP, 1, "ProMP"}, Case{MamlAlgo::kEMaml, 1, "EMaml"},
                        Case{MamlAlgo::kProMP, 2, "ProMP"}}) {
    Rng rng(17);
    const MamlConfig config = small(c.algo);
    MamlNet<double> net(config, rng);
    const MamlPhases<double> data = phases(net, c.inner_steps, 3, rng);
    const nn::ParamList<double> ps = net.params();
    const std::vector<M> v = direction(ps, rng);
    // {loss, kl, surrogate}, then the gradient of the loss, then H v of the kl, over the parts.
    auto over = [&](const std::vector<std::pair<size_t, size_t>>& parts) {
      std::vector<double> values(3, 0.0);
      std::vector<M> grad, hv;
      for (nn::Param<double>* p : ps) p->zero_grad();
      for (const auto& [first, count] : parts) {
        nn::Tape<double> t;
        const MamlObjective o = maml_objective(t, net, config, data, first, count);
        values[0] += t.scalar(o.loss), values[1] += t.scalar(o.kl);
        values[2] += t.scalar(o.surrogate);
        t.backward(o.loss);
      }
      for (nn::Param<double>* p : ps) grad.push_back(p->grad), p->zero_grad();
      for (const auto& [first, count] : parts) {
        nn::Tape<double> t;
        const MamlObjective o = maml_objective(t, net, config, data, first, count);
        t.backward(t.gradients(o.kl, o.theta), v);
      }
      for (nn::Param<double>* p : ps) hv.push_back(p->grad);
      return std::tuple{values, grad, hv};
    };
    const auto [whole, whole_grad, whole_hv] = over({{0, 3}});
    for (const auto& parts : {std::vector<std::pair<size_t, size_t>>{{0, 1}, {1, 1}, {2, 1}},
                              std::vector<std::pair<size_t, size_t>>{{0, 2}, {2, 5}}}) {
      const auto [sum, grad, hv] = over(parts);
      for (int k = 0; k < 3; ++k) EXPECT_NEAR(sum[size_t(k)], whole[size_t(k)], 1e-12) << c.name;
      for (size_t k = 0; k < ps.size(); ++k) {
        EXPECT_LT((grad[k] - whole_grad[k]).cwiseAbs().maxCoeff(), 1e-12) << c.name;
        EXPECT_LT((hv[k] - whole_hv[k]).cwiseAbs().maxCoeff(), 1e-12) << c.name;
      }
    }
    EXPECT_GT(std::abs(whole[1]), 1e-6);  // the kl and its products are not trivially zero
    EXPECT_GT(whole_hv[0].cwiseAbs().maxCoeff(), 1e-6);
    nn::Tape<double> t;
    EXPECT_THROW(maml_objective(t, net, config, data, 3, 1), std::logic_error);
  }
}

// ---- the agent ----

// Phase trials for `tasks` x `rollouts` one-episode trials of `steps` steps, collected by the
// agent itself on a made-up task: reward = -|obs + action - goal of the task|.
struct FakeTasks {
  int tasks, rollouts, steps;
  TrialBatch run(MamlAgent& agent, Rng& rng) const {
    const MamlConfig& c = agent.config();
    const int N = tasks * rollouts;
    TrialBatch b;
    b.resize(N, steps, c.obs_dim, c.act_dim);
    std::vector<float> obs(size_t(N * c.obs_dim), 0.0f), act(size_t(N * c.act_dim));
    agent.begin_trials(N);
    for (int t = 0; t < steps; ++t) {
      agent.act_trials(obs.data(), false, rng, act.data());
      for (int i = 0; i < N; ++i) {
        const int row = i * steps + t;
        double err = 0;
        for (int j = 0; j < c.obs_dim; ++j) b.obs(row, j) = obs[size_t(i * c.obs_dim + j)];
        for (int j = 0; j < c.act_dim; ++j) {
          b.act(row, j) = act[size_t(i * c.act_dim + j)];
          const double goal = (i / rollouts) % 2 == 0 ? 0.5 : -0.5;
          const double a = std::clamp(double(act[size_t(i * c.act_dim + j)]), -1.0, 1.0);
          err += (a - goal) * (a - goal);
          obs[size_t(i * c.obs_dim + j % c.obs_dim)] = float(a);
        }
        b.reward[size_t(row)] = float(-std::sqrt(err));
        b.episode_step[size_t(row)] = t;
        b.episode_end[size_t(row)] = t + 1 == steps;
      }
    }
    for (int i = 0; i < N; ++i) {
      b.steps[size_t(i)] = steps;
      b.task[size_t(i)] = i / rollouts;
    }
    return b;
  }
};

MamlConfig agent_config(MamlAlgo algo) {
  MamlConfig c;
  c.obs_dim = 2;
  c.act_dim = 2;
  c.algo = algo;
  c.hidden = 16;
  c.meta_batch = 3;
  c.rollouts = 4;
  return c;
}

TEST(MamlAgent, EachTaskActsWithItsOwnAdaptedParameters) {
  Rng rng(13);
  MamlAgent agent(agent_config(MamlAlgo::kProMP), rng);
  const FakeTasks fake{3, 4, 10};
  const TrialBatch pre = fake.run(agent, rng);
  EXPECT_THROW(agent.train_trials(pre, rng), std::logic_error) << "no phase adapted yet";
  agent.adapt_trials(pre);
  ASSERT_EQ(agent.phases_processed().size(), 1u);
  ASSERT_EQ(agent.phases_processed()[0].size(), 3u);
  EXPECT_EQ(agent.phases_processed()[0][1].obs.rows(), 4 * 10);
  // Deterministic actions on one observation: trials of a task agree, tasks differ.
  const int N = 12;
  std::vector<float> obs(size_t(N * 2), 0.25f), act(size_t(N * 2));
  agent.begin_trials(N);
  agent.act_trials(obs.data(), true, rng, act.data());
  EXPECT_EQ(act[0], act[2 * 3]);      // trials 0 and 3: task 0
  EXPECT_NE(act[0], act[2 * 4]);      // trial 4: task 1
  EXPECT_EQ(act[2 * 4], act[2 * 7]);  // trials 4 and 7: task 1
}

TEST(MamlAgent, AnIterationLowersTheOuterLossWithinTheTrustRegion) {
  for (MamlAlgo algo : {MamlAlgo::kProMP, MamlAlgo::kEMaml}) {
    Rng rng(14);
    MamlAgent agent(agent_config(algo), rng);
    const FakeTasks fake{3, 4, 10};
    agent.adapt_trials(fake.run(agent, rng));
    const TrainStats s = agent.train_trials(fake.run(agent, rng), rng);
    EXPECT_TRUE(agent.phases_processed().empty());
    EXPECT_LT(s.at("loss_after"), s.at("loss_before"));
    if (algo == MamlAlgo::kEMaml) {
      EXPECT_EQ(s.at("step_accepted"), 1.0);
      EXPECT_LE(s.at("kl_outer"), agent.config().trust_region);
      EXPECT_GT(s.at("kl_outer"), 0.0);
    } else {
      EXPECT_GT(s.at("kl_inner"), 0.0);  // theta moved from the pre-update sampling policy
    }
  }
}

// task_chunk changes the memory the update takes, not the update: one iteration of each algorithm
// with the tasks on one tape, one at a time, and two then one, lands on the same parameters (up to
// float rounding) with the same statistics. E-MAML with 5 conjugate-gradient iterations: on this
// small problem 10 amplify float rounding to 1e-2 in the step, between any two of the layouts
// (the double-precision shares above agree to 1e-12).
TEST(MamlAgent, TasksPerTapeDoNotChangeTheUpdate) {
  for (MamlAlgo algo : {MamlAlgo::kProMP, MamlAlgo::kEMaml}) {
    std::vector<std::vector<nn::Mat>> after;
    std::vector<TrainStats> stats;
    for (int chunk : {0, 1, 2}) {
      Rng rng(18);
      MamlConfig c = agent_config(algo);
      c.task_chunk = chunk;
      c.cg_iters = 5;
      MamlAgent agent(c, rng);
      const FakeTasks fake{3, 4, 10};
      agent.adapt_trials(fake.run(agent, rng));
      stats.push_back(agent.train_trials(fake.run(agent, rng), rng));
      after.emplace_back();
      for (nn::Param<float>* p : agent.net().params()) after.back().push_back(p->value);
    }
    for (size_t run = 1; run < after.size(); ++run) {
      double gap = 0;
      for (size_t k = 0; k < after[0].size(); ++k)
        gap = std::max(gap, double((after[run][k] - after[0][k]).cwiseAbs().maxCoeff()));
      EXPECT_LT(gap, 1e-5) << "chunk run " << run;
      for (const auto& [key, value] : stats[0])
        EXPECT_NEAR(stats[run].at(key), value, 1e-4 * std::max(1.0, std::abs(value))) << key;
    }
    double moved = 0;  // the step itself is not zero
    Rng rng(18);
    MamlAgent fresh(agent_config(algo), rng);
    for (size_t k = 0; k < after[0].size(); ++k)
      moved = std::max(
          moved, double((after[0][k] - fresh.net().params()[k]->value).cwiseAbs().maxCoeff()));
    EXPECT_GT(moved, 1e-4);
  }
}

// The one-env interface the evaluation drives: `rollouts` episodes with theta, then the inner
// step on them, then theta' (and no further step after inner_steps phases).
TEST(MamlAgent, EvaluationAdaptsAfterEachPhaseOfEpisodes) {
  Rng rng(15);
  MamlAgent agent(agent_config(MamlAlgo::kEMaml), rng);
  auto episode = [&](std::vector<float>& first_action) {
    agent.start_trajectory(rng);
    float obs[2] = {0.1f, -0.2f}, a[2];
    for (int t = 0; t < 8; ++t) {
      agent.act(obs, t > 0, rng, a);
      if (t == 1) first_action.assign(a, a + 2);  // a deterministic step
      EXPECT_LE(std::abs(a[0]), 1.0f);
      agent.observe(obs, a, -std::abs(a[0] - 0.3f), obs, false, rng);
    }
    agent.infer_posterior_from_online_context();
  };
  agent.reset_belief();
  std::vector<float> before, after, later;
  for (int e = 0; e < 4; ++e) episode(before);
  episode(after);
  EXPECT_NE(before, after);  // adapted after the 4th episode
  for (int e = 0; e < 4; ++e) episode(later);
  std::vector<float> again;
  episode(again);
  EXPECT_EQ(again, after);  // one inner step only
  agent.reset_belief();     // back to theta
  std::vector<float> fresh;
  episode(fresh);
  EXPECT_EQ(fresh, before);
}

TEST(MamlAgent, SaveLoadRestoresTheAgent) {
  Rng rng(16);
  MamlAgent a(agent_config(MamlAlgo::kProMP), rng), b(agent_config(MamlAlgo::kProMP), rng);
  const FakeTasks fake{3, 4, 6};
  a.adapt_trials(fake.run(a, rng));
  a.train_trials(fake.run(a, rng), rng);
  BinaryWriter w;
  a.save(w);
  BinaryReader r(w.bytes().data(), w.bytes().size(), "test");
  b.load(r);
  for (size_t k = 0; k < a.net().params().size(); ++k)
    EXPECT_EQ(a.net().params()[k]->value, b.net().params()[k]->value);
  BinaryWriter w2;
  b.save(w2);
  EXPECT_EQ(w.bytes(), w2.bytes());
}

}  // namespace
}  // namespace ocean
