#include "baselines/rl2_agent.h"

#include <gtest/gtest.h>

#include <cmath>

#include "agents/nn/gradcheck.h"

namespace ocean {
namespace {

constexpr int kObs = 2, kAct = 2, kIn = kObs + kAct + 2;

Rl2Config small(Rl2Cell cell, Rl2Baseline baseline) {
  Rl2Config c;
  c.obs_dim = kObs;
  c.act_dim = kAct;
  c.hidden = 5;
  c.cell = cell;
  c.baseline = baseline;
  c.init_std = 0.7;
  c.entropy = 0.01;
  return c;
}

// Two trials of two 3-step episodes (the second trial's last step is padding), inputs carrying
// the previous action, reward and the done flag at the episode boundary; old log-probabilities
// near the current ones (ratios inside the clip range) or far from them (clipped).
PpoInputs<double> two_episode_trials(Rl2Net<double>& net, Rng& rng) {
  PpoInputs<double> in;
  in.M = 2;
  in.Lm = 6;
  const int R = in.M * in.Lm;
  in.x.setZero(R, kIn);
  in.act.resize(R, kAct);
  in.adv.resize(R, 1);
  in.ret.resize(R, 1);
  in.mask.setOnes(R, 1);
  in.mask(5 * 2 + 1, 0) = 0;
  for (int i = 0; i < R; ++i) {
    for (int j = 0; j < kAct; ++j) in.act(i, j) = rng.normal();
    in.adv(i, 0) = rng.normal();
    in.ret(i, 0) = rng.normal();
  }
  for (int t = 0; t < in.Lm; ++t)
    for (int m = 0; m < in.M; ++m) {
      const int r = t * in.M + m;
      for (int j = 0; j < kObs; ++j) in.x(r, j) = rng.uniform(-1, 1);
      if (t > 0) {
        for (int j = 0; j < kAct; ++j) in.x(r, kObs + j) = in.act(r - in.M, j);
        in.x(r, kObs + kAct) = rng.normal();
        in.x(r, kObs + kAct + 1) = t == 3 ? 1 : 0;  // step 2 ended episode 0
      }
    }
  nn::Tape<double> tape;
  nn::Var mean = rl2_sequence(tape, net, false, tape.input(in.x), in.M, in.Lm, 0);
  const nn::Matrix<double> lp =
      tape.value(rl2_log_prob(tape, mean, tape.input(in.act), rl2_log_std(tape, net)));
  in.old_logp.resize(R, 1);
  for (int i = 0; i < R; ++i) in.old_logp(i, 0) = lp(i, 0) + (i % 3 == 0 ? 0.7 : 0.05);
  return in;
}

// The gradient of the PPO loss through the recurrent cell over a two-episode trial, against
// central differences, for the GRU and the LSTM, with the recurrent value function.
TEST(Rl2Loss, GradientMatchesFiniteDifferences) {
  for (Rl2Cell cell : {Rl2Cell::kGru, Rl2Cell::kLstm}) {
    for (Rl2Baseline baseline : {Rl2Baseline::kLinear, Rl2Baseline::kRecurrent}) {
      const Rl2Config config = small(cell, baseline);
      Rng rng(3);
      Rl2Net<double> net(config, rng);
      const PpoInputs<double> in = two_episode_trials(net, rng);
      TrainStats stats;
      {
        nn::Tape<double> tape;
        rl2_ppo_loss(tape, net, config, in, &stats);
      }
      EXPECT_GT(stats["clip_fraction"], 0.1);  // some ratios are clipped, some are not
      EXPECT_LT(stats["clip_fraction"], 0.9);
      const double err = nn::gradient_error(net.params(), [&](nn::Tape<double>& tape) {
        return rl2_ppo_loss(tape, net, config, in);
      });
      EXPECT_LT(err, 1e-6) << "cell " << int(cell) << " baseline " << int(baseline);
    }
  }
}

// Truncated BPTT cuts the gradient: the loss is the same, its gradient is not.
TEST(Rl2Loss, TruncatedBpttChangesOnlyTheGradient) {
  Rl2Config config = small(Rl2Cell::kGru, Rl2Baseline::kLinear);
  Rng rng(4);
  Rl2Net<double> net(config, rng);
  const PpoInputs<double> in = two_episode_trials(net, rng);
  auto grad = [&](int bptt, double& loss) {
    config.bptt = bptt;
    for (auto* p : net.params()) p->zero_grad();
    nn::Tape<double> tape;
    nn::Var l = rl2_ppo_loss(tape, net, config, in);
    loss = tape.scalar(l);
    tape.backward(l);
    return net.params()[0]->grad;  // the cell's input weights
  };
  double full_loss, cut_loss;
  const nn::Matrix<double> full = grad(0, full_loss), cut = grad(2, cut_loss);
  EXPECT_DOUBLE_EQ(full_loss, cut_loss);
  EXPECT_GT((full - cut).norm(), 1e-6 * full.norm());
}

// The hidden state is zero exactly at a trial's start and carried across an episode's end:
// the action after an episode boundary differs from a fresh trial's on the same input, and a
// new trial reproduces the first trial's actions.
TEST(Rl2Agent, HiddenStateResetAtTrialStartsOnly) {
  Rng init(5);
  Rl2Agent agent(small(Rl2Cell::kGru, Rl2Baseline::kLinear), init);
  Rng rng(6);
  const float obs[2 * kObs] = {0.3f, -0.2f, 0.3f, -0.2f};
  float a[2 * kAct], first[2 * kAct];
  agent.begin_trials(2);
  EXPECT_EQ(agent.hidden_state().norm(), 0.0f);
  agent.act_trials(obs, true, rng, first);
  EXPECT_GT(agent.hidden_state().norm(), 0.0f);
  const float r[2] = {1.0f, 1.0f};
  const uint8_t end[2] = {1, 1};
  agent.observe_trials(r, end);  // both rows end an episode; the trial goes on
  const nn::Mat h = agent.hidden_state();
  agent.act_trials(obs, true, rng, a);
  EXPECT_NE(a[0], first[0]);  // the carried state (and the previous inputs) change the action
  agent.begin_trials(2);      // a new trial
  EXPECT_EQ(agent.hidden_state().norm(), 0.0f);
  agent.act_trials(obs, true, rng, a);
  for (int j = 0; j < 2 * kAct; ++j) EXPECT_EQ(a[j], first[j]);
  // The one-env interface: start_trajectory keeps the state, reset_belief zeroes it.
  agent.reset_belief();
  agent.start_trajectory(rng);
  agent.act(obs, true, rng, a);
  const nn::Mat h1 = agent.hidden_state();
  agent.observe(obs, a, 1.0f, obs, false, rng);
  agent.start_trajectory(rng);
  EXPECT_EQ((agent.hidden_state() - h1).norm(), 0.0f);
  agent.reset_belief();
  EXPECT_EQ(agent.hidden_state().norm(), 0.0f);
  (void)h;
}

// The update replays each trial exactly as it was lived: the policy means on the prepared
// inputs (hidden state from zero at the trial start, carried over the episode boundary, the
// previous action, reward and done as inputs) equal the deterministic actions taken. At an
// episode's first step inside the trial those inputs are zeros (the references' reset
// observation), or the last episode's action and reward with done 1.
TEST(Rl2Agent, TrainingReplaysTheTrialsAsCollected) {
  for (const bool zeros : {true, false})
    for (Rl2Cell cell : {Rl2Cell::kGru, Rl2Cell::kLstm}) {
      Rng init(7);
      Rl2Config config = small(cell, Rl2Baseline::kLinear);
      config.zero_boundary_input = zeros;
      Rl2Agent agent(config, init);
      Rng rng(8);
      const int N = 3, E = 2, T = 4, L = E * T;
      TrialBatch b;
      b.resize(N, L, kObs, kAct);
      agent.begin_trials(N);
      std::vector<float> obs(N * kObs), act(N * kAct), rew(N);
      std::vector<uint8_t> end(N);
      for (int s = 0; s < L; ++s) {
        for (float& o : obs) o = float(rng.uniform(-1, 1));
        agent.act_trials(obs.data(), true, rng, act.data());
        for (int n = 0; n < N; ++n) {
          const int r = n * L + s;
          for (int j = 0; j < kObs; ++j) b.obs(r, j) = obs[size_t(n * kObs + j)];
          for (int j = 0; j < kAct; ++j) b.act(r, j) = act[size_t(n * kAct + j)];
          rew[size_t(n)] = b.reward[size_t(r)] = float(rng.normal());
          end[size_t(n)] = b.episode_end[size_t(r)] = (s % T) == T - 1;
          b.episode_step[size_t(r)] = s % T;
          b.steps[size_t(n)] = s + 1;
        }
        agent.observe_trials(rew.data(), end.data());
      }
      agent.prepare(b);
      PpoInputs<float> mb;
      const std::vector<int> idx = {2, 0, 1};
      agent.minibatch(idx, mb);
      nn::Tape<float> tape;
      const nn::Mat mean =
          tape.value(rl2_sequence(tape, agent.net(), false, tape.input(mb.x), mb.M, mb.Lm, 0));
      for (int t = 0; t < L; ++t)
        for (int m = 0; m < N; ++m)
          for (int j = 0; j < kAct; ++j)
            EXPECT_NEAR(mean(t * N + m, j), b.act(idx[size_t(m)] * L + t, j), 1e-5)
                << "cell " << int(cell) << " step " << t << " zeros " << zeros;
      // Step T opens the second episode: previous action, reward and done.
      const auto boundary = mb.x.row(T * N + 1).segment(kObs, kAct + 2);
      if (zeros) {
        EXPECT_EQ(boundary.norm(), 0.0f);
      } else {
        EXPECT_EQ(boundary(kAct + 1), 1.0f);
        EXPECT_EQ(boundary(0), b.act(0 * L + T - 1, 0));
      }
    }
}

// RL2's LSTM starts with forget-gate bias 1 (ProMP's TensorFlow LSTMCell, forget_bias 1.0).
TEST(Rl2Agent, LstmForgetGateBiasStartsAtOne) {
  Rng init(3);
  Rl2Agent agent(small(Rl2Cell::kLstm, Rl2Baseline::kRecurrent), init);
  nn::ParamList<float> p;
  agent.net().lstm.params(p);  // weight_ih, bias_ih, weight_hh, bias_hh; gates i, f, g, o
  const int H = 5;
  for (int j = 0; j < H; ++j) {
    EXPECT_EQ(p[1]->value(0, H + j) + p[3]->value(0, H + j), 1.0f);
    EXPECT_NE(p[1]->value(0, j), 1.0f);  // the other gates keep their draws
  }
}

// Trial credit gives episode-0 actions credit for episode-1 rewards; episode credit does not.
TEST(Rl2Agent, EpisodeCreditDiffersFromTrialCreditOnlyBeforeTheBoundary) {
  for (Rl2Credit credit : {Rl2Credit::kTrial, Rl2Credit::kEpisode}) {
    Rl2Config c = small(Rl2Cell::kGru, Rl2Baseline::kRecurrent);
    c.credit = credit;
    c.gae_lambda = 1.0;
    Rng init(9);
    Rl2Agent agent(c, init);
    TrialBatch b;
    b.resize(1, 4, kObs, kAct);
    b.steps[0] = 4;
    b.episode_end = {0, 1, 0, 1};
    b.episode_step = {0, 1, 0, 1};
    b.reward = {0, 0, 0, 1};
    b.obs.setZero();
    b.act.setZero();
    agent.prepare(b);
    const float late = float(c.gamma * c.gamma);
    if (credit == Rl2Credit::kTrial)
      EXPECT_FLOAT_EQ(agent.returns()[1], late);
    else
      EXPECT_FLOAT_EQ(agent.returns()[1], 0.0f);
    EXPECT_FLOAT_EQ(agent.returns()[2], float(c.gamma));
  }
}

// A non-finite loss (here from a NaN reward) throws, naming the loss, before any parameter moves.
TEST(Rl2Agent, NonFiniteLossThrowsBeforeAnyStep) {
  Rng init(10);
  Rl2Agent agent(small(Rl2Cell::kGru, Rl2Baseline::kRecurrent), init);
  TrialBatch b;
  b.resize(2, 3, kObs, kAct);
  b.steps = {3, 2};
  b.episode_end = {0, 0, 1, 0, 1, 0};
  b.episode_step = {0, 1, 2, 0, 1, 0};
  b.obs.setConstant(0.1f);
  b.act.setConstant(0.2f);
  b.reward = {0, std::nanf(""), 1, 0, 1, 0};
  const nn::Mat before = agent.net().params()[0]->value;
  Rng rng(11);
  try {
    agent.train_trials(b, rng);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("non-finite rl2 PPO loss"), std::string::npos) << e.what();
  }
  EXPECT_EQ((agent.net().params()[0]->value - before).norm(), 0.0f);
}

}  // namespace
}  // namespace ocean
