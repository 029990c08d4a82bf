#pragma once
// Dirichlet distributions on the tape: reparameterised samples (normalised Gamma samples with
// implicit gradients, Figurnov et al. 2018) and the KL between two Dirichlets. A row may hold
// several independent Dirichlets over groups of `dim` consecutive columns.

#include "agents/nn/rng.h"
#include "agents/nn/tape.h"

namespace ocean::dist {

using nn::Matrix;
using nn::Tape;
using nn::Var;

/// Resizes log_gammas to alpha's shape and fills it with log Gamma(alpha, 1) draws
/// (dist::gamma_log_sample): the noise of dirichlet_rsample.
template <class T>
void fill_log_gammas(Matrix<T>& log_gammas, const Matrix<T>& alpha, Rng& rng);

/// x = g / sum(g) per group, g_k = exp(log_gammas_k) ~ Gamma(alpha_k): alpha, log_gammas
/// (R, G * dim) -> x (R, G * dim), differentiable in alpha through the implicit Gamma gradient.
/// Each group's Gammas are rescaled by their largest one before leaving log space (x does not
/// change), so that tiny Gammas (alpha well below 1) do not underflow to 0 / 0.
template <class T>
Var dirichlet_rsample(Tape<T>& tape, Var alpha, const Matrix<T>& log_gammas, int dim);

/// The same, drawing the Gammas from rng.
template <class T>
Var dirichlet_rsample(Tape<T>& tape, Var alpha, Rng& rng, int dim);

/// KL(Dir(alpha) || Dir(beta)) summed over groups = sum_groups [log Gamma(alpha_0)
/// - sum_k log Gamma(alpha_k) - log Gamma(beta_0) + sum_k log Gamma(beta_k)
/// + sum_k (alpha_k - beta_k)(digamma(alpha_k) - digamma(alpha_0))], alpha_0 = sum_k alpha_k:
/// alpha (R, G * dim), beta (R, G * dim) or (1, G * dim) -> (R, 1).
template <class T>
Var dirichlet_kl(Tape<T>& tape, Var alpha, Var beta, int dim);

}  // namespace ocean::dist
