// Latent spaces: JSON round trip and bad-spec errors, products of experts against brute-force
// products of densities, prior and KL consistency, shapes, off-tape sampling, and gradient
// checks from encoder outputs through the product, the sample and the KL.
#include "ocean/latent_space.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "agents/nn/gradcheck.h"
#include "agents/nn/layers.h"

namespace ocean {
namespace {

using M = nn::Matrix<double>;
using TapeD = nn::Tape<double>;
using json = nlohmann::json;

const json kComposite = json::parse(R"([
  {"family": "dirichlet", "groups": 2, "dim": 3},
  {"family": "gaussian", "groups": 1, "dim": 5},
  {"family": "categorical", "groups": 2, "dim": 3, "temperature": 0.5},
  {"family": "logit_normal", "groups": 1, "dim": 4, "prior_var": 1.5}
])");

double inverse_softplus(double y) {
  return std::log(std::expm1(y));
}

TEST(LatentSpace, JsonRoundTrip) {
  const LatentSpace space = LatentSpace::from_json(kComposite);
  EXPECT_EQ(space.output_width(), 6 + 10 + 6 + 8);
  EXPECT_EQ(space.sample_width(), 6 + 5 + 6 + 4);
  const json written = space.to_json();
  EXPECT_EQ(written[0]["alpha0"], 0.7);
  EXPECT_EQ(written[2]["temperature"], 0.5);
  EXPECT_EQ(written[3]["prior_var"], 1.5);
  EXPECT_EQ(LatentSpace::from_json(written).to_json(), written);
  EXPECT_EQ(LatentSpace::from_json(json::parse(written.dump())).to_json(), written);
}

TEST(LatentSpace, BadSpecsNameTheField) {
  struct Case {
    const char* spec;
    const char* message;
  };
  const Case cases[] = {
      {R"([{"family": "gaussian", "dim": 2}, {"family": "dirchlet", "groups": 2, "dim": 3}])",
       R"(latent[1].family: unknown family "dirchlet" (expected gaussian, categorical, )"
       R"(dirichlet, logit_normal))"},
      {R"([{"family": "gaussian", "dim": 2, "sigma": 1}])", "latent[0].sigma: unknown key"},
      {R"([{"family": "dirichlet", "groups": 1, "dim": 1}])",
       "latent[0].dim: must be >= 2 for family dirichlet"},
      {R"([{"family": "categorical", "dim": 1}])", "latent[0].dim: must be >= 2"},
      {R"([{"family": "logit_normal", "dim": 1}])", "latent[0].dim: must be >= 2"},
      {R"([{"family": "gaussian", "dim": 0}])", "latent[0].dim: must be >= 1"},
      {R"([{"family": "gaussian", "dim": 18446744073709551615}])",
       "latent[0].dim: out of range: 18446744073709551615"},
      {R"([{"family": "gaussian", "groups": 0, "dim": 2}])", "latent[0].groups: must be >= 1"},
      {R"([{"family": "gaussian", "groups": "2", "dim": 2}])",
       "latent[0].groups: expected an integer"},
      {R"([{"family": "gaussian", "dim": 2.5}])", "latent[0].dim: expected an integer"},
      {R"([{"family": 3, "dim": 2}])", "latent[0].family: expected a string"},
      {R"([{"dim": 2}])", "latent[0].family: missing"},
      {R"([{"family": "gaussian"}])", "latent[0].dim: missing"},
      {R"([{"family": "gaussian", "dim": 2, "alpha0": 1}])",
       "latent[0].alpha0: not an option of family gaussian"},
      {R"([{"family": "dirichlet", "dim": 2, "alpha0": -1}])", "latent[0].alpha0: must be > 0"},
      {R"([{"family": "dirichlet", "dim": 2, "alpha0": "big"}])",
       "latent[0].alpha0: expected a number"},
      {R"([3])", "latent[0]: expected an object"},
      {R"({"family": "gaussian"})", "latent: expected a list of blocks"},
      {R"([])", "latent: no blocks"},
      // Once a signed overflow in groups * dim (UBSan), then a sum of widths past the limit.
      {R"([{"family": "gaussian", "groups": 65536, "dim": 65536}])",
       "latent[0]: groups * dim = 4294967296, more than 65536"},
      {R"([{"family": "gaussian", "groups": 1, "dim": 40000},
           {"family": "gaussian", "groups": 1, "dim": 40000}])",
       "latent: the blocks' widths sum to more than 65536"},
  };
  for (const Case& c : cases) {
    try {
      LatentSpace::from_json(json::parse(c.spec));
      ADD_FAILURE() << "accepted " << c.spec;
    } catch (const std::invalid_argument& e) {
      const std::string what = e.what();
      EXPECT_EQ(what.rfind(c.message, 0), 0u) << "got: " << what;
      EXPECT_EQ(what.find('\n'), std::string::npos) << what;
    }
  }
  EXPECT_THROW(LatentSpace({LatentBlock{LatentFamily::kDirichlet, 1, 1}}), std::invalid_argument);
}

