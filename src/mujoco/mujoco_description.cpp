// What an MJCF or URDF file declares, as MuJoCo reads it (ModelEntry::describe of the
// `mujoco` type): joints with their limits, bodies and masses, sites, actuators.
//
// Position limits are jnt_range of a limited joint (jnt_limited); effort limits are
// jnt_actfrcrange of a joint with jnt_actfrclimited (MJCF `actuatorfrcrange`; MuJoCo's URDF
// importer fills it from <limit effort>). MJCF has no joint velocity limit, and MuJoCo's URDF
// importer drops <limit velocity>: for a URDF file the velocity limits are read here from the
// file's text (urdfVelocityLimits below), by joint name, since MuJoCo keeps the URDF's joint
// names. Not real-time.

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <string_view>

#include "safetwist/common/error.hpp"
#include "safetwist/model/robot_description.hpp"

#include "loading.hpp"

namespace safetwist::mujoco::detail {
namespace {

std::string name(const mjModel& m, const int* addresses, long i) {
  return std::string(m.names + addresses[i]);
}

/// "1.5" rather than "1.500000": the kind of an actuator is printed.
std::string shortNumber(double v) {
  std::ostringstream out;
  out.precision(6);
  out << v;
  return out.str();
}

/// What an actuator is, from its gain and bias (MuJoCo's shortcuts: <motor> is gain fixed,
/// no bias; <position kp kv> is gain kp, bias (0, -kp, -kv); <velocity kv> is gain kv, bias
/// (0, 0, -kv)); anything else is "general".
std::string actuatorKind(const mjModel& m, long i) {
  const double* gain = m.actuator_gainprm + i * mjNGAIN;
  const double* bias = m.actuator_biasprm + i * mjNBIAS;
  if (m.actuator_dyntype[i] != mjDYN_NONE || m.actuator_gaintype[i] != mjGAIN_FIXED) {
    return "general";
  }
  if (m.actuator_biastype[i] == mjBIAS_NONE) return "motor";
  if (m.actuator_biastype[i] != mjBIAS_AFFINE || bias[0] != 0.0) return "general";
  if (gain[0] != 0.0 && bias[1] == -gain[0]) {
    return "position (kp = " + shortNumber(gain[0]) +
           (bias[2] != 0.0 ? ", kv = " + shortNumber(-bias[2]) : std::string()) + ")";
  }
  if (gain[0] != 0.0 && bias[1] == 0.0 && bias[2] == -gain[0]) {
    return "velocity (kv = " + shortNumber(gain[0]) + ")";
  }
  return "general";
}

/// A URDF file: its root element is <robot> (MJCF's is <mujoco>).
bool isUrdf(const std::string& text) {
  std::size_t at = 0;
  while ((at = text.find('<', at)) != std::string::npos) {
    if (text.compare(at, 4, "<!--") == 0) {
      at = text.find("-->", at);
      if (at == std::string::npos) return false;
    } else if (text.compare(at, 2, "<?") == 0 || text.compare(at, 2, "<!") == 0) {
      ++at;
    } else {
      return text.compare(at, 6, "<robot") == 0 &&
             (at + 6 < text.size() &&
              (std::isspace(static_cast<unsigned char>(text[at + 6])) || text[at + 6] == '>'));
    }
  }
  return false;
}

/// The five entities XML predefines, for attribute values (a joint's name).
std::string unescape(std::string_view value) {
  static const std::pair<std::string_view, char> kEntities[] = {
      {"&lt;", '<'}, {"&gt;", '>'}, {"&amp;", '&'}, {"&quot;", '"'}, {"&apos;", '\''}};
  std::string out;
  for (std::size_t i = 0; i < value.size(); ++i) {
    bool replaced = false;
    for (const auto& [entity, c] : kEntities) {
      if (value.substr(i, entity.size()) == entity) {
        out += c;
        i += entity.size() - 1;
        replaced = true;
        break;
      }
    }
    if (!replaced) out += value[i];
  }
  return out;
}

/// One start tag, read from text[at] = '<': its name, its attributes, whether it closes
/// itself; `end` is the offset after its '>'. False for a malformed tag.
struct Tag {
  std::string name;
  std::map<std::string, std::string> attributes;
  bool empty = false;
  std::size_t end = 0;
};

bool readTag(const std::string& text, std::size_t at, Tag& tag) {
  std::size_t i = at + 1;
  const auto is_name = [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == ':' || c == '-' ||
           c == '.';
  };
  while (i < text.size() && is_name(text[i])) tag.name += text[i++];
  while (i < text.size()) {
    while (i < text.size() && std::isspace(static_cast<unsigned char>(text[i]))) ++i;
    if (i >= text.size()) return false;
    if (text[i] == '>') {
      tag.end = i + 1;
      return true;
    }
    if (text.compare(i, 2, "/>") == 0) {
      tag.empty = true;
      tag.end = i + 2;
      return true;
    }
    std::string key;
    while (i < text.size() && is_name(text[i])) key += text[i++];
    while (i < text.size() && std::isspace(static_cast<unsigned char>(text[i]))) ++i;
    if (key.empty() || i >= text.size() || text[i] != '=') return false;
    ++i;
    while (i < text.size() && std::isspace(static_cast<unsigned char>(text[i]))) ++i;
    if (i >= text.size() || (text[i] != '"' && text[i] != '\'')) return false;
    const char quote = text[i++];
    const std::size_t close = text.find(quote, i);
    if (close == std::string::npos) return false;
    tag.attributes[key] = unescape(std::string_view(text).substr(i, close - i));
    i = close + 1;
  }
  return false;
}

/// <limit velocity="..."> of every <joint> child of <robot>, by joint name (a joint without
/// one is absent). The elements are walked with their depth, so that the <joint> inside a
/// <transmission> (which names a joint, and has no limit) is not taken for one; comments,
/// CDATA, processing instructions and the DOCTYPE are skipped. MuJoCo has read the file
/// before, so it is well-formed XML; a tag that cannot be read ends the scan with what was
/// found (MuJoCo accepted the file, and a velocity limit that is absent is reported as such).
std::map<std::string, double> urdfVelocityLimits(const std::string& text) {
  std::map<std::string, double> limits;
  int depth = 0;         // open elements
  std::string joint;     // the <joint> (a child of <robot>) being read, or ""
  int joint_depth = -1;  // its depth
  for (std::size_t at = text.find('<'); at != std::string::npos; at = text.find('<', at)) {
    if (text.compare(at, 4, "<!--") == 0) {
      at = text.find("-->", at);
      if (at == std::string::npos) break;
      continue;
    }
    if (text.compare(at, 9, "<![CDATA[") == 0) {
      at = text.find("]]>", at);
      if (at == std::string::npos) break;
      continue;
    }
    if (text.compare(at, 2, "<?") == 0 || text.compare(at, 2, "<!") == 0) {
      at = text.find('>', at);
      if (at == std::string::npos) break;
      continue;
    }
    if (text.compare(at, 2, "</") == 0) {
      --depth;
      if (depth == joint_depth) joint.clear(), joint_depth = -1;
      at = text.find('>', at);
      if (at == std::string::npos) break;
      continue;
    }
    Tag tag;
    if (!readTag(text, at, tag)) break;
    at = tag.end;
    // depth 0: <robot>; its children are at depth 1.
    if (tag.name == "joint" && depth == 1 && !tag.empty && tag.attributes.count("name")) {
      joint = tag.attributes["name"];
      joint_depth = depth;
    } else if (tag.name == "limit" && !joint.empty() && depth == joint_depth + 1) {
      if (const auto v = tag.attributes.find("velocity"); v != tag.attributes.end()) {
        char* end = nullptr;
        const double value = std::strtod(v->second.c_str(), &end);
        if (end != v->second.c_str() && std::isfinite(value)) limits[joint] = value;
      }
    }
    if (!tag.empty) ++depth;
  }
  return limits;
}

std::string readText(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  if (!in && !in.eof()) throw ConfigError(file + ": cannot read the file");
  return text.str();
}

}  // namespace

model::RobotDescription describeFile(const std::string& file) {
  // Checked (bounded size, hinge and slide joints only) and compiled as for a robot.
  const MjModelPtr model = loadHingeSlideModel(file);
  const mjModel& m = *model;
  const std::string text = readText(file);  // a regular file of at most 16 MiB (checked)
  model::RobotDescription d;
  d.file = file;
  d.format = isUrdf(text) ? "URDF" : "MJCF";
  const std::map<std::string, double> velocity =
      d.format == "URDF" ? urdfVelocityLimits(text) : std::map<std::string, double>{};
  for (long j = 0; j < m.njnt; ++j) {
    model::JointDescription joint;
    joint.name = name(m, m.name_jntadr, j);
    joint.type = m.jnt_type[j] == mjJNT_HINGE ? "hinge" : "slide";
    if (m.jnt_limited[j]) {
      joint.lower = m.jnt_range[2 * j];
      joint.upper = m.jnt_range[2 * j + 1];
    }
    if (m.jnt_actfrclimited[j]) {
      // |tau| <= one number: the smaller side of the range (they are equal in a URDF).
      joint.effort_limit = std::min(-m.jnt_actfrcrange[2 * j], m.jnt_actfrcrange[2 * j + 1]);
    }
    if (const auto v = velocity.find(joint.name); v != velocity.end()) {
      joint.velocity_limit = v->second;
    }
    d.joints.push_back(std::move(joint));
  }
  for (long b = 0; b < m.nbody; ++b) {
    d.bodies.push_back({name(m, m.name_bodyadr, b),
                        b == 0 ? std::string() : name(m, m.name_bodyadr, m.body_parentid[b]),
                        m.body_mass[b]});
  }
  for (long s = 0; s < m.nsite; ++s) {
    d.sites.push_back({name(m, m.name_siteadr, s), name(m, m.name_bodyadr, m.site_bodyid[s])});
  }
  for (long a = 0; a < m.nactuator; ++a) {
    const bool on_joint =
        m.actuator_trntype[a] == mjTRN_JOINT || m.actuator_trntype[a] == mjTRN_JOINTINPARENT;
    d.actuators.push_back(
        {name(m, m.name_actuatoradr, a),
         on_joint ? name(m, m.name_jntadr, m.actuator_trnid[2 * a]) : std::string(),
         actuatorKind(m, a)});
  }
  return d;
}

}  // namespace safetwist::mujoco::detail
