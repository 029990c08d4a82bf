#include "baselines/advantage.h"

#include <gtest/gtest.h>

namespace ocean {
namespace {

// GAE(lambda) against a hand-computed example: 3 steps, gamma 0.5, lambda 0.5, no cut inside.
TEST(Gae, MatchesHandComputedExample) {
  const std::vector<float> r = {1, 2, 4}, v = {0.5f, 1.0f, 2.0f};
  const std::vector<uint8_t> cut = {0, 0, 0};
  std::vector<float> a(3), ret(3);
  discounted_gae(r, v, cut, 0.5, 0.5, a, ret);
  // deltas: d2 = 4 - 2 = 2; d1 = 2 + 0.5 * 2 - 1 = 2; d0 = 1 + 0.5 * 1 - 0.5 = 1.
  // A2 = 2; A1 = 2 + 0.25 * 2 = 2.5; A0 = 1 + 0.25 * 2.5 = 1.625.
  EXPECT_FLOAT_EQ(a[2], 2.0f);
  EXPECT_FLOAT_EQ(a[1], 2.5f);
  EXPECT_FLOAT_EQ(a[0], 1.625f);
  // returns: 4; 2 + 0.5 * 4 = 4; 1 + 0.5 * 4 = 3.
  EXPECT_FLOAT_EQ(ret[2], 4.0f);
  EXPECT_FLOAT_EQ(ret[1], 4.0f);
  EXPECT_FLOAT_EQ(ret[0], 3.0f);
}

// A trial of two 2-step episodes with reward only at the very end: trial credit carries it back
// into episode 0; per-episode credit (ProMP) stops at the boundary, and episode 1 is the same.
TEST(Gae, EpisodeCreditStopsAtEpisodeEndsTrialCreditDoesNot) {
  const std::vector<float> r = {0, 0, 0, 1}, v = {0, 0, 0, 0};
  const std::vector<uint8_t> trial = {0, 0, 0, 0}, episode = {0, 1, 0, 0};
  std::vector<float> at(4), rt(4), ae(4), re(4);
  discounted_gae(r, v, trial, 0.9, 1.0, at, rt);
  discounted_gae(r, v, episode, 0.9, 1.0, ae, re);
  EXPECT_FLOAT_EQ(rt[0], 0.9f * 0.9f * 0.9f);
  EXPECT_FLOAT_EQ(at[1], 0.9f * 0.9f);
  EXPECT_FLOAT_EQ(re[0], 0.0f);
  EXPECT_FLOAT_EQ(ae[1], 0.0f);
  for (int k = 2; k < 4; ++k) {
    EXPECT_FLOAT_EQ(ae[size_t(k)], at[size_t(k)]);
    EXPECT_FLOAT_EQ(re[size_t(k)], rt[size_t(k)]);
  }
  // With a value after the boundary, episode credit does not bootstrap from it.
  const std::vector<float> v2 = {0, 0, 5, 0};
  discounted_gae(r, v2, episode, 0.9, 0.0, ae, re);
  EXPECT_FLOAT_EQ(ae[1], 0.0f);
  discounted_gae(r, v2, trial, 0.9, 0.0, at, rt);
  EXPECT_FLOAT_EQ(at[1], 0.9f * 5.0f);
}

// The baseline reproduces targets that are exactly a combination of its features, and clips
// inputs at +-10.
TEST(LinearFeatureBaseline, FitsItsOwnFeatureSpaceAndClips) {
  nn::Mat x(40, 2);
  std::vector<int> t(40), rows(40);
  std::vector<float> y(40), out(40);
  for (int i = 0; i < 40; ++i) {
    x(i, 0) = float(i % 7) - 3;
    x(i, 1) = float((i * 3) % 5) * 0.5f;
    t[size_t(i)] = i;
    rows[size_t(i)] = i;
    const double s = i / 100.0;
    y[size_t(i)] = float(1.5 * x(i, 0) - 0.5 * x(i, 1) * x(i, 1) + 2 * s - 3 * s * s + 0.7);
  }
  LinearFeatureBaseline b;
  b.fit(x, t, y, rows);
  b.predict(x, t, rows, out);
  for (int i = 0; i < 40; ++i) EXPECT_NEAR(out[size_t(i)], y[size_t(i)], 2e-3) << i;
  ASSERT_EQ(b.coefficients().size(), 8u);  // 2 + 2 + 3 + 1 features
  nn::Mat far(1, 2);
  far << 1000, 0;
  nn::Mat ten(1, 2);
  ten << 10, 0;
  std::vector<int> t0 = {0}, r0 = {0};
  std::vector<float> a(1), c(1);
  b.predict(far, t0, r0, a);
  b.predict(ten, t0, r0, c);
  EXPECT_FLOAT_EQ(a[0], c[0]);
}

}  // namespace
}  // namespace ocean
