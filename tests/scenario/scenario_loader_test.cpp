#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>
#include <future>
#include <regex>

#include <gtest/gtest.h>

#include "safetwist/model/constant_inertia_model.hpp"
#include "safetwist/model/planar3r_lumped.hpp"
#include "safetwist/safety/cbf_qp_filter.hpp"
#include "safetwist/safety/reference_governor.hpp"
#include "safetwist/scenario/comparison.hpp"
#include "safetwist/scenario/run_summary.hpp"
#include "safetwist/scenario/scenario.hpp"
#include "safetwist/sim/metrics.hpp"

#include "support/mujoco.hpp"

namespace safetwist::scenario {
namespace {

const char* kBase = R"(name: small
duration: 0.5
control_rate: 1000
robot:
  type: planar3r_lumped
  theta: [1.0425, 0.4398, 0.1788, 0.1742, 0.02809, 0.04047]
  viscous_friction: 2.6e-4
trajectory:
  type: paper
  amplitude: [1.5, 0.6, 0.9]
controller:
  type: adaptive_super_twisting
  c: 50
  alpha: [2, 2, 2]
  rho: 50
  kappa: 0.01
  sigma0: 0.2
constraints:
  - {w: [1, 1, 1], b: -3, tolerance: 0.1}
safety:
  method: reference_shaping
)";

/// Expects loading to fail with a message that contains every needle.
void expectError(const std::string& yaml, const std::vector<std::string>& needles,
                 const std::vector<std::string>& overrides = {}) {
  try {
    loadScenarioFromString(yaml, "test.yaml", overrides);
    FAIL() << "expected a ScenarioError";
  } catch (const ScenarioError& e) {
    for (const auto& needle : needles) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos)
          << "message: " << e.what() << "\nmissing: " << needle;
    }
  }
}

std::string replace(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return text.replace(at, from.size(), to);
}

TEST(ScenarioLoader, LoadsTheBaseScenario) {
  const Scenario s = loadScenarioFromString(kBase, "test.yaml");
  EXPECT_EQ(s.name, "small");
  EXPECT_EQ(s.robot->dof(), 3);
  EXPECT_EQ(s.settings.q0, Vector::Zero(3));
  EXPECT_EQ(s.controller.parameters.vector("rho"),
            Vector::Constant(3, 50.0));  // a scalar stands for every joint
  EXPECT_EQ(s.controller.parameters.vector("gamma0"), Vector::Zero(3));  // default gamma(0) = 0
  EXPECT_FALSE(s.controller.parameters.has("gamma_min"));  // the law as printed by default
  EXPECT_EQ(s.safety.method(), "reference_shaping");
  EXPECT_EQ(s.constraints.size(), 1u);
  EXPECT_EQ(s.disturbance, nullptr);
  EXPECT_EQ(s.makeSimulator()->tickCount(), 501);
}

TEST(ScenarioLoader, MissingKeyIsNamed) {
  expectError(replace(kBase, "duration: 0.5\n", ""), {"test.yaml:1:1", "duration", "missing"});
  // A gain without a default (pd has none) is required; one with a default is not.
  expectError(replace(kBase, "adaptive_super_twisting", "pd"), {"controller.kp", "missing"});
}

TEST(ScenarioLoader, InitialVelocityReadsInTheOldSpellingToo) {
  // q' is q_dot everywhere; `qdot`, as older scenario files spell it, still reads.
  const Scenario now =
      loadScenarioFromString(kBase, "test.yaml", {"initial_state.q_dot=[0.1, 0, 0]"});
  const Scenario old =
      loadScenarioFromString(kBase, "test.yaml", {"initial_state.qdot=[0.1, 0, 0]"});
  EXPECT_EQ(now.settings.q_dot0, Vector::Unit(3, 0) * 0.1);
  EXPECT_EQ(old.settings.q_dot0, now.settings.q_dot0);
}

TEST(ScenarioLoader, OmittedGainsTakeTheirSchemaDefaults) {
  // The paper's Section 5 gains are the defaults of adaptive_super_twisting.
  const Scenario s =
      loadScenarioFromString(kBase, "test.yaml", {"controller={type: adaptive_super_twisting}"});
  const ParameterValues& p = s.controller.parameters;
  EXPECT_EQ(p.vector("c"), Vector::Constant(3, 50.0));
  EXPECT_EQ(p.vector("alpha"), Vector::Constant(3, 2.0));
  EXPECT_EQ(p.vector("rho"), Vector::Constant(3, 50.0));
  EXPECT_EQ(p.number("kappa"), 0.01);
  EXPECT_EQ(p.number("sigma0"), 0.2);
  EXPECT_EQ(p.vector("gamma0"), Vector::Zero(3));
  EXPECT_FALSE(p.has("gamma_min"));
}

TEST(ScenarioLoader, UnknownKeyIsAnErrorWithAHint) {
  expectError(replace(kBase, "control_rate: 1000", "control_rat: 1000\ncontrol_rate: 1000"),
              {"test.yaml:3:1", "control_rat", "unknown key", "did you mean 'control_rate'"});
  expectError(replace(kBase, "  sigma0: 0.2", "  sigma0: 0.2\n  sigma_0: 0.2"),
              {"controller.sigma_0", "unknown key"});
}

TEST(ScenarioLoader, WronglySizedKeyIsNamedWithExpectedAndFound) {
  expectError(replace(kBase, "alpha: [2, 2, 2]", "alpha: [2, 2]"),
              {"test.yaml:14:10", "controller.alpha", "expected 3 values", "got 2"});
  expectError(replace(kBase, "theta: [1.0425, 0.4398, 0.1788, 0.1742, 0.02809, 0.04047]",
                      "theta: [1.0425, 0.4398]"),
              {"robot.theta", "expected 6 values", "got 2"});
  expectError(replace(kBase, "w: [1, 1, 1]", "w: [1, 1]"), {"constraints[1].w", "got 2"});
}

