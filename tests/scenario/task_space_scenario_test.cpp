// The task-space and self-collision keys (robot_geometry, obstacles, collision,
// self_collision; docs/scenario.md) refuse bad input at load: a ScenarioError that starts
// with file:line:column, names what is wrong and, for a misspelt name, lists the names that
// exist with a did-you-mean.

#include <memory>
#include <regex>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "safetwist/common/error.hpp"
#include "safetwist/scenario/scenario.hpp"

#include "support/mujoco.hpp"

namespace safetwist::scenario {
namespace {

const std::string kPanda = std::string(SAFETWIST_SOURCE_DIR) + "/models/panda.xml";

// The hand (a sphere of 5 cm about the flange site) 2 cm above a table at z = 0.3 m; at q0
// the flange is 0.52 m above the floor.
std::string pandaScenario() {
  return "name: case\n"
         "duration: 0.2\n"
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
         "  table: {type: half_space, normal: [0, 0, 1], offset: 0.3}\n"
         "collision:\n"
         "  - {robot: hand, obstacle: table, margin: 0.02}\n"
         "safety: {method: reference_governor}\n";
}

std::string edited(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << "the base text no longer contains '" << from << "'";
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

/// The message of the ScenarioError that loading `text` throws (empty, with a failure, if it
/// loads or throws something else); checks that it starts with case.yaml:LINE:COLUMN.
std::string refusal(const std::string& text) {
  try {
    loadScenarioFromString(text, "case.yaml");
    ADD_FAILURE() << "accepted:\n" << text;
  } catch (const ScenarioError& e) {
    const std::string message = e.what();
    EXPECT_TRUE(std::regex_search(message, std::regex("^case\\.yaml:[0-9]+:[0-9]+: ")))
        << "no file:line:column in: " << message;
    return message;
  } catch (const std::exception& e) {
    ADD_FAILURE() << "threw something other than a ScenarioError: " << e.what();
  }
  return "";
}

void expectNeedles(const std::string& message, const std::vector<std::string>& needles) {
  for (const std::string& needle : needles) {
    EXPECT_NE(message.find(needle), std::string::npos)
        << "missing '" << needle << "' in: " << message;
  }
}

TEST(TaskSpaceScenario, TheBaseScenarioLoads) {
  SAFETWIST_SKIP_WITHOUT_MUJOCO();
  const Scenario s = loadScenarioFromString(pandaScenario(), "case.yaml");
  ASSERT_EQ(s.task_space.size(), 1u);
  EXPECT_EQ(s.task_space[0].name, "hand-table");
}

TEST(TaskSpaceScenario, AnUnknownSiteBodyOrGeomListsTheNamesWithADidYouMean) {
  SAFETWIST_SKIP_WITHOUT_MUJOCO();
  const std::string base = pandaScenario();
  const std::string site_line = "  hand: {site: flange, radius: 0.05}";
  expectNeedles(refusal(edited(base, site_line, "  hand: {site: flang, radius: 0.05}")),
                {"case.yaml:12:16: robot_geometry.hand.site", "no site 'flang' in " + kPanda,
                 "(sites: flange)", "did you mean 'flange'?"});
  expectNeedles(refusal(edited(base, site_line,
                               "  hand: {body: panda_lnk7, pos: [0, 0, 0.107], radius: 0.05}")),
                {"case.yaml:12:16: robot_geometry.hand.body", "no body 'panda_lnk7'",
                 "bodies: panda_link0, panda_link1", "panda_link7", "did you mean 'panda_link7'?"});
  expectNeedles(refusal(edited(base, site_line, "  hand: {geom: link5_visul}")),
                {"case.yaml:12:16: robot_geometry.hand.geom", "no geom 'link5_visul'",
                 "link4_visual_b", "did you mean 'link5_visual'?"});
  // A name in collision that is no piece, geom, body or site.
  expectNeedles(refusal(edited(base, "{robot: hand,", "{robot: hnd,")),
                {"case.yaml:16:13: collision[1].robot", "no piece of the robot named 'hnd'",
                 "robot_geometry: hand", "did you mean 'hand'?"});
  // An obstacle name that does not exist.
  expectNeedles(refusal(edited(base, "obstacle: table,", "obstacle: tabel,")),
                {"case.yaml:16:29: collision[1].obstacle", "no obstacle 'tabel'",
                 "(obstacles: table)", "did you mean 'table'?"});
}

TEST(TaskSpaceScenario, ARadiusAtOrBelowZeroIsRefused) {
  SAFETWIST_SKIP_WITHOUT_MUJOCO();
  const std::string base = pandaScenario();
  expectNeedles(
      refusal(edited(base, "{site: flange, radius: 0.05}", "{site: flange, radius: 0}")),
      {"case.yaml:12:32: robot_geometry.hand.radius", "expected a radius > 0 (m), got 0"});
  expectNeedles(refusal(edited(base, "  hand: {site: flange, radius: 0.05}",
                               "  hand: {body: panda_link7, from: [0, 0, 0], to: [0, 0, 0.1], "
                               "radius: -0.01}")),
                {"robot_geometry.hand.radius", "expected a radius > 0 (m), got -0.01"});
  expectNeedles(refusal(edited(base, "{type: half_space, normal: [0, 0, 1], offset: 0.3}",
                               "{type: sphere, pos: [0.5, 0, 0.3], radius: 0}")),
                {"case.yaml:14:53: obstacles.table.radius", "expected a radius > 0"});
}

TEST(TaskSpaceScenario, APairOfAdjacentBodiesIsRefused) {
  SAFETWIST_SKIP_WITHOUT_MUJOCO();
  // link4_visual_b (body panda_link4) and link5_visual (panda_link5): parent and child.
  const std::string text =
      pandaScenario() + "self_collision: {pairs: [[link4_visual_b, link5_visual]], margin: 0.01}\n";
  expectNeedles(refusal(text), {"case.yaml:18:26: self_collision.pairs[1]",
                                "bodies 'panda_link4' and 'panda_link5' are adjacent",
                                "pair bodies at least two joints apart"});
  // Two joints apart is accepted.
  const Scenario s = loadScenarioFromString(
      pandaScenario() + "self_collision: {pairs: [[link7_visual, link4_visual_b]], margin: 0.01}\n",
      "case.yaml");
  EXPECT_EQ(s.task_space.size(), 2u);
}

TEST(TaskSpaceScenario, AnObstacleTypeTheBackendCannotDoIsRefused) {
  SAFETWIST_SKIP_WITHOUT_MUJOCO();
  const std::string base = pandaScenario();
  const std::string table = "{type: half_space, normal: [0, 0, 1], offset: 0.3}";
  expectNeedles(refusal(edited(base, table, "{type: mesh, file: table.stl}")),
                {"case.yaml:14:17: obstacles.table.type", "mesh obstacles are not supported",
                 "half_space, sphere, capsule, box, cylinder"});
  expectNeedles(refusal(edited(base, table, "{type: half_spce, normal: [0, 0, 1], offset: 0.3}")),
                {"case.yaml:14:17: obstacles.table.type",
                 "expected one of half_space, sphere, capsule, box, cylinder, got 'half_spce'",
                 "did you mean 'half_space'?"});
}

TEST(TaskSpaceScenario, AnInitialConfigurationInCollisionNamesThePairAndTheDistance) {
  SAFETWIST_SKIP_WITHOUT_MUJOCO();
  // The table at z = 0.6 m: the flange (0.52 m up at q0, a 5 cm sphere) is below its top.
  const std::string inside = edited(pandaScenario(), "offset: 0.3}", "offset: 0.6}");
  const std::string message = refusal(inside);
  expectNeedles(message, {"case.yaml:8:3: initial_state.q", "puts 'hand' and 'table'",
                          "closer than the margin 0.02 m (barrier hand-table)",
                          "initial_state.allow_outside: true"});
  std::smatch distance;
  ASSERT_TRUE(std::regex_search(message, distance, std::regex("(-[0-9.]+) m apart at t = 0")))
      << message;
  // allow_outside: accepted; the distance named is the barrier's own at q0, t = 0.
  const Scenario s = loadScenarioFromString(
      edited(inside, "  q: [0.0, -0.3, 0.0, -2.0, 0.0, 1.8, 0.8]\n",
             "  q: [0.0, -0.3, 0.0, -2.0, 0.0, 1.8, 0.8]\n  allow_outside: true\n"),
      "case.yaml");
  ASSERT_TRUE(s.task_space_hard);
  std::unique_ptr<safety::BarrierGroup> group = s.task_space_hard->clone();
  Vector h(1);
  group->values(s.settings.q0, 0.0, h);
  EXPECT_EQ(std::stod(distance[1]), h[0] + 0.02) << message;
  EXPECT_LT(h[0] + 0.02, 0.0);  // inside the table
  EXPECT_EQ(s.task_space.size(), 1u);
}

TEST(TaskSpaceScenario, ANameThatWouldBreakTheLogsColumnsIsRefused) {
  SAFETWIST_SKIP_WITHOUT_MUJOCO();
  // A barrier is the column phi_<piece>-<obstacle> of log.csv, written unquoted: a comma in
  // a name shifted every column after it (the run went through and wrote a broken log).
  const std::string base = pandaScenario();
  expectNeedles(
      refusal(edited(edited(base, "  table: {", "  \"ta,ble\": {"), "obstacle: table",
                     "obstacle: \"ta,ble\"")),
      {"case.yaml:14:3: obstacles.ta,ble: the name 'ta,ble' has ','", "a column of log.csv"});
  expectNeedles(refusal(edited(edited(base, "  hand: {", "  \"my hand\": {"), "robot: hand",
                               "robot: \"my hand\"")),
                {"case.yaml:12:3: robot_geometry.my hand: the name 'my hand' has ' '"});
}

TEST(TaskSpaceScenario, AHalfSpaceIsTheSamePlaneForAnyLengthOfItsNormal) {
  SAFETWIST_SKIP_WITHOUT_MUJOCO();
  // {normal^T x <= offset}: scaling both by 1e300 is the same solid (the normal's plain
  // norm overflowed and the plane was another one).
  const auto distance = [](const std::string& table) {
    const Scenario s = loadScenarioFromString(
        edited(pandaScenario(), "{type: half_space, normal: [0, 0, 1], offset: 0.3}", table),
        "case.yaml");
    std::unique_ptr<safety::BarrierGroup> group = s.task_space_hard->clone();
    Vector h(1);
    group->values(s.settings.q0, 0.0, h);
    return h[0];
  };
  const double unit = distance("{type: half_space, normal: [0.6, 0, 0.8], offset: 0.3}");
  const double scaled = distance("{type: half_space, normal: [6e299, 0, 8e299], offset: 3e299}");
  const double small = distance("{type: half_space, normal: [6e-300, 0, 8e-300], offset: 3e-300}");
  EXPECT_NEAR(scaled, unit, 1e-15);
  EXPECT_NEAR(small, unit, 1e-15);
  EXPECT_GT(unit, 0.1);  // the hand is outside the solid, beyond the margin
}

TEST(TaskSpaceScenario, ARobotWithoutAFileIsRefused) {
  SAFETWIST_SKIP_WITHOUT_MUJOCO();
  const std::string planar =
      "name: case\n"
      "duration: 0.2\n"
      "control_rate: 1000.0\n"
      "integrator: {method: rk4, substeps: 1}\n"
      "robot: {type: planar3r_lumped, theta: [1.0425, 0.4398, 0.1788, 0.1742, 0.02809, "
      "0.04047]}\n"
      "controller_model: {type: constant_inertia, inertia: [0.8, 0.5, 0.35]}\n"
      "initial_state: {q: [0, 0, 0], q_dot: [0, 0, 0]}\n"
      "trajectory: {type: paper, amplitude: [1.5, 0.6, 0.9], start: 3.0, omega: 0.4}\n"
      "controller: {type: adaptive_super_twisting, c: 50, alpha: 2, rho: 50, kappa: 0.01, "
      "sigma0: 0.2, gamma0: 0}\n"
      "robot_geometry:\n"
      "  tip: {body: link3, pos: [0.4, 0, 0]}\n"
      "obstacles:\n"
      "  wall: {type: half_space, normal: [-1, 0, 0], offset: -0.9}\n"
      "collision:\n"
      "  - {robot: tip, obstacle: wall}\n"
      "safety: {method: reference_governor}\n";
  expectNeedles(refusal(planar),
                {"case.yaml:11:3: robot_geometry", "task-space barriers need the robot's file",
                 "robot types mujoco and pinocchio",
                 "keep the tip in a half-plane with "
                 "`workspace`"});
}

TEST(TaskSpaceScenario, ThePapersShaperIsRefusedNamingTheStagesThatKeepThem) {
  SAFETWIST_SKIP_WITHOUT_MUJOCO();
  expectNeedles(
      refusal(
          edited(pandaScenario(), "{method: reference_governor}", "{method: reference_shaping}")),
      {"case.yaml:17:18: safety.method", "the task-space and self-collision barriers are kept by",
       "reference_governor", "cbf_qp", "reference_shaping keeps linear constraints only"});
}

}  // namespace
}  // namespace safetwist::scenario
