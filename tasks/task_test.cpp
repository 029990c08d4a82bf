#include "tasks/task.h"

#include <gtest/gtest.h>

#include <stdexcept>

namespace ocean::tasks {
namespace {

Task three_stage() {
  return {"fam", {{"a", 1}}, {{1.0}, {2.0}, {3.0}}, {166, 333}};
}

TEST(Task, StageIsTheNumberOfSwitchStepsAtOrBeforeT) {
  const Task task = three_stage();
  EXPECT_EQ(stage_at(task, 0), 0);
  EXPECT_EQ(stage_at(task, 165), 0);
  EXPECT_EQ(stage_at(task, 166), 1);
  EXPECT_EQ(stage_at(task, 332), 1);
  EXPECT_EQ(stage_at(task, 333), 2);
  EXPECT_EQ(stage_at(task, 100000), 2);
  EXPECT_EQ(stage_at(Task{"fam", {}, {{1.0}}, {}}, 7), 0);
}

TEST(Task, ValidateRejectsMalformedTasks) {
  EXPECT_NO_THROW(validate(three_stage(), 1));
  EXPECT_THROW(validate(three_stage(), 2), std::invalid_argument);
  Task t = three_stage();
  t.switch_steps = {333, 166};
  EXPECT_THROW(validate(t, 1), std::invalid_argument);
  t.switch_steps = {0, 5};
  EXPECT_THROW(validate(t, 1), std::invalid_argument);
  t.switch_steps = {5};
  EXPECT_THROW(validate(t, 1), std::invalid_argument);
  t = three_stage();
  t.goals[1][0] = std::nan("");
  EXPECT_THROW(validate(t, 1), std::invalid_argument);
  try {
    validate(Task{"my-family", {}, {}, {}}, 1);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("my-family"), std::string::npos);
  }
}

TEST(Task, JsonRoundTrip) {
  const TaskSet set{{three_stage()},
                    {three_stage(), Task{"fam", nlohmann::json::object(), {{-1.0}}, {}}}};
  const nlohmann::json j = set;
  EXPECT_EQ(j["train"][0]["switch_steps"], nlohmann::json({166, 333}));
  EXPECT_EQ(j.get<TaskSet>(), set);
  EXPECT_EQ(nlohmann::json::parse(j.dump()).get<TaskSet>(), set);
}

TEST(Task, FromJsonNamesUnknownAndMissingKeys) {
  nlohmann::json j = three_stage();
  j["extra"] = 1;
  try {
    j.get<Task>();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("extra"), std::string::npos);
  }
  j = three_stage();
  j.erase("goals");
  EXPECT_THROW(j.get<Task>(), std::invalid_argument);
  j = three_stage();
  j["goals"] = "no";
  EXPECT_THROW(j.get<Task>(), std::invalid_argument);
  // A switch step must be an int: a float (fuzz_tasks found 1.75e38, whose cast to int is
  // undefined) or an integer past int is an error naming it.
  for (const char* step : {"1.75552e+38", "5.5", "18446744073709551615", "-9223372036854775808"}) {
    j = three_stage();
    j["switch_steps"][0] = nlohmann::json::parse(step);
    try {
      j.get<Task>();
      FAIL() << step;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("\"switch_steps\" must be integers"), std::string::npos)
          << e.what();
    }
  }
}

}  // namespace
}  // namespace ocean::tasks
