// stress_robots [STEPS]: every robot (through its task env: clipping, the non-finite check), on
// each of its engines this build has, under random and extreme actions for STEPS steps each
// (default 1e6), checking that every observation and reward stays finite and that no step throws
// (MuJoCo's divergence check); and that NaN, +inf and -inf actions are rejected by name.
// Prints one row per robot and engine. A benchmark-style program (bench/README: Reliability),
// not a test.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "agents/nn/rng.h"
#include "tasks/physics.h"
#include "tasks/registry.h"

namespace {

// How an episode's actions are chosen; each episode draws one.
enum class Mode { kUniform, kCorners, kBeyond, kHold, kFlip, kCount };
const char* const kModeNames[] = {"uniform in [-1,1]", "random corners (+-1)", "+-1e30 (clipped)",
                                  "one corner held", "sign flip each step"};

struct Row {
  long steps = 0, episodes = 0, non_finite = 0;
  std::string diverged;  // the first error a step threw, if any
  long by_mode[int(Mode::kCount)] = {};
  double max_abs_obs = 0;
  std::string rejected;  // the error each non-finite action gave, "; "-joined
  double seconds = 0;
};

Row stress(const char* family, const nlohmann::json& params, long steps) {
  using ocean::tasks::make_family;
  const auto f = make_family(family, params);
  const auto set = f->sample_tasks(0);
  const auto env = f->make_env(set.train[0]);
  const ocean::tasks::EnvDims d = f->dims();
  std::vector<float> obs(size_t(d.obs_dim)), act(size_t(d.act_dim)), held(size_t(d.act_dim));
  ocean::Rng rng(1);
  Row row;
  const auto t0 = std::chrono::steady_clock::now();
  Mode mode = Mode::kUniform;
  bool running = false;
  for (long t = 0; t < steps; ++t) {
    if (!running) {
      env->set_task(set.train[size_t(row.episodes) % set.train.size()]);
      env->reset(uint64_t(row.episodes), obs.data());
      mode = Mode(rng.below(uint64_t(Mode::kCount)));
      for (float& a : held) a = rng.below(2) ? 1.f : -1.f;
      ++row.episodes;
      ++row.by_mode[int(mode)];
      running = true;
    }
    for (size_t i = 0; i < act.size(); ++i) {
      const float sign = rng.below(2) ? 1.f : -1.f;
      switch (mode) {
        case Mode::kUniform:
          act[i] = float(2 * rng.uniform() - 1);
          break;
        case Mode::kCorners:
          act[i] = sign;
          break;
        case Mode::kBeyond:
          act[i] = sign * 1e30f;
          break;
        case Mode::kHold:
          act[i] = held[i];
          break;
        default:
          act[i] = (t % 2 ? 1.f : -1.f) * held[i];
          break;
      }
    }
    ocean::tasks::StepResult s;
    try {
      s = env->step(act.data(), obs.data());
    } catch (const std::runtime_error& e) {  // a diverged engine: a failure, then a new episode
      if (row.diverged.empty()) row.diverged = e.what();
      ++row.non_finite;
      ++row.steps;
      running = false;
      continue;
    }
    bool finite = std::isfinite(s.reward) && std::isfinite(s.shaped_reward);
    for (float o : obs) {
      finite = finite && std::isfinite(o);
      row.max_abs_obs = std::max(row.max_abs_obs, double(std::abs(o)));
    }
    if (!finite) {
      ++row.non_finite;
      running = false;
    }
    ++row.steps;
    if (s.terminated || s.truncated) running = false;
  }
  row.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  // Non-finite actions: each must be refused with a message that names it.
  for (float bad : {std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity(),
                    -std::numeric_limits<float>::infinity()}) {
    env->reset(0, obs.data());
    std::fill(act.begin(), act.end(), 0.f);
    act.back() = bad;
    try {
      env->step(act.data(), obs.data());
      row.rejected += (row.rejected.empty() ? "" : "; ") + std::string("NOT REJECTED");
    } catch (const std::invalid_argument& e) {
      row.rejected += (row.rejected.empty() ? "" : "; ") + std::string(e.what());
    }
  }
  return row;
}

}  // namespace

int main(int argc, char** argv) {
  const long steps = argc > 1 ? std::atol(argv[1]) : 1000000;
  if (steps < 1) {
    std::fprintf(stderr, "usage: stress_robots [STEPS]\n");
    return 2;
  }
  int failures = 0;
  std::printf("%-31s %9s %8s %10s %12s %9s\n", "robot (task family, engine)", "steps", "episodes",
              "non-finite", "max |obs|", "steps/s");
  struct Robot {
    const char* family;
    const char* physics;  // nullptr: the family's default engine
  };
  std::vector<Robot> robots = {
      {"point-robot", nullptr}, {"cheetah-multi-vel", nullptr}, {"humanoid-multi-direc", nullptr}};
  if (ocean::tasks::mujoco_available()) {
    robots.push_back({"cheetah-multi-vel", "mujoco"});
    robots.push_back({"humanoid-multi-direc", "mujoco"});
  }
  for (const Robot& robot : robots) {
    nlohmann::json params = nlohmann::json::object();
    if (robot.physics != nullptr) params["physics"] = robot.physics;
    const Row r = stress(robot.family, params, steps);
    const std::string name = std::string(robot.family) +
                             (robot.physics ? std::string(", ") + robot.physics : std::string());
    std::printf("%-31s %9ld %8ld %10ld %12.4g %9.0f\n", name.c_str(), r.steps, r.episodes,
                r.non_finite, r.max_abs_obs, double(r.steps) / r.seconds);
    if (!r.diverged.empty()) std::printf("  first divergence: %s\n", r.diverged.c_str());
    std::printf("  episodes by mode:");
    for (int m = 0; m < int(Mode::kCount); ++m)
      std::printf("%s %s %ld", m ? "," : "", kModeNames[m], r.by_mode[m]);
    std::printf("\n  non-finite actions: %s\n", r.rejected.c_str());
    std::fflush(stdout);  // a row as soon as its robot is done (the humanoid takes minutes)
    failures += r.non_finite > 0 || r.rejected.find("NOT REJECTED") != std::string::npos;
  }
  std::printf("%s\n", failures ? "FAILED: a robot left the finite states or took a bad action"
                               : "every state finite; every non-finite action rejected by name");
  return failures ? 1 : 0;
}
