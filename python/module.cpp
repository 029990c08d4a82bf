// ocean_bench._core: the task suite (families, task sets, Env, BatchEnv) and a checkpoint's agent
// for Python, bound with pybind11. JSON crosses the boundary as text (Python's json module on the
// other side). The gymnasium-style API (spaces, seeds, info dicts, auto-reset, registration) is
// python/ocean_bench/__init__.py; this file only moves numbers, without copies where it can.
//
// Arrays in: float32, C-contiguous, of the exact shape, finite; anything else raises TypeError or
// ValueError naming the argument before any env changes. Step calls release the GIL.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "bench/trainer.h"
#include "tasks/batch_env.h"
#include "tasks/check_env.h"
#include "tasks/registry.h"

namespace py = pybind11;
using ocean::Rng;
using ocean::tasks::BatchEnv;
using ocean::tasks::Env;
using ocean::tasks::Family;
using ocean::tasks::Task;

namespace {

using FloatArray = py::array_t<float, py::array::c_style>;

nlohmann::json parse_json(const std::string& text, const std::string& what) {
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    throw py::value_error(what + ": not JSON (" + e.what() + ")");
  }
}

Task parse_task(const std::string& text) {
  Task task;
  from_json(parse_json(text, "task"), task);
  return task;
}

// The data of `a` after checking it is a C-contiguous float32 array of `shape` with finite values;
// `what` names it in the error.
const float* checked_floats(const py::array& a, const std::vector<py::ssize_t>& shape,
                            const std::string& what) {
  std::string want = "(";
  for (size_t k = 0; k < shape.size(); ++k) want += (k ? ", " : "") + std::to_string(shape[k]);
  want += shape.size() == 1 ? ",)" : ")";
  if (!py::isinstance<py::array_t<float>>(a))
    throw py::type_error(what + ": expected a float32 numpy array of shape " + want +
                         ", got dtype " + std::string(py::str(a.dtype())));
  bool same = a.ndim() == py::ssize_t(shape.size());
  for (size_t k = 0; same && k < shape.size(); ++k) same = a.shape(py::ssize_t(k)) == shape[k];
  if (!same) {
    std::string got = "(";
    for (py::ssize_t k = 0; k < a.ndim(); ++k) got += (k ? ", " : "") + std::to_string(a.shape(k));
    got += a.ndim() == 1 ? ",)" : ")";
    throw py::value_error(what + ": expected shape " + want + ", got " + got);
  }
  if (!(a.flags() & py::array::c_style))
    throw py::value_error(what + ": must be C-contiguous (np.ascontiguousarray)");
  const float* p = static_cast<const float*>(a.data());
  for (py::ssize_t k = 0; k < a.size(); ++k)
    if (!std::isfinite(p[k]))
      throw py::value_error(what + ": element " + std::to_string(k) + " is not finite (" +
                            std::to_string(p[k]) + ")");
  return p;
}

// The family `name` with `params` (JSON text); unknown names and keys raise ValueError.
std::unique_ptr<Family> family_from(const std::string& name, const std::string& params) {
  return ocean::tasks::make_family(name, parse_json(params, name + " parameters"));
}

// A task for this family, which must carry the family's name and parameters.
void check_task_of(const Family& family, const Task& task) {
  if (task.family != family.name())
    throw py::value_error("task of family '" + task.family + "' given to a '" + family.name() +
                          "' env");
  // The task counts say how a task set was drawn, not how an env runs: a task of any set runs.
  nlohmann::json a = task.params, b = family.params();
  for (const char* key : {"train_tasks", "test_tasks"}) a.erase(key), b.erase(key);
  if (a != b) {
    std::string keys;
    for (const auto& [key, v] : b.items())
      if (!a.contains(key) || a[key] != v) keys += (keys.empty() ? "" : ", ") + key;
    for (const auto& [key, v] : a.items())
      if (!b.contains(key)) keys += (keys.empty() ? "" : ", ") + key;
    throw py::value_error("task parameters " + task.params.dump() + " differ from the env's " +
                          family.params().dump() + " in " + keys +
                          "; make the env with the task's parameters: make(task['family'], "
                          "**task['params'])");
  }
}

// One env of a family, starting on the family's first train task of seed 0.
class PyEnv {
 public:
  PyEnv(const std::string& name, const std::string& params) : family_(family_from(name, params)) {
    env_ = family_->make_env(family_->sample_tasks(0).train.front());
    cache_goals();
  }

