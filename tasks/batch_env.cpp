#include "tasks/batch_env.h"

#include <stdexcept>

namespace ocean::tasks {

BatchEnv::BatchEnv(std::vector<std::unique_ptr<Env>> envs, int threads)
    : envs_(std::move(envs)),
      obs_dim_(envs_.empty() ? 0 : envs_[0]->obs_dim()),
      act_dim_(envs_.empty() ? 0 : envs_[0]->act_dim()),
      pool_(threads) {
  if (envs_.empty()) throw std::invalid_argument("BatchEnv: no envs");
  for (const auto& e : envs_) {
    if (!e || e->obs_dim() != obs_dim_ || e->act_dim() != act_dim_) {
      throw std::invalid_argument("BatchEnv: every env must have the same obs_dim and act_dim");
    }
  }
  obs_.resize(static_cast<size_t>(size()) * obs_dim_);
  rewards_.resize(size());
  terminated_.resize(size());
  truncated_.resize(size());
  errors_.resize(size());
}

void BatchEnv::reset_one(void* self, int i) {
  auto* b = static_cast<BatchEnv*>(self);
  b->reset_env(i, b->seed_ + static_cast<uint64_t>(i));
}

void BatchEnv::step_one(void* self, int i) {
  auto* b = static_cast<BatchEnv*>(self);
  try {
    const StepResult r = b->envs_[i]->step(b->actions_ + static_cast<size_t>(i) * b->act_dim_,
                                           b->obs_.data() + static_cast<size_t>(i) * b->obs_dim_);
    b->rewards_[i] = r.reward;
    b->terminated_[i] = r.terminated;
    b->truncated_[i] = r.truncated;
  } catch (...) {
    b->errors_[i] = std::current_exception();
  }
}

void BatchEnv::reset(uint64_t seed) {
  seed_ = seed;
  pool_.run(size(), reset_one, this);
}

void BatchEnv::reset_env(int i, uint64_t seed) {
  envs_[i]->reset(seed, obs_.data() + static_cast<size_t>(i) * obs_dim_);
  rewards_[i] = 0;
  terminated_[i] = 0;
  truncated_[i] = 0;
}

void BatchEnv::step(const float* actions) {
  actions_ = actions;
  pool_.run(size(), step_one, this);
  for (std::exception_ptr& e : errors_) {
    if (e) {
      const std::exception_ptr first = e;
      for (std::exception_ptr& other : errors_) other = nullptr;
      std::rethrow_exception(first);
    }
  }
}

}  // namespace ocean::tasks
