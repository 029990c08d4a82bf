// Sweep specs (expansion, names, errors), the sweep folder, the Slurm script, and the local
// backend end to end with the built `ocean` (OCEAN_BINARY): a sweep interrupted by SIGINT and
// started again ends with metrics equal to an uninterrupted one.
#include "bench/sweep.h"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <thread>

#include "bench/config.h"
#include "bench/metrics.h"
#include "bench/run_folder.h"

namespace ocean::bench {
namespace {

namespace fs = std::filesystem;

fs::path fresh_dir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("ocean_sweep_test_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// A spec file in `dir` over the tiny preset, with `body` (JSON members) after preset and dir.
fs::path write_spec(const fs::path& dir, const std::string& body) {
  const fs::path spec = dir / "spec.json";
  std::ofstream(spec) << R"({"preset": ")" << OCEAN_PRESETS_DIR
                      << R"(/tiny-point-robot.json", "dir": "sweep")" << (body.empty() ? "" : ", ")
                      << body << "}";
  return spec;
}

std::string error_of(const fs::path& spec) {
  try {
    load_sweep_spec(spec.string());
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(SweepSpec, AxesMakeTheProductWithStableNames) {
  const fs::path dir = fresh_dir("product");
  const Sweep s = load_sweep_spec(write_spec(dir, R"(
    "overrides": {"num_iterations": 3},
    "axes": {"agent": {"zpearl": {"agent": "pearl"},
                       "sp": {"agent": "stochastic-pearl", "kl_lambda": 0.5}},
             "seed": [1, 2, 3]})")
                                      .string());
  ASSERT_EQ(s.runs.size(), 6u);
  EXPECT_EQ(s.axes, (std::vector<std::string>{"agent", "seed"}));
  EXPECT_EQ(s.runs[0].name, "agent-zpearl_seed-1");
  EXPECT_EQ(s.runs[5].name, "agent-sp_seed-3");  // the variants in the spec's order
  EXPECT_EQ(s.runs[4].config["agent"], "stochastic-pearl");
  EXPECT_EQ(s.runs[4].config["kl_lambda"], 0.5);
  EXPECT_EQ(s.runs[4].config["seed"], 2);
  EXPECT_EQ(s.runs[4].config["num_iterations"], 3);
  EXPECT_EQ(s.runs[4].config["run_dir"], "runs/agent-sp_seed-2");
  EXPECT_EQ(s.runs[4].labels["agent"], "sp");
  EXPECT_EQ(s.dir, (dir / "sweep").string());
  EXPECT_EQ(s.name, "sweep");
}

TEST(SweepSpec, AnExplicitListPicksPointsOfTheProduct) {
  const Sweep s = load_sweep_spec(write_spec(fresh_dir("list"), R"(
    "axes": {"seed": [1, 2, 3], "lr": [0.001, 0.0003]},
    "runs": [{"seed": 3, "lr": 0.001}, {"seed": 1, "lr": 0.0003}])")
                                      .string());
  ASSERT_EQ(s.runs.size(), 2u);
  EXPECT_EQ(s.runs[0].name, "seed-3_lr-0.001");
  EXPECT_EQ(s.runs[1].config["lr"], 0.0003);
}

TEST(SweepSpec, BadSpecsAreOneLineErrorsNamingTheProblem) {
  const fs::path dir = fresh_dir("errors");
  std::string e = error_of(write_spec(dir, R"("axis": {"seed": [1]})"));
  EXPECT_NE(e.find("unknown sweep key 'axis'"), std::string::npos) << e;
  EXPECT_NE(e.find("spec.json"), std::string::npos) << e;
  e = error_of(write_spec(dir, R"("axes": {"seed": []})"));
  EXPECT_NE(e.find("axis 'seed' is empty"), std::string::npos) << e;
  e = error_of(write_spec(dir, R"("overrides": {"learning_rate": 0.1})"));
  EXPECT_NE(e.find("learning_rate"), std::string::npos) << e;
  e = error_of(write_spec(dir, R"("axes": {"agent": {"x": {"agnet": "pearl"}}})"));
  EXPECT_NE(e.find("agnet"), std::string::npos) << e;
  EXPECT_NE(e.find("axis 'agent' value 'x'"), std::string::npos) << e;
  e = error_of(write_spec(dir, R"("axes": {"seed": [1]}, "runs": [{"seed": 4}])"));
  EXPECT_NE(e.find("axis 'seed' has no value '4'"), std::string::npos) << e;
  e = error_of(write_spec(dir, R"("axes": {"agent": ["unicorn"]})"));
  EXPECT_NE(e.find("unknown agent 'unicorn'"), std::string::npos) << e;
  e = error_of(write_spec(dir, R"("slurm": {"mem": "1G", "nodes": "2"})"));
  EXPECT_NE(e.find("unknown slurm key 'nodes' (known: time, mem,"), std::string::npos) << e;
  EXPECT_EQ(e.find('\n'), std::string::npos) << e;
  // fuzz_sweep: a name that is not a string ended the program (nlohmann's type_error).
  e = error_of(write_spec(dir, R"("name": {"threads": 1})"));
  EXPECT_NE(e.find("'name' must be a string"), std::string::npos) << e;
  e = error_of(write_spec(dir, R"("slurm": {"mem": 2})"));
  EXPECT_NE(e.find("slurm key 'mem' must be a string"), std::string::npos) << e;
  e = error_of(write_spec(dir, R"("slurm": {"sbatch": ["exclusive"]})"));
  EXPECT_NE(e.find("an entry is an option like"), std::string::npos) << e;
  e = error_of(write_spec(dir, R"("slurm": {"setup": ["module load a\nrm -rf x"]})"));
  EXPECT_NE(e.find("each entry is one line of text"), std::string::npos) << e;
  e = error_of(write_spec(dir, R"("slurm": {"qos": "high --exclusive"})"));
  EXPECT_NE(e.find("without spaces"), std::string::npos) << e;
}

TEST(SweepFolder, HoldsTheExpandedSweepAndRefusesAnotherOne) {
  const fs::path dir = fresh_dir("folder");
  const Sweep s = load_sweep_spec(write_spec(dir, R"("axes": {"seed": [1, 2]})").string());
  prepare_sweep(s);
  EXPECT_TRUE(fs::exists(dir / "sweep/sweep.json"));
  const nlohmann::json config = nlohmann::json::parse(slurp(dir / "sweep/runs/seed-2/config.json"));
  EXPECT_EQ(config["seed"], 2);
  const Sweep again = open_sweep(s.dir);
  EXPECT_EQ(again.runs.size(), 2u);
  EXPECT_EQ(again.runs[1].config, s.runs[1].config);
  prepare_sweep(s);  // the same sweep again: fine
  // A run dropped from the spec, or one whose config changed, is another sweep; runs added
  // (a seed more) extend this one and leave its runs as they were.
  const Sweep other = load_sweep_spec(write_spec(dir, R"("axes": {"seed": [1, 3]})").string());
  const std::string err = [&] {
    try {
      prepare_sweep(other);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  }();
  EXPECT_NE(err.find("its run seed-2 is not in the spec"), std::string::npos) << err;
  const Sweep changed = load_sweep_spec(
      write_spec(dir, R"("overrides": {"gamma": 0.5}, "axes": {"seed": [1, 2]})").string());
  EXPECT_THROW(prepare_sweep(changed), std::invalid_argument);
  const Sweep more = load_sweep_spec(write_spec(dir, R"("axes": {"seed": [1, 2, 3]})").string());
  prepare_sweep(more);
  EXPECT_EQ(open_sweep(s.dir).runs.size(), 3u);
  EXPECT_EQ(slurp(dir / "sweep/runs/seed-2/config.json"), config.dump(2) + "\n");
  EXPECT_THROW(prepare_sweep(s), std::invalid_argument);  // the first spec now lacks seed-3
  EXPECT_EQ(open_sweep(s.dir).runs.size(), 3u);
  for (const RunStatus& r : sweep_status(s)) {
    EXPECT_EQ(r.state, RunStatus::State::kPending);
    EXPECT_EQ(r.num_iterations, 12);
  }
}

TEST(SlurmScript, OneArrayTaskPerRunAndNoPathOfThisMachine) {
  const fs::path dir = fresh_dir("script");
  const Sweep s = load_sweep_spec(write_spec(dir, R"(
    "overrides": {"threads": 2}, "axes": {"seed": [1, 2, 3]},
    "slurm": {"time": "00:10:00", "mem": "500M", "partition": "cpu"})")
                                      .string());
  const std::string script = slurm_script(s);
  for (const char* line :
       {"#SBATCH --cpus-per-task=2\n", "#SBATCH --time=00:10:00\n", "#SBATCH --mem=500M\n",
        "#SBATCH --partition=cpu\n", "  seed-3\n", "\"${OCEAN:-ocean}\" sweep run \"$run\""})
    EXPECT_NE(script.find(line), std::string::npos) << line << "\n" << script;
  EXPECT_EQ(script.find(dir.string()), std::string::npos) << script;
  EXPECT_EQ(script.find(OCEAN_BINARY), std::string::npos) << script;
  for (const char* absent : {"--account", "--qos", "--gres", "--constraint", "setup line"})
    EXPECT_EQ(script.find(absent), std::string::npos) << absent;
}

// A real cluster's options pass through to sweep.sbatch (and survive sweep.json): account, qos,
// gres, constraint, extra #SBATCH lines, and setup lines run before the run, in order.
TEST(SlurmScript, ClusterOptionsAndSetupLinesPassThrough) {
  const fs::path dir = fresh_dir("script_cluster");
  const Sweep s = load_sweep_spec(write_spec(dir, R"(
    "axes": {"seed": [1, 2]},
    "slurm": {"account": "rl-lab", "qos": "normal", "gres": "gpu:1", "constraint": "avx512",
              "sbatch": ["--exclusive", "--mail-type=END"],
              "setup": ["module load gcc/12", "source $HOME/venv/bin/activate"]})")
                                      .string());
  prepare_sweep(s);
  const Sweep again = open_sweep(s.dir);
  const std::string script = slurm_script(again);
  EXPECT_EQ(script, slurp(fs::path(s.dir) / "sweep.sbatch"));
  size_t at = 0;
  for (const char* line :
       {"#SBATCH --account=rl-lab\n", "#SBATCH --qos=normal\n", "#SBATCH --gres=gpu:1\n",
        "#SBATCH --constraint=avx512\n", "#SBATCH --exclusive\n", "#SBATCH --mail-type=END\n",
        "module load gcc/12 || { echo \"sweep.sbatch: setup line 1 failed\" >&2; exit 1; }\n",
        "source $HOME/venv/bin/activate || {", "run=runs/"}) {
    const size_t found = script.find(line, at);
    ASSERT_NE(found, std::string::npos) << line << "\n" << script;
    at = found;
  }
  // bash parses it (the setup lines are commands, not #SBATCH comments).
  const fs::path file = dir / "check.sbatch";
  std::ofstream(file) << script;
  EXPECT_EQ(std::system(("bash -n " + file.string()).c_str()), 0);
}

// Runs `ocean ARGS...` to completion; returns its exit status.
int run_ocean(const std::vector<std::string>& args) {
  std::string command = OCEAN_BINARY;
  for (const std::string& a : args) command += " '" + a + "'";
  const int status = std::system((command + " >/dev/null 2>&1").c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

TEST(LocalBackend, AnInterruptedSweepRestartedEqualsAnUninterruptedOne) {
  const fs::path dir = fresh_dir("local");
  const fs::path spec = write_spec(dir, R"("axes": {"seed": [1, 2, 3]})");
  const std::string whole = (dir / "whole").string(), split = (dir / "split").string();
  ASSERT_EQ(run_ocean({"sweep", spec.string(), "--dir", whole, "--jobs", "2"}), 0);

  // Start the same sweep, and interrupt it once a run is past its first checkpoint.
  const pid_t pid = fork();
  if (pid == 0) {
    std::freopen("/dev/null", "w", stderr);
    execl(OCEAN_BINARY, OCEAN_BINARY, "sweep", spec.c_str(), "--dir", split.c_str(), "--jobs", "2",
          static_cast<char*>(nullptr));
    _exit(127);
  }
  const fs::path first = fs::path(split) / "runs/seed-1";
  for (int i = 0; i < 3000; ++i) {
    if (fs::exists(first / "checkpoint.bin") && fs::exists(first / "metrics.csv") &&
        read_metrics_csv((first / "metrics.csv").string()).size() >= 3)
      break;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  kill(pid, SIGINT);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 130);
  const Sweep s = open_sweep(split);
  int done = 0;
  for (const RunStatus& r : sweep_status(s)) {
    done += r.state == RunStatus::State::kDone;
    EXPECT_NE(r.state, RunStatus::State::kFailed) << r.note;
    // An interrupted run names the checkpoint it continues from, not its last logged iteration.
    if (r.note.rfind("interrupted; continues", 0) == 0) {
      const std::string at = r.note.substr(r.note.find("iteration ") + 10);
      EXPECT_LE(std::stoi(at), r.iterations) << r.note;
      EXPECT_EQ(std::stoi(at) < r.iterations,
                r.note.find("the iterations after it are redone") != std::string::npos)
          << r.note;
    }
  }
  EXPECT_LT(done, 3) << "the sweep finished before it was interrupted: nothing was tested";

  ASSERT_EQ(run_ocean({"sweep", spec.string(), "--dir", split, "--jobs", "2"}), 0);
  for (const SweepRun& r : s.runs) {
    const std::string a = slurp(fs::path(whole) / "runs" / r.name / "metrics.csv");
    EXPECT_FALSE(a.empty());
    EXPECT_EQ(a, slurp(fs::path(split) / "runs" / r.name / "metrics.csv")) << r.name;
  }
  for (const RunStatus& r : sweep_status(s)) EXPECT_EQ(r.state, RunStatus::State::kDone);
  // Started once more, the sweep skips every run.
  ASSERT_EQ(run_ocean({"sweep", spec.string(), "--dir", split}), 0);
  EXPECT_EQ(slurp(fs::path(whole) / "runs/seed-1/metrics.csv"),
            slurp(fs::path(split) / "runs/seed-1/metrics.csv"));
}

// Raising num_iterations in the spec extends a finished sweep from its checkpoints: the end
// equals a sweep run at the larger count from the start; lowering it below what a run has
// done is an error naming the run.
TEST(LocalBackend, RaisingNumIterationsExtendsAFinishedSweep) {
  const fs::path dir = fresh_dir("extend");
  auto spec = [&](int iterations) {
    return write_spec(dir, R"("axes": {"seed": [1, 2]}, "overrides": {"eval_every": 3, )"
                           R"("num_iterations": )" +
                               std::to_string(iterations) + "}");
  };
  const std::string whole = (dir / "whole").string(), grown = (dir / "grown").string();
  ASSERT_EQ(run_ocean({"sweep", spec(12).string(), "--dir", whole, "--jobs", "2"}), 0);
  ASSERT_EQ(run_ocean({"sweep", spec(6).string(), "--dir", grown, "--jobs", "2"}), 0);
  Sweep longer = load_sweep_spec(spec(12).string());
  longer.dir = grown;
  prepare_sweep(longer);
  for (const RunStatus& r : sweep_status(longer)) {
    EXPECT_EQ(r.state, RunStatus::State::kPending);
    EXPECT_EQ(r.iterations, 6);
    EXPECT_EQ(r.num_iterations, 12);
    EXPECT_EQ(r.note, "finished at 6 iterations; continues from its checkpoint of iteration 6");
  }
  ASSERT_EQ(run_ocean({"sweep", spec(12).string(), "--dir", grown, "--jobs", "2"}), 0);
  for (const SweepRun& r : longer.runs) {
    const std::string a = slurp(fs::path(whole) / "runs" / r.name / "metrics.csv");
    EXPECT_FALSE(a.empty());
    EXPECT_EQ(a, slurp(fs::path(grown) / "runs" / r.name / "metrics.csv")) << r.name;
    const nlohmann::json c =
        nlohmann::json::parse(slurp(fs::path(grown) / "runs" / r.name / "config.json"));
    EXPECT_EQ(c["num_iterations"], 12);
  }
  for (const RunStatus& r : sweep_status(longer)) EXPECT_EQ(r.state, RunStatus::State::kDone);
  Sweep shorter = load_sweep_spec(spec(9).string());
  shorter.dir = grown;
  try {
    prepare_sweep(shorter);
    ADD_FAILURE() << "a spec below what the runs have done was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("runs/seed-1 has done 12 iterations, more than the "
                                         "spec's num_iterations 9"),
              std::string::npos)
        << e.what();
  }
}

// While one `ocean sweep` holds a sweep folder, a second one on it is refused before it writes
// anything there; once the first is gone, it runs.
TEST(LocalBackend, ASecondSweepOnTheSameFolderIsRefused) {
  const fs::path dir = fresh_dir("lock");
  const fs::path spec =
      write_spec(dir, R"("axes": {"seed": [1]}, "overrides": {"num_iterations": 2})");
  fs::create_directories(dir / "sweep");
  const int fd = open((dir / "sweep/sweep.lock").c_str(), O_RDWR | O_CREAT, 0644);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(flock(fd, LOCK_EX | LOCK_NB), 0);
  EXPECT_EQ(run_ocean({"sweep", spec.string()}), 1);
  EXPECT_FALSE(fs::exists(dir / "sweep/sweep.json"));
  EXPECT_FALSE(fs::exists(dir / "sweep/runs"));
  close(fd);
  EXPECT_EQ(run_ocean({"sweep", spec.string()}), 0);
  EXPECT_TRUE(fs::exists(dir / "sweep/runs/seed-1/metrics.csv"));
}

// --prepare writes the sweep folder and every run's config and starts nothing: no run has a
// metric, the status lists each as pending, and the sweep run afterwards trains them all.
TEST(LocalBackend, PrepareWritesTheSweepAndStartsNothing) {
  const fs::path dir = fresh_dir("prepare");
  const fs::path spec =
      write_spec(dir, R"("axes": {"seed": [1, 2]}, "overrides": {"num_iterations": 2})");
  EXPECT_EQ(run_ocean({"sweep", spec.string(), "--prepare"}), 0);
  EXPECT_TRUE(fs::exists(dir / "sweep/sweep.json"));
  std::map<std::string, std::string> prepared;
  for (const char* run : {"seed-1", "seed-2"}) {
    EXPECT_TRUE(fs::exists(dir / "sweep/runs" / run / "config.json")) << run;
    EXPECT_FALSE(fs::exists(dir / "sweep/runs" / run / "metrics.csv")) << run;
    prepared[run] = slurp(dir / "sweep/runs" / run / "config.json");
  }
  EXPECT_EQ(run_ocean({"sweep", spec.string()}), 0);
  EXPECT_TRUE(fs::exists(dir / "sweep/runs/seed-2/metrics.csv"));
  // The run leaves the config it was prepared with byte for byte (its run_dir relative to the
  // sweep), whatever path the run was started by: `sweep run` on one run folder here.
  EXPECT_EQ(slurp(dir / "sweep/runs/seed-1/config.json"), prepared["seed-1"]);
  fs::remove_all(dir / "sweep/runs/seed-1");
  fs::create_directories(dir / "sweep/runs/seed-1");
  std::ofstream(dir / "sweep/runs/seed-1/config.json") << prepared["seed-1"];
  EXPECT_EQ(run_ocean({"sweep", "run", (dir / "sweep/runs/seed-1").string()}), 0);
  EXPECT_TRUE(fs::exists(dir / "sweep/runs/seed-1/metrics.csv"));
  EXPECT_EQ(slurp(dir / "sweep/runs/seed-1/config.json"), prepared["seed-1"]);
}

// A sweep's size is counted from its axes before anything is expanded: 1000 x 1000 values (1e6
// runs, which used to take 5.6 GB in a minute) is refused at once naming the count.
TEST(SweepSpec, TooManyRunsAreRefusedBeforeTheyAreExpanded) {
  const fs::path dir = fresh_dir("too_many");
  std::string values;
  for (int i = 0; i < 1000; ++i) values.append(i ? "," : "").append(std::to_string(i));
  const fs::path spec =
      write_spec(dir, R"("axes": {"seed": [)" + values + R"(], "lr": [)" + values + "]}");
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_EQ(error_of(spec), spec.string() +
                                ": 1000000 runs (1000 seed x 1000 lr), more than the limit of "
                                "100000 runs per sweep; split it into smaller sweeps");
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(5));
  std::string product = R"("axes": {)";  // 2^70 runs: the count itself would overflow
  for (int a = 0; a < 70; ++a)
    product.append(a ? "," : "").append("\"a").append(std::to_string(a)).append("\": [1, 2]");
  EXPECT_NE(error_of(write_spec(dir, product + "}")).find(": more than 2^64 runs ("),
            std::string::npos);
}

// A duplicate key, run_dir as an axis or override, an empty name, and a run whose full config
// (task parameters included) its Trainer would refuse: each refused naming it and the file,
// before any folder is written.
TEST(SweepSpec, SilentlyAcceptedSpecsAreRefused) {
  const fs::path dir = fresh_dir("silent");
  const std::string p = (dir / "spec.json").string() + ": ";
  const std::pair<std::string, std::string> cases[] = {
      {R"("axes": {"seed": [1, 2]}, "axes": {"seed": [3]})", p + "duplicate key 'axes'"},
      {R"("overrides": {"lr": 0.1, "lr": 0.2})", p + "duplicate key 'lr' in 'overrides'"},
      {R"("axes": {"agent": {"a": {"seed": 1, "seed": 2}}})", p + "duplicate key 'seed' in 'a'"},
      {R"("overrides": {"run_dir": "x"})", p + "overrides: 'run_dir' is the sweep's own"},
      {R"("axes": {"run_dir": ["a", "b"]})", p + "axis 'run_dir': run_dir is the sweep's own"},
      {R"("axes": {"agent": {"a": {"run_dir": "x"}}})",
       p + "axis 'agent' variant 'a' sets run_dir"},
      {R"("name": "")", p + "'name' is empty"},
      {R"("axes": {"agent": {"": {"agent": "pearl"}}})", p + "axis 'agent' has an empty variant"},
      {R"("axes": {"comment": ["", "x"]})", p + "axis 'comment' has an empty value label"},
      {R"("axes": {"task_params": [{"train_tasks": 0}]})",
       p + "run task_params---train-tasks--0-: family point-robot: parameter \"train_tasks\""},
      {R"("overrides": {"max_path_length": 5})", p + "run run: config key 'max_path_length'"},
      {R"("axes": {"latent": [[{"family": "gaussain", "groups": 1, "dim": 2}]]})", p + "run "},
  };
  for (const auto& [body, expected] : cases) {
    const fs::path spec = write_spec(dir, body);
    EXPECT_EQ(error_of(spec).rfind(expected, 0), 0u) << body << "\n" << error_of(spec);
    EXPECT_EQ(run_ocean({"sweep", spec.string()}), 1) << body;
    EXPECT_FALSE(fs::exists(dir / "sweep")) << body;
  }
}

// `ocean sweep status` on a folder whose sweep.json is not one `ocean sweep` wrote names the
// file and what is wrong, not a json.exception.
TEST(SweepStatus, ABadSweepJsonIsNamed) {
  const fs::path dir = fresh_dir("bad_sweep_json");
  fs::create_directories(dir / "sweep");
  auto error = [&] {
    try {
      open_sweep((dir / "sweep").string());
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  const std::string file = (dir / "sweep/sweep.json").string();
  std::ofstream(file) << R"({"name": "x"})";
  EXPECT_EQ(error(), file +
                         ": not a sweep file written by `ocean sweep` ('axes' is missing or not a "
                         "list)");
  std::ofstream(file) << R"({"name": "x", "axes": [], "runs": [{"name": 3}]})";
  EXPECT_NE(error().find("a run's 'name' is missing or not a string"), std::string::npos);
  std::ofstream(file) << R"({"name": "x", "axes": [], "runs": [], "slurm": {"time": "1"}})";
  EXPECT_NE(error().find("slurm 'mem' is missing"), std::string::npos);
  EXPECT_EQ(error().find("json.exception"), std::string::npos);
  fs::remove(file);
  fs::create_directories(file);
  EXPECT_EQ(error(), file + ": is a folder, not a sweep file");
}

// The first line `ocean ARGS` prints on stderr, and its exit code.
std::pair<int, std::string> ocean_error(const std::vector<std::string>& args, const fs::path& dir) {
  std::string command = OCEAN_BINARY;
  for (const std::string& a : args) command += " '" + a + "'";
  const fs::path err = dir / "stderr.txt";
  const int status = std::system((command + " >/dev/null 2>" + err.string()).c_str());
  std::ifstream in(err);
  std::string line;
  std::getline(in, line);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, line};
}

// The run folder of a finished one-run sweep of 2 iterations in `dir`.
fs::path finished_run(const fs::path& dir) {
  const fs::path spec =
      write_spec(dir, R"("axes": {"seed": [1]}, "overrides": {"num_iterations": 2})");
  EXPECT_EQ(run_ocean({"sweep", spec.string()}), 0);
  return dir / "sweep/runs/seed-1";
}

void set_num_iterations(const fs::path& run, int n) {
  Config c = load_config((run / "config.json").string());
  c.num_iterations = n;
  std::ofstream(run / "config.json") << to_json(c).dump(2);
}

// Every command that writes a run folder takes its run.lock: while another process holds it,
// `ocean resume`, `ocean sweep run` (a resubmitted Slurm task) and `ocean train --overwrite`
// are refused in one line naming the holder's pid, and the folder stays as it was; a sweep's
// runs take the lock themselves (the sweep holds only sweep.lock), and once it is free they run.
TEST(RunLock, ASecondWriterOnARunIsRefusedNamingThePid) {
  const fs::path dir = fresh_dir("run_lock");
  const fs::path run = finished_run(dir);
  ASSERT_TRUE(fs::exists(run / "run.lock"));
  set_num_iterations(run, 3);  // no longer done: `ocean sweep run` would resume it
  const std::string checkpoint = slurp(run / "checkpoint.bin");
  {
    const RunLock held(run.string());
    const std::string expected = run.string() + " is in use: pid " + std::to_string(getpid()) +
                                 " holds " + (run / "run.lock").string();
    for (const std::vector<std::string>& args :
         {std::vector<std::string>{"resume", run.string()},
          {"sweep", "run", run.string()},
          {"train", (run / "config.json").string(), "run_dir=" + run.string(), "--overwrite"}}) {
      const auto [code, line] = ocean_error(args, dir);
      EXPECT_EQ(code, 1) << args[0];
      EXPECT_NE(line.find(expected), std::string::npos) << line;
      EXPECT_EQ(slurp(run / "checkpoint.bin"), checkpoint) << args[0];
    }
    EXPECT_EQ(slurp(run / "run.lock"), std::to_string(getpid()) + "\n");
  }
  EXPECT_EQ(slurp(run / "run.lock"), "");                   // released: emptied
  EXPECT_EQ(run_ocean({"sweep", "run", run.string()}), 0);  // free again: it runs
  EXPECT_EQ(read_metrics_csv((run / "metrics.csv").string()).size(), 3u);
}

// `ocean sweep status` reads a run whose run.lock another writer holds (`ocean sweep run` in
// another shell, or a Slurm task the queue does not show) as running and names the holder's pid,
// instead of "killed"; the probe writes nothing, and once the lock is free the run is not running.
TEST(SweepStatus, ARunWhoseRunLockIsHeldIsRunning) {
  const fs::path dir = fresh_dir("status_lock");
  const fs::path run = finished_run(dir);
  set_num_iterations(run, 3);  // no longer done
  const Sweep s = open_sweep((dir / "sweep").string());
  auto first = [&] { return sweep_status(s).at(0); };
  EXPECT_NE(first().state, RunStatus::State::kRunning);
  {
    const RunLock held(run.string());
    const RunStatus r = first();
    EXPECT_EQ(r.state, RunStatus::State::kRunning);
    EXPECT_TRUE(r.active);
    EXPECT_EQ(r.note, "pid " + std::to_string(getpid()) + " holds its run.lock");
    EXPECT_EQ(slurp(run / "run.lock"), std::to_string(getpid()) + "\n");
    // A local sweep that would extend the run to 3 iterations leaves it to the holder.
    const fs::path spec =
        write_spec(dir, R"("axes": {"seed": [1]}, "overrides": {"num_iterations": 3})");
    const std::string command = std::string(OCEAN_BINARY) + " sweep '" + spec.string() + "' > '" +
                                (dir / "out.txt").string() + "' 2>&1";
    EXPECT_EQ(std::system(command.c_str()), 0);
    EXPECT_NE(
        slurp(dir / "out.txt")
            .find("seed-1: left to pid " + std::to_string(getpid()) + ", which holds its run.lock"),
        std::string::npos)
        << slurp(dir / "out.txt");
    EXPECT_EQ(read_metrics_csv((run / "metrics.csv").string()).size(), 2u);
  }
  EXPECT_NE(first().state, RunStatus::State::kRunning);
  EXPECT_EQ(folder_lock_holder(run.string(), "run.lock"), 0);
  EXPECT_EQ(folder_lock_holder(run.string(), "none.lock"), 0);
  EXPECT_FALSE(fs::exists(run / "none.lock"));  // read only: nothing created
}

// A run folder with logged iterations but no checkpoint (lost with the machine it ran on)
// starts again from its config; what it had logged is moved to previous-1/, byte for byte, and
// a second such start uses previous-2/.
TEST(SweepRun, ARunWithoutItsCheckpointStartsAgainAndKeepsWhatItLogged) {
  const fs::path run = finished_run(fresh_dir("set_aside"));
  const std::string metrics = slurp(run / "metrics.csv"), timing = slurp(run / "timing.csv");
  ASSERT_FALSE(metrics.empty());
  for (int attempt = 1; attempt <= 2; ++attempt) {
    fs::remove(run / "checkpoint.bin");
    set_num_iterations(run, 2 + attempt);  // not done, and nothing to resume from
    ASSERT_EQ(run_ocean({"sweep", "run", run.string()}), 0);
    const fs::path aside = run / ("previous-" + std::to_string(attempt));
    EXPECT_EQ(read_metrics_csv((aside / "metrics.csv").string()).size(), attempt == 1 ? 2u : 3u);
    if (attempt == 1) {
      EXPECT_EQ(slurp(aside / "metrics.csv"), metrics);
      EXPECT_EQ(slurp(aside / "timing.csv"), timing);
    }
    EXPECT_FALSE(fs::exists(aside / "config.json"));
    EXPECT_EQ(read_metrics_csv((run / "metrics.csv").string()).size(), 2u + attempt);
  }
}

}  // namespace
}  // namespace ocean::bench
