#include "safetwist/common/input_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "safetwist/common/error.hpp"

namespace safetwist {
namespace {

std::string describeMode(mode_t mode) {
  if (S_ISFIFO(mode)) return "a FIFO";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISSOCK(mode)) return "a socket";
  if (S_ISDIR(mode)) return "a directory";
  return "not a regular file";
}

/// Closes the descriptor on every path out of readBoundedFile.
struct Descriptor {
  int fd = -1;
  ~Descriptor() {
    if (fd >= 0) ::close(fd);
  }
};

}  // namespace

PathKind pathKind(const std::string& path) {
  struct stat info {};
  if (::stat(path.c_str(), &info) != 0) return PathKind::kMissing;
  if (S_ISREG(info.st_mode)) return PathKind::kRegular;
  if (S_ISDIR(info.st_mode)) return PathKind::kDirectory;
  return PathKind::kOther;
}

std::string describeNonRegular(const std::string& path) {
  struct stat info {};
  if (::stat(path.c_str(), &info) != 0) return "not a regular file";
  return describeMode(info.st_mode);
}

std::string formatBytes(std::uintmax_t bytes) {
  constexpr std::uintmax_t kMiB = std::uintmax_t{1} << 20;
  if (bytes >= kMiB && bytes % kMiB == 0) return std::to_string(bytes / kMiB) + " MiB";
  return std::to_string(bytes) + " bytes";
}

void requireRegularFile(const std::string& path, const std::string& what) {
  switch (pathKind(path)) {
    case PathKind::kRegular:
      return;
    case PathKind::kMissing:
      throw ConfigError(path + ": no such " + what);
    case PathKind::kDirectory:
      throw ConfigError(path + ": " + what + " is a directory, expected a regular file");
    case PathKind::kOther:
      break;
  }
  throw ConfigError(path + ": " + what + " is " + describeNonRegular(path) +
                    ", expected a regular file");
}

std::string readBoundedFile(const std::string& path, const std::string& what,
                            std::uintmax_t max_bytes) {
  // O_NONBLOCK: opening a FIFO for reading must not wait for a writer.
  Descriptor file{::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC)};
  if (file.fd < 0) {
    throw ConfigError(path + ": cannot open the " + what + ": " + std::strerror(errno));
  }
  struct stat info {};
  if (::fstat(file.fd, &info) != 0) {
    throw ConfigError(path + ": cannot read the " + what + ": " + std::strerror(errno));
  }
  if (!S_ISREG(info.st_mode)) {
    throw ConfigError(path + ": " + what + " is " + describeMode(info.st_mode) +
                      ", expected a regular file");
  }
  const auto too_large = [&](const std::string& size) {
    return ConfigError(path + ": " + what + " is " + size + ", larger than the limit of " +
                       formatBytes(max_bytes));
  };
  if (static_cast<std::uintmax_t>(info.st_size) > max_bytes) {
    throw too_large(std::to_string(info.st_size) + " bytes");
  }
  std::string text;
  text.reserve(static_cast<std::size_t>(info.st_size));
  char buffer[1 << 16];
  while (true) {
    const ssize_t got = ::read(file.fd, buffer, sizeof buffer);
    if (got < 0) {
      if (errno == EINTR) continue;
      throw ConfigError(path + ": cannot read the " + what + ": " + std::strerror(errno));
    }
    if (got == 0) break;
    // The file may have grown since fstat: the limit holds on what is read.
    if (text.size() + static_cast<std::size_t>(got) > max_bytes) {
      throw too_large("more than " + std::to_string(max_bytes) + " bytes");
    }
    text.append(buffer, static_cast<std::size_t>(got));
  }
  return text;
}

}  // namespace safetwist
