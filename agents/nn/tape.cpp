#include "agents/nn/tape.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace ocean::nn {

double digamma(double x) {
  double result = 0.0;
  while (x < 10.0) {  // psi(x) = psi(x + 1) - 1/x
    result -= 1.0 / x;
    x += 1.0;
  }
  const double f = 1.0 / (x * x);
  // Asymptotic series: log x - 1/(2x) - sum B_2k / (2k x^2k).
  result += std::log(x) - 0.5 / x -
            f * (1.0 / 12 - f * (1.0 / 120 - f * (1.0 / 252 - f * (1.0 / 240 - f * (1.0 / 132)))));
  return result;
}

double trigamma(double x) {
  double result = 0.0;
  while (x < 10.0) {  // psi'(x) = psi'(x + 1) + 1/x^2
    result += 1.0 / (x * x);
    x += 1.0;
  }
  const double f = 1.0 / (x * x);
  // Asymptotic series: 1/x + 1/(2x^2) + sum B_2k / x^(2k+1).
  result += 1.0 / x + f / 2.0 +
            f / x * (1.0 / 6 - f * (1.0 / 30 - f * (1.0 / 42 - f * (1.0 / 30 - f * (5.0 / 66)))));
  return result;
}

namespace {

// Copies x (shape (1, C), (R, 1), (1, 1) or (R, C)) broadcast to (R, C) into out.
template <class M>
void expand(const M& x, Eigen::Index rows, Eigen::Index cols, M& out) {
  out.resize(rows, cols);
  if (x.rows() == rows && x.cols() == cols)
    out = x;
  else if (x.rows() == 1 && x.cols() == cols)
    out.rowwise() = x.row(0);
  else if (x.cols() == 1 && x.rows() == rows)
    out.colwise() = x.col(0);
  else
    out.setConstant(x(0, 0));
}

bool broadcastable(Eigen::Index r, Eigen::Index c, Eigen::Index rows, Eigen::Index cols) {
  return (r == rows || r == 1) && (c == cols || c == 1);
}

std::string shape(Eigen::Index r, Eigen::Index c) {
  return "(" + std::to_string(r) + ", " + std::to_string(c) + ")";
}

}  // namespace

template <class T>
typename Tape<T>::Node& Tape<T>::push(Op op, int a, int b) {
  if (size_ == static_cast<int>(nodes_.size())) nodes_.emplace_back();
  Node& n = nodes_[size_++];
  n.op = op;
  n.a = a;
  n.b = b;
  n.c = -1;
  n.param = nullptr;
  n.direct = false;  // a reused slot may have held a direct parameter (grad() reads this)
  n.requires_grad = (a >= 0 && nodes_[a].requires_grad) || (b >= 0 && nodes_[b].requires_grad);
  return n;
}

template <class T>
const typename Tape<T>::M& Tape<T>::value(Var v) const {
  const Node& n = nodes_[v.id];
  if (n.op == Op::kParam) return n.param->value;
  if (n.op == Op::kDetach) return value(Var{n.a});
  return n.val;
}

template <class T>
Var Tape<T>::param(Param<T>& p, bool requires_grad) {
  for (const auto& [q, id] : params_)
    if (q == &p && nodes_[id].requires_grad == requires_grad) return Var{id};
  params_.emplace_back(&p, size_);
  Node& n = push(Op::kParam);
  n.param = &p;
  n.requires_grad = requires_grad;
  return Var{size_ - 1};
}

template <class T>
Var Tape<T>::input(const M& x, bool requires_grad) {
  Node& n = push(Op::kInput);
  n.val = x;
  n.requires_grad = requires_grad;
  return Var{size_ - 1};
}

template <class T>
Var Tape<T>::fill(Eigen::Index rows, Eigen::Index cols, T value) {
  Node& n = push(Op::kInput);
  n.val.setConstant(rows, cols, value);
  return Var{size_ - 1};
}

template <class T>
Var Tape<T>::matmul(Var a, Var b) {
  const M& va = value(a);
  const M& vb = value(b);
  if (va.cols() != vb.rows())
    throw std::invalid_argument("matmul: shapes " + shape(va.rows(), va.cols()) + " x " +
                                shape(vb.rows(), vb.cols()));
  Node& n = push(Op::kMatmul, a.id, b.id);
  gemm(n.val, value(a), false, value(b), false, false);
  return Var{size_ - 1};
}

template <class T>
Var Tape<T>::matmul(Var a, Var b, bool transpose_a, bool transpose_b) {
  if (!transpose_a && !transpose_b) return matmul(a, b);
  const M& va = value(a);
  const M& vb = value(b);
  const Eigen::Index ka = transpose_a ? va.rows() : va.cols();
  const Eigen::Index kb = transpose_b ? vb.cols() : vb.rows();
  if (ka != kb)
    throw std::invalid_argument("matmul: shapes " + shape(va.rows(), va.cols()) +
                                (transpose_a ? "^T" : "") + " x " + shape(vb.rows(), vb.cols()) +
                                (transpose_b ? "^T" : ""));
  Node& n = push(Op::kMatmulT, a.id, b.id);
  n.i0 = transpose_a;
  n.i1 = transpose_b;
  gemm(n.val, value(a), transpose_a, value(b), transpose_b, false);
  return Var{size_ - 1};
}

