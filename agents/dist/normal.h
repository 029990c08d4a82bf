#pragma once
// Diagonal Normal distributions on the tape, parameterised by mean and variance (the variance is
// what products of experts combine; REFERENCE.md section 3). Each row is one distribution over
// its columns; every function that returns a density or a KL sums over the columns -> (R, 1).

#include <Eigen/Core>

#include "agents/nn/rng.h"
#include "agents/nn/tape.h"

namespace ocean::dist {

using nn::Matrix;
using nn::Tape;
using nn::Var;

/// Resizes eps to (rows, cols) (no allocation when the shape is unchanged) and fills it with
/// standard normal draws.
template <class T>
void fill_normal(Matrix<T>& eps, Eigen::Index rows, Eigen::Index cols, Rng& rng);

/// Reparameterised sample z = mean + sqrt(var) * eps (Kingma & Welling 2014): mean, var, eps
/// (R, D) -> z (R, D). eps is fixed noise (see fill_normal); no gradient flows into it.
template <class T>
Var normal_rsample(Tape<T>& tape, Var mean, Var var, const Matrix<T>& eps);

/// log N(x; mean, var) summed over columns: x, mean, var (R, D) -> (R, 1).
template <class T>
Var normal_log_prob(Tape<T>& tape, Var x, Var mean, Var var);

/// KL(N(mean_q, var_q) || N(mean_p, var_p)) summed over columns
/// = 0.5 sum [log(var_p / var_q) + (var_q + (mean_q - mean_p)^2) / var_p - 1]:
/// q (R, D), p (R, D) or (1, D) -> (R, 1).
template <class T>
Var normal_kl(Tape<T>& tape, Var mean_q, Var var_q, Var mean_p, Var var_p);

/// KL(N(mean, var) || N(0, prior_var)) summed over columns
/// = 0.5 sum [log(prior_var / var) + (var + mean^2) / prior_var - 1]; with prior_var = 1 this is
/// PEARL's sum 0.5 (-log var + var + mean^2 - 1) (REFERENCE.md section 3): (R, D) -> (R, 1).
template <class T>
Var normal_kl_to_centered(Tape<T>& tape, Var mean, Var var, T prior_var = T(1));

}  // namespace ocean::dist
