#include "agents/nn/optim.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace ocean::nn {

template <class T>
Adam<T>::Adam(ParamList<T> params, Options options)
    : params_(std::move(params)), options_(options) {
  for (Param<T>* p : params_) {
    m_.push_back(Matrix<T>::Zero(p->value.rows(), p->value.cols()));
    v_.push_back(Matrix<T>::Zero(p->value.rows(), p->value.cols()));
  }
}

template <class T>
Adam<T>::Adam() : Adam(ParamList<T>{}, Options{}) {}

template <class T>
void Adam<T>::step() {
  ++t_;
  const double c1 = 1.0 - std::pow(options_.beta1, t_);
  const double c2 = 1.0 - std::pow(options_.beta2, t_);
  const T b1 = T(options_.beta1), b2 = T(options_.beta2);
  const T step = T(options_.lr / c1);
  const T inv_sqrt_c2 = T(1.0 / std::sqrt(c2));
  const T eps = T(options_.eps);
  for (size_t i = 0; i < params_.size(); ++i) {
    Param<T>& p = *params_[i];
    if (p.grad.size() != p.value.size()) continue;  // never reached by a gradient
    // In chunks that stay in the L1 cache: one trip through memory for the four arrays of a
    // large parameter (OCEAN's block input weights) instead of three; the same arithmetic.
    constexpr Eigen::Index kChunk = 1024;
    const Eigen::Index size = p.value.size();
    for (Eigen::Index at = 0; at < size; at += kChunk) {
      const Eigen::Index len = std::min(kChunk, size - at);
      const auto g = Eigen::Map<const Eigen::Array<T, Eigen::Dynamic, 1>>(p.grad.data() + at, len);
      auto m = Eigen::Map<Eigen::Array<T, Eigen::Dynamic, 1>>(m_[i].data() + at, len);
      auto v = Eigen::Map<Eigen::Array<T, Eigen::Dynamic, 1>>(v_[i].data() + at, len);
      auto w = Eigen::Map<Eigen::Array<T, Eigen::Dynamic, 1>>(p.value.data() + at, len);
      m = b1 * m + (T(1) - b1) * g;
      v = b2 * v + (T(1) - b2) * g.square();
      w -= step * m / (v.sqrt() * inv_sqrt_c2 + eps);
    }
  }
}

template <class T>
void Adam<T>::zero_grad() {
  for (Param<T>* p : params_) p->zero_grad();
}

template <class T>
double clip_grad_norm(const ParamList<T>& params, double max_norm) {
  double sq = 0;
  for (const Param<T>* p : params) sq += static_cast<double>(p->grad.squaredNorm());
  const double norm = std::sqrt(sq);
  if (norm > max_norm) {
    const T f = T(max_norm / (norm + 1e-6));
    for (Param<T>* p : params) p->grad *= f;
  }
  return norm;
}

template <class T>
void polyak_update(const ParamList<T>& source, const ParamList<T>& target, double tau) {
  if (source.size() != target.size())
    throw std::invalid_argument("polyak_update: parameter lists differ in length");
  const T a = T(tau), b = T(1.0 - tau);
  for (size_t i = 0; i < source.size(); ++i)
    target[i]->value = a * source[i]->value + b * target[i]->value;
}

template <class T>
void copy_values(const ParamList<T>& source, const ParamList<T>& target) {
  if (source.size() != target.size())
    throw std::invalid_argument("copy_values: parameter lists differ in length");
  for (size_t i = 0; i < source.size(); ++i) target[i]->value = source[i]->value;
}

template class Adam<float>;
template class Adam<double>;
template double clip_grad_norm<float>(const ParamList<float>&, double);
template double clip_grad_norm<double>(const ParamList<double>&, double);
template void polyak_update<float>(const ParamList<float>&, const ParamList<float>&, double);
template void polyak_update<double>(const ParamList<double>&, const ParamList<double>&, double);
template void copy_values<float>(const ParamList<float>&, const ParamList<float>&);
template void copy_values<double>(const ParamList<double>&, const ParamList<double>&);

}  // namespace ocean::nn