TEST(ScenarioLoader, WrongTypesAndRangesAreNamed) {
  expectError(replace(kBase, "duration: 0.5", "duration: soon"), {"duration", "'soon'"});
  expectError(replace(kBase, "duration: 0.5", "duration: -1"), {"duration", "> 0"});
  expectError(replace(kBase, "  c: 50", "  c: 0"), {"controller.c", "> 0"});
  expectError(replace(kBase, "  kappa: 0.01", "  kappa: -1"), {"kappa", ">= 0"});
  expectError(replace(kBase, "tolerance: 0.1", "tolerance: -0.1"), {"tolerance", ">= 0"});
  expectError(replace(kBase, "type: paper", "type: papr"),
              {"trajectory.type", "expected one of", "did you mean 'paper'"});
  expectError(replace(kBase, "method: reference_shaping", "method: magic"), {"safety.method"});
  expectError(replace(kBase, "control_rate: 1000", "control_rate: .nan"),
              {"control_rate", "finite"});
}

TEST(ScenarioLoader, EmptyConstraintSetIsRejected) {
  expectError(replace(kBase, "  - {w: [1, 1, 1], b: -3, tolerance: 0.1}",
                      "  - {w: [1, 1, 1], b: -3, tolerance: 0.1}\n"
                      "  - {w: [-1, -1, -1], b: 3.5, tolerance: 0}"),
              {"constraints"});
}

TEST(ScenarioLoader, InitialStateOutsideTheHardSetIsRejected) {
  expectError(std::string(kBase) + "initial_state: {q: [2, 1, 1]}\n",
              {"initial_state.q", "violates constraint 1"});
}

TEST(ScenarioLoader, OverridesApplyBeforeValidation) {
  const Scenario off = loadScenarioFromString(kBase, "test.yaml", {"safety.method=none"});
  EXPECT_EQ(off.safety.method(), "none");
  const Scenario guarded =
      loadScenarioFromString(kBase, "test.yaml", {"controller.gamma_min=0", "duration=2"});
  ASSERT_TRUE(guarded.controller.parameters.has("gamma_min"));
  EXPECT_EQ(guarded.controller.parameters.number("gamma_min"), 0.0);
  EXPECT_EQ(guarded.settings.duration, 2.0);
  // A new nested key is created.
  const Scenario moved =
      loadScenarioFromString(kBase, "test.yaml", {"initial_state.q=[0.1, 0, 0]"});
  EXPECT_EQ(moved.settings.q0[0], 0.1);
  expectError(kBase, {"--set", "KEY=VALUE"}, {"safety.method"});
  expectError(kBase, {"test.yaml: --set controller.c=-5: controller.c: expected > 0"},
              {"controller.c=-5"});
  expectError(kBase, {"controller.gain", "unknown key"}, {"controller.gain=3"});
}

TEST(ScenarioLoader, EveryControllerTypeLoadsAndNamesItsBadGains) {
  const std::string ast_block =
      "controller:\n  type: adaptive_super_twisting\n  c: 50\n"
      "  alpha: [2, 2, 2]\n  rho: 50\n  kappa: 0.01\n  sigma0: 0.2\n";
  auto with = [&](const std::string& block) { return replace(kBase, ast_block, block); };
  const Scenario pd = loadScenarioFromString(
      with("controller: {type: pd, kp: [2500, 2500, 2500], kd: 100}\n"), "test.yaml");
  EXPECT_EQ(pd.controller.type(), "pd");
  EXPECT_EQ(pd.controller.build(pd.controller_model->clone())->typeName(), std::string("pd"));
  EXPECT_EQ(pd.controller.parameters.entries()[1].second.numbers,
            Vector::Constant(3, 100.0));  // broadcast
  const Scenario smc = loadScenarioFromString(
      with("controller: {type: sliding_mode, c: 50, k: 5, phi: 0.05}\n"), "test.yaml");
  EXPECT_EQ(smc.controller.build(smc.controller_model->clone())->typeName(),
            std::string("sliding_mode"));
  const Scenario stp = loadScenarioFromString(
      with("controller: {type: shtessel_adaptive_super_twisting, c: 50, alpha0: 2, omega1: 20,"
           " gamma1: 2, mu: 0.05, epsilon: 1, alpha_m: 1, eta: 1}\n"),
      "test.yaml");
  EXPECT_EQ(stp.controller.build(stp.controller_model->clone())->typeName(),
            std::string("shtessel_adaptive_super_twisting"));
  // A gain the controller rejects is reported at its own key, with line and column.
  expectError(with("controller:\n  type: pd\n  kp: 2500\n  kd: -1\n"),
              {"test.yaml:14:7", "controller.kd", "> 0"});
  expectError(with("controller: {type: shtessel_adaptive_super_twisting, c: 50, alpha0: 0.5,"
                   " omega1: 20, gamma1: 2, mu: 0.05, epsilon: 1, alpha_m: 1, eta: 1}\n"),
              {"controller.alpha0", "alpha_m"});
  expectError(with("controller: {type: pd, kp: 1, kd: 1, c: 5}\n"),
              {"controller.c", "unknown key"});
  expectError(with("controller: {type: pid, kp: 1}\n"), {"controller.type", "pd"});
}

TEST(ScenarioLoader, SafetyMethodsAndTheirKeys) {
  const Scenario cbf = loadScenarioFromString(
      replace(kBase, "  method: reference_shaping\n",
              "  method: cbf_qp\n  k0: 25\n  k1: 10\n  metric: acceleration\n"),
      "test.yaml");
  EXPECT_EQ(cbf.safety.method(), "cbf_qp");
  EXPECT_EQ(cbf.safety.parameters.number("k0"), 25.0);
  EXPECT_EQ(cbf.safety.parameters.word("metric"), "acceleration");
  auto sim = cbf.makeSimulator();
  ASSERT_NE(sim->torqueStage(), nullptr);
  EXPECT_EQ(sim->referenceStage(), nullptr);
  // The stage built is the one the keys describe.
  const auto* filter = dynamic_cast<const safety::CbfQpFilter*>(sim->torqueStage());
  ASSERT_NE(filter, nullptr);
  EXPECT_EQ(filter->settings().k0, 25.0);
  EXPECT_EQ(filter->settings().k1, 10.0);
  EXPECT_EQ(filter->settings().metric, safety::CbfQpMetric::kAcceleration);
  const Scenario clamp = loadScenarioFromString(kBase, "test.yaml", {"safety.method=clamp"});
  EXPECT_EQ(clamp.makeSimulator()->referenceStage()->typeName(), std::string("clamp"));
  // k1^2 >= 4 k0 is checked at load, at the key.
  expectError(replace(kBase, "  method: reference_shaping\n", "  method: cbf_qp\n  k1: 1\n"),
              {"test.yaml:", "safety.k1", "k1^2 >= 4 k0"});
  // Keys of another method are unknown.
  expectError(kBase, {"safety.k0", "unknown key"}, {"safety.k0=4"});
  expectError(kBase, {"safety.method", "cbf_qp"}, {"safety.method=cbf"});
  expectError(replace(kBase, "constraints:\n  - {w: [1, 1, 1], b: -3, tolerance: 0.1}\n", ""),
              {"safety.method", "needs at least one entry"}, {"safety.method=clamp"});
}

