#pragma once
/// \file
/// What a robot file declares besides its dynamics: its joints with their position,
/// velocity and effort limits, its bodies, sites and actuators. A model type whose robot
/// comes from a file (mujoco, pinocchio) reads it through ModelEntry::describe. The scenario
/// loader takes limits from it (`constraints: [{from_model: ...}]`,
/// `actuation.torque_limit: from_model`), `safetwist robot FILE` prints it, and the MuJoCo
/// plant names the file's actuators it disables. Not real-time.

#include <limits>
#include <string>
#include <vector>

namespace safetwist::model {

inline constexpr double kUnlimited = std::numeric_limits<double>::infinity();

/// One joint, in the order of the model's generalized coordinates. Units: rad, rad/s, N m
/// for a revolute (hinge) joint; m, m/s, N for a prismatic (slide) joint.
struct JointDescription {
  std::string name;
  std::string type;            ///< "hinge" or "slide"
  double lower = -kUnlimited;  ///< position limits; +-kUnlimited when the file has none
  double upper = kUnlimited;
  double velocity_limit = kUnlimited;  ///< |q'_i| <= this; kUnlimited when the file has none
  double effort_limit = kUnlimited;    ///< |tau_i| <= this; kUnlimited when the file has none
  bool hasPositionLimits() const noexcept { return lower > -kUnlimited && upper < kUnlimited; }
};

struct BodyDescription {
  std::string name;
  std::string parent;  ///< "" for the root (MuJoCo's world body, URDF's root link)
  double mass = 0.0;   ///< kg
};

/// A named point on a body: an MJCF site, a URDF link frame that carries no inertia.
struct SiteDescription {
  std::string name;
  std::string body;
};

/// An actuator the file declares (MJCF <actuator>, URDF <transmission>), e.g. a position
/// servo that safetwist disables by default.
struct ActuatorDescription {
  std::string name;
  std::string joint;  ///< the joint it drives; "" when it is not one joint
  std::string kind;   ///< e.g. "motor", "position (kp = 3500)", "velocity", "general"
};

struct RobotDescription {
  std::string file;
  std::string format;  ///< "MJCF" or "URDF"
  std::vector<JointDescription> joints;
  std::vector<BodyDescription> bodies;
  std::vector<SiteDescription> sites;
  std::vector<ActuatorDescription> actuators;
  double totalMass() const noexcept {
    double m = 0.0;
    for (const BodyDescription& b : bodies) m += b.mass;
    return m;
  }
};

}  // namespace safetwist::model
