#include "tasks/family.h"

#include <algorithm>
#include <sstream>
#include <stdexcept>

namespace ocean::tasks {

ParamReader::ParamReader(std::string family, const nlohmann::json& params)
    : family_(std::move(family)), params_(params.is_null() ? nlohmann::json::object() : params) {
  if (!params_.is_object()) {
    throw std::invalid_argument("family " + family_ + ": parameters must be a JSON object, got " +
                                params_.dump());
  }
}

void ParamReader::fail(const std::string& key, const std::string& why) const {
  throw std::invalid_argument("family " + family_ + ": parameter \"" + key + "\" " + why);
}

double ParamReader::number(const std::string& key, double fallback, double lo, double hi) {
  double x = fallback;
  if (params_.contains(key)) {
    const nlohmann::json& v = params_.at(key);
    if (!v.is_number()) fail(key, "must be a number, got " + v.dump());
    x = v.get<double>();
  }
  if (!(x >= lo && x <= hi)) {
    std::ostringstream why;
    why << "must be in [" << lo << ", " << hi << "], got " << x;
    fail(key, why.str());
  }
  resolved_[key] = x;
  return x;
}

int ParamReader::integer(const std::string& key, int fallback, int lo, int hi) {
  int x = fallback;
  if (params_.contains(key)) {
    const nlohmann::json& v = params_.at(key);
    if (!v.is_number_integer()) fail(key, "must be an integer, got " + v.dump());
    const auto wide = v.get<int64_t>();  // an unsigned value past int64 wraps: checked as is
    if (wide < lo || wide > hi || (v.is_number_unsigned() && v.get<uint64_t>() > uint64_t(hi))) {
      fail(key,
           "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " + v.dump());
    }
    x = static_cast<int>(wide);
  }
  resolved_[key] = x;
  return x;
}

void ParamReader::offer(const std::string& key, std::vector<std::string> values) {
  choices_[key] = std::move(values);
}

bool ParamReader::boolean(const std::string& key, bool fallback) {
  bool x = fallback;
  if (params_.contains(key)) {
    const nlohmann::json& v = params_.at(key);
    if (!v.is_boolean()) fail(key, "must be true or false, got " + v.dump());
    x = v.get<bool>();
  }
  resolved_[key] = x;
  return x;
}

nlohmann::json ParamReader::value(const std::string& key, const nlohmann::json& fallback) {
  nlohmann::json x = params_.contains(key) ? params_.at(key) : fallback;
  resolved_[key] = x;
  return x;
}

void ParamReader::finish() const {
  for (const auto& [key, v] : params_.items()) {
    if (!resolved_.contains(key)) {
      throw std::invalid_argument("family " + family_ + ": unknown parameter \"" + key + "\"");
    }
  }
}

CommonParams read_common(ParamReader& reader, const CommonParams& defaults) {
  CommonParams p;
  p.train_tasks = reader.integer("train_tasks", defaults.train_tasks, 1, 1000000);
  p.test_tasks = reader.integer("test_tasks", defaults.test_tasks, 1, 1000000);
  p.max_steps = reader.integer("max_steps", defaults.max_steps, 1, 100000000);
  p.schedule_restarts_each_episode =
      reader.boolean("schedule_restarts_each_episode", defaults.schedule_restarts_each_episode);
  return p;
}

StageParams read_stages(ParamReader& reader, const StageParams& defaults, int max_steps) {
  StageParams p;
  p.stages = reader.integer("stages", defaults.stages, 1, std::max(1, max_steps / 2));
  const double limit = max_steps / (2.0 * p.stages);
  p.jitter = reader.number("jitter", defaults.jitter, 0, limit);
  if (!(p.jitter < limit)) {
    reader.fail("jitter", "must be below max_steps / (2 * stages) = " + std::to_string(limit));
  }
  reader.offer("switch_times", {"per-task", "per-episode"});
  if (reader.has("switch_times")) {
    const nlohmann::json v = reader.value("switch_times", "per-task");
    if (v != "per-task" && v != "per-episode")
      reader.fail("switch_times", "must be \"per-task\" or \"per-episode\", not " + v.dump());
    p.per_episode = v == "per-episode";
  }
  return p;
}

Family::Family(std::string name, const ParamReader& reader, CommonParams common, EnvDims dims,
               int goal_dim)
    : name_(std::move(name)),
      params_(reader.resolved()),
      choices_(reader.choices()),
      common_(common),
      dims_(dims),
      goal_dim_(goal_dim) {
  reader.finish();
  if (per_episode_switches() && !common.schedule_restarts_each_episode)
    throw std::invalid_argument("family " + name_ +
                                ": switch_times \"per-episode\" draws a schedule per episode, so "
                                "it needs schedule_restarts_each_episode true");
}

bool Family::per_episode_switches() const {
  return params_.value("switch_times", "per-task") == "per-episode";
}

Task Family::make_task(std::vector<std::vector<double>> goals,
                       std::vector<int> switch_steps) const {
  return {name_, params_, std::move(goals), std::move(switch_steps)};
}

std::unique_ptr<Env> Family::make_env(const Task& task) const {
  if (task.family != name_) {
    throw std::invalid_argument("family " + name_ + ": cannot run a task of family " + task.family);
  }
  validate(task, goal_dim_);
  std::unique_ptr<Env> env = create_env(task);
  if (per_episode_switches()) env->redraw_switches_each_episode(params_.value("jitter", 0.0));
  return env;
}

}  // namespace ocean::tasks
