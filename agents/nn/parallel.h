#pragma once
// The neural-network core's threads: a tiny persistent pool that splits large matrix products
// along an output dimension. Eigen's own OpenMP path is not used: it allocates its packing
// buffers on every call and its spinning workers compete with environment threads.

#include <Eigen/Core>
#include <vector>

namespace ocean::nn {

template <class T>
using Matrix = Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

/// Threads used by large products (default 1). Products under kParallelFlops run on the caller.
void set_num_threads(int n);
int num_threads();
inline constexpr double kParallelFlops = 4e6;

/// The shape of one product: C (m, n) = op(A) (m, k) * op(B) (k, n).
struct GemmShape {
  Eigen::Index m, n, k;
  bool trans_a, trans_b, accumulate;
};
/// While set (non-null), every gemm() call appends its shape to `sink` (for benchmarks that
/// compare a computation with the bare products it is made of). Not thread-safe.
void record_gemm_shapes(std::vector<GemmShape>* sink);

/// C = op(A) * op(B) (or C += ... when `accumulate`), op = transpose when the flag is set.
/// C must already have its shape when accumulating; otherwise it is resized (no allocation
/// when the shape is unchanged).
template <class T>
void gemm(Matrix<T>& c, const Matrix<T>& a, bool trans_a, const Matrix<T>& b, bool trans_b,
          bool accumulate);

}  // namespace ocean::nn
