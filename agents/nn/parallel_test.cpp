// The product pool: a product large enough to be split gives, on 2 and 3 threads, bit for bit
// what it gives on one (each thread owns whole output rows or columns, so no sum is
// reordered), for every transpose and accumulate flag; and it agrees with Eigen's own product.
// Also the program the ThreadSanitizer build runs for the pool (scripts/sanitize.sh).
#include "agents/nn/parallel.h"

#include <gtest/gtest.h>

#include "agents/nn/rng.h"

namespace ocean::nn {
namespace {

Matrix<float> random(Eigen::Index rows, Eigen::Index cols, Rng& rng) {
  Matrix<float> m(rows, cols);
  for (Eigen::Index i = 0; i < m.size(); ++i) m.data()[i] = float(rng.uniform(-1, 1));
  return m;
}

TEST(Parallel, SplitProductsEqualTheSingleThreadedOnesBitForBit) {
  Rng rng(3);
  const Eigen::Index m = 256, n = 96, k = 200;  // 2 m n k = 9.8 MFLOP > kParallelFlops
  ASSERT_GT(2.0 * m * n * k, kParallelFlops);
  for (int flags = 0; flags < 8; ++flags) {
    const bool ta = flags & 1, tb = flags & 2, acc = flags & 4;
    const Matrix<float> a = ta ? random(k, m, rng) : random(m, k, rng);
    const Matrix<float> b = tb ? random(n, k, rng) : random(k, n, rng);
    const Matrix<float> c0 = random(m, n, rng);
    Matrix<float> reference = c0;
    const Matrix<float> opa = ta ? Matrix<float>(a.transpose()) : a;
    const Matrix<float> opb = tb ? Matrix<float>(b.transpose()) : b;
    if (acc)
      reference += opa * opb;
    else
      reference = opa * opb;
    Matrix<float> one = c0;
    set_num_threads(1);
    gemm(one, a, ta, b, tb, acc);
    EXPECT_LT((one - reference).cwiseAbs().maxCoeff(), 1e-4f) << flags;
    for (int threads : {2, 3}) {
      Matrix<float> split = c0;
      set_num_threads(threads);
      for (int repeat = 0; repeat < 3; ++repeat) {  // the pool's workers are reused
        split = c0;
        gemm(split, a, ta, b, tb, acc);
      }
      EXPECT_TRUE(split == one) << "flags " << flags << ", " << threads << " threads";
    }
    set_num_threads(1);
  }
}

}  // namespace
}  // namespace ocean::nn
