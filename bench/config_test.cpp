// Config: JSON round trip, overrides, and errors that name the key.
#include "bench/config.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <utility>
#include <vector>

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
  // 2^64 - 1 would read as int64 -1 (then "seed must be >= 0", naming the wrong value).
  EXPECT_NE(error_of([&] {
              apply_override(c, "seed=18446744073709551615");
            }).find("'seed': expected a 32-bit integer, got 18446744073709551615"),
            std::string::npos);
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

// Every value that validate() refuses, one key at a time, each named in its error.
TEST(Config, ZeroAndNegativeValuesAreRejectedByName) {
  const std::vector<std::pair<std::string, std::string>> bad = {
      {"seed", "-1"},
      {"net_size", "0"},
      {"net_depth", "0"},
      {"encoder_size", "0"},
      {"encoder_depth", "0"},
      {"local_hidden", "0"},
      {"temporal_resolution", "0"},
      {"lr", "0"},
      {"tau", "0"},
      {"reward_scale", "0"},
      {"reward_scale", "-5"},
      {"kl_lambda", "-1"},
      {"policy_mean_reg", "-0.001"},
      {"policy_std_reg", "-0.001"},
      {"max_grad_norm", "-1"},
      {"num_iterations", "-1"},
      {"num_initial_steps", "0"},
      {"num_tasks_sample", "-1"},
      {"num_steps_prior", "-1"},
      {"num_steps_posterior", "-1"},
      {"num_extra_rl_steps_posterior", "-1"},
      {"num_train_steps_per_itr", "-1"},
      {"meta_batch", "0"},
      {"batch_size", "0"},
      {"embedding_batch_size", "0"},
      {"max_path_length", "0"},
      {"max_path_length", "-20"},
      {"replay_buffer_size", "0"},
      {"num_evals", "0"},
      {"num_steps_per_eval", "0"},
      {"num_exp_traj_eval", "-1"},
      {"num_eval_train_tasks", "-1"},
      {"eval_every", "0"},
      {"threads", "0"},
      {"checkpoint_every", "-1"},
      {"stochastic_pearl_resample", "sometimes"},
  };
  for (const auto& [key, value] : bad) {
    Config c;
    apply_override(c, key + "=" + value);
    const std::string err = error_of([&] { validate(c); });
    EXPECT_NE(err.find("'" + key + "'"), std::string::npos) << key << "=" << value << ": " << err;
  }
  // No prior and no posterior steps: a visit empties the task's encoder buffer for good.
  Config empty;
  empty.num_steps_prior = 0;
  empty.num_steps_posterior = 0;
  EXPECT_NE(error_of([&] { validate(empty); }).find("encoder buffer"), std::string::npos);
  empty.num_tasks_sample = 0;  // ... unless no task is visited
  EXPECT_EQ(error_of([&] { validate(empty); }), "");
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
  // A number past double is nlohmann's out_of_range, not a parse_error (fuzz_config: it ended
  // the program); it is an error naming the file, and an override naming the key.
  std::ofstream(dir / "huge.json") << R"({"gamma": 1e999})";
  const std::string huge = error_of([&] { load_config((dir / "huge.json").string()); });
  EXPECT_NE(huge.find("huge.json: invalid JSON"), std::string::npos) << huge;
  Config c2;
  const std::string over = error_of([&] { apply_override(c2, "gamma=1e999"); });
  EXPECT_NE(over.find("'gamma': cannot parse value '1e999'"), std::string::npos) << over;
  EXPECT_NE(help().find("kl_lambda"), std::string::npos);
}

// `extends` as a list: each base with its own chain, in order, then the file's keys; so a paper
// preset and a shrink of it compose without a copy of either.
TEST(Config, ExtendsAListAppliesItsFilesInOrder) {
  const auto dir = std::filesystem::temp_directory_path() / "ocean_config_test_list";
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "root.json") << R"({"gamma": 0.5, "lr": 0.1, "seed": 1})";
  std::ofstream(dir / "paper.json") << R"({"extends": "root.json", "seed": 2, "net_size": 300})";
  std::ofstream(dir / "small.json") << R"({"net_size": 64, "lr": 0.001})";
  std::ofstream(dir / "run.json") << R"({"extends": ["paper.json", "small.json"], "seed": 3})";
  std::ofstream(dir / "flip.json") << R"({"extends": ["small.json", "paper.json"]})";
  const Config c = load_config((dir / "run.json").string());
  EXPECT_EQ(c.gamma, 0.5);
  EXPECT_EQ(c.net_size, 64);
  EXPECT_EQ(c.lr, 0.001);
  EXPECT_EQ(c.seed, 3);
  const Config f = load_config((dir / "flip.json").string());
  EXPECT_EQ(f.net_size, 300);
  EXPECT_EQ(f.lr, 0.1);
  for (const char* bad : {R"({"extends": []})", R"({"extends": ["small.json", 3]})"}) {
    std::ofstream(dir / "bad.json") << bad;
    EXPECT_NE(error_of([&] { load_config((dir / "bad.json").string()); }).find("list of preset"),
              std::string::npos);
  }
  std::ofstream(dir / "missing.json") << R"({"extends": ["small.json", "nope.json"]})";
  EXPECT_NE(error_of([&] { load_config((dir / "missing.json").string()); }).find("nope.json"),
            std::string::npos);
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