template <class T>
Var Tape<T>::linear(Var x, Var w, Var b) {
  const M& vx = value(x);
  const M& vw = value(w);
  const M& vb = value(b);
  if (vx.cols() != vw.rows() || vb.rows() != 1 || vb.cols() != vw.cols())
    throw std::invalid_argument("linear: x " + shape(vx.rows(), vx.cols()) + ", w " +
                                shape(vw.rows(), vw.cols()) + ", b " + shape(vb.rows(), vb.cols()));
  Node& n = push(Op::kLinear, x.id, w.id);
  n.c = b.id;
  n.requires_grad = n.requires_grad || nodes_[b.id].requires_grad;
  // The bias first, then the product added onto it: Eigen's assigning product would zero the
  // output before adding into it, and the bias would take another pass.
  // (push() may move the nodes: the operands are looked up again.)
  n.val.resize(value(x).rows(), value(w).cols());
  n.val.rowwise() = value(b).row(0);
  gemm(n.val, value(x), false, value(w), false, true);
  return Var{size_ - 1};
}

template <class T>
Var Tape<T>::binary(Op op, Var a, Var b) {
  const Eigen::Index rows = std::max(value(a).rows(), value(b).rows());
  const Eigen::Index cols = std::max(value(a).cols(), value(b).cols());
  if (!broadcastable(value(a).rows(), value(a).cols(), rows, cols) ||
      !broadcastable(value(b).rows(), value(b).cols(), rows, cols))
    throw std::invalid_argument("elementwise op: shapes " +
                                shape(value(a).rows(), value(a).cols()) + " and " +
                                shape(value(b).rows(), value(b).cols()) + " do not broadcast");
  Node& n = push(op, a.id, b.id);
  expand(value(a), rows, cols, n.aux);
  expand(value(b), rows, cols, n.tmp);
  auto x = n.aux.array();
  auto y = n.tmp.array();
  n.val.resize(rows, cols);  // assignments below go through array views, which do not resize
  switch (op) {
    case Op::kAdd:
      n.val.array() = x + y;
      break;
    case Op::kSub:
      n.val.array() = x - y;
      break;
    case Op::kMul:
      n.val.array() = x * y;
      break;
    case Op::kDiv:
      n.val.array() = x / y;
      break;
    case Op::kMin:
      n.val.array() = x.min(y);
      break;
    case Op::kMax:
      n.val.array() = x.max(y);
      break;
    default:
      break;
  }
  return Var{size_ - 1};
}

template <class T>
Var Tape<T>::add(Var a, Var b) {
  return binary(Op::kAdd, a, b);
}
template <class T>
Var Tape<T>::sub(Var a, Var b) {
  return binary(Op::kSub, a, b);
}
template <class T>
Var Tape<T>::mul(Var a, Var b) {
  return binary(Op::kMul, a, b);
}
template <class T>
Var Tape<T>::div(Var a, Var b) {
  return binary(Op::kDiv, a, b);
}
template <class T>
Var Tape<T>::minimum(Var a, Var b) {
  return binary(Op::kMin, a, b);
}
template <class T>
Var Tape<T>::maximum(Var a, Var b) {
  return binary(Op::kMax, a, b);
}

template <class T>
Var Tape<T>::affine(Var a, T scale, T shift) {
  Node& n = push(Op::kAffine, a.id);
  n.s0 = scale;
  n.s1 = shift;
  n.val = (scale * value(a).array() + shift).matrix();
  return Var{size_ - 1};
}

template <class T>
Var Tape<T>::unary(Op op, Var a) {
  Node& n = push(op, a.id);
  const auto x = value(a).array();
  n.val.resize(value(a).rows(), value(a).cols());
  auto y = n.val.array();
  switch (op) {
    case Op::kRelu:
      y = x.max(T(0));
      break;
    case Op::kTanh:
      y = x.tanh();
      break;
    case Op::kSigmoid:
      y = T(1) / (T(1) + (-x).exp());
      break;
    case Op::kExp:
      y = x.exp();
      break;
    case Op::kLog:
      y = x.log();
      break;
    case Op::kSoftplus:
      y = x.max(T(0)) + (-x.abs()).exp().log1p();
      n.aux = (T(1) / (T(1) + (-x).exp())).matrix();
      break;
    case Op::kSquare:
      y = x.square();
      break;
    case Op::kSqrt:
      y = x.sqrt();
      break;
    case Op::kLgamma:
      n.aux.resize(x.rows(), x.cols());
      for (Eigen::Index i = 0; i < x.size(); ++i) {
        n.val.data()[i] = static_cast<T>(std::lgamma(static_cast<double>(value(a).data()[i])));
        n.aux.data()[i] = static_cast<T>(nn::digamma(static_cast<double>(value(a).data()[i])));
      }
      break;
    case Op::kDigamma:
      n.aux.resize(x.rows(), x.cols());
      for (Eigen::Index i = 0; i < x.size(); ++i) {
        n.val.data()[i] = static_cast<T>(nn::digamma(static_cast<double>(value(a).data()[i])));
        n.aux.data()[i] = static_cast<T>(trigamma(static_cast<double>(value(a).data()[i])));
      }
      break;
    default:
      break;
  }
  return Var{size_ - 1};
}

