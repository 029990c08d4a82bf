// The harness end to end on a tiny point-robot run: reproducible metrics, resume equal to an
// uninterrupted run, bad configs rejected, and a non-finite loss stopping the run with the
// iteration and the loss named while the last checkpoint stays intact; the evaluation's
// per-step dump agrees with its returns; evaluations leave training alone and are reproduced
// from a saved run.
#include "bench/trainer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <tuple>
#include <vector>

#include "bench/version.h"
#include "tasks/registry.h"

namespace ocean::bench {
namespace {

namespace fs = std::filesystem;

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

Config tiny(const std::string& name) {
  Config c;
  c.task = "point-robot";
  c.task_params = {{"train_tasks", 4}, {"test_tasks", 2}};
  c.latent = nlohmann::json::parse(R"([{"family":"gaussian","groups":1,"dim":2}])");
  c.net_size = 16;
  c.net_depth = 1;
  c.encoder_size = 16;
  c.encoder_depth = 1;
  c.num_iterations = 3;
  c.num_initial_steps = 40;
  c.num_tasks_sample = 2;
  c.num_steps_prior = 20;
  c.num_extra_rl_steps_posterior = 20;
  c.num_train_steps_per_itr = 5;
  c.meta_batch = 2;
  c.batch_size = 16;
  c.embedding_batch_size = 8;
  c.num_steps_per_eval = 40;
  c.num_eval_train_tasks = 1;
  c.checkpoint_every = 1;
  c.reward_scale = 10;
  c.run_dir = (fs::temp_directory_path() / ("ocean_trainer_test_" + name)).string();
  fs::remove_all(c.run_dir);
  return c;
}

TEST(Trainer, SameSeedSameMetrics) {
  Config a = tiny("a"), b = tiny("b");
  std::ostringstream log;
  Trainer(a).run(log);
  Trainer(b).run(log);
  const std::string ma = slurp(fs::path(a.run_dir) / "metrics.csv");
  EXPECT_GT(ma.size(), 100u);
  EXPECT_EQ(ma, slurp(fs::path(b.run_dir) / "metrics.csv"));
  EXPECT_EQ(slurp(fs::path(a.run_dir) / "metrics.jsonl"),
            slurp(fs::path(b.run_dir) / "metrics.jsonl"));
  EXPECT_EQ(slurp(fs::path(a.run_dir) / "tasks.json"), slurp(fs::path(b.run_dir) / "tasks.json"));
  EXPECT_NE(ma.find("test_return"), std::string::npos);
  EXPECT_NE(ma.find("qf_loss"), std::string::npos);
  EXPECT_NE(log.str().find("iter 3/3"), std::string::npos) << log.str();
  Config other = tiny("c");
  other.seed = 1;
  Trainer(other).run(log);
  EXPECT_NE(ma, slurp(fs::path(other.run_dir) / "metrics.csv"));
}

TEST(Trainer, TrajectoryDumpMatchesTheEvaluation) {
  Config c = tiny("dump");
  c.num_evals = 2;  // rows carry (task, run, trajectory)
  std::ostringstream log;
  Trainer t(c);
  t.run(log, 1);
  const Evaluation plain = t.evaluate(t.task_set().test, 5);
  std::ostringstream csv;
  const Evaluation dumped = t.evaluate(t.task_set().test, 5, &csv);
  ASSERT_EQ(plain.returns, dumped.returns);  // writing the steps changes nothing
  std::istringstream in(csv.str());
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "task,run,trajectory,step,stage,obs_0,obs_1,action_0,action_1,reward");
  // Summing the reward column per (task, run, trajectory) gives the evaluation's returns,
  // which are ordered by (task, run).
  std::map<std::tuple<int, int, int>, double> sums;
  int rows = 0;
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::stringstream fields(line);
    for (std::string x; std::getline(fields, x, ',');) f.push_back(x);
    ASSERT_EQ(f.size(), 10u) << line;
    sums[{std::stoi(f[0]), std::stoi(f[1]), std::stoi(f[2])}] += std::stod(f[9]);
    ++rows;
  }
  const int tasks = int(t.task_set().test.size());
  EXPECT_EQ(rows, tasks * c.num_evals * c.num_steps_per_eval);
  ASSERT_EQ(dumped.returns.size(), size_t(tasks * c.num_evals));
  for (int task = 0; task < tasks; ++task)
    for (int run = 0; run < c.num_evals; ++run) {
      const std::vector<double>& r = dumped.returns[size_t(task * c.num_evals + run)];
      for (size_t k = 0; k < r.size(); ++k)
        EXPECT_NEAR((sums[{task, run, int(k)}]), r[k], 1e-4) << task << " " << run << " " << k;
    }
}

