// Limits from the robot file: what the mujoco type's describe() reads from an MJCF and a
// URDF whose numbers are known by hand (tests/scenario/data/limits_arm.*), the constraints,
// velocity and torque limits a scenario generates from them (`from_model`), their errors,
// `workspace:` refused on a robot that is not a planar arm, the starting scenario of
// `safetwist robot --scenario`, and the paper trajectory's offset that it uses.

#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "safetwist/registry/builtin.hpp"
#include "safetwist/scenario/robot_report.hpp"
#include "safetwist/scenario/run_summary.hpp"
#include "safetwist/scenario/scenario.hpp"
#include "safetwist/sim/metrics.hpp"
#include "safetwist/trajectory/paper_trajectory.hpp"

#include "support/mujoco.hpp"

namespace safetwist::scenario {
namespace {

const std::string kSource = SAFETWIST_SOURCE_DIR;
const std::string kMjcf = kSource + "/tests/scenario/data/limits_arm.xml";
const std::string kUrdf = kSource + "/tests/scenario/data/limits_arm.urdf";

model::RobotDescription describeFile(const std::string& file) {
  return registry::models().at("mujoco").describe(file);
}

/// A 3-joint scenario on `file` with `extra` appended (constraints, safety, actuation, ...).
std::string scenarioOn(const std::string& file, const std::string& extra,
                       const std::string& q = "[0.5, 0.2, 0]") {
  return "duration: 0.2\ncontrol_rate: 1000\nrobot: {type: mujoco, file: " + file +
         "}\ninitial_state: {q: " + q + "}\ntrajectory: {type: paper, amplitude: [0, 0, 0]}\n" +
         "controller: {type: pd, kp: 100, kd: 20}\n" + extra;
}

/// Expects loading to fail with a message that contains every needle.
void expectError(const std::string& yaml, const std::vector<std::string>& needles) {
  try {
    loadScenarioFromString(yaml, "test.yaml");
    FAIL() << "expected a ScenarioError";
  } catch (const ScenarioError& e) {
    for (const auto& needle : needles) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos)
          << "message: " << e.what() << "\nmissing: " << needle;
    }
  }
}

TEST(RobotDescription, MjcfLimitsBodiesSitesAndActuatorsAreTheFiles) {
  SAFETWIST_SKIP_WITHOUT_MUJOCO();
  const model::RobotDescription d = describeFile(kMjcf);
  EXPECT_EQ(d.format, "MJCF");
  ASSERT_EQ(d.joints.size(), 3u);
  EXPECT_EQ(d.joints[0].name, "j1");
  EXPECT_EQ(d.joints[0].type, "hinge");
  EXPECT_EQ(d.joints[0].lower, -1.0);
  EXPECT_EQ(d.joints[0].upper, 2.0);
  EXPECT_EQ(d.joints[0].effort_limit, 30.0);
  EXPECT_EQ(d.joints[1].type, "slide");
  EXPECT_EQ(d.joints[1].lower, 0.0);
  EXPECT_EQ(d.joints[1].upper, 0.4);
  // actuatorfrcrange -100 80: |tau| <= 80 holds on both sides.
  EXPECT_EQ(d.joints[1].effort_limit, 80.0);
  EXPECT_FALSE(d.joints[2].hasPositionLimits());
  EXPECT_EQ(d.joints[2].effort_limit, model::kUnlimited);
  for (const auto& j : d.joints) EXPECT_EQ(j.velocity_limit, model::kUnlimited) << j.name;
  ASSERT_EQ(d.bodies.size(), 4u);
  EXPECT_EQ(d.bodies[0].name, "world");
  EXPECT_EQ(d.bodies[2].name, "link2");
  EXPECT_EQ(d.bodies[2].parent, "link1");
  EXPECT_DOUBLE_EQ(d.bodies[2].mass, 1.5);
  EXPECT_DOUBLE_EQ(d.totalMass(), 4.0);
  ASSERT_EQ(d.sites.size(), 1u);
  EXPECT_EQ(d.sites[0].name, "tip");
  EXPECT_EQ(d.sites[0].body, "link3");
  ASSERT_EQ(d.actuators.size(), 3u);
  EXPECT_EQ(d.actuators[0].name, "servo1");
  EXPECT_EQ(d.actuators[0].joint, "j1");
  EXPECT_EQ(d.actuators[0].kind, "position (kp = 500, kv = 10)");
  EXPECT_EQ(d.actuators[1].kind, "velocity (kv = 20)");
  EXPECT_EQ(d.actuators[2].kind, "motor");
  EXPECT_EQ(d.actuators[2].joint, "j3");
}

