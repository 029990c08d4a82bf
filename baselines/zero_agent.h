#pragma once
// agent=zero-action: the standing-still reference (issue 14). Every action is zero, nothing is
// learned, and the harness evaluates it exactly as any agent, so its test return is the floor
// "standing still" next to the oracle's ceiling (on the cheetah a zero action is not exactly
// vx = 0: the body settles and sways a little).

#include "agents/meta_agent.h"

namespace ocean {

class ZeroAgent : public MetaAgent {
 public:
  ZeroAgent(int act_dim, int context_dim) : act_dim_(act_dim), context_dim_(context_dim) {}

  void reset_belief() override {}
  void infer_posterior(const nn::Mat&) override {}
  void infer_posterior_from_online_context() override {}
  void start_trajectory(Rng&) override {}
  void act(const float*, bool, Rng&, float* action) override {
    for (int j = 0; j < act_dim_; ++j) action[j] = 0;
  }
  void observe(const float*, const float*, float, const float*, bool, Rng&) override {}
  /// Nothing to learn: no diagnostics.
  TrainStats train(const MetaBatch&, Rng&) override { return {}; }
  /// The harness samples context rows for every agent; this one ignores them.
  int context_dim() const override { return context_dim_; }
  void save(BinaryWriter&) const override {}
  void load(BinaryReader&) override {}

 private:
  int act_dim_, context_dim_;
};

}  // namespace ocean
