#include "agents/nn/optim.h"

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
    auto g = p.grad.array();
    auto m = m_[i].array();
    auto v = v_[i].array();
    m = b1 * m + (T(1) - b1) * g;
    v = b2 * v + (T(1) - b2) * g.square();
    p.value.array() -= step * m / (v.sqrt() * inv_sqrt_c2 + eps);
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
