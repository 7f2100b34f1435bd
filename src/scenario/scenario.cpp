#include "safetwist/scenario/scenario.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <string_view>
#include <tuple>
#include <utility>

#include <yaml-cpp/depthguard.h>
#include <yaml-cpp/yaml.h>

#include "safetwist/common/input_file.hpp"
#include "safetwist/model/constant_inertia_model.hpp"
#include "safetwist/model/planar3r_lumped.hpp"
#include "safetwist/model/planar_arm.hpp"
#include "safetwist/registry/builtin.hpp"
#include "safetwist/safety/position_barrier.hpp"
#include "safetwist/safety/reference_clamp.hpp"
#include "safetwist/safety/reference_shaper.hpp"
#include "safetwist/scenario/comparison.hpp"

#include "robustness_sections.hpp"
#include "task_space.hpp"
#include "yaml_reader.hpp"

namespace safetwist::scenario {
namespace {

/// Upper bounds that keep a typo from exhausting memory or time: 2e7 ticks (5.5 h at 1 kHz;
/// the log holds every tick, ~10 GB at 60 columns) and 10^4 plant steps per tick.
constexpr double kMaxTicks = 2e7;
constexpr long kMaxSubsteps = 10000;
/// A scenario file is a page of settings (the shipped ones are below 4 KiB): 1 MiB bounds
/// what is read before anything is checked (the values in it: yaml_reader.hpp kMaxValues).
constexpr std::uintmax_t kMaxScenarioBytes = std::uintmax_t{1} << 20;

using detail::Context;
using detail::describe;
using detail::MapReader;
using detail::readActuation;
using detail::readDisturbance;
using detail::readMeasurement;
using detail::readUncertainty;

// ---- sections --------------------------------------------------------------------------

/// A model read from a robot description, and the registered type that built it (null for
/// the transformations `robot` and `constant_inertia` of controller_model).
struct BuiltModel {
  std::unique_ptr<model::DynamicsModel> model;
  std::string description;
  std::string file = {};  ///< the model file the type read (mujoco: the MJCF / URDF file)
  const model::ModelEntry* type = nullptr;
};

/// Reports a ParameterError of an entry's factory, whose key is the entry's own (without the
/// section), at that key inside `in` (failAtParameter).
[[noreturn]] void failAtEntryParameter(const MapReader& in, const ParameterError& e) {
  const std::string section = in.key("");  // "robot." or "" at the top level
  if (section.empty() || e.key().rfind(section, 0) == 0) detail::failAtParameter(in, e);
  detail::failAtParameter(in, ParameterError(section + e.key(), e.index(), e.message(), e.hint()));
}

/// The keys of a registered robot type (registry/builtin.hpp) read from `in`, after its
/// `type`: n found as the entry says (fixed, the length of a list key, or the file's), then
/// the schema's keys for n joints, then the entry's factory. expected_dof > 0: the model
/// must have that many joints (a controller model: the robot's).
BuiltModel buildRobot(MapReader& in, const model::ModelEntry& entry, int expected_dof) {
  const Context& ctx = in.context();
  int n = expected_dof;
  switch (entry.dof_source) {
    case model::DofSource::kFixed:
      if (expected_dof > 0 && expected_dof != entry.fixed_dof) {
        ctx.fail(in.node()["type"], in.key("type"),
                 entry.name + " has " + std::to_string(entry.fixed_dof) +
                     " joints, the robot has " + std::to_string(expected_dof));
      }
      n = entry.fixed_dof;
      break;
    case model::DofSource::kListLength: {
      // The list's length is n: checked (at most the spec's size) before anything is built.
      const ParameterSpec* spec = entry.schema.find(entry.dof_key);
      if (!spec || spec->shape != ParameterShape::kList) {
        throw ConfigError(entry.name + ": dof_key '" + entry.dof_key + "' is not a list key");
      }
      n = static_cast<int>(
          in.anyVector(entry.dof_key, static_cast<std::size_t>(spec->size)).size());
      if (expected_dof > 0 && n != expected_dof) {
        ctx.fail(in.node()[entry.dof_key], in.key(entry.dof_key),
                 "expected " + std::to_string(expected_dof) +
                     " values (one per joint of the robot), got " + std::to_string(n));
      }
      break;
    }
    case model::DofSource::kFile:
      break;  // the factory checks expected_dof
  }
  const ParameterValues values = detail::readParameters(in, entry.schema, n);
  in.finish();
  const model::ModelContext context{ctx.directory, ctx.files_read.get(), expected_dof};
  try {
    model::BuiltModel built = entry.make(values, context);
    return {std::move(built.model), std::move(built.description), std::move(built.file), &entry};
  } catch (const ParameterError& e) {
    failAtEntryParameter(in, e);
  }
}

BuiltModel buildRobotSection(const Context& ctx, const YAML::Node& node, const std::string& path,
                             int expected_dof) {
  MapReader in(ctx, node, path);
  const Registry<model::ModelEntry>& models = registry::models();
  const model::ModelEntry& entry = models.at(in.choice("type", models.names()));
  try {
    return buildRobot(in, entry, expected_dof);
  } catch (const ScenarioError&) {
    throw;
  } catch (const ConfigError& e) {  // a model the type's constructor or engine rejects
    ctx.fail(node, path, e.what());
  }
}

BuiltModel scaledCopy(const model::DynamicsModel& robot, double k) {
  if (const auto* lumped = dynamic_cast<const model::Planar3rLumped*>(&robot)) {
    return {std::make_unique<model::Planar3rLumped>(lumped->withScaledInertia(k)), ""};
  }
  if (const auto* arm = dynamic_cast<const model::PlanarArm*>(&robot)) {
    return {std::make_unique<model::PlanarArm>(arm->withScaledInertia(k)), ""};
  }
  throw ConfigError("inertia_scale is not supported for robot model " + robot.name());
}

BuiltModel buildControllerModel(const Context& ctx, const YAML::Node& node,
                                const model::DynamicsModel& robot) {
  const int n = robot.dof();
  if (!node.IsDefined() || node.IsNull()) return {robot.clone(), "same as robot"};
  MapReader in(ctx, node, "controller_model");
  static const std::string kDefault = "robot";
  // robot and constant_inertia transform the robot; every registered robot type is a model
  // of its own.
  std::vector<std::string> types = {"robot", "constant_inertia"};
  for (const std::string& name : registry::models().names()) types.push_back(name);
  const std::string type = in.choice("type", types, &kDefault);
  try {
    if (type == "robot") {
      const double k = in.number("inertia_scale", 1.0);
      if (!(k > 0.0)) {
        ctx.fail(node["inertia_scale"], "controller_model.inertia_scale",
                 "expected a number > 0, got " + formatNumber(k));
      }
      in.finish();
      if (k == 1.0) return {robot.clone(), "same as robot"};
      BuiltModel scaled = scaledCopy(robot, k);
      scaled.description = "robot with masses and inertias scaled by " + formatNumber(k);
      return scaled;
    }
    if (type == "constant_inertia") {
      // inertia: n numbers (a diagonal) or n lists of n numbers (a full matrix).
      const YAML::Node inertia = in.required("inertia");
      Matrix m = Matrix::Zero(n, n);
      if (inertia.IsSequence() && inertia.size() > 0 && inertia[0].IsSequence()) {
        if (static_cast<int>(inertia.size()) != n) {
          ctx.fail(
              inertia, "controller_model.inertia",
              "expected " + std::to_string(n) + " rows, got " + std::to_string(inertia.size()));
        }
        for (int i = 0; i < n; ++i) {
          m.row(i) =
              in.toVector(inertia[i], "controller_model.inertia[" + std::to_string(i + 1) + "]", n,
                          false, "one per joint")
                  .transpose();
        }
      } else {
        m.diagonal() = in.toVector(inertia, "controller_model.inertia", n, false,
                                   "the diagonal of M^, one per joint; or n rows of n");
      }
      BuiltModel bias{robot.clone(), "robot"};
      if (in.has("bias_model")) {
        bias = buildRobotSection(ctx, in.optional("bias_model"), "controller_model.bias_model", n);
      }
      in.finish();
      return {std::make_unique<model::ConstantInertiaModel>(m, std::move(bias.model)),
              "constant inertia M^ with the bias (C v + G + F) of " + bias.description};
    }
    BuiltModel built = buildRobot(in, registry::models().at(type), n);
    built.description = "own " + built.description + " parameters";
    return built;
  } catch (const ScenarioError&) {
    throw;
  } catch (const ConfigError& e) {
    ctx.fail(node, "controller_model", e.what());
  }
}

/// Reads `trajectory`: the registered type of `type` (registry/builtin.hpp), its schema's keys
/// for n joints, then the entry's factory.
trajectory::BuiltTrajectory buildTrajectory(const Context& ctx, const YAML::Node& node, int n) {
  MapReader in(ctx, node, "trajectory");
  const Registry<trajectory::TrajectoryEntry>& types = registry::trajectories();
  const trajectory::TrajectoryEntry& entry = types.at(in.choice("type", types.names()));
  const ParameterValues values = detail::readParameters(in, entry.schema, n);
  in.finish();
  try {
    return entry.make(values, {n, ctx.directory, ctx.files_read.get()});
  } catch (const ParameterError& e) {
    failAtEntryParameter(in, e);
  } catch (const ScenarioError&) {
    throw;
  } catch (const ConfigError& e) {  // a table that cannot be read: names its file and line
    ctx.fail(node, "trajectory", e.what());
  }
}

/// Reads `controller`: the registered law of `type` and its parameters (registry/builtin.hpp),
/// and builds the law once on s.controller_model to check what its schema cannot (a check
/// across parameters, the model).
void readController(const Context& ctx, const YAML::Node& node, int n, Scenario& s) {
  MapReader in(ctx, node, "controller");
  const Registry<control::TrackingLawEntry>& laws = registry::trackingLaws();
  const control::TrackingLawEntry& law = laws.at(in.choice("type", laws.names()));
  s.controller.law = &law;
  s.controller.parameters = detail::readParameters(in, law.schema, n);
  in.finish();
  try {
    s.controller.build(s.controller_model->clone());
  } catch (const ParameterError& e) {
    detail::failAtParameter(in, e);
  } catch (const ConfigError& e) {
    ctx.fail(node, "controller", e.what());
  }
}

/// "a, b and c" (or "a, b or c").
std::string listOf(const std::vector<std::string>& words, const std::string& last) {
  std::string out;
  for (std::size_t i = 0; i < words.size(); ++i) {
    out += (i == 0 ? "" : i + 1 == words.size() ? " " + last + " " : ", ") + words[i];
  }
  return out;
}

/// Reads `workspace` into s.workspace and adds the hard barriers to the measured ones.
void readWorkspace(const Context& ctx, const YAML::Node& node, int n, Scenario& s) {
  if (!node.IsDefined() || node.IsNull()) return;
  if (!node.IsSequence()) {
    ctx.fail(node, "workspace",
             "expected a list of {normal, offset, tolerance, lengths}, got " + describe(node));
  }
  // The barrier's tip p(q) = sum_i l_i (cos(q1 + ... + qi), sin(...)) is that of a planar
  // revolute chain: on any other robot its value means nothing (ModelEntry::planar).
  if (!s.robot_type || !s.robot_type->planar) {
    std::vector<std::string> planar;
    for (const model::ModelEntry& e : registry::models().entries()) {
      if (e.planar) planar.push_back(e.name);
    }
    ctx.fail(node, "workspace",
             "the workspace barrier is the tip of a planar arm (robot type " +
                 listOf(planar, "or") + "); the robot (" + s.robot_description +
                 ") is not one, and the barrier's tip formula says nothing about it",
             "on this robot keep joint-space constraints: linear constraints {w, b} and the "
             "joint limits of the file, constraints: [{from_model: position_limits}]");
  }
  const auto* arm = dynamic_cast<const model::PlanarArm*>(s.robot.get());
  for (std::size_t i = 0; i < node.size(); ++i) {
    const std::string key = "workspace[" + std::to_string(i + 1) + "]";
    MapReader in(ctx, node[i], key);
    WorkspacePlane w;
    const Vector normal = in.vector("normal", 2, false, "x and y in the arm's plane");
    w.normal = Eigen::Vector2d(normal[0], normal[1]);
    w.offset = in.number("offset");
    w.tolerance = in.nonNegative("tolerance", 0.0);
    if (in.has("lengths")) {
      w.lengths = in.vector("lengths", n, false, "m, one per link");
    } else if (arm) {
      w.lengths = arm->armParameters().lengths;
    } else {
      ctx.fail(node[i], key + ".lengths",
               "required: the robot (" + s.robot->name() + ") has no link lengths",
               "give the link lengths of the arm, one per joint");
    }
    in.finish();
    try {
      s.settings.measured_barriers.push_back(
          std::make_shared<safety::PlanarTipHalfPlaneBarrier>(w.lengths, w.normal, w.offset, 0.0));
      safety::PlanarTipHalfPlaneBarrier(w.lengths, w.normal, w.offset, w.tolerance);
    } catch (const ConfigError& e) {
      ctx.fail(node[i], key, e.what());
    }
    s.workspace.push_back(std::move(w));
  }
}

/// "'panda_joint3' (q3)", or "q3" for a joint without a name.
std::string jointLabel(const model::RobotDescription& d, int j) {
  const std::string q = "q" + std::to_string(j + 1);
  return d.joints[j].name.empty() ? q : "'" + d.joints[j].name + "' (" + q + ")";
}

/// The robot's file as its type describes it (ModelEntry::describe), read once, on the first
/// key that takes something from it (`from_model`); fills s.model_limits.file and .joints.
class RobotFile {
 public:
  RobotFile(const Context& ctx, Scenario& s) : ctx_(ctx), s_(s) {}

