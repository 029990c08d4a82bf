// Config: JSON round trip, overrides, and errors that name the key.
#include "bench/config.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace ocean::bench {
namespace {

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(Config, JsonRoundTrip) {
  Config a;
  a.seed = 3;
  a.latent = nlohmann::json::parse(R"([{"family":"dirichlet","groups":3,"dim":2}])");
  a.gamma = 0.9;
  Config b;
  apply_json(b, to_json(a));
  EXPECT_EQ(to_json(a), to_json(b));
  EXPECT_EQ(b.latent[0]["family"], "dirichlet");
}

TEST(Config, OverridesParseByType) {
  Config c;
  apply_override(c, "gamma=0.9");
  apply_override(c, "num_iterations=7");
  apply_override(c, "use_next_obs_in_context=true");
  apply_override(c, "task=cheetah-vel");
  apply_override(c, R"(task_params={"train_tasks": 4})");
  EXPECT_EQ(c.gamma, 0.9);
  EXPECT_EQ(c.num_iterations, 7);
  EXPECT_TRUE(c.use_next_obs_in_context);
  EXPECT_EQ(c.task, "cheetah-vel");
  EXPECT_EQ(c.task_params["train_tasks"], 4);
}

TEST(Config, ErrorsNameTheKey) {
  Config c;
  EXPECT_NE(error_of([&] { apply_override(c, "gama=0.9"); }).find("unknown config key 'gama'"),
            std::string::npos);
  EXPECT_NE(error_of([&] {
              apply_override(c, "num_iterations=1.5");
            }).find("'num_iterations': expected an integer"),
            std::string::npos);
  EXPECT_NE(error_of([&] { apply_override(c, "gamma=abc"); }).find("'gamma'"), std::string::npos);
  EXPECT_NE(error_of([&] { apply_override(c, "noequals"); }).find("key=value"), std::string::npos);
  EXPECT_NE(error_of([&] {
              apply_json(c, {{"lr", "fast"}});
            }).find("'lr': expected a number"),
            std::string::npos);
  Config bad;
  bad.agent = "pearll";
  EXPECT_NE(error_of([&] { validate(bad); }).find("unknown agent 'pearll'"), std::string::npos);
  Config neg;
  neg.meta_batch = 0;
  EXPECT_NE(error_of([&] { validate(neg); }).find("'meta_batch'"), std::string::npos);
  EXPECT_EQ(error_of([&] { validate(Config{}); }), "");
}

TEST(Config, LoadsFilesWithExtends) {
  const auto dir = std::filesystem::temp_directory_path() / "ocean_config_test";
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "base.json") << R"({"gamma": 0.5, "seed": 4})";
  std::ofstream(dir / "run.json") << R"({"extends": "base.json", "seed": 9})";
  std::ofstream(dir / "typo.json") << R"({"extends": "base.json", "sede": 9})";
  const Config c = load_config((dir / "run.json").string());
  EXPECT_EQ(c.gamma, 0.5);
  EXPECT_EQ(c.seed, 9);
  const std::string err = error_of([&] { load_config((dir / "typo.json").string()); });
  EXPECT_NE(err.find("typo.json"), std::string::npos) << err;
  EXPECT_NE(err.find("'sede'"), std::string::npos) << err;
  EXPECT_NE(help().find("kl_lambda"), std::string::npos);
}

// The RL2 presets load and validate (rl2-promp.json extends rl2.json); RL2's enumerations name
// the key and the value.
TEST(Config, Rl2PresetsAndKeys) {
  const Config garage = load_config(OCEAN_PRESETS_DIR "/rl2.json");
  const Config promp = load_config(OCEAN_PRESETS_DIR "/rl2-promp.json");
  validate(garage);
  validate(promp);
  EXPECT_EQ(garage.agent, "rl2");
  EXPECT_EQ(garage.rl2_cell, "gru");
  EXPECT_EQ(garage.rl2_credit, "trial");
  EXPECT_EQ(promp.agent, "rl2");
  EXPECT_EQ(promp.rl2_cell, "lstm");
  EXPECT_EQ(promp.rl2_credit, "episode");
  EXPECT_EQ(promp.rl2_bptt, 32);
  EXPECT_EQ(promp.rl2_trials, 100);
  Config c = garage;
  c.rl2_credit = "step";
  EXPECT_NE(error_of([&] { validate(c); }).find("'rl2_credit': unknown value 'step'"),
            std::string::npos);
  c = garage;
  c.gae_lambda = 1.5;
  EXPECT_NE(error_of([&] { validate(c); }).find("'gae_lambda'"), std::string::npos);
}

}  // namespace
}  // namespace ocean::bench
