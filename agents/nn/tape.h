#pragma once
// Reverse-mode automatic differentiation over row-major ("batch-major": one sample per row)
// matrices. A Tape records operations as they are called; backward() walks them in reverse.
//
// Steady state without allocation: clear() keeps every node and its buffers, so recording the
// same sequence of operations with the same shapes again reuses them. Parameters are referenced,
// not copied; their gradients are accumulated into Param::grad by backward().
//
// Shapes: (R, C) = rows x columns. Binary elementwise operations broadcast an operand of shape
// (1, C), (R, 1) or (1, 1) against one of shape (R, C), in either order.
//
// Higher derivatives: gradients() records the backward pass itself as tape operations, so a
// gradient is a node like any other and can be differentiated again (MAML's meta-gradient through
// an inner gradient step, a Hessian-vector product for TRPO). backward() stays the first-order
// pass, writing buffers and recording nothing.

#include <Eigen/Core>
#include <cstdint>
#include <initializer_list>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "agents/nn/parallel.h"

namespace ocean::nn {

using Mat = Matrix<float>;

/// A trainable tensor: its value and the gradient that Tape::backward accumulates into it.
template <class T>
struct Param {
  std::string name;
  Matrix<T> value;
  Matrix<T> grad;
  /// Sets the gradient to zeros of the value's shape.
  void zero_grad() { grad.setZero(value.rows(), value.cols()); }
};

/// A list of parameters (not owned), in a fixed order: what optimisers and checkpoints see.
template <class T>
using ParamList = std::vector<Param<T>*>;

/// Handle of a node on a tape; valid until the tape's next clear().
struct Var {
  int id = -1;
};

/// Reduction axis: kRows sums over rows -> (1, C); kCols over columns -> (R, 1); kAll -> (1, 1).
enum class Axis { kRows, kCols, kAll };

template <class T>
class Tape {
 public:
  using M = Matrix<T>;

  /// Forgets the recorded operations, keeping all buffers for reuse.
  void clear() {
    size_ = 0;
    backward_out_ = -1;
    params_.clear();
  }
  /// Number of nodes recorded since the last clear().
  int size() const { return size_; }

  // ---- leaves ----
  /// A parameter: its value is referenced (must outlive the recording); backward() adds the
  /// gradient into p.grad (set to the gradient if p.grad is empty). With `requires_grad` false
  /// the parameter is a constant here (a target network, or a critic seen by the policy loss):
  /// no gradient is computed for it. Every use of p on one tape (with the same requires_grad)
  /// is one node, so its uses' gradients accumulate into one buffer.
  Var param(Param<T>& p, bool requires_grad = true);
  /// A copy of `x`; gradient kept on the tape (see grad()) when `requires_grad`.
  Var input(const M& x, bool requires_grad = false);
  /// A (rows, cols) matrix filled with `value`, no gradient.
  Var fill(Eigen::Index rows, Eigen::Index cols, T value);

  // ---- linear algebra ----
  /// (R, K) x (K, C) -> (R, C).
  Var matmul(Var a, Var b);
  /// op(a) x op(b), op = transpose where the flag is set: (R, K) x (K, C) -> (R, C) after it
  /// (the recorded backward of a product needs transposed operands).
  Var matmul(Var a, Var b, bool transpose_a, bool transpose_b);
  /// x (R, K) * w (K, C) + b (1, C): a fused fully connected layer.
  Var linear(Var x, Var w, Var b);

