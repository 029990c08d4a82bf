#include "agents/dist/tanh_normal.h"

#include <cmath>
#include <numbers>

namespace ocean::dist {

using nn::Axis;

template <class T>
TanhNormalSample tanh_normal_rsample(Tape<T>& tape, Var mean, Var log_std, const Matrix<T>& eps,
                                     TanhCorrection correction) {
  const Var ls = tape.clamp(log_std, T(kLogStdMin), T(kLogStdMax));  // (B, A)
  const Var noise = tape.input(eps);
  const Var u = tape.add(mean, tape.mul(tape.exp(ls), noise));
  const Var a = tape.tanh(u);
  // Per entry, the negative of log pi's summand without its constant:
  // log std + eps^2 / 2 + log(1 - tanh(u)^2) [+ 1e-6 inside the log for kPearl].
  Var neg;
  T shift;  // the constant of each summand, added once per row after the sum
  if (correction == TanhCorrection::kPearl) {
    const Var log_jac = tape.log(tape.affine(tape.square(a), T(-1), T(1 + 1e-6)));
    neg = tape.add(tape.add(ls, log_jac), tape.affine(tape.square(noise), T(0.5)));
    shift = T(0);
  } else {
    // log(1 - tanh(u)^2) = 2 (log 2 - u - softplus(-2u)): record u + softplus(-2u) only.
    const Var s = tape.add(u, tape.softplus(tape.affine(u, T(-2))));
    neg = tape.add(tape.sub(ls, tape.affine(s, T(2))), tape.affine(tape.square(noise), T(0.5)));
    shift = T(2 * std::numbers::ln2);
  }
  const T dims = static_cast<T>(tape.value(mean).cols());
  const T c = dims * (T(0.5) * static_cast<T>(std::log(2 * std::numbers::pi)) + shift);
  const Var log_prob = tape.affine(tape.sum(neg, Axis::kCols), T(-1), -c);
  return {u, a, log_prob};
}

template <class T>
Var tanh_normal_mode(Tape<T>& tape, Var mean) {
  return tape.tanh(mean);
}

template TanhNormalSample tanh_normal_rsample<float>(Tape<float>&, Var, Var, const Matrix<float>&,
                                                     TanhCorrection);
template TanhNormalSample tanh_normal_rsample<double>(Tape<double>&, Var, Var,
                                                      const Matrix<double>&, TanhCorrection);
template Var tanh_normal_mode<float>(Tape<float>&, Var);
template Var tanh_normal_mode<double>(Tape<double>&, Var);

}  // namespace ocean::dist