  /// The description; `at` and `key` name the key that needs it, for the messages.
  const model::RobotDescription& get(const YAML::Node& at, const std::string& key) {
    if (description_) return *description_;
    if (!s_.robot_type || !s_.robot_type->describe || s_.robot_file.empty()) {
      std::vector<std::string> types;  // the robot types that read a file
      for (const model::ModelEntry& e : registry::models().entries()) {
        if (e.describe) types.push_back(e.name);
      }
      ctx_.fail(at, key,
                "the robot (" + s_.robot_description +
                    ") has no robot file to take limits from (robot types with one: " +
                    MapReader::join(types) + ")",
                "write the limits themselves: a position limit as a linear constraint, e.g. "
                "{w: [1, 0, ...], b: -1.5} for q1 <= 1.5; a velocity limit as the stage's "
                "velocity_limit; a torque limit as numbers");
    }
    try {
      description_ = s_.robot_type->describe(s_.robot_file);
    } catch (const ConfigError& e) {
      ctx_.fail(at, key, e.what());
    }
    if (static_cast<int>(description_->joints.size()) != s_.robot->dof()) {
      ctx_.fail(at, key,
                s_.robot_file + " describes " + std::to_string(description_->joints.size()) +
                    " joints, the robot has " + std::to_string(s_.robot->dof()));
    }
    s_.model_limits.file = s_.robot_file;
    for (const model::JointDescription& j : description_->joints) {
      s_.model_limits.joints.push_back(j.name);
    }
    return *description_;
  }

