// A URDF's meshes that MuJoCo cannot read are dropped at load (src/mujoco/urdf_meshes.cpp),
// with the dynamics of the file's <inertial> elements; an MJCF file is compiled as it is.

#include <string>

#include <gtest/gtest.h>

#include "safetwist/common/error.hpp"
#include "safetwist/mujoco/mujoco_model.hpp"

namespace safetwist::mujoco {
namespace {

std::string dataFile(const std::string& name) {
  return std::string(SAFETWIST_SOURCE_DIR) + "/tests/mujoco/data/" + name;
}

TEST(UrdfMeshes, AUrdfWithUnreadableMeshesLoadsWithItsInertia) {
  MujocoModel model(dataFile("urdf_unreadable_meshes.urdf"));
  ASSERT_EQ(model.dof(), 1);
  const mjModel& m = model.mjModelRef();
  EXPECT_EQ(m.nmesh, 0);  // all four mesh geoms gone ...
  EXPECT_EQ(m.ngeom, 1);  // ... the box stays
  Matrix mass(1, 1);
  model.massMatrix(Vector::Zero(1), mass);
  EXPECT_NEAR(mass(0, 0), 0.05 + 2.0 * 0.3 * 0.3, 1e-12);  // the <inertial>, not the box
}

TEST(UrdfMeshes, AnMjcfWithAMissingMeshIsStillRefused) {
  try {
    MujocoModel model(dataFile("mjcf_missing_mesh.xml"));
    ADD_FAILURE() << "loaded";
  } catch (const ConfigError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("mjcf_missing_mesh.xml: cannot load: "), std::string::npos) << message;
    EXPECT_NE(message.find("no_such_mesh.stl"), std::string::npos) << message;
  }
}

}  // namespace
}  // namespace safetwist::mujoco