template <class T>
Var Tape<T>::relu(Var a) {
  return unary(Op::kRelu, a);
}
template <class T>
Var Tape<T>::tanh(Var a) {
  return unary(Op::kTanh, a);
}
template <class T>
Var Tape<T>::sigmoid(Var a) {
  return unary(Op::kSigmoid, a);
}
template <class T>
Var Tape<T>::exp(Var a) {
  return unary(Op::kExp, a);
}
template <class T>
Var Tape<T>::log(Var a) {
  return unary(Op::kLog, a);
}
template <class T>
Var Tape<T>::softplus(Var a) {
  return unary(Op::kSoftplus, a);
}
template <class T>
Var Tape<T>::square(Var a) {
  return unary(Op::kSquare, a);
}
template <class T>
Var Tape<T>::sqrt(Var a) {
  return unary(Op::kSqrt, a);
}
template <class T>
Var Tape<T>::lgamma(Var a) {
  return unary(Op::kLgamma, a);
}
template <class T>
Var Tape<T>::digamma(Var a) {
  return unary(Op::kDigamma, a);
}

template <class T>
Var Tape<T>::clamp(Var a, T lo, T hi) {
  Node& n = push(Op::kClamp, a.id);
  n.s0 = lo;
  n.s1 = hi;
  n.val = value(a).cwiseMax(lo).cwiseMin(hi);
  return Var{size_ - 1};
}

template <class T>
Var Tape<T>::pointwise(Var a, const M& value_, const M& derivative) {
  const M& va = value(a);
  if (value_.rows() != va.rows() || value_.cols() != va.cols() || derivative.rows() != va.rows() ||
      derivative.cols() != va.cols())
    throw std::invalid_argument("pointwise: value and derivative must have the operand's shape " +
                                shape(va.rows(), va.cols()));
  Node& n = push(Op::kPointwise, a.id);
  n.val = value_;
  n.aux = derivative;
  return Var{size_ - 1};
}

template <class T>
Var Tape<T>::softmax(Var a) {
  Node& n = push(Op::kSoftmax, a.id);
  const M& x = value(a);
  n.val.resize(x.rows(), x.cols());
  for (Eigen::Index r = 0; r < x.rows(); ++r) {
    n.val.row(r) = (x.row(r).array() - x.row(r).maxCoeff()).exp().matrix();
    n.val.row(r) /= n.val.row(r).sum();
  }
  return Var{size_ - 1};
}

template <class T>
Var Tape<T>::log_softmax(Var a) {
  Node& n = push(Op::kLogSoftmax, a.id);
  const M& x = value(a);
  n.val.resize(x.rows(), x.cols());
  for (Eigen::Index r = 0; r < x.rows(); ++r) {
    const T m = x.row(r).maxCoeff();
    const T lse = m + std::log((x.row(r).array() - m).exp().sum());
    n.val.row(r).array() = x.row(r).array() - lse;
  }
  n.aux = n.val.array().exp().matrix();
  return Var{size_ - 1};
}

template <class T>
Var Tape<T>::sum(Var a, Axis axis) {
  Node& n = push(Op::kSum, a.id);
  n.axis = axis;
  const M& x = value(a);
  if (axis == Axis::kRows)
    n.val = x.colwise().sum();
  else if (axis == Axis::kCols)
    n.val = x.rowwise().sum();
  else
    n.val.setConstant(1, 1, x.sum());
  return Var{size_ - 1};
}

template <class T>
Var Tape<T>::mean(Var a, Axis axis) {
  Node& n = push(Op::kMean, a.id);
  n.axis = axis;
  const M& x = value(a);
  if (axis == Axis::kRows)
    n.val = x.colwise().mean();
  else if (axis == Axis::kCols)
    n.val = x.rowwise().mean();
  else
    n.val.setConstant(1, 1, x.mean());
  return Var{size_ - 1};
}

template <class T>
Var Tape<T>::concat(std::span<const Var> parts) {
  if (parts.empty()) throw std::invalid_argument("concat: no parts");
  const Eigen::Index rows = value(parts[0]).rows();
  Eigen::Index cols = 0;
  for (Var p : parts) {
    if (value(p).rows() != rows)
      throw std::invalid_argument("concat: parts have " + std::to_string(rows) + " and " +
                                  std::to_string(value(p).rows()) + " rows");
    cols += value(p).cols();
  }
  Node& n = push(Op::kConcat);
  n.list.clear();
  for (Var p : parts) {
    n.list.push_back(p.id);
    n.requires_grad = n.requires_grad || nodes_[p.id].requires_grad;
  }
  n.val.resize(rows, cols);
  Eigen::Index at = 0;
  for (Var p : parts) {
    const M& v = value(p);
    n.val.middleCols(at, v.cols()) = v;
    at += v.cols();
  }
  return Var{size_ - 1};
}

template <class T>
Var Tape<T>::concat_rows(std::span<const Var> parts) {
  if (parts.empty()) throw std::invalid_argument("concat_rows: no parts");
  const Eigen::Index cols = value(parts[0]).cols();
  Eigen::Index rows = 0;
  for (Var p : parts) {
    if (value(p).cols() != cols)
      throw std::invalid_argument("concat_rows: parts have " + std::to_string(cols) + " and " +
                                  std::to_string(value(p).cols()) + " columns");
    rows += value(p).rows();
  }
  Node& n = push(Op::kConcatRows);
  n.list.clear();
  for (Var p : parts) {
    n.list.push_back(p.id);
    n.requires_grad = n.requires_grad || nodes_[p.id].requires_grad;
  }
  n.val.resize(rows, cols);
  Eigen::Index at = 0;
  for (Var p : parts) {
    const M& v = value(p);
    n.val.middleRows(at, v.rows()) = v;
    at += v.rows();
  }
  return Var{size_ - 1};
}