// The ProMP / E-MAML presets load and validate (the paper's extend their bases); their keys'
// bad values are refused by name.
TEST(Config, MamlPresetsAndKeys) {
  const Config small = load_config(OCEAN_PRESETS_DIR "/maml-point-robot.json");
  const Config promp = load_config(OCEAN_PRESETS_DIR "/paper/cheetah-multi-vel-m1-3-promp.json");
  const Config emaml = load_config(OCEAN_PRESETS_DIR "/paper/cheetah-multi-direc-emaml.json");
  for (const Config* c : {&small, &promp, &emaml}) EXPECT_EQ(error_of([&] { validate(*c); }), "");
  EXPECT_EQ(small.agent, "promp");
  EXPECT_EQ(promp.agent, "promp");
  EXPECT_EQ(emaml.agent, "emaml");
  EXPECT_EQ(emaml.maml_rollouts, 20);  // from _promp.json, through _emaml.json
  EXPECT_EQ(emaml.emaml_trust_region, 0.01);
  const std::vector<std::pair<std::string, std::string>> bad = {
      {"maml_rollouts", "0"},        {"maml_inner_steps", "0"},
      {"maml_inner_lr", "-0.1"},     {"maml_hidden", "0"},
      {"maml_depth", "0"},           {"maml_init_std", "0"},
      {"maml_action_scale", "0"},    {"maml_task_chunk", "-1"},
      {"promp_steps", "0"},          {"promp_clip", "0"},
      {"promp_kl_penalty", "-1"},    {"emaml_trust_region", "0"},
      {"emaml_cg_iters", "0"},       {"emaml_backtrack_ratio", "1"},
      {"emaml_max_backtracks", "0"}, {"agent", "maml"}};
  for (const auto& [key, value] : bad) {
    Config c = small;
    apply_override(c, key + "=" + value);
    const std::string err = error_of([&] { validate(c); });
    EXPECT_NE(err.find("'" + key + "'"), std::string::npos) << key << "=" << value << ": " << err;
  }
}

// Once a stack overflow: a file that extends itself, or two that extend each other.
TEST(Config, AnExtendsCycleIsAnError) {
  const auto dir = std::filesystem::temp_directory_path() / "ocean_config_test";
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "self.json") << R"({"extends": "self.json"})";
  std::ofstream(dir / "a.json") << R"({"extends": "b.json"})";
  std::ofstream(dir / "b.json") << R"({"extends": "a.json"})";
  for (const char* file : {"self.json", "a.json"}) {
    const std::string err = error_of([&] { load_config((dir / file).string()); });
    EXPECT_NE(err.find("'extends' chain longer than 16 files"), std::string::npos) << err;
  }
}

// A key given twice in a config file (at any depth) is refused naming the key and the file; JSON
// parsers silently keep the last value.
TEST(Config, ADuplicateKeyIsRefusedNamingTheKeyAndFile) {
  const auto dir = std::filesystem::temp_directory_path() / "ocean_config_test_duplicate";
  std::filesystem::create_directories(dir);
  const std::string top = (dir / "top.json").string(), nested = (dir / "nested.json").string();
  std::ofstream(top) << R"({"lr": 0.1, "seed": 1, "lr": 0.2})";
  std::ofstream(nested) << R"({"task_params": {"train_tasks": 3, "train_tasks": 0},
                               "latent": [{"family": "gaussian", "dim": 2, "dim": 3}]})";
  EXPECT_EQ(error_of([&] { load_config(top); }),
            top + ": duplicate key 'lr' (each key once: JSON would silently keep the last value)");
  EXPECT_NE(error_of([&] {
              load_config(nested);
            }).find(nested + ": duplicate key 'train_tasks' in 'task_params'"),
            std::string::npos);
  std::ofstream(nested) << R"({"latent": [{"family": "gaussian", "dim": 2, "dim": 3}]})";
  EXPECT_NE(error_of([&] { load_config(nested); }).find("duplicate key 'dim'"), std::string::npos);
  std::ofstream(top) << R"({"a": {"x": 1}, "b": {"x": 2}, "seed": 1})";  // same key, two objects
  EXPECT_NE(error_of([&] { load_config(top); }).find("unknown config key 'a'"), std::string::npos);
}

// A folder where a config file belongs (the file itself, or `extends`, or an empty `extends`)
// names the file; it used to be "basic_filebuf::underflow error reading the file".
TEST(Config, AFolderGivenAsAConfigFileIsNamed) {
  const auto dir = std::filesystem::temp_directory_path() / "ocean_config_test_folder";
  std::filesystem::create_directories(dir / "sub");
  const std::string f = (dir / "c.json").string();
  EXPECT_EQ(error_of([&] { load_config(dir.string()); }),
            dir.string() + ": is a folder, not a config file");
  std::ofstream(f) << R"({"extends": "sub"})";
  EXPECT_EQ(error_of([&] { load_config(f); }),
            (dir / "sub").string() + ": is a folder, not a config file");
  std::ofstream(f) << R"({"extends": ""})";
  EXPECT_EQ(error_of([&] { load_config(f); }),
            f + ": 'extends' must name a preset file or a list of preset files");
}

}  // namespace
}  // namespace ocean::bench