  int obs_dim() const { return env_->obs_dim(); }
  int act_dim() const { return env_->act_dim(); }
  int max_steps() const { return env_->max_steps(); }
  std::string params() const { return family_->params().dump(); }
  std::string task() const {
    nlohmann::json j;
    to_json(j, env_->task());
    return j.dump();
  }

  void set_task(const std::string& text) {
    const Task task = parse_task(text);
    check_task_of(*family_, task);
    env_->set_task(task);
    cache_goals();
  }

  // (obs, info) of a new episode seeded `seed`.
  py::tuple reset(uint64_t seed) {
    FloatArray obs{py::ssize_t(obs_dim())};
    {
      py::gil_scoped_release release;
      env_->reset(seed, obs.mutable_data());
    }
    return py::make_tuple(obs, info());
  }

  // (obs, reward, terminated, truncated, info) of one step.
  py::tuple step(const py::array& action) {
    const float* a = checked_floats(action, {act_dim()}, "action");
    FloatArray obs{py::ssize_t(obs_dim())};
    ocean::tasks::StepResult r;
    {
      py::gil_scoped_release release;
      r = env_->step(a, obs.mutable_data());
    }
    py::dict i = info();
    i["shaped_reward"] = double(r.shaped_reward);
    return py::make_tuple(obs, double(r.reward), r.terminated, r.truncated, i);
  }

 private:
  // The goal of each stage as a read-only array, so that info() allocates no goal.
  void cache_goals() {
    goals_ = py::list();
    for (const std::vector<double>& g : env_->task().goals) {
      py::array_t<double> a(py::ssize_t(g.size()), g.data());
      a.attr("flags").attr("writeable") = false;
      goals_.append(a);
    }
  }

  py::dict info() const {
    const ocean::tasks::EnvInfo i = env_->info();
    py::dict d;
    d["stage"] = i.stage;
    d["goal"] = goals_[size_t(i.stage)];
    d["episode_step"] = i.episode_step;
    d["schedule_step"] = i.schedule_step;
    return d;
  }

  std::unique_ptr<Family> family_;
  std::unique_ptr<Env> env_;
  py::list goals_;
};

// N envs of a family on a thread pool (BatchEnv), env i starting on train task i mod (train
// tasks) of seed 0. Its output arrays are fixed buffers rewritten by each step: the observations
// are the batch's own, the rewards and flags a copy (N values) that auto-reset leaves intact.
// Auto-reset in gymnasium's same-step mode: an env whose episode ended is reset within the same
// step; obs holds its new first observation and final_obs the last one of the ended episode.
class PyBatchEnv {
 public:
  static constexpr int kMaxEnvs = 65536;  // python/ocean_bench/__init__.py's _MAX_ENVS
  static constexpr int kMaxThreads = 64;
  PyBatchEnv(const std::string& name, int n, int threads, const std::string& params)
      : family_(family_from(name, params)) {
    if (n < 1) throw py::value_error("num_envs must be >= 1, got " + std::to_string(n));
    if (n > kMaxEnvs)
      throw py::value_error("num_envs must be <= " + std::to_string(kMaxEnvs) + ", got " +
                            std::to_string(n));
    if (threads < 1) throw py::value_error("threads must be >= 1, got " + std::to_string(threads));
    if (threads > kMaxThreads)  // as `ocean train`'s threads key
      throw py::value_error("threads must be <= " + std::to_string(kMaxThreads) + ", got " +
                            std::to_string(threads));
    const std::vector<Task> train = family_->sample_tasks(0).train;
    std::vector<std::unique_ptr<Env>> envs;
    for (int i = 0; i < n; ++i) envs.push_back(family_->make_env(train[size_t(i) % train.size()]));
    batch_ = std::make_unique<BatchEnv>(std::move(envs), threads);
    final_obs_.assign(size_t(n) * size_t(obs_dim()), 0.0f);
    rewards_.assign(size_t(n), 0.0f);
    terminated_.assign(size_t(n), 0);
    truncated_.assign(size_t(n), 0);
    ended_.assign(size_t(n), 0);
    stage_.assign(size_t(n), 0);
    goal_.assign(size_t(n) * size_t(family_->goal_dim()), 0.0);
    resets_.assign(size_t(n), 0);
  }

  int size() const { return batch_->size(); }
  int obs_dim() const { return batch_->obs_dim(); }
  int act_dim() const { return batch_->act_dim(); }
  int goal_dim() const { return family_->goal_dim(); }
  int max_steps() const { return family_->dims().max_steps; }
  std::string params() const { return family_->params().dump(); }

  void set_task(int i, const std::string& text) {
    if (i < 0 || i >= size()) throw py::index_error("env index " + std::to_string(i));
    const Task task = parse_task(text);
    check_task_of(*family_, task);
    batch_->env(i).set_task(task);
  }

