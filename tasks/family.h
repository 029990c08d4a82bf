// A task family: reads its parameters from JSON, samples a fixed set of train and test tasks from
// a seed, and makes the env for any of its tasks. Families are listed by name in the registry
// (tasks/registry.h); docs/adding_a_task.md walks through adding one.
#pragma once

#include <cstdint>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "tasks/env.h"
#include "tasks/task.h"

namespace ocean::tasks {

// Reads a family's parameters from a JSON object, key by key with defaults, and records the value
// used for each key; every error is a std::invalid_argument naming the family and the key.
class ParamReader {
 public:
  // Reads from `params`, which must be a JSON object (null counts as empty).
  ParamReader(std::string family, const nlohmann::json& params);

  // A number in [lo, hi]; `fallback` when the key is absent.
  double number(const std::string& key, double fallback, double lo, double hi);
  // An integer in [lo, hi]; `fallback` when the key is absent.
  int integer(const std::string& key, int fallback, int lo, int hi);
  // A boolean; `fallback` when the key is absent.
  bool boolean(const std::string& key, bool fallback);
  // Whether the parameters give `key`.
  bool has(const std::string& key) const { return params_.contains(key); }
  // The raw JSON value of a key, or `fallback` when absent, for a family to check itself.
  nlohmann::json value(const std::string& key, const nlohmann::json& fallback);
  // Declares a key recorded only when given (so older task sets read back unchanged) that takes
  // one of `values`, the first being the default: listed by choices(), not by resolved().
  void offer(const std::string& key, std::vector<std::string> values);

  // Throws std::invalid_argument naming the family, the key and why.
  [[noreturn]] void fail(const std::string& key, const std::string& why) const;

  // Throws std::invalid_argument naming the first key that no read asked for.
  void finish() const;

  // Every key read with the value used (defaults filled in).
  const nlohmann::json& resolved() const { return resolved_; }
  // Every offered key with its values, the default first.
  const nlohmann::json& choices() const { return choices_; }

 private:
  std::string family_;
  nlohmann::json params_;
  nlohmann::json resolved_ = nlohmann::json::object();
  nlohmann::json choices_ = nlohmann::json::object();
};

// The parameters every family has.
struct CommonParams {
  int train_tasks = 0;                         // size of the train set
  int test_tasks = 0;                          // size of the test set
  int max_steps = 0;                           // episode length (time limit)
  bool schedule_restarts_each_episode = true;  // false: OCEAN's code (see Env)
};

// Reads "train_tasks", "test_tasks", "max_steps" and "schedule_restarts_each_episode", with the
// family's defaults.
CommonParams read_common(ParamReader& reader, const CommonParams& defaults);

// The parameters of a multi-stage family's schedule.
struct StageParams {
  int stages = 1;     // goals per task
  double jitter = 0;  // switch steps are uniform within +-jitter of their centres, steps
  // switch_times "per-task" (false, the default and the paper's code): a task's switch steps are
  // drawn once, with the task, and repeat in every episode. "per-episode" (true): they are drawn
  // anew at every reset from the same distribution (the env's seeded stream), so a task's switch
  // times are not something a global latent can memorise; the task set still fixes the goals.
  bool per_episode = false;
};

// Reads "stages" (>= 1), "jitter" (0 <= jitter < max_steps / (2 * stages)) and "switch_times"
// ("per-task" or "per-episode"; recorded in the parameters only when given, so task sets made
// before it existed read the same).
StageParams read_stages(ParamReader& reader, const StageParams& defaults, int max_steps);

// A family of tasks sharing a robot, an observation and a reward.
class Family {
 public:
  virtual ~Family() = default;

  // The registry name.
  const std::string& name() const { return name_; }
  // Every parameter with the value in use, as JSON; copied into each task it samples.
  const nlohmann::json& params() const { return params_; }
  // The keys it takes that are recorded only when given (switch_times, physics), each with its
  // values, the default first (ParamReader::offer).
  const nlohmann::json& choices() const { return choices_; }
  // The parameters every family has.
  const CommonParams& common() const { return common_; }
  // Sizes and time limit of its envs.
  EnvDims dims() const { return dims_; }
  // Numbers in one goal.
  int goal_dim() const { return goal_dim_; }
  // Whether its envs draw their tasks' switch steps anew at every reset (switch_times
  // "per-episode"; see StageParams).
  bool per_episode_switches() const;

  // The fixed train and test sets for this seed: the same seed gives the same tasks.
  virtual TaskSet sample_tasks(uint64_t seed) const = 0;

  // An env running `task`; throws std::invalid_argument unless the task is of this family with
  // goals of goal_dim numbers.
  std::unique_ptr<Env> make_env(const Task& task) const;

 protected:
  // Records what every family has; called by a family's constructor once its parameters are read.
  Family(std::string name, const ParamReader& reader, CommonParams common, EnvDims dims,
         int goal_dim);

  // A task of this family carrying its parameters.
  Task make_task(std::vector<std::vector<double>> goals, std::vector<int> switch_steps) const;

  // Makes the env once make_env has checked the task.
  virtual std::unique_ptr<Env> create_env(const Task& task) const = 0;

 private:
  std::string name_;
  nlohmann::json params_;
  nlohmann::json choices_;
  CommonParams common_;
  EnvDims dims_;
  int goal_dim_;
};

}  // namespace ocean::tasks