// A stage's check across parameters (or against the control period), made by its
// constructor, is placed at the key's line and column; a schema bound of a list at the entry.
TEST(ScenarioLoader, AStageCheckAcrossParametersIsAtItsKey) {
  auto with = [](const std::string& block) {
    return replace(kBase, "  method: reference_shaping\n", block);
  };
  // k1^2 >= 4 k0 (CbfQpFilter): k1 is on line 23.
  expectError(with("  method: cbf_qp\n  k0: 100\n  k1: 19\n"),
              {"test.yaml:23:7: safety.k1: expected k1^2 >= 4 k0", "got k1 = 19, k0 = 100",
               "(hint: k1 = 2 lambda, k0 = lambda^2)"});
  // lambda dt <= 2 and mu dt <= 1 (ReferenceGovernor, dt = 1 ms from control_rate).
  expectError(with("  method: reference_governor\n  position_rate: 2001\n"),
              {"test.yaml:22:18: safety.position_rate: expected position_rate * control_period "
               "<= 2, got 2001"});
  expectError(with("  method: reference_governor\n  braking_rate: 1000.5\n"),
              {"test.yaml:22:17: safety.braking_rate: expected braking_rate * control_period "
               "<= 1, got 1000.5"});
  EXPECT_NO_THROW(loadScenarioFromString(
      with("  method: reference_governor\n  position_rate: 2000\n  braking_rate: 1000\n"),
      "test.yaml"));
  // Through --set: at the assignment.
  expectError(kBase, {"--set", "safety.k1", "k1^2 >= 4 k0"}, {"safety={method: cbf_qp, k1: 1}"});
  // A schema bound on one entry of a list: at that entry, with the hint.
  expectError(with("  method: cbf_qp\n  velocity_limit: [1, -2, 3]\n"),
              {"test.yaml:22:23: safety.velocity_limit[2]: expected > 0, got -2",
               "(hint: omit the key for no limit)"});
}

TEST(ScenarioLoader, ReferenceGovernorKeys) {
  const Scenario g = loadScenarioFromString(
      kBase, "test.yaml",
      {"safety={method: reference_governor, stiffness: [100, 200, 300], damping: 20, "
       "position_rate: 5, velocity_limit: 0.5, acceleration_limit: [3, 4, 5]}"});
  EXPECT_EQ(g.safety.method(), "reference_governor");
  EXPECT_EQ(g.safety.parameters.vector("stiffness"), Eigen::Vector3d(100, 200, 300));
  EXPECT_EQ(g.safety.parameters.vector("damping"), Vector::Constant(3, 20.0));
  EXPECT_EQ(g.safety.parameters.number("position_rate"), 5.0);
  EXPECT_EQ(g.safety.parameters.vector("velocity_limit"), Vector::Constant(3, 0.5));
  auto sim = g.makeSimulator();
  ASSERT_NE(sim->referenceStage(), nullptr);
  EXPECT_EQ(sim->referenceStage()->typeName(), std::string("reference_governor"));
  const auto* governor = dynamic_cast<const safety::ReferenceGovernor*>(sim->referenceStage());
  ASSERT_NE(governor, nullptr);
  EXPECT_EQ(governor->settings().control_period, 1e-3);  // from control_rate
  EXPECT_EQ(governor->settings().stiffness, Eigen::Vector3d(100, 200, 300));
  EXPECT_EQ(governor->settings().braking_rate, 10.0);  // the schema's default
  // The stage's limits reach the constraints it keeps.
  EXPECT_EQ(governor->constraints().velocityLimits(), Vector::Constant(3, 0.5));
  EXPECT_EQ(governor->constraints().accelerationLimits(), Eigen::Vector3d(3, 4, 5));
  // Limits alone are enough without constraints; a bad setting is named.
  const std::string no_constraints =
      replace(kBase, "constraints:\n  - {w: [1, 1, 1], b: -3, tolerance: 0.1}\n", "");
  EXPECT_NO_THROW(loadScenarioFromString(
      no_constraints, "test.yaml", {"safety={method: reference_governor, velocity_limit: 1}"}));
  expectError(no_constraints, {"safety.method", "needs"}, {"safety={method: reference_governor}"});
  expectError(kBase, {"safety", "position_rate"},
              {"safety={method: reference_governor, position_rate: -1}"});
  expectError(kBase, {"safety.velocity_limit"},
              {"safety={method: reference_governor, velocity_limit: [1, 2]}"});
}

