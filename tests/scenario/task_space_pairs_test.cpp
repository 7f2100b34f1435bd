// Self-collision pairs on a file written the way today's arm files are
// (tests/mujoco/data/modern_arm/: collision capsules on three links, visual meshes, a
// <contact><exclude> of base and link1): all_pairs takes the file's colliding sphere and
// capsule geoms, leaves out adjacent bodies and the file's exclusions, and explicit pairs of
// adjacent or excluded bodies are refused at load.
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "safetwist/scenario/scenario.hpp"

#include "support/mujoco.hpp"

namespace safetwist::scenario {
namespace {

const std::string kSource = SAFETWIST_SOURCE_DIR;
const std::string kArm = kSource + "/tests/mujoco/data/modern_arm/modern_arm.xml";

std::string scenarioOn(const std::string& file, const std::string& self_collision) {
  return "name: pairs\nduration: 0.01\ncontrol_rate: 1000\n"
         "robot: {type: mujoco, file: \"" +
         file +
         "\"}\n"
         "trajectory: {type: paper, amplitude: [0.1, 0.1, 0.1]}\n"
         "controller: {type: pd, kp: 100, kd: 20}\n"
         "self_collision: " +
         self_collision + "\nsafety: {method: reference_governor}\n";
}

std::string loadError(const std::string& yaml) {
  try {
    loadScenarioFromString(yaml, "pairs.yaml");
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "";
}

/// A copy of the arm with one more exclusion (link1 and link3), its meshes found by an
/// absolute meshdir.
std::string armExcludingLink1AndLink3() {
  std::ifstream in(kArm);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto replace = [&text](const std::string& from, const std::string& to) {
    const std::size_t at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) text.replace(at, from.size(), to);
  };
  replace("meshdir=\"assets\"", "meshdir=\"" + kSource + "/tests/mujoco/data/modern_arm/assets\"");
  replace(
      "<exclude body1=\"base\" body2=\"link1\"/>",
      "<exclude body1=\"base\" body2=\"link1\"/>\n    <exclude body1=\"link1\" body2=\"link3\"/>");
  const std::filesystem::path path =
      std::filesystem::temp_directory_path() / "safetwist_pairs_excluding.xml";
  std::ofstream(path) << text;
  return path.string();
}

TEST(TaskSpacePairs, AllPairsTakesTheFilesCollisionCapsulesButNotNeighbours) {
  SAFETWIST_SKIP_WITHOUT_MUJOCO();
  const Scenario s =
      loadScenarioFromString(scenarioOn(kArm, "{all_pairs: true, margin: 0.01}"), "pairs.yaml");
  // link1-link2 and link2-link3 are parent and child; the meshes do not collide (contype 0):
  // one pair is left, link1's capsule against link3's (unnamed geoms: body and geom id).
  ASSERT_EQ(s.task_space.size(), 1u);
  EXPECT_EQ(s.task_space[0].name, "link1_geom2-link3_geom6");
  EXPECT_TRUE(s.task_space[0].self);
  EXPECT_EQ(s.task_space[0].margin, 0.01);
  // Straight up at q = 0: the capsules' cores are 0.3 m apart along z (link1's ends at 0.4
  // m, link3's starts at 0.7 m), less the radii 0.05 and 0.03, less the margin.
  std::unique_ptr<safety::BarrierGroup> group = s.task_space_hard->clone();
  Vector h(1);
  group->values(Vector::Zero(3), 0.0, h);
  EXPECT_NEAR(h[0], 0.3 - 0.05 - 0.03 - 0.01, 1e-12);
}

TEST(TaskSpacePairs, AdjacentBodiesAreRefused) {
  SAFETWIST_SKIP_WITHOUT_MUJOCO();
  const std::string message = loadError(scenarioOn(kArm, "{pairs: [[link1, link2]]}"));
  EXPECT_NE(message.find("pairs.yaml:7:"), std::string::npos) << message;
  EXPECT_NE(message.find("bodies 'link1' and 'link2' are adjacent"), std::string::npos) << message;
}

TEST(TaskSpacePairs, TheFilesExclusionsAreHonoured) {
  SAFETWIST_SKIP_WITHOUT_MUJOCO();
  const std::string file = armExcludingLink1AndLink3();
  const std::string explicit_pair = loadError(scenarioOn(file, "{pairs: [[link1, link3]]}"));
  EXPECT_NE(explicit_pair.find("excludes contacts between bodies 'link1' and 'link3'"),
            std::string::npos)
      << explicit_pair;
  // all_pairs leaves the excluded pair out, and then has none.
  const std::string all = loadError(scenarioOn(file, "{all_pairs: true}"));
  EXPECT_NE(all.find("self_collision.all_pairs: no pair"), std::string::npos) << all;
  std::filesystem::remove(file);
}

TEST(TaskSpacePairs, ABodyWithoutSphereOrCapsuleIsNamed) {
  SAFETWIST_SKIP_WITHOUT_MUJOCO();
  // base carries only its visual mesh.
  const std::string message = loadError(scenarioOn(kArm, "{pairs: [[base, link3]]}"));
  EXPECT_NE(message.find("body 'base' has no sphere or capsule geom"), std::string::npos)
      << message;
}

}  // namespace
}  // namespace safetwist::scenario
