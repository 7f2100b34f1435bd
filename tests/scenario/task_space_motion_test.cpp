// A moving obstacle whose path is a CSV table (`motion: {csv: FILE}`): read through the csv
// trajectory type's loader with 3 channels, recorded among the scenario's input files, and a
// table that cannot be read is refused at the key.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "safetwist/scenario/scenario.hpp"

#include "support/mujoco.hpp"

namespace safetwist::scenario {
namespace {

const std::string kArm =
    std::string(SAFETWIST_SOURCE_DIR) + "/tests/mujoco/data/modern_arm/modern_arm.xml";

// The arm straight up (q = 0): its site "tool" is at z = 0.1 + 0.3 + 0.3 + 0.16 = 0.86 m.
std::string scenarioWithPath(const std::string& csv) {
  return "name: motion\nduration: 0.01\ncontrol_rate: 1000\n"
         "robot: {type: mujoco, file: \"" +
         kArm +
         "\"}\n"
         "trajectory: {type: paper, amplitude: [0.1, 0.1, 0.1]}\n"
         "controller: {type: pd, kp: 100, kd: 20}\n"
         "robot_geometry:\n  tool: {site: tool}\n"
         "obstacles:\n"
         "  ball:\n"
         "    type: sphere\n    pos: [0, 0, 1.2]\n    radius: 0.1\n"
         "    motion: {csv: \"" +
         csv +
         "\"}\n"
         "collision:\n  - {robot: tool, obstacle: ball}\n"
         "safety: {method: reference_governor}\n";
}

TEST(TaskSpaceMotion, ACsvPathMovesTheObstacle) {
  SAFETWIST_SKIP_WITHOUT_MUJOCO();
  // x = 0.1 t: positions only, a natural spline, exact for a straight line.
  const std::filesystem::path csv =
      std::filesystem::temp_directory_path() / "safetwist_task_space_path.csv";
  std::ofstream(csv) << "t, q1, q2, q3\n0, 0, 0, 0\n5, 0.5, 0, 0\n10, 1.0, 0, 0\n";
  const Scenario s = loadScenarioFromString(scenarioWithPath(csv.string()), "motion.yaml");
  EXPECT_NE(std::find(s.input_files.begin(), s.input_files.end(), csv.string()),
            s.input_files.end());
  std::unique_ptr<safety::BarrierGroup> group = s.task_space_hard->clone();
  Vector h(1);
  for (double t : {0.0, 2.0, 7.5}) {
    group->values(Vector::Zero(3), t, h);
    const double x = 0.1 * t;  // the ball's centre (x, 0, 1.2), the tool at (0, 0, 0.86)
    EXPECT_NEAR(h[0], std::sqrt(x * x + 0.34 * 0.34) - 0.1, 1e-12) << "t = " << t;
  }
  std::filesystem::remove(csv);
}

TEST(TaskSpaceMotion, ATableThatCannotBeReadIsRefusedAtTheKey) {
  SAFETWIST_SKIP_WITHOUT_MUJOCO();
  try {
    loadScenarioFromString(scenarioWithPath("/nonexistent/path.csv"), "motion.yaml");
    FAIL() << "a missing path table was accepted";
  } catch (const ScenarioError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("motion.yaml:14:19:"), std::string::npos) << message;
    EXPECT_NE(message.find("obstacles.ball.motion.csv"), std::string::npos) << message;
    EXPECT_NE(message.find("/nonexistent/path.csv"), std::string::npos) << message;
  }
}

}  // namespace
}  // namespace safetwist::scenario
