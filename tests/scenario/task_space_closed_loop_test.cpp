// Task-space barriers in closed loop on the Panda (models/panda.xml, MuJoCo dynamics for
// the plant and the controller): a desired trajectory that takes the hand (a 5 cm sphere
// about the flange) through a table, and one that meets a sphere moving along a sum of
// sines. Without a safety stage the barrier (margin 2 cm) is violated; the reference
// governor and the CBF filter (acceleration metric) keep it. The runs are deterministic:
// each figure is bounded on both sides at the precision the comment prints it.

#include <algorithm>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "safetwist/scenario/scenario.hpp"
#include "safetwist/sim/simulator.hpp"

#include "support/mujoco.hpp"

namespace safetwist::scenario {
namespace {

const std::string kPanda = std::string(SAFETWIST_SOURCE_DIR) + "/models/panda.xml";
constexpr double kMargin = 0.02;

// 5 s at 1 kHz: the paper's smooth trajectory about q0 (two half cycles from 0.5 s), which
// lowers the flange from 0.594 m to 0.476 m at 2.6 s.
std::string pandaScenario(const std::string& obstacle) {
  return "name: case\n"
         "duration: 5.0\n"
         "control_rate: 1000.0\n"
         "integrator: {method: rk4, substeps: 1}\n"
         "robot: {type: mujoco, file: " +
         kPanda +
         "}\n"
         "controller_model: {type: mujoco, file: " +
         kPanda +
         "}\n"
         "initial_state:\n"
         "  q: [0.0, -0.3, 0.0, -2.0, 0.0, 1.8, 0.8]\n"
         "trajectory: {type: paper, amplitude: [0.3, 0.4, 0.2, 0.3, 0.2, 0.2, 0.2], start: 0.5, "
         "omega: 1.5, half_cycles: 2, offset: [0.0, -0.3, 0.0, -2.0, 0.0, 1.8, 0.8]}\n"
         "controller: {type: adaptive_super_twisting, c: 50, alpha: 30, rho: 50, kappa: 0.01, "
         "sigma0: 0.2, gamma_min: 0}\n"
         "robot_geometry:\n"
         "  hand: {site: flange, radius: 0.05}\n"
         "obstacles:\n"
         "  obstacle: " +
         obstacle +
         "\n"
         "collision:\n"
         "  - {robot: hand, obstacle: obstacle, margin: 0.02}\n"
         "safety: {method: none}\n";
}

// A table top at z = 0.45 m: 9.4 cm below the hand at q0, 2.4 cm above its lowest point.
const std::string kTable = "{type: half_space, normal: [0, 0, 1], offset: 0.45}";
// A ball of 6 cm on the hand's path, swaying by 5 cm in x and 10 cm in y at 0.3 Hz.
const std::string kMovingBall =
    "{type: sphere, pos: [0.5, 0.35, 0.52], radius: 0.06, motion: {sines: [{amplitude: "
    "[0.05, 0.1, 0.0], frequency: 0.3}]}}";

struct Outcome {
  double min_distance = 0.0;    // m, over every logged tick
  double violation_time = 0.0;  // s with distance < margin
};

Outcome run(const std::string& obstacle, const std::vector<std::string>& overrides) {
  const Scenario s = loadScenarioFromString(pandaScenario(obstacle), "case.yaml", overrides);
  auto simulator = s.makeSimulator();
  EXPECT_EQ(simulator->run(), Status::kOk);
  const sim::SimulationLog& log = simulator->log();
  const std::vector<std::string>& columns = log.columns();
  const auto it = std::find(columns.begin(), columns.end(), "phi_hand-obstacle");
  EXPECT_NE(it, columns.end());
  Outcome out;
  if (it == columns.end()) return out;
  const int column = static_cast<int>(it - columns.begin());
  double worst = -1e300;
  long violating = 0;
  for (long k = 0; k < log.rows(); ++k) {
    const double phi = log.at(k, column);  // margin - distance
    worst = std::max(worst, phi);
    if (phi > 0.0) ++violating;
  }
  out.min_distance = kMargin - worst;
  out.violation_time = static_cast<double>(violating) * simulator->controlPeriod();
  return out;
}

void expectWithin(double value, double low, double high, const std::string& what) {
  EXPECT_GE(value, low) << what;
  EXPECT_LE(value, high) << what;
}

const std::vector<std::string> kNone = {"safety.method=none"};
const std::vector<std::string> kGovernor = {"safety.method=reference_governor"};
const std::vector<std::string> kCbf = {"safety.method=cbf_qp", "safety.metric=acceleration"};

TEST(TaskSpaceClosedLoop, TheGovernorAndTheCbfFilterKeepTheHandAboveTheTable) {
  SAFETWIST_SKIP_WITHOUT_MUJOCO();
  // Without a stage the hand goes 4.43 cm past the margin, 2.43 cm into the table, for
  // 1.546 s; the governor holds the distance at the margin to 1 um, the CBF filter to 2 um
  // above it (min distances 0.020000 and 0.020002 m).
  const Outcome none = run(kTable, kNone);
  expectWithin(none.min_distance, -0.02435, -0.02425, "none: min distance");
  expectWithin(none.violation_time, 1.5455, 1.5465, "none: violation time");
  const Outcome governor = run(kTable, kGovernor);
  expectWithin(governor.min_distance, 0.0199995, 0.0200005, "governor: min distance");
  EXPECT_EQ(governor.violation_time, 0.0);
  const Outcome cbf = run(kTable, kCbf);
  expectWithin(cbf.min_distance, 0.0200015, 0.0200025, "cbf_qp: min distance");
  EXPECT_EQ(cbf.violation_time, 0.0);
}

TEST(TaskSpaceClosedLoop, TheGovernorKeepsTheHandOffAMovingBall) {
  SAFETWIST_SKIP_WITHOUT_MUJOCO();
  // Without a stage the hand enters the ball 7.81 cm deep (distance -0.0781 m) and stays
  // within the margin for 0.663 s; the governor (which sees h_t, the ball's motion) keeps
  // 2.084 cm, the CBF filter 2.102 cm.
  const Outcome none = run(kMovingBall, kNone);
  expectWithin(none.min_distance, -0.07815, -0.07805, "none: min distance");
  expectWithin(none.violation_time, 0.6625, 0.6635, "none: violation time");
  const Outcome governor = run(kMovingBall, kGovernor);
  expectWithin(governor.min_distance, 0.020835, 0.020845, "governor: min distance");
  EXPECT_EQ(governor.violation_time, 0.0);
  const Outcome cbf = run(kMovingBall, kCbf);
  expectWithin(cbf.min_distance, 0.021015, 0.021025, "cbf_qp: min distance");
  EXPECT_EQ(cbf.violation_time, 0.0);
}

}  // namespace
}  // namespace safetwist::scenario