TEST(ScenarioLoader, FaultKeysReachTheSimulator) {
  const Scenario s =
      loadScenarioFromString(std::string(kBase) +
                                 "measurement: {position_noise: 1.0e-4, encoder_counts: 4096, "
                                 "velocity_from_differences: true}\n"
                                 "actuation: {torque_limit: [10, 5, 2], delay_ticks: 2}\n"
                                 "seed: 42\n"
                                 "disturbance:\n"
                                 "  steps: [{time: 0.1, amplitude: [1, 0, 0]}]\n"
                                 "  random: {rms: 0.2, bandwidth: 4}\n"
                                 "  bound: 3\n",
                             "test.yaml");
  EXPECT_EQ(s.settings.measurement.position_noise, Vector::Constant(3, 1e-4));
  EXPECT_EQ(s.settings.measurement.position_resolution, Vector::Constant(3, 2.0 * M_PI / 4096));
  EXPECT_TRUE(s.settings.measurement.velocity_from_differences);
  EXPECT_EQ(s.settings.actuation.torque_limit, Eigen::Vector3d(10, 5, 2));
  EXPECT_EQ(s.settings.actuation.delay_ticks, 2);
  EXPECT_EQ(s.seed, 42u);
  EXPECT_EQ(s.disturbance_spec.steps.size(), 1u);
  EXPECT_EQ(s.disturbance_description, "1 step(s) + random torque below 4 Hz, bounded by 3 N m");
  // The bound holds on the built disturbance.
  Vector tau(3);
  for (double t : {0.0, 0.05, 0.2, 0.3}) {
    s.disturbance->evaluate(t, tau);
    EXPECT_LE(tau.norm(), 3.0 + 1e-12);
  }
  // The step is in it: the disturbance without its random part is 0 before t = 0.1 and the
  // step's amplitude after.
  DisturbanceSpec steps_only = s.disturbance_spec;
  steps_only.random_rms = Vector();
  steps_only.bound.reset();
  const auto step = steps_only.build(3, 1.0, s.seed);
  ASSERT_NE(step, nullptr);
  step->evaluate(0.05, tau);
  EXPECT_EQ(tau, Eigen::Vector3d(0, 0, 0));
  step->evaluate(0.2, tau);
  EXPECT_EQ(tau, Eigen::Vector3d(1, 0, 0));
  // The same seed gives the same run, every logged value of every tick; another seed
  // another run (the noise and the random torque are drawn from it).
  auto a = s.makeSimulator(), b = s.makeSimulator();
  ASSERT_EQ(a->run(), Status::kOk);
  ASSERT_EQ(b->run(), Status::kOk);
  ASSERT_EQ(a->log().rows(), b->log().rows());
  ASSERT_EQ(a->log().rows(), 501);  // 0.5 s at 1 kHz, both ends
  long differing = 0;
  for (long k = 0; k < a->log().rows(); ++k) {
    for (std::size_t c = 0; c < a->log().columns().size(); ++c) {
      differing += a->log().at(k, static_cast<int>(c)) != b->log().at(k, static_cast<int>(c));
    }
  }
  EXPECT_EQ(differing, 0);
  RunVariation other = s.nominal();
  other.seed = 43;
  auto c = s.makeSimulator(other);
  ASSERT_EQ(c->run(), Status::kOk);
  EXPECT_NE(a->log().at(a->log().rows() - 1, a->log().q()),
            c->log().at(c->log().rows() - 1, c->log().q()));
  // Errors name the key.
  expectError(std::string(kBase) + "measurement: {position_noise: -1}\n",
              {"measurement.position_noise", ">= 0"});
  expectError(std::string(kBase) + "measurement: {position_resolution: 1, encoder_counts: 8}\n",
              {"measurement", "not both"});
  expectError(std::string(kBase) + "actuation: {delay_ticks: -1}\n", {"actuation.delay_ticks"});
  expectError(std::string(kBase) + "actuation: {torque_limit: 0}\n",
              {"actuation.torque_limit", "> 0"});
  expectError(std::string(kBase) + "disturbance: {random: {rms: 1}}\n",
              {"disturbance.random.bandwidth", "missing"});
  expectError(std::string(kBase) + "disturbance: {bound: 0}\n", {"disturbance.bound", "> 0"});
  expectError(std::string(kBase) + "actuation: {delay: 1}\n", {"actuation.delay", "unknown key"});
}

TEST(ScenarioLoader, ControllerModelVariants) {
  // The authors' crude model: constant diagonal M^ with the robot's bias.
  const Scenario crude = loadScenarioFromString(
      std::string(kBase) +
          "controller_model: {type: constant_inertia, inertia: [0.8, 0.5, 0.35]}\n",
      "test.yaml");
  Matrix m(3, 3);
  crude.controller_model->massMatrix(Vector::Constant(3, 0.4), m);
  EXPECT_EQ(m, Eigen::Vector3d(0.8, 0.5, 0.35).asDiagonal().toDenseMatrix());
  Vector bias_model(3), bias_robot(3);
  const Vector q = Eigen::Vector3d(0.2, -0.3, 0.5), v = Eigen::Vector3d(1.0, -2.0, 0.5);
  crude.controller_model->bias(q, v, bias_model);
  crude.robot->bias(q, v, bias_robot);
  EXPECT_LT((bias_model - bias_robot).norm(), 1e-14);

  // Same robot, masses and inertias scaled by k: M^ = k M.
  const Scenario scaled = loadScenarioFromString(
      std::string(kBase) + "controller_model: {inertia_scale: 1.3}\n", "test.yaml");
  Matrix m_robot(3, 3), m_scaled(3, 3);
  scaled.robot->massMatrix(q, m_robot);
  scaled.controller_model->massMatrix(q, m_scaled);
  EXPECT_LT((m_scaled - 1.3 * m_robot).norm(), 1e-12);

  expectError(
      std::string(kBase) + "controller_model: {type: constant_inertia, inertia: [0.8, 0.5]}\n",
      {"controller_model.inertia", "expected 3 values"});
  expectError(std::string(kBase) +
                  "controller_model: {type: constant_inertia, inertia: [[1, 2, 0], [0, 1, 0], [0, "
                  "0, 1]]}\n",
              {"controller_model"});
}

TEST(ScenarioLoader, CsvTrajectoryRelativeToTheScenarioFile) {
  const auto dir = std::filesystem::temp_directory_path() / "safetwist_scenario_csv_test";
  std::filesystem::create_directories(dir);
  {
    std::ofstream csv(dir / "traj.csv");
    csv << "t,q1,q2,q3\n0,0,0,0\n1,0.1,0.2,0.3\n2,0.2,0.4,0.6\n";
    std::ofstream yaml(dir / "s.yaml");
    yaml << replace(replace(kBase, "type: paper", "type: csv"), "amplitude: [1.5, 0.6, 0.9]",
                    "file: traj.csv");
  }
  const Scenario s = loadScenario((dir / "s.yaml").string());
  Vector q(3), v(3), a(3);
  s.trajectory->sample(1.0, q, v, a);
  EXPECT_NEAR(q[2], 0.3, 1e-12);
  // The table is a file the scenario read, resolved against the scenario's directory.
  ASSERT_EQ(s.input_files.size(), 1u);
  EXPECT_EQ(std::filesystem::path(s.input_files[0]), dir / "traj.csv");
  std::filesystem::remove(dir / "traj.csv");
  try {
    loadScenario((dir / "s.yaml").string());
    FAIL() << "expected an error for the missing CSV file";
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("traj.csv"), std::string::npos) << e.what();
  }
  std::filesystem::remove_all(dir);
}

