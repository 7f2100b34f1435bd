// The comparison of issue 3: method names resolve to scenario changes, and the methods
// behave as their definitions say on the shipped paper scenarios. Closed-loop bounds are
// physical (the hard bound 0, the tightened bound -delta = -0.1) or, for a figure the README
// (or a comment here) prints, both sides of that figure at the precision it is printed: the
// runs are deterministic.

#include "safetwist/scenario/comparison.hpp"

#include <gtest/gtest.h>

#include "safetwist/registry/builtin.hpp"
#include "safetwist/sim/metrics.hpp"

namespace safetwist::scenario {
namespace {

/// Expects `value` within [low, high]: a printed figure's rounding interval.
void expectWithin(double value, double low, double high, const std::string& what) {
  EXPECT_GE(value, low) << what;
  EXPECT_LE(value, high) << what;
}

const std::string kPaper = std::string(SAFETWIST_SOURCE_DIR) + "/scenarios/paper.yaml";
const std::string kNominal = std::string(SAFETWIST_SOURCE_DIR) + "/scenarios/paper-nominal.yaml";

/// Loads `path` turned into `method`, as `safetwist compare` does.
Scenario methodScenario(const std::string& path, const std::string& method,
                        const std::vector<std::string>& overrides = {}) {
  const Scenario base = loadScenario(path, overrides);
  std::vector<std::string> all = overrides;
  const std::vector<ComparisonMethod> resolved = resolveMethods(base, {method});
  all.insert(all.end(), resolved.front().overrides.begin(), resolved.front().overrides.end());
  return loadScenario(path, all);
}

sim::Metrics runMethod(const std::string& path, const std::string& method,
                       const std::vector<std::string>& overrides = {}) {
  const Scenario s = methodScenario(path, method, overrides);
  auto simulator = s.makeSimulator();
  EXPECT_EQ(simulator->run(), Status::kOk) << method;
  return sim::computeMetrics(simulator->log(), simulator->constraints(),
                             simulator->controlPeriod());
}

TEST(ComparisonMethods, EveryDefaultMethodLoadsAsNamed) {
  const Scenario base = loadScenario(kPaper);
  const std::vector<std::string> names = defaultMethods(base);
  ASSERT_EQ(names.size(), controllerPresets().size() + 5);
  for (const ComparisonMethod& m : resolveMethods(base, names)) {
    const Scenario s = methodScenario(kPaper, m.name);
    const std::string expected_type = m.controller == "sliding_mode_boundary_layer" ? "sliding_mode"
                                      : m.controller == "adaptive_super_twisting_guarded"
                                          ? "adaptive_super_twisting"
                                          : m.controller;
    EXPECT_EQ(s.controller.type(), expected_type) << m.name;
    EXPECT_EQ(s.controller.build(s.controller_model->clone())->typeName(), expected_type) << m.name;
    EXPECT_EQ(s.safety.method(), m.safety == "cbf_qp_acceleration" ? "cbf_qp" : m.safety) << m.name;
  }
}

// Every registered stage has a preset, every preset's block loads as that stage, and the
// presets keep compare's order.
TEST(ComparisonMethods, EverySafetyStageHasAPresetThatLoadsAsIt) {
  for (const safety::SafetyStageEntry& stage : registry::safetyStages().entries()) {
    EXPECT_FALSE(stage.presets.empty()) << stage.name;
    EXPECT_FALSE(stage.summary.empty()) << stage.name;
    EXPECT_FALSE(stage.documentation.empty()) << stage.name;
    for (const safety::StagePreset& preset : stage.presets) {
      const Scenario s = methodScenario(kPaper, "scenario+" + preset.name);
      EXPECT_EQ(s.safety.method(), stage.name) << preset.name;
      EXPECT_EQ(s.safety.stage, &stage) << preset.name;
    }
  }
  EXPECT_EQ(safetyPresets(),
            (std::vector<std::string>{"reference_shaping", "reference_governor", "cbf_qp",
                                      "cbf_qp_acceleration", "clamp", "none"}));
  const Scenario acceleration = methodScenario(kPaper, "scenario+cbf_qp_acceleration");
  EXPECT_EQ(acceleration.safety.parameters.word("metric"), "acceleration");
}

TEST(ComparisonMethods, PresetsShareTheScenarioSurface) {
  // PD gets both poles of s^2 + kd s + kp at -c = -50: kp = c^2, kd = 2c.
  const Scenario pd = methodScenario(kPaper, "pd+none");
  ASSERT_EQ(pd.controller.parameters.entries().size(), 2u);
  EXPECT_EQ(pd.controller.parameters.entries()[0].first, "kp");
  EXPECT_EQ(pd.controller.parameters.entries()[0].second.numbers, Vector::Constant(3, 2500.0));
  EXPECT_EQ(pd.controller.parameters.entries()[1].second.numbers, Vector::Constant(3, 100.0));
  // The guarded law is the file's law plus gamma_min = 0; the plain one drops the guard.
  const Scenario guarded = methodScenario(kPaper, "adaptive_super_twisting_guarded");
  ASSERT_TRUE(guarded.controller.parameters.has("gamma_min"));
  EXPECT_EQ(guarded.controller.parameters.number("gamma_min"), 0.0);
  const Scenario printed =
      methodScenario(kPaper, "adaptive_super_twisting", {"controller.gamma_min=-1"});
  EXPECT_FALSE(printed.controller.parameters.has("gamma_min"));
  EXPECT_EQ(printed.safety.method(), "reference_shaping");  // "scenario" safety
}

TEST(ComparisonMethods, UnknownAndDuplicateNamesAreErrors) {
  const Scenario base = loadScenario(kPaper);
  auto message = [&](const std::vector<std::string>& names) {
    try {
      resolveMethods(base, names);
    } catch (const ScenarioError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message({"nosuch+none"}).find("unknown controller 'nosuch'"), std::string::npos);
  EXPECT_NE(message({"pd+shaping"}).find("unknown safety stage 'shaping'"), std::string::npos);
  EXPECT_NE(message({"pd+shaping"}).find("reference_shaping"), std::string::npos);
  EXPECT_NE(message({"pd+none", "pd+none"}).find("listed twice"), std::string::npos);
  EXPECT_NE(message({""}).find("empty"), std::string::npos);
}

TEST(ComparisonMethods, TheScenarioCompareBlockDefinesAndOverridesMethods) {
  const std::vector<std::string> overrides = {
      "compare={methods: [stiff+slow, pd+none], controllers: {stiff: {type: pd, kp: 10000, "
      "kd: 200}, pd: {type: pd, kp: 1, kd: 2}}, safety: {slow: {method: cbf_qp, k0: 25, k1: 10}}}"};
  const Scenario base = loadScenario(kPaper, overrides);
  EXPECT_EQ(defaultMethods(base), (std::vector<std::string>{"stiff+slow", "pd+none"}));
  const Scenario stiff = methodScenario(kPaper, "stiff+slow", overrides);
  EXPECT_EQ(stiff.controller.type(), "pd");
  EXPECT_EQ(stiff.controller.parameters.entries()[0].second.numbers, Vector::Constant(3, 10000.0));
  EXPECT_EQ(stiff.safety.method(), "cbf_qp");
  EXPECT_EQ(stiff.safety.parameters.number("k0"), 25.0);
  EXPECT_EQ(stiff.safety.parameters.number("k1"), 10.0);
  // A name in the block wins over the preset of the same name.
  const Scenario pd = methodScenario(kPaper, "pd+none", overrides);
  EXPECT_EQ(pd.controller.parameters.entries()[0].second.numbers, Vector::Constant(3, 1.0));
  // Names must be one word without '+'.
  EXPECT_THROW(loadScenario(kPaper, {"compare={controllers: {a+b: {type: pd, kp: 1, kd: 1}}}"}),
               ScenarioError);
  EXPECT_THROW(loadScenario(kPaper, {"compare={safety: {x: {k0: 1}}}"}), ScenarioError);
}

TEST(ComparisonTables, CsvAndMarkdownHoldEveryRow) {
  ComparisonRow a;
  a.method = "pd+cbf_qp";
  a.controller_type = "pd";
  a.safety_method = "cbf_qp";
  a.metrics.max_constraint_value = -0.25;
  a.metrics.rms_safe_tracking_error = 0.125;
  ComparisonRow b = a;
  b.method = "pd+none";
  b.status = Status::kNonFiniteOutput;
  const Scenario base = loadScenario(kPaper);
  const std::string csv = comparisonCsv({a, b});
  EXPECT_EQ(csv.substr(0, csv.find('\n')).rfind("method,controller,safety,status,", 0), 0u);
  EXPECT_NE(csv.find("\npd+cbf_qp,pd,cbf_qp,ok,"), std::string::npos);
  EXPECT_NE(csv.find(",-0.25,"), std::string::npos);
  EXPECT_NE(csv.find(",0.125,"), std::string::npos);
  const std::string md = comparisonMarkdown({a, b}, base);
  EXPECT_NE(md.find("| pd+cbf_qp | -0.25 |"), std::string::npos);
  EXPECT_NE(md.find("| pd+none |"), std::string::npos);
  EXPECT_NE(md.find(std::string(toString(Status::kNonFiniteOutput))), std::string::npos);
}

// ---- closed loop on the shipped scenarios -------------------------------------------------

TEST(ComparisonClosedLoop, CbfQpKeepsTheConstraintOnTheNominalPaperScenario) {
  // Perfect model, no disturbance: the CBF condition holds for the plant itself, so
  // h(q) >= 0, i.e. phi <= -delta, up to the sampling of the torque (ZOH over 1 ms).
  for (const char* method : {"scenario+cbf_qp", "pd+cbf_qp", "super_twisting+cbf_qp"}) {
    const sim::Metrics m = runMethod(kNominal, method);
    EXPECT_LE(m.max_constraint_value, 0.0) << method;
    EXPECT_EQ(m.violation_time, 0.0) << method;
    // The paper's law winds its integral up while the filter holds q (measured: it
    // crosses -delta by 2.3e-3 between samples); the laws without that windup stay within
    // 1e-3 of the tightened bound.
    if (std::string(method) != "scenario+cbf_qp") {
      EXPECT_LE(m.max_constraint_value, -0.1 + 1e-3) << method << ": tightened bound";
    } else {
      expectWithin(m.max_constraint_value + 0.1, 2.25e-3, 2.35e-3, "scenario+cbf_qp: crossing");
    }
  }
  // ... and without any safety stage the same runs leave the set by 3 (q_d's excursion;
  // PD on the exact model follows it to 2e-9).
  expectWithin(runMethod(kNominal, "pd+none").max_constraint_value, 3.0 - 1e-6, 3.0 + 1e-6,
               "pd+none: max phi");
}

TEST(ComparisonClosedLoop, TheAccelerationMetricKeepsTheTangentialTracking) {
  // Both metrics enforce the same CBF conditions. Minimising the torque change pushes the
  // arm along the boundary as well (M^-2 w is not along w); minimising the acceleration
  // change corrects only along w, so the error to the safe desired q_d* stays at the
  // level of reference shaping. Measured on the nominal scenario: 2.74 vs 0.0063 rad.
  // README: "tracks q_d* to 0.0063 rad where the torque metric is off by 2.7 rad".
  const sim::Metrics torque = runMethod(kNominal, "pd+cbf_qp");
  const sim::Metrics acceleration = runMethod(kNominal, "pd+cbf_qp_acceleration");
  EXPECT_LE(acceleration.max_constraint_value, -0.1 + 1e-3);
  expectWithin(acceleration.rms_safe_tracking_error, 0.00625, 0.00635, "acceleration metric");
  expectWithin(torque.rms_safe_tracking_error, 2.65, 2.75, "torque metric");
}

TEST(ComparisonClosedLoop, PdOnThePerfectModelTracksToTheSamplingError) {
  // e'' + kd e' + kp e = 0 up to the zero-order hold: the error comes only from q_r''
  // jumps (active-set changes) and the 1 ms hold. Measured rms 7.3e-4 rad (README: 7e-4).
  const sim::Metrics m = runMethod(kNominal, "pd+reference_shaping");
  EXPECT_LE(m.max_constraint_value, 0.0);
  expectWithin(m.rms_tracking_error, 7.25e-4, 7.35e-4, "pd+reference_shaping: rms error");
}

TEST(ComparisonClosedLoop, ClampEatsTheMarginWhereShapingDoesNot) {
  // The clamp keeps q_r' = q_d', which points out of the set while q_d is outside: PD then
  // settles at q = q_r + (q_r' error) / (kp / kd), a steady offset outwards of about
  // |w^T q_d'| / (kp/kd) = 2.4 / 25 per unit normal. Reference shaping has q_r' tangent.
  const sim::Metrics clamp = runMethod(kNominal, "pd+clamp");
  const sim::Metrics shaped = runMethod(kNominal, "pd+reference_shaping");
  // README: with PD "the clamp holds but uses 80 % of the tolerance": max phi <= 0, and
  // 0.1 + max phi in [79.5, 80.5] % of delta = 0.1 (measured -0.0199).
  EXPECT_LE(clamp.max_constraint_value, 0.0);
  EXPECT_EQ(clamp.violation_time, 0.0);
  expectWithin(clamp.max_constraint_value, -0.0205, -0.0195, "pd+clamp: max phi");
  expectWithin(shaped.max_constraint_value, -0.0855, -0.0845, "pd+reference_shaping: max phi");
  EXPECT_GT(clamp.rms_tracking_error, 10.0 * shaped.rms_tracking_error);
  // With the paper's law (integral action) the offset winds up and the hard bound breaks
  // (README table: +0.546, against -0.0084 with shaping).
  expectWithin(runMethod(kPaper, "adaptive_super_twisting+clamp").max_constraint_value, 0.5455,
               0.5465, "adaptive_super_twisting+clamp: max phi");
  expectWithin(runMethod(kPaper, "adaptive_super_twisting+reference_shaping").max_constraint_value,
               -0.00845, -0.00835, "adaptive_super_twisting+reference_shaping: max phi");
}

TEST(ComparisonClosedLoop, PureSignSlidingModeChattersAndTheBoundaryLayerRemovesIt) {
  // README table: HF share 0.801 against 0.0365, torque variation 1.75e+04 against 28.9
  // N m/s ("600 times more").
  const sim::Metrics sgn = runMethod(kPaper, "sliding_mode");
  const sim::Metrics layer = runMethod(kPaper, "sliding_mode_boundary_layer");
  EXPECT_GT(sgn.torque_high_frequency_share, 0.5);
  EXPECT_LT(layer.torque_high_frequency_share, 0.1);
  expectWithin(sgn.torque_high_frequency_share, 0.8005, 0.8015, "sgn: HF share");
  expectWithin(layer.torque_high_frequency_share, 0.03645, 0.03655, "boundary layer: HF share");
  expectWithin(sgn.torque_variation, 1.745e4, 1.755e4, "sgn: torque variation");
  expectWithin(layer.torque_variation, 28.85, 28.95, "boundary layer: torque variation");
  expectWithin(sgn.torque_variation / layer.torque_variation, 550.0, 650.0, "ratio");
}

}  // namespace
}  // namespace safetwist::scenario
