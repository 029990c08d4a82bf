// Benchmark of the neural-network core against the machine's limit for the same work:
//  1. forward + backward of a 31-300-300-300-1 ReLU MLP on 4096 rows (tape, GFLOP/s);
//  2. the bare Eigen matrix products of the same shapes (GFLOP/s);
//  3. batch-1 forward of the same MLP vs the bare matrix-vector products of its four layers.
// Each at 1 and 2 threads. A summary with the ratios is printed after the runs.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <map>
#include <string>

#include "agents/nn/layers.h"

namespace {

using ocean::Rng;
using namespace ocean::nn;

constexpr int kRows = 4096;
const std::vector<int> kWidths = {31, 300, 300, 300, 1};

Mat random_mat(int r, int c, uint64_t seed) {
  Rng rng(seed);
  Mat m(r, c);
  fill_uniform<float>(m, -1.f, 1.f, rng);
  return m;
}

// FLOPs of forward + backward: every layer's forward product and weight gradient, and the
// input gradient of every layer but the first (the data needs none).
double train_flops() {
  double f = 0;
  for (size_t i = 0; i + 1 < kWidths.size(); ++i) {
    const double layer = 2.0 * kRows * kWidths[i] * kWidths[i + 1];
    f += (i == 0 ? 2 : 3) * layer;
  }
  return f;
}

void set_gflops(benchmark::State& state, double flops) {
  state.counters["GFLOP/s"] =
      benchmark::Counter(flops / 1e9, benchmark::Counter::kIsIterationInvariantRate);
}

void BM_MlpForwardBackward(benchmark::State& state) {
  set_num_threads(static_cast<int>(state.range(0)));
  Rng rng(1);
  Mlp<float> mlp(kWidths, Activation::kRelu, rng, "q");
  ParamList<float> params = mlp.params();
  const Mat x = random_mat(kRows, kWidths.front(), 2);
  const Mat seed = Mat::Constant(kRows, 1, 1.f / kRows);
  Tape<float> tape;
  for (auto _ : state) {
    tape.clear();
    for (Param<float>* p : params) p->grad.setZero();
    tape.backward(mlp.forward(tape, tape.input(x)), seed);
    benchmark::DoNotOptimize(params[0]->grad.data());
  }
  set_gflops(state, train_flops());
  set_num_threads(1);
}

// The same products as BM_MlpForwardBackward, nothing else: at 1 thread Eigen's own product, at
// 2 threads Eigen's product on each half of the output rows (what the core does).
void BM_RawProducts(benchmark::State& state) {
  const int threads = static_cast<int>(state.range(0));
  set_num_threads(threads);
  const size_t layers = kWidths.size() - 1;
  std::vector<Mat> w, h, g, dw, dh;
  for (size_t i = 0; i < layers; ++i) {
    w.push_back(random_mat(kWidths[i], kWidths[i + 1], 10 + i));
    h.push_back(random_mat(kRows, kWidths[i], 20 + i));      // layer inputs
    g.push_back(random_mat(kRows, kWidths[i + 1], 30 + i));  // output gradients
    dw.emplace_back(kWidths[i], kWidths[i + 1]);
    dh.emplace_back(kRows, kWidths[i]);
  }
  std::vector<Mat> out(layers);
  for (size_t i = 0; i < layers; ++i) out[i].resize(kRows, kWidths[i + 1]);
  for (auto _ : state) {
    for (size_t i = 0; i < layers; ++i) {
      if (threads == 1) {
        out[i].noalias() = h[i] * w[i];
        dw[i].noalias() = h[i].transpose() * g[i];
        if (i > 0) dh[i].noalias() = g[i] * w[i].transpose();
      } else {
        gemm(out[i], h[i], false, w[i], false, false);
        gemm(dw[i], h[i], true, g[i], false, false);
        if (i > 0) gemm(dh[i], g[i], false, w[i], true, false);
      }
    }
    benchmark::DoNotOptimize(dw[0].data());
  }
  set_gflops(state, train_flops());
  set_num_threads(1);
}

void BM_MlpBatch1Forward(benchmark::State& state) {
  Rng rng(1);
  Mlp<float> mlp(kWidths, Activation::kRelu, rng, "pi");
  const Mat x = random_mat(1, kWidths.front(), 2);
  Mat y;
  for (auto _ : state) {
    mlp.infer(x, y);
    benchmark::DoNotOptimize(y.data());
  }
}

void BM_BareMatVec(benchmark::State& state) {
  const size_t layers = kWidths.size() - 1;
  std::vector<Mat> w, v;
  for (size_t i = 0; i < layers; ++i) {
    w.push_back(random_mat(kWidths[i], kWidths[i + 1], 10 + i));
    v.push_back(random_mat(1, kWidths[i + 1], 40 + i));
  }
  const Mat x = random_mat(1, kWidths.front(), 2);
  for (auto _ : state) {
    v[0].noalias() = x * w[0];
    for (size_t i = 1; i < layers; ++i) v[i].noalias() = v[i - 1] * w[i];
    benchmark::DoNotOptimize(v.back().data());
  }
}

BENCHMARK(BM_MlpForwardBackward)
    ->Arg(1)
    ->Arg(2)
    ->ArgName("threads")
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RawProducts)
    ->Arg(1)
    ->Arg(2)
    ->ArgName("threads")
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_MlpBatch1Forward)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_BareMatVec)->Unit(benchmark::kMicrosecond);

// Console output as usual, plus the real time per iteration of every run, for the summary.
class Recorder : public benchmark::ConsoleReporter {
 public:
  std::map<std::string, double> seconds;
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& r : runs)
      seconds[r.benchmark_name()] =
          r.GetAdjustedRealTime() / benchmark::GetTimeUnitMultiplier(r.time_unit);
    ConsoleReporter::ReportRuns(runs);
  }
};

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  Recorder rec;
  benchmark::RunSpecifiedBenchmarks(&rec);
  auto& s = rec.seconds;
  const double flops = train_flops();
  std::printf("\nSummary (same run)\n");
  for (int t : {1, 2}) {
    const std::string suffix = "/threads:" + std::to_string(t) + "/real_time";
    const auto mlp = s.find("BM_MlpForwardBackward" + suffix),
               raw = s.find("BM_RawProducts" + suffix);
    if (mlp == s.end() || raw == s.end()) continue;
    std::printf(
        "  %d thread%s: MLP forward+backward %.1f GFLOP/s, bare products %.1f GFLOP/s: %.0f%% "
        "of the limit (floor 70%%)\n",
        t, t == 1 ? " " : "s", flops / mlp->second / 1e9, flops / raw->second / 1e9,
        100.0 * raw->second / mlp->second);
  }
  const auto fwd = s.find("BM_MlpBatch1Forward"), mv = s.find("BM_BareMatVec");
  if (fwd != s.end() && mv != s.end())
    std::printf(
        "  batch-1 forward %.2f us, bare matrix-vector products %.2f us: %.2fx (ceiling 1.5x)\n",
        fwd->second * 1e6, mv->second * 1e6, fwd->second / mv->second);
  benchmark::Shutdown();
  return 0;
}
