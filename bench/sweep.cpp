#include "bench/sweep.h"

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>

#include "agents/nn/serialize.h"
#include "bench/checkpoint.h"
#include "bench/config.h"
#include "bench/json_file.h"
#include "bench/metrics.h"
#include "bench/run_folder.h"
#include "bench/trainer.h"

namespace ocean::bench {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;
using OrderedJson = nlohmann::ordered_json;

constexpr int kOk = 0, kRunError = 1, kUsageError = 2, kInterrupted = 130;

const char* const kUsage =
    "usage: ocean sweep SPEC.json [--backend local|slurm] [--jobs N] [--dir SWEEP_DIR] "
    "[--prepare]\n"
    "       (--prepare: write the sweep folder and every run's config, start nothing)\n"
    "       ocean sweep status SWEEP_DIR      per run: pending, running, done, failed\n"
    "       ocean sweep resubmit SWEEP_DIR    submit the unfinished runs to Slurm again\n"
    "       ocean sweep run RUN_DIR           one run: skip if done, resume if killed, else "
    "train\n";

std::string read_text(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

void write_text(const fs::path& path, const std::string& text) {
  nn::write_file_atomic(path.string(), [&](std::ostream& out) { out << text; });
}

// A label usable in a folder name: [A-Za-z0-9.+-], anything else becomes '-'.
std::string sanitize(const std::string& s) {
  std::string out;
  for (char c : s)
    out +=
        (std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '+' || c == '-') ? c : '-';
  return out;
}

// The label of an axis value given as a plain JSON value: a string as it is, else its JSON.
std::string label_of(const Json& v) {
  return sanitize(v.is_string() ? v.get<std::string>() : v.dump());
}

// One axis: its name and its (label, config keys) values.
struct Axis {
  std::string name;
  std::vector<std::pair<std::string, Json>> values;
};

// An axis in the spec's order (a list's, or the variants' as written).
Axis parse_axis(const std::string& spec, const std::string& name, const OrderedJson& v) {
  Axis axis{name, {}};
  if (v.is_array()) {
    for (const OrderedJson& x : v) {
      const Json value = Json::parse(x.dump());
      axis.values.emplace_back(label_of(value), Json{{name, value}});
    }
  } else if (v.is_object()) {
    for (const auto& [label, keys] : v.items()) {
      if (!keys.is_object())
        throw std::invalid_argument(spec + ": axis '" + name + "' variant '" + label +
                                    "' must be an object of config keys");
      if (keys.contains("run_dir"))
        throw std::invalid_argument(spec + ": axis '" + name + "' variant '" + label +
                                    "' sets run_dir, which is the sweep's own");
      axis.values.emplace_back(sanitize(label), Json::parse(keys.dump()));
    }
  } else {
    throw std::invalid_argument(spec + ": axis '" + name +
                                "' must be a list of values or an object of named variants");
  }
  if (axis.values.empty()) throw std::invalid_argument(spec + ": axis '" + name + "' is empty");
  if (name.empty()) throw std::invalid_argument(spec + ": an axis has an empty name");
  std::set<std::string> seen;
  for (const auto& [label, keys] : axis.values) {
    if (label.empty())  // its run folders would be named "NAME-"
      throw std::invalid_argument(spec + ": axis '" + name + "' has an empty " +
                                  (v.is_array() ? "value label (\"\")" : "variant name"));
    if (!seen.insert(label).second)
      throw std::invalid_argument(spec + ": axis '" + name + "' has the label '" + label +
                                  "' twice");
  }
  return axis;
}

// The slurm block's one-value options, by name (sbatch and setup are lists).
constexpr const char* kSlurmKeys =
    "time, mem, partition, account, qos, gres, constraint, sbatch, setup";
struct SlurmField {
  const char* name;
  std::string SlurmSettings::*field;
};
constexpr SlurmField kSlurmFields[] = {{"time", &SlurmSettings::time},
                                       {"mem", &SlurmSettings::mem},
                                       {"partition", &SlurmSettings::partition},
                                       {"account", &SlurmSettings::account},
                                       {"qos", &SlurmSettings::qos},
                                       {"gres", &SlurmSettings::gres},
                                       {"constraint", &SlurmSettings::constraint}};
const SlurmField* slurm_field(const std::string& key) {
  for (const SlurmField& f : kSlurmFields)
    if (key == f.name) return &f;
  return nullptr;
}

Json slurm_json(const SlurmSettings& s) {
  return {{"time", s.time},  {"mem", s.mem},   {"partition", s.partition},   {"account", s.account},
          {"qos", s.qos},    {"gres", s.gres}, {"constraint", s.constraint}, {"sbatch", s.sbatch},
          {"setup", s.setup}};
}

Json sweep_json(const Sweep& s) {
  Json runs = Json::array();
  for (const SweepRun& r : s.runs)
    runs.push_back({{"name", r.name}, {"labels", r.labels}, {"config", r.config}});
  return {{"name", s.name}, {"axes", s.axes}, {"runs", runs}, {"slurm", slurm_json(s.slurm)}};
}

fs::path run_dir(const Sweep& s, const SweepRun& r) {
  return fs::path(s.dir) / "runs" / r.name;
}

// The last non-empty line of a file ("" when there is none).
std::string last_line(const fs::path& path) {
  std::ifstream in(path);
  std::string line, last;
  while (std::getline(in, line)) {
    const size_t cr = line.find_last_of('\r');
    if (cr != std::string::npos) line = line.substr(cr + 1);
    if (!line.empty()) last = line;
  }
  return last;
}

// Iterations done (from metrics.csv) and the target (from config.json) of a run folder.
std::pair<int, int> progress_of(const fs::path& dir) {
  int target = 0, done = 0;
  std::ifstream in(dir / "config.json");
  if (in) target = Json::parse(in).value("num_iterations", 0);
  if (fs::exists(dir / "metrics.csv")) {
    const std::vector<Row> rows = read_metrics_csv((dir / "metrics.csv").string());
    if (!rows.empty() && rows.back().count("iteration")) done = int(rows.back().at("iteration"));
  }
  return {done, target};
}

bool is_done(const fs::path& dir) {
  const auto [done, target] = progress_of(dir);
  return fs::exists(dir / "metrics.csv") ? done >= target
                                         : target == 0 && fs::exists(dir / "checkpoint.bin");
}

// Runs a shell command, returning (exit status, what it printed on stdout).
std::pair<int, std::string> shell(const std::string& command) {
  std::string out;
  std::FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) return {-1, out};
  char buffer[4096];
  size_t n;
  while ((n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0) out.append(buffer, n);
  const int status = pclose(pipe);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

std::string quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

bool on_path(const std::string& program) {
  return shell("command -v " + program + " >/dev/null 2>&1").first == 0;
}

// The ocean binary the backends run: $OCEAN if set, else this program.
std::string ocean_binary() {
  if (const char* env = std::getenv("OCEAN"); env != nullptr && *env != '\0') return env;
  return fs::read_symlink("/proc/self/exe").string();
}

std::string duration(double seconds) {
  const long s = long(seconds + 0.5);
  char buf[32];
  if (s >= 3600)
    std::snprintf(buf, sizeof buf, "%ldh%02ldm", s / 3600, s / 60 % 60);
  else
    std::snprintf(buf, sizeof buf, "%ldm%02lds", s / 60, s % 60);
  return buf;
}

// ---- local backend ----

volatile std::sig_atomic_t g_stop = 0;
void on_signal(int) {
  g_stop = 1;
}

// Starts `ocean sweep run DIR` in its own process group (so a Ctrl-C reaches only the sweep,
// which then stops its runs itself), output appended to the run's stdout.log / stderr.log.
pid_t spawn_run(const std::string& binary, const fs::path& dir) {
  fs::remove(dir / "exit_code");
  const std::string out = (dir / "stdout.log").string(), err = (dir / "stderr.log").string();
  const std::string run = dir.string();
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error(std::string("fork failed: ") + std::strerror(errno));
  if (pid == 0) {
    setpgid(0, 0);
    std::signal(SIGINT, SIG_DFL);
    std::signal(SIGTERM, SIG_DFL);
    const int o = open(out.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
    const int e = open(err.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
    if (o < 0 || e < 0) _exit(127);
    dup2(o, 1);
    dup2(e, 2);
    execl(binary.c_str(), binary.c_str(), "sweep", "run", run.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  write_text(dir / "pid", std::to_string(pid) + "\n");
  return pid;
}

std::string exit_text(int status) {
  if (WIFEXITED(status)) return std::to_string(WEXITSTATUS(status));
  return "signal " + std::to_string(WTERMSIG(status));
}

// The CPU model and core count of this machine (from /proc/cpuinfo).
std::string machine() {
  std::ifstream in("/proc/cpuinfo");
  std::string model = "unknown CPU";
  for (std::string line; std::getline(in, line);)
    if (line.rfind("model name", 0) == 0) {
      model = line.substr(line.find(':') + 2);
      break;
    }
  return model + ", " + std::to_string(sysconf(_SC_NPROCESSORS_ONLN)) + " cores";
}

// Appends one line per local invocation to DIR/sweep_log.txt: when, where, how many at a time,
// what it did and its wall time (on a shared machine the wall time is inflated).
void log_invocation(const Sweep& sweep, int jobs, size_t finished, size_t failed, size_t skipped,
                    double seconds, bool interrupted) {
  char when[32];
  const std::time_t now = std::time(nullptr);
  std::strftime(when, sizeof when, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
  std::ostringstream line;
  line << when << "  local, --jobs " << jobs << ", " << machine() << ": " << finished
       << " runs finished here, " << failed << " failed, " << skipped << " already done; wall "
       << long(seconds + 0.5) << " s" << (interrupted ? " (interrupted)" : "") << "\n";
  const fs::path log = fs::path(sweep.dir) / "sweep_log.txt";
  write_text(log, read_text(log) + line.str());
}

int run_local(const Sweep& sweep, int jobs, std::ostream& progress) {
  const std::string binary = ocean_binary();
  std::vector<size_t> todo;
  size_t done = 0;
  for (size_t i = 0; i < sweep.runs.size(); ++i) {
    const fs::path dir = run_dir(sweep, sweep.runs[i]);
    if (is_done(dir)) {
      ++done;
    } else if (const long holder = folder_lock_holder(dir.string(), "run.lock"); holder != 0) {
      progress << sweep.runs[i].name << ": left to "
               << (holder > 0 ? "pid " + std::to_string(holder) : "another process")
               << ", which holds its run.lock" << std::endl;
    } else {
      todo.push_back(i);
    }
  }
  const size_t skipped = done;
  std::map<pid_t, size_t> running;
  size_t next = 0, failed = 0, finished_here = 0;
  double finished_seconds = 0;
  std::map<pid_t, std::chrono::steady_clock::time_point> started;
  auto line = [&] {
    std::string eta = "?";
    if (finished_here > 0) {
      const double per_run = finished_seconds / double(finished_here);
      const size_t left = todo.size() - next + running.size();
      eta = duration(per_run * double((left + size_t(jobs) - 1) / size_t(jobs)));
    } else if (todo.size() == next && running.empty()) {
      eta = "0m00s";
    }
    progress << "sweep " << sweep.name << ": " << done << "/" << sweep.runs.size() << " done, "
             << running.size() << " running, " << failed << " failed, ETA " << eta << std::endl;
  };
  if (skipped > 0) progress << "sweep " << sweep.name << ": " << skipped << " runs already done\n";

  struct sigaction sa {};
  sa.sa_handler = on_signal;  // no SA_RESTART: waitpid returns on Ctrl-C
  sigemptyset(&sa.sa_mask);
  struct sigaction old_int {
  }, old_term{};
  sigaction(SIGINT, &sa, &old_int);
  sigaction(SIGTERM, &sa, &old_term);
  g_stop = 0;
  const auto t0 = std::chrono::steady_clock::now();
  line();
  while (!g_stop && (next < todo.size() || !running.empty())) {
    while (!g_stop && running.size() < size_t(jobs) && next < todo.size()) {
      const size_t i = todo[next++];
      const pid_t pid = spawn_run(binary, run_dir(sweep, sweep.runs[i]));
      running[pid] = i;
      started[pid] = std::chrono::steady_clock::now();
      line();
    }
    int status = 0;
    const pid_t pid = waitpid(-1, &status, 0);
    if (pid < 0) continue;  // EINTR: the loop condition sees g_stop
    const auto it = running.find(pid);
    if (it == running.end()) continue;
    const SweepRun& run = sweep.runs[it->second];
    const fs::path dir = run_dir(sweep, run);
    fs::remove(dir / "pid");
    write_text(dir / "exit_code", exit_text(status) + "\n");
    if (WIFEXITED(status) && WEXITSTATUS(status) == 0) {
      ++done;
      ++finished_here;
      finished_seconds +=
          std::chrono::duration<double>(std::chrono::steady_clock::now() - started[pid]).count();
    } else {
      ++failed;
      progress << "sweep " << sweep.name << ": run " << run.name << " failed (exit "
               << exit_text(status) << "): " << last_line(dir / "stderr.log") << std::endl;
    }
    running.erase(it);
    line();
  }
  if (g_stop) {
    for (const auto& [pid, i] : running) kill(pid, SIGTERM);
    for (const auto& [pid, i] : running) {
      int status = 0;
      while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
      }
      fs::remove(run_dir(sweep, sweep.runs[i]) / "pid");
      write_text(run_dir(sweep, sweep.runs[i]) / "exit_code", "interrupted\n");
    }
    progress << "sweep " << sweep.name << ": stopped; " << done << "/" << sweep.runs.size()
             << " done, the others continue from their checkpoints when the sweep is started "
                "again"
             << std::endl;
  }
  sigaction(SIGINT, &old_int, nullptr);
  sigaction(SIGTERM, &old_term, nullptr);
  log_invocation(sweep, jobs, finished_here, failed, skipped,
                 std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(),
                 g_stop != 0);
  if (g_stop) return kInterrupted;
  return failed == 0 ? kOk : kRunError;
}

// ---- Slurm backend ----

// Submits array tasks `indices` of the sweep's script; records and returns the job id.
std::string submit(const Sweep& sweep, const std::vector<size_t>& indices) {
  std::string list;
  for (size_t i : indices) list.append(list.empty() ? "" : ",").append(std::to_string(i));
  for (size_t i : indices) fs::remove(run_dir(sweep, sweep.runs[i]) / "exit_code");
  const auto [rc, out] = shell("cd " + quote(sweep.dir) + " && OCEAN=" + quote(ocean_binary()) +
                               " sbatch --parsable --array=" + list + " sweep.sbatch 2>&1");
  const std::string trimmed = out.substr(0, out.find_last_not_of("\n") + 1);
  if (rc != 0) throw std::runtime_error("sbatch failed: " + trimmed);
  const std::string id = trimmed.substr(0, trimmed.find(';'));
  if (id.empty() || id.find_first_not_of("0123456789") != std::string::npos)
    throw std::runtime_error("sbatch printed no job id: " + trimmed);
  const fs::path jobs = fs::path(sweep.dir) / "slurm_jobs.txt";
  write_text(jobs, read_text(jobs) + id + " " + list + "\n");
  return id;
}

// Array task id ("JOB_INDEX") -> Slurm state, from squeue (and sacct when accounting is on).
std::map<std::string, std::string> queue_states(const Sweep& sweep,
                                                std::map<std::string, std::string>* finished) {
  std::map<std::string, std::string> states;
  std::string ids;
  std::ifstream in(fs::path(sweep.dir) / "slurm_jobs.txt");
  for (std::string id, list; in >> id >> list;) ids += (ids.empty() ? "" : ",") + id;
  if (ids.empty()) return states;
  if (on_path("squeue")) {
    std::istringstream lines(shell("squeue -h -r -j " + ids + " -o '%i %T' 2>/dev/null").second);
    for (std::string task, state; lines >> task >> state;) states[task] = state;
  }
  if (finished != nullptr && on_path("sacct")) {
    const auto [rc, out] = shell("sacct -n -P -X -j " + ids + " -o JobID,State 2>/dev/null");
    if (rc == 0) {
      std::istringstream lines(out);
      for (std::string l; std::getline(lines, l);) {
        const size_t bar = l.find('|');
        if (bar != std::string::npos) (*finished)[l.substr(0, bar)] = l.substr(bar + 1);
      }
    }
  }
  return states;
}

// Runs neither done nor pending nor running: what resubmit and a second `ocean sweep` submit.
std::vector<size_t> unfinished(const Sweep& sweep) {
  std::vector<size_t> out;
  const std::vector<RunStatus> status = sweep_status(sweep);
  for (size_t i = 0; i < status.size(); ++i)
    if (status[i].state != RunStatus::State::kDone && !status[i].active) out.push_back(i);
  return out;
}

int submit_unfinished(const Sweep& sweep) {
  const std::vector<size_t> todo = unfinished(sweep);
  if (todo.empty()) {
    std::printf("sweep %s: nothing to submit (every run is done or queued)\n", sweep.name.c_str());
    return kOk;
  }
  const std::string id = submit(sweep, todo);
  std::printf("sweep %s: submitted job %s (%zu of %zu runs); see `ocean sweep status %s`\n",
              sweep.name.c_str(), id.c_str(), todo.size(), sweep.runs.size(), sweep.dir.c_str());
  return kOk;
}

int print_status(const Sweep& sweep) {
  const std::vector<RunStatus> status = sweep_status(sweep);
  size_t width = 3;
  for (const SweepRun& r : sweep.runs) width = std::max(width, r.name.size());
  std::map<std::string, int> counts;
  std::printf("%-*s  %-8s  %-9s  %s\n", int(width), "run", "state", "iteration", "note");
  for (size_t i = 0; i < status.size(); ++i) {
    const RunStatus& s = status[i];
    const std::string it = std::to_string(s.iterations) + "/" + std::to_string(s.num_iterations);
    std::printf("%-*s  %-8s  %-9s  %s\n", int(width), sweep.runs[i].name.c_str(),
                state_name(s.state), it.c_str(), s.note.c_str());
    ++counts[state_name(s.state)];
  }
  std::printf("sweep %s: %d done, %d running, %d pending, %d failed (of %zu)\n", sweep.name.c_str(),
              counts["done"], counts["running"], counts["pending"], counts["failed"],
              sweep.runs.size());
  return kOk;
}

// One `ocean sweep SPEC` at a time on a sweep folder: a second one would start the runs the
// first is running (two writers on one run folder). The lock is held until this process and
// the runs it started have all exited (they inherit the descriptor), so a killed sweep whose
// runs still go on keeps it too.
void lock_sweep(const std::string& dir) {
  fs::create_directories(dir);
  FolderLock(dir, "sweep.lock", "another `ocean sweep` or the runs it started", true)
      .keep_until_exit();
}

// `ocean sweep run RUN_DIR`: skip a finished run, resume one with a checkpoint, else start it
// from its config.json (setting aside what a run without a checkpoint had logged).
int run_one(const std::string& dir) {
  if (!fs::exists(fs::path(dir) / "config.json"))
    throw std::invalid_argument(dir + ": no config.json (not a run folder of a sweep)");
  // The run's own lock, beside the sweep's (which this process inherits from a local sweep): a
  // Slurm task resubmitted while the first still runs is refused here.
  const RunLock lock(dir);
  if (is_done(dir)) {
    std::printf("%s: already done\n", dir.c_str());
    return kOk;
  }
  if (fs::exists(fs::path(dir) / "checkpoint.bin")) {
    std::unique_ptr<Trainer> t = Trainer::resume(dir);
    std::cerr << dir << ": resuming at iteration " << t->iteration() << std::endl;
    t->run(std::cerr);
  } else {
    // Logged iterations without a checkpoint (lost with the machine it ran on): the run starts
    // again from its config, and what it had logged is moved aside, not overwritten.
    const std::string aside = set_aside_run_files(dir);
    if (!aside.empty())
      std::cerr << dir << ": no checkpoint to continue from; its files are moved to " << aside
                << " and it starts again from iteration 1" << std::endl;
    Config c = load_config((fs::path(dir) / "config.json").string());
    c.run_dir = dir;
    validate(c);
    Trainer t(c);
    t.run(std::cerr);
  }
  const auto [done, target] = progress_of(dir);
  std::printf("%s: done, %d of %d iterations\n", dir.c_str(), done, target);
  return kOk;
}

int guarded(const std::function<int()>& body) {
  try {
    return body();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ocean sweep: %s\n", e.what());
    return kRunError;
  }
}

}  // namespace

const char* state_name(RunStatus::State state) {
  switch (state) {
    case RunStatus::State::kPending:
      return "pending";
    case RunStatus::State::kRunning:
      return "running";
    case RunStatus::State::kDone:
      return "done";
    case RunStatus::State::kFailed:
      return "failed";
  }
  return "?";
}

namespace {

Sweep load_spec(const std::string& path, const std::string& dir_override);

}  // namespace

Sweep load_sweep_spec(const std::string& path, const std::string& dir_override) {
  try {
    return load_spec(path, dir_override);
  } catch (const nlohmann::json::exception& e) {  // a value of the wrong type anywhere in it
    throw std::invalid_argument(path + ": " + e.what());
  }
}

namespace {

// The product of the axes' sizes, refused past kMaxSweepRuns before anything is expanded.
void refuse_too_many_runs(const std::string& path, const std::vector<Axis>& axes) {
  uint64_t count = 1;
  bool overflow = false;
  std::string sizes;
  for (const Axis& axis : axes) {
    const uint64_t n = axis.values.size();
    overflow = overflow || count > UINT64_MAX / n;
    count *= n;
    sizes += (sizes.empty() ? "" : " x ") + std::to_string(n) + " " + axis.name;
  }
  if (overflow || count > kMaxSweepRuns)
    throw std::invalid_argument(
        path + ": " + (overflow ? "more than 2^64" : std::to_string(count)) + " runs (" + sizes +
        "), more than the limit of " + std::to_string(kMaxSweepRuns) +
        " runs per sweep; split it into smaller sweeps");
}

Sweep load_spec(const std::string& path, const std::string& dir_override) {
  std::ifstream in = open_input(path, "a sweep spec");
  OrderedJson spec;
  try {
    spec = parse_json_strict<OrderedJson>(in, path);
  } catch (const OrderedJson::exception& e) {  // parse_error, or out_of_range for 1e999
    throw std::invalid_argument(path + ": invalid JSON: " + e.what());
  }
  if (!spec.is_object()) throw std::invalid_argument(path + ": a sweep spec is a JSON object");
  const std::set<std::string> known = {"preset", "dir",  "name", "overrides",
                                       "axes",   "runs", "slurm"};
  for (const auto& [key, v] : spec.items())
    if (!known.count(key))
      throw std::invalid_argument(path + ": unknown sweep key '" + key +
                                  "' (known: preset, dir, name, overrides, axes, runs, slurm)");
  const fs::path here = fs::path(path).parent_path();
  for (const char* key : {"preset", "dir"})
    if (!spec.contains(key) || !spec[key].is_string())
      throw std::invalid_argument(path + ": '" + key + "' must name a " +
                                  (std::string(key) == "dir" ? "folder" : "config file"));
  Sweep sweep;
  sweep.dir = dir_override.empty()
                  ? (here / spec["dir"].get<std::string>()).lexically_normal().string()
                  : dir_override;
  if (spec.contains("name") && !spec["name"].is_string())
    throw std::invalid_argument(path + ": 'name' must be a string");
  sweep.name = spec.value("name", fs::path(sweep.dir).filename().string());
  if (sweep.name.empty())
    throw std::invalid_argument(path + ": 'name' is empty (it names the sweep's Slurm job)");
  if (spec.contains("slurm")) {
    if (!spec["slurm"].is_object())
      throw std::invalid_argument(path + ": 'slurm' must be an object");
    for (const auto& [key, v] : spec["slurm"].items()) {
      if (key == "sbatch" || key == "setup") {
        std::vector<std::string>& lines = key == "sbatch" ? sweep.slurm.sbatch : sweep.slurm.setup;
        if (!v.is_array())
          throw std::invalid_argument(path + ": slurm key '" + key + "' must be a list of strings");
        for (const auto& line : v) {
          if (!line.is_string() ||
              line.get<std::string>().find_first_of("\n\r") != std::string::npos)
            throw std::invalid_argument(path + ": slurm key '" + key +
                                        "': each entry is one line of text: " + line.dump());
          if (key == "sbatch" && line.get<std::string>().rfind("--", 0) != 0)
            throw std::invalid_argument(path +
                                        ": slurm key 'sbatch': an entry is an option like "
                                        "\"--exclusive\" or \"--nice=10\", not " +
                                        line.dump());
          lines.push_back(line.get<std::string>());
        }
        continue;
      }
      const SlurmField* field = slurm_field(key);
      if (field == nullptr)
        throw std::invalid_argument(path + ": unknown slurm key '" + key +
                                    "' (known: " + kSlurmKeys + ")");
      if (!v.is_string() || v.get<std::string>().find_first_of("\n\r ") != std::string::npos)
        throw std::invalid_argument(path + ": slurm key '" + key +
                                    "' must be a string without spaces or line breaks");
      sweep.slurm.*(field->field) = v.get<std::string>();
    }
  }
  const Json overrides =
      spec.contains("overrides") ? Json::parse(spec["overrides"].dump()) : Json::object();
  if (!overrides.is_object())
    throw std::invalid_argument(path + ": 'overrides' must be an object of config keys");
  if (overrides.contains("run_dir"))
    throw std::invalid_argument(path + ": overrides: 'run_dir' is the sweep's own (" +
                                "SWEEP_DIR/runs/NAME); move the sweep with 'dir' or --dir");
  Config base = load_config((here / spec["preset"].get<std::string>()).string());
  try {
    apply_json(base, overrides);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(path + ": overrides: " + e.what());
  }

  std::vector<Axis> axes;
  if (spec.contains("axes")) {
    if (!spec["axes"].is_object()) throw std::invalid_argument(path + ": 'axes' must be an object");
    for (const auto& [name, v] : spec["axes"].items()) {
      if (name == "run_dir")
        throw std::invalid_argument(path + ": axis 'run_dir': run_dir is the sweep's own (" +
                                    "SWEEP_DIR/runs/NAME), not an axis");
      axes.push_back(parse_axis(path, name, v));
      sweep.axes.push_back(name);
    }
  }
  std::vector<std::vector<size_t>> points(1);  // one value index per axis
  if (!spec.contains("runs")) {
    // Every point of the product, the first axis outermost; counted before it is expanded.
    refuse_too_many_runs(path, axes);
    for (const Axis& axis : axes) {
      std::vector<std::vector<size_t>> longer;
      for (const auto& p : points)
        for (size_t v = 0; v < axis.values.size(); ++v) {
          longer.push_back(p);
          longer.back().push_back(v);
        }
      points = std::move(longer);
    }
  } else {  // an explicit list of points, by label
    if (!spec["runs"].is_array() || spec["runs"].empty())
      throw std::invalid_argument(path + ": 'runs' must be a non-empty list of {axis: label}");
    if (spec["runs"].size() > kMaxSweepRuns)
      throw std::invalid_argument(path + ": 'runs' lists " + std::to_string(spec["runs"].size()) +
                                  " runs, more than the limit of " + std::to_string(kMaxSweepRuns) +
                                  " runs per sweep; split it into smaller sweeps");
    std::vector<std::vector<size_t>> picked;
    for (const auto& point : spec["runs"]) {
      if (!point.is_object() || point.size() != axes.size())
        throw std::invalid_argument(
            path + ": each entry of 'runs' names a label of every axis: " + point.dump());
      std::vector<size_t> p;
      for (const Axis& axis : axes) {
        if (!point.contains(axis.name))
          throw std::invalid_argument(path + ": an entry of 'runs' lacks axis '" + axis.name +
                                      "': " + point.dump());
        const std::string label = label_of(Json::parse(point[axis.name].dump()));
        size_t v = 0;
        while (v < axis.values.size() && axis.values[v].first != label) ++v;
        if (v == axis.values.size())
          throw std::invalid_argument(path + ": axis '" + axis.name + "' has no value '" + label +
                                      "'");
        p.push_back(v);
      }
      picked.push_back(p);
    }
    points = std::move(picked);
  }
  std::set<std::string> names;
  for (const auto& p : points) {
    SweepRun run;
    Config c = base;
    for (size_t a = 0; a < axes.size(); ++a) {
      const auto& [label, keys] = axes[a].values[p[a]];
      run.name += (run.name.empty() ? "" : "_") + axes[a].name + "-" + label;
      run.labels[axes[a].name] = label;
      try {
        apply_json(c, keys);
      } catch (const std::invalid_argument& e) {
        throw std::invalid_argument(path + ": axis '" + axes[a].name + "' value '" + label +
                                    "': " + e.what());
      }
    }
    if (run.name.empty()) run.name = "run";
    if (!names.insert(run.name).second)
      throw std::invalid_argument(path + ": two runs are named '" + run.name + "'");
    c.run_dir = "runs/" + run.name;
    try {  // all that the run's Trainer would check, before any folder is written
      check_run_config(c);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(path + ": run " + run.name + ": " + e.what());
    }
    run.config = to_json(c);
    sweep.runs.push_back(std::move(run));
  }
  return sweep;
}

}  // namespace

Sweep open_sweep(const std::string& dir) {
  const fs::path file = fs::path(dir) / "sweep.json";
  if (!fs::exists(file)) throw std::invalid_argument(dir + ": not a sweep folder (no sweep.json)");
  std::ifstream in = open_input(file.string(), "a sweep file");
  Json j;
  try {
    j = parse_json_strict<Json>(in, file.string());
  } catch (const Json::exception& e) {  // parse_error, or out_of_range for 1e999
    throw std::invalid_argument(file.string() + ": invalid JSON: " + e.what());
  }
  // What `ocean sweep SPEC` writes; anything else is named, not reported as a JSON exception.
  auto bad = [&](const std::string& what) {
    throw std::invalid_argument(file.string() + ": not a sweep file written by `ocean sweep` (" +
                                what + ")");
  };
  auto string_at = [&](const Json& o, const char* key, const std::string& where) {
    if (!o.is_object() || !o.contains(key) || !o[key].is_string())
      bad(where + "'" + key + "' is missing or not a string");
    return o[key].get<std::string>();
  };
  Sweep s;
  s.dir = dir;
  s.name = string_at(j, "name", "");
  if (!j.contains("axes") || !j["axes"].is_array()) bad("'axes' is missing or not a list");
  for (const Json& a : j["axes"]) {
    if (!a.is_string()) bad("an entry of 'axes' is not a string");
    s.axes.push_back(a.get<std::string>());
  }
  if (!j.contains("runs") || !j["runs"].is_array()) bad("'runs' is missing or not a list");
  for (const Json& r : j["runs"]) {
    const std::string where = "a run's ";
    const std::string name = string_at(r, "name", where);
    if (!r.contains("labels") || !r["labels"].is_object())
      bad("run " + name + ": 'labels' is missing or not an object");
    if (!r.contains("config") || !r["config"].is_object())
      bad("run " + name + ": 'config' is missing or not an object");
    s.runs.push_back({name, r["labels"], r["config"]});
  }
  if (!j.contains("slurm")) bad("'slurm' is missing");
  s.slurm.time = string_at(j["slurm"], "time", "slurm ");
  s.slurm.mem = string_at(j["slurm"], "mem", "slurm ");
  s.slurm.partition = string_at(j["slurm"], "partition", "slurm ");
  // Written since the cluster options came; a sweep.json from before has none of them.
  for (const char* key : {"account", "qos", "gres", "constraint"})
    if (j["slurm"].contains(key))
      s.slurm.*(slurm_field(key)->field) = string_at(j["slurm"], key, "slurm ");
  for (const char* key : {"sbatch", "setup"}) {
    if (!j["slurm"].contains(key)) continue;
    if (!j["slurm"][key].is_array()) bad(std::string("slurm '") + key + "' is not a list");
    for (const Json& line : j["slurm"][key]) {
      if (!line.is_string()) bad(std::string("an entry of slurm '") + key + "' is not a string");
      (std::string(key) == "sbatch" ? s.slurm.sbatch : s.slurm.setup).push_back(line);
    }
  }
  return s;
}

namespace {

// A config as the trainer sees it: keys it lacks (written before they existed) take their
// defaults, and run_dir, which only says where the run lives, is left out.
Json effective(const Json& config) {
  Config c;
  apply_json(c, config);
  Json j = to_json(c);
  j.erase("run_dir");
  return j;
}

}  // namespace

void prepare_sweep(const Sweep& sweep) {
  const fs::path file = fs::path(sweep.dir) / "sweep.json";
  const Json j = sweep_json(sweep);
  if (fs::exists(file)) {
    // The same runs (names and configs) in any order, or more of them (seeds added, say): the
    // order is not part of a sweep. num_iterations may change: raising it extends the sweep's
    // runs from their checkpoints.
    auto by_name = [](const Sweep& s) {
      std::map<std::string, Json> runs;
      for (const SweepRun& r : s.runs) {
        runs[r.name] = effective(r.config);
        runs[r.name].erase("num_iterations");
      }
      return runs;
    };
    const auto now = by_name(sweep);
    for (const auto& [name, config] : by_name(open_sweep(sweep.dir))) {
      const auto it = now.find(name);
      if (it == now.end() || it->second != config)
        throw std::invalid_argument(
            sweep.dir + " holds a different sweep (its run " + name +
            (it == now.end() ? " is not in the spec" : " has another config") +
            "; a spec may only add runs); use another --dir");
    }
    for (const SweepRun& r : sweep.runs) {
      const fs::path dir = run_dir(sweep, r);
      const auto [done, target] = progress_of(dir);
      const int wanted = r.config.value("num_iterations", 0);
      if (done > wanted)
        throw std::invalid_argument(dir.string() + " has done " + std::to_string(done) +
                                    " iterations, more than the spec's num_iterations " +
                                    std::to_string(wanted));
      if (wanted != target && fs::exists(dir / "config.json")) {  // extends or shortens it
        Json config = Json::parse(read_text(dir / "config.json"));
        config["num_iterations"] = wanted;
        write_text(dir / "config.json", config.dump(2) + "\n");
      }
    }
  }
  fs::create_directories(fs::path(sweep.dir) / "slurm");
  write_text(file, j.dump(2) + "\n");
  for (const SweepRun& r : sweep.runs) {
    const fs::path dir = run_dir(sweep, r);
    fs::create_directories(dir);
    if (fs::exists(dir / "config.json")) {  // a run folder of this sweep, or an error
      if (effective(Json::parse(read_text(dir / "config.json"))) != effective(r.config))
        throw std::invalid_argument((dir / "config.json").string() +
                                    " differs from the sweep's config of run " + r.name);
    } else {
      write_text(dir / "config.json", r.config.dump(2) + "\n");
    }
  }
  write_text(fs::path(sweep.dir) / "sweep.sbatch", slurm_script(sweep));
}

std::vector<RunStatus> sweep_status(const Sweep& sweep) {
  std::map<std::string, std::string> finished;
  const std::map<std::string, std::string> queue = queue_states(sweep, &finished);
  std::vector<RunStatus> out;
  for (size_t i = 0; i < sweep.runs.size(); ++i) {
    const fs::path dir = run_dir(sweep, sweep.runs[i]);
    RunStatus s;
    std::tie(s.iterations, s.num_iterations) = progress_of(dir);
    for (const auto& [task, state] : queue) {
      if (task.substr(task.find('_') + 1) != std::to_string(i)) continue;
      s.note = "job " + task;
      s.active = true;
      s.state = state == "PENDING" ? RunStatus::State::kPending : RunStatus::State::kRunning;
    }
    if (is_done(dir)) {
      s.state = RunStatus::State::kDone;
      s.note.clear();
    } else if (s.note.empty()) {
      std::ifstream pid_file(dir / "pid");
      pid_t pid = 0;
      if (const long holder = folder_lock_holder(dir.string(), "run.lock"); holder != 0) {
        // a run started by `ocean sweep run` (a Slurm task, another shell) or `ocean resume`
        s.state = RunStatus::State::kRunning;
        s.active = true;
        s.note = holder > 0 ? "pid " + std::to_string(holder) + " holds its run.lock"
                            : "its run.lock is held";
      } else if (pid_file >> pid && pid > 0 && kill(pid, 0) == 0) {
        s.state = RunStatus::State::kRunning;
        s.active = true;
        s.note = "pid " + std::to_string(pid);
      } else if (fs::exists(dir / "stderr.log")) {
        std::ifstream code(dir / "exit_code");
        std::string status;
        std::getline(code, status);
        if (status == "interrupted" ||  // a local sweep stopped by Ctrl-C: resumes next time
            (status == "0" && fs::exists(dir / "checkpoint.bin"))) {  // num_iterations raised
          const int at = checkpoint_iteration((dir / "checkpoint.bin").string());
          const std::string from =
              at < 0 ? "starts again (no checkpoint yet)"
                     : "continues from its checkpoint of iteration " + std::to_string(at) +
                           (at < s.iterations ? " (the iterations after it are redone)" : "");
          s.note = status == "0"
                       ? "finished at " + std::to_string(s.iterations) + " iterations; " + from
                       : "interrupted; " + from;
          out.push_back(s);
          continue;
        }
        s.state = RunStatus::State::kFailed;
        s.note = status.empty() ? "killed" : "exit " + status;
        for (const auto& [task, state] : finished)
          if (task.substr(task.find('_') + 1) == std::to_string(i)) s.note += ", slurm " + state;
        s.note += ": " + last_line(dir / "stderr.log");
      }
    }
    out.push_back(s);
  }
  return out;
}

std::string slurm_script(const Sweep& sweep) {
  int threads = 1;
  for (const SweepRun& r : sweep.runs) threads = std::max(threads, r.config.value("threads", 1));
  std::ostringstream s;
  s << "#!/bin/bash\n"
    << "# Sweep " << sweep.name
    << ": array task i runs runs[i] with `ocean sweep run`, which skips a\n"
    << "# finished run and resumes a killed one from its checkpoint. Written by `ocean sweep SPEC\n"
    << "# --backend slurm`, which submits it from this folder; by hand (e.g. on a cluster):\n"
    << "#   cd THIS_FOLDER && OCEAN=path/to/ocean sbatch --array=0-" << sweep.runs.size() - 1
    << " sweep.sbatch\n"
    << "# OCEAN names the ocean binary (default: ocean on PATH). Each run's output goes to\n"
    << "# runs/NAME/stdout.log and stderr.log, Slurm's own messages to slurm/JOB_TASK.out.\n"
    << "#SBATCH --job-name=" << sweep.name << "\n"
    << "#SBATCH --cpus-per-task=" << threads << "\n"
    << "#SBATCH --time=" << sweep.slurm.time << "\n"
    << "#SBATCH --mem=" << sweep.slurm.mem << "\n"
    << "#SBATCH --output=slurm/%A_%a.out\n";
  for (const char* key : {"partition", "account", "qos", "gres", "constraint"}) {
    const std::string& v = sweep.slurm.*(slurm_field(key)->field);
    if (!v.empty()) s << "#SBATCH --" << key << "=" << v << "\n";
  }
  for (const std::string& line : sweep.slurm.sbatch) s << "#SBATCH " << line << "\n";
  if (!sweep.slurm.setup.empty()) {
    s << "# The spec's setup lines (slurm.setup), run before each run; one that fails ends it.\n";
    for (size_t i = 0; i < sweep.slurm.setup.size(); ++i)
      s << sweep.slurm.setup[i] << " || { echo \"sweep.sbatch: setup line " << i + 1
        << " failed\" >&2; exit 1; }\n";
  }
  s << "runs=(";
  for (const SweepRun& r : sweep.runs) s << "\n  " << r.name;
  s << "\n)\n"
    << "run=runs/${runs[$SLURM_ARRAY_TASK_ID]}\n"
    << "rm -f \"$run/exit_code\"\n"
    << "\"${OCEAN:-ocean}\" sweep run \"$run\" >>\"$run/stdout.log\" 2>>\"$run/stderr.log\"\n"
    << "rc=$?\n"
    << "echo \"$rc\" >\"$run/exit_code\"\n"
    << "exit \"$rc\"\n";
  return s.str();
}

int sweep_command(std::span<char*> args) {
  if (args.empty() || std::string_view(args[0]) == "--help") {
    std::fputs(kUsage, args.empty() ? stderr : stdout);
    return args.empty() ? kUsageError : kOk;
  }
  const std::string_view what = args[0];
  if (what == "status" || what == "resubmit" || what == "run") {
    if (args.size() != 2) {
      std::fputs(kUsage, stderr);
      return kUsageError;
    }
    const std::string dir = args[1];
    if (what == "run") return guarded([&] { return run_one(dir); });
    if (what == "status") return guarded([&] { return print_status(open_sweep(dir)); });
    return guarded([&] { return submit_unfinished(open_sweep(dir)); });
  }
  std::string backend = "local", dir;
  int jobs = 1;
  bool prepare_only = false;
  for (size_t i = 1; i < args.size(); ++i) {
    const std::string_view flag = args[i];
    if (flag == "--prepare") {
      prepare_only = true;
      continue;
    }
    if (i + 1 >= args.size() || (flag != "--backend" && flag != "--jobs" && flag != "--dir")) {
      std::fprintf(stderr, "ocean sweep: unknown or incomplete flag '%s'\n%s", args[i], kUsage);
      return kUsageError;
    }
    const std::string value = args[++i];
    if (flag == "--backend") backend = value;
    if (flag == "--dir") dir = value;
    if (flag == "--jobs") jobs = std::atoi(value.c_str());
  }
  if ((backend != "local" && backend != "slurm") || jobs < 1) {
    std::fprintf(stderr, "ocean sweep: --backend is local or slurm, --jobs a positive number\n");
    return kUsageError;
  }
  return guarded([&] {
    const Sweep sweep = load_sweep_spec(args[0], dir);
    lock_sweep(sweep.dir);
    prepare_sweep(sweep);
    std::fprintf(stderr, "sweep %s: %zu runs in %s\n", sweep.name.c_str(), sweep.runs.size(),
                 sweep.dir.c_str());
    if (prepare_only) {
      std::fprintf(stderr,
                   "prepared, nothing started: ocean sweep %s runs them here (or --backend "
                   "slurm), ocean sweep run RUN_DIR one of them\n",
                   args[0]);
      return kOk;
    }
    if (backend == "slurm") return submit_unfinished(sweep);
    return run_local(sweep, jobs, std::cerr);
  });
}

}  // namespace ocean::bench