// A file written the way today's published arm files are (MuJoCo 3 and later: implicitfast,
// autolimits, default classes, a mesh directory, general actuators as position servos, a
// keyframe; tests/mujoco/data/modern_arm/), which MuJoCo 2.2.2 refused: it loads, describes
// itself, and runs stepped by MuJoCo with its servos disabled.
TEST(RobotDescription, AFileInTodaysMjcfLoadsDescribesItselfAndRuns) {
  SAFETWIST_SKIP_WITHOUT_MUJOCO();
  const std::string file = kSource + "/tests/mujoco/data/modern_arm/modern_arm.xml";
  const model::RobotDescription d = describeFile(file);
  ASSERT_EQ(d.joints.size(), 3u);
  EXPECT_EQ(d.joints[0].name, "joint1");
  EXPECT_EQ(d.joints[0].lower, -2.9);
  EXPECT_EQ(d.joints[2].upper, 2.0);
  // autolimits: actuatorfrcrange without actuatorfrclimited is a limit.
  EXPECT_EQ(d.joints[0].effort_limit, 176.0);
  EXPECT_EQ(d.joints[2].effort_limit, 110.0);
  ASSERT_EQ(d.actuators.size(), 3u);
  EXPECT_EQ(d.actuators[1].name, "servo2");
  EXPECT_EQ(d.actuators[1].joint, "joint2");
  EXPECT_EQ(d.actuators[1].kind, "position (kp = 2000, kv = 100)");
  ASSERT_EQ(d.sites.size(), 1u);
  EXPECT_EQ(d.sites[0].body, "link3");
  EXPECT_DOUBLE_EQ(d.totalMass(), 13.5);
  // About its keyframe's pose against gravity, stepped by MuJoCo with the file's
  // implicitfast integrator: the controller alone holds it (the servos, which would pull
  // towards ctrl = 0, are disabled) and the limits taken from the file are kept.
  const std::string yaml =
      "name: modern_arm\nduration: 3.0\ncontrol_rate: 1000.0\n"
      "integrator: {method: mujoco}\n"
      "robot: {type: mujoco, file: \"" +
      file +
      "\"}\n"
      "controller_model: {type: mujoco, file: \"" +
      file +
      "\"}\n"
      "initial_state: {q: [0, 0.5, -1.0]}\n"
      "trajectory: {type: paper, offset: [0, 0.5, -1.0], "
      "amplitude: [0.5, 0.4, 0.4], start: 0.5, omega: 1.5, half_cycles: 2}\n"
      "controller: {type: adaptive_super_twisting, gamma_min: 0}\n"
      "constraints: [{from_model: position_limits, margin: 0.05}]\n"
      "safety: {method: reference_governor}\n";
  const Scenario s = loadScenarioFromString(yaml, "modern_arm.yaml");
  EXPECT_EQ(s.plant_actuators, (std::vector<std::string>{"servo1", "servo2", "servo3"}));
  const auto simulator = s.makeSimulator();
  ASSERT_EQ(simulator->run(), Status::kOk);
  const sim::Metrics m =
      sim::computeMetrics(simulator->log(), simulator->constraints(), simulator->controlPeriod());
  EXPECT_LT(m.max_constraint_value, 0.0);
  EXPECT_LT(m.rms_tracking_error, 1e-2);
}

