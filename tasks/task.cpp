#include "tasks/task.h"

#include <cmath>
#include <cstdint>
#include <stdexcept>

namespace ocean::tasks {
namespace {

[[noreturn]] void bad_json(const std::string& what) {
  throw std::invalid_argument("task JSON: " + what);
}

// Throws unless j is an object whose keys are all in `allowed` and include all of them.
void expect_keys(const nlohmann::json& j, std::initializer_list<const char*> allowed) {
  if (!j.is_object()) bad_json("expected an object, got " + j.dump());
  for (const auto& [key, value] : j.items()) {
    bool known = false;
    for (const char* a : allowed) known = known || key == a;
    if (!known) bad_json("unknown key \"" + key + "\"");
  }
  for (const char* a : allowed) {
    if (!j.contains(a)) bad_json(std::string("missing key \"") + a + "\"");
  }
}

}  // namespace

int stage_at(const Task& task, int t) {
  int k = 0;
  while (k < static_cast<int>(task.switch_steps.size()) && task.switch_steps[k] <= t) ++k;
  return k;
}

void validate(const Task& task, int goal_dim) {
  const auto fail = [&](const std::string& why) {
    throw std::invalid_argument("task of family " + task.family + ": " + why);
  };
  if (task.goals.empty()) fail("no goals");
  for (const auto& goal : task.goals) {
    if (static_cast<int>(goal.size()) != goal_dim) {
      fail("a goal has " + std::to_string(goal.size()) + " numbers, expected " +
           std::to_string(goal_dim));
    }
    for (double g : goal) {
      if (!std::isfinite(g)) fail("a goal is not finite");
    }
  }
  if (task.switch_steps.size() + 1 != task.goals.size()) {
    fail(std::to_string(task.goals.size()) + " goals need " +
         std::to_string(task.goals.size() - 1) + " switch steps, got " +
         std::to_string(task.switch_steps.size()));
  }
  int previous = 0;
  for (int s : task.switch_steps) {
    if (s <= previous) fail("switch steps must be strictly increasing and >= 1");
    previous = s;
  }
}

void to_json(nlohmann::json& j, const Task& task) {
  j = {{"family", task.family},
       {"params", task.params},
       {"goals", task.goals},
       {"switch_steps", task.switch_steps}};
}

void from_json(const nlohmann::json& j, Task& task) {
  expect_keys(j, {"family", "params", "goals", "switch_steps"});
  try {
    task.family = j.at("family").get<std::string>();
    task.params = j.at("params");
    task.goals = j.at("goals").get<std::vector<std::vector<double>>>();
    task.switch_steps.clear();
    for (const nlohmann::json& step : j.at("switch_steps")) {
      // get<int> of a float (or of an integer past int) is a cast out of range: undefined.
      const bool in_range = step.is_number_unsigned()
                                ? step.get<uint64_t>() <= uint64_t(INT32_MAX)
                                : step.is_number_integer() && step.get<int64_t>() >= INT32_MIN &&
                                      step.get<int64_t>() <= INT32_MAX;
      if (!in_range) bad_json("\"switch_steps\" must be integers, got " + step.dump());
      task.switch_steps.push_back(step.get<int>());
    }
  } catch (const nlohmann::json::exception& e) {
    bad_json(e.what());
  }
  if (task.params.is_null()) task.params = nlohmann::json::object();
  if (!task.params.is_object()) bad_json("\"params\" must be an object");
}

void to_json(nlohmann::json& j, const TaskSet& set) {
  j = {{"train", set.train}, {"test", set.test}};
}

void from_json(const nlohmann::json& j, TaskSet& set) {
  expect_keys(j, {"train", "test"});
  if (!j.at("train").is_array() || !j.at("test").is_array()) {
    bad_json("\"train\" and \"test\" must be arrays");
  }
  set.train = j.at("train").get<std::vector<Task>>();
  set.test = j.at("test").get<std::vector<Task>>();
}

}  // namespace ocean::tasks