// The evaluation keeps each test task's final global belief and logs their spread: above 0 once
// the posterior comes from each task's own context, 0 while every task keeps the prior.
TEST(Trainer, EvaluationLogsTheSpreadOfBeliefsOverTasks) {
  Config c = tiny("spread");
  std::ostringstream log;
  Trainer t(c);
  t.run(log, 1);
  const Evaluation e = t.evaluate(t.task_set().test, 5);
  ASSERT_EQ(e.belief_means.size(), t.task_set().test.size());
  ASSERT_EQ(e.belief_vars.size(), t.task_set().test.size());
  EXPECT_EQ(e.belief_means[0].size(), 2u);  // the gaussian latent's 2 numbers
  EXPECT_GT(e.belief_spread(), 0.0);
  EXPECT_NE(slurp(fs::path(c.run_dir) / "metrics.csv").find("belief_spread"), std::string::npos);

  Config prior = tiny("spread_prior");
  prior.num_exp_traj_eval = 1000;  // no trajectory is followed by a posterior
  Trainer p(prior);
  p.run(log, 1);
  EXPECT_EQ(p.evaluate(p.task_set().test, 5).belief_spread(), 0.0);
}

// OCEAN trains on whole trajectories; a falling humanoid ends most of them early.
TEST(Trainer, OceanTrainsOnTrajectoriesThatEndEarly) {
  Config c = tiny("ocean_humanoid");
  c.agent = "ocean";
  c.task = "humanoid-multi-direc";
  c.task_params = {{"train_tasks", 2}, {"test_tasks", 1}, {"max_steps", 60}, {"jitter", 5}};
  c.max_path_length = 60;
  c.local_hidden = 16;
  c.temporal_resolution = 5;
  c.num_iterations = 1;
  c.num_initial_steps = 120;
  c.num_tasks_sample = 1;
  c.num_steps_prior = 60;
  c.num_extra_rl_steps_posterior = 60;
  c.num_steps_per_eval = 60;
  c.num_eval_train_tasks = 0;
  Trainer t(c);
  std::ostringstream log;
  t.run(log);
  const auto& m = t.metrics().metrics().back();
  EXPECT_TRUE(std::isfinite(m.at("qf_loss")));
  EXPECT_TRUE(std::isfinite(m.at("kl_local")));
  // The humanoid falls within the 60 steps (so the replay held early ends too): evaluation runs
  // trajectories until 60 steps, and needs a second one (rows "task 0, run 0, trajectory 1").
  std::ostringstream csv;
  t.evaluate(t.task_set().test, 1, &csv);
  EXPECT_NE(csv.str().find("\n0,0,1,"), std::string::npos);
}

TEST(Trainer, ResumeEqualsAnUninterruptedRun) {
  Config whole = tiny("whole"), split = tiny("split");
  std::ostringstream log;
  Trainer(whole).run(log);
  Trainer(split).run(log, /*stop_after=*/2);
  std::unique_ptr<Trainer> resumed = Trainer::resume(split.run_dir);
  EXPECT_EQ(resumed->iteration(), 2);
  resumed->run(log);
  EXPECT_EQ(resumed->iteration(), 3);
  EXPECT_EQ(slurp(fs::path(whole.run_dir) / "metrics.csv"),
            slurp(fs::path(split.run_dir) / "metrics.csv"));
  EXPECT_EQ(slurp(fs::path(whole.run_dir) / "metrics.jsonl"),
            slurp(fs::path(split.run_dir) / "metrics.jsonl"));
}

// ocean eval and Python's load_agent open a run only to read it.
TEST(Trainer, OpenWritesNothingIntoTheRun) {
  Config c = tiny("open");
  c.num_iterations = 1;
  std::ostringstream log;
  Trainer(c).run(log);
  std::map<std::string, fs::file_time_type> before;
  for (const auto& f : fs::directory_iterator(c.run_dir)) before[f.path()] = f.last_write_time();
  std::unique_ptr<Trainer> t = Trainer::open(c.run_dir);
  t->evaluate(t->task_set().test, t->eval_seed());
  std::map<std::string, fs::file_time_type> after;
  for (const auto& f : fs::directory_iterator(c.run_dir)) after[f.path()] = f.last_write_time();
  EXPECT_EQ(before, after);
}

// A cheetah whose resets draw from their seeds (the point robot's start is fixed).
Config tiny_cheetah(const std::string& name) {
  Config c = tiny(name);
  c.task = "cheetah-vel";
  c.task_params = {{"train_tasks", 4}, {"test_tasks", 2}, {"max_steps", 30}};
  c.max_path_length = 30;
  c.num_steps_per_eval = 60;
  return c;
}

