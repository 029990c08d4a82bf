// The global encoder: belief from context, reset to the prior, online context equal to the same
// rows given at once, the context-width error, and each latent family learning two tasks apart.
#include "ocean/global_encoder.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <string>

namespace ocean {
namespace {

GlobalEncoder make(Rng& rng) {
  return GlobalEncoder(LatentSpace::from_json(
                           nlohmann::json::parse(R"([{"family":"dirichlet","groups":2,"dim":3}])")),
                       Product::kWeighted, 5, 16, 2, 3e-4, rng);
}

TEST(GlobalEncoder, OnlineContextEqualsTheSameRowsAtOnce) {
  Rng init(1);
  GlobalEncoder enc = make(init);
  const nn::Mat prior = enc.belief().blocks[0].a;
  EXPECT_TRUE((prior.array() == 0.7f).all());  // Dir(alpha0 = 0.7)
  Rng data(2);
  nn::Mat context(6, 5);
  for (Eigen::Index i = 0; i < context.size(); ++i) context.data()[i] = float(data.uniform(-1, 1));
  enc.infer(context);
  const nn::Mat at_once = enc.belief().blocks[0].a;
  EXPECT_NE(at_once, prior);
  enc.reset();
  EXPECT_EQ(enc.belief().blocks[0].a, prior);
  for (Eigen::Index r = 0; r < context.rows(); ++r) enc.observe(&context(r, 0));
  enc.infer_online();
  EXPECT_EQ(enc.belief().blocks[0].a, at_once);
  EXPECT_THROW(enc.infer(nn::Mat::Zero(2, 4)), std::invalid_argument);
}

TEST(GlobalEncoder, ContextRowLayout) {
  const float obs[2] = {1, 2}, act[1] = {3}, next[2] = {4, 5};
  float row[6];
  ASSERT_EQ(context_width(2, 1, true), 6);
  write_context_row(obs, act, 9.f, next, 2, 1, true, row);
  const float expect[6] = {1, 2, 3, 9, 4, 5};
  for (int i = 0; i < 6; ++i) EXPECT_EQ(row[i], expect[i]);
}

// Trains the encoder and a small head on two tasks whose context rows say which task they are
// (first column: the task's sign s = +-1 on one row in `informative_every`, 0 on the others;
// then noise), the head reading a draw of z and regressing s, plus kl_lambda times the KL summed
// over the tasks, as PEARL's loss. Returns the head's squared error over the last 50 of `steps`
// updates: about 1 when z carries nothing of the task (the head predicts 0), about 0 when it
// tells the tasks apart.
double fit_two_tasks(const char* latent, int informative_every, int steps, double kl_lambda) {
  Rng rng(7);
  constexpr int kTasks = 2, kContexts = 64, kWidth = 4;
  GlobalEncoder enc(LatentSpace::from_json(nlohmann::json::parse(latent)), Product::kWeighted,
                    kWidth, 32, 2, 1e-3, rng);
  nn::Mlp<float> head({enc.space().sample_width(), 32, 1}, nn::Activation::kRelu, rng, "head");
  nn::Adam<float> head_adam(head.params(), {.lr = 1e-3});
  nn::Mat context(kTasks * kContexts, kWidth), target(kTasks, 1);
  double late = 0;
  for (int step = 0; step < steps; ++step) {
    for (int t = 0; t < kTasks; ++t) {
      const float sign = (step + t) % 2 ? 1.f : -1.f;  // which task is first changes every step
      target(t, 0) = sign;
      for (int i = 0; i < kContexts; ++i) {
        const int r = t * kContexts + i;
        context(r, 0) = i % informative_every == 0 ? sign : 0.f;
        for (int c = 1; c < kWidth; ++c) context(r, c) = float(rng.uniform(-1, 1));
      }
    }
    nn::Tape<float> tape;
    const GlobalEncoder::Posteriors p =
        enc.posteriors(tape, context, kTasks, kContexts, GlobalKl::kAggregate);
    const nn::Var z = enc.space().sample(tape, p.q, rng);
    const nn::Var mse = tape.mean(tape.square(tape.sub(head.forward(tape, z), tape.input(target))));
    const nn::Var loss = tape.add(mse, tape.affine(p.kl, float(kl_lambda)));
    enc.zero_grad();
    head_adam.zero_grad();
    tape.backward(loss);
    enc.step(0);
    head_adam.step();
    if (step >= steps - 50) late += tape.scalar(mse) / 50;
  }
  return late;
}

// Every family's posterior carries the task when every context row says it: a fault in a
// family's product, sampler or gradient would leave z uninformative (error about 1). So do the
// Gaussian and the Dirichlet when one row in 64 does (as the sparse point robot's few rewarded
// steps); the categorical does not, by OCEAN's floor: log(p_i + 1e-11) caps one row's evidence at
// about 25 nats, 0.4 once the weighted product averages it over 64 rows (without the floor its
// error here was 0.19). The errors are printed.
TEST(GlobalEncoder, EachFamilyLearnsTwoTasksApart) {
  for (const char* latent : {R"([{"family":"gaussian","groups":1,"dim":6}])",
                             R"([{"family":"dirichlet","groups":3,"dim":2}])",
                             R"([{"family":"categorical","groups":3,"dim":2}])"}) {
    SCOPED_TRACE(latent);
    for (const int every : {1, 64}) {
      const double error = fit_two_tasks(latent, every, 1500, 0.1);
      std::printf("%s, one informative row in %d: error %.4f\n", latent, every, error);
      if (every == 64 && std::string(latent).find("categorical") != std::string::npos)
        EXPECT_GT(error, 0.5) << "the floor should cap a single row's evidence";
      else
        EXPECT_LT(error, 0.5) << "one informative row in " << every;
    }
  }
}

}  // namespace
}  // namespace ocean
