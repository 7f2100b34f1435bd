#pragma once
// The output directory of one command, written so that nothing half-written looks finished
// and nothing safetwist did not write is ever removed:
//
//   1. check(): before anything runs, --out must name a directory of its own: not the working
//      directory, $HOME, `/`, or a directory holding any of them or any file the command
//      reads (paths compared after resolving symbolic links); every name derived from it must
//      fit the file system. An existing DIR is refused unless --force, and even then unless
//      it is empty or an earlier safetwist output: a directory whose manifest
//      (kManifestFile, written by safetwist only) lists every entry in it. An entry it does
//      not list (a user's file) is named in the refusal.
//   2. begin(): the outputs are written into ".DIR.partial-PID" beside DIR.
//   3. commit(): the manifest of the finished directory is written, then it takes DIR's
//      place. An earlier DIR is swapped with it in one step (renameat2 RENAME_EXCHANGE), so
//      that DIR is at every instant the complete old output or the complete new one; the old
//      one, now under the temporary name, is then removed entry by entry as its manifest
//      lists them. Where the file system cannot exchange (EINVAL, ENOSYS) the old DIR is
//      renamed aside to ".DIR.replaced-PID" and the new one renamed to DIR: in between, for
//      two renames, DIR does not exist, and both complete outputs are there under their
//      hidden names.
//      fail(reason): the partial directory gets the reason in FAILED.txt and a manifest and
//      takes the place of "DIR.failed" by the same rules (an earlier DIR.failed is replaced
//      only if it is a safetwist output; else the partial output goes to "DIR.failed-PID");
//      DIR itself is left as it was.
//
// A process killed at any point leaves at most ".DIR.partial-PID" or ".DIR.replaced-PID",
// whose names say what they are; DIR and DIR.failed are each complete or absent.

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace safetwist::cli {

class OutputDirectory {
 public:
  /// The name of the file that holds the reason in DIR.failed.
  static constexpr const char* kReasonFile = "FAILED.txt";
  /// The manifest in every directory safetwist writes: a format line, then one line per
  /// entry it wrote ("d PATH" for a directory, "f SIZE PATH" for a file, the path relative
  /// and escaped). Only a directory that this lists entirely is ever replaced.
  static constexpr const char* kManifestFile = ".safetwist-manifest";
  /// The first line of a manifest.
  static constexpr const char* kManifestFormat = "safetwist-manifest 1";

  /// Returns "" if `out_dir` may be written (with `force` for an existing DIR), else the
  /// message of the usage error (exit status 2). `inputs` are the files and directories the
  /// command reads (the scenario, its models and CSV files, merge's shard directories): DIR
  /// may not be or hold any of them, nor the working directory, $HOME or `/`.
  static std::string check(const std::string& out_dir, bool force,
                           const std::vector<std::string>& inputs = {});

  /// `out_dir` must have passed check() (with the same `inputs`).
  OutputDirectory(const std::string& out_dir, bool force, std::vector<std::string> inputs = {});

  /// Creates the empty temporary directory and returns it. Throws std::runtime_error (also
  /// if it exists already: it is then left alone).
  const std::filesystem::path& begin();
  /// Writes the manifest and puts the temporary directory in DIR's place (see above). Throws
  /// std::runtime_error if DIR cannot be replaced (it appeared without --force, or holds
  /// entries its manifest does not list: it is then left untouched) or the rename fails; the
  /// temporary directory is then left for fail(). Once DIR is the new output it does not
  /// throw: an earlier output that cannot be removed entirely is reported on stderr.
  void commit();
  /// Writes `reason` to FAILED.txt in the temporary directory (creating it if begin() was not
  /// called) and puts it in DIR.failed's place, or at DIR.failed-PID if DIR.failed is not an
  /// earlier safetwist output. Never throws; returns where the partial output is, or "" if
  /// nothing could be kept.
  std::filesystem::path fail(const std::string& reason) noexcept;
  /// Removes the temporary directory (the command wrote nothing worth keeping: bad input
  /// found late). Only what begin() created is removed. Never throws.
  void discard() noexcept;

  const std::filesystem::path& path() const noexcept { return out_; }
  const std::filesystem::path& temporary() const noexcept { return temporary_; }
  /// DIR.failed.
  std::filesystem::path failedPath() const;
  /// DIR.failed-PID: where fail() keeps the partial output when DIR.failed is not ours.
  std::filesystem::path failedAsidePath() const;
  /// .DIR.replaced-PID: where commit() sets an earlier DIR aside when it cannot exchange.
  std::filesystem::path asidePath() const;
  /// .DIR.failed.replaced-PID: the same for an earlier DIR.failed.
  std::filesystem::path failedReplacedPath() const;

  /// For tests only: `step` is called with a name at every step of commit() and fail()
  /// (before each rename, after it, after each removal), so that a test can stop the
  /// process there; `exchange_unsupported` makes commit() and fail() take the path of a
  /// file system without RENAME_EXCHANGE.
  struct TestHooks {
    std::function<void(const char* step)> step;
    bool exchange_unsupported = false;
  };
  void setTestHooks(TestHooks hooks) { hooks_ = std::move(hooks); }

 private:
  /// Puts `from` (complete, with its manifest) in the place of `to`, which is absent or a
  /// replaceable directory (checked by the caller); removes the old `to`, which lands at
  /// `from` (exchange) or at `aside`.
  void replace(const std::filesystem::path& from, const std::filesystem::path& to,
               const std::filesystem::path& aside);
  void step(const char* name) const;

  std::filesystem::path out_;
  std::filesystem::path temporary_;
  std::vector<std::string> inputs_;
  bool force_ = false;
  bool created_ = false;  ///< begin() or fail() created temporary_
  TestHooks hooks_;
};

}  // namespace safetwist::cli
