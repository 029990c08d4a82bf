// Replay buffer: trajectory bookkeeping, ring overwrite, sampling layouts (transitions, context
// rows, whole trajectories padded after an early end), checkpoint round trip.
#include "agents/replay_buffer.h"

#include <gtest/gtest.h>

#include <algorithm>

namespace ocean {
namespace {

// Adds a trajectory of `n` transitions whose obs are (id, t) and rewards id * 100 + t.
void add_trajectory(ReplayBuffer& b, int id, int n) {
  for (int t = 0; t < n; ++t) {
    const float obs[2] = {float(id), float(t)}, next[2] = {float(id), float(t + 1)};
    const float act[1] = {0.5f * t};
    b.add(obs, act, float(id * 100 + t), next, t == n - 1, t == n - 1);
  }
}

TEST(ReplayBuffer, KeepsWholeTrajectoriesInOrder) {
  ReplayBuffer b(2, 1, 100);
  add_trajectory(b, 1, 5);
  add_trajectory(b, 2, 3);
  ASSERT_EQ(b.size(), 8u);
  ASSERT_EQ(b.num_trajectories(), 2u);
  EXPECT_EQ(b.trajectories()[1].start, 5u);
  EXPECT_EQ(b.trajectories()[1].length, 3u);
  TransitionBatch out;
  out.resize(3, 2, 1);
  for (size_t k = 0; k < 3; ++k) b.copy_transition(5 + k, out, int(k));
  EXPECT_EQ(out.obs(2, 1), 2.f);
  EXPECT_EQ(out.next_obs(2, 1), 3.f);
  EXPECT_EQ(out.reward(1, 0), 201.f);
  EXPECT_EQ(out.terminal(2, 0), 1.f);
  EXPECT_EQ(out.terminal(1, 0), 0.f);
}

TEST(ReplayBuffer, RingDropsTheOverwrittenTrajectory) {
  ReplayBuffer b(2, 1, 10);
  add_trajectory(b, 1, 4);
  add_trajectory(b, 2, 4);
  add_trajectory(b, 3, 4);  // wraps: overwrites the first two transitions of trajectory 1
  EXPECT_EQ(b.size(), 10u);
  ASSERT_EQ(b.num_trajectories(), 2u);
  EXPECT_EQ(b.trajectories()[0].start, 4u);
  EXPECT_EQ(b.trajectories()[1].start, 8u);
  b.clear();
  EXPECT_EQ(b.size(), 0u);
  EXPECT_EQ(b.num_trajectories(), 0u);
}

TEST(ReplayBuffer, ContextRowsAndRecentContext) {
  ReplayBuffer b(2, 1, 100);
  add_trajectory(b, 7, 6);
  nn::Mat ctx(2, b.context_dim(true));
  ASSERT_EQ(ctx.cols(), 6);
  b.recent_context(2, true, ctx, 0);
  // Last two transitions, oldest first: [obs(2), act(1), reward, next_obs(2)].
  EXPECT_EQ(ctx(0, 1), 4.f);
  EXPECT_EQ(ctx(0, 2), 2.f);
  EXPECT_EQ(ctx(0, 3), 704.f);
  EXPECT_EQ(ctx(1, 5), 6.f);
  nn::Mat wide(4, b.context_dim(false));
  Rng rng(1);
  b.sample_context(rng, 4, false, wide, 0);
  for (int r = 0; r < 4; ++r) EXPECT_EQ(wide(r, 3), 700.f + wide(r, 1));
  EXPECT_THROW(b.sample_context(rng, 1, true, wide, 0), std::invalid_argument);
}

TEST(ReplayBuffer, WholeTrajectoriesInOrderWithPaddingAfterAnEarlyEnd) {
  ReplayBuffer b(2, 1, 100);
  add_trajectory(b, 1, 5);
  add_trajectory(b, 2, 3);  // ended early
  TransitionBatch out;
  out.resize(40, 2, 1);
  int lengths[8];
  Rng rng(4);
  b.sample_trajectories(rng, 8, 5, out, 0, lengths);
  int short_ones = 0;
  for (int k = 0; k < 8; ++k) {
    const float id = out.obs(k * 5, 0);
    ASSERT_EQ(lengths[k], id == 1.f ? 5 : 3);
    short_ones += lengths[k] == 3;
    for (int t = 0; t < 5; ++t) {  // in order; the short one repeats its last (terminal) step
      const int step = std::min(t, lengths[k] - 1);
      EXPECT_EQ(out.obs(k * 5 + t, 0), id);
      EXPECT_EQ(out.obs(k * 5 + t, 1), float(step));
      EXPECT_EQ(out.terminal(k * 5 + t, 0), step == lengths[k] - 1 ? 1.f : 0.f);
    }
  }
  EXPECT_GT(short_ones, 0);
  EXPECT_LT(short_ones, 8);
  EXPECT_THROW(b.sample_trajectories(rng, 1, 4, out, 0, lengths), std::logic_error);  // 5 > 4

  ReplayBuffer ring(2, 1, 10);
  add_trajectory(ring, 1, 6);
  add_trajectory(ring, 2, 3);  // transitions 6..8
  add_trajectory(ring, 3, 3);  // wraps: 9, 0, 1 (drops trajectory 1)
  ASSERT_EQ(ring.num_trajectories(), 2u);
  for (int draw = 0; draw < 8; ++draw) {
    ring.sample_trajectories(rng, 1, 5, out, 0, lengths);
    ASSERT_EQ(lengths[0], 3);
    for (int t = 0; t < 5; ++t) EXPECT_EQ(out.obs(t, 1), float(std::min(t, 2)));
  }
}

TEST(ReplayBuffer, SamplesAreUniformOverStoredTransitions) {
  ReplayBuffer b(2, 1, 100);
  add_trajectory(b, 0, 10);
  TransitionBatch out;
  out.resize(20000, 2, 1);
  Rng rng(3);
  b.sample(rng, 20000, out, 0);
  std::vector<int> counts(10, 0);
  for (int r = 0; r < 20000; ++r) ++counts[int(out.obs(r, 1))];
  for (int c : counts) EXPECT_NEAR(c, 2000, 4 * std::sqrt(2000 * 0.9));  // 4 sigma
}

// OCEAN's RL rows: per trajectory, `per` steps uniform over its valid steps, never padding.
TEST(ReplayBuffer, ValidStepsAreDrawnUniformlyAndNeverFromPadding) {
  const int L = 8, per = 6000;
  const std::vector<int> lengths = {8, 3};  // the second trajectory fell after 3 steps
  std::vector<int> index(size_t(2 * per));
  Rng rng(4);
  sample_valid_steps(rng, lengths, L, 16, per, index.data());
  for (int k = 0; k < 2; ++k) {
    std::vector<int> counts(size_t(L), 0);
    for (int m = 0; m < per; ++m) {
      const int r = index[size_t(k * per + m)] - 16 - k * L;  // step within trajectory k
      ASSERT_GE(r, 0);
      ASSERT_LT(r, lengths[size_t(k)]) << "trajectory " << k << " drew padding";
      ++counts[size_t(r)];
    }
    const double p = 1.0 / lengths[size_t(k)], mean = per * p;
    for (int s = 0; s < lengths[size_t(k)]; ++s)  // 4 sigma
      EXPECT_NEAR(counts[size_t(s)], mean, 4 * std::sqrt(mean * (1 - p))) << k << " " << s;
  }
  const std::vector<int> bad = {9};
  EXPECT_THROW(sample_valid_steps(rng, bad, L, 0, 1, index.data()), std::logic_error);
}

TEST(ReplayBuffer, CheckpointRoundTripAndTruncation) {
  ReplayBuffer a(2, 1, 10), b(2, 1, 10);
  add_trajectory(a, 1, 4);
  add_trajectory(a, 2, 7);
  BinaryWriter w;
  a.save(w);
  BinaryReader r(w.bytes().data(), w.bytes().size(), "ckpt");
  b.load(r);
  EXPECT_TRUE(r.done());
  EXPECT_EQ(b.size(), a.size());
  EXPECT_EQ(b.num_trajectories(), a.num_trajectories());
  nn::Mat ca(3, 4), cb(3, 4);
  a.recent_context(3, false, ca, 0);
  b.recent_context(3, false, cb, 0);
  EXPECT_EQ(ca, cb);
  BinaryReader cut(w.bytes().data(), w.bytes().size() - 8, "ckpt");
  ReplayBuffer c(2, 1, 10);
  try {
    c.load(cut);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("truncated"), std::string::npos) << e.what();
  }
  EXPECT_EQ(c.size(), 0u);  // nothing partially loaded
}

}  // namespace
}  // namespace ocean
