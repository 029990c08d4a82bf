// Env steps per second of the humanoid (one env step = frame_skip = 5 Bullet steps of 0.003 s),
// with actions drawn beforehand in the ctrl range and an episode restarting from the start pose
// every kEpisodeSteps env steps (the humanoid falls and then thrashes on the ground, as under a
// random policy): one env on one thread, a batch of envs on one and two threads, and (when MuJoCo
// is installed) MuJoCo simulating the MJCF generated from our own model, once with gym's solver
// options (RK4, PGS, 50 iterations) and once with ours (semi-implicit Euler, PGS, as many
// iterations as our Bullet solver). After the table a summary prints ours/MuJoCo and the
// two-thread scaling.
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <map>
#include <memory>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "bench/sim_bench.h"
#include "sim/humanoid.h"

#ifdef OCEAN_WITH_MUJOCO
#include <mujoco/mujoco.h>

#include <cstring>

#include "sim/humanoid_mjcf.h"
#endif

namespace {

using ocean::sim::kHumanoidJoints;

constexpr int kActionSteps = 4096;  // pre-drawn actions, cycled
constexpr int kEpisodeSteps = 500;  // env steps between resets to the start pose
constexpr int kBatchEnvs = 8;       // envs in the threaded batch
constexpr int kBatchSteps = 20;     // env steps of every env per benchmark iteration

// kActionSteps x kHumanoidJoints uniform ctrl in the model's ctrl range, from seed.
std::vector<double> draw_actions(unsigned seed) {
  const double limit = ocean::sim::humanoid_model().ctrl_limit;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> uniform(-limit, limit);
  std::vector<double> actions(static_cast<size_t>(kActionSteps) * kHumanoidJoints);
  for (double& a : actions) a = uniform(rng);
  return actions;
}

// One env: step, and return to the start pose every kEpisodeSteps steps.
class Episode {
 public:
  Episode() : humanoid_(ocean::sim::humanoid_model()) { reset(); }
  void step(const double* ctrl) {
    humanoid_.step(ctrl);
    if (++t_ == kEpisodeSteps) reset();
  }
  const ocean::sim::Humanoid& humanoid() const { return humanoid_; }

 private:
  void reset() {
    const auto qpos = ocean::sim::humanoid_init_qpos(humanoid_.model());
    const std::array<double, ocean::sim::kHumanoidQvel> qvel{};
    humanoid_.reset(qpos.data(), qvel.data());
    t_ = 0;
  }
  ocean::sim::Humanoid humanoid_;
  int t_ = 0;
};

void BM_Humanoid(benchmark::State& state) {
  Episode env;
  const std::vector<double> actions = draw_actions(0);
  int t = 0;
  for (auto _ : state) {
    env.step(&actions[kHumanoidJoints * t]);
    t = (t + 1) % kActionSteps;
  }
  std::array<double, ocean::sim::kHumanoidQpos> qpos;
  env.humanoid().get_qpos(qpos.data());
  benchmark::DoNotOptimize(qpos);
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_Humanoid);

// kBatchEnvs humanoids split evenly over state.range(0) threads; each iteration every env takes
// kBatchSteps env steps. Items are env steps over all envs.
void BM_HumanoidBatch(benchmark::State& state) {
  std::vector<std::unique_ptr<Episode>> envs;
  for (int i = 0; i < kBatchEnvs; ++i) envs.push_back(std::make_unique<Episode>());
  const std::vector<double> actions = draw_actions(0);
  ocean::bench::run_batch(state, kBatchEnvs, kBatchSteps, kActionSteps,
                          [&](int i, int k) { envs[i]->step(&actions[kHumanoidJoints * k]); });
}
BENCHMARK(BM_HumanoidBatch)->Arg(1)->Arg(2)->UseRealTime();

#ifdef OCEAN_WITH_MUJOCO
// MuJoCo stepping the MJCF generated from our HumanoidModel (the same robot by construction),
// under the same protocol as BM_Humanoid.
void run_mujoco(benchmark::State& state, const ocean::sim::HumanoidMjcfOptions& options) {
  const ocean::sim::HumanoidModel& model = ocean::sim::humanoid_model();
  const std::string xml = ocean::sim::humanoid_mjcf(model, options);
  auto vfs = std::make_unique<mjVFS>();
  mj_defaultVFS(vfs.get());
  mj_makeEmptyFileVFS(vfs.get(), "humanoid.xml", static_cast<int>(xml.size()));
  std::memcpy(vfs->filedata[mj_findFileVFS(vfs.get(), "humanoid.xml")], xml.data(), xml.size());
  char error[1000] = "";
  mjModel* m = mj_loadXML("humanoid.xml", vfs.get(), error, sizeof error);
  mj_deleteVFS(vfs.get());
  if (m == nullptr) {
    state.SkipWithError(error);
    return;
  }
  mjData* d = mj_makeData(m);
  const std::vector<double> actions = draw_actions(0);
  int t = 0, episode_t = 0;
  for (auto _ : state) {
    std::memcpy(d->ctrl, &actions[kHumanoidJoints * t], kHumanoidJoints * sizeof(double));
    for (int k = 0; k < model.frame_skip; ++k) mj_step(m, d);
    t = (t + 1) % kActionSteps;
    if (++episode_t == kEpisodeSteps) {
      mj_resetData(m, d);
      episode_t = 0;
    }
  }
  state.SetItemsProcessed(state.iterations());
  mj_deleteData(d);
  mj_deleteModel(m);
}

// gym's humanoid.xml options: RK4, PGS, 50 iterations.
void BM_MuJoCoHumanoidGym(benchmark::State& state) {
  run_mujoco(state, {});
}
BENCHMARK(BM_MuJoCoHumanoidGym);

// Our integrator and solver effort: semi-implicit Euler, PGS, our Bullet iteration count.
void BM_MuJoCoHumanoidEuler(benchmark::State& state) {
  run_mujoco(state, {"Euler", "PGS", ocean::sim::humanoid_model().solver_iterations});
}
BENCHMARK(BM_MuJoCoHumanoidEuler);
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
  if (has("BM_HumanoidBatch/1/real_time") && has("BM_HumanoidBatch/2/real_time")) {
    std::printf("humanoid batch of %d: %.0f env steps/s on 2 threads, %.2fx one thread\n",
                kBatchEnvs, r.at("BM_HumanoidBatch/2/real_time"),
                r.at("BM_HumanoidBatch/2/real_time") / r.at("BM_HumanoidBatch/1/real_time"));
  }
  if (has("BM_Humanoid") && has("BM_MuJoCoHumanoidGym")) {
    std::printf(
        "humanoid: ours %.0f env steps/s, MuJoCo (gym options: RK4, PGS 50) %.0f env steps/s, "
        "ours/MuJoCo %.2fx\n",
        r.at("BM_Humanoid"), r.at("BM_MuJoCoHumanoidGym"),
        r.at("BM_Humanoid") / r.at("BM_MuJoCoHumanoidGym"));
  }
  if (has("BM_Humanoid") && has("BM_MuJoCoHumanoidEuler")) {
    std::printf(
        "humanoid: ours %.0f env steps/s, MuJoCo (Euler, PGS %d) %.0f env steps/s, "
        "ours/MuJoCo %.2fx\n",
        r.at("BM_Humanoid"), ocean::sim::humanoid_model().solver_iterations,
        r.at("BM_MuJoCoHumanoidEuler"), r.at("BM_Humanoid") / r.at("BM_MuJoCoHumanoidEuler"));
  }
  return 0;
}