 private:
  const Context& ctx_;
  Scenario& s_;
  std::optional<model::RobotDescription> description_;
};

/// `{from_model: position_limits, margin, tolerance, joints}` at constraints[entry]: for each
/// joint, q_i <= upper_i - margin and -q_i <= -(lower_i + margin), appended to s.constraints.
void readPositionLimits(MapReader& in, RobotFile& file, int n, int entry, Scenario& s) {
  const Context& ctx = in.context();
  ModelLimits::Position p;
  p.entry = entry;
  p.margin = in.nonNegative("margin", 0.0);
  p.tolerance = in.nonNegative("tolerance", 0.0);
  const bool listed = in.has("joints");
  const YAML::Node joints = in.optional("joints");
  in.finish();
  const model::RobotDescription& d = file.get(in.node()["from_model"], in.key("from_model"));
  if (listed) {
    if (!joints.IsSequence() || joints.size() == 0) {
      ctx.fail(joints, in.key("joints"), "expected a list of joint names, got " + describe(joints));
    }
    std::vector<std::string> names;
    for (const model::JointDescription& j : d.joints) names.push_back(j.name);
    for (std::size_t k = 0; k < joints.size(); ++k) {
      const YAML::Node item = joints[k];
      const std::string key = in.key("joints") + "[" + std::to_string(k + 1) + "]";
      const std::string name = item.IsScalar() ? item.Scalar() : "";
      const auto found = std::find(names.begin(), names.end(), name);
      if (name.empty() || found == names.end()) {
        ctx.fail(item, key, "expected a joint of " + s.robot_file + ", got " + describe(item),
                 "its joints: " + MapReader::join(names));
      }
      const int j = static_cast<int>(found - names.begin());
      if (std::find(p.joints.begin(), p.joints.end(), j) != p.joints.end()) {
        ctx.fail(item, key, "joint '" + name + "' is listed twice");
      }
      p.joints.push_back(j);
    }
  } else {
    for (int j = 0; j < n; ++j) p.joints.push_back(j);
  }
  std::vector<std::string> limited;  // the joints that have position limits, for the hint
  for (const model::JointDescription& j : d.joints) {
    if (j.hasPositionLimits()) limited.push_back(j.name);
  }
  for (const int j : p.joints) {
    if (!d.joints[j].hasPositionLimits()) {
      ctx.fail(in.node()["from_model"], in.key("from_model"),
               "joint " + jointLabel(d, j) + " has no position limits in " + s.robot_file,
               std::string(limited.empty() ? ""
                                           : "take only the joints that have them: joints: [" +
                                                 MapReader::join(limited) + "], and ") +
                   "write its limits as {w, b} entries (e.g. {w: [..., 1, ...], b: -UPPER})");
    }
  }
  // The narrowest joint decides whether the margin (and the tolerance) leave room.
  int narrowest = p.joints.front();
  for (const int j : p.joints) {
    if (d.joints[j].upper - d.joints[j].lower <
        d.joints[narrowest].upper - d.joints[narrowest].lower) {
      narrowest = j;
    }
  }
  const model::JointDescription& tight = d.joints[narrowest];
  const double width = tight.upper - tight.lower;
  const std::string range = "its range [" + formatNumber(tight.lower) + ", " +
                            formatNumber(tight.upper) + "] is " + formatNumber(width) + " wide";
  // A key not written is pointed at through the entry's from_model.
  const auto at = [&](const char* key) {
    return in.node()[key].IsDefined() ? in.node()[key] : in.node()["from_model"];
  };
  if (!(2.0 * p.margin < width)) {
    ctx.fail(at("margin"), in.key("margin"),
             "a margin of " + formatNumber(p.margin) + " on both sides leaves nothing of joint " +
                 jointLabel(d, narrowest) + ": " + range,
             "a margin below half of that, " + formatNumber(width / 2.0));
  }
  if (!(2.0 * (p.margin + p.tolerance) < width)) {
    ctx.fail(at("tolerance"), in.key("tolerance"),
             "margin + tolerance = " + formatNumber(p.margin + p.tolerance) +
                 " on both sides leaves no safe set on joint " + jointLabel(d, narrowest) + ": " +
                 range,
             "margin + tolerance below " + formatNumber(width / 2.0));
  }
  p.first_constraint = static_cast<int>(s.constraints.size());
  const std::string origin = "constraints[" + std::to_string(entry) + "] (from_model: ";
  for (const int j : p.joints) {
    const model::JointDescription& joint = d.joints[j];
    const std::string q = "q" + std::to_string(j + 1);
    const double upper = joint.upper - p.margin, lower = joint.lower + p.margin;
    safety::LinearConstraint c;
    c.w = Vector::Zero(n);
    c.w[j] = 1.0;
    c.b = -upper;
    c.tolerance = p.tolerance;
    s.constraints.push_back(c);
    const std::string joint_name = joint.name.empty() ? "" : "joint '" + joint.name + "', ";
    s.constraint_origins.push_back(origin + joint_name + q + " <= " + formatNumber(upper) + ")");
    c.w[j] = -1.0;
    c.b = lower;
    s.constraints.push_back(std::move(c));
    s.constraint_origins.push_back(origin + joint_name + q + " >= " + formatNumber(lower) + ")");
  }
  p.lower.resize(static_cast<Eigen::Index>(p.joints.size()));
  p.upper.resize(p.lower.size());
  for (std::size_t k = 0; k < p.joints.size(); ++k) {
    p.lower[static_cast<Eigen::Index>(k)] = d.joints[p.joints[k]].lower;
    p.upper[static_cast<Eigen::Index>(k)] = d.joints[p.joints[k]].upper;
  }
  s.model_limits.position.push_back(std::move(p));
}

/// `{from_model: velocity_limits, scale}` at constraints[entry]: the file's joint velocity
/// limits times scale, for the safety stage's velocity_limit (readSafety).
void readVelocityLimits(MapReader& in, RobotFile& file, int n, int entry, Scenario& s) {
  const Context& ctx = in.context();
  const double scale = in.number("scale", 1.0);
  if (!(scale > 0.0 && scale <= 1.0)) {
    ctx.fail(
        in.node()["scale"], in.key("scale"),
        "expected a number in (0, 1] (a share of the file's limits), got " + formatNumber(scale));
  }
  in.finish();
  if (s.model_limits.velocity) {
    ctx.fail(in.node()["from_model"], in.key("from_model"),
             "velocity_limits is given twice (first in constraints[" +
                 std::to_string(s.model_limits.velocity->entry) + "])",
             "keep one");
  }
  const model::RobotDescription& d = file.get(in.node()["from_model"], in.key("from_model"));
  ModelLimits::Velocity v;
  v.entry = entry;
  v.scale = scale;
  v.limit.resize(n);
  for (int j = 0; j < n; ++j) {
    const double limit = d.joints[j].velocity_limit;
    if (!(limit < model::kUnlimited)) {
      ctx.fail(in.node()["from_model"], in.key("from_model"),
               "joint " + jointLabel(d, j) + " has no velocity limit in " + s.robot_file +
                   (d.format == "MJCF" ? " (MJCF declares none: MuJoCo has no joint velocity "
                                         "limit; a URDF's <limit velocity> has one)"
                                       : ""),
               "give the safety stage's velocity_limit instead (n values, rad/s or m/s)");
    }
    if (!(limit > 0.0)) {
      ctx.fail(in.node()["from_model"], in.key("from_model"),
               "joint " + jointLabel(d, j) + " has the velocity limit " + formatNumber(limit) +
                   " in " + s.robot_file + "; expected > 0",
               "give the safety stage's velocity_limit instead (n values, rad/s or m/s)");
    }
    v.limit[j] = scale * limit;
  }
  s.model_limits.velocity = std::move(v);
}

/// `actuation.torque_limit: from_model`: the file's effort limits.
Vector readTorqueLimits(const Context& ctx, RobotFile& file, const YAML::Node& at, int n,
                        Scenario& s) {
  const std::string key = "actuation.torque_limit";
  const model::RobotDescription& d = file.get(at, key);
  Vector limit(n);
  for (int j = 0; j < n; ++j) {
    limit[j] = d.joints[j].effort_limit;
    if (!(limit[j] < model::kUnlimited)) {
      ctx.fail(at, key,
               "joint " + jointLabel(d, j) + " has no effort limit in " + s.robot_file +
                   (d.format == "MJCF" ? " (MJCF: actuatorfrcrange on the joint)"
                                       : " (URDF: <limit effort>)"),
               "give torque_limit as numbers, N m (N for a slide joint), one per joint");
    }
    if (!(limit[j] > 0.0)) {
      ctx.fail(at, key,
               "joint " + jointLabel(d, j) + " has the effort limit " + formatNumber(limit[j]) +
                   " in " + s.robot_file + "; expected > 0",
               "give torque_limit as numbers, N m (N for a slide joint), one per joint");
    }
  }
  s.model_limits.torque_limit = limit;
  return limit;
}

/// A "constraints 1 to 14 are constraints[1] (from_model: position_limits)" note for a
/// message that numbers the constraints as generated; "" without generated ones.
std::string generatedNumbering(const Scenario& s) {
  std::string out;
  for (const ModelLimits::Position& p : s.model_limits.position) {
    const int count = 2 * static_cast<int>(p.joints.size());
    out += std::string(out.empty() ? "" : "; ") + "constraints " +
           std::to_string(p.first_constraint + 1) + " to " +
           std::to_string(p.first_constraint + count) + " are constraints[" +
           std::to_string(p.entry) + "] (from_model: position_limits)";
  }
  return out.empty() ? out : " (numbered as generated: " + out + ")";
}

/// Reads `constraints` into s.constraints and returns the validated set (none if absent).
/// An entry `{from_model: ...}` takes limits from the robot's file: position_limits adds two
/// linear constraints per joint, velocity_limits sets the safety stage's velocity_limit.
std::optional<safety::LinearConstraintSet> readConstraints(const Context& ctx,
                                                           const YAML::Node& node, int n,
                                                           RobotFile& file, Scenario& s) {
  if (!node.IsDefined() || node.IsNull()) return std::nullopt;
  if (!node.IsSequence()) {
    ctx.fail(node, "constraints",
             "expected a list of {w, b, tolerance} or {from_model: ...}, got " + describe(node));
  }
  for (std::size_t i = 0; i < node.size(); ++i) {
    MapReader in(ctx, node[i], "constraints[" + std::to_string(i + 1) + "]");
    if (in.has("from_model")) {
      const std::string kind = in.choice("from_model", {"position_limits", "velocity_limits"});
      if (kind == "position_limits") {
        readPositionLimits(in, file, n, static_cast<int>(i + 1), s);
      } else {
        readVelocityLimits(in, file, n, static_cast<int>(i + 1), s);
      }
      continue;
    }
    safety::LinearConstraint c;
    c.w = in.vector("w", n, false, "one per joint: w^T q + b <= 0");
    c.b = in.number("b");
    c.tolerance = in.nonNegative("tolerance", 0.0);
    in.finish();
    s.constraints.push_back(std::move(c));
    s.constraint_origins.emplace_back();
  }
  try {
    return safety::LinearConstraintSet(n, s.constraints);
  } catch (const ConfigError& e) {
    ctx.fail(node, "constraints", e.what() + generatedNumbering(s));
  }
}

/// Reads `safety`: the registered stage of `method` and its parameters (registry/builtin.hpp),
/// checks that it has something to keep, and builds it once on `set` (the `constraints`, if
/// any) to check what its schema cannot (a check across parameters or against the control
/// period, the controller's model). An absent block is `none`.
void readSafety(const Context& ctx, const YAML::Node& node,
                const std::optional<safety::LinearConstraintSet>& set, int n, Scenario& s) {
  const Registry<safety::SafetyStageEntry>& stages = registry::safetyStages();
  if (!node.IsDefined() || node.IsNull()) {
    s.safety.stage = &stages.at("none");
    s.safety.parameters = s.safety.stage->schema.defaults(n, "safety");
    if (s.model_limits.velocity) s.model_limits.velocity->kept_by = "none";
    return;
  }
  MapReader in(ctx, node, "safety");
  const safety::SafetyStageEntry& stage = stages.at(in.choice("method", stages.names()));
  s.safety.stage = &stage;
  s.safety.parameters = detail::readParameters(in, stage.schema, n);
  in.finish();
  const std::string& method = stage.name;
  if (s.model_limits.velocity) {
    // The file's velocity limits are the stage's velocity_limit: kept by the stages that
    // have one among their constraints (reference_governor on q_r', cbf_qp on q'); `none`
    // only measures, as it does the position constraints.
    ModelLimits::Velocity& v = *s.model_limits.velocity;
    const std::string entry = "constraints[" + std::to_string(v.entry) + "]";
    const auto keeps_velocity = [](const safety::SafetyStageEntry& e) {
      const auto& keys = e.constraint_parameters;
      return std::find(keys.begin(), keys.end(), "velocity_limit") != keys.end();
    };
    if (keeps_velocity(stage)) {
      if (s.safety.parameters.has("velocity_limit")) {
        ctx.fail(node["velocity_limit"], "safety.velocity_limit",
                 "given together with " + entry + " (from_model: velocity_limits)",
                 "keep one of the two");
      }
      s.safety.parameters.setVector("velocity_limit", v.limit);
    } else if (stage.kind != safety::StageKind::kNone) {
      std::vector<std::string> keeping;
      for (const safety::SafetyStageEntry& e : stages.entries()) {
        if (keeps_velocity(e)) keeping.push_back(e.name);
      }
      ctx.fail(node["method"], "safety.method",
               "the velocity limits of " + entry + " are kept by " + listOf(keeping, "and") + " (" +
                   method + " keeps position constraints only)",
               "set safety.method: " + listOf(keeping, "or") + ", or remove " + entry);
    }
    v.kept_by = method;
  }
  std::vector<std::string> keepers;  // the stages that keep the workspace barriers
  for (const safety::SafetyStageEntry& e : stages.entries()) {
    if (e.keeps_general_constraints) keepers.push_back(e.name);
  }
  if (!s.workspace.empty() && !stage.keeps_general_constraints &&
      stage.kind != safety::StageKind::kNone) {
    ctx.fail(node["method"], "safety.method",
             "workspace constraints are kept by " + listOf(keepers, "and") + " (" + method +
                 " keeps linear constraints only)",
             "set safety.method: " + listOf(keepers, "or") + ", or remove workspace");
  }
  // The paper's shaper projects onto a polyhedron (eq. 32); a distance barrier's set is not
  // one, and a projection onto its linearisation keeps nothing between ticks.
  if (!s.task_space.empty() && !stage.keeps_general_constraints &&
      stage.kind != safety::StageKind::kNone) {
    ctx.fail(
        node["method"], "safety.method",
        "the task-space and self-collision barriers are kept by " + listOf(keepers, "and") + " (" +
            method + " keeps linear constraints only)",
        "set safety.method: " + listOf(keepers, "or") + ", or remove collision and self_collision");
  }
  bool has_limits = false;  // one of the stage's own constraints is given
  for (const std::string& key : stage.constraint_parameters) {
    has_limits = has_limits || s.safety.parameters.has(key);
  }
  if (stage.needs_constraints && s.constraints.empty() &&
      !(stage.keeps_general_constraints &&
        (has_limits || !s.workspace.empty() || !s.task_space.empty()))) {
    ctx.fail(node, "safety.method", method + " needs at least one entry in 'constraints'",
             "add constraints, or set safety.method: none");
  }
  try {
    const safety::LinearConstraintSet linear = set ? *set : safety::LinearConstraintSet(n, {});
    const safety::ReferenceConstraintSet general = s.generalConstraints(linear);
    s.safety.build({linear, general, *s.controller_model, 1.0 / s.settings.control_rate});
  } catch (const ParameterError& e) {
    detail::failAtParameter(in, e);
  } catch (const ConfigError& e) {
    ctx.fail(node, "safety", e.what());
  }
}

/// A YAML block as one line of flow YAML (the value of a --set assignment).
std::string flowText(const YAML::Node& node) {
  YAML::Emitter out;
  out << YAML::Flow << node;
  return out.c_str();
}

void readComparison(const Context& ctx, const YAML::Node& node, Scenario& s) {
  if (!node.IsDefined() || node.IsNull()) return;
  MapReader in(ctx, node, "compare");
  auto blocks = [&](const std::string& key, const char* required_key,
                    std::map<std::string, std::string>& into) {
    if (!in.has(key)) return;
    const YAML::Node map = in.optional(key);
    if (!map.IsMap())
      ctx.fail(map, "compare." + key, "expected a map NAME: {block}, got " + describe(map));
    for (const auto& entry : map) {
      const std::string name = entry.first.Scalar();
      const std::string problem = detail::nameProblem(name);
      if (!problem.empty() || name.find_first_of("+, ") != std::string::npos ||
          name == "scenario") {
        ctx.fail(entry.first, "compare." + key + "." + detail::printable(name),
                 "a name must be one word without '+', ',', '/' and not 'scenario'" +
                     (problem.empty() ? std::string() : " (" + problem + ")"));
      }
      if (!entry.second.IsMap() || !entry.second[required_key]) {
        ctx.fail(entry.second, "compare." + key + "." + name,
                 std::string("expected a map with a '") + required_key + "' key, got " +
                     describe(entry.second));
      }
      into[name] = flowText(entry.second);
    }
  };
  // The named blocks first: the methods may refer to them.
  blocks("controllers", "type", s.comparison.controllers);
  blocks("safety", "method", s.comparison.safety);
  if (in.has("methods")) {
    const YAML::Node methods = in.optional("methods");
    if (!methods.IsSequence()) {
      ctx.fail(methods, "compare.methods",
               "expected a list of CONTROLLER+SAFETY names, got " + describe(methods));
    }
    for (std::size_t i = 0; i < methods.size(); ++i) {
      const YAML::Node m = methods[i];
      const std::string key = "compare.methods[" + std::to_string(i + 1) + "]";
      if (!m.IsScalar()) ctx.fail(m, key, "expected a name, got " + describe(m));
      const std::string& name = m.Scalar();
      const auto& listed = s.comparison.methods;
      if (const auto first = std::find(listed.begin(), listed.end(), name); first != listed.end()) {
        ctx.fail(m, key,
                 "method '" + detail::printable(name) +
                     "' is listed twice (first as compare.methods[" +
                     std::to_string(first - listed.begin() + 1) + "])");
      }
      if (const std::string problem = methodProblem(s.comparison, name); !problem.empty()) {
        ctx.fail(m, key, "method '" + detail::printable(name) + "': " + problem,
                 "CONTROLLER+SAFETY; docs/scenario.md lists the presets");
      }
      s.comparison.methods.push_back(name);
    }
  }
  in.finish();
}

// ---- --set overrides -------------------------------------------------------------------

/// The 1-based line at which `text` starts a second YAML document, or 0 if it holds one.
/// A document marker is "---" or "..." at the start of a line, alone or followed by a blank
/// (YAML forbids them inside scalars); "---" starts the first document only if nothing but
/// comments, directives and blank lines comes before it. yaml-cpp's LoadAll would tell the
/// same, but on some inputs (a lone ",") it loops making empty documents until memory runs
/// out (found by the --set fuzzer), so the text is scanned instead and only the first
/// document is parsed (YAML::Load).
std::size_t secondDocumentLine(std::string_view text) {
  const auto marker = [](std::string_view line, std::string_view mark) {
    return line.substr(0, 3) == mark &&
           (line.size() == 3 || line[3] == ' ' || line[3] == '\t' || line[3] == '\r');
  };
  bool content = false, started = false, ended = false;
  std::size_t number = 0;
  for (std::size_t at = 0; at <= text.size(); ++number) {
    std::size_t end = text.find('\n', at);
    if (end == std::string_view::npos) end = text.size();
    const std::string_view line = text.substr(at, end - at);
    at = end + 1;
    if (marker(line, "---")) {
      if (content || started || ended) return number + 1;
      started = true;
      content = line.find_first_not_of(" \t\r", 3) != std::string_view::npos &&
                line[line.find_first_not_of(" \t\r", 3)] != '#';
      continue;
    }
    if (marker(line, "...")) {
      ended = true;
      continue;
    }
    const std::size_t first = line.find_first_not_of(" \t\r");
    if (first == std::string_view::npos || line[first] == '#') continue;
    if (!started && !content && line[0] == '%') continue;  // a directive (%YAML, %TAG)
    if (ended) return number + 1;
    content = true;
  }
  return 0;
}

/// Parses one --set value: one YAML document, nested within kMaxNesting.
YAML::Node parseOverrideValue(const std::string& assignment, std::size_t eq,
                              const std::string& file) {
  const std::string text = assignment.substr(eq + 1);
  const std::string where = file + ": --set " + detail::printable(assignment);
  detail::checkNesting(text, where, false);
  if (secondDocumentLine(text) != 0) {
    throw ScenarioError(where + ": the value holds more than one YAML document ('---')");
  }
  try {
    return YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw ScenarioError(file + ": --set '" + detail::printable(assignment) +
                        "': the value is not valid YAML: " + e.msg);
  }
}

detail::Override applyOverride(YAML::Node& root, const std::string& assignment,
                               const std::string& file) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw ScenarioError(file + ": --set '" + detail::printable(assignment) +
                        "': expected KEY=VALUE (hint: --set safety.method=none)");
  }
  const std::string dotted = assignment.substr(0, eq);
  YAML::Node value = parseOverrideValue(assignment, eq, file);
  std::vector<std::string> parts;
  std::stringstream in(dotted);
  for (std::string part; std::getline(in, part, '.');) {
    if (part.empty()) {
      throw ScenarioError(file + ": --set '" + detail::printable(assignment) + "': empty key in '" +
                          dotted + "'");
    }
    parts.push_back(part);
  }
  if (dotted.back() == '.') {
    throw ScenarioError(file + ": --set '" + detail::printable(assignment) + "': empty key in '" +
                        dotted + "'");
  }
  // yaml-cpp nodes are handles: walk down with reset() so assignment edits the document.
  YAML::Node cursor;
  cursor.reset(root);
  for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
    if (!cursor.IsMap()) {
      throw ScenarioError(file + ": --set '" + detail::printable(assignment) +
                          "': cannot set a key inside " + describe(cursor));
    }
    YAML::Node next = cursor[parts[i]];
    // Assigning to the handle of a missing key inserts it into the parent map.
    if (!next.IsDefined() || next.IsNull()) next = YAML::Node(YAML::NodeType::Map);
    cursor.reset(next);
  }
  if (!cursor.IsMap()) {
    throw ScenarioError(file + ": --set '" + detail::printable(assignment) +
                        "': cannot set a key inside " + describe(cursor));
  }
  cursor[parts.back()] = value;
  return {assignment, dotted, value};
}

