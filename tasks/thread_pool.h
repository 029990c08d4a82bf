// A small persistent pool of threads for stepping a batch of envs: the workers are started once and
// wait on a condition variable between jobs, and a job allocates nothing.
#pragma once

#include <condition_variable>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace ocean::tasks {

// Runs index ranges of one job on `threads` threads: the caller's and threads - 1 workers.
class ThreadPool {
 public:
  // A pool of `threads` >= 1 threads, the calling thread included.
  explicit ThreadPool(int threads);
  ~ThreadPool();
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  // Threads that run a job, the caller's included.
  int threads() const { return static_cast<int>(errors_.size()); }

  // Calls fn(ctx, i) for every i in [0, n), thread k taking the contiguous chunk
  // [k n / threads, (k + 1) n / threads); returns when all are done and rethrows the exception of
  // the lowest chunk that threw. Not reentrant: one job at a time.
  void run(int n, void (*fn)(void* ctx, int i), void* ctx);

 private:
  void work(int k);
  void run_chunk(int k);

  std::mutex mutex_;
  std::condition_variable start_;
  std::condition_variable done_;
  std::vector<std::thread> workers_;
  std::vector<std::exception_ptr> errors_;  // (threads) one per chunk
  void (*fn_)(void*, int) = nullptr;
  void* ctx_ = nullptr;
  int n_ = 0;
  long generation_ = 0;  // incremented for each job
  int pending_ = 0;      // workers still on the current job
  bool stop_ = false;
};

}  // namespace ocean::tasks
