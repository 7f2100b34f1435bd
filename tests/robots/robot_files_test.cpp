// Robot files no one here wrote: arms of example-robot-data (the PyPI package, pinned in
// deps/pypi-requirements.txt; CMake passes its robots/ directory as
// SAFETWIST_EXAMPLE_ROBOT_DATA), as published, loaded by both backends: Pinocchio and MuJoCo
// (whose loader drops the package:// and COLLADA meshes it cannot read). At random states
// each backend's M is symmetric positive definite, and the two agree on M and bias (damping
// included) to 1e-9 relative: the same rigid-body data through two implementations differs
// by rounding only (~1e-15 relative; the largest seen is printed per robot). A check that
// the comparison can fail: a copy of one file with one link 1 % heavier disagrees. And a 2 s
// joint-limit scenario on each arm with each backend, whose desired trajectory runs past the
// file's limits: the reference governor keeps them (and without it they are crossed).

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
#include "safetwist/registry/builtin.hpp"
#include "safetwist/scenario/scenario.hpp"
#include "safetwist/sim/metrics.hpp"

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

// A 2 s scenario on the file with robot and controller model of `type`: every joint with
// position limits gets `lower + m <= q <= upper - m` from the file (`from_model`, one entry
// per joint, m = min(0.05, range / 10), tolerance below), and a desired trajectory that starts
// inside and runs e = min(0.1, range / 10) past the upper bound less the margin; a joint without
// limits (continuous, or a file's lower = upper) swings 0.2 rad about 0. Gravity, the exact model,
// the paper's law with the gamma >= 0 guard, 1 kHz, RK4 with 10 substeps: some of these
// files give light links a joint damping that makes RK4 at 1 ms unstable (xarm7's last
// link: izz = 1.3e-4 kg m^2), whichever the controller.
// The control rate: 1 kHz, but 10 kHz for the two files whose joint damping over a light
// link's inertia is a time constant far below 1 ms (xarm7: damping 2 N m s on izz = 1.3e-4
// kg m^2, 65 us; z1 likewise), where torque held over 1 ms cannot follow the model (with
// 1 kHz: rms error 0.16 rad on xarm7, whichever the controller).
double controlRate(const std::string& file) {
  const bool stiff =
      file.find("xarm7") != std::string::npos || file.find("z1.urdf") != std::string::npos;
  return stiff ? 10000.0 : 1000.0;
}

std::string jointLimitScenario(const std::string& file, const std::string& type,
                               const std::string& method) {
  const model::RobotDescription d = registry::models().at(type).describe(file);
  std::ostringstream offset, amplitude, constraints, q0;
  const auto number = [](double v) {
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%.17g", v);
    return std::string(buffer);
  };
  for (std::size_t i = 0; i < d.joints.size(); ++i) {
    const model::JointDescription& j = d.joints[i];
    const char* sep = i == 0 ? "" : ", ";
    double o = 0.0, a = 0.1;
    if (j.hasPositionLimits() && j.upper > j.lower) {
      const double range = j.upper - j.lower;
      const double m = std::min(0.05, 0.1 * range), e = std::min(0.1, 0.1 * range);
      a = std::min(0.15, 0.15 * range);
      o = j.upper - m + e - 2.0 * a;  // the profile reaches o + 2a
      // The reference keeps a tolerance d = min(0.01, range / 10) inside: room for the
      // tracking error (4.8e-3 rad rms on xarm7 at 10 kHz).
      constraints << "  - {from_model: position_limits, margin: " << number(m)
                  << ", tolerance: " << number(std::min(0.01, 0.1 * range)) << ", joints: ["
                  << j.name << "]}\n";
    }
    offset << sep << number(o);
    q0 << sep << number(o);
    amplitude << sep << number(a);
  }
  return "name: joint_limits\nduration: 2.0\ncontrol_rate: " + number(controlRate(file)) +
         "\n"
         "integrator: {method: rk4, substeps: 10}\n"
         "robot: {type: " +
         type + ", file: \"" + file +
         "\"}\n"
         "controller_model: {type: " +
         type + ", file: \"" + file +
         "\"}\n"
         "initial_state: {q: [" +
         q0.str() +
         "]}\n"
         "trajectory: {type: paper, offset: [" +
         offset.str() + "], amplitude: [" + amplitude.str() +
         "], start: 0.2, omega: 3.0, half_cycles: 2}\n"
         "controller: {type: adaptive_super_twisting, gamma_min: 0}\n"
         "constraints:\n" +
         constraints.str() + "safety: {method: " + method + "}\n";
}

sim::Metrics runJointLimitScenario(const std::string& file, const std::string& type,
                                   const std::string& method) {
  const scenario::Scenario s =
      scenario::loadScenarioFromString(jointLimitScenario(file, type, method), file);
  const auto simulator = s.makeSimulator();
  EXPECT_EQ(simulator->run(), Status::kOk) << file << " " << type << " " << method;
  return sim::computeMetrics(simulator->log(), simulator->constraints(),
                             simulator->controlPeriod());
}

TEST(RobotFiles, AJointLimitScenarioOnEachArmKeepsTheFilesLimits) {
  std::printf("| robot | backend | max phi, governor | max phi, none | rms error [rad] |\n");
  int arms_run = 0;
  for (const std::string& relative : arms()) {
    const std::string file = robotFile(relative);
    // double_pendulum's joints have lower = upper = 0 in the file: no limits to keep.
    if (jointLimitScenario(file, "pinocchio", "none").find("from_model") == std::string::npos) {
      continue;
    }
    ++arms_run;
    for (const std::string type : {"pinocchio", "mujoco"}) {
      const sim::Metrics kept = runJointLimitScenario(file, type, "reference_governor");
      const sim::Metrics crossed = runJointLimitScenario(file, type, "none");
      std::printf("| %s | %s | %.3g | %.3g | %.2g |\n", relative.c_str(), type.c_str(),
                  kept.max_constraint_value, crossed.max_constraint_value, kept.rms_tracking_error);
      EXPECT_LT(kept.max_constraint_value, 0.0) << relative << " " << type;
      // The desired trajectory does cross the limits: the same run without the governor
      // follows it across.
      EXPECT_GT(crossed.max_constraint_value, 0.0) << relative << " " << type;
    }
  }
  EXPECT_GE(arms_run, 8);
}

}  // namespace
}  // namespace safetwist
