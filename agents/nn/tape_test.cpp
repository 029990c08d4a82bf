// Finite-difference checks of every tape operation (double precision), shape errors, and the
// detached branch; then the recorded backward (gradients()): its values against backward()'s,
// its second and third derivatives against central differences, and the Hessian-vector product.
#include "agents/nn/tape.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <span>
#include <stdexcept>
#include <vector>

#include "agents/nn/gradcheck.h"
#include "agents/nn/layers.h"
#include "agents/nn/rng.h"

namespace ocean::nn {
namespace {

using M = Matrix<double>;
using TapeD = Tape<double>;
constexpr double kTol = 1e-6;  // central differences with eps 1e-6 in double: error ~1e-9

Param<double> make(const std::string& name, int r, int c, double lo, double hi, Rng& rng) {
  Param<double> p;
  p.name = name;
  p.value.resize(r, c);
  fill_uniform<double>(p.value, lo, hi, rng);
  return p;
}

// Reduces any node to a scalar with fixed random weights, so every entry's gradient differs.
Var weigh(TapeD& t, Var v, uint64_t seed = 99) {
  Rng rng(seed);
  M w(t.value(v).rows(), t.value(v).cols());
  fill_uniform<double>(w, -1.0, 1.0, rng);
  return t.sum(t.mul(v, t.input(w)));
}

// d/dv of the recorded gradient weighed by fixed random weights: differentiating it again checks
// the recorded backward of f (applied twice, the backward of the recorded backward).
Var weighed_gradient(TapeD& t, Var f, Var v, uint64_t seed) {
  return weigh(t, t.gradients(f, std::span<const Var>(&v, 1))[0], seed);
}

// Largest entry-wise gap between the recorded gradient of f(x) and backward()'s.
template <class F>
double recorded_gradient_gap(Param<double>& x, F&& f) {
  TapeD t;
  x.zero_grad();
  const Var v = t.param(x);
  const Var loss = f(t, v);
  const M recorded = t.value(t.gradients(loss, std::span<const Var>(&v, 1))[0]);
  t.backward(loss);
  return (recorded - x.grad).cwiseAbs().maxCoeff();
}

struct UnaryCase {
  const char* name;
  double lo, hi;  // input domain
  Var (*op)(TapeD&, Var);
};

class Unary : public ::testing::TestWithParam<UnaryCase> {};

TEST_P(Unary, MatchesFiniteDifference) {
  const UnaryCase& c = GetParam();
  Rng rng(1);
  Param<double> x = make("x", 4, 5, c.lo, c.hi, rng);
  EXPECT_LT(gradient_error({&x}, [&](TapeD& t) { return weigh(t, c.op(t, t.param(x))); }), kTol)
      << c.name;
}

// Second and third derivatives: the recorded gradient of weigh(op(x)), weighed, differentiated
// by backward() (second order) and by gradients() again (third).
TEST_P(Unary, RecordedGradientMatchesAndIsDifferentiable) {
  const UnaryCase& c = GetParam();
  const std::string name = c.name;
  Rng rng(1);
  Param<double> x = make("x", 4, 5, c.lo, c.hi, rng);
  auto f = [&](TapeD& t, Var v) { return weigh(t, c.op(t, v)); };
  auto second = [&](TapeD& t) {
    const Var v = t.param(x);
    return weighed_gradient(t, f(t, v), v, 7);
  };
  auto third = [&](TapeD& t) {
    const Var v = t.param(x);
    return weighed_gradient(t, weighed_gradient(t, f(t, v), v, 7), v, 8);
  };
  if (name == "digamma") {  // its derivative, trigamma, is not an operation
    TapeD t;
    EXPECT_THROW(second(t), std::logic_error);
    return;
  }
  EXPECT_LT(recorded_gradient_gap(x, f), 1e-12) << name;
  EXPECT_LT(gradient_error({&x}, second), kTol) << name << " (second order)";
  if (name == "lgamma") {  // its second derivative is digamma's derivative
    TapeD t;
    EXPECT_THROW(third(t), std::logic_error);
    return;
  }
  EXPECT_LT(gradient_error({&x}, third), kTol) << name << " (third order)";
}

INSTANTIATE_TEST_SUITE_P(
    Ops, Unary,
    ::testing::Values(
        UnaryCase{"relu", -1, 1, [](TapeD& t, Var a) { return t.relu(a); }},
        UnaryCase{"tanh", -2, 2, [](TapeD& t, Var a) { return t.tanh(a); }},
        UnaryCase{"sigmoid", -3, 3, [](TapeD& t, Var a) { return t.sigmoid(a); }},
        UnaryCase{"exp", -2, 2, [](TapeD& t, Var a) { return t.exp(a); }},
        UnaryCase{"log", 0.1, 3, [](TapeD& t, Var a) { return t.log(a); }},
        UnaryCase{"softplus", -25, 25, [](TapeD& t, Var a) { return t.softplus(a); }},
        UnaryCase{"square", -2, 2, [](TapeD& t, Var a) { return t.square(a); }},
        UnaryCase{"sqrt", 0.1, 3, [](TapeD& t, Var a) { return t.sqrt(a); }},
        UnaryCase{"clamp", -2, 2, [](TapeD& t, Var a) { return t.clamp(a, -1.0, 1.0); }},
        UnaryCase{"affine", -2, 2, [](TapeD& t, Var a) { return t.affine(a, -1.5, 0.3); }},
        UnaryCase{"lgamma", 0.05, 8, [](TapeD& t, Var a) { return t.lgamma(a); }},
        UnaryCase{"digamma", 0.05, 8, [](TapeD& t, Var a) { return t.digamma(a); }},
        UnaryCase{"softmax", -3, 3, [](TapeD& t, Var a) { return t.softmax(a); }},
        UnaryCase{"log_softmax", -3, 3, [](TapeD& t, Var a) { return t.log_softmax(a); }},
        UnaryCase{"sum_rows", -1, 1, [](TapeD& t, Var a) { return t.sum(a, Axis::kRows); }},
        UnaryCase{"sum_cols", -1, 1, [](TapeD& t, Var a) { return t.sum(a, Axis::kCols); }},
        UnaryCase{"sum_all", -1, 1, [](TapeD& t, Var a) { return t.sum(a, Axis::kAll); }},
        UnaryCase{"mean_rows", -1, 1, [](TapeD& t, Var a) { return t.mean(a, Axis::kRows); }},
        UnaryCase{"mean_cols", -1, 1, [](TapeD& t, Var a) { return t.mean(a, Axis::kCols); }},
        UnaryCase{"mean_all", -1, 1, [](TapeD& t, Var a) { return t.mean(a, Axis::kAll); }},
        UnaryCase{"slice_cols", -1, 1, [](TapeD& t, Var a) { return t.slice_cols(a, 1, 3); }},
        UnaryCase{"slice_rows", -1, 1, [](TapeD& t, Var a) { return t.slice_rows(a, 1, 2); }},
        UnaryCase{"repeat_rows", -1, 1, [](TapeD& t, Var a) { return t.repeat_rows(a, 3); }},
        UnaryCase{"gather_rows", -1, 1,
                  [](TapeD& t, Var a) {
                    static const int idx[] = {3, 0, 0, 2, 3};
                    return t.gather_rows(a, idx);
                  }},
        UnaryCase{"concat_rows", -1, 1,
                  [](TapeD& t, Var a) { return t.concat_rows({a, t.square(a), a}); }},
        UnaryCase{"concat_self", -1, 1, [](TapeD& t, Var a) { return t.concat({a, t.tanh(a), a}); }}),
    [](const ::testing::TestParamInfo<UnaryCase>& i) { return std::string(i.param.name); });

struct BinaryCase {
  const char* name;
  Var (*op)(TapeD&, Var, Var);
};

class Binary : public ::testing::TestWithParam<BinaryCase> {};

// Every broadcast pairing: (R, C) with (R, C), (1, C), (R, 1), (1, 1), in both orders.
TEST_P(Binary, MatchesFiniteDifferenceWithBroadcasting) {
  const BinaryCase& c = GetParam();
  const int shapes[][2] = {{4, 5}, {1, 5}, {4, 1}, {1, 1}};
  for (const auto& sb : shapes) {
    for (bool swap : {false, true}) {
      Rng rng(2);
      // Positive operands away from zero keep div smooth; distinct values keep min/max smooth.
      Param<double> a = make("a", 4, 5, 0.5, 2.0, rng);
      Param<double> b = make("b", sb[0], sb[1], 0.5, 2.0, rng);
      const double err = gradient_error({&a, &b}, [&](TapeD& t) {
        Var x = t.param(a), y = t.param(b);
        return weigh(t, swap ? c.op(t, y, x) : c.op(t, x, y));
      });
      EXPECT_LT(err, kTol) << c.name << " with (" << sb[0] << ", " << sb[1] << ")"
                           << (swap ? " first" : " second");
    }
  }
}

TEST_P(Binary, RecordedGradientIsDifferentiableWithBroadcasting) {
  const BinaryCase& c = GetParam();
  const int shapes[][2] = {{4, 5}, {1, 5}, {4, 1}, {1, 1}};
  for (const auto& sb : shapes) {
    for (bool swap : {false, true}) {
      Rng rng(2);
      Param<double> a = make("a", 4, 5, 0.5, 2.0, rng);
      Param<double> b = make("b", sb[0], sb[1], 0.5, 2.0, rng);
      // weigh(d f / d a) + weigh(d f / d b), and once more for the third order.
      auto weighed = [&](TapeD& t, Var f, Var x, Var y, uint64_t seed) {
        const Var xy[] = {x, y};
        const std::vector<Var> g = t.gradients(f, xy);
        return t.add(weigh(t, g[0], seed), weigh(t, g[1], seed + 1));
      };
      auto second = [&](TapeD& t) {
        Var x = t.param(a), y = t.param(b);
        return weighed(t, weigh(t, swap ? c.op(t, y, x) : c.op(t, x, y)), x, y, 7);
      };
      auto third = [&](TapeD& t) {
        Var x = t.param(a), y = t.param(b);
        return weighed(t, weighed(t, weigh(t, swap ? c.op(t, y, x) : c.op(t, x, y)), x, y, 7), x, y,
                       9);
      };
      const std::string what = std::string(c.name) + " with (" + std::to_string(sb[0]) + ", " +
                               std::to_string(sb[1]) + ")" + (swap ? " first" : " second");
      EXPECT_LT(gradient_error({&a, &b}, second), kTol) << what << " (second order)";
      EXPECT_LT(gradient_error({&a, &b}, third), kTol) << what << " (third order)";
    }
  }
}

INSTANTIATE_TEST_SUITE_P(
    Ops, Binary,
    ::testing::Values(BinaryCase{"add", [](TapeD& t, Var a, Var b) { return t.add(a, b); }},
                      BinaryCase{"sub", [](TapeD& t, Var a, Var b) { return t.sub(a, b); }},
                      BinaryCase{"mul", [](TapeD& t, Var a, Var b) { return t.mul(a, b); }},
                      BinaryCase{"div", [](TapeD& t, Var a, Var b) { return t.div(a, b); }},
                      BinaryCase{"minimum", [](TapeD& t, Var a, Var b) { return t.minimum(a, b); }},
                      BinaryCase{"maximum",
                                 [](TapeD& t, Var a, Var b) { return t.maximum(a, b); }}),
    [](const ::testing::TestParamInfo<BinaryCase>& i) { return std::string(i.param.name); });

TEST(Tape, MatmulAndLinear) {
  Rng rng(3);
  Param<double> x = make("x", 6, 4, -1, 1, rng), w = make("w", 4, 3, -1, 1, rng);
  Param<double> b = make("b", 1, 3, -1, 1, rng);
  EXPECT_LT(gradient_error({&x, &w},
                           [&](TapeD& t) { return weigh(t, t.matmul(t.param(x), t.param(w))); }),
            kTol);
  EXPECT_LT(gradient_error(
                {&x, &w, &b},
                [&](TapeD& t) { return weigh(t, t.linear(t.param(x), t.param(w), t.param(b))); }),
            kTol);
}

TEST(Tape, TransposedProductsAndTheirDerivatives) {
  for (bool ta : {false, true})
    for (bool tb : {false, true}) {
      Rng rng(7);
      // op(a) (6, 4) x op(b) (4, 3).
      Param<double> a = ta ? make("a", 4, 6, -1, 1, rng) : make("a", 6, 4, -1, 1, rng);
      Param<double> b = tb ? make("b", 3, 4, -1, 1, rng) : make("b", 4, 3, -1, 1, rng);
      auto f = [&](TapeD& t, Var x, Var y) { return weigh(t, t.square(t.matmul(x, y, ta, tb))); };
      const std::string what = std::string(ta ? "a^T" : "a") + " x " + (tb ? "b^T" : "b");
      EXPECT_LT(gradient_error({&a, &b}, [&](TapeD& t) { return f(t, t.param(a), t.param(b)); }),
                kTol)
          << what;
      EXPECT_LT(gradient_error({&a, &b},
                               [&](TapeD& t) {
                                 Var x = t.param(a), y = t.param(b);
                                 const Var xy[] = {x, y};
                                 const std::vector<Var> g = t.gradients(f(t, x, y), xy);
                                 return t.add(weigh(t, g[0], 7), weigh(t, g[1], 8));
                               }),
                kTol)
          << what << " (second order)";
    }
  TapeD t;
  EXPECT_THROW(t.matmul(t.fill(2, 3, 1.0), t.fill(2, 3, 1.0), false, false), std::invalid_argument);
  EXPECT_NO_THROW(t.matmul(t.fill(2, 3, 1.0), t.fill(2, 3, 1.0), true, false));
}

TEST(Tape, ScatterRowsAndRowBlockSumsAreTheAdjointsOfGatherAndRepeat) {
  Rng rng(8);
  Param<double> x = make("x", 6, 3, -1, 1, rng);
  static const int idx[] = {2, 0, 2, 3, 0, 1};
  auto scatter = [&](TapeD& t, Var v) { return weigh(t, t.square(t.scatter_rows(v, idx, 5))); };
  auto blocks = [&](TapeD& t, Var v) { return weigh(t, t.square(t.sum_row_blocks(v, 2))); };
  EXPECT_LT(gradient_error({&x}, [&](TapeD& t) { return scatter(t, t.param(x)); }), kTol);
  EXPECT_LT(gradient_error({&x}, [&](TapeD& t) { return blocks(t, t.param(x)); }), kTol);
  EXPECT_LT(gradient_error({&x},
                           [&](TapeD& t) {
                             const Var v = t.param(x);
                             return weighed_gradient(t, scatter(t, v), v, 7);
                           }),
            kTol);
  EXPECT_LT(gradient_error({&x},
                           [&](TapeD& t) {
                             const Var v = t.param(x);
                             return weighed_gradient(t, blocks(t, v), v, 7);
                           }),
            kTol);
  TapeD t;
  const M s = t.value(t.scatter_rows(t.param(x), idx, 5));
  EXPECT_DOUBLE_EQ(s(2, 1), x.value(0, 1) + x.value(2, 1));
  EXPECT_EQ(s.row(4).cwiseAbs().maxCoeff(), 0.0);  // no index names row 4
  EXPECT_DOUBLE_EQ(t.value(t.sum_row_blocks(t.param(x), 3))(1, 2),
                   x.value(3, 2) + x.value(4, 2) + x.value(5, 2));
  EXPECT_THROW(t.sum_row_blocks(t.param(x), 4), std::invalid_argument);
  EXPECT_THROW(t.scatter_rows(t.param(x), idx, 3), std::invalid_argument);
}

// H v from the recorded gradient and one backward pass seeded with v, against central
// differences of backward()'s gradient along v, on a small tanh network.
TEST(Tape, HessianVectorProductMatchesCentralDifferencesOfTheGradient) {
  Rng rng(9);
  Param<double> w1 = make("w1", 3, 5, -1, 1, rng), b1 = make("b1", 1, 5, -1, 1, rng);
  Param<double> w2 = make("w2", 5, 2, -1, 1, rng), b2 = make("b2", 1, 2, -1, 1, rng);
  const ParamList<double> ps = {&w1, &b1, &w2, &b2};
  M x(7, 3);
  fill_uniform<double>(x, -1, 1, rng);
  std::vector<M> v;
  for (Param<double>* p : ps) {
    v.emplace_back(p->value.rows(), p->value.cols());
    fill_uniform<double>(v.back(), -1, 1, rng);
  }
  auto loss = [&](TapeD& t, std::vector<Var>& theta) {
    theta.clear();
    for (Param<double>* p : ps) theta.push_back(t.param(*p));
    const Var h = t.tanh(t.linear(t.input(x), theta[0], theta[1]));
    const Var y = t.linear(h, theta[2], theta[3]);
    return t.add(weigh(t, t.square(y)), t.mean(t.exp(t.slice_cols(y, 0, 1))));
  };
  TapeD t;
  std::vector<Var> theta;
  const Var l = loss(t, theta);
  const std::vector<Var> g = t.gradients(l, theta);
  for (Param<double>* p : ps) p->zero_grad();
  t.backward(g, v);
  std::vector<M> hv;
  for (Param<double>* p : ps) hv.push_back(p->grad);

  const double eps = 1e-5;
  auto gradient_at = [&](double step) {
    for (size_t k = 0; k < ps.size(); ++k) ps[k]->value += step * v[k];
    for (Param<double>* p : ps) p->zero_grad();
    TapeD t2;
    std::vector<Var> th;
    t2.backward(loss(t2, th));
    std::vector<M> out;
    for (Param<double>* p : ps) out.push_back(p->grad);
    for (size_t k = 0; k < ps.size(); ++k) ps[k]->value -= step * v[k];
    return out;
  };
  const std::vector<M> up = gradient_at(eps), down = gradient_at(-eps);
  double worst = 0;
  for (size_t k = 0; k < ps.size(); ++k) {
    const M fd = (up[k] - down[k]) / (2 * eps);
    for (Eigen::Index i = 0; i < fd.size(); ++i)
      worst = std::max(
          worst, std::abs(hv[k].data()[i] - fd.data()[i]) / std::max(1.0, std::abs(fd.data()[i])));
  }
  std::printf("Hessian-vector product vs central differences of the gradient: %.2e\n", worst);
  EXPECT_LT(worst, 1e-7);
  EXPECT_GT(hv[0].cwiseAbs().maxCoeff(), 1e-3);  // a real curvature, not zeros
}

TEST(Tape, GradientsOfUnreachedNodesAreZerosAndErrorsAreNamed) {
  TapeD t;
  Var x = t.input(M::Constant(2, 3, 1.5), true);
  Var unused = t.input(M::Constant(4, 1, 2.0), true);
  const Var wrt[] = {x, unused};
  const std::vector<Var> g = t.gradients(t.sum(t.square(x)), wrt);
  EXPECT_DOUBLE_EQ(t.value(g[0])(1, 2), 3.0);
  EXPECT_EQ(t.value(g[1]).rows(), 4);
  EXPECT_EQ(t.value(g[1]).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_THROW(t.gradients(x, wrt), std::invalid_argument);  // not (1, 1)
  const M seeds[] = {M::Ones(2, 3)};
  EXPECT_THROW(t.backward(std::span<const Var>(wrt, 2), seeds), std::invalid_argument);
}

TEST(Tape, PointwiseUsesTheGivenDerivative) {
  Rng rng(4);
  Param<double> x = make("x", 3, 3, 0.5, 2, rng);
  // f(x) = x^3 given from outside, f'(x) = 3 x^2.
  EXPECT_LT(gradient_error({&x},
                           [&](TapeD& t) {
                             Var v = t.param(x);
                             const M& xv = t.value(v);
                             return weigh(t, t.pointwise(v, xv.array().cube().matrix(),
                                                         (3 * xv.array().square()).matrix()));
                           }),
            kTol);
}

TEST(Tape, DetachedBranchGetsNoGradient) {
  Rng rng(5);
  Param<double> x = make("x", 3, 4, -1, 1, rng), y = make("y", 3, 4, -1, 1, rng);
  // loss = sum(w * tanh(x) * detach(y^2 + x)): x gets the gradient of the first factor only.
  auto build = [&](TapeD& t) {
    Var vx = t.param(x), vy = t.param(y);
    return weigh(t, t.mul(t.tanh(vx), t.detach(t.add(t.square(vy), vx))));
  };
  x.zero_grad();
  y.zero_grad();
  TapeD t;
  t.backward(build(t));
  EXPECT_EQ(y.grad.cwiseAbs().maxCoeff(), 0.0);
  EXPECT_GT(x.grad.cwiseAbs().maxCoeff(), 0.0);
  // The check on x perturbs the detached value too, so compare against a loss where the
  // detached factor is a constant computed from the unperturbed x.
  const M frozen = (y.value.array().square() + x.value.array()).matrix();
  const double err = gradient_error(
      {&x}, [&](TapeD& t2) { return weigh(t2, t2.mul(t2.tanh(t2.param(x)), t2.input(frozen))); });
  EXPECT_LT(err, kTol);
  const M analytic = x.grad;
  x.zero_grad();
  TapeD t3;
  t3.backward(weigh(t3, t3.mul(t3.tanh(t3.param(x)), t3.input(frozen))));
  EXPECT_LT((analytic - x.grad).cwiseAbs().maxCoeff(), 1e-12);
}

// A parameter whose Param::grad zero_grad shaped takes its contributions there directly; one
// never zeroed gets the node's total copied in. Both give the same gradient bit for bit (here
// a weight used by two products and a sum), a second backward adds to it, and Tape::grad of the
// parameter's node is its Param::grad.
TEST(Tape, AParametersGradientIsTheSameWhetherOrNotZeroGradShapedIt) {
  Rng rng(7);
  Param<double> w = make("w", 3, 4, -1, 1, rng);
  M x0(5, 3), x1(5, 4);
  fill_uniform<double>(x0, -1, 1, rng);
  fill_uniform<double>(x1, -1, 1, rng);
  auto loss = [&](TapeD& t, Var* wv) {
    *wv = t.param(w);
    const Var a = t.matmul(t.input(x0), *wv);                               // (5, 4)
    const Var b = t.matmul(t.input(x1), *wv, false, /*transpose_b=*/true);  // (5, 3)
    return t.add(weigh(t, t.tanh(a)), t.add(weigh(t, b, 5), t.sum(t.square(*wv))));
  };
  Var wv;
  TapeD t;
  w.grad.resize(0, 0);  // never zeroed: the node's own buffer, then copied
  t.backward(loss(t, &wv));
  const M copied = w.grad;
  w.zero_grad();  // shaped: added into directly
  t.clear();
  t.backward(loss(t, &wv));
  EXPECT_EQ(w.grad, copied);
  EXPECT_EQ(t.grad(wv), w.grad);
  EXPECT_GT(copied.cwiseAbs().maxCoeff(), 0.0);
  t.clear();
  t.backward(loss(t, &wv));  // no zero_grad between: the two passes add up
  EXPECT_LT((w.grad - 2 * copied).cwiseAbs().maxCoeff(), 1e-12);
}

// A slot that held a direct parameter in the last recording forgets it when reused: Tape::grad
// of an input recorded there after the loss followed the slot's old (now null) parameter (now it
// throws: no backward reached that input).
TEST(Tape, AReusedSlotForgetsThatItHeldAParameter) {
  Rng rng(3);
  Param<double> w = make("w", 2, 2, -1, 1, rng);
  w.zero_grad();
  const M x0 = M::Constant(2, 2, 1.0);
  TapeD t;
  for (int i = 0; i < 3; ++i) t.input(x0);  // slots 0-2
  t.backward(t.sum(t.square(t.param(w))));  // w's node is slot 3, direct
  t.clear();
  const Var x = t.input(x0, true);
  t.backward(t.sum(t.square(x)));                // slots 0-2
  const Var late = t.input(x0, true);            // slot 3, after the loss
  EXPECT_THROW(t.grad(late), std::logic_error);  // not the old parameter's gradient
  EXPECT_DOUBLE_EQ(t.grad(x)(0, 0), 2.0);
}

// A node recorded after the loss is not reached by its backward: Tape::grad of it throws, where
// it returned whatever its slot held in the last recording (here that recording's 1 x 1 seed).
TEST(Tape, GradOfANodeRecordedAfterTheLossThrows) {
  const M x0 = M::Constant(2, 3, 1.5);
  TapeD t;
  const Var a = t.input(x0, true), b = t.input(x0, true);
  t.backward(t.sum(t.mul(a, b)));  // slots 0-3; slot 3, the loss, holds the seed 1
  t.clear();
  const Var x = t.input(x0, true);
  t.backward(t.sum(t.square(x)));      // slots 0-2
  const Var late = t.input(x0, true);  // slot 3, after the loss
  EXPECT_THROW(t.grad(late), std::logic_error);
  EXPECT_DOUBLE_EQ(t.grad(x)(1, 2), 3.0);
  t.clear();
  const Var y = t.input(x0, true);
  EXPECT_THROW(t.grad(y), std::logic_error);  // no backward since clear()
}

TEST(Tape, InputGradientsAndUnreachedNodes) {
  TapeD t;
  M x0 = M::Constant(2, 2, 3.0);
  Var x = t.input(x0, /*requires_grad=*/true);
  Var unused = t.input(x0, true);
  t.backward(t.sum(t.square(x)));
  EXPECT_DOUBLE_EQ(t.grad(x)(1, 0), 6.0);
  EXPECT_EQ(t.grad(unused).cwiseAbs().maxCoeff(), 0.0);
}

TEST(Tape, ShapeErrorsNameTheShapes) {
  TapeD t;
  Var a = t.fill(2, 3, 1.0), b = t.fill(4, 3, 1.0);
  try {
    t.matmul(a, b);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("(2, 3) x (4, 3)"), std::string::npos) << e.what();
  }
  EXPECT_THROW(t.add(a, b), std::invalid_argument);
  EXPECT_THROW(t.slice_cols(a, 2, 2), std::invalid_argument);
  EXPECT_THROW(t.backward(a), std::invalid_argument);
}

TEST(Tape, DigammaAndTrigammaKnownValues) {
  const double euler = 0.57721566490153286;
  EXPECT_NEAR(digamma(1.0), -euler, 1e-12);
  EXPECT_NEAR(digamma(0.5), -euler - 2 * std::log(2.0), 1e-12);
  EXPECT_NEAR(trigamma(1.0), M_PI * M_PI / 6, 1e-12);
  EXPECT_NEAR(trigamma(0.5), M_PI * M_PI / 2, 1e-11);
  EXPECT_NEAR(digamma(20.0) - digamma(19.0), 1 / 19.0, 1e-13);
}

TEST(Tape, ReusesNodesAfterClear) {
  TapeD t;
  for (int k = 0; k < 3; ++k) {
    t.clear();
    Var a = t.fill(2, 2, double(k));
    EXPECT_EQ(t.scalar(t.sum(t.exp(a))), 4 * std::exp(double(k)));
    EXPECT_EQ(t.size(), 3);
  }
}

}  // namespace
}  // namespace ocean::nn
