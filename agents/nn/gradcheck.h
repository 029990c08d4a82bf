#pragma once
// Finite-difference gradient checking for tests: compares the tape's gradient of a scalar loss
// with central differences, in double precision.

#include <algorithm>
#include <cmath>
#include <vector>

#include "agents/nn/tape.h"

namespace ocean::nn {

/// Largest error over all entries of `params` between backward()'s gradient of the loss that
/// `build(tape)` records and the central difference (f(p + eps) - f(p - eps)) / 2 eps. The error
/// of an entry is |analytic - numeric| / max(1, |analytic|, |numeric|).
template <class Build>
double gradient_error(const ParamList<double>& params, Build&& build, double eps = 1e-6) {
  Tape<double> tape;
  for (Param<double>* p : params) p->zero_grad();
  tape.clear();
  tape.backward(build(tape));
  std::vector<Matrix<double>> analytic;
  for (Param<double>* p : params) analytic.push_back(p->grad);
  auto loss = [&] {
    tape.clear();
    return tape.scalar(build(tape));
  };
  double worst = 0;
  for (size_t k = 0; k < params.size(); ++k) {
    Matrix<double>& v = params[k]->value;
    for (Eigen::Index i = 0; i < v.size(); ++i) {
      const double x = v.data()[i];
      v.data()[i] = x + eps;
      const double up = loss();
      v.data()[i] = x - eps;
      const double down = loss();
      v.data()[i] = x;
      const double numeric = (up - down) / (2 * eps);
      const double a = analytic[k].data()[i];
      worst =
          std::max(worst, std::abs(a - numeric) / std::max({1.0, std::abs(a), std::abs(numeric)}));
    }
  }
  return worst;
}

}  // namespace ocean::nn
