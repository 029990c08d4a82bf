// ocean: the project's command-line program. `ocean COMMAND ARGS...`; each command is one entry of
// kCommands (name, usage, one-line help, function), so adding a command is adding a row.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <iostream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>

#include "agents/nn/serialize.h"
#include "bench/config.h"
#include "bench/micro.h"
#include "bench/physics_study.h"
#include "bench/report.h"
#include "bench/run_folder.h"
#include "bench/sweep.h"
#include "bench/trainer.h"
#include "bench/version.h"
#include "sim/half_cheetah.h"
#include "sim/humanoid.h"
#include "sim/point_robot.h"
#include "tasks/check_env.h"
#include "tasks/registry.h"

namespace {

// Exit codes: success, and a usage error (unknown command, robot or wrong arguments).
constexpr int kOk = 0;
constexpr int kUsageError = 2;
constexpr int kRunError = 1;  // bad input file, bad config value, a failed run

// A robot the program can describe: its name and its model description as JSON.
struct Robot {
  std::string_view name;
  std::function<nlohmann::json()> describe;
};

const Robot kRobots[] = {
    {"point-robot", [] { return ocean::sim::describe(ocean::sim::PointRobotModel{}); }},
    {"half-cheetah", [] { return ocean::sim::describe(ocean::sim::make_cheetah_model()); }},
    {"humanoid", [] { return ocean::sim::describe(ocean::sim::make_humanoid_model()); }},
};

std::string robot_names() {
  std::string names;
  for (const Robot& robot : kRobots) names += (names.empty() ? "" : ", ") + std::string(robot.name);
  return names;
}

// ocean describe ROBOT: prints the robot's model description (JSON) on stdout.
int describe_command(std::span<char*> args) {
  if (args.size() != 1) {
    std::fprintf(stderr, "ocean describe: expected one robot (%s)\n", robot_names().c_str());
    return kUsageError;
  }
  for (const Robot& robot : kRobots) {
    if (robot.name == args[0]) {
      std::printf("%s\n", robot.describe().dump(2).c_str());
      return kOk;
    }
  }
  std::fprintf(stderr, "ocean describe: unknown robot '%s' (known: %s)\n", args[0],
               robot_names().c_str());
  return kUsageError;
}

// Runs a command body, turning any exception into one line on stderr.
int guarded(const char* command, const std::function<int()>& body) {
  try {
    return body();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ocean %s: %s\n", command, e.what());
    return kRunError;
  }
}

// ocean tasks: every registered task family with its dims, episode length and task counts.
int tasks_command(std::span<char*> args) {
  if (!args.empty()) {
    std::fprintf(stderr, "ocean tasks: takes no arguments\n");
    return kUsageError;
  }
  return guarded("tasks", [] {
    std::printf("%s", ocean::tasks::format_task_table().c_str());
    return kOk;
  });
}

// ocean check FAMILY [key=value ...] [--seed S] [--tasks N]: the env checker (check_env) on the
// family's train and test tasks of seed S (the first N of each; default all). A value is read as
// JSON, else as a string (switch_times=per-episode).
int check_command(std::span<char*> args) {
  if (args.empty() || args[0][0] == '-') {
    std::fprintf(stderr,
                 "usage: ocean check FAMILY [key=value ...] [--seed S] [--tasks N] (families: "
                 "ocean tasks)\n");
    return kUsageError;
  }
  return guarded("check", [&] {
    const std::string name = args[0];
    nlohmann::json params = nlohmann::json::object();
    uint64_t seed = 0;
    long limit = -1;
    for (size_t i = 1; i < args.size(); ++i) {
      const std::string a = args[i];
      if (a == "--seed" || a == "--tasks") {
        if (i + 1 >= args.size()) throw std::invalid_argument(a + " needs a number");
        const std::string v = args[++i];
        size_t used = 0;
        long n = -1;
        try {
          n = std::stol(v, &used);
        } catch (const std::exception&) {
        }
        if (used != v.size() || n < (a == "--tasks" ? 1 : 0))
          throw std::invalid_argument(a + ": '" + v + "' is not a " +
                                      (a == "--tasks" ? "positive" : "non-negative") + " number");
        if (a == "--seed")
          seed = static_cast<uint64_t>(n);
        else
          limit = n;
        continue;
      }
      const size_t eq = a.find('=');
      if (eq == std::string::npos || eq == 0)
        throw std::invalid_argument("'" + a + "': expected key=value (a task parameter)");
      const std::string key = a.substr(0, eq), text = a.substr(eq + 1);
      if (params.contains(key)) throw std::invalid_argument("parameter '" + key + "' given twice");
      try {
        params[key] = nlohmann::json::parse(text);
      } catch (const nlohmann::json::exception&) {
        params[key] = text;
      }
    }
    const auto family = ocean::tasks::make_family(name, params);
    const size_t checked = ocean::tasks::check_family(*family, seed, limit);
    const ocean::tasks::TaskSet set = family->sample_tasks(seed);
    std::printf("check_env %s: %zu tasks passed (seed %llu; %zu train, %zu test in the set)\n%s\n",
                name.c_str(), checked, static_cast<unsigned long long>(seed), set.train.size(),
                set.test.size(), family->params().dump().c_str());
    return kOk;
  });
}

// Prints an evaluation: per test task its goal and the return of each successive trajectory
// (PEARL's protocol: the score is the last trajectory's return).
void print_evaluation(const ocean::bench::Evaluation& e, const ocean::tasks::TaskSet& set,
                      int num_evals) {
  const std::vector<double> by = e.by_trajectory();
  std::printf(
      "\nTest-task returns (deterministic policy; posterior from the task's own online "
      "context after each trajectory)\n");
  std::printf("%-6s %-22s", "task", "first goal");
  for (size_t k = 0; k < by.size(); ++k) std::printf(" %9s", ("traj " + std::to_string(k)).c_str());
  std::printf("\n");
  for (size_t i = 0; i < e.returns.size(); ++i) {
    const ocean::tasks::Task& task = set.test[i / size_t(num_evals)];
    std::string goal;
    for (double g : task.goals.front())
      goal += (goal.empty() ? "" : ", ") + std::to_string(g).substr(0, 6);
    std::printf("%-6zu %-22s", i / size_t(num_evals), ("(" + goal + ")").c_str());
    for (double r : e.returns[i]) std::printf(" %9.3f", r);
    std::printf("\n");
  }
  std::printf("%-29s", "mean");
  for (double r : by) std::printf(" %9.3f", r);
  std::printf("\nAverageReturn_all_test_tasks (last trajectory): %.3f\n", e.final_return());
  if (const double spread = e.belief_spread(); std::isfinite(spread))
    std::printf(
        "belief spread over test tasks (variance of the global posterior's means over tasks / "
        "its mean variance): %.4g\n",
        spread);
}

// Evaluates on the test tasks and prints the table; with `trajectories`, every step goes there
// as CSV (written atomically).
int report(ocean::bench::Trainer& t, const std::string& trajectories = "") {
  const uint64_t seed = t.eval_seed();
  ocean::bench::Evaluation e;
  if (trajectories.empty())
    e = t.evaluate(t.task_set().test, seed);
  else
    ocean::nn::write_file_atomic(
        trajectories, [&](std::ostream& out) { e = t.evaluate(t.task_set().test, seed, &out); });
  print_evaluation(e, t.task_set(), t.config().num_evals);
  std::printf("run folder: %s\n", t.config().run_dir.c_str());
  if (!trajectories.empty()) std::printf("trajectories: %s\n", trajectories.c_str());
  return kOk;
}

// ocean train CONFIG [key=value ...]: a new run from a JSON config with overrides.
int train_command(std::span<char*> args) {
  if (args.empty() || std::string_view(args[0]) == "--help") {
    std::fprintf(args.empty() ? stderr : stdout,
                 "usage: ocean train CONFIG.json [key=value ...] [--overwrite]\n"
                 "(a run_dir that already holds a run is refused; --overwrite replaces it)\n"
                 "config keys:\n%s",
                 ocean::bench::help().c_str());
    return args.empty() ? kUsageError : kOk;
  }
  return guarded("train", [&] {
    ocean::bench::Config c = ocean::bench::load_config(args[0]);
    bool overwrite = false;
    std::map<std::string, std::string> given;  // key -> its override
    for (char* a : args.subspan(1)) {
      const std::string_view arg = a;
      if (arg == "--overwrite") {
        overwrite = true;
        continue;
      }
      const std::string key(arg.substr(0, arg.find('=')));
      if (const auto [it, fresh] = given.emplace(key, arg); !fresh)
        throw std::invalid_argument("override '" + key + "' given twice on the command line ('" +
                                    it->second + "', then '" + std::string(arg) +
                                    "'): give each key once");
      ocean::bench::apply_override(c, a);
    }
    try {  // a value the config (with its overrides) may not take: name the file too
      ocean::bench::check_run_config(c);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(std::string(args[0]) + ": " + e.what());
    }
    // A run already in run_dir is never replaced by accident (nothing lost).
    if (!overwrite) ocean::bench::refuse_existing_run(c.run_dir);
    std::filesystem::create_directories(c.run_dir);
    const ocean::bench::RunLock lock(c.run_dir);  // one writer at a time
    if (overwrite)
      ocean::bench::remove_run_files(c.run_dir);
    else
      ocean::bench::refuse_existing_run(c.run_dir);  // made while this waited for the lock
    std::unique_ptr<ocean::bench::Trainer> t;
    try {
      t = std::make_unique<ocean::bench::Trainer>(c);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(std::string(args[0]) + ": " + e.what());
    }
    t->run(std::cerr);
    return report(*t);
  });
}

// ocean resume RUN_DIR: continues a run from its checkpoint.
int resume_command(std::span<char*> args) {
  if (args.size() != 1) {
    std::fprintf(stderr, "usage: ocean resume RUN_DIR\n");
    return kUsageError;
  }
  return guarded("resume", [&] {
    if (!std::filesystem::is_directory(args[0]))
      throw std::runtime_error(std::string(args[0]) + ": no such run folder");
    const ocean::bench::RunLock lock(args[0]);  // one writer at a time
    std::unique_ptr<ocean::bench::Trainer> t = ocean::bench::Trainer::resume(args[0]);
    t->run(std::cerr);
    return report(*t);
  });
}

// ocean eval CHECKPOINT [--trajectories FILE.csv]: PEARL's evaluation of a checkpoint (file or
// run folder) on its test tasks, optionally with every step written as CSV.
int eval_command(std::span<char*> args) {
  std::string trajectories;
  if (args.size() == 3 && std::string_view(args[1]) == "--trajectories") trajectories = args[2];
  if (args.empty() || (args.size() != 1 && trajectories.empty())) {
    std::fprintf(stderr,
                 "usage: ocean eval CHECKPOINT [--trajectories FILE.csv] (CHECKPOINT: "
                 "checkpoint.bin or its run folder)\n");
    return kUsageError;
  }
  return guarded("eval", [&] {
    // A command that reads a run never writes inside one (its metrics.csv, say).
    if (!trajectories.empty()) {
      const std::string run = ocean::bench::enclosing_run_folder(trajectories);
      if (!run.empty())
        throw std::invalid_argument("--trajectories " + trajectories +
                                    " lies inside the run folder " + run +
                                    "; write it outside every run or sweep folder");
      if (std::filesystem::is_directory(trajectories))
        throw std::invalid_argument("--trajectories " + trajectories + " is a folder; name a file");
    }
    return report(*ocean::bench::Trainer::open(args[0]), trajectories);
  });
}

// ocean bench update [--agent A] [--sizes S] [--threads N] [--updates K] |
// ocean bench rollout [--steps N] [--physics E] | ocean bench rl2|promp [--threads N] [--iterations
// K]
int bench_command(std::span<char*> args) {
  int threads = 1, updates = 10, steps = 20000, iterations = 2, rows = 0;
  std::string agent = "pearl", sizes = "pearl", physics;
  for (size_t i = 1; i + 1 < args.size(); i += 2) {
    const std::string_view flag = args[i];
    const int value = std::atoi(args[i + 1]);
    if (flag == "--threads")
      threads = value;
    else if (flag == "--updates")
      updates = value;
    else if (flag == "--steps")
      steps = value;
    else if (flag == "--iterations")
      iterations = value;
    else if (flag == "--agent")
      agent = args[i + 1];
    else if (flag == "--sizes")
      sizes = args[i + 1];
    else if (flag == "--rows")
      rows = value;
    else if (flag == "--physics")
      physics = args[i + 1];
    else {
      std::fprintf(stderr, "ocean bench: unknown flag '%s'\n", args[i]);
      return kUsageError;
    }
  }
  if (args.empty() || (args.size() % 2) == 0 || threads < 1 || updates < 1 || steps < 1 ||
      iterations < 1 || rows < 0) {
    std::fprintf(
        stderr,
        "usage: ocean bench update [--agent pearl|stochastic-pearl|ocean|ocean-rnn|"
        "ocean-no-global] [--sizes pearl|claim|paper] [--rows B] [--threads N] [--updates K] | "
        "ocean bench rollout [--steps N] [--physics box2d|bullet|mujoco] | ocean bench rl2|promp "
        "[--threads N] "
        "[--iterations K]\n");
    return kUsageError;
  }
  const std::string_view what = args[0];
  if (what == "update") {
    return guarded("bench update", [&] {
      const ocean::bench::UpdateBench r =
          ocean::bench::bench_update(agent, sizes, threads, updates, rows);
      std::printf("%s update at %s sizes (meta-batch %d x %d rows, nets %s), %d thread%s:\n",
                  r.agent.c_str(), r.sizes.c_str(), r.tasks, r.rows, r.net.c_str(), threads,
                  threads == 1 ? "" : "s");
      std::printf(
          "  %.2f ms per update, %d products, %.3f GFLOP; %.1f GFLOP/s vs %.1f GFLOP/s for "
          "the bare products (%.2f ms): %.2f of the limit\n",
          r.ms_per_update, r.products, r.gflop_per_update, r.gflops, r.raw_gflops, r.raw_ms,
          r.fraction);
      nlohmann::json j = {{"agent", r.agent},
                          {"sizes", r.sizes},
                          {"ms_per_update", r.ms_per_update},
                          {"raw_ms", r.raw_ms},
                          {"gflops", r.gflops},
                          {"raw_gflops", r.raw_gflops},
                          {"fraction_of_raw", r.fraction},
                          {"threads", threads}};
      std::printf("%s\n", j.dump().c_str());
      return kOk;
    });
  }
  if (what == "rollout" && !physics.empty()) {  // each engine's env steps/s beside the default's
    return guarded("bench rollout", [&] {
      std::printf(
          "%s",
          ocean::bench::format_engine_rates(ocean::bench::bench_engines(physics, steps)).c_str());
      return kOk;
    });
  }
  if (what == "rollout") {
    const double sps = ocean::bench::bench_rollout(steps);
    std::printf("agent + env rollout on cheetah-vel (PEARL's networks, 1 thread): %.0f steps/s\n",
                sps);
    std::printf("%s\n", nlohmann::json({{"rollout_steps_per_second", sps}}).dump().c_str());
    return kOk;
  }
  if (what == "rl2") {
    const ocean::bench::Rl2Bench r = ocean::bench::bench_rl2(threads, iterations);
    std::printf(
        "RL2 (rl2.json: GRU 64, %d trials of %d steps, %d epochs) on cheetah-multi-vel, %d "
        "thread%s:\n",
        r.trials, r.trial_steps, r.epochs, r.threads, r.threads == 1 ? "" : "s");
    std::printf(
        "  rollout: %.0f env steps/s with the RL2 policy vs %.0f for the env alone: %.2f of "
        "env alone (floor 0.8)\n",
        r.rl2_steps_per_second, r.env_steps_per_second, r.rollout_fraction);
    std::printf(
        "  PPO update: %.2f ms per 1,000 collected steps (all epochs) vs %.2f ms for its bare "
        "products: %.2f of the limit\n",
        r.update_ms_per_1k, r.raw_ms_per_1k, r.update_fraction);
    nlohmann::json j = {{"env_steps_per_second", r.env_steps_per_second},
                        {"rl2_steps_per_second", r.rl2_steps_per_second},
                        {"rollout_fraction", r.rollout_fraction},
                        {"update_ms_per_1k_steps", r.update_ms_per_1k},
                        {"raw_ms_per_1k_steps", r.raw_ms_per_1k},
                        {"update_fraction_of_raw", r.update_fraction},
                        {"threads", threads}};
    std::printf("%s\n", j.dump().c_str());
    return kOk;
  }
  if (what == "promp") {
    const ocean::bench::PrompBench r = ocean::bench::bench_promp(threads, iterations);
    std::printf(
        "ProMP ((64, 64) tanh, %d tasks x %d rollouts x %d steps per phase, 1 inner step, %d "
        "outer Adam steps) on cheetah-multi-vel, %d thread%s:\n",
        r.tasks, r.rollouts, r.steps, r.outer_steps, r.threads, r.threads == 1 ? "" : "s");
    std::printf(
        "  rollout: %.0f env steps/s with the ProMP policy (each task's parameters) vs %.0f for "
        "the env alone: %.2f of env alone (floor 0.8)\n",
        r.policy_steps_per_second, r.env_steps_per_second, r.rollout_fraction);
    std::printf(
        "  inner steps + outer update: %.2f ms per 1,000 collected steps vs %.2f ms for its bare "
        "products: %.2f of the limit; one iteration (both phases and updates) %.0f ms\n",
        r.update_ms_per_1k, r.raw_ms_per_1k, r.update_fraction, r.iteration_ms);
    nlohmann::json j = {{"env_steps_per_second", r.env_steps_per_second},
                        {"promp_steps_per_second", r.policy_steps_per_second},
                        {"rollout_fraction", r.rollout_fraction},
                        {"update_ms_per_1k_steps", r.update_ms_per_1k},
                        {"raw_ms_per_1k_steps", r.raw_ms_per_1k},
                        {"update_fraction_of_raw", r.update_fraction},
                        {"iteration_ms", r.iteration_ms},
                        {"threads", threads}};
    std::printf("%s\n", j.dump().c_str());
    return kOk;
  }
  std::fprintf(stderr, "ocean bench: unknown benchmark '%s' (update, rollout, rl2, promp)\n",
               args[0]);
  return kUsageError;
}

// A subcommand: its name, its arguments, what it does, and the function that runs it.
struct Command {
  std::string_view name;
  std::string_view usage;
  std::string_view help;
  int (*run)(std::span<char*> args);
};

const Command kCommands[] = {
    {"tasks", "", "list every task family: dims, episode length, task counts, parameters",
     tasks_command},
    {"check", "FAMILY [key=value ...] [--seed S] [--tasks N]",
     "run the env checker on a family's tasks (determinism, finiteness, clipping, schedule, limit)",
     check_command},
    {"train", "CONFIG [key=value ...] [--overwrite]",
     "meta-train an agent (--help lists the keys; --overwrite replaces a run in run_dir)",
     train_command},
    {"resume", "RUN_DIR", "continue a run from its last checkpoint", resume_command},
    {"eval", "CHECKPOINT [--trajectories FILE.csv]",
     "evaluate a checkpoint on its test tasks (optionally writing every step)", eval_command},
    {"bench", "update|rollout|rl2|promp [--threads N] [--physics E]",
     "time a PEARL-sized update, the rollout loop, or RL2's rollout and PPO update", bench_command},
    {"sweep",
     "SPEC.json [--backend local|slurm] [--jobs N] [--prepare] | status|resubmit SWEEP_DIR",
     "run a sweep here or on Slurm; its status; resubmit its unfinished runs",
     ocean::bench::sweep_command},
    {"report", "SWEEP_DIR|RUN_DIR... [--metric M] [--by k1,k2] [--diff A,B]",
     "tables with bootstrap intervals and learning curves (SVG) of runs",
     ocean::bench::report_command},
    {"describe", "ROBOT", "print a robot's model description as JSON", describe_command},
};

void print_usage(std::FILE* out) {
  std::fprintf(out, "usage: ocean COMMAND [ARGS...]\ncommands:\n");
  for (const Command& command : kCommands) {
    std::fprintf(out, "  %.*s %.*s\n      %.*s\n", static_cast<int>(command.name.size()),
                 command.name.data(), static_cast<int>(command.usage.size()), command.usage.data(),
                 static_cast<int>(command.help.size()), command.help.data());
  }
  std::fprintf(out, "  --version\n      print the commit ocean was built from\n");
}

}  // namespace

int main(int argc, char** argv) {
  const std::span<char*> args(argv + 1, argc - 1);
  if (!args.empty() && std::string_view(args[0]) == "--version") {
    std::printf("ocean %s\n", ocean::bench::program_version());
    return kOk;
  }
  if (args.empty() || std::string_view(args[0]) == "--help" || std::string_view(args[0]) == "-h") {
    print_usage(args.empty() ? stderr : stdout);
    return args.empty() ? kUsageError : kOk;
  }
  for (const Command& command : kCommands) {
    if (command.name == args[0]) return command.run(args.subspan(1));
  }
  std::fprintf(stderr, "ocean: unknown command '%s' (try ocean --help)\n", args[0]);
  return kUsageError;
}
