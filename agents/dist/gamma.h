#pragma once
// Gamma(alpha, 1) variables: sampling, the CDF and its derivative in alpha, and the implicit
// reparameterisation gradient (Figurnov, Mohamed & Mnih 2018) that makes Dirichlet samples
// differentiable in their concentrations.
//
// Method. F(z; alpha) = P(alpha, z), the regularised lower incomplete gamma function, is
// evaluated as in Numerical Recipes (6.2): the series P = z^alpha e^-z / Gamma(alpha + 1) *
// sum_n z^n / ((alpha + 1) ... (alpha + n)) for z < alpha + 1, and Legendre's continued fraction
// for Q = 1 - P (modified Lentz) otherwise. dF/dalpha is the exact derivative of the same series
// or continued fraction, carried along in forward mode (a dual number in alpha through every
// term, iterated until both the value and the derivative have converged), times the prefactor's
// derivative (log z - digamma). The implicit gradient dz/dalpha = -(dF/dalpha) / (dF/dz), with
// dF/dz = z^(alpha - 1) e^-z / Gamma(alpha), is formed as d log z / d alpha with the common
// prefactor cancelled analytically, so it neither underflows nor overflows even where z itself
// is below the smallest double (small alpha).
//
// Samples are drawn in log space: Marsaglia & Tsang (2000) for alpha >= 1, and for alpha < 1 the
// boost Gamma(alpha) = Gamma(alpha + 1) * U^(1 / alpha), whose logarithm cannot underflow.

#include "agents/nn/rng.h"
#include "agents/nn/tape.h"

namespace ocean::dist {

using nn::Matrix;
using nn::Tape;
using nn::Var;

/// F(z; alpha) = P(alpha, z), alpha > 0, z >= 0.
double gamma_cdf(double alpha, double z);

/// dF(z; alpha) / d alpha at fixed z, alpha > 0, z > 0.
double gamma_cdf_dalpha(double alpha, double z);

/// d log z / d alpha of the reparameterised sample z = F^-1(u; alpha) at fixed u, given
/// log z: -(dF/dalpha) / (z dF/dz). Then dz/dalpha = z * gamma_dlogz_dalpha(alpha, log z).
double gamma_dlogz_dalpha(double alpha, double log_z);

/// log F^-1(u; alpha), u in (0, 1): bisection on log z to the precision of F (for tests and
/// common-random-number noise).
double gamma_log_quantile(double alpha, double u);

/// log z for z ~ Gamma(alpha, 1), alpha > 0.
double gamma_log_sample(double alpha, Rng& rng);

/// Reparameterised Gamma(alpha, 1) samples from given log-samples: alpha, log_z (R, C) ->
/// z = exp(log_z) (R, C), with the implicit gradient dz/dalpha into alpha.
template <class T>
Var gamma_rsample(Tape<T>& tape, Var alpha, const Matrix<T>& log_z);

/// Reparameterised Gamma(alpha, 1) samples: alpha (R, C) -> z (R, C), drawn from rng.
template <class T>
Var gamma_rsample(Tape<T>& tape, Var alpha, Rng& rng);

}  // namespace ocean::dist
