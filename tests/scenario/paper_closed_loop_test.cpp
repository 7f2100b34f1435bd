// The paper's Section 5 simulation, end to end, from the shipped scenario files: the four
// rows of the README's table "The paper's scenario, reproduced". The runs are
// deterministic, so every figure of a row is bounded on both sides at the precision the
// README prints it (a figure printed as 0.0329 must lie in [0.03285, 0.03295]); a change
// that moves any printed figure fails here, and the README is updated with it.

#include <cmath>
#include <cstring>
#include <string>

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

/// Expects `value` to be what the README prints as `printed`: within half a unit of the
/// printed number's last digit, on both sides ("-20.45" -> [-20.455, -20.445]). The
/// half-unit is widened by 1e-9 of itself so that a value exactly on the rounding boundary
/// (which the README may print either way) is not lost to the decimal's binary rounding.
void expectPrinted(double value, const char* printed, const char* what) {
  const char* point = std::strchr(printed, '.');
  const int decimals = point ? static_cast<int>(std::strlen(point + 1)) : 0;
  const double half = 0.5 * std::pow(10.0, -decimals) * (1.0 + 1e-9);
  const double number = std::stod(printed);
  EXPECT_GE(value, number - half) << what << " prints as " << printed;
  EXPECT_LE(value, number + half) << what << " prints as " << printed;
}

/// One row of the README's table, as printed there.
struct Row {
  const char* max_phi;
  const char* violation_time;    // [s]
  const char* rms_error;         // [rad], t >= 1 s
  const char* max_error;         // [rad], t >= 1 s
  const char* rms_torque;        // [N m]
  const char* torque_variation;  // [N m/s]
  const char* gamma_min;
  const char* gamma_max;  // max |gamma_i|
};

void expectRow(const sim::Metrics& m, const Row& row) {
  expectPrinted(m.max_constraint_value, row.max_phi, "max phi(q)");
  expectPrinted(m.violation_time, row.violation_time, "violation time");
  expectPrinted(m.rms_tracking_error, row.rms_error, "rms e");
  expectPrinted(m.max_tracking_error, row.max_error, "max |e|");
  expectPrinted(m.rms_torque, row.rms_torque, "rms tau");
  expectPrinted(m.torque_variation, row.torque_variation, "tau variation");
  expectPrinted(m.gamma_min, row.gamma_min, "gamma min");
  expectPrinted(m.gamma_max, row.gamma_max, "gamma max |.|");
}

TEST(PaperScenario, HardConstraintHoldsWithTheLawAsPrinted) {
  const sim::Metrics m = run(kPaper);
  expectRow(m, {"-0.0084", "0", "0.0329", "0.0931", "5.33", "139.8", "-20.45", "20.68"});
  // The paper's claim: the hard constraint -3 <= q1 + q2 + q3 <= 3 holds over the 70 s.
  EXPECT_LE(m.max_constraint_value, 0.0);
  EXPECT_EQ(m.violation_time, 0.0);
  // ... while the desired trajectory leaves it by 3 (s(q_d) reaches 6).
  EXPECT_NEAR(m.max_desired_constraint_value, 3.0, 1e-6);
  // The law as printed lets gamma change sign.
  EXPECT_LT(m.gamma_min, 0.0);
}

TEST(PaperScenario, WithoutTheSafetyLayerTheConstraintIsViolated) {
  // The same run with the safety stage switched off: s(q) follows s(q_d) to about 6, and
  // the error stays inside the boundary layer, so gamma never leaves 0.
  const sim::Metrics m = run(kPaper, {"safety.method=none"});
  expectRow(m, {"+3.003", "40.0", "0.0015", "0.0028", "0.61", "1.27", "0", "0"});
  EXPECT_EQ(m.gamma_min, 0.0);
  EXPECT_EQ(m.gamma_max, 0.0);
}

TEST(PaperScenario, GammaGuardKeepsGammaNonNegativeAndTightensTracking) {
  const sim::Metrics guarded = run(kPaper, {"controller.gamma_min=0"});
  expectRow(guarded, {"-0.0211", "0", "0.0113", "0.0341", "2.65", "27.2", "0", "14.02"});
  EXPECT_EQ(guarded.violation_time, 0.0);
  EXPECT_EQ(guarded.gamma_min, 0.0);  // the guard: gamma >= 0 exactly
}

TEST(PaperScenario, NominalModelTracksTighterThanTheCrudeModel) {
  const sim::Metrics nominal = run(kNominal);
  expectRow(nominal, {"-0.0650", "0", "0.0036", "0.0118", "4.12", "63.8", "-0.0046", "8.51"});
  EXPECT_EQ(nominal.violation_time, 0.0);
}

}  // namespace
}  // namespace safetwist::scenario
