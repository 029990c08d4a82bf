#include "ocean/global_encoder.h"

#include <stdexcept>
#include <string>

namespace ocean {
namespace {

std::vector<int> widths(int in, int size, int depth, int out) {
  std::vector<int> w{in};
  for (int i = 0; i < depth; ++i) w.push_back(size);
  w.push_back(out);
  return w;
}

}  // namespace

GlobalEncoder::GlobalEncoder(LatentSpace space, Product product, int context_dim, int size,
                             int depth, double lr, Rng& rng)
    : space_(std::move(space)),
      product_(product),
      context_dim_(context_dim),
      mlp_(widths(context_dim, size, depth, space_.output_width()), nn::Activation::kRelu, rng,
           "encoder"),
      adam_(mlp_.params(), {.lr = lr}) {
  reset();
}

void GlobalEncoder::reset() {
  belief_ = space_.prior_values<float>();
  online_.clear();
}

void GlobalEncoder::infer(const nn::Mat& context) {
  if (context.cols() != context_dim_)
    throw std::invalid_argument("infer_posterior: context rows have " +
                                std::to_string(context.cols()) + " columns, expected " +
                                std::to_string(context_dim_));
  if (context.rows() == 0) return;
  mlp_.infer(context, outputs_);  // (n, out)
  tape_.clear();
  const Posterior q =
      space_.product(tape_, tape_.input(outputs_), 1, int(context.rows()), product_);
  belief_ = space_.values(tape_, q);
}

void GlobalEncoder::infer_online() {
  const Eigen::Index rows = Eigen::Index(online_.size()) / context_dim_;
  if (rows > 0) infer(Eigen::Map<const nn::Mat>(online_.data(), rows, context_dim_));
}

void GlobalEncoder::observe(const float* row) {
  online_.insert(online_.end(), row, row + context_dim_);
}

GlobalEncoder::Posteriors GlobalEncoder::posteriors(nn::Tape<float>& t, const nn::Mat& context,
                                                    int tasks, int contexts, GlobalKl kl_on) {
  const nn::Var outputs = mlp_.forward(t, t.input(context));  // (T n, out)
  Posteriors p;
  p.q = space_.product(t, outputs, tasks, contexts, product_);
  if (kl_on == GlobalKl::kAggregate)
    p.kl = t.sum(space_.kl_to_prior(t, p.q));  // sum over tasks of KL(q(z|c) || p(z))
  else  // sum over tasks and contexts of KL(q(z|c_i) || p(z)) (OCEAN's --unitkl)
    p.kl = t.sum(space_.kl_to_prior(t, space_.per_step(t, outputs)));
  return p;
}

void GlobalEncoder::step(double max_grad_norm) {
  if (max_grad_norm > 0) nn::clip_grad_norm(adam_.params(), max_grad_norm);
  adam_.step();
}

void GlobalEncoder::save(BinaryWriter& out) const {
  put_params(out, const_cast<nn::Mlp<float>&>(mlp_).params());
  put_adam(out, adam_);
}

void GlobalEncoder::load(BinaryReader& in) {
  get_params(in, mlp_.params());
  get_adam(in, adam_);
}

}  // namespace ocean
