#pragma once
// OCEAN's local context encoder (paper Sec. 3.2, eq. 5-6; REFERENCE.md section 4): a latent
// that follows the current sub-task within an episode, refreshed every `tr` steps.
//
// VRNN (Chung et al. 2015), hidden H, over inputs c_0, c_1, ... (one per block of tr steps):
//   x_j = phi_x(c_j)                        phi_x = Lin(in, H) - ReLU - Lin(H, H)
//   q_j = posterior([x_j, h_j])             Lin(2H, H) - ReLU - Lin(H, out)
//   p_j = prior(h_j)                        Lin(H, H) - ReLU - Lin(H, out)   (learned prior)
//   z_j ~ q_j                               reparameterised
//   h_{j+1} = GRU([x_j, phi_z(z_j)], h_j)   h_0 = 0
//   local KL = sum_j KL(q_j || p_j)         (paper eq. 6)
// The "w/ RNN" ablation: x_j = MLP H x 3 (c_j), h_{j+1} = LSTM(x_j, h_j), q_j = Lin(h_{j+1}),
// KL to the fixed prior.
//
// Latent entries: entry 0 is drawn from the fixed (uninformative) prior; entry j + 1 is z_j.
// Environment step t uses entry floor(t / tr), its next state entry floor((t + 1) / tr), and
// input c_j is built from steps [j tr, (j + 1) tr): the latent at step t depends only on
// transitions before it (causal). Input modes: kEvery feeds the last transition of each block,
// kBlock the tr transitions of the block side by side.

#include <span>

#include "agents/binary_io.h"
#include "agents/nn/layers.h"
#include "agents/nn/optim.h"
#include "ocean/latent_space.h"

namespace ocean {

enum class LocalEncoderKind { kVrnn, kLstm };
enum class TrInput { kEvery, kBlock };

struct LocalEncoderConfig {
  LocalEncoderKind kind = LocalEncoderKind::kVrnn;
  LatentSpace latent;            // the local latent space
  int hidden = 300;              // H
  int temporal_resolution = 10;  // tr: steps per local latent refresh
  TrInput input = TrInput::kEvery;
  int transition_dim = 0;  // width of one transition's features
  double lr = 3e-4;        // Adam learning rate
};

class LocalEncoder {
 public:
  LocalEncoder(LocalEncoderConfig config, Rng& rng);

  /// Width of one input c_j: transition_dim (kEvery) or tr * transition_dim (kBlock).
  int input_dim() const;
  int latent_width() const { return config_.latent.sample_width(); }
  const LocalEncoderConfig& config() const { return config_; }

  /// Training: runs over the inputs c_j of N sequences from h_0 = 0, j = 0..S-1, given as one
  /// (S N, input_dim) matrix, step-major (row j N + i is c_j of sequence i): the input feature
  /// map (phi_x, or the ablation's MLP) runs on all of them in one product. entries: (S + 1) N
  /// rows, entry-major (row e N + i is entry e of sequence i); kl: (N, 1), each sequence's KL
  /// summed over its S steps, or over its first valid_steps[i] steps when valid_steps is given
  /// (sequences that ended early: the later inputs are padding).
  struct Run {
    nn::Var entries, kl;
  };
  Run run(nn::Tape<float>& tape, nn::Var inputs, int steps, Rng& rng,
          std::span<const int> valid_steps = {});

  /// Rollouts: a new episode (h = 0, z = a draw from the fixed prior).
  void reset(Rng& rng);
  /// Consumes one input c_j (input_dim floats) and draws the next latent entry.
  void step(const float* input, Rng& rng);
  /// The current latent entry (1, latent_width).
  const nn::Mat& z() const { return z_; }

  nn::ParamList<float> params();
  nn::Adam<float>& adam() { return adam_; }
  void save(BinaryWriter& out) const;
  void load(BinaryReader& in);

 private:
  // One recurrence step on the tape: from (x, h[, c]), x the input's features (features()), to
  // the posterior, the KL term, the sample and the next state.
  struct Step {
    nn::Var z, kl, h, c;
  };
  nn::Var features(nn::Tape<float>& tape, nn::Var input);
  Step cell(nn::Tape<float>& tape, nn::Var x, nn::Var h, nn::Var c, Rng& rng);

  LocalEncoderConfig config_;
  nn::Mlp<float> phi_x_, phi_z_, posterior_, prior_;  // VRNN
  nn::GruCell<float> gru_;
  nn::Mlp<float> lstm_in_;  // w/ RNN
  nn::LstmCell<float> lstm_;
  nn::Linear<float> lstm_out_;
  nn::Adam<float> adam_;

  nn::Tape<float> tape_;  // rollouts
  nn::Mat h_, c_, z_, in_;
  nn::Mat mask_;  // (N, 1) training: 1 where a step is valid
};

}  // namespace ocean
