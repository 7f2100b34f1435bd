#pragma once
// Loading shared by MujocoModel and MujocoPlant (internal to src/mujoco).

#include <cstdint>
#include <string>

#include "safetwist/model/robot_description.hpp"
#include "safetwist/mujoco/mujoco_model.hpp"

namespace safetwist::mujoco::detail {

/// The limits of checkModelFile() (documented in mujoco_model.hpp).
inline constexpr std::uintmax_t kMaxModelFileBytes = std::uintmax_t{16} << 20;  // 16 MiB
inline constexpr double kMaxUserValues = 1000;        // nuser_body, nuser_jnt, ... each
inline constexpr double kMaxConstraintRows = 2000;    // njmax
inline constexpr double kMaxContacts = 10000;         // nconmax
inline constexpr double kMaxStack = 16777216;         // nstack (2^24 numbers, 128 MiB)
inline constexpr double kMaxUserData = 1000000;       // nuserdata
inline constexpr double kMaxKeyframes = 1000;         // nkey
inline constexpr double kMaxMemoryBytes = 268435456;  // memory (256 MiB; MuJoCo 3 and later)
inline constexpr int kMaxIncludeDepth = 8;            // nested <include file=...>

/// Before MuJoCo reads the file: it (and every file it includes) must be a regular file of
/// at most kMaxModelFileBytes, and the size attributes above at most their limits. Throws
/// ConfigError naming the file (file:line:column for an attribute).
void checkModelFile(const std::string& file);

/// Whether the file's root element is <robot> (a URDF; MuJoCo tells the formats apart the
/// same way, not by the file name).
bool isUrdfFile(const std::string& file);

/// Deletes from a parsed URDF every mesh asset MuJoCo could not read (a package:// URI, a
/// missing file, a format other than STL, OBJ and MSH, e.g. COLLADA .dae) and the geoms
/// that use it (src/mujoco/urdf_meshes.cpp says why this changes no dynamics). Returns how
/// many meshes it deleted.
int dropUnreadableMeshes(mjSpec* spec, const std::string& file);

/// checkModelFile(), then loads and compiles an MJCF / URDF file (a URDF without the meshes
/// MuJoCo cannot read: dropUnreadableMeshes) and checks that every joint is a hinge or a
/// slide and nq == nv == joints. Throws ConfigError naming the file.
MjModelPtr loadHingeSlideModel(const std::string& file);
/// What the file declares (ModelEntry::describe of the mujoco type, mujoco_description.cpp):
/// loadHingeSlideModel(), then the joints with their limits, bodies, sites and actuators; for
/// a URDF file the joint velocity limits from its text. Throws ConfigError naming the file.
model::RobotDescription describeFile(const std::string& file);
/// mj_makeData (guarded: an allocation failure is a ConfigError naming the file).
MjDataPtr makeData(const mjModel& m, const std::string& file);

}  // namespace safetwist::mujoco::detail
