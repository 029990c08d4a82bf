// The paper's presets (results/presets/paper/): every file loads and validates, fits its task's
// episode, and sets the keys that define its experiment to the values written here (from the
// paper's appendix and OCEAN's launch scripts; the presets' "comment" keys say which is which),
// so an accidental edit of a preset fails this test.
#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <set>

#include "bench/config.h"
#include "ocean/latent_space.h"
#include "tasks/registry.h"

namespace ocean::bench {
namespace {

using json = nlohmann::json;
namespace fs = std::filesystem;

const json kMujoco = {{"critic", "v"},
                      {"num_iterations", 300},
                      {"num_train_steps_per_itr", 4000},
                      {"max_path_length", 500},
                      {"kl_lambda", 10.0},
                      {"meta_batch", 10},
                      {"num_tasks_sample", 10},
                      {"embedding_batch_size", 256},
                      {"num_evals", 1},
                      {"num_steps_per_eval", 2000},
                      {"sample_tasks_with_replacement", false},
                      {"product", "weighted"},
                      {"encoder_size", 300}};
const json kCheetah = {{"num_initial_steps", 2000}, {"num_steps_prior", 500}};
const json kHumanoid = {
    {"num_initial_steps", 2100}, {"num_steps_prior", 400}, {"num_extra_rl_steps_posterior", 600}};
const json kDirichlet = json::parse(R"([{"family":"dirichlet","groups":2,"dim":3,"alpha0":0.8}])");
const json kCategorical = json::parse(R"([{"family":"categorical","groups":2,"dim":3}])");
const json kOcean = {{"agent", "ocean"}, {"latent", kDirichlet}, {"local_latent", kCategorical}};
const json kPearl = {{"agent", "pearl"},
                     {"latent", json::parse(R"([{"family":"gaussian","groups":1,"dim":12}])")},
                     {"unit_kl", false}};
const json kCheetahOcean = {
    {"temporal_resolution", 100}, {"tr_input", "block"}, {"unit_kl", false}};
const json kHumanoidVrnn = {{"temporal_resolution", 50}, {"tr_input", "every"}, {"unit_kl", true}};
// RL2 as ProMP's full_code ran it, on the paper's 500-step episodes.
const json kRl2 = {{"agent", "rl2"},
                   {"rl2_cell", "lstm"},
                   {"rl2_hidden", 64},
                   {"episodes_per_trial", 2},
                   {"rl2_trials", 100},
                   {"rl2_epochs", 5},
                   {"rl2_minibatch", 0},
                   {"rl2_bptt", 32},
                   {"rl2_credit", "episode"},
                   {"rl2_baseline", "linear"},
                   {"rl2_baseline_fit", "task"},
                   {"gae_lambda", 1.0},
                   {"lr", 1e-3},
                   {"num_iterations", 501},
                   {"max_path_length", 500},
                   {"num_steps_per_eval", 1000}};
// ProMP and E-MAML as ProMP's run scripts ran them, on the paper's 500-step episodes.
const json kProMP = {{"agent", "promp"},
                     {"maml_hidden", 64},
                     {"maml_depth", 2},
                     {"maml_init_std", 1.0},
                     {"maml_action_scale", 10.0},
                     {"meta_batch", 40},
                     {"maml_rollouts", 20},
                     {"maml_inner_steps", 1},
                     {"maml_inner_lr", 0.1},
                     {"maml_first_order", false},
                     {"lr", 1e-3},
                     {"promp_steps", 5},
                     {"promp_clip", 0.3},
                     {"promp_kl_penalty", 5e-4},
                     {"gamma", 0.99},
                     {"gae_lambda", 1.0},
                     {"num_iterations", 1001},
                     {"max_path_length", 500}};
const json kEMaml = {{"agent", "emaml"},           {"emaml_trust_region", 0.01},
                     {"emaml_cg_iters", 10},       {"emaml_backtrack_ratio", 0.8},
                     {"emaml_max_backtracks", 15}, {"emaml_exploration", true}};
const json kCheetahTasks = {{"train_tasks", 50}, {"test_tasks", 10}};
const json kHumanoidTasks = {{"train_tasks", 15}, {"test_tasks", 5}};

json with(json a, const json& b) {
  a.update(b);
  return a;
}

// Preset name -> the parts whose keys it must set (a later part overrides an earlier one).
std::map<std::string, std::vector<json>> table() {
  std::map<std::string, std::vector<json>> t;
  for (const auto& [tag, lo, hi] : {std::tuple{"m1-3", -1, 3}, std::tuple{"0-5", 0, 5}}) {
    const json task = {{"task", "cheetah-multi-vel"},
                       {"task_params", with(kCheetahTasks, {{"low", lo}, {"high", hi}})},
                       {"num_extra_rl_steps_posterior", 600}};
    t[std::string("cheetah-multi-vel-") + tag + "-ocean"] = {kMujoco, kCheetah, kOcean,
                                                             kCheetahOcean, task};
    t[std::string("cheetah-multi-vel-") + tag + "-pearl"] = {kMujoco, kCheetah, kPearl, task};
    if (std::string(tag) == "m1-3")  // the main figure's RL2
      t["cheetah-multi-vel-m1-3-rl2"] = {
          kRl2, {{"task", task["task"]}, {"task_params", task["task_params"]}}};
  }
  const json complex = {{"task", "cheetah-multi-direc-complex"},
                        {"task_params", with(kCheetahTasks, {{"orders", "ocean"}})},
                        {"num_extra_rl_steps_posterior", 700}};
  const json direc = {{"task", "cheetah-multi-direc"},
                      {"task_params", with(kCheetahTasks, {{"stages", 3}})},
                      {"num_extra_rl_steps_posterior", 700}};
  const json fwd_back = {{"task", "cheetah-fwd-back"},
                         {"task_params", {{"train_tasks", 2}, {"test_tasks", 2}}}};
  for (const auto& [name, task] :
       {std::pair{"cheetah-multi-direc-complex", complex}, std::pair{"cheetah-multi-direc", direc},
        std::pair{"cheetah-fwd-back", fwd_back}}) {
    t[std::string(name) + "-ocean"] = {kMujoco, kCheetah, kOcean, kCheetahOcean, task};
    t[std::string(name) + "-pearl"] = {kMujoco, kCheetah, kPearl, task};
  }
  const json direc_h = {{"task", "humanoid-multi-direc"}, {"task_params", kHumanoidTasks}};
  t["humanoid-multi-direc-ocean"] = {kMujoco, kHumanoid, kOcean, kHumanoidVrnn, direc_h};
  t["humanoid-multi-direc-ocean-rnn"] = {kMujoco,
                                         kHumanoid,
                                         kOcean,
                                         direc_h,
                                         {{"agent", "ocean-rnn"},
                                          {"temporal_resolution", 20},
                                          {"tr_input", "block"},
                                          {"unit_kl", true}}};
  t["humanoid-multi-direc-ocean-no-global"] = {
      kMujoco,
      kHumanoid,
      kHumanoidVrnn,
      direc_h,
      {{"agent", "ocean-no-global"}, {"local_latent", kCategorical}}};
  t["humanoid-multi-direc-pearl"] = {kMujoco, kHumanoid, kPearl, direc_h};
  // The humanoid's RL2 fits its baseline over the batch: per task it would have ~0.2 rows per
  // feature (the presets' comment).
  const json batch_fit = {{"rl2_baseline_fit", "batch"}};
  t["humanoid-multi-direc-rl2"] = {kRl2, direc_h, batch_fit};
  t["cheetah-multi-direc-rl2"] = {
      kRl2, {{"task", "cheetah-multi-direc"}, {"task_params", direc["task_params"]}}};
  // ProMP and E-MAML on the two cheetah tasks of the issue's results.
  const json vel_task = {{"task", "cheetah-multi-vel"},
                         {"task_params", with(kCheetahTasks, {{"low", -1}, {"high", 3}})}};
  const json direc_task = {{"task", "cheetah-multi-direc"}, {"task_params", direc["task_params"]}};
  t["cheetah-multi-vel-m1-3-promp"] = {kProMP, vel_task};
  t["cheetah-multi-vel-m1-3-emaml"] = {kProMP, kEMaml, vel_task};
  t["cheetah-multi-direc-promp"] = {kProMP, direc_task};
  t["cheetah-multi-direc-emaml"] = {kProMP, kEMaml, direc_task};
  t["humanoid-multi-direc-stochastic-pearl"] = {
      kMujoco,
      kHumanoid,
      kPearl,
      direc_h,
      {{"agent", "stochastic-pearl"}, {"stochastic_pearl_resample", "step"}}};
  for (const auto& [tag, radius] :
       {std::pair{"0.2", 0.2}, std::pair{"0.5", 0.5}, std::pair{"2", 2.0}}) {
    const json goal = {{"task", "humanoid-multi-goal"},
                       {"task_params", with(kHumanoidTasks, {{"radius", radius}})}};
    t[std::string("humanoid-multi-goal-") + tag + "-ocean"] = {kMujoco, kHumanoid, kOcean,
                                                               kHumanoidVrnn, goal};
    t[std::string("humanoid-multi-goal-") + tag + "-pearl"] = {kMujoco, kHumanoid, kPearl, goal};
    t[std::string("humanoid-multi-goal-") + tag + "-rl2"] = {kRl2, goal, batch_fit};
  }
  // The point-robot table: 6 numbers of global latent, no local one.
  const json point = {{"task", "point-robot-dirichlet"},
                      {"task_params", {{"train_tasks", 80}, {"test_tasks", 20}}},
                      {"agent", "pearl"},
                      {"product", "weighted"},
                      {"max_path_length", 20}};
  t["point-robot-latents-gaussian"] = {
      point, {{"latent", json::parse(R"([{"family":"gaussian","groups":1,"dim":6}])")}}};
  t["point-robot-latents-categorical"] = {
      point, {{"latent", json::parse(R"([{"family":"categorical","groups":3,"dim":2}])")}}};
  t["point-robot-latents-dirichlet"] = {
      point, {{"latent", json::parse(R"([{"family":"dirichlet","groups":3,"dim":2}])")}}};
  return t;
}

TEST(PaperPresets, EachSetsItsExperimentsKeys) {
  const std::map<std::string, std::vector<json>> expected = table();
  std::set<std::string> found;
  for (const auto& entry : fs::directory_iterator(OCEAN_PAPER_PRESETS_DIR)) {
    const std::string name = entry.path().stem().string();
    if (entry.path().extension() != ".json" || name[0] == '_') continue;  // "_": shared bases
    found.insert(name);
    SCOPED_TRACE(name);
    ASSERT_TRUE(expected.count(name)) << "a preset this test does not know";
    const Config c = load_config(entry.path().string());
    EXPECT_NO_THROW(validate(c));
    const json got = to_json(c);
    json want = json::object();  // the parts in order, a later one overriding
    for (const json& part : expected.at(name)) want.update(part);
    for (auto it = want.begin(); it != want.end(); ++it)
      EXPECT_EQ(got.at(it.key()), it.value()) << it.key();
    EXPECT_EQ(c.run_dir, "runs/paper/" + name);
    // Its task's episode fits the trajectory cap, and the latent has the paper's size: 12
    // numbers for the MuJoCo tasks (6 global + 6 local for OCEAN), 6 for the point robot.
    const auto family = tasks::make_family(c.task, c.task_params);
    EXPECT_LE(family->dims().max_steps, c.max_path_length);
    // No latent: RL2's memory is the recurrent state, ProMP's and E-MAML's the inner step.
    if (c.agent == "rl2" || c.agent == "promp" || c.agent == "emaml") continue;
    int width = 0;
    if (c.agent != "ocean-no-global") width += LatentSpace::from_json(c.latent).sample_width();
    if (c.agent.rfind("ocean", 0) == 0)
      width += LatentSpace::from_json(c.local_latent).sample_width();
    EXPECT_EQ(width, c.agent == "ocean-no-global" ? 6 : c.task.rfind("point", 0) == 0 ? 6 : 12);
  }
  for (const auto& [name, parts] : expected) EXPECT_TRUE(found.count(name)) << name << " missing";
}

// The small-network presets (results/presets/paper-small/): one per paper preset of the cheetah,
// the humanoid and the point robot (RL2, ProMP and E-MAML keep their own reference's sizes), each
// equal to its paper preset except the shrink: widths, depths, rows per update, context and the
// learning rate, the same for all agents of a robot. The point robot's paper preset (PEARL's) has
// 16 tasks of 256 rows and 1024 context rows, so halving gives 8 x 128 and 512 (its sparse reward
// keeps four context rows per RL row); its PEARL agents have no local latent to shrink.
TEST(PaperPresets, TheSmallOnesChangeOnlyTheShrink) {
  const json mujoco_shrink = {
      {"net_size", 64},     {"net_depth", 2},  {"encoder_size", 64}, {"encoder_depth", 2},
      {"local_hidden", 64}, {"meta_batch", 5}, {"batch_size", 128},  {"embedding_batch_size", 128},
      {"lr", 1e-3}};
  const json point_shrink = {
      {"net_size", 64},  {"net_depth", 2},    {"encoder_size", 64},          {"encoder_depth", 2},
      {"meta_batch", 8}, {"batch_size", 128}, {"embedding_batch_size", 512}, {"lr", 1e-3}};
  const fs::path small = fs::path(OCEAN_PAPER_PRESETS_DIR).parent_path() / "paper-small";
  std::set<std::string> found;
  for (const auto& entry : fs::directory_iterator(small)) {
    const std::string name = entry.path().stem().string();
    if (entry.path().extension() != ".json" || name[0] == '_') continue;
    found.insert(name);
    SCOPED_TRACE(name);
    const Config c = load_config(entry.path().string());
    EXPECT_NO_THROW(validate(c));
    EXPECT_EQ(c.run_dir, "runs/paper-small/" + name);
    json got = to_json(c),
         paper =
             to_json(load_config((fs::path(OCEAN_PAPER_PRESETS_DIR) / (name + ".json")).string()));
    const json& shrink = name.rfind("point", 0) == 0 ? point_shrink : mujoco_shrink;
    for (auto it = shrink.begin(); it != shrink.end(); ++it) {
      EXPECT_EQ(got.at(it.key()), it.value()) << it.key();
      got.erase(it.key());
      paper.erase(it.key());
    }
    for (const char* key : {"run_dir", "comment"}) {  // the shrink's comment replaces the paper's
      got.erase(key);
      paper.erase(key);
    }
    EXPECT_EQ(got, paper);
  }
  for (const auto& entry : fs::directory_iterator(OCEAN_PAPER_PRESETS_DIR)) {
    const std::string name = entry.path().stem().string();
    if (name[0] == '_' || entry.path().extension() != ".json") continue;
    if (name.rfind("cheetah", 0) == 0 || name.rfind("humanoid", 0) == 0 ||
        name.rfind("point", 0) == 0) {
      const bool own_sizes =
          name.ends_with("-rl2") || name.ends_with("-promp") || name.ends_with("-emaml");
      EXPECT_EQ(found.count(name), own_sizes ? 0u : 1u) << name;
    }
  }
}

}  // namespace
}  // namespace ocean::bench
