#include "tasks/thread_pool.h"

#include <stdexcept>

namespace ocean::tasks {

ThreadPool::ThreadPool(int threads) : errors_(threads > 0 ? threads : 1) {
  if (threads < 1) throw std::invalid_argument("ThreadPool: threads must be >= 1");
  for (int k = 1; k < threads; ++k) workers_.emplace_back([this, k] { work(k); });
}

ThreadPool::~ThreadPool() {
  {
    std::lock_guard lock(mutex_);
    stop_ = true;
  }
  start_.notify_all();
  for (std::thread& w : workers_) w.join();
}

void ThreadPool::run_chunk(int k) {
  const int begin = static_cast<int>(static_cast<long>(k) * n_ / threads());
  const int end = static_cast<int>(static_cast<long>(k + 1) * n_ / threads());
  try {
    for (int i = begin; i < end; ++i) fn_(ctx_, i);
  } catch (...) {
    errors_[k] = std::current_exception();
  }
}

void ThreadPool::work(int k) {
  long seen = 0;
  while (true) {
    {
      std::unique_lock lock(mutex_);
      start_.wait(lock, [&] { return stop_ || generation_ != seen; });
      if (stop_) return;
      seen = generation_;
    }
    run_chunk(k);
    {
      std::lock_guard lock(mutex_);
      --pending_;
    }
    done_.notify_one();
  }
}

void ThreadPool::run(int n, void (*fn)(void* ctx, int i), void* ctx) {
  {
    std::lock_guard lock(mutex_);
    fn_ = fn;
    ctx_ = ctx;
    n_ = n;
    for (std::exception_ptr& e : errors_) e = nullptr;
    pending_ = static_cast<int>(workers_.size());
    ++generation_;
  }
  start_.notify_all();
  run_chunk(0);
  {
    std::unique_lock lock(mutex_);
    done_.wait(lock, [&] { return pending_ == 0; });
  }
  for (const std::exception_ptr& e : errors_) {
    if (e) std::rethrow_exception(e);
  }
}

}  // namespace ocean::tasks