template <class T>
Var Tape<T>::slice_cols(Var a, Eigen::Index start, Eigen::Index count) {
  if (start < 0 || count < 0 || start + count > value(a).cols())
    throw std::invalid_argument("slice_cols: columns [" + std::to_string(start) + ", " +
                                std::to_string(start + count) + ") of " +
                                std::to_string(value(a).cols()));
  Node& n = push(Op::kSliceCols, a.id);
  n.i0 = start;
  n.i1 = count;
  n.val = value(a).middleCols(start, count);
  return Var{size_ - 1};
}

template <class T>
Var Tape<T>::slice_rows(Var a, Eigen::Index start, Eigen::Index count) {
  if (start < 0 || count < 0 || start + count > value(a).rows())
    throw std::invalid_argument("slice_rows: rows [" + std::to_string(start) + ", " +
                                std::to_string(start + count) + ") of " +
                                std::to_string(value(a).rows()));
  Node& n = push(Op::kSliceRows, a.id);
  n.i0 = start;
  n.i1 = count;
  n.val = value(a).middleRows(start, count);
  return Var{size_ - 1};
}

template <class T>
Var Tape<T>::gather_rows(Var a, std::span<const int> index) {
  const Eigen::Index rows = value(a).rows();
  for (int i : index)
    if (i < 0 || i >= rows)
      throw std::invalid_argument("gather_rows: index " + std::to_string(i) + " outside [0, " +
                                  std::to_string(rows) + ")");
  Node& n = push(Op::kGather, a.id);
  n.list.assign(index.begin(), index.end());
  const M& x = value(a);
  n.val.resize(static_cast<Eigen::Index>(index.size()), x.cols());
  for (size_t i = 0; i < index.size(); ++i) n.val.row(i) = x.row(index[i]);
  return Var{size_ - 1};
}

template <class T>
Var Tape<T>::repeat_rows(Var a, Eigen::Index times) {
  Node& n = push(Op::kRepeat, a.id);
  n.i0 = times;
  const M& x = value(a);
  n.val.resize(x.rows() * times, x.cols());
  for (Eigen::Index r = 0; r < x.rows(); ++r)
    n.val.middleRows(r * times, times).rowwise() = x.row(r);
  return Var{size_ - 1};
}

template <class T>
Var Tape<T>::scatter_rows(Var a, std::span<const int> index, Eigen::Index rows) {
  if (Eigen::Index(index.size()) != value(a).rows())
    throw std::invalid_argument("scatter_rows: " + std::to_string(index.size()) + " indices for " +
                                std::to_string(value(a).rows()) + " rows");
  for (int i : index)
    if (i < 0 || i >= rows)
      throw std::invalid_argument("scatter_rows: index " + std::to_string(i) + " outside [0, " +
                                  std::to_string(rows) + ")");
  Node& n = push(Op::kScatterRows, a.id);
  n.list.assign(index.begin(), index.end());
  const M& x = value(a);
  n.val.setZero(rows, x.cols());
  for (size_t i = 0; i < index.size(); ++i) n.val.row(index[i]) += x.row(Eigen::Index(i));
  return Var{size_ - 1};
}

template <class T>
Var Tape<T>::sum_row_blocks(Var a, Eigen::Index times) {
  const Eigen::Index rows = value(a).rows();
  if (times < 1 || rows % times != 0)
    throw std::invalid_argument("sum_row_blocks: blocks of " + std::to_string(times) +
                                " do not divide " + std::to_string(rows) + " rows");
  Node& n = push(Op::kSumRowBlocks, a.id);
  n.i0 = times;
  const M& x = value(a);
  n.val.resize(rows / times, x.cols());
  for (Eigen::Index r = 0; r < rows / times; ++r)
    n.val.row(r) = x.middleRows(r * times, times).colwise().sum();
  return Var{size_ - 1};
}

template <class T>
Var Tape<T>::detach(Var a) {
  Node& n = push(Op::kDetach, a.id);
  n.requires_grad = false;
  return Var{size_ - 1};
}

template <class T>
void Tape<T>::backward(Var loss) {
  const M& v = value(loss);
  if (v.rows() != 1 || v.cols() != 1)
    throw std::invalid_argument("backward: the loss must be (1, 1), got " +
                                shape(v.rows(), v.cols()));
  Node& n = nodes_[loss.id];
  for (int i = 0; i < size_; ++i) nodes_[i].has_grad = false;
  n.grad.setConstant(1, 1, T(1));
  n.has_grad = true;
  backward_from(loss.id);
}

template <class T>
void Tape<T>::backward(Var out, const M& seed) {
  const M& v = value(out);
  if (seed.rows() != v.rows() || seed.cols() != v.cols())
    throw std::invalid_argument("backward: seed shape " + shape(seed.rows(), seed.cols()) +
                                " differs from the node's " + shape(v.rows(), v.cols()));
  for (int i = 0; i < size_; ++i) nodes_[i].has_grad = false;
  nodes_[out.id].grad = seed;
  nodes_[out.id].has_grad = true;
  backward_from(out.id);
}

template <class T>
void Tape<T>::backward(std::span<const Var> outs, std::span<const M> seeds) {
  if (outs.size() != seeds.size())
    throw std::invalid_argument("backward: " + std::to_string(outs.size()) + " outputs and " +
                                std::to_string(seeds.size()) + " seeds");
  for (size_t k = 0; k < outs.size(); ++k) {
    const M& v = value(outs[k]);
    if (seeds[k].rows() != v.rows() || seeds[k].cols() != v.cols())
      throw std::invalid_argument("backward: seed shape " +
                                  shape(seeds[k].rows(), seeds[k].cols()) +
                                  " differs from the node's " + shape(v.rows(), v.cols()));
  }
  for (int i = 0; i < size_; ++i) nodes_[i].has_grad = false;
  int top = -1;
  for (size_t k = 0; k < outs.size(); ++k) {
    Node& n = nodes_[outs[k].id];
    if (n.has_grad) {
      n.grad += seeds[k];
    } else {
      n.grad = seeds[k];
      n.has_grad = true;
    }
    top = std::max(top, outs[k].id);
  }
  if (top >= 0) backward_from(top);
}

