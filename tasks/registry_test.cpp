#include "tasks/registry.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <new>
#include <stdexcept>

#include "tasks/check_env.h"

// Counts the heap allocations of this program, for the test that steps allocate nothing.
std::atomic<long> allocations{0};

void* operator new(std::size_t size) {
  ++allocations;
  if (void* p = std::malloc(size ? size : 1)) return p;
  throw std::bad_alloc();
}
// Not inlined: GCC would otherwise see free() of a pointer from operator new at its call sites.
[[gnu::noinline]] void operator delete(void* p) noexcept {
  std::free(p);
}
[[gnu::noinline]] void operator delete(void* p, std::size_t) noexcept {
  std::free(p);
}

namespace ocean::tasks {
namespace {

bool is_humanoid(const std::string& name) {
  return name.rfind("humanoid", 0) == 0;
}

TEST(Registry, ListsTheSuite) {
  const std::vector<std::string> names = family_names();
  for (const char* name :
       {"point-robot", "point-robot-dirichlet", "cheetah-dir", "cheetah-vel", "cheetah-fwd-back",
        "cheetah-multi-vel", "cheetah-multi-direc", "cheetah-multi-direc-complex"}) {
    EXPECT_NE(std::find(names.begin(), names.end(), name), names.end()) << name;
  }
#ifdef OCEAN_TASKS_WITH_HUMANOID
  for (const char* name : {"humanoid-dir", "humanoid-multi-direc", "humanoid-multi-goal"}) {
    EXPECT_NE(std::find(names.begin(), names.end(), name), names.end()) << name;
  }
#endif
}

// The env checker on a train and a test task of every registered family; the humanoid, the slow
// one, runs 12 steps per episode and a time limit of 12 (with a smaller jitter to match).
TEST(Registry, EveryTaskPassesTheEnvChecker) {
  for (const std::string& name : family_names()) {
    SCOPED_TRACE(name);
    const nlohmann::json params =
        is_humanoid(name) ? nlohmann::json{{"max_steps", 12}, {"jitter", 1}} : nlohmann::json{};
    const auto family = make_family(name, params);
    const TaskSet set = family->sample_tasks(3);
    ASSERT_FALSE(set.train.empty());
    ASSERT_FALSE(set.test.empty());
    check_env(*family, set.train.front());
    check_env(*family, set.test.back(), {7, 0});
  }
}

// Env::step allocates nothing, once the physics' pools have grown (Bullet's contact pools: a few
// warm-up steps).
TEST(Registry, StepsAllocateNothing) {
  for (const std::string& name : family_names()) {
    SCOPED_TRACE(name);
    const auto family = make_family(name);
    auto env = family->make_env(family->sample_tasks(0).train[0]);
    std::vector<float> obs(env->obs_dim()), action(env->act_dim(), 0.3f);
    env->reset(0, obs.data());
    for (int t = 0; t < 5; ++t) env->step(action.data(), obs.data());
    const long before = allocations;
    for (int t = 0; t < 10; ++t) {
      const StepResult r = env->step(action.data(), obs.data());
      if (r.terminated || r.truncated) break;
    }
    EXPECT_EQ(allocations - before, 0);
  }
}

TEST(Registry, ReferenceScheduleOptionPassesTheChecker) {
  const auto family = make_family("cheetah-multi-vel", {{"schedule_restarts_each_episode", false}});
  check_env(*family, family->sample_tasks(0).train[0], {1, 250});
}

TEST(Registry, UnknownNamesAndParametersAreNamed) {
  try {
    make_family("cheetah-flip");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("cheetah-flip"), std::string::npos);
  }
  try {
    make_family("cheetah-multi-vel", {{"hihg", 3}});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("hihg"), std::string::npos);
  }
  EXPECT_THROW(make_family("cheetah-multi-vel", {{"high", -5}}), std::invalid_argument);
  EXPECT_THROW(make_family("point-robot", {{"sparse", "yes"}}), std::invalid_argument);
  EXPECT_THROW(make_family("cheetah-dir", {{"train_tasks", 5}}), std::invalid_argument);
}

TEST(Registry, TaskSetsRoundTripThroughJson) {
  const auto family = make_family("cheetah-multi-direc-complex", {{"stages", 2}});
  const TaskSet set = family->sample_tasks(5);
  const TaskSet back = nlohmann::json::parse(nlohmann::json(set).dump()).get<TaskSet>();
  EXPECT_EQ(back, set);
  auto env = make_env(back.test[0]);
  EXPECT_EQ(env->task(), set.test[0]);
  EXPECT_EQ(make_family(back.test[0].family, back.test[0].params)->params(), family->params());
}

TEST(Registry, TaskTable) {
  const nlohmann::json table = task_table();
  ASSERT_EQ(table.size(), family_names().size());
  for (const auto& row : table) {
    if (row["name"] == "cheetah-multi-vel") {
      EXPECT_EQ(row["obs_dim"], 20);
      EXPECT_EQ(row["act_dim"], 6);
      EXPECT_EQ(row["max_steps"], 500);
      EXPECT_EQ(row["stages"], 3);
      EXPECT_EQ(row["train_tasks"], 50);
      EXPECT_EQ(row["test_tasks"], 10);
    }
    if (row["name"] == "point-robot") {
      EXPECT_EQ(row["max_steps"], 20);
    }
  }
  const std::string text = format_task_table();
  EXPECT_NE(text.find("cheetah-multi-direc-complex"), std::string::npos);
  // A line per family and one of its parameters with their defaults.
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 2 * static_cast<long>(table.size()) + 1);
  EXPECT_NE(text.find("train_tasks=50"), std::string::npos) << text;
  EXPECT_NE(text.find("jitter=25.0"), std::string::npos) << text;
  EXPECT_NE(text.find("switch_times=\"per-task\"|\"per-episode\""), std::string::npos) << text;
  // The keys recorded only when given, with their values (the default first), per family.
  for (const auto& row : table) {
    const nlohmann::json& choices = row["choices"];
    EXPECT_EQ(choices.contains("switch_times"), row["params"].contains("jitter")) << row["name"];
    const std::string name = row["name"];
    if (name.rfind("cheetah-", 0) == 0)
      EXPECT_EQ(choices["physics"], nlohmann::json({"box2d", "mujoco"})) << name;
    else if (name.rfind("humanoid-", 0) == 0)
      EXPECT_EQ(choices["physics"], nlohmann::json({"bullet", "mujoco"})) << name;
    else
      EXPECT_FALSE(choices.contains("physics")) << name;
  }
  EXPECT_NE(text.find("physics=\"box2d\"|\"mujoco\""), std::string::npos) << text;
  EXPECT_NE(text.find("physics=\"bullet\"|\"mujoco\""), std::string::npos) << text;
}

}  // namespace
}  // namespace ocean::tasks