  // ---- elementwise, with broadcasting ----
  Var add(Var a, Var b);
  Var sub(Var a, Var b);
  Var mul(Var a, Var b);
  Var div(Var a, Var b);
  Var minimum(Var a, Var b);
  Var maximum(Var a, Var b);
  /// scale * a + shift.
  Var affine(Var a, T scale, T shift = T(0));
  Var neg(Var a) { return affine(a, T(-1)); }
  Var relu(Var a);
  Var tanh(Var a);
  Var sigmoid(Var a);
  Var exp(Var a);
  Var log(Var a);
  /// log(1 + exp(a)), computed stably.
  Var softplus(Var a);
  Var square(Var a);
  Var sqrt(Var a);
  /// Clamps into [lo, hi]; the gradient passes where lo <= a <= hi (as PyTorch's clamp).
  Var clamp(Var a, T lo, T hi);
  /// log Gamma(a), a > 0.
  Var lgamma(Var a);
  /// digamma(a) = d/da log Gamma(a), a > 0.
  Var digamma(Var a);
  /// An elementwise function computed elsewhere: `value` = f(a) and `derivative` = f'(a), both
  /// of a's shape (e.g. a reparameterised sample with an implicit gradient).
  Var pointwise(Var a, const M& value, const M& derivative);

  // ---- row-wise normalisation ----
  /// Softmax of each row over its columns.
  Var softmax(Var a);
  /// Log-softmax of each row over its columns.
  Var log_softmax(Var a);

  // ---- reductions ----
  Var sum(Var a, Axis axis = Axis::kAll);
  Var mean(Var a, Axis axis = Axis::kAll);

  // ---- shape ----
  /// Columns side by side; all parts have the same number of rows.
  Var concat(std::span<const Var> parts);
  Var concat(std::initializer_list<Var> parts) {
    return concat(std::span(parts.begin(), parts.size()));
  }
  /// Rows stacked in order; all parts have the same number of columns.
  Var concat_rows(std::span<const Var> parts);
  Var concat_rows(std::initializer_list<Var> parts) {
    return concat_rows(std::span(parts.begin(), parts.size()));
  }
  /// Columns [start, start + count).
  Var slice_cols(Var a, Eigen::Index start, Eigen::Index count);
  /// Rows [start, start + count).
  Var slice_rows(Var a, Eigen::Index start, Eigen::Index count);
  /// Row i of the result is row index[i] of a.
  Var gather_rows(Var a, std::span<const int> index);
  /// Each row of a repeated `times` times in a row: (R, C) -> (R * times, C).
  Var repeat_rows(Var a, Eigen::Index times);
  /// gather_rows's adjoint: (rows, C) zeros, row index[i] of the result plus row i of a.
  Var scatter_rows(Var a, std::span<const int> index, Eigen::Index rows);
  /// repeat_rows's adjoint: each block of `times` consecutive rows summed, (R * times, C) ->
  /// (R, C).
  Var sum_row_blocks(Var a, Eigen::Index times);
  /// The same value, cut from the graph: no gradient flows back into `a`.
  Var detach(Var a);

  // ---- reading and differentiating ----
  const M& value(Var v) const;
  /// The value of a (1, 1) node.
  T scalar(Var v) const { return value(v)(0, 0); }
  /// Whether a gradient flows into v.
  bool requires_grad(Var v) const { return nodes_[v.id].requires_grad; }
  /// Back-propagates from a (1, 1) node, seeding d loss / d loss = 1.
  void backward(Var loss);
  /// Back-propagates from any node with the given seed gradient (same shape as its value).
  void backward(Var out, const M& seed);
  /// The gradient of a node after backward(); for a leaf that no gradient reached, zeros. A
  /// parameter's gradient is its Param::grad (added there directly once zero_grad shaped it).
  /// Throws std::logic_error for a node recorded after the last backward's output (or before any
  /// backward since clear()): no backward reached it, and its slot holds an older recording's.
  const M& grad(Var v) const {
    if (v.id > backward_out_) throw_not_reached(v);
    const Node& n = nodes_[v.id];
    return n.direct ? n.param->grad : n.grad;
  }
  /// Back-propagates from several nodes at once, each with its seed (same shapes): Param::grad
  /// gets sum_k d (seed_k . out_k) / d p. With the outputs of gradients() as `outs` and a vector
  /// v as the seeds, that is the Hessian-vector product H v.
  void backward(std::span<const Var> outs, std::span<const M> seeds);