  // Resets env i with seed + i; later auto-resets of env i use seed + i + N k, k = 1, 2, ...
  void reset(uint64_t seed) {
    py::gil_scoped_release release;
    seed_ = seed;
    resets_.assign(resets_.size(), 0);
    batch_->reset(seed);
    std::fill(rewards_.begin(), rewards_.end(), 0.0f);
    std::fill(terminated_.begin(), terminated_.end(), 0);
    std::fill(truncated_.begin(), truncated_.end(), 0);
    std::fill(ended_.begin(), ended_.end(), 0);
    record_info();
  }

  // Steps every env under actions (N, act_dim) read in place; results in the view arrays.
  void step(const py::array& actions) {
    const float* a = checked_floats(actions, {size(), act_dim()}, "actions");
    py::gil_scoped_release release;
    batch_->step(a);
    record_info();
    const int n = size(), d = obs_dim();
    // reset_env clears the batch's rewards and flags: keep this step's (N values each)
    std::copy_n(batch_->rewards(), n, rewards_.data());
    std::copy_n(batch_->terminated(), n, terminated_.data());
    std::copy_n(batch_->truncated(), n, truncated_.data());
    for (int i = 0; i < n; ++i) {
      ended_[size_t(i)] = terminated_[size_t(i)] | truncated_[size_t(i)];
      if (!ended_[size_t(i)]) continue;
      std::copy_n(batch_->obs() + size_t(i) * size_t(d), d,
                  final_obs_.data() + size_t(i) * size_t(d));
      const uint64_t k = ++resets_[size_t(i)];
      batch_->reset_env(i, seed_ + uint64_t(i) + uint64_t(n) * k);
    }
  }

  const float* obs() const { return batch_->obs(); }
  const float* rewards() const { return rewards_.data(); }
  const uint8_t* terminated() const { return terminated_.data(); }
  const uint8_t* truncated() const { return truncated_.data(); }
  const float* final_obs() const { return final_obs_.data(); }
  const uint8_t* ended() const { return ended_.data(); }
  const int32_t* stage() const { return stage_.data(); }
  const double* goal() const { return goal_.data(); }

 private:
  // Each env's stage and goal for the step just taken (before any auto-reset).
  void record_info() {
    const size_t g = size_t(goal_dim());
    for (int i = 0; i < size(); ++i) {
      const ocean::tasks::EnvInfo info = batch_->env(i).info();
      stage_[size_t(i)] = info.stage;
      std::copy(info.goal.begin(), info.goal.end(), goal_.data() + size_t(i) * g);
    }
  }

  std::unique_ptr<Family> family_;
  std::unique_ptr<BatchEnv> batch_;
  std::vector<float> final_obs_;  // (N, obs_dim) last observation of an episode that just ended
  std::vector<float> rewards_;    // (N) each env's reward of the last step
  std::vector<uint8_t> terminated_, truncated_;  // (N) the last step's flags
  std::vector<uint8_t> ended_;    // (N) 1 where final_obs holds this step's final observation
  std::vector<int32_t> stage_;    // (N) the stage each env's last step was rewarded for
  std::vector<double> goal_;      // (N, goal_dim) that stage's goal
  std::vector<uint64_t> resets_;  // (N) auto-resets of each env since reset()
  uint64_t seed_ = 0;
};

// A run's trained agent (Trainer::open on a checkpoint or run folder), with its own action Rng.
class PyAgent {
 public:
  explicit PyAgent(const std::string& checkpoint)
      : trainer_(ocean::bench::Trainer::open(checkpoint)),
        rng_(trainer_->eval_seed()),
        seed_(trainer_->eval_seed()) {
    const ocean::tasks::EnvDims dims =
        ocean::tasks::make_family(trainer_->config().task, trainer_->config().task_params)->dims();
    obs_dim_ = dims.obs_dim;
    act_dim_ = dims.act_dim;
  }

  int obs_dim() const { return obs_dim_; }
  int act_dim() const { return act_dim_; }
  int iteration() const { return trainer_->iteration(); }
  uint64_t eval_seed() const { return trainer_->eval_seed(); }
  // The seeds of the resets of the evaluation seeded by the last seed() (eval_seed at first),
  // in order: `ocean eval`'s.
  uint64_t next_env_seed() { return ocean::bench::Trainer::eval_env_seed(seed_, resets_++); }
  std::string config() const { return to_json(trainer_->config()).dump(); }
  std::string task_sets() const {
    nlohmann::json j;
    to_json(j, trainer_->task_set());
    return j.dump();
  }

