#include "agents/dist/dirichlet.h"

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "agents/dist/gamma.h"

namespace ocean::dist {

using nn::Axis;

namespace {

Eigen::Index groups_of(Eigen::Index cols, int dim) {
  if (dim < 1 || cols % dim != 0)
    throw std::invalid_argument("group of " + std::to_string(dim) + " columns does not divide " +
                                std::to_string(cols) + " columns");
  return cols / dim;
}

}  // namespace

template <class T>
void fill_log_gammas(Matrix<T>& log_gammas, const Matrix<T>& alpha, Rng& rng) {
  log_gammas.resize(alpha.rows(), alpha.cols());
  for (Eigen::Index i = 0; i < alpha.size(); ++i)
    log_gammas.data()[i] =
        static_cast<T>(gamma_log_sample(static_cast<double>(alpha.data()[i]), rng));
}

template <class T>
Var dirichlet_rsample(Tape<T>& tape, Var alpha, const Matrix<T>& log_gammas, int dim) {
  const Matrix<T>& a = tape.value(alpha);
  const Eigen::Index groups = groups_of(a.cols(), dim);
  Matrix<T> g(a.rows(), a.cols()), dg(a.rows(), a.cols());
  for (Eigen::Index r = 0; r < a.rows(); ++r) {
    for (Eigen::Index k = 0; k < groups; ++k) {
      const Eigen::Index c0 = k * dim;
      const double top = static_cast<double>(log_gammas.row(r).segment(c0, dim).maxCoeff());
      for (Eigen::Index c = c0; c < c0 + dim; ++c) {
        const double lz = static_cast<double>(log_gammas(r, c));
        const double scaled = std::exp(lz - top);  // g_c / max g, in (0, 1]
        g(r, c) = static_cast<T>(scaled);
        dg(r, c) = static_cast<T>(scaled * gamma_dlogz_dalpha(static_cast<double>(a(r, c)), lz));
      }
    }
  }
  const Var gammas = tape.pointwise(alpha, g, dg);
  if (groups == 1) return tape.div(gammas, tape.sum(gammas, Axis::kCols));
  std::vector<Var> parts;
  parts.reserve(static_cast<size_t>(groups));
  for (Eigen::Index k = 0; k < groups; ++k) {
    const Var part = tape.slice_cols(gammas, k * dim, dim);
    parts.push_back(tape.div(part, tape.sum(part, Axis::kCols)));
  }
  return tape.concat(parts);
}

template <class T>
Var dirichlet_rsample(Tape<T>& tape, Var alpha, Rng& rng, int dim) {
  Matrix<T> log_gammas;
  fill_log_gammas(log_gammas, tape.value(alpha), rng);
  return dirichlet_rsample(tape, alpha, log_gammas, dim);
}

template <class T>
Var dirichlet_kl(Tape<T>& tape, Var alpha, Var beta, int dim) {
  const Eigen::Index groups = groups_of(tape.value(alpha).cols(), dim);
  // Terms that need no group sums: sum_k [log Gamma(beta_k) - log Gamma(alpha_k)
  // + (alpha_k - beta_k) digamma(alpha_k)].
  const Var elementwise =
      tape.add(tape.sub(tape.lgamma(beta), tape.lgamma(alpha)),
               tape.mul(tape.sub(alpha, beta), tape.digamma(alpha)));  // (R, G * dim)
  Var kl = tape.sum(elementwise, Axis::kCols);                         // (R, 1)
  for (Eigen::Index k = 0; k < groups; ++k) {
    const Var a = groups == 1 ? alpha : tape.slice_cols(alpha, k * dim, dim);
    const Var b = groups == 1 ? beta : tape.slice_cols(beta, k * dim, dim);
    const Var a0 = tape.sum(a, Axis::kCols);  // (R, 1)
    const Var b0 = tape.sum(b, Axis::kCols);  // (R, 1) or (1, 1)
    // log Gamma(alpha_0) - log Gamma(beta_0) - (alpha_0 - beta_0) digamma(alpha_0).
    const Var per_group = tape.sub(tape.sub(tape.lgamma(a0), tape.lgamma(b0)),
                                   tape.mul(tape.sub(a0, b0), tape.digamma(a0)));
    kl = tape.add(kl, per_group);
  }
  return kl;
}

template void fill_log_gammas<float>(Matrix<float>&, const Matrix<float>&, Rng&);
template void fill_log_gammas<double>(Matrix<double>&, const Matrix<double>&, Rng&);
template Var dirichlet_rsample<float>(Tape<float>&, Var, const Matrix<float>&, int);
template Var dirichlet_rsample<double>(Tape<double>&, Var, const Matrix<double>&, int);
template Var dirichlet_rsample<float>(Tape<float>&, Var, Rng&, int);
template Var dirichlet_rsample<double>(Tape<double>&, Var, Rng&, int);
template Var dirichlet_kl<float>(Tape<float>&, Var, Var, int);
template Var dirichlet_kl<double>(Tape<double>&, Var, Var, int);

}  // namespace ocean::dist
