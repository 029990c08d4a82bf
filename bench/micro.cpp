#include "bench/micro.h"

#include <chrono>
#include <vector>

#include "agents/nn/layers.h"
#include "baselines/context_agent.h"
#include "tasks/registry.h"

namespace ocean::bench {
namespace {

using Clock = std::chrono::steady_clock;

double seconds(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

ContextAgentConfig pearl_sized() {
  ContextAgentConfig c;
  c.obs_dim = 20;
  c.act_dim = 6;
  c.global = LatentSpace::from_json(
      nlohmann::json::parse(R"([{"family":"gaussian","groups":1,"dim":5}])"));
  c.encoder_size = 200;
  c.encoder_depth = 3;
  c.sac.net_size = 300;
  c.sac.net_depth = 3;
  return c;
}

void fill(nn::Mat& m, Rng& rng) {
  for (Eigen::Index i = 0; i < m.size(); ++i) m.data()[i] = float(rng.uniform(-1, 1));
}

}  // namespace

UpdateBench bench_update(int threads, int updates) {
  nn::set_num_threads(threads);
  Rng rng(1);
  ContextAgent agent(pearl_sized(), rng);
  MetaBatch b;
  b.tasks = 16;
  b.context_rows = 100;
  b.rl_rows = 256;
  b.context.resize(16 * 100, agent.context_dim());
  b.rl.resize(16 * 256, 20, 6);
  fill(b.context, rng);
  for (nn::Mat* m : {&b.rl.obs, &b.rl.act, &b.rl.reward, &b.rl.next_obs}) fill(*m, rng);
  b.rl.terminal.setZero();

  std::vector<nn::GemmShape> shapes;
  nn::record_gemm_shapes(&shapes);
  agent.train(b, rng);  // warm-up, and the list of products one update makes
  nn::record_gemm_shapes(nullptr);
  agent.train(b, rng);
  const auto t0 = Clock::now();
  for (int i = 0; i < updates; ++i) agent.train(b, rng);
  const double update_s = seconds(t0) / updates;

  // The same products, bare: operands of the recorded shapes, outputs reused.
  struct Product {
    nn::Mat a, b, c;
    nn::GemmShape s;
  };
  std::vector<Product> products;
  double flops = 0;
  for (const nn::GemmShape& s : shapes) {
    Product p;
    p.s = s;
    p.a.resize(s.trans_a ? s.k : s.m, s.trans_a ? s.m : s.k);
    p.b.resize(s.trans_b ? s.n : s.k, s.trans_b ? s.k : s.n);
    p.c.setZero(s.m, s.n);
    fill(p.a, rng);
    fill(p.b, rng);
    flops += 2.0 * double(s.m) * double(s.n) * double(s.k);
    products.push_back(std::move(p));
  }
  auto run_products = [&] {
    for (Product& p : products) nn::gemm(p.c, p.a, p.s.trans_a, p.b, p.s.trans_b, p.s.accumulate);
  };
  run_products();
  const auto t1 = Clock::now();
  for (int i = 0; i < updates; ++i) run_products();
  const double raw_s = seconds(t1) / updates;
  nn::set_num_threads(1);

  UpdateBench r;
  r.ms_per_update = update_s * 1e3;
  r.gflop_per_update = flops / 1e9;
  r.gflops = flops / update_s / 1e9;
  r.raw_gflops = flops / raw_s / 1e9;
  r.fraction = raw_s / update_s;
  r.products = int(shapes.size());
  return r;
}

double bench_rollout(int steps) {
  nn::set_num_threads(1);
  std::unique_ptr<tasks::Family> family = tasks::make_family("cheetah-vel");
  const tasks::TaskSet set = family->sample_tasks(0);
  std::unique_ptr<tasks::Env> env = family->make_env(set.train[0]);
  Rng rng(2);
  ContextAgentConfig c = pearl_sized();
  c.obs_dim = env->obs_dim();
  c.act_dim = env->act_dim();
  ContextAgent agent(c, rng);
  std::vector<float> obs(env->obs_dim()), next(env->obs_dim()), act(env->act_dim());
  auto loop = [&](int n) {
    uint64_t episode = 0;
    env->reset(episode++, obs.data());
    agent.start_trajectory(rng);
    for (int t = 0; t < n; ++t) {
      agent.act(obs.data(), false, rng, act.data());
      const tasks::StepResult s = env->step(act.data(), next.data());
      agent.observe(obs.data(), act.data(), s.reward, next.data(), s.terminated, rng);
      std::swap(obs, next);
      if (s.terminated || s.truncated) {
        agent.reset_belief();
        env->reset(episode++, obs.data());
        agent.start_trajectory(rng);
      }
    }
  };
  loop(1000);
  const auto t0 = Clock::now();
  loop(steps);
  return steps / seconds(t0);
}

}  // namespace ocean::bench
