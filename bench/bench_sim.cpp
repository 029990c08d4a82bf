// Env steps per second of the 2-D robots (one env step = frame_skip physics steps), with actions
// drawn beforehand: the point robot, the half-cheetah on one thread, a batch of cheetahs on one and
// two threads, and (when MuJoCo is installed) MuJoCo simulating our own cheetah's MJCF.
// After the table a summary prints our/MuJoCo speed and the two-thread scaling.
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <cstdio>
#include <map>
#include <memory>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "bench/sim_bench.h"
#include "sim/half_cheetah.h"
#include "sim/point_robot.h"

#ifdef OCEAN_WITH_MUJOCO
#include <mujoco/mujoco.h>

#include <cstring>

#include "sim/half_cheetah_mjcf.h"
#endif

namespace {

using ocean::sim::kCheetahHinges;

constexpr int kActionSteps = 4096;  // pre-drawn actions, cycled
constexpr int kBatchEnvs = 16;      // envs in the threaded batch
constexpr int kBatchSteps = 50;     // env steps of every env per benchmark iteration

// kActionSteps x dim uniform actions in [lo, hi], from seed.
std::vector<double> draw_actions(int dim, double lo, double hi, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> uniform(lo, hi);
  std::vector<double> actions(static_cast<size_t>(kActionSteps) * dim);
  for (double& a : actions) a = uniform(rng);
  return actions;
}

const ocean::sim::CheetahModel& cheetah_model() {
  static const ocean::sim::CheetahModel model = ocean::sim::make_cheetah_model();
  return model;
}

void BM_PointRobot(benchmark::State& state) {
  const ocean::sim::PointRobotModel model;
  ocean::sim::PointRobot robot(model);
  const std::vector<double> actions = draw_actions(2, -0.2, 0.2, 0);
  int t = 0;
  for (auto _ : state) {
    robot.step(&actions[2 * t]);
    t = (t + 1) % kActionSteps;
  }
  benchmark::DoNotOptimize(robot.position());
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_PointRobot);

void BM_HalfCheetah(benchmark::State& state) {
  ocean::sim::HalfCheetah cheetah(cheetah_model());
  const std::vector<double> actions = draw_actions(kCheetahHinges, -1, 1, 0);
  int t = 0;
  for (auto _ : state) {
    cheetah.step(&actions[kCheetahHinges * t]);
    t = (t + 1) % kActionSteps;
  }
  double qpos[ocean::sim::kCheetahDof];
  cheetah.get_qpos(qpos);
  benchmark::DoNotOptimize(qpos);
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_HalfCheetah);

// kBatchEnvs cheetahs split evenly over state.range(0) threads; each iteration every env takes
// kBatchSteps env steps. Items are env steps over all envs.
void BM_HalfCheetahBatch(benchmark::State& state) {
  std::vector<std::unique_ptr<ocean::sim::HalfCheetah>> envs;
  for (int i = 0; i < kBatchEnvs; ++i) {
    envs.push_back(std::make_unique<ocean::sim::HalfCheetah>(cheetah_model()));
  }
  const std::vector<double> actions = draw_actions(kCheetahHinges, -1, 1, 0);
  ocean::bench::run_batch(state, kBatchEnvs, kBatchSteps, kActionSteps,
                          [&](int i, int k) { envs[i]->step(&actions[kCheetahHinges * k]); });
}
BENCHMARK(BM_HalfCheetahBatch)->Arg(1)->Arg(2)->UseRealTime();

#ifdef OCEAN_WITH_MUJOCO
// MuJoCo stepping the MJCF generated from our CheetahModel (the same robot by construction).
void BM_MuJoCoHalfCheetah(benchmark::State& state) {
  const std::string xml = ocean::sim::cheetah_mjcf(cheetah_model());
  auto vfs = std::make_unique<mjVFS>();
  mj_defaultVFS(vfs.get());
  mj_makeEmptyFileVFS(vfs.get(), "cheetah.xml", static_cast<int>(xml.size()));
  std::memcpy(vfs->filedata[mj_findFileVFS(vfs.get(), "cheetah.xml")], xml.data(), xml.size());
  char error[1000] = "";
  mjModel* m = mj_loadXML("cheetah.xml", vfs.get(), error, sizeof error);
  mj_deleteVFS(vfs.get());
  if (m == nullptr) {
    state.SkipWithError(error);
    return;
  }
  mjData* d = mj_makeData(m);
  const std::vector<double> actions = draw_actions(kCheetahHinges, -1, 1, 0);
  const int frame_skip = cheetah_model().frame_skip;
  int t = 0;
  for (auto _ : state) {
    std::memcpy(d->ctrl, &actions[kCheetahHinges * t], kCheetahHinges * sizeof(double));
    for (int k = 0; k < frame_skip; ++k) mj_step(m, d);
    t = (t + 1) % kActionSteps;
  }
  state.SetItemsProcessed(state.iterations());
  mj_deleteData(d);
  mj_deleteModel(m);
}
BENCHMARK(BM_MuJoCoHalfCheetah);
#endif

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  ocean::bench::RateReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  const auto& r = reporter.rates;
  const auto has = [&](const char* name) { return r.count(name) > 0; };
  if (has("BM_HalfCheetahBatch/1/real_time") && has("BM_HalfCheetahBatch/2/real_time")) {
    std::printf("half-cheetah batch of %d: %.0f env steps/s on 2 threads, %.2fx one thread\n",
                kBatchEnvs, r.at("BM_HalfCheetahBatch/2/real_time"),
                r.at("BM_HalfCheetahBatch/2/real_time") / r.at("BM_HalfCheetahBatch/1/real_time"));
  }
  if (has("BM_HalfCheetah") && has("BM_MuJoCoHalfCheetah")) {
    std::printf("half-cheetah: ours %.0f env steps/s, MuJoCo %.0f env steps/s, ours/MuJoCo %.2fx\n",
                r.at("BM_HalfCheetah"), r.at("BM_MuJoCoHalfCheetah"),
                r.at("BM_HalfCheetah") / r.at("BM_MuJoCoHalfCheetah"));
  }
  return 0;
}