Scenario buildScenario(const YAML::Node& root, const Context& ctx, const std::string& stem) {
  MapReader top(ctx, root, "");
  top.declare({"name",       "duration",         "control_rate",   "integrator",
               "robot",      "controller_model", "initial_state",  "trajectory",
               "controller", "constraints",      "workspace",      "safety",
               "compare",    "disturbance",      "measurement",    "actuation",
               "seed",       "uncertainty",      "robot_geometry", "obstacles",
               "collision",  "self_collision"});
  Scenario s;
  s.source_path = ctx.file;
  s.name = top.text("name", stem);
  // The name reaches summary.json, comparison.md and file names.
  if (const std::string problem = detail::nameProblem(s.name); !problem.empty()) {
    ctx.fail(root["name"], "name",
             "expected a name of printable UTF-8 text without '/', got '" +
                 detail::printable(s.name) + "': " + problem);
  }

  // Robot first: its number of joints sizes every other key.
  BuiltModel robot = buildRobotSection(ctx, top.required("robot"), "robot", 0);
  const int n = robot.model->dof();
  s.robot_description = robot.description;
  s.robot_file = robot.file;
  s.robot_type = robot.type;
  BuiltModel controller_model =
      buildControllerModel(ctx, top.optional("controller_model"), *robot.model);
  s.controller_model_description = controller_model.description;
  s.robot = std::move(robot.model);
  s.controller_model = std::move(controller_model.model);

  s.settings.duration = top.positive("duration");
  s.settings.control_rate = top.positive("control_rate");
  // The controllers refuse a period above kMaxControlPeriod (invalid_period): refuse it here,
  // at load, rather than stopping the run at tick 0.
  if (1.0 / s.settings.control_rate > control::kMaxControlPeriod) {
    ctx.fail(root["control_rate"], "control_rate",
             "expected at least " + formatNumber(1.0 / control::kMaxControlPeriod) +
                 " Hz (the controllers' longest period is " +
                 formatNumber(control::kMaxControlPeriod) + " s), got " +
                 formatNumber(s.settings.control_rate));
  }
  // The log keeps one row per tick in memory: bound the tick count before anything is
  // allocated (a typo such as control_rate: 1e9 must be an error, not an out-of-memory kill).
  const double ticks = std::floor(s.settings.duration * s.settings.control_rate) + 1.0;
  if (ticks > kMaxTicks) {
    ctx.fail(root["duration"], "duration",
             "duration x control_rate = " + formatNumber(ticks) + " ticks; expected at most " +
                 formatNumber(kMaxTicks) + " (the log keeps every tick in memory)",
             "shorten duration or lower control_rate");
  }
  if (top.has("integrator")) {
    MapReader integrator(ctx, top.optional("integrator"), "integrator");
    static const std::string kRk4 = "rk4";
    // rk4 and euler integrate any model; a robot type with a plant stepper of its own
    // (mujoco: MuJoCo's mj_step) is a method too, for a robot of that type.
    std::vector<std::string> methods = {"rk4", "euler"};
    for (const model::ModelEntry& m : registry::models().entries()) {
      if (m.plant_stepper) methods.push_back(m.name);
    }
    const std::string method = integrator.choice("method", methods, &kRk4);
    s.settings.integrator = method == "euler" ? sim::Integrator::kEuler : sim::Integrator::kRk4;
    if (method != "rk4" && method != "euler") {
      if (!s.robot_type || s.robot_type->name != method) {
        std::string keys;  // the stepping type's required keys, for the hint
        for (const ParameterSpec& spec : registry::models().at(method).schema.specs()) {
          if (spec.presence == ParameterPresence::kRequired) keys += ", " + spec.key + ": ...";
        }
        ctx.fail(
            integrator.node()["method"], "integrator.method",
            method + " steps a robot of type " + method + ", the robot is " + s.robot_description,
            "use robot: {type: " + method + keys + "}, or method rk4");
      }
      s.mujoco_plant = true;
    }
    const long substeps = integrator.integer("substeps", 1);
    if (substeps < 1 || substeps > kMaxSubsteps) {
      ctx.fail(integrator.node()["substeps"], "integrator.substeps",
               "expected a whole number in [1, " + std::to_string(kMaxSubsteps) + "], got " +
                   std::to_string(substeps));
    }
    s.settings.substeps = static_cast<int>(substeps);
    // The robot file's own actuators, under a plant that steps itself; the simulator's
    // RK4 / Euler integrate the model's dynamics, which never include them.
    if (integrator.has("file_actuators") && !s.mujoco_plant) {
      ctx.fail(integrator.node()["file_actuators"], "integrator.file_actuators",
               "only for a plant stepped by its engine (method mujoco); with method " + method +
                   " the robot's dynamics never include the file's actuators",
               "remove it, or use method mujoco");
    }
    static const std::string kDisable = "disable";
    s.file_actuators = integrator.choice("file_actuators", {"disable", "keep"}, &kDisable) == "keep"
                           ? model::FileActuators::kKeep
                           : model::FileActuators::kDisable;
    integrator.finish();
  }
  if (s.mujoco_plant) {
    // Which actuators the file declares, for the run's notice and summary.json: from a
    // plant built as each run will build it (one more load of the file).
    s.plant_actuators =
        s.robot_type->plant_stepper(*s.robot, s.robot_file, {s.file_actuators})->fileActuators();
  }
  s.settings.q0 = Vector::Zero(n);
  s.settings.q_dot0 = Vector::Zero(n);
  bool allow_outside = false;  // initial_state.allow_outside
  if (top.has("initial_state")) {
    MapReader initial(ctx, top.optional("initial_state"), "initial_state");
    s.settings.q0 = initial.vector("q", n, true, "rad, one per joint", s.settings.q0);
    // q' is spelt q_dot everywhere; `qdot`, the spelling of older scenario files, still reads.
    const bool old_spelling = initial.has("qdot");
    if (old_spelling && initial.has("q_dot")) {
      ctx.fail(initial.node()["qdot"], "initial_state.qdot",
               "given together with initial_state.q_dot", "keep q_dot");
    }
    const char* velocity_key = old_spelling ? "qdot" : "q_dot";
    s.settings.q_dot0 =
        initial.vector(velocity_key, n, true, "rad/s, one per joint", s.settings.q_dot0);
    allow_outside = initial.boolean("allow_outside", false);
    initial.finish();
  }

  trajectory::BuiltTrajectory trajectory = buildTrajectory(ctx, top.required("trajectory"), n);
  s.trajectory = std::move(trajectory.trajectory);
  s.trajectory_description = trajectory.description;

  readController(ctx, top.required("controller"), n, s);

  RobotFile robot_file(ctx, s);  // read on the first `from_model`
  const std::optional<safety::LinearConstraintSet> constraint_set =
      readConstraints(ctx, top.optional("constraints"), n, robot_file, s);
  readWorkspace(ctx, top.optional("workspace"), n, s);
  detail::readTaskSpace(ctx, top, s);
  readSafety(ctx, top.optional("safety"), constraint_set, n, s);
  readComparison(ctx, top.optional("compare"), s);
  readDisturbance(ctx, top.optional("disturbance"), n, s);
  readMeasurement(ctx, top.optional("measurement"), n, s.settings.measurement);
  readActuation(ctx, top.optional("actuation"), n, s.settings.actuation,
                [&](const YAML::Node& at) { return readTorqueLimits(ctx, robot_file, at, n, s); });
  s.seed = static_cast<std::uint64_t>(top.integer("seed", 0));
  if (top.has("seed") && top.number("seed") < 0) {
    ctx.fail(root["seed"], "seed", "expected a whole number >= 0");
  }
  readUncertainty(ctx, top.optional("uncertainty"), *s.controller_model, s.uncertainty);
  top.finish();
  for (const std::string& file : *ctx.files_read) {  // once each (robot and model may share)
    if (std::find(s.input_files.begin(), s.input_files.end(), file) == s.input_files.end()) {
      s.input_files.push_back(file);
    }
  }
  YAML::Emitter resolved;
  resolved << root;
  s.resolved_text = resolved.c_str();

  // The initial state must lie in the hard set: the promise is phi(q(t)) <= 0 for all t.
  // A scenario that studies recovery from outside says so with initial_state.allow_outside.
  if (constraint_set && !allow_outside) {
    const safety::LinearConstraintSet& set = *constraint_set;
    Vector phi(set.size());
    set.hardValues(s.settings.q0, phi);
    for (int i = 0; i < set.size(); ++i) {
      if (phi[i] > 0.0) {
        const std::string& origin = s.constraint_origins[i];
        ctx.fail(root["initial_state"], "initial_state.q",
                 "violates constraint " + std::to_string(i + 1) +
                     (origin.empty() ? "" : ", " + origin) +
                     " (w^T q + b = " + formatNumber(phi[i]) + " > 0)",
                 "start inside the constraint set, or set initial_state.allow_outside: true");
      }
    }
  }
  for (std::size_t i = 0; i < s.workspace.size() && !allow_outside; ++i) {
    const double h = s.settings.measured_barriers[i]->value(s.settings.q0);
    if (!(h >= 0.0)) {  // h(q) >= 0 is inside (position_barrier.hpp)
      ctx.fail(root["initial_state"], "initial_state.q",
               "puts the tip outside workspace[" + std::to_string(i + 1) +
                   "] (h(q) = " + formatNumber(h) + " < 0)",
               "start inside the workspace, or set initial_state.allow_outside: true");
    }
  }
  detail::checkTaskSpaceStart(ctx, root["initial_state"], s, allow_outside);
  return s;
}

