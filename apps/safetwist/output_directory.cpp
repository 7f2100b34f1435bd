#include "output_directory.hpp"

#include <unistd.h>

#include <fstream>
#include <stdexcept>
#include <system_error>

namespace fs = std::filesystem;

namespace safetwist::cli {
namespace {

/// A directory an earlier safetwist command wrote: every command writes summary.json
/// (compare writes comparison.csv), a failed one FAILED.txt.
bool isSafetwistOutput(const fs::path& dir) {
  std::error_code ec;
  return fs::exists(dir / "summary.json", ec) || fs::exists(dir / "comparison.csv", ec) ||
         fs::exists(dir / OutputDirectory::kReasonFile, ec);
}

fs::path normalised(const std::string& out_dir) {
  fs::path out = fs::path(out_dir).lexically_normal();
  // "results/" normalises to "results/" with an empty filename: drop the separator.
  if (!out.empty() && out.filename().empty()) out = out.parent_path();
  return out;
}

/// Removes `dir` if it is an earlier safetwist output or empty; false if it is neither.
bool removeReplaceable(const fs::path& dir) {
  std::error_code ec;
  if (!fs::exists(dir, ec)) return true;
  if (!fs::is_directory(dir, ec)) return false;
  if (!fs::is_empty(dir, ec) && !isSafetwistOutput(dir)) return false;
  fs::remove_all(dir, ec);
  return !ec;
}

}  // namespace

std::string OutputDirectory::check(const std::string& out_dir, bool force) {
  const fs::path out = normalised(out_dir);
  if (out.empty() || out == "." || out == ".." || out == "/" || out.filename() == "..") {
    return "--out: refusing to write into '" + out_dir + "' (name a directory of its own)";
  }
  std::error_code ec;
  if (!fs::exists(out, ec)) {
    // DIR will be created below its nearest existing ancestor, which must be a directory.
    for (fs::path above = out.parent_path(); !above.empty(); above = above.parent_path()) {
      if (fs::exists(above, ec)) {
        if (!fs::is_directory(above, ec)) {
          return "--out: '" + out.string() + "' cannot be created: '" + above.string() +
                 "' is not a directory";
        }
        break;
      }
      if (above == above.parent_path()) break;
    }
    return "";
  }
  if (!fs::is_directory(out, ec)) {
    return "--out: '" + out.string() + "' exists and is not a directory";
  }
  if (!force) {
    return "--out: '" + out.string() + "' exists (hint: pass --force to replace it)";
  }
  if (!fs::is_empty(out, ec) && !isSafetwistOutput(out)) {
    return "--out: '" + out.string() +
           "' exists and is not a safetwist output directory (no summary.json); not replacing "
           "it, even with --force";
  }
  return "";
}

OutputDirectory::OutputDirectory(const std::string& out_dir, bool force)
    : out_(normalised(out_dir)), force_(force) {
  const fs::path parent = out_.has_parent_path() ? out_.parent_path() : fs::path(".");
  temporary_ = parent / ("." + out_.filename().string() + ".partial-" + std::to_string(getpid()));
}

fs::path OutputDirectory::failedPath() const {
  return out_.string() + ".failed";
}

const fs::path& OutputDirectory::begin() {
  if (out_.has_parent_path()) fs::create_directories(out_.parent_path());
  fs::remove_all(temporary_);
  fs::create_directories(temporary_);
  return temporary_;
}

void OutputDirectory::commit() {
  std::error_code ec;
  if (fs::exists(out_, ec)) {
    // check() let it through; it may also have appeared while the command ran.
    if (!force_) {
      throw std::runtime_error(out_.string() + " appeared while the command ran; not replacing it");
    }
    if (!removeReplaceable(out_)) {
      throw std::runtime_error(out_.string() +
                               " is not a safetwist output directory; not replacing it");
    }
  }
  fs::rename(temporary_, out_);
}

fs::path OutputDirectory::fail(const std::string& reason) noexcept {
  try {
    std::error_code ec;
    if (!fs::exists(temporary_, ec)) fs::create_directories(temporary_, ec);
    if (!fs::is_directory(temporary_, ec)) return {};  // nowhere to keep anything
    {
      std::ofstream file(temporary_ / kReasonFile, std::ios::binary);
      file << "safetwist did not finish writing " << out_.string() << "/\nreason: " << reason
           << "\nThe files here are what was written before the failure; they are incomplete.\n";
    }
    const fs::path failed = failedPath();
    if (!removeReplaceable(failed)) return temporary_;  // a directory of the user's: keep both
    fs::rename(temporary_, failed, ec);
    return ec ? temporary_ : failed;
  } catch (...) {
    return {};
  }
}

}  // namespace safetwist::cli
