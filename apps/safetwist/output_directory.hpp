#pragma once
// The output directory of one command, written so that nothing half-written looks finished:
//
//   1. check(): before anything runs, --out must name a directory of its own, and an existing
//      DIR is refused unless --force (and even then only if it is an earlier safetwist
//      output or empty: --force never deletes a directory of the user's).
//   2. begin(): the outputs are written into ".DIR.partial-PID" beside DIR.
//   3. commit(): the finished directory is renamed to DIR (replacing the earlier one).
//      fail(reason): the partial directory is renamed to "DIR.failed" with the reason in
//      DIR.failed/FAILED.txt; DIR itself is left as it was.
//
// A process killed in step 2 leaves ".DIR.partial-PID", whose name says what it is.

#include <filesystem>
#include <string>

namespace safetwist::cli {

class OutputDirectory {
 public:
  /// The name of the file that holds the reason in DIR.failed.
  static constexpr const char* kReasonFile = "FAILED.txt";

  /// Returns "" if `out_dir` may be written (with `force` for an existing DIR), else the
  /// message of the usage error (exit status 2).
  static std::string check(const std::string& out_dir, bool force);

  /// `out_dir` must have passed check().
  OutputDirectory(const std::string& out_dir, bool force);

  /// Creates the empty temporary directory and returns it. Throws std::runtime_error.
  const std::filesystem::path& begin();
  /// Renames the temporary directory to DIR. Throws std::runtime_error (the temporary
  /// directory is then left for fail()).
  void commit();
  /// Writes `reason` to FAILED.txt in the temporary directory (creating it if begin() was not
  /// called) and renames it to DIR.failed, replacing an earlier DIR.failed. Never throws;
  /// returns where the partial output is, or "" if nothing could be kept.
  std::filesystem::path fail(const std::string& reason) noexcept;

  const std::filesystem::path& path() const noexcept { return out_; }
  const std::filesystem::path& temporary() const noexcept { return temporary_; }
  /// DIR.failed.
  std::filesystem::path failedPath() const;

 private:
  std::filesystem::path out_;
  std::filesystem::path temporary_;
  bool force_ = false;
};

}  // namespace safetwist::cli
