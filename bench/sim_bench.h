#pragma once
// Shared pieces of the simulator benchmarks: the threaded batch loop, and a reporter that keeps
// each benchmark's items per second (env steps per second) for the summary lines.

#include <benchmark/benchmark.h>
#include <unistd.h>

#include <cstdio>
#include <map>
#include <string>
#include <thread>
#include <vector>

namespace ocean::bench {

class RateReporter : public benchmark::ConsoleReporter {
 public:
  RateReporter() : ConsoleReporter(isatty(fileno(stdout)) ? OO_ColorTabular : OO_Tabular) {}
  void ReportRuns(const std::vector<Run>& runs) override {
    ConsoleReporter::ReportRuns(runs);
    for (const Run& run : runs) {
      const auto rate = run.counters.find("items_per_second");
      if (run.run_type == Run::RT_Iteration && rate != run.counters.end())
        rates[run.benchmark_name()] = rate->second;
    }
  }
  std::map<std::string, double> rates;  // benchmark name -> items (env steps) per second
};

/// Steps `num_envs` envs in a batch split evenly over state.range(0) threads: each iteration
/// every env takes `batch_steps` env steps, `step(i, k)` stepping env i with the k-th of
/// `action_steps` pre-drawn actions; env i starts at its own offset, so the envs follow
/// different paths. Items are env steps over all envs.
template <class Step>
void run_batch(benchmark::State& state, int num_envs, int batch_steps, int action_steps,
               const Step& step) {
  const int threads = static_cast<int>(state.range(0));
  auto run = [&](int first, int last, int t0) {
    for (int k = 0; k < batch_steps; ++k)
      for (int i = first; i < last; ++i) step(i, (t0 + k + 97 * i) % action_steps);
  };
  std::vector<std::thread> pool;
  int t = 0;
  for (auto _ : state) {
    const int per_thread = num_envs / threads;
    for (int w = 1; w < threads; ++w)
      pool.emplace_back(run, w * per_thread, (w + 1) * per_thread, t);
    run(0, per_thread, t);
    for (std::thread& worker : pool) worker.join();
    pool.clear();
    t = (t + batch_steps) % action_steps;
  }
  state.SetItemsProcessed(state.iterations() * num_envs * batch_steps);
}

}  // namespace ocean::bench