TEST(ScenarioLoader, MissingFileAndBadYaml) {
  EXPECT_THROW(loadScenario("/nonexistent/scenario.yaml"), ScenarioError);
  expectError("duration: [1, 2\n", {"test.yaml:", "not valid YAML"});
  expectError("", {"empty"});
  expectError("- 1\n- 2\n", {"expected a map"});
}

TEST(ScenarioLoader, TheResolvedTextIsTheDocumentAfterEverySet) {
  const Scenario plain = loadScenarioFromString(kBase, "test.yaml");
  EXPECT_TRUE(plain.input_files.empty());  // a closed-form robot and the paper's q_d
  const Scenario set = loadScenarioFromString(kBase, "test.yaml", {"controller.rho=51"});
  EXPECT_NE(plain.resolved_text, set.resolved_text);
  EXPECT_NE(plain.resolved_text.find("rho: 50"), std::string::npos) << plain.resolved_text;
  EXPECT_NE(set.resolved_text.find("rho: 51"), std::string::npos) << set.resolved_text;
  // The text loads back to the same scenario.
  EXPECT_EQ(loadScenarioFromString(set.resolved_text, "test.yaml").resolved_text,
            set.resolved_text);
}

TEST(ScenarioLoader, DocumentsAreCountedWithoutYamlCppsLoadAll) {
  // yaml-cpp's LoadAll makes empty documents from a lone "," until memory runs out (the
  // --set fuzzer found `--set robot=,`, which took 21 GB); the loader scans for markers.
  expectError(",\n", {"test.yaml", "no content"});
  expectError(kBase, {"test.yaml: --set robot=,: robot: required key is missing"}, {"robot=,"});
  expectError(std::string(kBase) + "---\nname: b\n", {"test.yaml:22:1: a second YAML document"});
  expectError(std::string(kBase) + "...\nname: b\n", {"test.yaml:23:1: a second YAML document"});
  expectError(kBase, {"--set controller.rho=1\\x0a---\\x0a2", "more than one YAML document"},
              {"controller.rho=1\n---\n2"});
  // One document, with its optional markers and directives, loads.
  EXPECT_NO_THROW(
      loadScenarioFromString(std::string("%YAML 1.2\n---\n") + kBase + "...\n", "test.yaml"));
  EXPECT_NO_THROW(loadScenarioFromString(std::string("# c\n--- # start\n") + kBase, "test.yaml"));
}

TEST(ScenarioLoader, ShippedScenariosLoad) {
  for (const char* name : {"paper.yaml", "paper-nominal.yaml"}) {
    const Scenario s = loadScenario(std::string(SAFETWIST_SOURCE_DIR) + "/scenarios/" + name);
    EXPECT_EQ(s.robot->dof(), 3) << name;
    EXPECT_EQ(s.settings.duration, 70.0) << name;
    EXPECT_EQ(s.constraints.size(), 2u) << name;
  }
}

}  // namespace
}  // namespace safetwist::scenario

