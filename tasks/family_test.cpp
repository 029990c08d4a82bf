#include "tasks/family.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

namespace ocean::tasks {
namespace {

// Expects `f` to throw std::invalid_argument whose message contains every word in `words`.
template <class F>
void expect_error(F f, std::initializer_list<const char*> words) {
  try {
    f();
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    for (const char* w : words)
      EXPECT_NE(std::string(e.what()).find(w), std::string::npos) << e.what();
  }
}

TEST(ParamReader, ReadsValuesAndDefaults) {
  ParamReader r("fam", {{"x", 2.5}, {"n", 4}, {"b", true}});
  EXPECT_EQ(r.number("x", 1, 0, 10), 2.5);
  EXPECT_EQ(r.number("absent", 1.5, 0, 10), 1.5);
  EXPECT_EQ(r.integer("n", 1, 0, 10), 4);
  EXPECT_TRUE(r.boolean("b", false));
  EXPECT_NO_THROW(r.finish());
  EXPECT_EQ(r.resolved(), nlohmann::json({{"x", 2.5}, {"absent", 1.5}, {"n", 4}, {"b", true}}));
}

TEST(ParamReader, NamesUnknownKeysAndBadValues) {
  expect_error(
      [] {
        ParamReader r("fam", {{"x", 1}, {"typo", 2}});
        r.number("x", 1, 0, 10);
        r.finish();
      },
      {"fam", "typo"});
  expect_error([] { ParamReader("fam", {{"x", "a"}}).number("x", 1, 0, 10); }, {"fam", "x"});
  expect_error([] { ParamReader("fam", {{"x", 11}}).number("x", 1, 0, 10); }, {"x", "[0, 10]"});
  expect_error([] { ParamReader("fam", {{"n", 1.5}}).integer("n", 1, 0, 10); }, {"n", "integer"});
  // 2^64 - 1 read as int64 is -1: it must be refused as the number written, not as -1.
  expect_error(
      [] {
        ParamReader("fam", {{"n", nlohmann::json::parse("18446744073709551615")}})
            .integer("n", 1, -5, 10);
      },
      {"n", "18446744073709551615"});
  expect_error([] { ParamReader("fam", {{"b", 1}}).boolean("b", false); }, {"b"});
  expect_error([] { ParamReader("fam", nlohmann::json::array()); }, {"fam", "object"});
}

TEST(CommonParams, DefaultsAndOverrides) {
  ParamReader r("fam", {{"max_steps", 300}, {"schedule_restarts_each_episode", false}});
  const CommonParams p = read_common(r, {50, 10, 500, true});
  EXPECT_EQ(p.train_tasks, 50);
  EXPECT_EQ(p.test_tasks, 10);
  EXPECT_EQ(p.max_steps, 300);
  EXPECT_FALSE(p.schedule_restarts_each_episode);
}

TEST(StageParams, JitterMustKeepSwitchesApart) {
  ParamReader ok("fam", {{"jitter", 83}});
  EXPECT_EQ(read_stages(ok, {3, 25}, 500).jitter, 83);
  ParamReader bad("fam", {{"jitter", 84}});
  expect_error([&] { read_stages(bad, {3, 25}, 500); }, {"jitter"});
}

}  // namespace
}  // namespace ocean::tasks