TEST(RobotDescription, UrdfVelocityLimitsAreReadFromTheJointsOnly) {
  SAFETWIST_SKIP_WITHOUT_MUJOCO();
  const model::RobotDescription d = describeFile(kUrdf);
  EXPECT_EQ(d.format, "URDF");
  ASSERT_EQ(d.joints.size(), 3u);
  // <limit lower upper velocity effort> of each joint; the joint in the comment (99) and
  // the one of the <transmission> (77) are not joints of the robot.
  const double lower[] = {-1.5, -0.5, 0.0}, upper[] = {1.5, 2.5, 0.3};
  const double velocity[] = {3.0, 1.5, 0.2}, effort[] = {40.0, 20.0, 100.0};
  for (int j = 0; j < 3; ++j) {
    EXPECT_EQ(d.joints[j].lower, lower[j]) << j;
    EXPECT_EQ(d.joints[j].upper, upper[j]) << j;
    EXPECT_EQ(d.joints[j].velocity_limit, velocity[j]) << j;
    EXPECT_EQ(d.joints[j].effort_limit, effort[j]) << j;
  }
  EXPECT_EQ(d.joints[2].type, "slide");
}

TEST(LimitsFromModel, PositionLimitsAreTheFilesLessTheMargin) {
  SAFETWIST_SKIP_WITHOUT_MUJOCO();
  const Scenario s = loadScenarioFromString(
      scenarioOn(kUrdf,
                 "constraints:\n  - {w: [1, 1, 0], b: -3}\n"
                 "  - {from_model: position_limits, margin: 0.05, tolerance: 0.01}\n",
                 "[0.5, 0.2, 0.1]"),
      "test.yaml");
  // The first entry as written, then per joint q_j <= upper - 0.05, -q_j <= -(lower + 0.05).
  ASSERT_EQ(s.constraints.size(), 7u);
  const double b[] = {-1.45, -1.45, -2.45, -0.45, -0.25, 0.05};
  for (int k = 0; k < 6; ++k) {
    const safety::LinearConstraint& c = s.constraints[1 + k];
    Vector w = Vector::Zero(3);
    w[k / 2] = k % 2 == 0 ? 1.0 : -1.0;
    EXPECT_EQ(c.w, w) << k;
    EXPECT_DOUBLE_EQ(c.b, b[k]) << k;
    EXPECT_EQ(c.tolerance, 0.01) << k;
  }
  ASSERT_EQ(s.model_limits.position.size(), 1u);
  EXPECT_EQ(s.model_limits.position[0].entry, 2);
  EXPECT_EQ(s.model_limits.position[0].first_constraint, 1);
  EXPECT_EQ(s.constraint_origins[0], "");
  EXPECT_EQ(s.constraint_origins[6], "constraints[2] (from_model: joint 'j3', q3 >= 0.05)");
  EXPECT_NE(s.constraint_origins[6].find("q3 >= 0.05"), std::string::npos)
      << s.constraint_origins[6];
  // summary.json and the printed summary show the numbers applied.
  const sim::Metrics none{};
  const std::string json = summaryJson(s, none, Status::kOk, 0.0);
  EXPECT_NE(json.find("\"limits_from_model\""), std::string::npos);
  EXPECT_NE(json.find("\"lower\": [-1.5, -0.5, 0]"), std::string::npos) << json;
  EXPECT_NE(modelLimitsText(s).find("q2  j2  [-0.45, 2.45]"), std::string::npos)
      << modelLimitsText(s);
}

