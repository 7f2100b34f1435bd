#include "safetwist/scenario/robot_report.hpp"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <filesystem>
#include <numbers>
#include <string>
#include <vector>

#include "safetwist/common/error.hpp"
#include "safetwist/common/input_file.hpp"
#include "safetwist/registry/builtin.hpp"

namespace safetwist::scenario {
namespace {

/// Six significant digits: what a user copies into a scenario.
std::string number(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.6g", v);
  return buffer;
}

std::string limit(double v) {
  return v < model::kUnlimited && v > -model::kUnlimited ? number(v) : "none";
}

std::string lowercase(std::string text) {
  for (char& c : text) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return text;
}

/// Rows of cells, each column padded to its widest cell, two spaces apart, indented by two.
std::string table(const std::vector<std::vector<std::string>>& rows) {
  std::vector<std::size_t> width;
  for (const auto& row : rows) {
    width.resize(std::max(width.size(), row.size()));
    for (std::size_t c = 0; c < row.size(); ++c) width[c] = std::max(width[c], row[c].size());
  }
  std::string out;
  for (const auto& row : rows) {
    std::string line = " ";
    for (std::size_t c = 0; c < row.size(); ++c) {
      line += " " + row[c];
      if (c + 1 < row.size()) line.append(width[c] - row[c].size() + 1, ' ');
    }
    out += line + "\n";
  }
  return out;
}

/// A YAML double-quoted scalar.
std::string quoted(const std::string& text) {
  std::string out = "\"";
  for (const char c : text) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

std::string list(const std::vector<std::string>& items) {
  std::string out = "[";
  for (std::size_t i = 0; i < items.size(); ++i) out += (i ? ", " : "") + items[i];
  return out + "]";
}

/// A scenario name from the file's stem: letters, digits, '-', '_' and '.' kept.
std::string scenarioName(const std::string& file) {
  std::string name = std::filesystem::path(file).stem().string();
  for (char& c : name) {
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '-' && c != '_' && c != '.') c = '_';
  }
  if (name.empty() || name == "." || name == "..") name = "robot";
  return name + "-start";
}

}  // namespace

const model::ModelEntry& describingType(const std::string& file, const std::string& type) {
  const Registry<model::ModelEntry>& models = registry::models();
  std::vector<std::string> readers;  // the types that read a file
  for (const model::ModelEntry& e : models.entries()) {
    if (e.describe) readers.push_back(e.name);
  }
  std::string name = type;
  if (name.empty()) {
    const std::string extension = lowercase(std::filesystem::path(file).extension().string());
    if (extension != ".xml" && extension != ".urdf") {
      throw ConfigError(file + ": cannot tell the robot type from the extension '" + extension +
                        "' (.xml and .urdf are read by mujoco); give --type, one of " +
                        list(readers));
    }
    name = "mujoco";
  }
  if (const std::string missing = registry::missingFromBuild(name); !missing.empty()) {
    throw ConfigError(missing);
  }
  const model::ModelEntry* entry = models.find(name);
  if (!entry) {
    throw ConfigError("--type: unknown robot type '" + name +
                      "'; the types that read a file: " + list(readers));
  }
  if (!entry->describe) {
    throw ConfigError("--type: robot type " + name +
                      " reads no file (its parameters are the scenario's robot keys); the "
                      "types that read a file: " +
                      list(readers));
  }
  return *entry;
}

model::RobotDescription describeRobot(const std::string& file, const model::ModelEntry& type) {
  requireRegularFile(file, "robot file");
  return type.describe(file);
}

std::string robotText(const model::RobotDescription& d, const std::string& type) {
  const int n = static_cast<int>(d.joints.size());
  std::string out = d.file + ": " + d.format + ", read by robot type " + type + "; " +
                    std::to_string(n) + " joints, " + std::to_string(d.bodies.size()) +
                    " bodies (" + number(d.totalMass()) + " kg), " +
                    std::to_string(d.sites.size()) + " site(s), " +
                    std::to_string(d.actuators.size()) + " actuator(s)\n";
  out += "\njoints (q1..q" + std::to_string(n) +
         ": the order of every per-joint value of a scenario):\n";
  std::vector<std::vector<std::string>> rows = {
      {"q", "name", "type", "lower", "upper", "velocity", "effort", "units"}};
  bool any_velocity = false;
  for (int j = 0; j < n; ++j) {
    const model::JointDescription& joint = d.joints[j];
    any_velocity = any_velocity || joint.velocity_limit < model::kUnlimited;
    rows.push_back({"q" + std::to_string(j + 1), joint.name.empty() ? "-" : joint.name, joint.type,
                    limit(joint.lower), limit(joint.upper), limit(joint.velocity_limit),
                    limit(joint.effort_limit),
                    joint.type == "slide" ? "m, m/s, N" : "rad, rad/s, N m"});
  }
  out += table(rows);
  if (!any_velocity && d.format == "MJCF") {
    out +=
        "  (MJCF declares no joint velocity limits: give them as the safety stage's "
        "velocity_limit)\n";
  }
  out += "\nbodies:\n";
  rows = {{"name", "parent", "mass [kg]"}};
  for (const model::BodyDescription& b : d.bodies) {
    rows.push_back(
        {b.name.empty() ? "-" : b.name, b.parent.empty() ? "-" : b.parent, number(b.mass)});
  }
  out += table(rows);
  out += "\nsites:\n";
  if (d.sites.empty()) {
    out += d.format == "URDF" && type == "mujoco"
               ? "  none (MuJoCo merges a URDF's links on fixed joints into their parents)\n"
               : "  none\n";
  } else {
    rows = {{"name", "body"}};
    for (const model::SiteDescription& s : d.sites) rows.push_back({s.name, s.body});
    out += table(rows);
  }
  out += "\nactuators:\n";
  if (d.actuators.empty()) {
    out += "  none\n";
  } else {
    rows = {{"name", "joint", "kind"}};
    for (const model::ActuatorDescription& a : d.actuators) {
      rows.push_back({a.name.empty() ? "-" : a.name, a.joint.empty() ? "-" : a.joint, a.kind});
    }
    out += table(rows);
  }
  return out;
}

std::string startingScenario(const model::RobotDescription& d, const std::string& type) {
  const int n = static_cast<int>(d.joints.size());
  // The trajectory's timing: rest until 0.5 s, a half period of 2 s to ramp up, two half
  // periods of oscillation, the ramp down, rest from 8.5 s (paper_trajectory.hpp).
  const double omega = std::numbers::pi / 2.0;
  std::vector<std::string> limited;  // joints with position limits
  bool all_velocity = true, all_effort = true;
  double narrowest = model::kUnlimited;
  for (const model::JointDescription& j : d.joints) {
    if (j.hasPositionLimits()) {
      limited.push_back(quoted(j.name));
      narrowest = std::min(narrowest, j.upper - j.lower);
    }
    all_velocity = all_velocity && j.velocity_limit < model::kUnlimited && j.velocity_limit > 0.0;
    all_effort = all_effort && j.effort_limit < model::kUnlimited && j.effort_limit > 0.0;
  }
  // 0.05 (rad or m), or a tenth of the narrowest range (a gripper's slide).
  const double margin = limited.empty() ? 0.0 : std::min(0.05, std::stod(number(0.1 * narrowest)));
  std::vector<std::string> offset, amplitude, q0;
  for (const model::JointDescription& j : d.joints) {
    double middle = 0.0;
    // q_d swings over offset +- 2 |amplitude| (paper_trajectory.hpp): half of the range
    // left by the margin; a joint without limits 0.1 rad (0.01 m).
    double a = j.type == "slide" ? 0.01 : 0.1;
    if (j.hasPositionLimits()) {
      middle = 0.5 * (j.lower + j.upper);
      a = 0.25 * (0.5 * (j.upper - j.lower) - margin);
    }
    // Its peak velocity 2 omega |amplitude|: at most half of the joint's limit.
    if (j.velocity_limit < model::kUnlimited && j.velocity_limit > 0.0) {
      a = std::min(a, 0.5 * j.velocity_limit / (2.0 * omega));
    }
    char buffer[32];
    std::snprintf(buffer, sizeof(buffer), "%.4g", a);
    amplitude.push_back(buffer);
    offset.push_back(number(middle));
  }
  const bool constrained = !limited.empty() || all_velocity;
  std::string out;
  out += "# A starting scenario for " + d.file + " (" + d.format + ", robot type " + type +
         "),\n# printed by `safetwist robot --scenario`; keys: docs/scenario.md. The joints\n"
         "# swing about the middle of their ranges, over half of what the margin leaves and\n"
         "# at most half of their velocity limits; the limits come from the file.\n";
  out += "name: " + scenarioName(d.file) + "\n";
  out += "duration: 10.0\ncontrol_rate: 1000.0\n";
  out += "integrator: {method: rk4, substeps: 1}\n\n";
  out += "# robot.file is absolute here; a path relative to the scenario file works too.\n";
  out += "robot: {type: " + type + ", file: " + quoted(d.file) + "}\n\n";
  out += "initial_state: {q: " + list(offset) + "}\n\n";
  out +=
      "# q_d = offset + the paper's profile: at rest until 0.5 s, ramp, oscillation over\n"
      "# offset +- 2 amplitude, ramp down, at rest from 8.5 s.\n";
  out += "trajectory:\n  type: paper\n  offset: " + list(offset) +
         "\n  amplitude: " + list(amplitude) + "\n  start: 0.5\n  omega: " + formatNumber(omega) +
         "\n  half_cycles: 2\n\n";
  out += "# The paper's law with the gamma >= 0 guard.\n";
  out += "controller: {type: adaptive_super_twisting, gamma_min: 0}\n\n";
  if (constrained) {
    out += "constraints:\n";
    if (!limited.empty()) {
      out += "  # lower + margin <= q_i <= upper - margin for each joint with limits in the file\n";
      out += "  - {from_model: position_limits, margin: " + number(margin);
      if (static_cast<int>(limited.size()) < n) out += ", joints: " + list(limited);
      out += "}\n";
    }
    if (all_velocity) {
      out += "  # |q_r,i'| <= the file's velocity limit (kept by the governor on the reference)\n";
      out += "  - {from_model: velocity_limits, scale: 1.0}\n";
    }
    out += "\nsafety: {method: reference_governor}\n";
  } else {
    out += "# The file declares no joint limits: no constraints, no safety stage.\n";
    out += "safety: {method: none}\n";
  }
  if (all_effort) {
    out += "\n# |tau_i| <= the file's effort limit\n";
    out += "actuation: {torque_limit: from_model}\n";
  }
  return out;
}

}  // namespace safetwist::scenario
