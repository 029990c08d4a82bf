// The local encoder: causal latent entries, both encoder kinds and input modes, finite KLs.
#include "ocean/local_encoder.h"

#include <gtest/gtest.h>

namespace ocean {
namespace {

LocalEncoderConfig config(LocalEncoderKind kind) {
  LocalEncoderConfig c;
  c.kind = kind;
  c.latent = LatentSpace::from_json(
      nlohmann::json::parse(R"([{"family":"categorical","groups":2,"dim":3}])"));
  c.hidden = 8;
  c.temporal_resolution = 1;
  c.transition_dim = 3;
  return c;
}

std::vector<nn::Mat> random_inputs(int steps, int n, int width, uint64_t seed) {
  Rng rng(seed);
  std::vector<nn::Mat> xs(size_t(steps), nn::Mat(n, width));
  for (nn::Mat& x : xs)
    for (Eigen::Index i = 0; i < x.size(); ++i) x.data()[i] = float(rng.uniform(-1, 1));
  return xs;
}

nn::Mat entries(LocalEncoder& enc, const std::vector<nn::Mat>& xs, nn::Mat* kl = nullptr) {
  nn::Tape<float> t;
  std::vector<nn::Var> in;
  for (const nn::Mat& x : xs) in.push_back(t.input(x));
  Rng rng(7);  // the same noise for every call
  const LocalEncoder::Run r = enc.run(t, t.concat_rows(in), int(xs.size()), rng);
  if (kl) *kl = t.value(r.kl);
  return t.value(r.entries);
}

TEST(LocalEncoder, EntriesAreCausal) {
  for (LocalEncoderKind kind : {LocalEncoderKind::kVrnn, LocalEncoderKind::kLstm}) {
    Rng init(1);
    LocalEncoder enc(config(kind), init);
    std::vector<nn::Mat> xs = random_inputs(5, 2, 3, 2);
    nn::Mat kl;
    const nn::Mat a = entries(enc, xs, &kl);
    ASSERT_EQ(a.rows(), 6 * 2);
    EXPECT_EQ(kl.rows(), 2);
    EXPECT_TRUE(kl.allFinite());
    EXPECT_GE(kl.minCoeff(), -1e-5f);
    xs[3].array() += 0.5f;  // change input c_3: entries 0..3 must not move, entry 4 must
    const nn::Mat b = entries(enc, xs);
    EXPECT_EQ(a.topRows(4 * 2), b.topRows(4 * 2));
    EXPECT_GT((a.middleRows(4 * 2, 2) - b.middleRows(4 * 2, 2)).cwiseAbs().maxCoeff(), 0.f);
  }
}

TEST(LocalEncoder, BlockInputAndOnlineSteps) {
  LocalEncoderConfig c = config(LocalEncoderKind::kVrnn);
  c.temporal_resolution = 4;
  c.input = TrInput::kBlock;
  Rng init(3);
  LocalEncoder enc(c, init);
  EXPECT_EQ(enc.input_dim(), 12);
  Rng rng(4);
  enc.reset(rng);
  const nn::Mat z0 = enc.z();
  EXPECT_EQ(z0.cols(), 6);
  const std::vector<nn::Mat> xs = random_inputs(1, 1, 12, 5);
  enc.step(xs[0].data(), rng);
  EXPECT_NE(enc.z(), z0);
  EXPECT_NEAR(enc.z().leftCols(3).sum(), 1.f, 1e-5f);  // a point on each group's simplex
  EXPECT_THROW(entries(enc, random_inputs(2, 1, 3, 6)), std::invalid_argument);  // wrong width
}

}  // namespace
}  // namespace ocean