TEST(LimitsFromModel, JointsWithoutLimitsAreNamedOrLeftOut) {
  SAFETWIST_SKIP_WITHOUT_MUJOCO();
  expectError(scenarioOn(kMjcf, "constraints: [{from_model: position_limits}]\n"),
              {"test.yaml:", "constraints[1].from_model", "joint 'j3' (q3) has no position limits",
               "joints: [j1, j2]"});
  const Scenario s = loadScenarioFromString(
      scenarioOn(kMjcf, "constraints: [{from_model: position_limits, joints: [j2]}]\n"),
      "test.yaml");
  ASSERT_EQ(s.constraints.size(), 2u);
  EXPECT_DOUBLE_EQ(s.constraints[0].b, -0.4);
  EXPECT_EQ(s.constraints[0].w, (Vector(3) << 0, 1, 0).finished());
  expectError(scenarioOn(kMjcf, "constraints: [{from_model: position_limits, joints: [j9]}]\n"),
              {"constraints[1].joints[1]", "'j9'", "its joints: j1, j2, j3"});
  // A start outside a generated constraint names where it comes from.
  expectError(scenarioOn(kMjcf, "constraints: [{from_model: position_limits, joints: [j1]}]\n",
                         "[2.5, 0.2, 0]"),
              {"initial_state.q",
               "violates constraint 1, constraints[1] (from_model: joint 'j1', q1 <= 2)"});
}

TEST(LimitsFromModel, AMarginOrToleranceThatEmptiesARangeIsRefused) {
  SAFETWIST_SKIP_WITHOUT_MUJOCO();
  // j2's range is 0.4 wide: a margin of 0.2 on each side leaves nothing.
  expectError(scenarioOn(kMjcf,
                         "constraints:\n  - {from_model: position_limits, joints: [j1, j2], "
                         "margin: 0.2}\n"),
              {"test.yaml:8:", "constraints[1].margin", "joint 'j2' (q2)", "[0, 0.4] is 0.4 wide",
               "below half of that, 0.2"});
  const Scenario s = loadScenarioFromString(
      scenarioOn(kMjcf,
                 "constraints: [{from_model: position_limits, joints: [j1, j2], margin: 0.19}]\n"),
      "test.yaml");
  EXPECT_EQ(s.constraints.size(), 4u);
  expectError(scenarioOn(kMjcf,
                         "constraints:\n  - {from_model: position_limits, joints: [j1, j2], "
                         "margin: 0.1, tolerance: 0.1}\n"),
              {"constraints[1].tolerance", "margin + tolerance = 0.2", "joint 'j2' (q2)"});
}

TEST(LimitsFromModel, VelocityLimitsAreTheStagesVelocityLimit) {
  SAFETWIST_SKIP_WITHOUT_MUJOCO();
  const std::string entry = "constraints: [{from_model: velocity_limits, scale: 0.5}]\n";
  for (const std::string method : {"reference_governor", "cbf_qp"}) {
    const Scenario s = loadScenarioFromString(
        scenarioOn(kUrdf, entry + "safety: {method: " + method + "}\n"), "test.yaml");
    EXPECT_EQ(s.safety.parameters.vector("velocity_limit"),
              (Vector(3) << 1.5, 0.75, 0.1).finished())
        << method;
    EXPECT_TRUE(s.constraints.empty());
    EXPECT_EQ(s.model_limits.velocity->kept_by, method);
  }
  // none keeps nothing (the constraints are measured only) and says so.
  const Scenario none = loadScenarioFromString(scenarioOn(kUrdf, entry), "test.yaml");
  EXPECT_EQ(none.model_limits.velocity->kept_by, "none");
  EXPECT_NE(modelLimitsText(none).find("kept by none"), std::string::npos);
  expectError(scenarioOn(kUrdf,
                         "constraints: [{w: [1, 0, 0], b: -1}, "
                         "{from_model: velocity_limits}]\n"
                         "safety: {method: reference_shaping}\n"),
              {"safety.method", "velocity limits of constraints[2] are kept by",
               "reference_governor", "cbf_qp"});
  expectError(scenarioOn(kUrdf, entry + "safety: {method: cbf_qp, velocity_limit: 1}\n"),
              {"safety.velocity_limit", "given together with constraints[1]"});
  expectError(scenarioOn(kUrdf,
                         "constraints: [{from_model: velocity_limits}, "
                         "{from_model: velocity_limits}]\n"),
              {"constraints[2].from_model", "given twice"});
  expectError(scenarioOn(kUrdf, "constraints: [{from_model: velocity_limits, scale: 1.5}]\n"),
              {"constraints[1].scale", "(0, 1]"});
  // MJCF has no joint velocity limits.
  expectError(scenarioOn(kMjcf, entry + "safety: {method: cbf_qp}\n"),
              {"constraints[1].from_model", "joint 'j1' (q1) has no velocity limit",
               "MJCF declares none", "velocity_limit instead"});
}

