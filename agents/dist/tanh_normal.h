#pragma once
// The tanh-squashed Normal of SAC's policy (PEARL's TanhGaussianPolicy): u ~ N(mean, std^2),
// a = tanh(u), with the change-of-variables correction in log pi. This is the hot path of every
// SAC gradient step ((B, A) = (4096, 6) and more), so it records few tape nodes.

#include "agents/nn/tape.h"

namespace ocean::dist {

using nn::Matrix;
using nn::Tape;
using nn::Var;

/// PEARL's clamp on the policy's log-std (REFERENCE.md section 2).
inline constexpr double kLogStdMin = -20.0;
inline constexpr double kLogStdMax = 2.0;

/// How log pi corrects for the tanh: kPearl subtracts log(1 - tanh(u)^2 + 1e-6) (PEARL / rlkit,
/// REFERENCE.md section 2); kExact subtracts log(1 - tanh(u)^2) = 2 (log 2 - u - softplus(-2u)),
/// which stays finite and exact for large |u| (no epsilon, no cancellation in 1 - a^2).
enum class TanhCorrection { kPearl, kExact };

/// A reparameterised draw: the pre-tanh u, the action a = tanh(u), and log pi(a).
struct TanhNormalSample {
  Var u;         // (B, A)
  Var action;    // (B, A)
  Var log_prob;  // (B, 1)
};

/// u = mean + exp(clamp(log_std, kLogStdMin, kLogStdMax)) * eps, a = tanh(u), and
/// log pi = sum_dims [log N(u; mean, std) - correction(u)]: mean, log_std, eps (B, A).
/// Because u is reparameterised, log N(u; mean, std) = -eps^2 / 2 - log std - log(2 pi) / 2
/// exactly, so no (u - mean) / std is recorded. eps is fixed noise (dist::fill_normal).
template <class T>
TanhNormalSample tanh_normal_rsample(Tape<T>& tape, Var mean, Var log_std, const Matrix<T>& eps,
                                     TanhCorrection correction = TanhCorrection::kPearl);

/// The deterministic action tanh(mean) (evaluation rollouts): (B, A) -> (B, A).
template <class T>
Var tanh_normal_mode(Tape<T>& tape, Var mean);

}  // namespace ocean::dist
