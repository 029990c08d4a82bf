#include "sim/half_cheetah_mjcf.h"

#include <gtest/gtest.h>

#include <cstring>
#include <memory>

#ifdef OCEAN_WITH_MUJOCO
#include <mujoco/mujoco.h>
#endif

namespace ocean::sim {
namespace {

TEST(CheetahMjcf, NamesEveryJointAndGear) {
  const std::string xml = cheetah_mjcf(make_cheetah_model());
  EXPECT_NE(xml.find("<mujoco"), std::string::npos);
  EXPECT_NE(xml.find("timestep=\"0.01\""), std::string::npos);
  for (const char* text : {"name=\"rootx\"", "name=\"rooty\"", "name=\"ffoot\"", "gear=\"120\"",
                           "gear=\"30\"", "armature=\"0.1\"", "stiffness=\"240\""}) {
    EXPECT_NE(xml.find(text), std::string::npos) << text;
  }
}

#ifdef OCEAN_WITH_MUJOCO
TEST(CheetahMjcf, MuJoCoCompilesTheSameRobot) {
  const CheetahModel model = make_cheetah_model();
  const std::string xml = cheetah_mjcf(model);
  auto vfs = std::make_unique<mjVFS>();
  mj_defaultVFS(vfs.get());
  ASSERT_EQ(mj_makeEmptyFileVFS(vfs.get(), "cheetah.xml", static_cast<int>(xml.size())), 0);
  std::memcpy(vfs->filedata[mj_findFileVFS(vfs.get(), "cheetah.xml")], xml.data(), xml.size());
  char error[1000] = "";
  mjModel* m = mj_loadXML("cheetah.xml", vfs.get(), error, sizeof error);
  ASSERT_NE(m, nullptr) << error;
  EXPECT_EQ(m->nq, kCheetahDof);
  EXPECT_EQ(m->nu, kCheetahHinges);
  EXPECT_NEAR(mj_getTotalmass(m), 14, 1e-9);
  for (int i = 0; i < kCheetahLinks; ++i) {
    EXPECT_NEAR(m->body_mass[i + 1], model.links[i].mass, 1e-12);
  }
  for (int j = 0; j < kCheetahHinges; ++j) {
    EXPECT_NEAR(m->actuator_gear[6 * j], model.links[j + 1].gear, 1e-12);
    EXPECT_NEAR(m->jnt_range[2 * (j + 3) + 1], model.links[j + 1].range[1], 1e-12);
    EXPECT_NEAR(m->dof_armature[j + 3], model.links[j + 1].armature, 1e-12);
  }
  mj_deleteModel(m);
  mj_deleteVFS(vfs.get());
}
#endif

}  // namespace
}  // namespace ocean::sim