namespace safetwist::scenario {
namespace {

/// A FIFO in a fresh directory, with a writer end held open by the test (so that a reader
/// that opens it does not block in open()); closed by the destructor.
struct Fifo {
  std::filesystem::path dir, path;
  int writer = -1;
  explicit Fifo(const std::string& name) {
    dir = std::filesystem::temp_directory_path() /
          ("safetwist-fifo-" + std::to_string(::getpid()) + "-" + name);
    std::filesystem::create_directories(dir);
    path = dir / name;
    EXPECT_EQ(::mkfifo(path.c_str(), 0600), 0);
    writer = ::open(path.c_str(), O_RDWR | O_NONBLOCK);
    EXPECT_GE(writer, 0);
  }
  void closeWriter() {
    if (writer >= 0) ::close(writer);
    writer = -1;
  }
  ~Fifo() {
    closeWriter();
    std::filesystem::remove_all(dir);
  }
};

/// Loads on another thread and gives it 10 s: a reader that waits on a FIFO would hang the
/// test, so after the wait the writer is closed (the reader then sees the end of the data).
std::string loadMessage(Fifo& fifo, const std::function<Scenario()>& load) {
  auto result = std::async(std::launch::async, [&]() -> std::string {
    try {
      load();
      return "accepted";
    } catch (const std::exception& e) {
      return e.what();
    }
  });
  const bool in_time = result.wait_for(std::chrono::seconds(10)) == std::future_status::ready;
  fifo.closeWriter();
  std::string message = result.get();
  EXPECT_TRUE(in_time) << "the loader waited on the FIFO: " << message;
  return message;
}

TEST(ScenarioLoaderResources, AFifoIsRefusedUnopenedAsScenarioTrajectoryOrModel) {
  {
    Fifo fifo("scenario.yaml");
    const std::string text = std::string(kBase);
    EXPECT_EQ(::write(fifo.writer, text.data(), text.size()), static_cast<ssize_t>(text.size()));
    const std::string message = loadMessage(fifo, [&] { return loadScenario(fifo.path.string()); });
    EXPECT_NE(message.find(fifo.path.string() + ": is a FIFO"), std::string::npos) << message;
  }
  {
    Fifo fifo("trajectory.csv");
    const std::string csv = "t,q1,q2,q3\n0,0,0,0\n1,0.1,0.1,0.1\n";
    EXPECT_EQ(::write(fifo.writer, csv.data(), csv.size()), static_cast<ssize_t>(csv.size()));
    const std::string yaml = replace(kBase, "  type: paper\n  amplitude: [1.5, 0.6, 0.9]\n",
                                     "  type: csv\n  file: " + fifo.path.string() + "\n");
    const std::string message =
        loadMessage(fifo, [&] { return loadScenarioFromString(yaml, "t.yaml"); });
    EXPECT_NE(message.find("t.yaml:9:3: trajectory: " + fifo.path.string() +
                           ": expected a CSV trajectory file, found a FIFO"),
              std::string::npos)
        << message;
  }
  if (SAFETWIST_WITH_MUJOCO) {  // a model file: only a build with MuJoCo reads one
    Fifo fifo("arm.xml");
    const std::string yaml = replace(
        kBase,
        "  type: planar3r_lumped\n  theta: [1.0425, 0.4398, 0.1788, 0.1742, 0.02809, 0.04047]\n"
        "  viscous_friction: 2.6e-4\n",
        "  type: mujoco\n  file: " + fifo.path.string() + "\n");
    const std::string message =
        loadMessage(fifo, [&] { return loadScenarioFromString(yaml, "t.yaml"); });
    EXPECT_NE(message.find("t.yaml:6:9: robot.file: " + fifo.path.string() + " is a FIFO"),
              std::string::npos)
        << message;
  }
}

TEST(ScenarioLoaderResources, DevicesAndOversizedFilesAreRefusedWithTheLimit) {
  // /dev/zero never ends: refused before a byte is read.
  const std::string yaml = replace(kBase, "  type: paper\n  amplitude: [1.5, 0.6, 0.9]\n",
                                   "  type: csv\n  file: /dev/zero\n");
  expectError(yaml, {"trajectory", "/dev/zero", "found a character device"});
  try {
    loadScenario("/dev/zero");
    FAIL() << "accepted /dev/zero";
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("/dev/zero: is a character device"), std::string::npos)
        << e.what();
  }
  // The text itself: at most 1 MiB, said in the message.
  std::string big = kBase;
  big += "# " + std::string(std::size_t{1} << 20, 'x') + "\n";
  expectError(big, {"test.yaml: scenario text is " + std::to_string(big.size()) +
                    " bytes, larger than the limit of 1 MiB"});
}

TEST(ScenarioLoaderResources, AHugeVectorIsRefusedBeforeItIsBuilt) {
  // 5e6 entries cost the parser 18 s and 2.3 GB: the 1 MiB and 1e5-value bounds stop the
  // text first, and a list within them that is not one entry per joint is refused by its
  // length.
  std::string long_list = "[0";
  for (int i = 1; i < 90000; ++i) long_list += ",0";
  long_list += "]";
  ASSERT_LT(long_list.size() + std::string(kBase).size(), std::size_t{1} << 20);
  const auto start = std::chrono::steady_clock::now();
  expectError(replace(kBase, "amplitude: [1.5, 0.6, 0.9]", "amplitude: " + long_list),
              {"test.yaml:10:14: trajectory.amplitude: expected 3 values", "got 90000"});
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_LT(seconds, 5.0);
}

TEST(ScenarioLoaderMessages, SetErrorsPointAtTheSetAndNumbersAreExact) {
  expectError(kBase,
              {"test.yaml: --set controller.rho=abc: controller.rho: expected a number, got 'abc'"},
              {"controller.rho=abc"});
  // A bad key inside a --set block: the --set (its marks are in the --set text, line 1).
  expectError(kBase, {"test.yaml: --set controller={type: pd, kp: 1, kd: [1, 2]}: controller.kd"},
              {"controller={type: pd, kp: 1, kd: [1, 2]}"});
  expectError(kBase,
              {"test.yaml: --set integrator.substeps=1.0000000001: integrator.substeps: "
               "expected a whole number, got 1.0000000001"},
              {"integrator.substeps=1.0000000001"});
  expectError(replace(kBase, "duration: 0.5", "duration: -1.0000000000000002"),
              {"duration: expected a number > 0, got -1.0000000000000002"});
  // Numbered from 1 as in the file: the second constraint conflicts with the first.
  expectError(replace(kBase, "  - {w: [1, 1, 1], b: -3, tolerance: 0.1}\n",
                      "  - {w: [1, 1, 1], b: -3, tolerance: 0.1}\n  - {w: [-1, -1, -1], b: -3, "
                      "tolerance: 6.5}\n"),
              {"constraints 1 and 2 conflict"});
  expectError(replace(kBase, "  - {w: [1, 1, 1], b: -3, tolerance: 0.1}\n",
                      "  - {w: [1, 1, 1], b: -3, tolerance: 0.1}\n  - {w: [0, 0, 0], b: -3}\n"),
              {"constraint 2: w is the zero vector"});
}

TEST(ScenarioLoaderMessages, NestingTooDeepSaysSoWithLineAndColumn) {
  expectError(std::string(kBase) + "deep: " + std::string(500, '[') + std::string(500, ']') + "\n",
              {"test.yaml:22:70: nesting too deep: more than 64 levels"});
  // 64 levels are accepted by the bound (the key is then unknown).
  expectError(std::string(kBase) + "deep: " + std::string(62, '[') + std::string(62, ']') + "\n",
              {"test.yaml:22:1: deep: unknown key"});
  // Brackets in comments, quotes and block scalars are text.
  expectError(std::string(kBase) + "# " + std::string(500, '[') + "\ndeep: '" +
                  std::string(500, '[') + "'\nmore: |\n  " + std::string(500, '{') + "\n",
              {"deep: unknown key"});
}

TEST(ScenarioLoaderCompare, CheckValidatesTheCompareBlockAtItsLines) {
  const std::string with_block = std::string(kBase) +
                                 "compare:\n"
                                 "  methods: [pd+none, mine+none]\n"
                                 "  controllers:\n"
                                 "    mine:\n"
                                 "      type: pd\n"
                                 "      kp: 100\n"
                                 "      kd: -1\n";
  const Scenario base = loadScenarioFromString(with_block, "test.yaml");
  const ScenarioLoader load = [&](const std::vector<std::string>& all) {
    return loadScenarioFromString(with_block, "test.yaml", all);
  };
  try {
    validateComparison(base, load, {});
    FAIL() << "a bad compare block passed";
  } catch (const ConfigError& e) {
    // The block's key in the file, not "--set controller" without a line.
    EXPECT_NE(std::string(e.what()).find("method 'mine+none': test.yaml:28:11: "
                                         "compare.controllers.mine.kd: expected > 0, got -1"),
              std::string::npos)
        << e.what();
  }
  // compare itself says the same.
  try {
    prepareComparison(base, load, {}, {"mine+none"});
    FAIL() << "a bad compare block was prepared";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("test.yaml:28:11: compare.controllers.mine.kd"),
              std::string::npos)
        << e.what();
  }
  // A block that is not listed in methods is checked too; a good block passes.
  const std::string unlisted = replace(with_block, "  methods: [pd+none, mine+none]\n", "");
  EXPECT_THROW(validateComparison(loadScenarioFromString(unlisted, "test.yaml"),
                                  [&](const std::vector<std::string>& all) {
                                    return loadScenarioFromString(unlisted, "test.yaml", all);
                                  },
                                  {}),
               ConfigError);
  const std::string good = replace(with_block, "kd: -1", "kd: 20");
  EXPECT_NO_THROW(validateComparison(loadScenarioFromString(good, "test.yaml"),
                                     [&](const std::vector<std::string>& all) {
                                       return loadScenarioFromString(good, "test.yaml", all);
                                     },
                                     {}));
  // An unknown method fails at load, at its entry.
  expectError(
      std::string(kBase) + "compare: {methods: [pd+none, nosuch]}\n",
      {"test.yaml:22:30: compare.methods[2]: method 'nosuch': unknown controller 'nosuch'"});
}