template <class T>
void Tape<T>::throw_not_reached(Var v) const {
  throw std::logic_error("Tape::grad: node " + std::to_string(v.id) +
                         (backward_out_ < 0
                              ? " has had no backward since the tape was cleared"
                              : " was recorded after the last backward's output, node " +
                                    std::to_string(backward_out_)));
}

template <class T>
void Tape<T>::backward_from(int out) {
  backward_out_ = out;
  // A parameter whose Param::grad already has its shape (zero_grad) takes its contributions
  // there directly: no gradient buffer of its own to zero, fill and add over afterwards. The
  // sums are the same, term for term, as adding the node's total into a zeroed Param::grad.
  for (int i = 0; i <= out; ++i) {
    Node& n = nodes_[i];
    n.direct = n.op == Op::kParam && n.requires_grad && !n.has_grad &&
               n.param->grad.rows() == n.param->value.rows() &&
               n.param->grad.cols() == n.param->value.cols();
  }
  for (int i = out; i >= 0; --i)
    if (nodes_[i].requires_grad && nodes_[i].has_grad && !nodes_[i].direct) backprop(i);
  for (int i = 0; i <= out; ++i) {
    Node& n = nodes_[i];
    if (!n.requires_grad || n.direct) continue;
    if (!n.has_grad && (n.op == Op::kInput || n.op == Op::kParam)) {
      const M& v = value(Var{i});
      n.grad.setZero(v.rows(), v.cols());
    }
    if (n.op == Op::kParam && n.has_grad) {
      Param<T>& p = *n.param;
      if (p.grad.rows() != p.value.rows() || p.grad.cols() != p.value.cols())
        p.grad = n.grad;
      else
        p.grad += n.grad;
    }
  }
}