TEST(LimitsFromModel, TorqueLimitIsTheFilesEffortLimit) {
  SAFETWIST_SKIP_WITHOUT_MUJOCO();
  const Scenario s = loadScenarioFromString(
      scenarioOn(kUrdf, "actuation: {torque_limit: from_model}\n"), "test.yaml");
  EXPECT_EQ(s.settings.actuation.torque_limit, (Vector(3) << 40, 20, 100).finished());
  EXPECT_EQ(*s.model_limits.torque_limit, s.settings.actuation.torque_limit);
  expectError(scenarioOn(kMjcf, "actuation: {torque_limit: from_model}\n"),
              {"test.yaml:7:", "actuation.torque_limit", "joint 'j3' (q3) has no effort limit",
               "actuatorfrcrange"});
}

TEST(LimitsFromModel, ARobotWithoutAFileHasNoLimitsToTake) {
  const std::string planar =
      "duration: 0.2\ncontrol_rate: 1000\nrobot: {type: planar3r_lumped, theta: [1.0425, "
      "0.4398, 0.1788, 0.1742, 0.02809, 0.04047]}\ntrajectory: {type: paper, amplitude: [0, "
      "0, 0]}\ncontroller: {type: pd, kp: 100, kd: 20}\n";
  expectError(planar + "constraints: [{from_model: position_limits}]\n",
              {"test.yaml:6:", "constraints[1].from_model", "(planar3r_lumped) has no robot file",
               "{w: [1, 0, ...], b: -1.5}"});
  expectError(planar + "actuation: {torque_limit: from_model}\n",
              {"actuation.torque_limit", "has no robot file"});
  expectError(planar + "constraints: [{from_model: joint_limits}]\n",
              {"constraints[1].from_model", "position_limits", "velocity_limits"});
}

TEST(Workspace, IsRefusedOnARobotThatIsNotAPlanarArm) {
  SAFETWIST_SKIP_WITHOUT_MUJOCO();
  // Even the paper's planar arm as an MJCF file: its link lengths and frames are not the
  // barrier's.
  expectError(scenarioOn(kSource + "/models/planar3r_paper.xml",
                         "workspace: [{normal: [0, 1], offset: 0.8, lengths: [0.5, 0.4, 0.3]}]\n"
                         "safety: {method: reference_governor}\n",
                         "[0, 0, 0]"),
              {"test.yaml:7:", "workspace", "planar3r_lumped or planar_arm",
               "from_model: position_limits"});
}

// The paper trajectory's offset: q_d = offset + the profile, derivatives unchanged.
TEST(PaperTrajectoryOffset, ShiftsThePositionOnly) {
  trajectory::PaperTrajectory plain((Vector(2) << 0.3, -0.2).finished(), 0.5, 1.5, 2);
  trajectory::PaperTrajectory shifted = plain;
  shifted.setOffset((Vector(2) << 1.0, -2.0).finished());
  Vector q(2), v(2), a(2), qs(2), vs(2), as(2);
  for (const double t : {0.0, 0.7, 2.0, 3.3, 5.0, 20.0}) {
    plain.sample(t, q, v, a);
    shifted.sample(t, qs, vs, as);
    EXPECT_DOUBLE_EQ(qs[0], q[0] + 1.0) << t;
    EXPECT_DOUBLE_EQ(qs[1], q[1] - 2.0) << t;
    EXPECT_EQ(vs, v) << t;
    EXPECT_EQ(as, a) << t;
  }
  EXPECT_THROW(shifted.setOffset(Vector::Zero(3)), ConfigError);
}