TEST(ScenarioLoaderMujoco, TheMujocoPaperArmRunsThePaperScenarioToRounding) {
  SAFETWIST_SKIP_WITHOUT_MUJOCO();
  // scenarios/paper-mujoco.yaml with the simulator's RK4 on the dynamics of
  // models/planar3r_paper.xml: its run equals paper.yaml's to rounding.
  const std::string dir = std::string(SAFETWIST_SOURCE_DIR) + "/scenarios/";
  auto metrics = [&](const std::string& file) {
    const Scenario s = loadScenario(dir + file, {"duration=15", "integrator={method: rk4}"});
    auto simulator = s.makeSimulator();
    EXPECT_EQ(simulator->run(), Status::kOk);
    return sim::computeMetrics(simulator->log(), simulator->constraints(),
                               simulator->controlPeriod());
  };
  const sim::Metrics mj = metrics("paper-mujoco.yaml");
  const sim::Metrics closed = metrics("paper.yaml");
  EXPECT_NEAR(mj.max_constraint_value, closed.max_constraint_value, 1e-9);
  EXPECT_NEAR(mj.rms_tracking_error, closed.rms_tracking_error, 1e-9 * closed.rms_tracking_error);
  EXPECT_NEAR(mj.torque_variation, closed.torque_variation, 1e-7 * closed.torque_variation);
}

TEST(ScenarioLoaderMujoco, TheMujocoPlantStepsThePaperArm) {
  SAFETWIST_SKIP_WITHOUT_MUJOCO();
  // integrator.method: mujoco: the plant is stepped by mj_step (RK4 in the file), the
  // disturbance held over each step. With the guarded law the run matches the simulator's
  // RK4 to 1e-3 relative (measured -0.02117 vs -0.02113, rms 0.01131 both); the law as
  // printed amplifies such differences (its gamma changes sign), which the README reports.
  const std::string file = std::string(SAFETWIST_SOURCE_DIR) + "/scenarios/paper-mujoco.yaml";
  auto metrics = [&](const std::string& method) {
    const Scenario s = loadScenario(
        file, {"duration=20", "controller.gamma_min=0", "integrator={method: " + method + "}"});
    auto simulator = s.makeSimulator();
    EXPECT_EQ(simulator->hasPlantStepper(), method == "mujoco");
    EXPECT_EQ(simulator->run(), Status::kOk);
    return sim::computeMetrics(simulator->log(), simulator->constraints(),
                               simulator->controlPeriod());
  };
  const sim::Metrics stepped = metrics("mujoco");
  const sim::Metrics integrated = metrics("rk4");
  EXPECT_LE(stepped.max_constraint_value, 0.0);
  EXPECT_NEAR(stepped.rms_tracking_error, integrated.rms_tracking_error,
              1e-3 * integrated.rms_tracking_error);
  // Only a mujoco robot can be stepped by MuJoCo.
  expectError(kBase, {"integrator.method", "mujoco"}, {"integrator={method: mujoco}"});
}

