// Runs the built `ocean` program (its path comes from the build as OCEAN_BINARY).
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

namespace {

struct Result {
  int exit_code = -1;  // the program's exit status
  std::string out;     // what it printed on stdout
};

Result run_ocean(const std::string& args, const std::string& redirect = "2>/dev/null") {
  const std::string command = std::string(OCEAN_BINARY) + " " + args + " " + redirect;
  Result result;
  std::FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) return result;
  char buffer[4096];
  size_t n;
  while ((n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0) result.out.append(buffer, n);
  const int status = pclose(pipe);
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return result;
}

namespace fs = std::filesystem;

std::string read(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Every file below `dir` (relative path -> bytes).
std::map<std::string, std::string> snapshot(const fs::path& dir) {
  std::map<std::string, std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file()) files[fs::relative(e.path(), dir).string()] = read(e.path());
  return files;
}

// A folder of its own under the temporary folder, emptied, with a one-iteration config file
// `tiny.json` in it.
fs::path scratch(const std::string& name) {
  const fs::path dir =
      fs::temp_directory_path() / ("ocean_main_test_" + name + "_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir / "tiny.json") << R"({
    "task": "point-robot", "task_params": {"train_tasks": 2, "test_tasks": 1},
    "latent": [{"family": "gaussian", "groups": 1, "dim": 2}],
    "net_size": 4, "net_depth": 1, "encoder_size": 4, "encoder_depth": 1,
    "num_iterations": 1, "num_initial_steps": 10, "num_tasks_sample": 1, "num_steps_prior": 10,
    "num_extra_rl_steps_posterior": 0, "num_train_steps_per_itr": 1, "meta_batch": 1,
    "batch_size": 4, "embedding_batch_size": 4, "num_steps_per_eval": 20,
    "num_eval_train_tasks": 0})";
  return dir;
}

// Runs ocean with `args`; returns its exit code and the first line of its stderr.
std::pair<int, std::string> run_error(const std::string& args, const fs::path& dir) {
  const fs::path err = dir / "stderr.txt";
  const Result r = run_ocean(args, "2>" + err.string() + " >/dev/null");
  std::ifstream in(err);
  std::string line;
  std::getline(in, line);
  fs::remove(err);
  return {r.exit_code, line};
}

TEST(OceanMain, TrainRefusesARunFolderThatHoldsARun) {
  const fs::path dir = scratch("train_twice");
  const std::string run = (dir / "run").string();
  const std::string train = "train " + (dir / "tiny.json").string() + " run_dir=" + run;
  ASSERT_EQ(run_error(train, dir).first, 0);
  const auto before = snapshot(run);
  const auto [code, line] = run_error(train + " seed=3", dir);
  EXPECT_EQ(code, 1);
  EXPECT_NE(line.find(run + " already holds a run"), std::string::npos) << line;
  EXPECT_NE(line.find("ocean resume " + run), std::string::npos) << line;
  EXPECT_EQ(snapshot(run), before);
  // A folder with only a checkpoint or only metrics is a run too.
  for (const char* file : {"checkpoint.bin", "metrics.csv"}) {
    const fs::path other = dir / (std::string("only_") + file);
    fs::create_directories(other);
    fs::copy_file(fs::path(run) / file, other / file);
    const auto [c, l] =
        run_error(train.substr(0, train.find(" run_dir=")) + " run_dir=" + other.string(), dir);
    EXPECT_EQ(c, 1) << file;
    EXPECT_NE(l.find(std::string("already holds a run (its ") + file), std::string::npos) << l;
  }
  // --overwrite replaces it deliberately.
  EXPECT_EQ(run_error(train + " seed=3 --overwrite", dir).first, 0);
  EXPECT_NE(snapshot(run), before);
  EXPECT_EQ(nlohmann::json::parse(read(fs::path(run) / "config.json"))["seed"], 3);
  fs::remove_all(dir);
}

TEST(OceanMain, EvalWritesNothingInsideARunFolder) {
  const fs::path dir = scratch("eval_inside");
  const fs::path run = dir / "run";
  ASSERT_EQ(
      run_error("train " + (dir / "tiny.json").string() + " run_dir=" + run.string(), dir).first,
      0);
  fs::create_directories(run / "sub");
  fs::create_directory_symlink(run, dir / "link");
  const auto before = snapshot(run);
  for (const fs::path& out : {run / "metrics.csv", run / "new.csv", run / "sub" / "x.csv",
                              dir / "link" / "metrics.csv", run / "sub" / ".." / "metrics.csv"}) {
    const auto [code, line] =
        run_error("eval " + run.string() + " --trajectories " + out.string(), dir);
    EXPECT_EQ(code, 1) << out;
    EXPECT_NE(line.find("lies inside the run folder " + fs::canonical(run).string()),
              std::string::npos)
        << line;
    EXPECT_EQ(snapshot(run), before) << out;
  }
  EXPECT_EQ(
      run_error("eval " + run.string() + " --trajectories " + (dir / "t.csv").string(), dir).first,
      0);
  EXPECT_TRUE(fs::exists(dir / "t.csv"));
  fs::remove_all(dir);
}

// Silently accepted before: a repeated override (the last one won), and a run of 0 iterations
// (its folder had no checkpoint, which `ocean eval` then rejected).
TEST(OceanMain, RepeatedOverridesAreRefusedAndZeroIterationsMakeAnEvaluableRun) {
  const fs::path dir = scratch("silent");
  const std::string tiny = (dir / "tiny.json").string(), run = (dir / "run").string();
  const auto [code, line] =
      run_error("train " + tiny + " seed=1 lr=0.1 seed=2 run_dir=" + run, dir);
  EXPECT_EQ(code, 1);
  EXPECT_EQ(line,
            "ocean train: override 'seed' given twice on the command line ('seed=1', then "
            "'seed=2'): give each key once");
  EXPECT_FALSE(fs::exists(run));
  EXPECT_EQ(run_error("train " + tiny + " num_iterations=0 run_dir=" + run, dir).first, 0);
  EXPECT_EQ(run_error("eval " + run, dir).first, 0);
  fs::remove_all(dir);
}

// Messages that misled: each names the file the user gave and the problem, in one line.
TEST(OceanMain, ErrorsNameTheFileGiven) {
  const fs::path dir = scratch("messages");
  const std::string tiny = (dir / "tiny.json").string();
  const std::pair<std::string, std::string> cases[] = {
      {"train " + dir.string(),
       "ocean train: " + dir.string() + ": is a folder, not a config file"},
      {"eval " + tiny, "ocean eval: " + tiny + ": not an ocean checkpoint (no OCEANCKPT header)"},
      {"eval /dev/null", "ocean eval: /dev/null: not an ocean checkpoint (no OCEANCKPT header)"},
      {"eval " + dir.string(), "ocean eval: " + (dir / "checkpoint.bin").string() +
                                   ": no checkpoint yet (" + dir.string() +
                                   " is not a run folder: no config.json)"},
  };
  for (const auto& [args, expected] : cases) {
    const auto [code, line] = run_error(args, dir);
    EXPECT_EQ(code, 1) << args;
    EXPECT_EQ(line.rfind(expected, 0), 0u) << line;
    EXPECT_EQ(line.find("config.json\""), std::string::npos) << line;
  }
  fs::remove_all(dir);
}

TEST(OceanMain, DescribePrintsEachRobotAsJson) {
  for (const char* robot : {"half-cheetah", "point-robot"}) {
    const Result result = run_ocean(std::string("describe ") + robot);
    EXPECT_EQ(result.exit_code, 0) << robot;
    const nlohmann::json j = nlohmann::json::parse(result.out);
    EXPECT_EQ(j["robot"], robot);
  }
}

// ocean check: the env checker on a family's tasks from the command line; parameters as
// key=value (JSON, else a string); a bad parameter is one line naming it.
TEST(OceanMain, CheckRunsTheEnvCheckerOnAFamilysTasks) {
  Result r = run_ocean(
      "check point-robot-multi-goal stages=3 switch_times=per-episode jitter=3 "
      "--tasks 2");
  EXPECT_EQ(r.exit_code, 0) << r.out;
  EXPECT_NE(r.out.find("check_env point-robot-multi-goal: 4 tasks passed (seed 0; 80 train, 20 "
                       "test in the set)"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("\"switch_times\":\"per-episode\""), std::string::npos) << r.out;
  const fs::path dir = scratch("check");
  auto [code, line] = run_error("check point-robot-multi-goal stagez=3", dir);
  EXPECT_EQ(code, 1);
  EXPECT_EQ(line, "ocean check: family point-robot-multi-goal: unknown parameter \"stagez\"");
  std::tie(code, line) = run_error("check unicorn", dir);
  EXPECT_EQ(code, 1);
  EXPECT_NE(line.find("unicorn"), std::string::npos) << line;
  std::tie(code, line) = run_error("check point-robot --tasks 0", dir);
  EXPECT_EQ(line, "ocean check: --tasks: '0' is not a positive number");
  EXPECT_EQ(run_ocean("check").exit_code, 2);
}

TEST(OceanMain, BenchRolloutPhysicsPrintsEachEngineBesideTheDefault) {
#ifdef OCEAN_WITH_MUJOCO
  const Result r = run_ocean("bench rollout --physics mujoco --steps 40");
  EXPECT_EQ(r.exit_code, 0) << r.out;
  for (const char* robot : {"cheetah", "humanoid"}) {
    for (const char* threads : {", 1 thread:", ", 2 threads:"}) {
      const size_t at = r.out.find(threads, r.out.find(robot));
      ASSERT_NE(at, std::string::npos) << robot << threads << "\n" << r.out;
      const std::string line = r.out.substr(at, r.out.find('\n', at) - at);
      EXPECT_NE(line.find(" mujoco "), std::string::npos) << line;
      // MuJoCo's rate as a ratio of the robot's default engine's
      EXPECT_TRUE(line.find("x box2d)") != std::string::npos ||
                  line.find("x bullet)") != std::string::npos)
          << line;
    }
  }
#endif
  const fs::path dir = scratch("bench_physics");
  const auto [code, line] = run_error("bench rollout --physics unicorn --steps 40", dir);
  EXPECT_EQ(code, 1);
  EXPECT_EQ(line, "ocean bench rollout: unknown physics 'unicorn' (box2d, bullet, mujoco)");
}

TEST(OceanMain, UnknownRobotIsAUsageError) {
  const Result result = run_ocean("describe unicorn");
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_TRUE(result.out.empty());
}

}  // namespace
