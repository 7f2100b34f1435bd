#pragma once
/// \file
/// What a trajectory type registers (registry/builtin.hpp): its `trajectory.type`, its
/// parameter schema, a factory and its documentation. The scenario loader reads
/// `trajectory` through these entries only. Adding a trajectory type is its own header and
/// source (the class and an entry function) plus one line in src/registry/builtin.cpp (and
/// its words in the fuzz dictionaries, which tests/scenario check). Not real-time.

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "safetwist/common/parameters.hpp"
#include "safetwist/trajectory/trajectory.hpp"

namespace safetwist::trajectory {

/// What a trajectory factory may take from the scenario it is read from.
struct TrajectoryContext {
  int dof = 0;  ///< n, the robot's number of joints
  /// The directory relative file names are resolved against (the scenario file's).
  std::string directory;
  /// Every file a factory opens is appended here; null: not recorded.
  std::vector<std::string>* files_read = nullptr;
};

/// A trajectory as a factory built it.
struct BuiltTrajectory {
  std::unique_ptr<Trajectory> trajectory;
  /// summary.json's "trajectory" (e.g. "paper", "csv data/table.csv").
  std::string description;
};

struct TrajectoryEntry {
  std::string name;           ///< `trajectory.type`
  std::string summary;        ///< one line: what the trajectory is
  std::string documentation;  ///< Markdown: its definition, before its key table
  ParameterSchema schema;     ///< its `trajectory.*` keys (besides `type`)
  /// The trajectory (context.dof joints) from complete, valid values. Throws ParameterError
  /// naming a key of the schema (without the section) for what the schema cannot check
  /// (e.g. an odd half_cycles), ConfigError for the rest (a table that cannot be read,
  /// naming its file and line).
  std::function<BuiltTrajectory(const ParameterValues&, const TrajectoryContext&)> make;
  /// Valid values of the required keys for example_dof joints, a file named relative to the
  /// repository's root: every registered type is loaded from its example in the tests.
  ParameterValues example = {};
  int example_dof = 3;
};

}  // namespace safetwist::trajectory