// Mean and variance of the density proportional to prod_i N(x; mu_i, v_i)^power on a fine grid.
std::pair<double, double> grid_product(const std::vector<double>& mu, const std::vector<double>& v,
                                       double power) {
  double z = 0, m1 = 0, m2 = 0;
  for (double x = -15; x <= 15; x += 1e-4) {
    double log_d = 0;
    for (size_t i = 0; i < mu.size(); ++i)
      log_d += power * (-0.5 * (x - mu[i]) * (x - mu[i]) / v[i] - 0.5 * std::log(v[i]));
    const double d = std::exp(log_d);
    z += d;
    m1 += d * x;
    m2 += d * x * x;
  }
  return {m1 / z, m2 / z - (m1 / z) * (m1 / z)};
}

TEST(LatentSpace, GaussianProductMatchesGridProduct) {
  const std::vector<double> mu = {0.5, -1.0, 2.0}, var = {0.8, 2.0, 1.5};
  for (const char* family : {"gaussian", "logit_normal"}) {
    const int dim = std::string(family) == "gaussian" ? 1 : 2;
    const LatentSpace space =
        LatentSpace::from_json(json::array({{{"family", family}, {"dim", dim}}}));
    M out(3, 2 * dim);  // 1 task, 3 contexts; every column of a logit-normal gets the same
    for (int i = 0; i < 3; ++i)
      for (int d = 0; d < dim; ++d) {
        out(i, d) = mu[i];
        out(i, dim + d) = inverse_softplus(var[i]);
      }
    for (Product how : {Product::kPlain, Product::kWeighted}) {
      TapeD t;
      const Posterior q = space.product(t, t.input(out), 1, 3, how);
      const auto [mean, v] = grid_product(mu, var, how == Product::kPlain ? 1.0 : 1.0 / 3);
      EXPECT_NEAR(t.value(q.blocks[0].a)(0, 0), mean, 1e-6) << family;
      EXPECT_NEAR(t.value(q.blocks[0].b)(0, 0), v, 1e-6) << family;
    }
  }
}

