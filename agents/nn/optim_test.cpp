// Adam against hand-computed values, gradient clipping, Polyak averaging.
#include "agents/nn/optim.h"

#include <gtest/gtest.h>

#include <cmath>

namespace ocean::nn {
namespace {

TEST(Adam, TwoStepsMatchHandComputedValues) {
  Param<double> p;
  p.name = "p";
  p.value = Matrix<double>{{1.0, -2.0}};
  Adam<double> adam({&p}, {.lr = 0.1, .beta1 = 0.9, .beta2 = 0.999, .eps = 1e-8});
  // Step 1, g = (0.5, -1): m = 0.1 g, v = 0.001 g^2; m^ = g, v^ = g^2; update = lr * sign(g).
  p.grad = Matrix<double>{{0.5, -1.0}};
  adam.step();
  const double s1a = 0.5 / (0.5 + 1e-8), s1b = 1.0 / (1.0 + 1e-8);
  EXPECT_NEAR(p.value(0, 0), 1.0 - 0.1 * s1a, 1e-15);
  EXPECT_NEAR(p.value(0, 1), -2.0 + 0.1 * s1b, 1e-15);
  // Step 2, g = (0.25, 2): m = 0.9 m1 + 0.1 g, v = 0.999 v1 + 0.001 g^2, corrections 1-b^2.
  const Matrix<double> before = p.value;
  p.grad = Matrix<double>{{0.25, 2.0}};
  adam.step();
  const double g1[] = {0.5, -1.0}, g2[] = {0.25, 2.0};
  for (int j = 0; j < 2; ++j) {
    const double m = 0.9 * (0.1 * g1[j]) + 0.1 * g2[j];
    const double v = 0.999 * (0.001 * g1[j] * g1[j]) + 0.001 * g2[j] * g2[j];
    const double mh = m / (1 - 0.81), vh = v / (1 - 0.999 * 0.999);
    EXPECT_NEAR(p.value(0, j), before(0, j) - 0.1 * mh / (std::sqrt(vh) + 1e-8), 1e-14);
  }
  EXPECT_EQ(adam.steps(), 2);
}

TEST(Adam, FloatFollowsDouble) {
  Param<float> pf;
  Param<double> pd;
  pf.value = Matrix<float>{{0.3f, 0.7f}};
  pd.value = pf.value.cast<double>();
  Adam<float> af({&pf}, {});
  Adam<double> ad({&pd}, {});
  for (int k = 0; k < 10; ++k) {
    pf.grad = (pf.value.array() - 1.f).matrix();
    pd.grad = (pd.value.array() - 1.0).matrix();
    af.step();
    ad.step();
  }
  EXPECT_LT((pf.value.cast<double>() - pd.value).cwiseAbs().maxCoeff(), 1e-6);
}

TEST(ClipGradNorm, ScalesToTheMaximumNorm) {
  Param<double> a, b;
  a.value = a.grad = Matrix<double>{{3.0}};
  b.value = b.grad = Matrix<double>{{4.0}};
  EXPECT_DOUBLE_EQ(clip_grad_norm<double>({&a, &b}, 10.0), 5.0);  // below: unchanged
  EXPECT_DOUBLE_EQ(a.grad(0, 0), 3.0);
  EXPECT_DOUBLE_EQ(clip_grad_norm<double>({&a, &b}, 1.0), 5.0);
  EXPECT_NEAR(std::hypot(a.grad(0, 0), b.grad(0, 0)), 1.0, 1e-6);
  EXPECT_NEAR(a.grad(0, 0) / b.grad(0, 0), 0.75, 1e-12);
}

TEST(Polyak, MovesTargetTowardsSource) {
  Param<double> s, t;
  s.value = Matrix<double>{{1.0, 2.0}};
  t.value = Matrix<double>{{0.0, 4.0}};
  polyak_update<double>({&s}, {&t}, 0.005);
  EXPECT_DOUBLE_EQ(t.value(0, 0), 0.005);
  EXPECT_DOUBLE_EQ(t.value(0, 1), 0.005 * 2 + 0.995 * 4);
  copy_values<double>({&s}, {&t});
  EXPECT_EQ(t.value, s.value);
  EXPECT_THROW(polyak_update<double>({&s}, {}, 0.5), std::invalid_argument);
}

}  // namespace
}  // namespace ocean::nn
