// The paper's Section 5 simulation, end to end, from the shipped scenario files.
// Bounds are the measured values rounded up, so that a regression is caught; the README
// quotes the measured values.

#include <gtest/gtest.h>

#include "safetwist/scenario/scenario.hpp"
#include "safetwist/sim/metrics.hpp"

namespace safetwist::scenario {
namespace {

const std::string kPaper = std::string(SAFETWIST_SOURCE_DIR) + "/scenarios/paper.yaml";
const std::string kNominal = std::string(SAFETWIST_SOURCE_DIR) + "/scenarios/paper-nominal.yaml";

sim::Metrics run(const std::string& path, const std::vector<std::string>& overrides = {}) {
  const Scenario scenario = loadScenario(path, overrides);
  auto simulator = scenario.makeSimulator();
  EXPECT_EQ(simulator->run(), Status::kOk);
  EXPECT_EQ(simulator->log().rows(), 70001);
  return sim::computeMetrics(simulator->log(), simulator->constraints(),
                             simulator->controlPeriod());
}

TEST(PaperScenario, HardConstraintHoldsWithTheLawAsPrinted) {
  const sim::Metrics m = run(kPaper);
  // The paper's claim: the hard constraint -3 <= q1 + q2 + q3 <= 3 holds over the 70 s.
  EXPECT_LE(m.max_constraint_value, 0.0);
  EXPECT_EQ(m.violation_time, 0.0);
  // ... while the desired trajectory leaves it by 3 (s(q_d) reaches 6).
  EXPECT_NEAR(m.max_desired_constraint_value, 3.0, 1e-6);
  // Tracking after the first second: measured rms 0.033 rad, max 0.093 rad.
  EXPECT_LT(m.rms_tracking_error, 0.04);
  EXPECT_LT(m.max_tracking_error, 0.11);
  // gamma stays bounded, but the law as printed lets it change sign (measured -20.4..20.7).
  EXPECT_LT(m.gamma_max, 30.0);
  EXPECT_LT(m.gamma_min, 0.0);
}

TEST(PaperScenario, WithoutTheSafetyLayerTheConstraintIsViolated) {
  // The same run with the safety stage switched off: s(q) follows s(q_d) to about 6.
  const sim::Metrics m = run(kPaper, {"safety.method=none"});
  EXPECT_GT(m.max_constraint_value, 2.9);
  EXPECT_LT(m.max_constraint_value, 3.1);
  EXPECT_GT(m.violation_time, 30.0);
}

TEST(PaperScenario, GammaGuardKeepsGammaNonNegativeAndTightensTracking) {
  const sim::Metrics printed = run(kPaper);
  const sim::Metrics guarded = run(kPaper, {"controller.gamma_min=0"});
  EXPECT_LE(guarded.max_constraint_value, 0.0);
  EXPECT_GE(guarded.gamma_min, 0.0);
  EXPECT_LT(guarded.rms_tracking_error, printed.rms_tracking_error);
  EXPECT_LT(guarded.torque_variation, printed.torque_variation);
}

TEST(PaperScenario, NominalModelTracksTighterThanTheCrudeModel) {
  const sim::Metrics nominal = run(kNominal);
  EXPECT_LE(nominal.max_constraint_value, 0.0);
  // measured rms 0.0036 rad with the perfect model and no disturbance
  EXPECT_LT(nominal.rms_tracking_error, 0.005);
}

}  // namespace
}  // namespace safetwist::scenario