/// The blocks of the document's compare section, by the text a compared method's --set
/// gives them ("controller=<flow text>"), with their dotted key.
std::vector<std::tuple<std::string, YAML::Node, std::string>> comparisonBlocks(
    const YAML::Node& root) {
  std::vector<std::tuple<std::string, YAML::Node, std::string>> out;
  if (!root.IsMap()) return out;
  const YAML::Node compare = root["compare"];
  if (!compare.IsDefined() || !compare.IsMap()) return out;
  for (const auto& [section, key] :
       {std::pair<std::string, std::string>{"controllers", "controller"},
        std::pair<std::string, std::string>{"safety", "safety"}}) {
    const YAML::Node blocks = compare[section];
    if (!blocks.IsDefined() || !blocks.IsMap()) continue;
    for (const auto& entry : blocks) {
      if (!entry.first.IsScalar()) continue;
      out.emplace_back(key + "=" + flowText(entry.second), entry.second,
                       "compare." + section + "." + entry.first.Scalar());
    }
  }
  return out;
}

Scenario loadFromNode(YAML::Node root, const Context& ctx, const std::string& stem,
                      const std::vector<std::string>& overrides) {
  if (!root.IsDefined() || root.IsNull()) {
    throw ScenarioError(ctx.file +
                        ": the file has no content (empty, or not YAML text) "
                        "(hint: see scenarios/paper.yaml)");
  }
  Context with_overrides = ctx;
  // Before any --set: the file's own compare blocks, so that an error in a compared
  // method's block points at the block in the file rather than at its --set text.
  const auto blocks = comparisonBlocks(root);
  for (const std::string& o : overrides) {
    detail::Override applied = applyOverride(root, o, ctx.file);
    for (const auto& [text, node, key] : blocks) {
      if (text == o) applied.block = node, applied.block_key = key;
    }
    with_overrides.overrides.push_back(std::move(applied));
  }
  detail::checkDocument(with_overrides, root);
  return buildScenario(root, with_overrides, stem);
}

