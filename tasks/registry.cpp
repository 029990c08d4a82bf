#include "tasks/registry.h"

#include <iomanip>
#include <mutex>
#include <sstream>
#include <stdexcept>

#include "tasks/cheetah_tasks.h"
#include "tasks/point_robot_tasks.h"
#ifdef OCEAN_TASKS_WITH_HUMANOID
#include "tasks/humanoid_tasks.h"
#endif

namespace ocean::tasks {
namespace {

// The built-in families. To add one, append its entry here (docs/adding_a_task.md).
std::vector<FamilyEntry> builtin_families() {
  return {
      {"point-robot", "PEARL's 2-D navigation to a goal on the half circle (dense or sparse)",
       make_point_robot_family},
      {"point-robot-dirichlet", "point robot, goal angle pi * Beta(0.2, 0.2), sparse (the paper)",
       make_point_robot_dirichlet_family},
      {"point-robot-multi-goal",
       "point robot whose goal moves: `stages` goals U(0, pi) on the half circle",
       make_point_robot_multi_goal_family},
      {"cheetah-dir", "PEARL's cheetah running forward or backward", make_cheetah_dir_family},
      {"cheetah-vel", "PEARL's cheetah running at a target velocity U(0, 3)",
       make_cheetah_vel_family},
      {"cheetah-fwd-back", "OCEAN's single-stage forward / backward cheetah",
       make_cheetah_fwd_back_family},
      {"cheetah-multi-vel", "OCEAN: 3 target velocities U(a, b) with random switch steps",
       make_cheetah_multi_vel_family},
      {"cheetah-multi-direc", "OCEAN: a sequence of +-1 directions with random switch steps",
       make_cheetah_multi_direc_family},
      {"cheetah-multi-direc-complex",
       "OCEAN: multi-direc whose test direction orders are held out of training",
       make_cheetah_multi_direc_complex_family},
#ifdef OCEAN_TASKS_WITH_HUMANOID
      {"humanoid-dir", "PEARL's humanoid running in a direction U(0, 2 pi)",
       make_humanoid_dir_family},
      {"humanoid-multi-direc", "OCEAN: 3 humanoid directions with random switch steps",
       make_humanoid_multi_direc_family},
      {"humanoid-multi-goal", "OCEAN: 3 humanoid goal positions in a disc of radius R",
       make_humanoid_multi_goal_family},
#endif
  };
}

struct Registry {
  std::mutex mutex;
  std::vector<FamilyEntry> entries = builtin_families();
};

Registry& registry() {
  static Registry r;
  return r;
}

}  // namespace

void register_family(FamilyEntry entry) {
  Registry& r = registry();
  std::lock_guard lock(r.mutex);
  for (const FamilyEntry& e : r.entries) {
    if (e.name == entry.name) {
      throw std::invalid_argument("task family " + entry.name + " is already registered");
    }
  }
  r.entries.push_back(std::move(entry));
}

std::vector<std::string> family_names() {
  Registry& r = registry();
  std::lock_guard lock(r.mutex);
  std::vector<std::string> names;
  for (const FamilyEntry& e : r.entries) names.push_back(e.name);
  return names;
}

std::unique_ptr<Family> make_family(std::string_view name, const nlohmann::json& params) {
  std::function<std::unique_ptr<Family>(const nlohmann::json&)> make;
  {
    Registry& r = registry();
    std::lock_guard lock(r.mutex);
    for (const FamilyEntry& e : r.entries) {
      if (e.name == name) make = e.make;
    }
  }
  if (!make) {
    std::string known;
    for (const std::string& n : family_names()) known += (known.empty() ? "" : ", ") + n;
    throw std::invalid_argument("unknown task family \"" + std::string(name) +
                                "\" (known: " + known + ")");
  }
  return make(params);
}

std::unique_ptr<Env> make_env(const Task& task) {
  return make_family(task.family, task.params)->make_env(task);
}

nlohmann::json task_table() {
  std::vector<FamilyEntry> entries;
  {
    Registry& r = registry();
    std::lock_guard lock(r.mutex);
    entries = r.entries;
  }
  nlohmann::json table = nlohmann::json::array();
  for (const FamilyEntry& e : entries) {
    const std::unique_ptr<Family> family = e.make(nlohmann::json::object());
    const EnvDims dims = family->dims();
    const nlohmann::json& params = family->params();
    table.push_back({{"name", e.name},
                     {"obs_dim", dims.obs_dim},
                     {"act_dim", dims.act_dim},
                     {"max_steps", dims.max_steps},
                     {"stages", params.contains("stages") ? params["stages"].get<int>() : 1},
                     {"train_tasks", family->common().train_tasks},
                     {"test_tasks", family->common().test_tasks},
                     {"description", e.description},
                     {"params", params},
                     {"choices", family->choices()}});
  }
  return table;
}

std::string format_task_table() {
  const nlohmann::json table = task_table();
  size_t width = 4;
  for (const auto& row : table) width = std::max(width, row["name"].get<std::string>().size());
  std::ostringstream out;
  out << std::left << std::setw(static_cast<int>(width) + 2) << "task" << std::right << std::setw(5)
      << "obs" << std::setw(5) << "act" << std::setw(7) << "steps" << std::setw(8) << "stages"
      << std::setw(7) << "train" << std::setw(6) << "test"
      << "  description\n";
  for (const auto& row : table) {
    out << std::left << std::setw(static_cast<int>(width) + 2) << row["name"].get<std::string>()
        << std::right << std::setw(5) << row["obs_dim"].get<int>() << std::setw(5)
        << row["act_dim"].get<int>() << std::setw(7) << row["max_steps"].get<int>() << std::setw(8)
        << row["stages"].get<int>() << std::setw(7) << row["train_tasks"].get<int>() << std::setw(6)
        << row["test_tasks"].get<int>() << "  " << row["description"].get<std::string>() << "\n";
    // Its parameters with their defaults (task_params keys), then the keys recorded only when
    // given (Family::choices) with their values, the default first.
    std::string params;
    for (const auto& [key, value] : row["params"].items())
      params += (params.empty() ? "" : " ") + key + "=" + value.dump();
    for (const auto& [key, values] : row["choices"].items()) {
      params += " " + key + "=";
      for (size_t i = 0; i < values.size(); ++i) {
        if (i > 0) params += "|";
        params += values[i].dump();
      }
    }
    out << std::string(static_cast<size_t>(width) + 2, ' ') << "  " << params << "\n";
  }
  return out.str();
}

}  // namespace ocean::tasks