  void seed(uint64_t s) {
    rng_.reseed(s);
    seed_ = s;
    resets_ = 0;
  }
  void reset_belief() { trainer_->agent().reset_belief(); }
  void start_trajectory() { trainer_->agent().start_trajectory(rng_); }
  void infer_posterior() { trainer_->agent().infer_posterior_from_online_context(); }

  FloatArray act(const py::array& obs, bool deterministic) {
    const float* o = checked_floats(obs, {obs_dim_}, "obs");
    FloatArray action{py::ssize_t(act_dim_)};
    trainer_->agent().act(o, deterministic, rng_, action.mutable_data());
    return action;
  }

  void observe(const py::array& obs, const py::array& action, float reward,
               const py::array& next_obs, bool terminal) {
    const float* o = checked_floats(obs, {obs_dim_}, "obs");
    const float* a = checked_floats(action, {act_dim_}, "action");
    const float* n = checked_floats(next_obs, {obs_dim_}, "next_obs");
    if (!std::isfinite(reward)) throw py::value_error("reward is not finite");
    trainer_->agent().observe(o, a, reward, n, terminal, rng_);
  }

 private:
  std::unique_ptr<ocean::bench::Trainer> trainer_;
  Rng rng_;
  uint64_t seed_, resets_ = 0;
  int obs_dim_ = 0, act_dim_ = 0;
};

// A read-only view of `n` x `d` (d = 0: a vector of n) values owned by `owner`.
template <typename T>
py::array view(py::object owner, const T* data, py::ssize_t n, py::ssize_t d = 0) {
  std::vector<py::ssize_t> shape{n};
  if (d) shape.push_back(d);
  py::array a = py::array_t<T>(shape, data, owner);
  a.attr("flags").attr("writeable") = false;
  return a;
}

py::array bool_view(py::object owner, const uint8_t* data, py::ssize_t n) {
  py::array a(py::dtype("bool"), {n}, {py::ssize_t(1)}, data, owner);
  a.attr("flags").attr("writeable") = false;
  return a;
}

// Env steps per second of the C++ env (num_envs == 1: Env, stepped on this thread) or BatchEnv
// (num_envs > 1, on `threads`) of the family at its defaults, under `actions` ((K, act_dim),
// cycled), resetting ended episodes: the reference rate for python/benchmarks/speed.py.
double cpp_steps_per_second(const std::string& name, int num_envs, int threads, long steps,
                            const py::array& actions) {
  const std::unique_ptr<Family> family = family_from(name, "{}");
  const int act_dim = family->dims().act_dim;
  if (actions.ndim() != 2) throw py::value_error("actions: expected shape (K, act_dim)");
  const py::ssize_t K = actions.shape(0);
  const float* a = checked_floats(actions, {K, act_dim}, "actions");
  const Task task = family->sample_tasks(0).train.front();
  py::gil_scoped_release release;
  using Clock = std::chrono::steady_clock;
  Clock::time_point t0;
  if (num_envs == 1) {
    const std::unique_ptr<Env> env = family->make_env(task);
    std::vector<float> obs(size_t(env->obs_dim()));
    uint64_t episode = 0;
    env->reset(episode++, obs.data());
    t0 = Clock::now();
    for (long t = 0; t < steps; ++t) {
      const ocean::tasks::StepResult r = env->step(a + (t % K) * act_dim, obs.data());
      if (r.terminated || r.truncated) env->reset(episode++, obs.data());
    }
    return double(steps) / std::chrono::duration<double>(Clock::now() - t0).count();
  }
  std::vector<std::unique_ptr<Env>> envs;
  for (int i = 0; i < num_envs; ++i) envs.push_back(family->make_env(task));
  BatchEnv batch(std::move(envs), threads);
  std::vector<float> acts(size_t(num_envs) * size_t(act_dim));
  batch.reset(0);
  uint64_t episode = 1;
  t0 = Clock::now();
  for (long t = 0; t < steps; ++t) {
    for (int i = 0; i < num_envs; ++i)
      std::copy_n(a + ((t + i) % K) * act_dim, act_dim, acts.data() + size_t(i) * size_t(act_dim));
    batch.step(acts.data());
    for (int i = 0; i < num_envs; ++i)
      if (batch.terminated()[i] || batch.truncated()[i]) batch.reset_env(i, episode++);
  }
  return double(steps) * num_envs / std::chrono::duration<double>(Clock::now() - t0).count();
}

}  // namespace

