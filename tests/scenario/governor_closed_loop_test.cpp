// The reference governor (issue 5) in closed loop on the shipped scenarios, against the
// paper's shaper with the same controller and gains. Bounds: the hard bound 0, the issue's
// targets (error and torque variation at least 2x lower), and each figure the README
// prints for these runs, on both sides at the precision it is printed (the runs are
// deterministic).

#include <gtest/gtest.h>

#include "safetwist/scenario/scenario.hpp"
#include "safetwist/sim/metrics.hpp"

namespace safetwist::scenario {
namespace {

const std::string kDir = std::string(SAFETWIST_SOURCE_DIR) + "/scenarios/";

sim::Metrics run(const std::string& file, const std::vector<std::string>& overrides) {
  const Scenario s = loadScenario(kDir + file, overrides);
  auto simulator = s.makeSimulator();
  EXPECT_EQ(simulator->run(), Status::kOk);
  return sim::computeMetrics(simulator->log(), simulator->constraints(),
                             simulator->controlPeriod());
}

/// Expects `value` within [low, high]: a printed figure's rounding interval.
void expectWithin(double value, double low, double high, const std::string& what) {
  EXPECT_GE(value, low) << what;
  EXPECT_LE(value, high) << what;
}

const std::string kGovernor = "safety={method: reference_governor}";
const std::string kGuard = "controller.gamma_min=0";

/// Both constraints of paper.yaml with tolerance delta (--set cannot index a list: the
/// list is rewritten).
std::string tolerance(const std::string& delta) {
  return "constraints=[{w: [1, 1, 1], b: -3, tolerance: " + delta +
         "}, {w: [-1, -1, -1], b: -3, tolerance: " + delta + "}]";
}

TEST(GovernorClosedLoop, HoldsThePaperScenarioDownToTheReadmesSmallestDelta) {
  // README: with the guarded law the governor holds the hard bound down to delta = 0.0086
  // (margin's bisection on [0, 0.2] in 9 steps: held at 22/512 * 0.2 = 0.00859375, printed
  // 0.00859), and fails one bisection step below, at 21/512 * 0.2 = 0.008203125.
  const sim::Metrics printed = run("paper.yaml", {kGuard, tolerance("0.0086"), kGovernor});
  const sim::Metrics held = run("paper.yaml", {kGuard, tolerance("0.00859375"), kGovernor});
  const sim::Metrics below = run("paper.yaml", {kGuard, tolerance("0.008203125"), kGovernor});
  EXPECT_LE(printed.max_constraint_value, 0.0);
  EXPECT_EQ(printed.violation_time, 0.0);
  EXPECT_LE(held.max_constraint_value, 0.0);
  EXPECT_EQ(held.violation_time, 0.0);
  EXPECT_GT(below.max_constraint_value, 0.0);
  EXPECT_GT(below.violation_time, 0.0);
  // The target delta = 0.03: the governor holds it, the paper's shaper with the
  // same law (which needs 0.079) breaks the bound.
  EXPECT_LE(run("paper.yaml", {kGuard, tolerance("0.03"), kGovernor}).max_constraint_value, 0.0);
  EXPECT_GT(run("paper.yaml", {kGuard, tolerance("0.03")}).max_constraint_value, 0.0);
}

TEST(GovernorClosedLoop, HalvesErrorAndVariationAtThePapersDelta) {
  // With the paper's delta = 0.1, the same controller and gains: at least 2x lower rms error
  // and torque variation, and smaller sliding-mode transients. README table (guarded law):
  // governor max phi -0.0892, rms error to q_r 0.00467 and to q_d* 0.00629 rad, variation
  // 12.1 N m/s, max ||sigma|| 1.11; shaper -0.0211, 0.0113, 0.0113, 27.2, 2.37.
  const sim::Metrics g = run("paper.yaml", {kGuard, kGovernor});
  const sim::Metrics p = run("paper.yaml", {kGuard});
  EXPECT_LE(g.max_constraint_value, 0.0);
  EXPECT_LT(2.0 * g.rms_tracking_error, p.rms_tracking_error);
  EXPECT_LT(2.0 * g.torque_variation, p.torque_variation);
  EXPECT_LT(g.max_sigma_norm, p.max_sigma_norm);
  expectWithin(g.max_constraint_value, -0.08925, -0.08915, "governor: max phi");
  expectWithin(g.rms_tracking_error, 0.004665, 0.004675, "governor: rms error to q_r");
  expectWithin(g.rms_safe_tracking_error, 0.006285, 0.006295, "governor: rms error to q_d*");
  expectWithin(g.torque_variation, 12.05, 12.15, "governor: torque variation");
  expectWithin(g.max_sigma_norm, 1.105, 1.115, "governor: max ||sigma||");
  expectWithin(p.max_constraint_value, -0.02115, -0.02105, "shaper: max phi");
  expectWithin(p.rms_tracking_error, 0.01125, 0.01135, "shaper: rms error to q_r");
  expectWithin(p.rms_safe_tracking_error, 0.01125, 0.01135, "shaper: rms error to q_d*");
  expectWithin(p.torque_variation, 27.15, 27.25, "shaper: torque variation");
  expectWithin(p.max_sigma_norm, 2.365, 2.375, "shaper: max ||sigma||");
}

TEST(GovernorClosedLoop, KeepsTheConstraintUnderTorqueLimitsWhereTheShaperBreaksIt) {
  // robust-delay-saturation: a one-tick delay and 15/8/4 N m limits. The shaper's q_r' jump
  // needs more braking torque than the limits allow (measured +0.0078 with PD, +0.018 with
  // the guarded law); the governor's C1 reference does not (-0.0995, -0.091).
  struct Case {
    std::string controller;
    double shaped_low, shaped_high, governed_low, governed_high;  // the printed intervals
  };
  for (const Case& c :
       {Case{kGuard, 0.0175, 0.0185, -0.0915, -0.0905},
        Case{"controller={type: pd, kp: 2500, kd: 100}", 0.00775, 0.00785, -0.09955, -0.09945}}) {
    const double shaped = run("robust-delay-saturation.yaml", {c.controller}).max_constraint_value;
    const double governed =
        run("robust-delay-saturation.yaml", {c.controller, kGovernor}).max_constraint_value;
    EXPECT_GT(shaped, 0.0) << c.controller;
    EXPECT_LE(governed, 0.0) << c.controller;
    expectWithin(shaped, c.shaped_low, c.shaped_high, c.controller + ": shaper");
    expectWithin(governed, c.governed_low, c.governed_high, c.controller + ": governor");
  }
}

TEST(GovernorClosedLoop, VelocityLimitOnTheReferenceHolds) {
  // |q_r,i'| <= 0.3 rad/s (q_d' reaches 2 omega q0_1 = 1.18 rad/s on joint 1, in the
  // oscillation; 0.59 in the ramps): the logged q_r' respects it
  // exactly (to rounding), and the run still keeps the position constraint.
  const Scenario s = loadScenario(
      kDir + "paper.yaml", {kGuard, "safety={method: reference_governor, velocity_limit: 0.3}"});
  auto simulator = s.makeSimulator();
  ASSERT_EQ(simulator->run(), Status::kOk);
  const auto& log = simulator->log();
  double fastest = 0.0, fastest_desired = 0.0;
  for (long k = 1; k < log.rows(); ++k) {
    for (int j = 0; j < 3; ++j) {
      fastest = std::max(fastest, std::abs(log.at(k, log.qrDot() + j)));
      fastest_desired =
          std::max(fastest_desired,
                   std::abs(log.at(k, log.qd() + j) - log.at(k - 1, log.qd() + j)) * 1000.0);
    }
  }
  expectWithin(fastest_desired, 1.175, 1.185, "max |q_d'| by differences");
  EXPECT_LE(fastest, 0.3 + 1e-12);
  EXPECT_LE(sim::computeMetrics(log, simulator->constraints(), simulator->controlPeriod())
                .max_constraint_value,
            0.0);
}

TEST(GovernorClosedLoop, KeepsTheTipOnItsSideOfTheWall) {
  // scenarios/planar-wall.yaml: the tip's y <= 0.8 m, a nonlinear constraint in q, measured
  // in the log as phi = y_tip - 0.8. Without a safety stage q_d drives the tip 0.29 m
  // through the wall; the governor keeps it out with its 2 cm margin, 0.013 m short of it
  // (README).
  const sim::Metrics open = run("planar-wall.yaml", {"safety.method=none"});
  const sim::Metrics governed = run("planar-wall.yaml", {});
  expectWithin(open.max_constraint_value, 0.285, 0.295, "no safety stage");
  EXPECT_LE(governed.max_constraint_value, 0.0);
  expectWithin(governed.max_constraint_value, -0.0135, -0.0125, "governor");
  // The CBF filter keeps it too (the tip barrier through the controller's model), 0.0035 m
  // short, with an error to q_r = q_d of 0.54 rad rms (README).
  const sim::Metrics cbf =
      run("planar-wall.yaml", {"safety={method: cbf_qp, metric: acceleration}"});
  EXPECT_LE(cbf.max_constraint_value, 0.0);
  expectWithin(cbf.max_constraint_value, -0.00355, -0.00345, "cbf_qp");
  expectWithin(cbf.rms_tracking_error, 0.535, 0.545, "cbf_qp: rms error");
  // The projecting stages take linear joint constraints only, and say so.
  EXPECT_THROW(loadScenario(kDir + "planar-wall.yaml", {"safety.method=reference_shaping"}),
               ScenarioError);
}

TEST(CbfQpClosedLoop, KeepsAJointVelocityLimitOnThePlant) {
  // paper-nominal with PD: q_d' reaches 1.18 rad/s, and so does q' without a safety stage;
  // cbf_qp with |q_i'| <= 0.3 holds the measured q' to the limit up to the sampling
  // (measured 0.300028: 3e-5 above it).
  auto fastest = [](const std::vector<std::string>& overrides) {
    const Scenario s = loadScenario(kDir + "paper-nominal.yaml", overrides);
    auto simulator = s.makeSimulator();
    EXPECT_EQ(simulator->run(), Status::kOk);
    double v = 0.0;
    for (long k = 0; k < simulator->log().rows(); ++k) {
      for (int j = 0; j < 3; ++j)
        v = std::max(v, std::abs(simulator->log().at(k, simulator->log().qDot() + j)));
    }
    return v;
  };
  const std::string pd = "controller={type: pd, kp: 2500, kd: 100}";
  expectWithin(fastest({pd, "safety.method=none"}), 1.175, 1.185, "open loop");
  expectWithin(fastest({pd, "safety={method: cbf_qp, velocity_limit: 0.3}"}) - 0.3, 2.5e-5, 3.5e-5,
               "cbf_qp: excess over the limit");
}

}  // namespace
}  // namespace safetwist::scenario