template <class T>
void Tape<T>::backprop(int i) {
  Node& n = nodes_[i];
  const M& g = n.grad;
  // Adds `expr` into node k's gradient: the first contribution assigns, later ones add.
  // A direct parameter's gradient lives in its Param::grad (see backward_from).
  auto acc = [&](int k, const auto& expr) {
    Node& t = nodes_[k];
    if (!t.requires_grad) return;
    if (t.direct) {
      t.param->grad += expr;
    } else if (t.has_grad) {
      t.grad += expr;
    } else {
      t.grad = expr;
    }
    t.has_grad = true;
  };
  // Gives node k a zero gradient to add blocks into.
  auto zeroed = [&](int k) -> M& {
    Node& t = nodes_[k];
    if (t.direct) {
      t.has_grad = true;
      return t.param->grad;
    }
    if (!t.has_grad) {
      const M& v = value(Var{k});
      t.grad.setZero(v.rows(), v.cols());
      t.has_grad = true;
    }
    return t.grad;
  };
  // Adds a full-shape gradient G into operand k, summing over its broadcast dimensions.
  auto acc_reduced = [&](int k, const M& full) {
    const M& v = value(Var{k});
    if (v.rows() == full.rows() && v.cols() == full.cols())
      acc(k, full);
    else if (v.rows() == 1 && v.cols() == full.cols())
      acc(k, full.colwise().sum());
    else if (v.cols() == 1 && v.rows() == full.rows())
      acc(k, full.rowwise().sum());
    else
      acc(k, M::Constant(1, 1, full.sum()));
  };
  auto gemm_acc = [&](int k, const M& a, bool ta, const M& b, bool tb) {
    Node& t = nodes_[k];
    if (!t.requires_grad) return;
    if (t.direct)
      gemm(t.param->grad, a, ta, b, tb, true);
    else
      gemm(t.grad, a, ta, b, tb, t.has_grad);
    t.has_grad = true;
  };
  const auto ga = g.array();

  switch (n.op) {
    case Op::kParam:
    case Op::kInput:
    case Op::kDetach:
      break;
    case Op::kMatmul:  // C = A B: dA = dC B^T, dB = A^T dC
      gemm_acc(n.a, g, false, value(Var{n.b}), true);
      gemm_acc(n.b, value(Var{n.a}), true, g, false);
      break;
    case Op::kLinear:  // Y = X W + b: dX = dY W^T, dW = X^T dY, db = sum_rows dY
      gemm_acc(n.a, g, false, value(Var{n.b}), true);
      gemm_acc(n.b, value(Var{n.a}), true, g, false);
      acc(n.c, g.colwise().sum());
      break;
    case Op::kAdd:
    case Op::kSub:
    case Op::kMul:
    case Op::kDiv:
    case Op::kMin:
    case Op::kMax: {
      const auto x = n.aux.array();  // operands broadcast to the output's shape
      const auto y = n.tmp.array();
      M& full = n.tmp2;
      full.resize(g.rows(), g.cols());
      if (nodes_[n.a].requires_grad) {
        switch (n.op) {
          case Op::kMul:
            full.array() = ga * y;
            break;
          case Op::kDiv:
            full.array() = ga / y;
            break;
          case Op::kMin:
            full.array() = (x <= y).select(ga, T(0));
            break;
          case Op::kMax:
            full.array() = (x >= y).select(ga, T(0));
            break;
          default:
            full = g;
            break;
        }
        acc_reduced(n.a, full);
      }
      if (nodes_[n.b].requires_grad) {
        switch (n.op) {
          case Op::kSub:
            full = -g;
            break;
          case Op::kMul:
            full.array() = ga * x;
            break;
          case Op::kDiv:
            full.array() = -ga * n.val.array() / y;
            break;
          case Op::kMin:
            full.array() = (x <= y).select(T(0), ga);
            break;
          case Op::kMax:
            full.array() = (x >= y).select(T(0), ga);
            break;
          default:
            full = g;
            break;
        }
        acc_reduced(n.b, full);
      }
      break;
    }
    case Op::kAffine:
      acc(n.a, n.s0 * g);
      break;
    case Op::kRelu:
      acc(n.a, (n.val.array() > T(0)).select(ga, T(0)).matrix());
      break;
    case Op::kTanh:
      acc(n.a, (ga * (T(1) - n.val.array().square())).matrix());
      break;
    case Op::kSigmoid:
      acc(n.a, (ga * n.val.array() * (T(1) - n.val.array())).matrix());
      break;
    case Op::kExp:
      acc(n.a, (ga * n.val.array()).matrix());
      break;
    case Op::kLog:
      acc(n.a, (ga / value(Var{n.a}).array()).matrix());
      break;
    case Op::kSoftplus:
    case Op::kLgamma:
    case Op::kDigamma:
    case Op::kPointwise:
      acc(n.a, (ga * n.aux.array()).matrix());
      break;
    case Op::kSquare:
      acc(n.a, (T(2) * ga * value(Var{n.a}).array()).matrix());
      break;
    case Op::kSqrt:
      acc(n.a, (T(0.5) * ga / n.val.array()).matrix());
      break;
    case Op::kClamp: {
      const auto x = value(Var{n.a}).array();
      acc(n.a, ((x >= n.s0) && (x <= n.s1)).select(ga, T(0)).matrix());
      break;
    }
    case Op::kSoftmax: {  // dx = y * (g - sum_j g_j y_j)
      M& full = n.tmp2;
      full.resize(g.rows(), g.cols());
      for (Eigen::Index r = 0; r < g.rows(); ++r) {
        const T dot = g.row(r).dot(n.val.row(r));
        full.row(r).array() = n.val.row(r).array() * (g.row(r).array() - dot);
      }
      acc(n.a, full);
      break;
    }
    case Op::kLogSoftmax: {  // dx = g - softmax * sum_j g_j
      M& full = n.tmp2;
      full.resize(g.rows(), g.cols());
      for (Eigen::Index r = 0; r < g.rows(); ++r)
        full.row(r) = g.row(r) - n.aux.row(r) * g.row(r).sum();
      acc(n.a, full);
      break;
    }
    case Op::kSum:
    case Op::kMean: {
      const M& x = value(Var{n.a});
      M& full = n.tmp2;
      full.resize(x.rows(), x.cols());
      T scale = T(1);
      if (n.axis == Axis::kRows) {
        full.rowwise() = g.row(0);
        if (n.op == Op::kMean) scale = T(1) / T(x.rows());
      } else if (n.axis == Axis::kCols) {
        full.colwise() = g.col(0);
        if (n.op == Op::kMean) scale = T(1) / T(x.cols());
      } else {
        full.setConstant(g(0, 0));
        if (n.op == Op::kMean) scale = T(1) / T(x.size());
      }
      if (scale != T(1)) full *= scale;
      acc(n.a, full);
      break;
    }
    case Op::kConcat: {
      Eigen::Index at = 0;
      for (int k : n.list) {
        const Eigen::Index c = value(Var{k}).cols();
        acc(k, g.middleCols(at, c));
        at += c;
      }
      break;
    }
    case Op::kConcatRows: {
      Eigen::Index at = 0;
      for (int k : n.list) {
        const Eigen::Index r = value(Var{k}).rows();
        acc(k, g.middleRows(at, r));
        at += r;
      }
      break;
    }
    case Op::kSliceCols:
      if (nodes_[n.a].requires_grad) zeroed(n.a).middleCols(n.i0, n.i1) += g;
      break;
    case Op::kSliceRows:
      if (nodes_[n.a].requires_grad) zeroed(n.a).middleRows(n.i0, n.i1) += g;
      break;
    case Op::kGather:
      if (nodes_[n.a].requires_grad) {
        M& t = zeroed(n.a);
        for (size_t r = 0; r < n.list.size(); ++r) t.row(n.list[r]) += g.row(r);
      }
      break;
    case Op::kRepeat:
      if (nodes_[n.a].requires_grad) {
        M& t = zeroed(n.a);
        for (Eigen::Index r = 0; r < t.rows(); ++r)
          t.row(r) += g.middleRows(r * n.i0, n.i0).colwise().sum();
      }
      break;
    case Op::kMatmulT: {  // C = op(A) op(B)
      const bool ta = n.i0 != 0, tb = n.i1 != 0;
      const M& va = value(Var{n.a});
      const M& vb = value(Var{n.b});
      if (ta)  // dA = op(B) dC^T
        gemm_acc(n.a, vb, tb, g, true);
      else  // dA = dC op(B)^T
        gemm_acc(n.a, g, false, vb, !tb);
      if (tb)  // dB = dC^T op(A)
        gemm_acc(n.b, g, true, va, ta);
      else  // dB = op(A)^T dC
        gemm_acc(n.b, va, !ta, g, false);
      break;
    }
    case Op::kScatterRows:
      if (nodes_[n.a].requires_grad) {
        M& t = zeroed(n.a);
        for (size_t r = 0; r < n.list.size(); ++r) t.row(Eigen::Index(r)) += g.row(n.list[r]);
      }
      break;
    case Op::kSumRowBlocks:
      if (nodes_[n.a].requires_grad) {
        M& t = zeroed(n.a);
        for (Eigen::Index r = 0; r < g.rows(); ++r)
          t.middleRows(r * n.i0, n.i0).rowwise() += g.row(r);
      }
      break;
  }
}