// `safetwist robot --scenario`: the scenario loads, its trajectory stays inside the limits
// the margin leaves and below half of the velocity limits, and the run keeps the limits.
TEST(StartingScenario, LoadsStaysInsideTheLimitsAndRuns) {
  SAFETWIST_SKIP_WITHOUT_MUJOCO();
  for (const std::string name : {"panda.xml", "panda.urdf"}) {
    const std::string file = kSource + "/models/" + name;
    const model::ModelEntry& type = describingType(file, "");
    ASSERT_EQ(type.name, "mujoco");
    const model::RobotDescription d = describeRobot(file, type);
    const std::string yaml = startingScenario(d, type.name);
    const Scenario s = loadScenarioFromString(yaml, name);
    ASSERT_EQ(s.model_limits.position.size(), 1u) << yaml;
    const double margin = s.model_limits.position[0].margin;
    EXPECT_EQ(margin, 0.05);
    EXPECT_EQ(s.constraints.size(), 14u);
    EXPECT_EQ(s.model_limits.velocity.has_value(), name == "panda.urdf");
    EXPECT_EQ(s.model_limits.torque_limit.has_value(), name == "panda.urdf");
    EXPECT_EQ(s.safety.method(), "reference_governor");
    Vector q(7), v(7), a(7);
    double q_low = 1e9, q_high = 1e9, v_share = 0.0;  // the least room left, the most speed
    for (double t = 0.0; t <= s.settings.duration; t += 0.001) {
      s.trajectory->sample(t, q, v, a);
      for (int j = 0; j < 7; ++j) {
        q_low = std::min(q_low, q[j] - (d.joints[j].lower + margin));
        q_high = std::min(q_high, d.joints[j].upper - margin - q[j]);
        if (d.joints[j].velocity_limit < model::kUnlimited) {
          v_share = std::max(v_share, std::abs(v[j]) / d.joints[j].velocity_limit);
        }
      }
    }
    EXPECT_GT(q_low, 0.0) << name;
    EXPECT_GT(q_high, 0.0) << name;
    if (name == "panda.urdf") {
      EXPECT_LE(v_share, 0.5 + 1e-3);
      EXPECT_GT(v_share, 0.45);  // the amplitude is set by the velocity limit
    }
    const auto simulator = s.makeSimulator();
    ASSERT_EQ(simulator->run(), Status::kOk) << name;
    const sim::Metrics m =
        sim::computeMetrics(simulator->log(), simulator->constraints(), simulator->controlPeriod());
    EXPECT_LT(m.max_constraint_value, 0.0) << name;
    EXPECT_LT(m.rms_tracking_error, 1e-2) << name;
  }
}

TEST(StartingScenario, TypeFromTheExtensionOrRefused) {
  SAFETWIST_SKIP_WITHOUT_MUJOCO();
  EXPECT_EQ(describingType("a/robot.URDF", "").name, "mujoco");
  EXPECT_EQ(describingType("robot.txt", "mujoco").name, "mujoco");
  const auto message = [](const std::string& file, const std::string& type) {
    try {
      describingType(file, type);
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(message("robot.sdf", "").find("give --type"), std::string::npos);
  EXPECT_NE(message("robot.xml", "planar_arm").find("reads no file"), std::string::npos);
  EXPECT_NE(message("robot.xml", "magic").find("unknown robot type 'magic'"), std::string::npos);
  EXPECT_THROW(describeRobot(kSource + "/no/such.xml", describingType("x.xml", "")), ConfigError);
}

}  // namespace
}  // namespace safetwist::scenario
