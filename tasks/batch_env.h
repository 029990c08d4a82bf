// A batch of envs stepped together on a thread pool, writing into buffers the batch owns. Env i is
// seeded seed + i. Each env owns its physics world and its Rng, so stepping on threads gives the
// same bytes as stepping the envs one by one.
//
// There is no automatic reset: an env whose episode ended (terminated or truncated) must be reset
// (reset_env) before the next step, or step throws std::logic_error.
#pragma once

#include <cstdint>
#include <exception>
#include <memory>
#include <vector>

#include "tasks/env.h"
#include "tasks/thread_pool.h"

namespace ocean::tasks {

// N envs of the same obs_dim and act_dim (tasks may differ).
class BatchEnv {
 public:
  // Takes the envs (at least one, all of one obs_dim and act_dim) and a pool of `threads` threads.
  BatchEnv(std::vector<std::unique_ptr<Env>> envs, int threads);

  // Number of envs, N.
  int size() const { return static_cast<int>(envs_.size()); }
  // Floats in one env's observation.
  int obs_dim() const { return obs_dim_; }
  // Floats in one env's action.
  int act_dim() const { return act_dim_; }
  // Env i, e.g. for its info() or set_task.
  Env& env(int i) { return *envs_[i]; }

  // Resets every env, env i with seed + i; first observations in obs().
  void reset(uint64_t seed);
  // Resets env i alone with `seed`; its first observation in obs().
  void reset_env(int i, uint64_t seed);

  // Steps every env, env i under actions[i * act_dim, (i + 1) * act_dim) ((N, act_dim) in all);
  // results in obs(), rewards(), terminated(), truncated(). Every env is stepped; then the
  // exception of the lowest-indexed env that threw (e.g. on a non-finite action) is rethrown.
  void step(const float* actions);

  // (N, obs_dim) the latest observation of each env.
  const float* obs() const { return obs_.data(); }
  // (N) the reward of each env's last step.
  const float* rewards() const { return rewards_.data(); }
  // (N) 1 where the last step reached a terminal state.
  const uint8_t* terminated() const { return terminated_.data(); }
  // (N) 1 where the last step hit the time limit.
  const uint8_t* truncated() const { return truncated_.data(); }

 private:
  static void step_one(void* self, int i);
  static void reset_one(void* self, int i);

  std::vector<std::unique_ptr<Env>> envs_;
  int obs_dim_;
  int act_dim_;
  ThreadPool pool_;
  std::vector<float> obs_;
  std::vector<float> rewards_;
  std::vector<uint8_t> terminated_;
  std::vector<uint8_t> truncated_;
  std::vector<std::exception_ptr> errors_;  // (N) what each env's step threw, if anything
  const float* actions_ = nullptr;          // the current step's actions
  uint64_t seed_ = 0;                       // the current reset's seed
};

}  // namespace ocean::tasks