template <class T>
template <class Keep>
Var Tape<T>::mask(Eigen::Index rows, Eigen::Index cols, Keep&& keep) {
  Node& n = push(Op::kInput);
  n.val.resize(rows, cols);
  for (Eigen::Index e = 0; e < rows * cols; ++e) n.val.data()[e] = keep(e) ? T(1) : T(0);
  return Var{size_ - 1};
}

template <class T>
void Tape<T>::accumulate(int k, Var c) {
  if (!nodes_[k].requires_grad) return;
  adjoint_[size_t(k)] = adjoint_[size_t(k)] < 0 ? c.id : add(Var{adjoint_[size_t(k)]}, c).id;
}

template <class T>
Var Tape<T>::reduce_to(Var full, int k) {
  const Eigen::Index r = value(Var{k}).rows(), c = value(Var{k}).cols();
  const Eigen::Index fr = value(full).rows(), fc = value(full).cols();
  if (r == fr && c == fc) return full;
  if (r == 1 && c == fc) return sum(full, Axis::kRows);
  if (c == 1 && r == fr) return sum(full, Axis::kCols);
  return sum(full, Axis::kAll);
}

template <class T>
void Tape<T>::gradients(Var loss, std::span<const Var> wrt, std::span<Var> out) {
  const M& v = value(loss);
  if (v.rows() != 1 || v.cols() != 1)
    throw std::invalid_argument("gradients: the loss must be (1, 1), got " +
                                shape(v.rows(), v.cols()));
  if (out.size() != wrt.size())
    throw std::invalid_argument("gradients: " + std::to_string(wrt.size()) + " nodes but " +
                                std::to_string(out.size()) + " outputs");
  int lowest = loss.id;
  for (Var w : wrt) lowest = std::min(lowest, w.id);
  adjoint_.assign(size_t(loss.id) + 1, -1);
  adjoint_[size_t(loss.id)] = fill(1, 1, T(1)).id;
  // Reverse topological order, as backward(); below the lowest node of wrt nothing is needed.
  for (int i = loss.id; i > lowest; --i)
    if (adjoint_[size_t(i)] >= 0 && nodes_[i].requires_grad) record_backprop(i);
  for (size_t k = 0; k < wrt.size(); ++k) {
    const int id = wrt[k].id;
    if (id <= loss.id && adjoint_[size_t(id)] >= 0) {
      out[k] = Var{adjoint_[size_t(id)]};
    } else {
      const Eigen::Index r = value(wrt[k]).rows(), c = value(wrt[k]).cols();
      out[k] = fill(r, c, T(0));
    }
  }
}

