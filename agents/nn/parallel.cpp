#include "agents/nn/parallel.h"

#include <condition_variable>
#include <mutex>
#include <thread>
#include <vector>

namespace ocean::nn {
namespace {

// Runs job(part, parts) for part = 0..parts-1: part 0 on the caller, the others on workers.
class Pool {
 public:
  ~Pool() { resize(1); }

  int size() const { return static_cast<int>(workers_.size()) + 1; }

  void resize(int n) {
    {
      std::lock_guard<std::mutex> lock(mu_);
      stop_ = true;
      ++generation_;
    }
    wake_.notify_all();
    for (std::thread& t : workers_) t.join();
    workers_.clear();
    stop_ = false;
    for (int i = 1; i < n; ++i) workers_.emplace_back([this, i, g = generation_] { work(i, g); });
  }

  template <class F>
  void run(const F& f) {
    const int parts = size();
    if (parts == 1) return f(0, 1);
    std::lock_guard<std::mutex> one_job(run_mu_);  // one caller at a time shares the workers
    {
      std::lock_guard<std::mutex> lock(mu_);
      job_ = [](const void* ctx, int part, int n) { (*static_cast<const F*>(ctx))(part, n); };
      ctx_ = &f;
      pending_ = parts - 1;
      ++generation_;
    }
    wake_.notify_all();
    f(0, parts);
    std::unique_lock<std::mutex> lock(mu_);
    done_.wait(lock, [this] { return pending_ == 0; });
  }

 private:
  void work(int part, uint64_t seen) {
    for (;;) {
      std::unique_lock<std::mutex> lock(mu_);
      wake_.wait(lock, [&] { return generation_ != seen; });
      seen = generation_;
      if (stop_) return;
      auto job = job_;
      const void* ctx = ctx_;
      const int parts = size();
      lock.unlock();
      job(ctx, part, parts);
      lock.lock();
      if (--pending_ == 0) done_.notify_one();
    }
  }

  std::vector<std::thread> workers_;
  std::mutex mu_, run_mu_;
  std::condition_variable wake_, done_;
  void (*job_)(const void*, int, int) = nullptr;
  const void* ctx_ = nullptr;
  int pending_ = 0;
  uint64_t generation_ = 0;
  bool stop_ = false;
};

Pool& pool() {
  static Pool p;
  return p;
}

// Rows [begin, end) of the part-th of `parts` near-equal chunks of n rows.
void chunk(Eigen::Index n, int part, int parts, Eigen::Index& begin, Eigen::Index& count) {
  begin = n * part / parts;
  count = n * (part + 1) / parts - begin;
}

template <class T, class ExprA, class ExprB>
void product_rows(Matrix<T>& c, const ExprA& a, const ExprB& b, bool accumulate) {
  const Eigen::Index rows = c.rows();
  const double flops = 2.0 * double(rows) * double(c.cols()) * double(b.rows());
  auto part = [&](int p, int parts) {
    Eigen::Index begin, count;
    chunk(rows, p, parts, begin, count);
    if (count == 0) return;
    if (accumulate)
      c.middleRows(begin, count).noalias() += a.middleRows(begin, count) * b;
    else
      c.middleRows(begin, count).noalias() = a.middleRows(begin, count) * b;
  };
  if (flops < kParallelFlops || pool().size() == 1 || rows < 2 * pool().size())
    part(0, 1);
  else
    pool().run(part);
}

std::vector<GemmShape>* g_shapes = nullptr;

}  // namespace

void record_gemm_shapes(std::vector<GemmShape>* sink) {
  g_shapes = sink;
}

void set_num_threads(int n) {
  if (n < 1) n = 1;
  if (n != pool().size()) pool().resize(n);
}

int num_threads() {
  return pool().size();
}

template <class T>
void gemm(Matrix<T>& c, const Matrix<T>& a, bool trans_a, const Matrix<T>& b, bool trans_b,
          bool accumulate) {
  const Eigen::Index m = trans_a ? a.cols() : a.rows();
  const Eigen::Index n = trans_b ? b.rows() : b.cols();
  if (!accumulate) c.resize(m, n);
  if (g_shapes)
    g_shapes->push_back({m, n, trans_a ? a.rows() : a.cols(), trans_a, trans_b, accumulate});
  if (trans_a && trans_b)
    product_rows<T>(c, a.transpose(), b.transpose(), accumulate);
  else if (trans_a)
    product_rows<T>(c, a.transpose(), b, accumulate);
  else if (trans_b)
    product_rows<T>(c, a, b.transpose(), accumulate);
  else
    product_rows<T>(c, a, b, accumulate);
}

template void gemm<float>(Matrix<float>&, const Matrix<float>&, bool, const Matrix<float>&, bool,
                          bool);
template void gemm<double>(Matrix<double>&, const Matrix<double>&, bool, const Matrix<double>&,
                           bool, bool);

}  // namespace ocean::nn
