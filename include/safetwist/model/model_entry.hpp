#pragma once
/// \file
/// What a robot model type registers (registry/builtin.hpp): its `robot.type`, its parameter
/// schema, how its number of joints n is found, a factory, optionally the plant stepper that
/// `integrator: {method: TYPE}` uses, and its documentation. The scenario loader reads
/// `robot`, `controller_model` of a robot type and `controller_model.bias_model` through
/// these entries only. Adding a model type is its own header and source (the class and an
/// entry function) plus one line in src/registry/builtin.cpp (and its words in the fuzz
/// dictionaries and its section in docs/scenario.md, which tests/scenario check). Not
/// real-time.

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "safetwist/common/parameters.hpp"
#include "safetwist/model/dynamics_model.hpp"
#include "safetwist/model/plant_stepper.hpp"
#include "safetwist/model/robot_description.hpp"

namespace safetwist::model {

/// How the loader finds a model's number of joints n before it reads the per-joint keys.
enum class DofSource {
  kFixed,       ///< always ModelEntry::fixed_dof (e.g. planar3r_lumped: 3)
  kListLength,  ///< the length of the kList key ModelEntry::dof_key (e.g. planar_arm's masses)
  kFile,        ///< the file's (e.g. mujoco); the factory checks ModelContext::expected_dof
};

/// What a model factory may take from the scenario it is read from.
struct ModelContext {
  /// The directory relative file names are resolved against (the scenario file's).
  std::string directory;
  /// Every file a factory opens is appended here (summary.json's inputs, the sweep's
  /// identity); null: not recorded.
  std::vector<std::string>* files_read = nullptr;
  /// The number of joints the model must have (a controller model: the robot's); 0: any.
  int expected_dof = 0;
};

/// A model as a factory built it.
struct BuiltModel {
  std::unique_ptr<DynamicsModel> model;
  /// summary.json's "robot" (e.g. "planar3r_lumped", "mujoco panda.xml").
  std::string description;
  /// The model file it was read from, as opened; "" for a model without one.
  std::string file = {};
};

/// The factory of a type whose robot is a file (mujoco, pinocchio), for ModelEntry::make:
/// the key `file` resolved against context.directory, refused unopened when it is a FIFO or
/// a device (it would block the parser), recorded in context.files_read, loaded by `load`,
/// and checked against context.expected_dof. `formats` names what the file may be in
/// messages ("MJCF or URDF"); the description is "<type> <file name>". Throws ParameterError
/// (key "file") or what `load` throws.
BuiltModel makeFileModel(
    const ParameterValues& values, const ModelContext& context, const std::string& type,
    const std::string& formats,
    const std::function<std::unique_ptr<DynamicsModel>(const std::string&)>& load);

struct ModelEntry {
  std::string name;           ///< `robot.type`
  std::string summary;        ///< one line: what the model is
  std::string documentation;  ///< Markdown: the model's equations, before its key table
  ParameterSchema schema;     ///< its `robot.*` keys (besides `type`)
  DofSource dof_source = DofSource::kFixed;
  int fixed_dof = 0;         ///< kFixed: n
  std::string dof_key = {};  ///< kListLength: the schema's kList key whose length is n
  /// Whether the robot is a planar chain of revolute joints whose tip is
  /// p(q) = sum_i l_i (cos(q1 + ... + qi), sin(q1 + ... + qi)): the only robots the planar
  /// `workspace:` barrier (safety/position_barrier.hpp) describes. A file robot is not, even
  /// one that happens to be planar: its link lengths and frames are not those of the formula.
  bool planar = false;
  /// The model from complete, valid values (ParameterSchema::complete() for n joints).
  /// Throws ParameterError naming a key of the schema (without the section) for what the
  /// schema cannot check (e.g. a file that is not a regular file, a joint count other than
  /// context.expected_dof), ConfigError for the rest (a file the engine rejects, naming it).
  std::function<BuiltModel(const ParameterValues&, const ModelContext&)> make;
  /// Valid values of the required keys (the rest take their defaults), a file named
  /// relative to the repository's root: every registered type is loaded from its example in
  /// the tests, so that a new type needs no edit of them. For kListLength, the dof_key list
  /// gives n.
  ParameterValues example = {};
  /// Optional: a plant that steps itself (PlantStepper) for a robot make() built (its model
  /// and BuiltModel::file), used by `integrator: {method: NAME}`; empty when the type has
  /// none. Called once per simulator (and once by the loader, for the file's actuators).
  /// Throws ConfigError.
  std::function<std::unique_ptr<PlantStepper>(const DynamicsModel&, const std::string& file,
                                              const PlantOptions& options)>
      plant_stepper = {};
  /// Optional: what the robot file declares (joints and their limits, bodies, sites,
  /// actuators), for a type whose robot comes from a file; empty for the others. Takes the
  /// resolved file name. Throws ConfigError naming the file.
  std::function<RobotDescription(const std::string& file)> describe = {};
};

}  // namespace safetwist::model
