// A task as plain data: the family that made it, the family's parameters, its goals and the steps
// at which the goal switches. A task set (train and test tasks) is sampled once from a seed by a
// family (tasks/family.h) and can be written into a results file as JSON and read back.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace ocean::tasks {

// One task. Its schedule: the active goal at schedule step t (t = 0 for the first step of an
// episode) is goals[k], k = the number of switch steps <= t (REFERENCE.md section 6, OCEAN).
struct Task {
  std::string family;                                // registry name of the family that made it
  nlohmann::json params = nlohmann::json::object();  // the family's full parameters
  std::vector<std::vector<double>> goals;            // (stages, goal_dim), in the family's units
  std::vector<int> switch_steps;                     // (stages - 1), strictly increasing, >= 1

  friend bool operator==(const Task&, const Task&) = default;
};

// The train and test tasks of one family and seed.
struct TaskSet {
  std::vector<Task> train;  // meta-training tasks
  std::vector<Task> test;   // held-out meta-test tasks

  friend bool operator==(const TaskSet&, const TaskSet&) = default;
};

// Index of the goal active at schedule step t >= 0: the number of switch steps <= t.
int stage_at(const Task& task, int t);

// Throws std::invalid_argument, naming the task's family, unless the task has at least one goal,
// every goal has goal_dim finite numbers and there is one strictly increasing switch step >= 1 per
// goal after the first.
void validate(const Task& task, int goal_dim);

// JSON: {"family", "params", "goals", "switch_steps"}.
void to_json(nlohmann::json& j, const Task& task);

// Reads the JSON written by to_json; throws std::invalid_argument naming a missing, unknown or
// ill-typed key.
void from_json(const nlohmann::json& j, Task& task);

// JSON: {"train": [tasks], "test": [tasks]}.
void to_json(nlohmann::json& j, const TaskSet& set);

// Reads the JSON written by to_json; throws std::invalid_argument on a missing or unknown key.
void from_json(const nlohmann::json& j, TaskSet& set);

}  // namespace ocean::tasks
