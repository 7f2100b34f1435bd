#pragma once
/// \file
/// Loading a TabulatedTrajectory from a CSV file. Configure time only: allocates and throws.
///
/// Format (n = dof):
///
///     # optional comment lines and blank lines are ignored anywhere
///     t, q1, q2, q3, v1, v2, v3, a1, a2, a3
///     0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0
///     ...
///
///   - Comma-separated; spaces and tabs around fields are ignored; CRLF line ends and a UTF-8
///     byte-order mark are accepted. A line whose first non-blank character is '#' is a
///     comment.
///   - The first non-comment line is the header. The column count must be 1 + n (positions
///     only: natural cubic spline), 1 + 2n (positions and velocities: cubic Hermite) or
///     1 + 3n (positions, velocities, accelerations: quintic Hermite), and every data row
///     must have the header's column count.
///   - Column names, case-insensitive, in this order: time "t" (or "time"); positions "q1"
///     .. "qn"; velocities "v1".."vn" (or "qd1".., "qdot1"..); accelerations "a1".."an" (or
///     "qdd1".., "qddot1"..). Joints are numbered from 1.
///   - Every entry is a finite decimal number (std::from_chars syntax, an optional leading
///     '+' allowed); units are those of the model (s, rad or m, per second, per second^2).
///   - Times strictly increase from row to row; at least 2 data rows (the cubic spline needs
///     two knots, an interval, to be defined).
///
///   - Bounds, checked before the work they would cause: the file is a regular file (a FIFO
///     or a device is refused unopened) of at most kMaxCsvTrajectoryBytes (256 MiB), with
///     at most kMaxCsvTrajectoryRows data rows (2e7: the scenario's bound on the ticks of a
///     run; a table finer than the control period adds nothing).
///
/// Every error throws ConfigError with a message "<path>:<line>: <what was expected>, found
/// <what was found>", line numbers 1-based and counting every physical line of the file
/// (comments and blank lines included), or "<path>: ..." for errors of the whole file
/// (missing, unreadable, empty, too few rows).

#include <cstddef>
#include <cstdint>
#include <istream>
#include <string>

#include "safetwist/trajectory/tabulated_trajectory.hpp"
#include "safetwist/trajectory/trajectory_entry.hpp"

namespace safetwist::trajectory {

/// The registry entry of `trajectory.type: csv` (key file, relative to the scenario).
TrajectoryEntry csvTrajectoryEntry();

/// The largest CSV trajectory file loadCsvTrajectory reads.
constexpr std::uintmax_t kMaxCsvTrajectoryBytes = std::uintmax_t{256} << 20;
/// The most data rows a CSV trajectory may have (the scenario loader's tick bound).
constexpr std::size_t kMaxCsvTrajectoryRows = 20000000;

/// Reads the CSV file at path as a trajectory with dof joints (dof >= 1). Throws ConfigError.
TabulatedTrajectory loadCsvTrajectory(const std::string& path, int dof);

/// The same from an already open stream; source_name stands for the path in messages.
TabulatedTrajectory parseCsvTrajectory(std::istream& input, int dof,
                                       const std::string& source_name);

}  // namespace safetwist::trajectory
