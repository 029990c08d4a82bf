#include "agents/dist/categorical.h"

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

namespace ocean::dist {

using nn::Axis;

namespace {

// Applies a row-wise op to each group of `dim` columns and puts the results side by side.
template <class T, class Op>
Var per_group(Tape<T>& tape, Var a, int dim, Op op) {
  const Eigen::Index cols = tape.value(a).cols();
  if (dim < 1 || cols % dim != 0)
    throw std::invalid_argument("group of " + std::to_string(dim) + " columns does not divide " +
                                std::to_string(cols) + " columns");
  if (cols == dim) return op(a);
  std::vector<Var> parts;
  parts.reserve(static_cast<size_t>(cols / dim));
  for (Eigen::Index start = 0; start < cols; start += dim)
    parts.push_back(op(tape.slice_cols(a, start, dim)));
  return tape.concat(parts);
}

}  // namespace

template <class T>
Var group_softmax(Tape<T>& tape, Var a, int dim) {
  return per_group(tape, a, dim, [&](Var x) { return tape.softmax(x); });
}

template <class T>
Var group_log_softmax(Tape<T>& tape, Var a, int dim) {
  return per_group(tape, a, dim, [&](Var x) { return tape.log_softmax(x); });
}

template <class T>
void fill_gumbel(Matrix<T>& g, Eigen::Index rows, Eigen::Index cols, Rng& rng) {
  g.resize(rows, cols);
  for (Eigen::Index i = 0; i < g.size(); ++i)
    g.data()[i] = static_cast<T>(-std::log(-std::log(rng.uniform_open())));
}

template <class T>
Var gumbel_softmax(Tape<T>& tape, Var log_p, const Matrix<T>& g, T tau, int dim) {
  return group_softmax(tape, tape.affine(tape.add(log_p, tape.input(g)), T(1) / tau), dim);
}

template <class T>
Var categorical_kl_uniform(Tape<T>& tape, Var log_p, int dim) {
  const Var p = tape.exp(log_p);
  const Var e = tape.mul(p, tape.affine(log_p, T(1), static_cast<T>(std::log(dim))));
  return tape.sum(e, Axis::kCols);
}

template <class T>
Var categorical_kl(Tape<T>& tape, Var log_p, Var log_q) {
  return tape.sum(tape.mul(tape.exp(log_p), tape.sub(log_p, log_q)), Axis::kCols);
}

template Var group_softmax<float>(Tape<float>&, Var, int);
template Var group_softmax<double>(Tape<double>&, Var, int);
template Var group_log_softmax<float>(Tape<float>&, Var, int);
template Var group_log_softmax<double>(Tape<double>&, Var, int);
template void fill_gumbel<float>(Matrix<float>&, Eigen::Index, Eigen::Index, Rng&);
template void fill_gumbel<double>(Matrix<double>&, Eigen::Index, Eigen::Index, Rng&);
template Var gumbel_softmax<float>(Tape<float>&, Var, const Matrix<float>&, float, int);
template Var gumbel_softmax<double>(Tape<double>&, Var, const Matrix<double>&, double, int);
template Var categorical_kl_uniform<float>(Tape<float>&, Var, int);
template Var categorical_kl_uniform<double>(Tape<double>&, Var, int);
template Var categorical_kl<float>(Tape<float>&, Var, Var);
template Var categorical_kl<double>(Tape<double>&, Var, Var);

}  // namespace ocean::dist