TEST(LatentSpace, CategoricalProductMatchesBruteForce) {
  const LatentSpace space =
      LatentSpace::from_json(json::parse(R"([{"family": "categorical", "groups": 2, "dim": 3}])"));
  Rng rng(4);
  M out(2 * 4, 6);  // 2 tasks x 4 contexts
  nn::fill_uniform<double>(out, -2.0, 2.0, rng);
  // One context of task 1 all but rules out its first category (p about e^-80): the floor
  // 1e-11 of OCEAN's product caps its weight at about 25 nats; without it the product's
  // log-probability of that category would be 55 nats lower (14 when weighted).
  out(4, 0) = -40, out(4, 1) = 40;
  for (Product how : {Product::kPlain, Product::kWeighted}) {
    TapeD t;
    const Posterior q = space.product(t, t.input(out), 2, 4, how);
    const M log_p = t.value(q.blocks[0].a);
    for (int task = 0; task < 2; ++task) {
      for (int g = 0; g < 2; ++g) {
        double prod[3] = {1, 1, 1}, z = 0;
        for (int i = 0; i < 4; ++i) {
          const auto logits = out.row(task * 4 + i).segment(g * 3, 3).array();
          const Eigen::Array3d p = logits.exp() / logits.exp().sum() + 1e-11;
          for (int k = 0; k < 3; ++k)
            prod[k] *= how == Product::kPlain ? p(k) : std::pow(p(k), 0.25);  // exponent 1 / n
        }
        for (double v : prod) z += v;
        for (int k = 0; k < 3; ++k) {
          EXPECT_NEAR(std::exp(log_p(task, g * 3 + k)), prod[k] / z, 1e-12);
          EXPECT_NEAR(log_p(task, g * 3 + k), std::log(prod[k] / z), 1e-9);
        }
      }
    }
  }
}

TEST(LatentSpace, DirichletAggregateIsMeanOfAlphas) {
  const LatentSpace space =
      LatentSpace::from_json(json::parse(R"([{"family": "dirichlet", "groups": 2, "dim": 3}])"));
  Rng rng(5);
  M out(3 * 2, 6);  // 3 tasks x 2 contexts
  nn::fill_uniform<double>(out, -3.0, 3.0, rng);
  for (Product how : {Product::kPlain, Product::kWeighted}) {
    TapeD t;
    const M alpha = t.value(space.product(t, t.input(out), 3, 2, how).blocks[0].a);
    for (int task = 0; task < 3; ++task)
      for (int c = 0; c < 6; ++c) {
        const double a0 = std::log1p(std::exp(out(2 * task, c)));
        const double a1 = std::log1p(std::exp(out(2 * task + 1, c)));
        EXPECT_NEAR(alpha(task, c),
                    0.5 * (std::max(a0, kMinConcentration) + std::max(a1, kMinConcentration)),
                    1e-12);
      }
  }
}

TEST(LatentSpace, ShapesPriorAndKlConsistency) {
  const LatentSpace space = LatentSpace::from_json(kComposite);
  Rng rng(6);
  M out(2 * 3, space.output_width());
  nn::fill_uniform<double>(out, -1.5, 1.5, rng);
  TapeD t;
  const Posterior q = space.product(t, t.input(out), 2, 3);
  const Posterior prior = space.prior(t);
  const M z = t.value(space.sample(t, q, rng));
  ASSERT_EQ(z.rows(), 2);
  ASSERT_EQ(z.cols(), space.sample_width());
  // Simplex groups sum to one: dirichlet [0, 6), categorical [11, 17), logit-normal [17, 21).
  for (int r = 0; r < 2; ++r)
    for (auto [start, dim] : {std::pair{0, 3}, {3, 3}, {11, 3}, {14, 3}, {17, 4}})
      EXPECT_NEAR(z.row(r).segment(start, dim).sum(), 1.0, 1e-12);
  const M kl = t.value(space.kl_to_prior(t, q));
  const M kl_general = t.value(space.kl(t, q, prior));
  ASSERT_EQ(kl.rows(), 2);
  ASSERT_EQ(kl.cols(), 1);
  for (int r = 0; r < 2; ++r) {
    EXPECT_GT(kl(r, 0), 0.0);
    EXPECT_NEAR(kl(r, 0), kl_general(r, 0), 1e-10);
  }
  EXPECT_NEAR(t.scalar(space.kl_to_prior(t, prior)), 0.0, 1e-12);
  EXPECT_THROW(space.per_step(t, t.input(M::Zero(2, 3))), std::invalid_argument);
  EXPECT_THROW(space.product(t, t.input(out), 4, 2), std::invalid_argument);
}