/// Parses a scenario's text: nesting bounded before the parser recurses, one document.
YAML::Node parseScenarioText(const std::string& text, const std::string& where) {
  detail::checkNesting(text, where);
  if (const std::size_t line = secondDocumentLine(text); line != 0) {
    throw ScenarioError(where + ":" + std::to_string(line) +
                        ":1: a second YAML document (after "
                        "'---'); a scenario file holds one (hint: remove the '---' line and "
                        "what follows it)");
  }
  try {
    return YAML::Load(text);
  } catch (const YAML::DeepRecursion& e) {  // not reached after checkNesting; kept as a guard
    throw ScenarioError(where + ":" + std::to_string(e.mark.line + 1) + ":" +
                        std::to_string(e.mark.column + 1) +
                        ": nesting too deep for the YAML "
                        "parser");
  } catch (const YAML::ParserException& e) {
    throw ScenarioError(where + ":" + std::to_string(e.mark.line + 1) + ":" +
                        std::to_string(e.mark.column + 1) + ": not valid YAML: " + e.msg);
  } catch (const YAML::Exception& e) {
    throw ScenarioError(where + ": cannot read: " + e.what());
  }
}

}  // namespace

Scenario loadScenario(const std::string& path, const std::vector<std::string>& overrides) {
  switch (pathKind(path)) {
    case PathKind::kMissing:
      throw ScenarioError(path + ": no such scenario file");
    case PathKind::kDirectory:
      throw ScenarioError(path + ": is a directory, expected a scenario file (YAML)");
    case PathKind::kOther:
      throw ScenarioError(path + ": is " + describeNonRegular(path) +
                          ", expected a scenario file (YAML), a regular file");
    case PathKind::kRegular:
      break;
  }
  std::string text;
  try {
    text = readBoundedFile(path, "scenario file", kMaxScenarioBytes);
  } catch (const ScenarioError&) {
    throw;
  } catch (const ConfigError& e) {
    throw ScenarioError(e.what());
  }
  const YAML::Node root = parseScenarioText(text, path);
  Context ctx{path, std::filesystem::path(path).parent_path().string(), {}};
  return loadFromNode(root, ctx, std::filesystem::path(path).stem().string(), overrides);
}

Scenario loadScenarioFromString(const std::string& yaml, const std::string& name_for_messages,
                                const std::vector<std::string>& overrides) {
  if (yaml.size() > kMaxScenarioBytes) {
    throw ScenarioError(name_for_messages + ": scenario text is " + std::to_string(yaml.size()) +
                        " bytes, larger than the limit of " + formatBytes(kMaxScenarioBytes));
  }
  const YAML::Node root = parseScenarioText(yaml, name_for_messages);
  Context ctx{name_for_messages, ".", {}};
  return loadFromNode(root, ctx, name_for_messages, overrides);
}

}  // namespace safetwist::scenario
