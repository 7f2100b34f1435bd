#pragma once
/// \file
/// Reading a user's input file (a scenario, a CSV table) with its resources bounded before
/// any work: the path must name a regular file (a FIFO would block the reader, /dev/zero
/// never ends) and its size must stay within a limit given by the caller. Configure time
/// only: allocates and throws ConfigError.

#include <cstdint>
#include <string>

namespace safetwist {

/// What a path names (following symbolic links).
enum class PathKind { kMissing, kRegular, kDirectory, kOther };

/// The kind of file at `path`; kOther for a FIFO, a device, a socket.
PathKind pathKind(const std::string& path);

/// "a FIFO", "a character device", "a block device", "a socket" or "not a regular file":
/// what the file at `path` is, for a message refusing it.
std::string describeNonRegular(const std::string& path);

/// A human-readable size: "1 MiB", "256 MiB", "1234 bytes".
std::string formatBytes(std::uintmax_t bytes);

/// Throws ConfigError("<path>: <what> is <kind>, expected a regular file") unless `path`
/// names a regular file (missing: "<path>: no such <what>"). Does not open it.
void requireRegularFile(const std::string& path, const std::string& what);

/// The whole content of the regular file at `path`, at most `max_bytes` bytes. The file is
/// opened without blocking and checked after opening (a FIFO put in its place between a
/// check and the open is refused too). Throws ConfigError naming the path: not a regular
/// file, larger than the limit (the limit is in the message), unreadable.
std::string readBoundedFile(const std::string& path, const std::string& what,
                            std::uintmax_t max_bytes);

}  // namespace safetwist
