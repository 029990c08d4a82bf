#include "ocean/local_encoder.h"

#include <stdexcept>

namespace ocean {

using nn::Var;

LocalEncoder::LocalEncoder(LocalEncoderConfig c, Rng& rng) : config_(std::move(c)) {
  if (config_.temporal_resolution < 1)
    throw std::invalid_argument("local encoder: temporal_resolution must be at least 1");
  if (config_.transition_dim < 1) throw std::invalid_argument("local encoder: no input features");
  const int H = config_.hidden, in = input_dim(), out = config_.latent.output_width();
  const int zw = config_.latent.sample_width();
  const nn::Activation relu = nn::Activation::kRelu;
  nn::ParamList<float> p;
  if (config_.kind == LocalEncoderKind::kVrnn) {
    phi_x_ = nn::Mlp<float>({in, H, H}, relu, rng, "local.phi_x", false);
    phi_z_ = nn::Mlp<float>({zw, H, H}, relu, rng, "local.phi_z", false);
    posterior_ = nn::Mlp<float>({2 * H, H, out}, relu, rng, "local.posterior");
    prior_ = nn::Mlp<float>({H, H, out}, relu, rng, "local.prior");
    gru_ = nn::GruCell<float>(2 * H, H, rng, "local.gru");
  } else {
    // The ablation's widths are all H (300 in OCEAN's runs, REFERENCE.md section 4).
    lstm_in_ = nn::Mlp<float>({in, H, H, H}, relu, rng, "local.mlp", false);
    lstm_ = nn::LstmCell<float>(H, H, rng, "local.lstm");
    lstm_out_ = nn::Linear<float>(H, out, true, rng, "local.out");
  }
  adam_ = nn::Adam<float>(params(), {.lr = config_.lr});
}

int LocalEncoder::input_dim() const {
  return config_.input == TrInput::kEvery ? config_.transition_dim
                                          : config_.temporal_resolution * config_.transition_dim;
}

nn::ParamList<float> LocalEncoder::params() {
  nn::ParamList<float> p;
  if (config_.kind == LocalEncoderKind::kVrnn) {
    phi_x_.params(p);
    phi_z_.params(p);
    posterior_.params(p);
    prior_.params(p);
    gru_.params(p);
  } else {
    lstm_in_.params(p);
    lstm_.params(p);
    lstm_out_.params(p);
  }
  return p;
}

Var LocalEncoder::features(nn::Tape<float>& t, Var input) {
  return (config_.kind == LocalEncoderKind::kVrnn ? phi_x_ : lstm_in_).forward(t, input);
}

LocalEncoder::Step LocalEncoder::cell(nn::Tape<float>& t, Var x, Var h, Var c, Rng& rng) {
  const LatentSpace& space = config_.latent;
  Step s;
  if (config_.kind == LocalEncoderKind::kVrnn) {  // x = phi_x(c_j): (N, H)
    const Posterior q = space.per_step(t, posterior_.forward(t, t.concat({x, h})));
    const Posterior p = space.per_step(t, prior_.forward(t, h));  // learned prior on h_j
    s.kl = space.kl(t, q, p);                                     // (N, 1), paper eq. 6
    s.z = space.sample(t, q, rng);                                // (N, width)
    s.h = gru_.forward(t, t.concat({x, phi_z_.forward(t, s.z)}), h);
  } else {
    lstm_.forward(t, x, h, c, s.h, s.c);
    const Posterior q = space.per_step(t, lstm_out_.forward(t, s.h));
    s.kl = space.kl_to_prior(t, q);  // the ablation: KL to the fixed prior
    s.z = space.sample(t, q, rng);
  }
  return s;
}

LocalEncoder::Run LocalEncoder::run(nn::Tape<float>& t, Var inputs, int steps, Rng& rng,
                                    std::span<const int> valid_steps) {
  if (steps < 1 || t.value(inputs).rows() % steps != 0)
    throw std::invalid_argument("local encoder: no inputs, or not S N rows");
  if (t.value(inputs).cols() != input_dim())
    throw std::invalid_argument("local encoder: input has the wrong width");
  const Eigen::Index N = t.value(inputs).rows() / steps;
  const int H = config_.hidden;
  std::vector<Var> entries;
  entries.reserve(size_t(steps) + 1);
  const LatentSpace& space = config_.latent;
  entries.push_back(space.sample(t, space.prior(t, N), rng));  // entry 0: the fixed prior
  if (!valid_steps.empty() && Eigen::Index(valid_steps.size()) != N)
    throw std::invalid_argument("local encoder: one valid step count per sequence");
  Var h = t.fill(N, H, 0.f), c = t.fill(N, H, 0.f), kl;
  const Var x = features(t, inputs);  // (S N, H): every step's input features at once
  for (int j = 0; j < steps; ++j) {
    const Step s = cell(t, t.slice_rows(x, j * N, N), h, c, rng);
    entries.push_back(s.z);
    Var step_kl = s.kl;
    if (!valid_steps.empty()) {  // padding after an early end adds no KL
      mask_.resize(N, 1);
      for (Eigen::Index i = 0; i < N; ++i)
        mask_(i, 0) = int(j) < valid_steps[size_t(i)] ? 1.f : 0.f;
      step_kl = t.mul(step_kl, t.input(mask_));
    }
    kl = kl.id < 0 ? step_kl : t.add(kl, step_kl);
    h = s.h;
    c = s.c;
  }
  return {t.concat_rows(entries), kl};
}

void LocalEncoder::reset(Rng& rng) {
  h_.setZero(1, config_.hidden);
  c_.setZero(1, config_.hidden);
  config_.latent.sample(config_.latent.prior_values<float>(), rng, z_);
}

void LocalEncoder::step(const float* input, Rng& rng) {
  in_ = Eigen::Map<const nn::Mat>(input, 1, input_dim());
  tape_.clear();
  const Step s =
      cell(tape_, features(tape_, tape_.input(in_)), tape_.input(h_), tape_.input(c_), rng);
  z_ = tape_.value(s.z);
  h_ = tape_.value(s.h);
  if (config_.kind == LocalEncoderKind::kLstm) c_ = tape_.value(s.c);
}

void LocalEncoder::save(BinaryWriter& out) const {
  put_params(out, const_cast<LocalEncoder&>(*this).params());
  put_adam(out, adam_);
}

void LocalEncoder::load(BinaryReader& in) {
  get_params(in, params());
  get_adam(in, adam_);
}

}  // namespace ocean
