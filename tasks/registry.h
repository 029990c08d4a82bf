// The suite: every task family by name, how to make one from JSON parameters, and a table of them
// for `ocean tasks`.
#pragma once

#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "tasks/env.h"
#include "tasks/family.h"
#include "tasks/task.h"

namespace ocean::tasks {

// A registered family: its name, a line of description and its factory.
struct FamilyEntry {
  std::string name;         // registry name, e.g. "cheetah-multi-vel"
  std::string description;  // one line for the task table
  std::function<std::unique_ptr<Family>(const nlohmann::json&)> make;  // from JSON parameters
};

// Adds a family to the registry (e.g. one a user defines outside tasks/); throws
// std::invalid_argument if the name is taken. Thread-safe.
void register_family(FamilyEntry entry);

// Every registered name, built-in families first, in registration order.
std::vector<std::string> family_names();

// The family `name` with `params` (a JSON object; unknown keys and bad values throw
// std::invalid_argument naming them); throws std::invalid_argument for an unknown name.
std::unique_ptr<Family> make_family(std::string_view name,
                                    const nlohmann::json& params = nlohmann::json::object());

// The env for a task read back from JSON: its family is made from task.family and task.params.
std::unique_ptr<Env> make_env(const Task& task);

// One row per family at its default parameters: name, obs_dim, act_dim, max_steps, stages,
// train_tasks, test_tasks, description, params and choices (Family::choices).
nlohmann::json task_table();

// task_table() as aligned plain text, two lines per family (its sizes, then its parameters and
// choices with their defaults), for the terminal.
std::string format_task_table();

}  // namespace ocean::tasks
