// The registries of robot model types and trajectory types (registry/builtin.hpp) as the
// scenario loader uses them: every registered entry builds from its example, its
// schema's errors land at the key's file:line:column, a fixed or file-given number of joints
// is checked against the robot's, and the earlier spelling of planar3r_lumped's parameter
// names still reads in uncertainty.controller_model.parameters.

#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "safetwist/registry/builtin.hpp"
#include "safetwist/scenario/scenario.hpp"

#include "support/fuzz_dictionary.hpp"
#include "support/mujoco.hpp"

namespace safetwist::scenario {
namespace {

using Block = std::vector<std::pair<std::string, std::string>>;  // key, YAML value

const std::string kModelFile = SAFETWIST_SOURCE_DIR "/models/planar3r_paper.xml";
const Block kLumped = {{"theta", "[1.0425, 0.4398, 0.1788, 0.1742, 0.02809, 0.04047]"}};

/// A 3-joint CSV table in the temporary directory (absolute path).
std::string csvTable() {
  const auto path = std::filesystem::temp_directory_path() / "safetwist_registry_test.csv";
  std::ofstream(path) << "t,q1,q2,q3\n0,0,0,0\n1,0.1,0.2,0.3\n";
  return path.string();
}

/// "[x, x, ...]" with n entries.
std::string listOf(int n, const std::string& x) {
  std::string out = "[";
  for (int i = 0; i < n; ++i) out += (i ? ", " : "") + x;
  return out + "]";
}

/// A planar_arm block with n links.
Block armBlock(int n) {
  return {{"masses", listOf(n, "1")},
          {"lengths", listOf(n, "0.5")},
          {"com_distances", listOf(n, "0.25")},
          {"inertias", listOf(n, "0.02")}};
}

/// An entry's example as a scenario writes it: one number for a scalar, a list otherwise, a
/// word (a file named relative to the repository's root) as an absolute path.
Block exampleBlock(const ParameterSchema& schema, const ParameterValues& example) {
  Block block;
  for (const auto& [key, value] : example.entries()) {
    const ParameterSpec* spec = schema.find(key);
    EXPECT_NE(spec, nullptr) << key;
    if (!spec) continue;
    if (!spec->isNumeric()) {
      const bool relative = std::filesystem::path(value.word).is_relative();
      block.emplace_back(key, relative && spec->shape == ParameterShape::kText
                                  ? std::string(SAFETWIST_SOURCE_DIR) + "/" + value.word
                                  : value.word);
    } else if (spec->shape == ParameterShape::kScalar ||
               spec->shape == ParameterShape::kWholeNumber) {
      block.emplace_back(key, formatNumber(value.numbers[0]));
    } else {
      std::string list = "[";
      for (Eigen::Index i = 0; i < value.numbers.size(); ++i) {
        list += (i ? ", " : "") + formatNumber(value.numbers[i]);
      }
      block.emplace_back(key, list + "]");
    }
  }
  return block;
}

/// The number of joints of a model type's example: fixed, the length of its list key, or
/// the file's (the model built through the entry).
int exampleDof(const model::ModelEntry& entry) {
  switch (entry.dof_source) {
    case model::DofSource::kFixed:
      return entry.fixed_dof;
    case model::DofSource::kListLength:
      return static_cast<int>(entry.example.vector(entry.dof_key).size());
    case model::DofSource::kFile:
      break;
  }
  ParameterValues v;
  for (const auto& [key, value] : entry.example.entries()) {
    const ParameterSpec* spec = entry.schema.find(key);
    ParameterValue absolute = value;
    if (spec && spec->shape == ParameterShape::kText &&
        std::filesystem::path(value.word).is_relative()) {
      absolute.word = std::string(SAFETWIST_SOURCE_DIR) + "/" + value.word;
    }
    v.set(key, absolute);
  }
  return entry.make(entry.schema.complete(v, 0, ""), {}).model->dof();
}

/// Every registered model type's example block (type excluded), with its n.
std::map<std::string, std::pair<Block, int>> minimalModels() {
  std::map<std::string, std::pair<Block, int>> out;
  for (const model::ModelEntry& entry : registry::models().entries()) {
    out[entry.name] = {exampleBlock(entry.schema, entry.example), exampleDof(entry)};
  }
  return out;
}

/// The same for the trajectory types.
std::map<std::string, std::pair<Block, int>> minimalTrajectories() {
  std::map<std::string, std::pair<Block, int>> out;
  for (const trajectory::TrajectoryEntry& entry : registry::trajectories().entries()) {
    out[entry.name] = {exampleBlock(entry.schema, entry.example), entry.example_dof};
  }
  return out;
}

/// A paper trajectory of n joints.
Block paperBlock(int n) { return {{"amplitude", listOf(n, "0.1")}}; }

/// A scenario text with `section` written in block style, one key a line, so that the line
/// and column of each key are known: line of key k (0-based) = first_line + 1 + k.
struct Text {
  std::string yaml;
  std::map<std::string, int> line;  ///< "section.key" -> 1-based line
};

void writeSection(Text& t, int& next_line, const std::string& section, const std::string& type,
                  const Block& block) {
  t.yaml += section + ":\n  type: " + type + "\n";
  t.line[section + ".type"] = next_line + 1;
  next_line += 2;
  for (const auto& [key, value] : block) {
    t.yaml += "  " + key + ": " + value + "\n";
    t.line[section + "." + key] = next_line++;
  }
}

Text scenarioText(const std::string& robot_type, const Block& robot,
                  const std::string& trajectory_type, const Block& trajectory,
                  const std::string& extra = "") {
  Text t;
  t.yaml = "duration: 0.01\ncontrol_rate: 1000\ncontroller: {type: pd, kp: 100, kd: 20}\n";
  int next_line = 4;
  writeSection(t, next_line, "robot", robot_type, robot);
  writeSection(t, next_line, "trajectory", trajectory_type, trajectory);
  t.yaml += extra;
  return t;
}

std::string loadError(const std::string& yaml, const std::vector<std::string>& overrides = {}) {
  try {
    loadScenarioFromString(yaml, "t.yaml", overrides);
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "(loaded)";
}

/// "t.yaml:LINE:COLUMN: " of the value of `key` on its line (written "  key: value").
std::string at(const Text& t, const std::string& dotted, int extra_column = 0) {
  const std::string key = dotted.substr(dotted.find('.') + 1);
  return "t.yaml:" + std::to_string(t.line.at(dotted)) + ":" +
         std::to_string(2 + static_cast<int>(key.size()) + 2 + 1 + extra_column) + ": ";
}

TEST(ModelRegistry, EveryEntryIsDocumentedAndHasAnExample) {
  for (const model::ModelEntry& entry : registry::models().entries()) {
    SCOPED_TRACE(entry.name);
    for (const ParameterSpec& spec : entry.schema.specs()) {
      if (spec.presence == ParameterPresence::kRequired) {
        EXPECT_TRUE(entry.example.has(spec.key)) << spec.key;
      }
    }
    EXPECT_FALSE(entry.summary.empty());
    EXPECT_FALSE(entry.documentation.empty());
    EXPECT_TRUE(entry.make);
    for (const ParameterSpec& spec : entry.schema.specs()) {
      EXPECT_FALSE(spec.text.empty()) << spec.key;
    }
    if (entry.dof_source == model::DofSource::kFixed) {
      EXPECT_GT(entry.fixed_dof, 0);
    }
    if (entry.dof_source == model::DofSource::kListLength) {
      const ParameterSpec* spec = entry.schema.find(entry.dof_key);
      ASSERT_NE(spec, nullptr);
      EXPECT_EQ(spec->shape, ParameterShape::kList);
    }
  }
  for (const trajectory::TrajectoryEntry& entry : registry::trajectories().entries()) {
    SCOPED_TRACE(entry.name);
    EXPECT_GT(entry.example_dof, 0);
    for (const ParameterSpec& spec : entry.schema.specs()) {
      if (spec.presence == ParameterPresence::kRequired) {
        EXPECT_TRUE(entry.example.has(spec.key)) << spec.key;
      }
    }
    EXPECT_FALSE(entry.summary.empty());
    EXPECT_FALSE(entry.documentation.empty());
    for (const ParameterSpec& spec : entry.schema.specs()) {
      EXPECT_FALSE(spec.text.empty()) << spec.key;
    }
  }
}

using testing::dictionaryWords;

/// Every type name and key of every model and trajectory type is a word of the fuzz
/// dictionaries, so that a new type cannot be left out of the fuzzing unnoticed.
TEST(ModelRegistry, EveryWordOfEveryModelAndTrajectoryIsInTheFuzzDictionaries) {
  const std::set<std::string> loader = dictionaryWords("scenario_loader.dict");
  const std::set<std::string> set_override = dictionaryWords("set_override.dict");
  std::vector<std::pair<std::string, const ParameterSchema*>> types;
  for (const model::ModelEntry& e : registry::models().entries()) {
    types.emplace_back(e.name, &e.schema);
  }
  for (const trajectory::TrajectoryEntry& e : registry::trajectories().entries()) {
    types.emplace_back(e.name, &e.schema);
  }
  for (const auto& [name, schema] : types) {
    std::vector<std::string> words = {name};
    for (const ParameterSpec& spec : schema->specs()) words.push_back(spec.key);
    for (const std::string& word : words) {
      EXPECT_TRUE(loader.contains(word + ": ")) << name << ": '" << word << ": '";
      EXPECT_TRUE(set_override.contains(word + "=")) << name << ": '" << word << "='";
      EXPECT_TRUE(set_override.contains(word + ".")) << name << ": '" << word << ".'";
    }
  }
}

/// docs/scenario.md describes every model and trajectory type (`type: NAME`) and its keys.
TEST(ModelRegistry, EveryModelAndTrajectoryIsInTheKeyReference) {
  std::ifstream in(std::string(SAFETWIST_SOURCE_DIR) + "/docs/scenario.md");
  ASSERT_TRUE(in);
  const std::string docs((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::vector<std::pair<std::string, const ParameterSchema*>> types;
  for (const model::ModelEntry& e : registry::models().entries()) {
    types.emplace_back(e.name, &e.schema);
  }
  for (const trajectory::TrajectoryEntry& e : registry::trajectories().entries()) {
    types.emplace_back(e.name, &e.schema);
  }
  for (const auto& [name, schema] : types) {
    EXPECT_NE(docs.find("`type: " + name + "`"), std::string::npos) << name;
    for (const ParameterSpec& spec : schema->specs()) {
      EXPECT_TRUE(docs.find("`" + spec.key + "`") != std::string::npos ||
                  docs.find("`" + spec.key + ":`") != std::string::npos)
          << name << "." << spec.key;
    }
  }
}

TEST(ModelRegistry, EveryModelBuildsFromAMinimalBlockAsRobotAndAsControllerModel) {
  for (const auto& [type, example] : minimalModels()) {
    SCOPED_TRACE(type);
    const auto& [block, n] = example;
    const Text t = scenarioText(type, block, "paper", paperBlock(n));
    const Scenario s = loadScenarioFromString(t.yaml, "t.yaml");
    ASSERT_NE(s.robot_type, nullptr);
    EXPECT_EQ(s.robot_type->name, type);
    EXPECT_EQ(s.robot->dof(), n);
    EXPECT_EQ(s.robot_description.rfind(type, 0), 0u) << s.robot_description;
    // The same block as the controller's own model, on that robot.
    std::string flow = "{type: " + type;
    for (const auto& [key, value] : block) flow += ", " + key + ": " + value;
    const Scenario c = loadScenarioFromString(t.yaml, "t.yaml", {"controller_model=" + flow + "}"});
    EXPECT_EQ(c.controller_model->dof(), n);
    EXPECT_EQ(c.controller_model_description, "own " + s.robot_description + " parameters");
    // And the run starts: the simulator is made from the registered type.
    EXPECT_NE(s.makeSimulator(), nullptr);
  }
  // The model file is recorded as an input of the scenario.
  if (SAFETWIST_WITH_MUJOCO) {
    const Text t = scenarioText("mujoco", {{"file", kModelFile}}, "paper", paperBlock(3));
    EXPECT_EQ(loadScenarioFromString(t.yaml, "t.yaml").input_files,
              std::vector<std::string>{kModelFile});
  }
}

TEST(ModelRegistry, SchemaErrorsLandAtTheKeysLineAndColumn) {
  for (const model::ModelEntry& entry : registry::models().entries()) {
    const auto [block, n] = minimalModels().at(entry.name);
    for (const ParameterSpec& spec : entry.schema.specs()) {
      if (!spec.isNumeric() || !std::isfinite(spec.range.min)) continue;
      SCOPED_TRACE(entry.name + "." + spec.key);
      // The key set below its bound: a number for one entry, a list whose first entry is bad.
      const std::string bad = formatNumber(spec.range.min - 1.0);
      const bool list = spec.shape != ParameterShape::kScalar &&
                        spec.shape != ParameterShape::kPerJoint &&
                        spec.shape != ParameterShape::kWholeNumber;
      const int count = spec.shape == ParameterShape::kFixedList ? spec.size : n;
      const std::string bad_list = "[" + bad + (count > 1 ? ", " : "") +
                                   (count > 1 ? listOf(count - 1, "1").substr(1) : "]");
      Block changed;
      bool replaced = false;
      for (const auto& [key, value] : block) {
        if (key == spec.key) {
          changed.emplace_back(key, list ? bad_list : bad);
          replaced = true;
        } else {
          changed.emplace_back(key, value);
        }
      }
      if (!replaced) changed.emplace_back(spec.key, list ? bad_list : bad);
      const Text t = scenarioText(entry.name, changed, "paper", paperBlock(n));
      const std::string message = loadError(t.yaml);
      const std::string where = at(t, "robot." + spec.key, list ? 1 : 0) + "robot." + spec.key +
                                (list ? "[1]" : "") + ": expected " + spec.range.describe();
      EXPECT_NE(message.find(where), std::string::npos) << message << "\nexpected: " << where;
    }
    // An unknown key, at its line, and a missing required key, at the section.
    SCOPED_TRACE(entry.name);
    Block unknown = block;
    unknown.emplace_back("nope", "1");
    const Text u = scenarioText(entry.name, unknown, "paper", paperBlock(n));
    EXPECT_NE(loadError(u.yaml).find("t.yaml:" + std::to_string(u.line.at("robot.nope")) +
                                     ":3: robot.nope: unknown key"),
              std::string::npos)
        << loadError(u.yaml);
    for (const ParameterSpec& spec : entry.schema.specs()) {
      if (spec.presence != ParameterPresence::kRequired) continue;
      Block without;
      for (const auto& kv : block) {
        if (kv.first != spec.key) without.push_back(kv);
      }
      const Text m = scenarioText(entry.name, without, "paper", paperBlock(n));
      EXPECT_NE(loadError(m.yaml).find("robot." + spec.key + ": required key is missing"),
                std::string::npos)
          << loadError(m.yaml);
    }
  }
}

TEST(ModelRegistry, LumpedThetaSumsOfInertiasArePositiveAtTheirEntry) {
  const Text t =
      scenarioText("planar3r_lumped", {{"theta", "[1.0425, 0, 0.1788, 0.1742, 0.02809, 0.04047]"}},
                   "paper", paperBlock(3));
  const std::string message = loadError(t.yaml);
  // Entry 2 of the flow list "[1.0425, 0, ...": 9 characters after the '['.
  EXPECT_NE(message.find(at(t, "robot.theta", 9) + "robot.theta[2]: expected > 0"),
            std::string::npos)
      << message;
}

TEST(ModelRegistry, AFixedOrFileGivenJointCountOtherThanTheRobotsIsRefused) {
  // A 2-joint planar_arm robot; every other type as its controller model.
  const Block arm2 = {{"masses", "[1, 1]"},
                      {"lengths", "[0.5, 0.5]"},
                      {"com_distances", "[0.25, 0.25]"},
                      {"inertias", "[0.02, 0.02]"}};
  const Text t = scenarioText(
      "planar_arm", arm2, "paper", {{"amplitude", "[0.1, 0.1]"}},
      "controller_model:\n  type: planar3r_lumped\n  theta: " + kLumped.front().second + "\n");
  const int line = t.line.at("trajectory.amplitude") + 2;  // controller_model.type
  EXPECT_NE(loadError(t.yaml).find("t.yaml:" + std::to_string(line) +
                                   ":9: controller_model.type: planar3r_lumped has 3 joints, the "
                                   "robot has 2"),
            std::string::npos)
      << loadError(t.yaml);
  // The same for every registered type with a fixed n, as a --set, on an arm of n + 1 links.
  for (const model::ModelEntry& entry : registry::models().entries()) {
    if (entry.dof_source != model::DofSource::kFixed) continue;
    std::string flow = "{type: " + entry.name;
    const Block block = minimalModels().at(entry.name).first;
    for (const auto& [key, value] : block) flow += ", " + key + ": " + value;
    const int other = entry.fixed_dof + 1;
    const Text plain = scenarioText("planar_arm", armBlock(other), "paper", paperBlock(other));
    EXPECT_NE(loadError(plain.yaml, {"controller_model=" + flow + "}"})
                  .find(entry.name + " has " + std::to_string(entry.fixed_dof) +
                        " joints, the robot has " + std::to_string(other)),
              std::string::npos)
        << entry.name;
  }
  if (SAFETWIST_WITH_MUJOCO) {
    // A file's joint count: at the file key.
    const Text f = scenarioText("planar_arm", arm2, "paper", {{"amplitude", "[0.1, 0.1]"}},
                                "controller_model:\n  type: mujoco\n  file: " + kModelFile + "\n");
    EXPECT_NE(loadError(f.yaml).find("t.yaml:" + std::to_string(line + 1) +
                                     ":9: controller_model.file: " + kModelFile +
                                     " has 3 joints, the robot has 2"),
              std::string::npos)
        << loadError(f.yaml);
  }
  // A list's length (planar_arm's masses): at the list.
  const Text l = scenarioText("planar3r_lumped", kLumped, "paper", {{"amplitude", "[1, 1, 1]"}},
                              "controller_model:\n  type: planar_arm\n  masses: [1, 1]\n");
  const int masses_line = l.line.at("trajectory.amplitude") + 3;
  EXPECT_NE(loadError(l.yaml).find("t.yaml:" + std::to_string(masses_line) +
                                   ":11: controller_model.masses: expected 3 values (one per "
                                   "joint of the robot), got 2"),
            std::string::npos)
      << loadError(l.yaml);
}

TEST(ModelRegistry, AStepperMethodNeedsARobotOfItsType) {
  SAFETWIST_SKIP_WITHOUT_MUJOCO();  // mujoco is the only type with a stepper
  const Text t = scenarioText("planar3r_lumped", kLumped, "paper", {{"amplitude", "[1, 1, 1]"}},
                              "integrator: {method: mujoco}\n");
  EXPECT_NE(loadError(t.yaml).find("integrator.method: mujoco steps a robot of type mujoco, the "
                                   "robot is planar3r_lumped (hint: use robot: {type: mujoco, "
                                   "file: ...}, or method rk4)"),
            std::string::npos)
      << loadError(t.yaml);
  const Text m = scenarioText("mujoco", {{"file", kModelFile}}, "paper", paperBlock(3),
                              "integrator: {method: mujoco}\n");
  const Scenario s = loadScenarioFromString(m.yaml, "t.yaml");
  EXPECT_TRUE(s.mujoco_plant);
  EXPECT_NE(s.makeSimulator(), nullptr);
}

TEST(TrajectoryRegistry, EveryTrajectoryBuildsFromAMinimalBlock) {
  for (const auto& [type, example] : minimalTrajectories()) {
    SCOPED_TRACE(type);
    const auto& [block, n] = example;
    const Text t = scenarioText("planar_arm", armBlock(n), type, block);
    const Scenario s = loadScenarioFromString(t.yaml, "t.yaml");
    EXPECT_EQ(s.trajectory->dof(), n);
    EXPECT_EQ(s.trajectory_description.rfind(type, 0), 0u) << s.trajectory_description;
  }
  const Text csv = scenarioText("planar3r_lumped", kLumped, "csv", {{"file", csvTable()}});
  const Scenario s = loadScenarioFromString(csv.yaml, "t.yaml");
  EXPECT_EQ(s.trajectory_description, "csv " + csvTable());
  EXPECT_EQ(s.input_files, std::vector<std::string>{csvTable()});
}

TEST(TrajectoryRegistry, SchemaErrorsLandAtTheKeysLineAndColumn) {
  const Block paper = paperBlock(3);
  const auto with = [&](const std::string& key, const std::string& value) {
    Block b = paper;
    b.emplace_back(key, value);
    return scenarioText("planar3r_lumped", kLumped, "paper", b);
  };
  const Text omega = with("omega", "0");
  EXPECT_NE(loadError(omega.yaml)
                .find(at(omega, "trajectory.omega") + "trajectory.omega: expected > 0, got 0"),
            std::string::npos)
      << loadError(omega.yaml);
  const Text big = with("half_cycles", "1000002");
  EXPECT_NE(loadError(big.yaml).find(at(big, "trajectory.half_cycles") +
                                     "trajectory.half_cycles: expected in [0, 1000000], got "
                                     "1000002"),
            std::string::npos)
      << loadError(big.yaml);
  const Text fraction = with("half_cycles", "2.5");
  EXPECT_NE(loadError(fraction.yaml)
                .find(at(fraction, "trajectory.half_cycles") +
                      "trajectory.half_cycles: expected a whole number"),
            std::string::npos)
      << loadError(fraction.yaml);
  // An odd count (the ramp-down would start 2 q0 away from the ramp's value): at the key.
  const Text odd = with("half_cycles", "5");
  EXPECT_NE(loadError(odd.yaml).find(at(odd, "trajectory.half_cycles") +
                                     "trajectory.half_cycles: expected an even number"),
            std::string::npos)
      << loadError(odd.yaml);
  EXPECT_NO_THROW(loadScenarioFromString(with("half_cycles", "4").yaml, "t.yaml"));
  // A wrong amplitude size, and a CSV file that cannot be read (named in the message).
  const Text size =
      scenarioText("planar3r_lumped", kLumped, "paper", {{"amplitude", "[1.5, 0.6]"}});
  EXPECT_NE(loadError(size.yaml).find(at(size, "trajectory.amplitude") +
                                      "trajectory.amplitude: expected 3 values"),
            std::string::npos)
      << loadError(size.yaml);
  const Text missing =
      scenarioText("planar3r_lumped", kLumped, "csv", {{"file", "/nonexistent/table.csv"}});
  EXPECT_NE(loadError(missing.yaml).find("trajectory: /nonexistent/table.csv"), std::string::npos)
      << loadError(missing.yaml);
}

TEST(ModelParameterNames, EveryModelSpellsThemNameUnderscoreIndex) {
  for (const auto& [type, example] : minimalModels()) {
    const auto& [block, n] = example;
    const Text t = scenarioText(
        type, block, "paper", paperBlock(n),
        "controller_model: {type: constant_inertia, inertia: " + listOf(n, "1") + "}\n");
    const Scenario s = loadScenarioFromString(t.yaml, "t.yaml");
    for (const model::DynamicsModel* m : {s.robot.get(), s.controller_model.get()}) {
      for (const std::string& name : m->parameterNames()) {
        // Every index follows an underscore: no letter directly before a digit.
        for (std::size_t i = 1; i < name.size(); ++i) {
          EXPECT_FALSE(std::isdigit(static_cast<unsigned char>(name[i])) &&
                       std::isalpha(static_cast<unsigned char>(name[i - 1])))
              << type << ": " << name;
        }
      }
    }
  }
}

TEST(ModelParameterNames, TheEarlierSpellingStillReadsInUncertainty) {
  const Text t = scenarioText("planar3r_lumped", kLumped, "paper", paperBlock(3),
                              "controller_model: {type: constant_inertia, inertia: [1, 1, 1]}\n");
  const Scenario s = loadScenarioFromString(
      t.yaml, "t.yaml",
      {"uncertainty.controller_model={relative: 0.1, parameters: [bias.theta1, inertia_2, "
       "bias.viscous_friction3, bias.theta_4]}"});
  EXPECT_EQ(s.uncertainty.model_parameters,
            (std::vector<std::string>{"bias.theta_1", "inertia_2", "bias.viscous_friction_3",
                                      "bias.theta_4"}));
  const RunVariation v = s.drawVariation(7);
  ASSERT_GE(v.drawn.size(), 4u);
  EXPECT_EQ(v.drawn[0].first, "mismatch.inertia_2");
  EXPECT_EQ(v.drawn[1].first, "mismatch.bias.theta_1");
  // A name that is neither spelling is still refused, naming the current ones.
  const std::string message = loadError(
      t.yaml, {"uncertainty.controller_model={relative: 0.1, parameters: [bias.theta7]}"});
  EXPECT_NE(message.find("unknown parameter 'bias.theta7'"), std::string::npos) << message;
  EXPECT_NE(message.find("bias.theta_1"), std::string::npos) << message;
}

}  // namespace
}  // namespace safetwist::scenario
