#pragma once
// Optimisation: Adam with bias correction, global gradient-norm clipping, Polyak averaging.

#include <vector>

#include "agents/nn/tape.h"

namespace ocean::nn {

/// Adam (Kingma & Ba 2015) with bias correction, as PyTorch's torch.optim.Adam without weight
/// decay: m = b1 m + (1-b1) g; v = b2 v + (1-b2) g^2; p -= lr (m / (1-b1^t)) /
/// (sqrt(v / (1-b2^t)) + eps).
template <class T>
class Adam {
 public:
  struct Options {
    double lr = 3e-4;      // learning rate
    double beta1 = 0.9;    // first-moment decay
    double beta2 = 0.999;  // second-moment decay
    double eps = 1e-8;     // added to the denominator
  };
  Adam(ParamList<T> params, Options options);
  /// An optimiser of no parameters (to be assigned).
  Adam();
  /// One update from the parameters' current gradients.
  void step();
  /// Sets every parameter's gradient to zero.
  void zero_grad();
  int steps() const { return t_; }
  const ParamList<T>& params() const { return params_; }
  /// The moment estimates, in parameter order (for checkpoints).
  std::vector<Matrix<T>>& first_moments() { return m_; }
  std::vector<Matrix<T>>& second_moments() { return v_; }
  const std::vector<Matrix<T>>& first_moments() const { return m_; }
  const std::vector<Matrix<T>>& second_moments() const { return v_; }
  void set_steps(int t) { t_ = t; }
  Options& options() { return options_; }

 private:
  ParamList<T> params_;
  Options options_;
  std::vector<Matrix<T>> m_, v_;
  int t_ = 0;
};

/// Scales all gradients so that their global L2 norm is at most max_norm (as PyTorch's
/// clip_grad_norm_: factor max_norm / (norm + 1e-6) when norm > max_norm). Returns the norm
/// before clipping.
template <class T>
double clip_grad_norm(const ParamList<T>& params, double max_norm);

/// target <- tau * source + (1 - tau) * target, parameter by parameter.
template <class T>
void polyak_update(const ParamList<T>& source, const ParamList<T>& target, double tau);

/// target <- source (values only).
template <class T>
void copy_values(const ParamList<T>& source, const ParamList<T>& target);

}  // namespace ocean::nn