TEST(ScenarioLoaderMujoco, AnArmFileWithPositionServosTracksAsThePlainArm) {
  SAFETWIST_SKIP_WITHOUT_MUJOCO();
  // tests/mujoco/data/paper_servos.yaml is paper-mujoco.yaml (70 s) on the paper's arm with
  // the position servos of a published arm file (kp 3500, 800, 300). The MuJoCo plant
  // disables them by default: the run tracks as the plain arm's (rms within 1 %; in fact
  // equal). Kept (ctrl = 0), they drag the arm towards q = 0: measured rms 1.216 rad
  // instead of 0.02204, and the hard constraints break.
  const std::string servos =
      std::string(SAFETWIST_SOURCE_DIR) + "/tests/mujoco/data/paper_servos.yaml";
  auto metrics = [](const Scenario& s) {
    auto simulator = s.makeSimulator();
    EXPECT_EQ(simulator->run(), Status::kOk);
    return sim::computeMetrics(simulator->log(), simulator->constraints(),
                               simulator->controlPeriod());
  };
  const Scenario plain_scenario =
      loadScenario(std::string(SAFETWIST_SOURCE_DIR) + "/scenarios/paper-mujoco.yaml");
  const sim::Metrics plain = metrics(plain_scenario);
  const Scenario disabled = loadScenario(servos);
  EXPECT_EQ(disabled.file_actuators, model::FileActuators::kDisable);
  EXPECT_EQ(disabled.plant_actuators, (std::vector<std::string>{"shoulder", "elbow", "wrist"}));
  const sim::Metrics tracked = metrics(disabled);
  EXPECT_NEAR(tracked.rms_tracking_error, plain.rms_tracking_error,
              0.01 * plain.rms_tracking_error);
  EXPECT_LE(tracked.max_constraint_value, 0.0);
  const Scenario kept = loadScenario(servos, {"integrator.file_actuators=keep"});
  EXPECT_EQ(kept.file_actuators, model::FileActuators::kKeep);
  const sim::Metrics dragged = metrics(kept);
  EXPECT_GT(dragged.rms_tracking_error, 10.0 * plain.rms_tracking_error);
  EXPECT_NEAR(dragged.rms_tracking_error, 1.216, 5e-4);
  EXPECT_GT(dragged.max_constraint_value, 0.0);

  // What the run says: the notice and summary.json name the actuators and their fate.
  const std::string notice = fileActuatorsNotice(disabled);
  EXPECT_NE(notice.find("3 actuators (shoulder, elbow, wrist) are disabled"), std::string::npos)
      << notice;
  EXPECT_NE(fileActuatorsNotice(kept).find("are kept"), std::string::npos);
  const std::string json = summaryJson(disabled, tracked, Status::kOk, 70.0);
  EXPECT_NE(json.find("\"plant\": {\n    \"file_actuators\": \"disabled\",\n    \"actuators\": "
                      "[\n      \"shoulder\",\n      \"elbow\",\n      \"wrist\"\n    ]\n  }"),
            std::string::npos)
      << json;
  EXPECT_NE(summaryJson(kept, dragged, Status::kOk, 70.0).find("\"file_actuators\": \"kept\""),
            std::string::npos);
  // No plant of its own, or a file without actuators: no notice; no plant in summary.json.
  const Scenario integrated = loadScenario(servos, {"integrator={method: rk4}"});
  EXPECT_TRUE(integrated.plant_actuators.empty());
  EXPECT_EQ(fileActuatorsNotice(integrated), "");
  EXPECT_EQ(summaryJson(integrated, tracked, Status::kOk, 70.0).find("\"plant\""),
            std::string::npos);
  const Scenario bare =
      loadScenario(std::string(SAFETWIST_SOURCE_DIR) + "/tests/mujoco/data/contact_full.yaml");
  EXPECT_TRUE(bare.mujoco_plant);
  EXPECT_EQ(fileActuatorsNotice(bare), "");
}

TEST(ScenarioLoaderMujoco, FileActuatorsIsAWordForAPlantThatStepsItself) {
  SAFETWIST_SKIP_WITHOUT_MUJOCO();
  const std::string servos =
      std::string(SAFETWIST_SOURCE_DIR) + "/tests/mujoco/data/paper_servos.yaml";
  auto error = [&](const std::vector<std::string>& overrides) {
    try {
      loadScenario(servos, overrides);
    } catch (const ScenarioError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(error({"integrator.file_actuators=off"})
                .find("paper_servos.yaml: --set integrator.file_actuators=off: "
                      "integrator.file_actuators: expected one of disable, keep, got 'off'"),
            std::string::npos)
      << error({"integrator.file_actuators=off"});
  const std::string rk4 = error({"integrator={method: rk4, file_actuators: keep}"});
  EXPECT_NE(rk4.find("integrator.file_actuators: only for a plant stepped by its engine (method "
                     "mujoco); with method rk4 the robot's dynamics never include the file's "
                     "actuators (hint: remove it, or use method mujoco)"),
            std::string::npos)
      << rk4;
  EXPECT_EQ(error({"integrator.file_actuators=disable"}), "no error");
}

TEST(ScenarioLoaderMujoco, ThePandaKeepsItsJointLimitsAndTheCoupledConstraint) {
  SAFETWIST_SKIP_WITHOUT_MUJOCO();
  // scenarios/panda-limits.yaml: 7 joints, 15 linear constraints, q_d crosses joint 7's
  // upper limit and q2 + q4 <= -2. With the paper's shaper every constraint holds and the
  // arm tracks (measured max phi -0.019, rms 0.0093 rad); without it they break (+1.1).
  const std::string file = std::string(SAFETWIST_SOURCE_DIR) + "/scenarios/panda-limits.yaml";
  auto metrics = [&](const std::vector<std::string>& overrides) {
    const Scenario s = loadScenario(file, overrides);
    EXPECT_EQ(s.robot->dof(), 7);
    EXPECT_EQ(s.constraints.size(), 15u);
    auto simulator = s.makeSimulator();
    EXPECT_EQ(simulator->run(), Status::kOk);
    return sim::computeMetrics(simulator->log(), simulator->constraints(),
                               simulator->controlPeriod());
  };
  {  // the robot and its model share one file, then the CSV trajectory
    const std::vector<std::string> files = loadScenario(file).input_files;
    ASSERT_EQ(files.size(), 2u);
    EXPECT_EQ(std::filesystem::path(files[0]).filename(), "panda.xml");
    EXPECT_EQ(std::filesystem::path(files[1]).filename(), "panda_trajectory.csv");
  }
  const sim::Metrics safe = metrics({});
  EXPECT_LE(safe.max_constraint_value, 0.0);
  EXPECT_LT(safe.rms_tracking_error, 0.02);
  EXPECT_GT(safe.max_desired_constraint_value, 0.3);
  EXPECT_GT(metrics({"safety.method=none"}).max_constraint_value, 0.3);
}

TEST(ScenarioLoaderMujoco, LoadingErrorsNameTheFile) {
  SAFETWIST_SKIP_WITHOUT_MUJOCO();
  expectError(replace(kBase,
                      "robot:\n  type: planar3r_lumped\n  theta: [1.0425, 0.4398, 0.1788, 0.1742, "
                      "0.02809, 0.04047]\n  viscous_friction: 2.6e-4\n",
                      "robot: {type: mujoco, file: nosuch.xml}\n"),
              {"nosuch.xml", "cannot load"});
  // A 7-joint controller model for the 3-joint robot.
  expectError(std::string(kBase) + "controller_model: {type: mujoco, file: " +
                  SAFETWIST_SOURCE_DIR + "/models/panda.xml}\n",
              {"controller_model", "7 joints", "3"});
}

}  // namespace
}  // namespace safetwist::scenario
