#include "tasks/thread_pool.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <vector>

namespace ocean::tasks {
namespace {

void square(void* ctx, int i) {
  (*static_cast<std::vector<int>*>(ctx))[i] = i * i;
}

void throw_at_seven(void*, int i) {
  if (i == 7) throw std::runtime_error("seven");
}

TEST(ThreadPool, RunsEveryIndexOnceAcrossManyJobs) {
  for (int threads : {1, 2, 3}) {
    ThreadPool pool(threads);
    for (int job = 0; job < 200; ++job) {
      const int n = job % 13;
      std::vector<int> out(n, -1);
      pool.run(n, square, &out);
      for (int i = 0; i < n; ++i) ASSERT_EQ(out[i], i * i);
    }
  }
}

TEST(ThreadPool, RethrowsAndStaysUsable) {
  ThreadPool pool(2);
  EXPECT_THROW(pool.run(10, throw_at_seven, nullptr), std::runtime_error);
  std::vector<int> out(5);
  pool.run(5, square, &out);
  EXPECT_EQ(out[4], 16);
  EXPECT_THROW(ThreadPool(0), std::invalid_argument);
}

}  // namespace
}  // namespace ocean::tasks
