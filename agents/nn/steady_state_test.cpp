// No allocation in steady state: a training step of fixed shapes (MLP forward, loss, backward,
// Adam) allocates nothing after its first call, on one thread and on two. This executable
// interposes malloc and friends to count every heap allocation, Eigen's included.
#include <gtest/gtest.h>

#include <cstddef>

#include "agents/nn/count_allocations.h"
#include "agents/nn/layers.h"
#include "agents/nn/optim.h"

namespace ocean::nn {
namespace {

struct Step {
  Rng rng{1};
  Mlp<float> mlp{{31, 300, 300, 300, 1}, Activation::kRelu, rng, "q"};
  Adam<float> adam{mlp.params(), {}};
  Tape<float> tape;
  Mat x = Mat::Ones(512, 31), y = Mat::Zero(512, 1);

  void run() {
    tape.clear();
    adam.zero_grad();
    const Var err = tape.sub(mlp.forward(tape, tape.input(x)), tape.input(y));
    tape.backward(tape.mean(tape.square(err)));
    adam.step();
  }
};

long allocations_of_third_step(int threads) {
  set_num_threads(threads);
  Step s;
  s.run();
  s.run();
  const long before = testing::allocations();
  s.run();
  const long after = testing::allocations();
  set_num_threads(1);
  return after - before;
}

TEST(SteadyState, TrainingStepAllocatesNothingOnOneThread) {
  EXPECT_EQ(allocations_of_third_step(1), 0);
}

TEST(SteadyState, TrainingStepAllocatesNothingOnTwoThreads) {
  EXPECT_EQ(allocations_of_third_step(2), 0);
}

TEST(SteadyState, CounterSeesAllocations) {  // the test above could fail: the counter works
  const long before = testing::allocations();
  Mat m(100, 100);
  m.setZero();
  EXPECT_GT(testing::allocations() - before, 0);
  EXPECT_EQ(m.sum(), 0.f);
}

TEST(SteadyState, BatchOneInferenceAllocatesNothing) {
  Rng rng(2);
  Mlp<float> mlp({31, 300, 300, 300, 1}, Activation::kRelu, rng, "pi");
  Mat x = Mat::Ones(1, 31), y;
  mlp.infer(x, y);
  const long before = testing::allocations();
  mlp.infer(x, y);
  EXPECT_EQ(testing::allocations() - before, 0);
}

}  // namespace
}  // namespace ocean::nn