// Off-tape samples (rollouts) follow the same distributions: block means within 4 standard
// errors of the analytic ones (Dirichlet: alpha / alpha_0 with variance from the Beta marginal).
TEST(LatentSpace, OffTapeSamplesFollowThePosterior) {
  const LatentSpace space = LatentSpace::from_json(json::parse(
      R"([{"family": "gaussian", "dim": 2}, {"family": "dirichlet", "dim": 3, "alpha0": 0.4}])"));
  PosteriorValue<double> q = space.prior_values<double>();
  q.blocks[0].a << 0.5, -2.0;
  q.blocks[0].b << 0.3, 4.0;
  Rng rng(7);
  const int n = 100000;
  M z, sum = M::Zero(1, 5);
  for (int i = 0; i < n; ++i) {
    space.sample(q, rng, z);
    sum += z;
  }
  const M mean = sum / n;
  EXPECT_NEAR(mean(0, 0), 0.5, 4 * std::sqrt(0.3 / n));
  EXPECT_NEAR(mean(0, 1), -2.0, 4 * std::sqrt(4.0 / n));
  const double beta_var = (1.0 / 3) * (2.0 / 3) / (1.2 + 1);
  for (int c = 2; c < 5; ++c) EXPECT_NEAR(mean(0, c), 1.0 / 3, 4 * std::sqrt(beta_var / n));
}

// moments() gives the mean and variance of what sample() draws: gaussian and dirichlet
// coordinates against 100000 samples (means within 4 standard errors, variances within 3%); a
// categorical's are its category probabilities p (1 - p).
TEST(LatentSpace, MomentsAreThoseOfTheSamples) {
  const LatentSpace space = LatentSpace::from_json(json::parse(
      R"([{"family": "gaussian", "dim": 2}, {"family": "dirichlet", "dim": 3},
          {"family": "categorical", "dim": 2}])"));
  PosteriorValue<double> q = space.prior_values<double>();
  q.blocks[0].a << 0.5, -2.0;
  q.blocks[0].b << 0.3, 4.0;
  q.blocks[1].a << 0.5, 2.0, 4.5;
  q.blocks[2].a << std::log(0.2), std::log(0.8);
  std::vector<double> mean, var;
  space.moments(q, 0, mean, var);
  ASSERT_EQ(mean.size(), 7u);
  ASSERT_EQ(var.size(), 7u);
  EXPECT_NEAR(mean[2], 0.5 / 7, 1e-12);
  EXPECT_NEAR(var[2], (0.5 / 7) * (6.5 / 7) / 8, 1e-12);
  EXPECT_NEAR(mean[5], 0.2, 1e-12);
  EXPECT_NEAR(var[6], 0.16, 1e-12);
  Rng rng(8);
  const int n = 100000;
  M z, sum = M::Zero(1, 7), sq = M::Zero(1, 7);
  for (int i = 0; i < n; ++i) {
    space.sample(q, rng, z);
    sum += z;
    sq += z.cwiseProduct(z);
  }
  for (int c = 0; c < 5; ++c) {
    const double m = sum(0, c) / n, v = sq(0, c) / n - m * m;
    EXPECT_NEAR(m, mean[size_t(c)], 4 * std::sqrt(var[size_t(c)] / n)) << "coordinate " << c;
    EXPECT_NEAR(v, var[size_t(c)], 0.03 * var[size_t(c)]) << "coordinate " << c;
  }
}

