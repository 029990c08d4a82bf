#pragma once
// The global context encoder shared by PEARL and OCEAN (paper Sec. 3.1; REFERENCE.md section
// 3): a per-context MLP, a product of experts over a task's contexts, and the current belief
// with the context gathered online during a rollout.

#include <algorithm>
#include <vector>

#include "agents/binary_io.h"
#include "agents/nn/layers.h"
#include "agents/nn/optim.h"
#include "agents/replay_buffer.h"
#include "ocean/latent_space.h"

namespace ocean {

/// What the global KL regularises: the task posterior (PEARL, OCEAN's default) or every
/// per-context factor of it (OCEAN's --unitkl, used in its humanoid runs), each pulled to the
/// prior on its own.
enum class GlobalKl { kAggregate, kEachContext };

class GlobalEncoder {
 public:
  /// The encoder MLP {context_dim, size x depth, space outputs} is initialised from rng.
  GlobalEncoder(LatentSpace space, Product product, int context_dim, int size, int depth, double lr,
                Rng& rng);

  LatentSpace& space() { return space_; }
  const LatentSpace& space() const { return space_; }
  int context_dim() const { return context_dim_; }

  /// Belief back to the prior; the online context is emptied.
  void reset();
  /// Belief from context rows (n, context_dim); no rows leave it as it is.
  void infer(const nn::Mat& context);
  /// Belief from the rows appended by observe().
  void infer_online();
  /// Appends one context row (context_dim floats) to the online context.
  void observe(const float* row);
  /// A draw from the current belief: z (1, sample width).
  void sample(Rng& rng, nn::Mat& z) const { space_.sample(belief_, rng, z); }
  const PosteriorValue<float>& belief() const { return belief_; }

  /// Training: task posteriors from a meta-batch's context (T n, context_dim), task-major, and
  /// the KL to the prior: summed over tasks (PEARL) or, with kEachContext, over the T n
  /// per-context factors (OCEAN's --unitkl).
  struct Posteriors {
    Posterior q;
    nn::Var kl;  // (1, 1)
  };
  Posteriors posteriors(nn::Tape<float>& tape, const nn::Mat& context, int tasks, int contexts,
                        GlobalKl kl_on);
  void zero_grad() { adam_.zero_grad(); }
  /// Clips (max_grad_norm > 0) and applies the gradients.
  void step(double max_grad_norm);

  nn::ParamList<float> params() { return mlp_.params(); }
  void save(BinaryWriter& out) const;
  void load(BinaryReader& in);

 private:
  LatentSpace space_;
  Product product_;
  int context_dim_;
  nn::Mlp<float> mlp_;
  nn::Adam<float> adam_;
  PosteriorValue<float> belief_;
  std::vector<float> online_;  // (rows, context_dim)
  nn::Mat outputs_;
  nn::Tape<float> tape_;
};

}  // namespace ocean