PYBIND11_MODULE(_core, m) {
  m.doc() = "ocean-bench's task suite and trained agents (the compiled core of ocean_bench)";

  m.def("family_names", &ocean::tasks::family_names, "Every registered task family's name.");
  m.def(
      "task_table", [] { return ocean::tasks::task_table().dump(); },
      "JSON: one row per family at its defaults (dims, episode length, stages, parameters).");
  m.def(
      "task_sets",
      [](const std::string& name, uint64_t seed, const std::string& params) {
        nlohmann::json j;
        to_json(j, family_from(name, params)->sample_tasks(seed));
        return j.dump();
      },
      "JSON: the family's train/test tasks for a seed, as `ocean train` writes tasks.json.");
  m.def(
      "check",
      [](const std::string& name, uint64_t seed, long limit, const std::string& params) {
        return ocean::tasks::check_family(*family_from(name, params), seed, limit);
      },
      "check_env on the family's train and test tasks of a seed (the first `limit` of each, or "
      "all for -1); RuntimeError naming the task and the check that failed. Returns the tasks "
      "checked.");
  m.def("cpp_steps_per_second", &cpp_steps_per_second, py::arg("family"), py::arg("num_envs"),
        py::arg("threads"), py::arg("steps"), py::arg("actions"),
        "Env steps/s of the C++ Env (num_envs 1) or BatchEnv under `actions`, cycled.");

  py::class_<PyEnv>(m, "Env")
      .def(py::init<const std::string&, const std::string&>(), py::arg("family"), py::arg("params"))
      .def_property_readonly("obs_dim", &PyEnv::obs_dim)
      .def_property_readonly("act_dim", &PyEnv::act_dim)
      .def_property_readonly("max_steps", &PyEnv::max_steps)
      .def_property_readonly("params", &PyEnv::params)
      .def_property_readonly("task", &PyEnv::task)
      .def("set_task", &PyEnv::set_task)
      .def("reset", &PyEnv::reset)
      .def("step", &PyEnv::step);

  py::class_<PyBatchEnv>(m, "BatchEnv")
      .def(py::init<const std::string&, int, int, const std::string&>(), py::arg("family"),
           py::arg("num_envs"), py::arg("threads"), py::arg("params"))
      .def_property_readonly("num_envs", &PyBatchEnv::size)
      .def_property_readonly("obs_dim", &PyBatchEnv::obs_dim)
      .def_property_readonly("act_dim", &PyBatchEnv::act_dim)
      .def_property_readonly("max_steps", &PyBatchEnv::max_steps)
      .def_property_readonly("params", &PyBatchEnv::params)
      .def("set_task", &PyBatchEnv::set_task)
      .def("reset", &PyBatchEnv::reset)
      .def("step", &PyBatchEnv::step)
      // The views: each a fixed array over the batch's buffers, rewritten by reset and step.
      .def("views", [](py::object self) {
        const PyBatchEnv& b = self.cast<const PyBatchEnv&>();
        const py::ssize_t n = b.size();
        py::dict d;
        d["obs"] = view(self, b.obs(), n, b.obs_dim());
        d["rewards"] = view(self, b.rewards(), n);
        d["terminated"] = bool_view(self, b.terminated(), n);
        d["truncated"] = bool_view(self, b.truncated(), n);
        d["final_obs"] = view(self, b.final_obs(), n, b.obs_dim());
        d["ended"] = bool_view(self, b.ended(), n);
        d["stage"] = view(self, b.stage(), n);
        d["goal"] = view(self, b.goal(), n, b.goal_dim());
        return d;
      });

  py::class_<PyAgent>(m, "Agent")
      .def(py::init<const std::string&>(), py::arg("checkpoint"))
      .def_property_readonly("obs_dim", &PyAgent::obs_dim)
      .def_property_readonly("act_dim", &PyAgent::act_dim)
      .def_property_readonly("iteration", &PyAgent::iteration)
      .def_property_readonly("eval_seed", &PyAgent::eval_seed)
      .def_property_readonly("config", &PyAgent::config)
      .def_property_readonly("task_sets", &PyAgent::task_sets)
      .def("next_env_seed", &PyAgent::next_env_seed)
      .def("seed", &PyAgent::seed)
      .def("reset_belief", &PyAgent::reset_belief)
      .def("start_trajectory", &PyAgent::start_trajectory)
      .def("infer_posterior", &PyAgent::infer_posterior)
      .def("act", &PyAgent::act, py::arg("obs"), py::arg("deterministic"))
      .def("observe", &PyAgent::observe, py::arg("obs"), py::arg("action"), py::arg("reward"),
           py::arg("next_obs"), py::arg("terminal"));
}