// belief_spread: the variance over tasks of the means over the mean variance, on known numbers.
TEST(LatentSpace, BeliefSpreadIsBetweenOverWithin) {
  // Two tasks at -1 and +1 in one number, each of variance 0.5: (1 + 1) / 2 / 0.5 = 2.
  EXPECT_NEAR(belief_spread({{-1.0}, {1.0}}, {{0.5}, {0.5}}), 2.0, 1e-12);
  // Summed over numbers: the second number is the same for both tasks and adds only width.
  EXPECT_NEAR(belief_spread({{-1.0, 3.0}, {1.0, 3.0}}, {{0.5, 0.5}, {0.5, 0.5}}), 1.0, 1e-12);
  // Every task at the prior: 0.
  EXPECT_EQ(belief_spread({{0.0, 0.0}, {0.0, 0.0}, {0.0, 0.0}}, {{1, 1}, {1, 1}, {1, 1}}), 0.0);
  EXPECT_TRUE(std::isnan(belief_spread({{1.0}}, {{1.0}})));
  EXPECT_TRUE(std::isnan(belief_spread({}, {})));
}

TEST(LatentSpace, GradientsFromEncoderOutputs) {
  // Families with noise that does not depend on the parameters: reseeding makes the sample a
  // deterministic function of the outputs. (The Dirichlet sample's gradient is checked with
  // inverse-CDF noise in agents/dist/dirichlet_test.cpp; here its KL and product.)
  const LatentSpace space = LatentSpace::from_json(json::parse(R"([
    {"family": "gaussian", "groups": 2, "dim": 2},
    {"family": "categorical", "groups": 2, "dim": 3},
    {"family": "logit_normal", "dim": 3}])"));
  const LatentSpace dirichlet =
      LatentSpace::from_json(json::parse(R"([{"family": "dirichlet", "groups": 2, "dim": 3}])"));
  for (Product how : {Product::kPlain, Product::kWeighted}) {
    nn::Param<double> out;
    out.value.resize(2 * 3, space.output_width());
    Rng init(8);
    nn::fill_uniform<double>(out.value, -1.0, 1.0, init);
    EXPECT_LT(nn::gradient_error({&out},
                                 [&](TapeD& t) {
                                   Rng rng(9);
                                   const Posterior q = space.product(t, t.param(out), 2, 3, how);
                                   const nn::Var z = space.sample(t, q, rng);
                                   return t.add(t.sum(t.square(z)), t.sum(space.kl_to_prior(t, q)));
                                 }),
              1e-6);
    nn::Param<double> raw;
    raw.value.resize(2 * 3, dirichlet.output_width());
    nn::fill_uniform<double>(raw.value, -1.0, 2.0, init);
    EXPECT_LT(nn::gradient_error({&raw},
                                 [&](TapeD& t) {
                                   const Posterior q =
                                       dirichlet.product(t, t.param(raw), 2, 3, how);
                                   return t.sum(dirichlet.kl_to_prior(t, q));
                                 }),
              1e-6);
  }
  // Per-step KL between two posteriors given as tape nodes (VRNN: q_t against learned p_t).
  nn::Param<double> q_out, p_out;
  q_out.value.resize(4, space.output_width());
  p_out.value.resize(4, space.output_width());
  Rng init(10);
  nn::fill_uniform<double>(q_out.value, -1.0, 1.0, init);
  nn::fill_uniform<double>(p_out.value, -1.0, 1.0, init);
  EXPECT_LT(nn::gradient_error({&q_out, &p_out},
                               [&](TapeD& t) {
                                 return t.sum(space.kl(t, space.per_step(t, t.param(q_out)),
                                                       space.per_step(t, t.param(p_out))));
                               }),
            1e-6);
  // Per-context KL to the prior (OCEAN's --unitkl), with the Dirichlet too.
  for (const LatentSpace* s : {&space, &dirichlet}) {
    nn::Param<double> each;
    each.value.resize(4, s->output_width());
    nn::fill_uniform<double>(each.value, -1.0, 2.0, init);
    EXPECT_LT(nn::gradient_error({&each},
                                 [&](TapeD& t) {
                                   return t.sum(s->kl_to_prior(t, s->per_step(t, t.param(each))));
                                 }),
              1e-6);
  }
}

}  // namespace
}  // namespace ocean
