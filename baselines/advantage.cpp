#include "baselines/advantage.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

namespace ocean {

void discounted_gae(std::span<const float> reward, std::span<const float> value,
                    std::span<const uint8_t> cut, double gamma, double lambda,
                    std::span<float> advantage, std::span<float> ret) {
  const size_t T = reward.size();
  double next_value = 0, next_adv = 0, next_ret = 0;
  for (size_t k = T; k-- > 0;) {
    const double keep = (cut[k] || k + 1 == T) ? 0.0 : 1.0;
    const double delta = reward[k] + gamma * keep * next_value - value[k];
    next_adv = delta + gamma * lambda * keep * next_adv;
    next_ret = reward[k] + gamma * keep * next_ret;
    next_value = value[k];
    advantage[k] = float(next_adv);
    ret[k] = float(next_ret);
  }
}

void LinearFeatureBaseline::features(const float* x, int in, int t, double* f) {
  for (int j = 0; j < in; ++j) {
    const double c = std::clamp(double(x[j]), -10.0, 10.0);
    f[j] = c;
    f[in + j] = c * c;
  }
  const double s = t / 100.0;
  f[2 * in] = s;
  f[2 * in + 1] = s * s;
  f[2 * in + 2] = s * s * s;
  f[2 * in + 3] = 1.0;
}

void LinearFeatureBaseline::fit(const nn::Mat& x, std::span<const int> t, std::span<const float> y,
                                std::span<const int> rows) {
  const int in = int(x.cols()), F = 2 * in + 4;
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(F, F);
  Eigen::VectorXd b = Eigen::VectorXd::Zero(F);
  Eigen::VectorXd f(F);
  for (int r : rows) {
    features(&x(r, 0), in, t[size_t(r)], f.data());
    A.selfadjointView<Eigen::Lower>().rankUpdate(f);
    b += f * double(y[size_t(r)]);
  }
  A = A.selfadjointView<Eigen::Lower>();
  Eigen::VectorXd w;
  double reg = 1e-5;
  for (int attempt = 0; attempt < 5; ++attempt, reg *= 10) {
    w = (A + reg * Eigen::MatrixXd::Identity(F, F)).ldlt().solve(b);
    if (w.allFinite()) break;
  }
  w_.assign(w.data(), w.data() + F);
}

void LinearFeatureBaseline::predict(const nn::Mat& x, std::span<const int> t,
                                    std::span<const int> rows, std::span<float> out) const {
  const int in = int(x.cols()), F = 2 * in + 4;
  std::vector<double> f(static_cast<size_t>(F));
  for (int r : rows) {
    features(&x(r, 0), in, t[size_t(r)], f.data());
    double v = 0;
    for (int j = 0; j < F; ++j) v += w_[size_t(j)] * f[size_t(j)];
    out[size_t(r)] = float(v);
  }
}

}  // namespace ocean