// Evaluations seed their env resets from their own seed, not from the training counter: how
// often a run evaluates changes nothing in its training.
TEST(Trainer, EvaluatingChangesNothingInTraining) {
  Config often = tiny_cheetah("eval_often"), once = tiny_cheetah("eval_once");
  often.eval_every = 1;
  once.eval_every = 3;  // only the last iteration
  std::ostringstream log;
  Trainer a(often), b(once);
  a.run(log);
  b.run(log);
  ASSERT_EQ(a.metrics().metrics().size(), 3u);
  EXPECT_EQ(a.metrics().metrics().front().count("test_return"), 1u);
  EXPECT_EQ(b.metrics().metrics().front().count("test_return"), 0u);
  EXPECT_EQ(a.metrics().metrics().back(), b.metrics().metrics().back());
}

// `ocean eval` (Trainer::open, then the evaluation at eval_seed()) gives the last logged test
// return exactly.
TEST(Trainer, AnOpenedRunReproducesItsLastLoggedTestReturn) {
  Config c = tiny_cheetah("reproduce");
  c.num_iterations = 2;
  std::ostringstream log;
  Trainer(c).run(log);
  std::unique_ptr<Trainer> t = Trainer::open(c.run_dir);
  const double logged = t->metrics().metrics().back().at("test_return");
  EXPECT_EQ(t->evaluate(t->task_set().test, t->eval_seed()).final_return(), logged);
  EXPECT_NE(t->evaluate(t->task_set().test, t->eval_seed() + 1).final_return(), logged);
}

// Each training invocation says in the run folder which program trained which iterations.
TEST(Trainer, EachInvocationRecordsTheProgramAndItsIterations) {
  Config c = tiny("invocations");
  std::ostringstream log;
  Trainer(c).run(log, 1);
  Trainer::resume(c.run_dir)->run(log);
  std::istringstream in(slurp(fs::path(c.run_dir) / "invocations.txt"));
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  ASSERT_EQ(lines.size(), 2u);
  const std::string program = std::string("  ocean ") + program_version() + "  ";
  EXPECT_NE(lines[0].find("  iterations 0 -> 1" + program), std::string::npos) << lines[0];
  EXPECT_NE(lines[1].find("  iterations 1 -> 3" + program), std::string::npos) << lines[1];
}

TEST(Trainer, TruncatedCheckpointIsAnError) {
  Config c = tiny("truncated");
  c.num_iterations = 1;
  std::ostringstream log;
  Trainer(c).run(log);
  const fs::path ckpt = fs::path(c.run_dir) / "checkpoint.bin";
  fs::resize_file(ckpt, fs::file_size(ckpt) / 2);
  try {
    Trainer::open(c.run_dir);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("truncated"), std::string::npos) << e.what();
  }
}

TEST(Trainer, NonFiniteLossStopsTheRunAndKeepsTheCheckpoint) {
  Config good = tiny("nan");
  good.num_iterations = 1;
  std::ostringstream log;
  Trainer(good).run(log);
  const fs::path ckpt = fs::path(good.run_dir) / "checkpoint.bin";
  const std::string before = slurp(ckpt);
  Config bad = good;
  bad.reward_scale = 1e30;  // (Q - y)^2 overflows float: an infinite critic loss
  bad.num_iterations = 2;
  try {
    Trainer(bad).run(log);
    FAIL();
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("iteration 0"), std::string::npos) << what;
    EXPECT_NE(what.find("qf_loss"), std::string::npos) << what;
    EXPECT_NE(what.find("its last checkpoint is intact"), std::string::npos) << what;
  }
  EXPECT_EQ(slurp(ckpt), before);
  // In a run folder with no checkpoint yet, the message says so (it used to claim one intact).
  bad.run_dir = tiny("nan_fresh").run_dir;
  try {
    Trainer(bad).run(log);
    FAIL();
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("stopped before its first checkpoint (none was written)"),
              std::string::npos)
        << what;
    EXPECT_EQ(what.find("intact"), std::string::npos) << what;
  }
  EXPECT_FALSE(fs::exists(fs::path(bad.run_dir) / "checkpoint.bin"));
}