template <class T>
void Tape<T>::record_backprop(int i) {
  // Copies of the node's fields: recording pushes nodes, which may move nodes_.
  const Op op = nodes_[i].op;
  const int a = nodes_[i].a, b = nodes_[i].b, c = nodes_[i].c;
  const T s0 = nodes_[i].s0, s1 = nodes_[i].s1;
  const Eigen::Index i0 = nodes_[i].i0, i1 = nodes_[i].i1;
  const Axis axis = nodes_[i].axis;
  const Var g{adjoint_[size_t(i)]}, y{i}, va{a}, vb{b};
  auto needs = [&](int k) { return k >= 0 && nodes_[k].requires_grad; };
  auto rows = [&](int k) { return value(Var{k}).rows(); };
  auto cols = [&](int k) { return value(Var{k}).cols(); };
  switch (op) {
    case Op::kParam:
    case Op::kInput:
    case Op::kDetach:
      break;
    case Op::kMatmul:  // dA = dC B^T, dB = A^T dC
      if (needs(a)) accumulate(a, matmul(g, vb, false, true));
      if (needs(b)) accumulate(b, matmul(va, g, true, false));
      break;
    case Op::kMatmulT: {  // C = op(A) op(B), as in backprop()
      const bool ta = i0 != 0, tb = i1 != 0;
      if (needs(a)) accumulate(a, ta ? matmul(vb, g, tb, true) : matmul(g, vb, false, !tb));
      if (needs(b)) accumulate(b, tb ? matmul(g, va, true, ta) : matmul(va, g, !ta, false));
      break;
    }
    case Op::kLinear:  // Y = X W + b
      if (needs(a)) accumulate(a, matmul(g, vb, false, true));
      if (needs(b)) accumulate(b, matmul(va, g, true, false));
      if (needs(c)) accumulate(c, sum(g, Axis::kRows));
      break;
    case Op::kAdd:
      if (needs(a)) accumulate(a, reduce_to(g, a));
      if (needs(b)) accumulate(b, reduce_to(g, b));
      break;
    case Op::kSub:
      if (needs(a)) accumulate(a, reduce_to(g, a));
      if (needs(b)) accumulate(b, reduce_to(neg(g), b));
      break;
    case Op::kMul:
      if (needs(a)) accumulate(a, reduce_to(mul(g, vb), a));
      if (needs(b)) accumulate(b, reduce_to(mul(g, va), b));
      break;
    case Op::kDiv:  // y = a / b: da = g / b, db = -g y / b
      if (needs(a)) accumulate(a, reduce_to(div(g, vb), a));
      if (needs(b)) accumulate(b, reduce_to(neg(mul(g, div(y, vb))), b));
      break;
    case Op::kMin:
    case Op::kMax: {  // the gradient goes to a where a wins (a <= b for min), else to b
      const bool is_min = op == Op::kMin;
      auto a_wins = [&](Eigen::Index e) {
        const T x = nodes_[i].aux.data()[e], z = nodes_[i].tmp.data()[e];
        return is_min ? x <= z : x >= z;
      };
      const Eigen::Index r = rows(i), cc = cols(i);
      if (needs(a)) accumulate(a, reduce_to(mul(g, mask(r, cc, a_wins)), a));
      if (needs(b))
        accumulate(b,
                   reduce_to(mul(g, mask(r, cc, [&](Eigen::Index e) { return !a_wins(e); })), b));
      break;
    }
    case Op::kAffine:
      accumulate(a, affine(g, s0));
      break;
    case Op::kRelu:
      accumulate(a, mul(g, mask(rows(i), cols(i),
                                [&](Eigen::Index e) { return nodes_[i].val.data()[e] > T(0); })));
      break;
    case Op::kTanh:  // 1 - y^2
      accumulate(a, mul(g, affine(square(y), T(-1), T(1))));
      break;
    case Op::kSigmoid:  // y (1 - y)
      accumulate(a, mul(g, mul(y, affine(y, T(-1), T(1)))));
      break;
    case Op::kExp:
      accumulate(a, mul(g, y));
      break;
    case Op::kLog:
      accumulate(a, div(g, va));
      break;
    case Op::kSoftplus:
      accumulate(a, mul(g, sigmoid(va)));
      break;
    case Op::kSquare:
      accumulate(a, mul(g, affine(va, T(2))));
      break;
    case Op::kSqrt:
      accumulate(a, div(affine(g, T(0.5)), y));
      break;
    case Op::kClamp:
      accumulate(a, mul(g, mask(rows(a), cols(a), [&](Eigen::Index e) {
                          const T x = value(Var{a}).data()[e];
                          return x >= s0 && x <= s1;
                        })));
      break;
    case Op::kLgamma:
      accumulate(a, mul(g, digamma(va)));
      break;
    case Op::kDigamma:
      throw std::logic_error("gradients: digamma has no recorded backward (trigamma is not an op)");
    case Op::kPointwise:
      throw std::logic_error(
          "gradients: pointwise has no recorded backward (its derivative is given as numbers)");
    case Op::kSoftmax:  // y * (g - sum_j g_j y_j)
      accumulate(a, mul(y, sub(g, sum(mul(g, y), Axis::kCols))));
      break;
    case Op::kLogSoftmax:  // g - softmax * sum_j g_j
      accumulate(a, sub(g, mul(exp(y), sum(g, Axis::kCols))));
      break;
    case Op::kSum:
    case Op::kMean: {  // g broadcast back to the operand's shape
      const Eigen::Index r = rows(a), cc = cols(a);
      T scale = T(1);
      if (op == Op::kMean)
        scale = T(1) / T(axis == Axis::kRows ? r : axis == Axis::kCols ? cc : r * cc);
      const Var gs = scale == T(1) ? g : affine(g, scale);
      accumulate(a, add(fill(r, cc, T(0)), gs));
      break;
    }
    case Op::kConcat:
    case Op::kConcatRows: {
      const bool by_cols = op == Op::kConcat;
      Eigen::Index at = 0;
      for (size_t j = 0; j < nodes_[i].list.size(); ++j) {
        const int k = nodes_[i].list[j];
        const Eigen::Index width = by_cols ? cols(k) : rows(k);
        if (needs(k)) accumulate(k, by_cols ? slice_cols(g, at, width) : slice_rows(g, at, width));
        at += width;
      }
      break;
    }
    case Op::kSliceCols:
    case Op::kSliceRows: {  // g placed among zeros
      const bool by_cols = op == Op::kSliceCols;
      const Eigen::Index r = rows(a), cc = cols(a), before = i0,
                         after = (by_cols ? cc : r) - i0 - i1;
      Var parts[3];
      int count = 0;
      if (before > 0) parts[count++] = by_cols ? fill(r, before, T(0)) : fill(before, cc, T(0));
      parts[count++] = g;
      if (after > 0) parts[count++] = by_cols ? fill(r, after, T(0)) : fill(after, cc, T(0));
      const std::span<const Var> span(parts, size_t(count));
      accumulate(a, count == 1 ? g : by_cols ? concat(span) : concat_rows(span));
      break;
    }
    case Op::kGather:  // rows scattered back, repeats added
      index_.assign(nodes_[i].list.begin(), nodes_[i].list.end());
      accumulate(a, scatter_rows(g, index_, rows(a)));
      break;
    case Op::kScatterRows:
      index_.assign(nodes_[i].list.begin(), nodes_[i].list.end());
      accumulate(a, gather_rows(g, index_));
      break;
    case Op::kRepeat:
      accumulate(a, sum_row_blocks(g, i0));
      break;
    case Op::kSumRowBlocks:
      accumulate(a, repeat_rows(g, i0));
      break;
  }
}

template class Tape<float>;
template class Tape<double>;

}  // namespace ocean::nn
