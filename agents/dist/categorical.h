#pragma once
// Categorical distributions on the tape, held as log-probabilities, and their Gumbel-softmax
// (concrete) relaxation (Jang et al. 2017; Maddison et al. 2017). A row may hold several
// independent groups of `dim` consecutive columns (a latent block's groups); every KL sums over
// all of a row's columns -> (R, 1).

#include "agents/nn/rng.h"
#include "agents/nn/tape.h"

namespace ocean::dist {

using nn::Matrix;
using nn::Tape;
using nn::Var;

/// OCEAN's Gumbel-softmax temperature (REFERENCE.md section 3).
inline constexpr double kGumbelTemperature = 0.33;

/// Softmax over each group of `dim` consecutive columns: (R, G * dim) -> (R, G * dim).
template <class T>
Var group_softmax(Tape<T>& tape, Var a, int dim);

/// Log-softmax over each group of `dim` consecutive columns: (R, G * dim) -> (R, G * dim).
template <class T>
Var group_log_softmax(Tape<T>& tape, Var a, int dim);

/// Resizes g to (rows, cols) and fills it with standard Gumbel draws -log(-log U), U ~ U(0, 1).
template <class T>
void fill_gumbel(Matrix<T>& g, Eigen::Index rows, Eigen::Index cols, Rng& rng);

/// Relaxed one-hot sample softmax((log_p + g) / tau) per group (REFERENCE.md section 3): log_p
/// and the fixed Gumbel noise g (R, G * dim) -> soft sample (R, G * dim). log_p may be
/// unnormalised logits: the softmax cancels the normaliser.
template <class T>
Var gumbel_softmax(Tape<T>& tape, Var log_p, const Matrix<T>& g, T tau, int dim);

/// KL(p || uniform) = sum p (log p + log dim) over all groups (REFERENCE.md section 3):
/// log_p (R, G * dim) normalised per group -> (R, 1).
template <class T>
Var categorical_kl_uniform(Tape<T>& tape, Var log_p, int dim);

/// KL(p || q) = sum p (log p - log q) over all groups: log_p, log_q (R, G * dim), each
/// normalised per group (log_q may be (1, G * dim)) -> (R, 1).
template <class T>
Var categorical_kl(Tape<T>& tape, Var log_p, Var log_q);

}  // namespace ocean::dist
