// The global encoder: belief from context, reset to the prior, online context equal to the same
// rows given at once, and the context-width error.
#include "ocean/global_encoder.h"

#include <gtest/gtest.h>

namespace ocean {
namespace {

GlobalEncoder make(Rng& rng) {
  return GlobalEncoder(LatentSpace::from_json(
                           nlohmann::json::parse(R"([{"family":"dirichlet","groups":2,"dim":3}])")),
                       Product::kWeighted, 5, 16, 2, 3e-4, rng);
}

TEST(GlobalEncoder, OnlineContextEqualsTheSameRowsAtOnce) {
  Rng init(1);
  GlobalEncoder enc = make(init);
  const nn::Mat prior = enc.belief().blocks[0].a;
  EXPECT_TRUE((prior.array() == 0.7f).all());  // Dir(alpha0 = 0.7)
  Rng data(2);
  nn::Mat context(6, 5);
  for (Eigen::Index i = 0; i < context.size(); ++i) context.data()[i] = float(data.uniform(-1, 1));
  enc.infer(context);
  const nn::Mat at_once = enc.belief().blocks[0].a;
  EXPECT_NE(at_once, prior);
  enc.reset();
  EXPECT_EQ(enc.belief().blocks[0].a, prior);
  for (Eigen::Index r = 0; r < context.rows(); ++r) enc.observe(&context(r, 0));
  enc.infer_online();
  EXPECT_EQ(enc.belief().blocks[0].a, at_once);
  EXPECT_THROW(enc.infer(nn::Mat::Zero(2, 4)), std::invalid_argument);
}

TEST(GlobalEncoder, ContextRowLayout) {
  const float obs[2] = {1, 2}, act[1] = {3}, next[2] = {4, 5};
  float row[6];
  ASSERT_EQ(context_width(2, 1, true), 6);
  write_context_row(obs, act, 9.f, next, 2, 1, true, row);
  const float expect[6] = {1, 2, 3, 9, 4, 5};
  for (int i = 0; i < 6; ++i) EXPECT_EQ(row[i], expect[i]);
}

}  // namespace
}  // namespace ocean
