#include "agents/dist/normal.h"

#include <cmath>
#include <numbers>

namespace ocean::dist {

using nn::Axis;

template <class T>
void fill_normal(Matrix<T>& eps, Eigen::Index rows, Eigen::Index cols, Rng& rng) {
  eps.resize(rows, cols);
  for (Eigen::Index i = 0; i < eps.size(); ++i) eps.data()[i] = static_cast<T>(rng.normal());
}

template <class T>
Var normal_rsample(Tape<T>& tape, Var mean, Var var, const Matrix<T>& eps) {
  return tape.add(mean, tape.mul(tape.sqrt(var), tape.input(eps)));
}

template <class T>
Var normal_log_prob(Tape<T>& tape, Var x, Var mean, Var var) {
  const Var d = tape.sub(x, mean);
  const Var e = tape.add(tape.div(tape.square(d), var), tape.log(var));  // (R, D)
  const T cols = static_cast<T>(tape.value(x).cols());
  return tape.affine(tape.sum(e, Axis::kCols), T(-0.5),
                     T(-0.5) * cols * static_cast<T>(std::log(2 * std::numbers::pi)));
}

template <class T>
Var normal_kl(Tape<T>& tape, Var mean_q, Var var_q, Var mean_p, Var var_p) {
  const Var d = tape.sub(mean_q, mean_p);
  const Var ratio = tape.div(tape.add(var_q, tape.square(d)), var_p);
  const Var e = tape.add(tape.sub(tape.log(var_p), tape.log(var_q)), ratio);  // (R, D)
  const T cols = static_cast<T>(tape.value(e).cols());
  return tape.affine(tape.sum(e, Axis::kCols), T(0.5), T(-0.5) * cols);
}

template <class T>
Var normal_kl_to_centered(Tape<T>& tape, Var mean, Var var, T prior_var) {
  // Per entry: (var + mean^2) / prior_var - log var, then the constants once per row.
  const Var e = tape.sub(tape.affine(tape.add(var, tape.square(mean)), T(1) / prior_var),
                         tape.log(var));  // (R, D)
  const T cols = static_cast<T>(tape.value(mean).cols());
  return tape.affine(tape.sum(e, Axis::kCols), T(0.5),
                     T(0.5) * cols * (std::log(prior_var) - T(1)));
}

template void fill_normal<float>(Matrix<float>&, Eigen::Index, Eigen::Index, Rng&);
template void fill_normal<double>(Matrix<double>&, Eigen::Index, Eigen::Index, Rng&);
template Var normal_rsample<float>(Tape<float>&, Var, Var, const Matrix<float>&);
template Var normal_rsample<double>(Tape<double>&, Var, Var, const Matrix<double>&);
template Var normal_log_prob<float>(Tape<float>&, Var, Var, Var);
template Var normal_log_prob<double>(Tape<double>&, Var, Var, Var);
template Var normal_kl<float>(Tape<float>&, Var, Var, Var, Var);
template Var normal_kl<double>(Tape<double>&, Var, Var, Var, Var);
template Var normal_kl_to_centered<float>(Tape<float>&, Var, Var, float);
template Var normal_kl_to_centered<double>(Tape<double>&, Var, Var, double);

}  // namespace ocean::dist