// num_iterations 0 makes a complete run: its checkpoint (the untrained agent) opens for
// evaluation; it used to leave a folder that `ocean eval` rejected ("no checkpoint yet").
TEST(Trainer, ZeroIterationsLeaveAnEvaluableRun) {
  Config c = tiny("zero");
  c.num_iterations = 0;
  std::ostringstream log;
  Trainer(c).run(log);
  std::unique_ptr<Trainer> t = Trainer::open(c.run_dir);
  EXPECT_EQ(t->iteration(), 0);
  EXPECT_EQ(t->evaluate(t->task_set().test, t->eval_seed()).returns.size(),
            t->task_set().test.size() * size_t(c.num_evals));
}

// A two-stage toy family for the schedule test: 1-D, goal switch at max_steps / 2; each reset
// records the stage its episode starts in.
int g_starts[2] = {0, 0};  // episodes started in stage 0 / in a later stage

class ProbeEnv final : public tasks::Env {
 public:
  ProbeEnv(tasks::Task task, const tasks::CommonParams& common)
      : Env({1, 1, common.max_steps}, 1, std::move(task), common.schedule_restarts_each_episode) {}

 private:
  void reset_physics(Rng&, float* obs) override {
    ++g_starts[info().stage == 0 ? 0 : 1];
    obs[0] = 0;
  }
  tasks::Transition advance(const double* action, std::span<const double> goal,
                            float* obs) override {
    obs[0] = float(action[0]);
    return {-std::abs(action[0] - goal[0]), false};
  }
};

class ProbeFamily final : public tasks::Family {
 public:
  ProbeFamily(const tasks::ParamReader& reader, const tasks::CommonParams& common)
      : Family("stage-probe", reader, common, {1, 1, common.max_steps}, 1) {}
  tasks::TaskSet sample_tasks(uint64_t) const override {
    tasks::TaskSet set;
    for (int i = 0; i < common().train_tasks + common().test_tasks; ++i)
      (i < common().train_tasks ? set.train : set.test)
          .push_back(make_task({{0.5}, {-0.5}}, {common().max_steps / 2}));
    return set;
  }

 private:
  std::unique_ptr<tasks::Env> create_env(const tasks::Task& task) const override {
    return std::make_unique<ProbeEnv>(task, common());
  }
};

// OCEAN's code (schedule_restarts_each_episode false) restarts a task's schedule at each
// collection visit and each evaluation run (rl_algorithm.py: reset_task), not at each episode.
TEST(Trainer, ScheduleRestartsAtEachVisitInOceansMode) {
  tasks::register_family(
      {"stage-probe", "two stages, for the trainer test",
       [](const nlohmann::json& params) -> std::unique_ptr<tasks::Family> {
         tasks::ParamReader reader("stage-probe", params);
         const tasks::CommonParams common = tasks::read_common(reader, {2, 1, 10, true});
         return std::make_unique<ProbeFamily>(reader, common);
       }});
  Config c = tiny("schedule");
  c.task = "stage-probe";
  c.task_params = {{"schedule_restarts_each_episode", false}};
  c.max_path_length = 10;
  c.num_iterations = 2;
  c.num_initial_steps = 10;             // one episode per train task
  c.num_tasks_sample = 2;               // two visits per iteration ...
  c.num_steps_prior = 10;               // ... each: one episode from the schedule's start,
  c.num_extra_rl_steps_posterior = 10;  // then one in the second stage
  c.num_evals = 2;  // two evaluation runs of one episode each, both from the start
  c.num_steps_per_eval = 10;
  c.num_eval_train_tasks = 0;
  std::ostringstream log;
  Trainer(c).run(log);
  // Starts in stage 0: 2 initial + 2 iterations x (2 visits + 2 eval runs); later: 2 x 2 extra.
  EXPECT_EQ(g_starts[0], 10);
  EXPECT_EQ(g_starts[1], 4);
}

TEST(Trainer, BadConfigIsRejectedByName) {
  Config c = tiny("bad");
  c.latent = nlohmann::json::parse(R"([{"family":"dirchlet","groups":1,"dim":2}])");
  try {
    Trainer t(c);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("latent[0].family"), std::string::npos) << e.what();
  }
  // A cap below the task's 500-step episodes would cut them before their later goal switches.
  Config cut = tiny("cut");
  cut.task = "cheetah-multi-vel";
  cut.task_params = nlohmann::json::object();
  try {
    Trainer t(cut);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'max_path_length': 200 is shorter than the 500-step"),
              std::string::npos)
        << e.what();
  }
  EXPECT_FALSE(fs::exists(cut.run_dir));  // refused before anything is written
  Config t2 = tiny("badtask");
  t2.task_params = {{"train_taks", 3}};
  EXPECT_THROW(Trainer{t2}, std::invalid_argument);
}

}  // namespace
}  // namespace ocean::bench
