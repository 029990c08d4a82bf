#pragma once
// Credit assignment for on-policy learners: discounted returns, GAE(lambda) (Schulman et al.
// 2016, eq. 16), and the linear feature baseline both RL2 references use (ProMP's and garage's
// LinearFeatureBaseline).

#include <cstdint>
#include <span>
#include <vector>

#include "agents/nn/tape.h"

namespace ocean {

/// Over one sequence of T steps: cut[t] = 1 where credit stops after step t (the value after it
/// counts as 0 and nothing flows back across). ret_t = r_t + gamma (1 - cut_t) ret_{t+1};
/// delta_t = r_t + gamma (1 - cut_t) V_{t+1} - V_t; A_t = delta_t + gamma lambda (1 - cut_t)
/// A_{t+1}. The last step is always a cut.
void discounted_gae(std::span<const float> reward, std::span<const float> value,
                    std::span<const uint8_t> cut, double gamma, double lambda,
                    std::span<float> advantage, std::span<float> ret);

/// Ridge regression of returns on [clip(x, +-10), clip(x, +-10)^2, t/100, (t/100)^2,
/// (t/100)^3, 1], x the policy's input row and t a step index (reg 1e-5, x10 while the solve
/// is not finite).
class LinearFeatureBaseline {
 public:
  /// Fits on rows `rows` of x (R, in) with step indices t and targets y.
  void fit(const nn::Mat& x, std::span<const int> t, std::span<const float> y,
           std::span<const int> rows);
  /// Predictions for `rows`, written to out[row].
  void predict(const nn::Mat& x, std::span<const int> t, std::span<const int> rows,
               std::span<float> out) const;
  /// The fitted coefficients (features in the order above).
  const std::vector<double>& coefficients() const { return w_; }

 private:
  static void features(const float* x, int in, int t, double* f);
  std::vector<double> w_;
};

}  // namespace ocean
