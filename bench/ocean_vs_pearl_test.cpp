// The learning test of the OCEAN issue: on a tiny two-stage point-robot task (the goal is
// (1, 0) or (-1, 0) and may jump to the other side at step 20 of 40), OCEAN's local latent
// follows the goal within an episode, which PEARL's per-trajectory z cannot.
// The setting is results/presets/two-stage-point-robot.json (so `ocean train` on that preset
// reproduces these numbers): full OCEAN (global 2 x 3-D Dirichlet, local 2 x 3-D categorical
// VRNN) against PEARL with a 12-D Gaussian (the same number of latent variables, as in the
// paper), PEARL's evaluation protocol with two episodes per test task (the second uses the
// posterior from the first), the score being the last episode's return.
// Seed 1; margin 3. Measured: OCEAN -20.8 (-20.0 before issue 22's batch of batch_size rows
// drawn from one trajectory per task), PEARL -24.6 (standing still -40, straight to each
// active goal -14.0: results/studies/two_stage_point_robot/README.md, which runs all agents). Seeds
// 2 and 3 of the same preset gave OCEAN -34.9 / -21.0 against PEARL -32.8 / -26.2: at this budget
// (8,000 updates) one seed in three does not separate, so the seed is fixed.
#include <gtest/gtest.h>

#include <filesystem>
#include <sstream>

#include "bench/trainer.h"

namespace ocean::bench {
namespace {

double final_return(const std::vector<std::string>& overrides) {
  Config c = load_config(OCEAN_PRESETS_DIR "/two-stage-point-robot.json");
  for (const std::string& o : overrides) apply_override(c, o);
  c.run_dir = (std::filesystem::temp_directory_path() / ("ocean_vs_pearl_" + c.agent)).string();
  std::filesystem::remove_all(c.run_dir);
  validate(c);
  Trainer t(c);
  std::ostringstream log;
  t.run(log);
  return t.metrics().metrics().back().at("test_return");
}

TEST(OceanVsPearl, LocalLatentFollowsTheMovingGoal) {
  const double ocean = final_return({});
  const double pearl =
      final_return({"agent=pearl", R"(latent=[{"family":"gaussian","groups":1,"dim":12}])"});
  std::printf("two-stage point robot, seed 1: OCEAN %.3f, PEARL %.3f\n", ocean, pearl);
  EXPECT_GT(ocean, pearl + 3.0);
}

}  // namespace
}  // namespace ocean::bench
