// ocean: the project's command-line program. `ocean COMMAND ARGS...`; each command is one entry of
// kCommands (name, usage, one-line help, function), so adding a command is adding a row.
#include <cstdio>
#include <functional>
#include <nlohmann/json.hpp>
#include <span>
#include <string>
#include <string_view>

#include "sim/half_cheetah.h"
#include "sim/point_robot.h"

namespace {

// Exit codes: success, and a usage error (unknown command, robot or wrong arguments).
constexpr int kOk = 0;
constexpr int kUsageError = 2;

// A robot the program can describe: its name and its model description as JSON.
struct Robot {
  std::string_view name;
  std::function<nlohmann::json()> describe;
};

const Robot kRobots[] = {
    {"point-robot", [] { return ocean::sim::describe(ocean::sim::PointRobotModel{}); }},
    {"half-cheetah", [] { return ocean::sim::describe(ocean::sim::make_cheetah_model()); }},
};

std::string robot_names() {
  std::string names;
  for (const Robot& robot : kRobots) names += (names.empty() ? "" : ", ") + std::string(robot.name);
  return names;
}

// ocean describe ROBOT: prints the robot's model description (JSON) on stdout.
int describe_command(std::span<char*> args) {
  if (args.size() != 1) {
    std::fprintf(stderr, "ocean describe: expected one robot (%s)\n", robot_names().c_str());
    return kUsageError;
  }
  for (const Robot& robot : kRobots) {
    if (robot.name == args[0]) {
      std::printf("%s\n", robot.describe().dump(2).c_str());
      return kOk;
    }
  }
  std::fprintf(stderr, "ocean describe: unknown robot '%s' (known: %s)\n", args[0],
               robot_names().c_str());
  return kUsageError;
}

// A subcommand: its name, its arguments, what it does, and the function that runs it.
struct Command {
  std::string_view name;
  std::string_view usage;
  std::string_view help;
  int (*run)(std::span<char*> args);
};

const Command kCommands[] = {
    {"describe", "ROBOT", "print a robot's model description as JSON", describe_command},
};

void print_usage(std::FILE* out) {
  std::fprintf(out, "usage: ocean COMMAND [ARGS...]\ncommands:\n");
  for (const Command& command : kCommands) {
    std::fprintf(out, "  %.*s %.*s\n      %.*s\n", static_cast<int>(command.name.size()),
                 command.name.data(), static_cast<int>(command.usage.size()), command.usage.data(),
                 static_cast<int>(command.help.size()), command.help.data());
  }
}

}  // namespace

int main(int argc, char** argv) {
  const std::span<char*> args(argv + 1, argc - 1);
  if (args.empty() || std::string_view(args[0]) == "--help" || std::string_view(args[0]) == "-h") {
    print_usage(args.empty() ? stderr : stdout);
    return args.empty() ? kUsageError : kOk;
  }
  for (const Command& command : kCommands) {
    if (command.name == args[0]) return command.run(args.subspan(1));
  }
  std::fprintf(stderr, "ocean: unknown command '%s' (try ocean --help)\n", args[0]);
  return kUsageError;
}