  /// Differentiable gradients: records the backward pass from the (1, 1) node `loss` as tape
  /// operations and writes d loss / d wrt[k] into out[k], nodes of wrt[k]'s shape that can be
  /// differentiated again (by backward() or gradients()). Gradients flow only through nodes that
  /// require a gradient; a node of `wrt` the loss does not reach gets zeros. Every operation has
  /// a recorded backward made of operations that have one too, so derivatives of any order
  /// exist, except through digamma (its derivative, trigamma, is not an operation) and
  /// pointwise (its derivative is given as numbers): reaching either throws std::logic_error.
  void gradients(Var loss, std::span<const Var> wrt, std::span<Var> out);
  std::vector<Var> gradients(Var loss, std::span<const Var> wrt) {
    std::vector<Var> out(wrt.size());
    gradients(loss, wrt, out);
    return out;
  }

 private:
  enum class Op : uint8_t {
    kParam,
    kInput,
    kMatmul,
    kLinear,
    kAdd,
    kSub,
    kMul,
    kDiv,
    kMin,
    kMax,
    kAffine,
    kRelu,
    kTanh,
    kSigmoid,
    kExp,
    kLog,
    kSoftplus,
    kSquare,
    kSqrt,
    kClamp,
    kLgamma,
    kDigamma,
    kPointwise,
    kSoftmax,
    kLogSoftmax,
    kSum,
    kMean,
    kConcat,
    kSliceCols,
    kSliceRows,
    kGather,
    kRepeat,
    kDetach,
    kConcatRows,
    kMatmulT,
    kScatterRows,
    kSumRowBlocks
  };
  struct Node {
    Op op = Op::kInput;
    bool requires_grad = false;
    int a = -1, b = -1, c = -1;  // operands
    Axis axis = Axis::kAll;
    T s0 = 0, s1 = 0;             // scalar parameters (affine, clamp)
    Eigen::Index i0 = 0, i1 = 0;  // integer parameters (slices, repeats)
    Param<T>* param = nullptr;
    M val;  // value (unused for parameters and detached nodes)
    M grad;
    M aux, tmp, tmp2;       // saved for backward (derivatives, broadcasts) and scratch
    bool has_grad = false;  // whether grad holds a contribution in this backward pass
    bool direct = false;    // a parameter adding straight into its Param::grad (backward_from)
    std::vector<int> list;  // operands of concat; indices of gather
  };

  Node& push(Op op, int a = -1, int b = -1);
  Var unary(Op op, Var a);
  Var binary(Op op, Var a, Var b);
  void backprop(int n);
  void backward_from(int out);
  [[noreturn]] void throw_not_reached(Var v) const;
  // The recorded backward of node n: its operands' adjoint contributions, as new nodes.
  void record_backprop(int n);
  // Adds contribution c to the recorded adjoint of node k (when k requires a gradient).
  void accumulate(int k, Var c);
  // `full` summed over the dimensions along which node k was broadcast to its shape.
  Var reduce_to(Var full, int k);
  // A constant (rows, cols) node of 1 where keep(i) holds for entry i, else 0 (a derivative of
  // relu, clamp, min, max: piecewise constant).
  template <class Keep>
  Var mask(Eigen::Index rows, Eigen::Index cols, Keep&& keep);

  std::vector<Node> nodes_;
  int size_ = 0;
  int backward_out_ = -1;  // the output of the last backward since clear() (-1: none)
  std::vector<std::pair<const Param<T>*, int>> params_;  // param nodes recorded, by parameter
  std::vector<int> adjoint_;                             // gradients(): node -> adjoint node
  std::vector<int> index_;                               // gradients(): a gather's indices
};

extern template class Tape<float>;
extern template class Tape<double>;

/// digamma(x), x > 0 (recurrence to x >= 10, then the asymptotic series).
double digamma(double x);
/// trigamma(x) = digamma'(x), x > 0.
double trigamma(double x);

}  // namespace ocean::nn
