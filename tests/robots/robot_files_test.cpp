// Robot files no one here wrote: arms of example-robot-data (the PyPI package, pinned in
// deps/pypi-requirements.txt; CMake passes its robots/ directory as
// SAFETWIST_EXAMPLE_ROBOT_DATA), as published, loaded by both backends: Pinocchio and MuJoCo
// (whose loader drops the package:// and COLLADA meshes it cannot read). At random states
// each backend's M is symmetric positive definite, and the two agree on M and bias (damping
// included) to 1e-9 relative: the same rigid-body data through two implementations differs
// by rounding only (~1e-15 relative; the largest seen is printed per robot). A check that
// the comparison can fail: a copy of one file with one link 1 % heavier disagrees.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "safetwist/mujoco/mujoco_model.hpp"
#include "safetwist/pinocchio/pinocchio_model.hpp"

#include "support/random.hpp"

namespace safetwist {
namespace {

std::string robotFile(const std::string& relative) {
  return std::string(SAFETWIST_EXAMPLE_ROBOT_DATA) + "/" + relative;
}

// Fixed-base arms (and a small chain) of example-robot-data 6.0.0. Not here:
// finger_edu_description/robots/finger_edu.urdf, which MuJoCo refuses ("inertia must have
// positive eigenvalues" for finger_lower_link: its inertia tensor is not positive definite).
const std::vector<std::string>& arms() {
  static const std::vector<std::string> files = {
      "ur_description/urdf/ur3_robot.urdf",
      "ur_description/urdf/ur5_robot.urdf",
      "ur_description/urdf/ur10_robot.urdf",
      "panda_description/urdf/panda.urdf",  // with its two prismatic finger joints
      "z1_description/urdf/z1.urdf",
      "xarm_description/urdf/xarm7.urdf",
      "so_arm_description/urdf/so100.urdf",
      "so_arm_description/urdf/so101.urdf",
      "kinova_description/robots/kinova.urdf",  // continuous joints
      "talos_data/robots/talos_left_arm.urdf",
      "double_pendulum_description/urdf/double_pendulum.urdf",
  };
  return files;
}

double relativeDifference(const Matrix& a, const Matrix& b) {
  const double scale = std::max(b.cwiseAbs().maxCoeff(), 1e-300);
  return (a - b).cwiseAbs().maxCoeff() / scale;
}

bool symmetricPositiveDefinite(const Matrix& m) {
  if (relativeDifference(m, m.transpose()) > 1e-12) return false;
  Eigen::LLT<Matrix> factor(m);
  return factor.info() == Eigen::Success;
}

struct Agreement {
  double mass = 0.0, bias = 0.0;
  bool spd = true;
};

// Both backends at 100 random states (q in [-2, 2], v in [-2, 2]).
Agreement compare(model::DynamicsModel& pin, model::DynamicsModel& mj) {
  const int n = pin.dof();
  std::mt19937 rng(21);
  Agreement out;
  Matrix m_pin(n, n), m_mj(n, n);
  Vector b_pin(n), b_mj(n);
  for (int k = 0; k < 100; ++k) {
    const Vector q = testing::uniform(rng, n, -2.0, 2.0);
    const Vector v = testing::uniform(rng, n, -2.0, 2.0);
    pin.massMatrix(q, m_pin);
    mj.massMatrix(q, m_mj);
    pin.bias(q, v, b_pin);
    mj.bias(q, v, b_mj);
    out.spd = out.spd && symmetricPositiveDefinite(m_pin) && symmetricPositiveDefinite(m_mj);
    out.mass = std::max(out.mass, relativeDifference(m_pin, m_mj));
    out.bias = std::max(out.bias, relativeDifference(b_pin, b_mj));
  }
  return out;
}

TEST(RobotFiles, BothBackendsLoadEachArmAndAgree) {
  ASSERT_GE(arms().size(), 8u);
  std::printf("| robot (example-robot-data) | n | max rel. diff. M | max rel. diff. bias |\n");
  std::printf("| --- | --- | --- | --- |\n");
  for (const std::string& relative : arms()) {
    const std::string file = robotFile(relative);
    pinocchio::PinocchioModel pin(file);
    mujoco::MujocoModel mj(file);
    ASSERT_EQ(pin.dof(), mj.dof()) << relative;
    const Agreement a = compare(pin, mj);
    std::printf("| %s | %d | %.1e | %.1e |\n", relative.c_str(), pin.dof(), a.mass, a.bias);
    EXPECT_TRUE(a.spd) << relative;
    EXPECT_LT(a.mass, 1e-9) << relative;
    EXPECT_LT(a.bias, 1e-9) << relative;
  }
}

TEST(RobotFiles, APerturbedMassIsADisagreement) {
  // ur5 with the first <mass value="..."> after link "forearm_link" 1 % larger, for
  // Pinocchio only (written beside the build's test files; Pinocchio reads no meshes).
  const std::string original = robotFile("ur_description/urdf/ur5_robot.urdf");
  std::ifstream in(original);
  std::stringstream buffer;
  buffer << in.rdbuf();
  std::string text = buffer.str();
  const std::size_t link = text.find("<link name=\"forearm_link\"");
  ASSERT_NE(link, std::string::npos);
  const std::string key = "<mass value=\"";
  const std::size_t at = text.find(key, link) + key.size();
  const std::size_t end = text.find('"', at);
  const double mass = std::stod(text.substr(at, end - at));
  text.replace(at, end - at, std::to_string(mass * 1.01));
  const std::filesystem::path copy =
      std::filesystem::temp_directory_path() / "safetwist_ur5_heavier_forearm.urdf";
  std::ofstream(copy) << text;
  pinocchio::PinocchioModel heavier(copy.string());
  mujoco::MujocoModel mj(original);
  const Agreement a = compare(heavier, mj);
  std::filesystem::remove(copy);
  EXPECT_GT(a.mass, 1e-4);
  EXPECT_GT(a.bias, 1e-4);
}

}  // namespace
}  // namespace safetwist
