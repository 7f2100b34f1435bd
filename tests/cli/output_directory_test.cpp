// The CLI's output directory (apps/safetwist/output_directory.hpp): what --force may replace,
// what is never an output, and that a process killed at any step of a replacement leaves DIR
// the complete old output or the complete new one, and every file of the user's in place.

#include "output_directory.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <climits>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace safetwist::cli {
namespace {

namespace fs = std::filesystem;

using Files = std::map<std::string, std::string>;  // relative path -> contents

void writeText(const fs::path& path, const std::string& text) {
  fs::create_directories(path.parent_path());
  std::ofstream out(path, std::ios::binary);
  out << text;
}

std::string readText(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

/// Everything below `dir` (hidden files included, links not followed): a file maps to its
/// contents, a directory to "<dir>", anything else to "<other>". Empty if `dir` is absent.
Files snapshot(const fs::path& dir) {
  Files out;
  std::error_code ec;
  if (!fs::is_directory(fs::symlink_status(dir, ec))) return out;
  for (const auto& entry : fs::recursive_directory_iterator(dir)) {
    const std::string rel = entry.path().lexically_relative(dir).generic_string();
    const auto type = fs::symlink_status(entry.path()).type();
    if (type == fs::file_type::regular) {
      out[rel] = readText(entry.path());
    } else if (type == fs::file_type::directory) {
      out[rel] = "<dir>";
    } else {
      out[rel] = "<other>";
    }
  }
  return out;
}

/// Writes `files` as a command does: begin(), the files, commit().
void writeOutput(const fs::path& dir, const Files& files, bool force = true) {
  OutputDirectory output(dir.string(), force);
  const fs::path& temporary = output.begin();
  for (const auto& [name, text] : files) writeText(temporary / name, text);
  output.commit();
}

const Files kOld = {{"log.csv", "t,q1\n0,0\n"},
                    {"summary.json", "{\"old\": 1}\n"},
                    {"figures/fig1.png", "old figure"},
                    {"methods/pd/trace.csv", "t\n"}};
const Files kNew = {{"log.csv", "t,q1\n0,0\n0.001,1e-6\n"},
                    {"summary.json", "{\"new\": 2}\n"},
                    {"runs.csv", "run\n1\n"},
                    {"figures/fig2.png", "new figure"}};

class OutputDirectoryTest : public ::testing::Test {
 protected:
  void SetUp() override {
    char name[] = "/tmp/safetwist-output-test-XXXXXX";
    ASSERT_NE(mkdtemp(name), nullptr);
    root_ = fs::path(name);
    // The user's own files beside the outputs: no step may touch them.
    writeText(root_ / "precious.txt", "the user's\n");
    writeText(root_ / "mine" / "keep.txt", "also the user's\n");
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(root_, ec);
  }
  void expectUserFilesIntact() const {
    EXPECT_EQ(readText(root_ / "precious.txt"), "the user's\n");
    EXPECT_EQ(readText(root_ / "mine" / "keep.txt"), "also the user's\n");
  }
  fs::path root_;
};

/// The files of `files` with the manifest that safetwist writes for them: what DIR holds
/// after a commit.
Files committed(const fs::path& scratch, const Files& files) {
  fs::remove_all(scratch);
  writeOutput(scratch, files, false);
  Files out = snapshot(scratch);
  fs::remove_all(scratch);
  return out;
}

TEST_F(OutputDirectoryTest, CommitWritesAManifestListingEveryEntry) {
  writeOutput(root_ / "out", kOld);
  const std::string manifest = readText(root_ / "out" / OutputDirectory::kManifestFile);
  EXPECT_EQ(manifest.rfind(std::string(OutputDirectory::kManifestFormat) + "\n", 0), 0U);
  for (const auto& [name, text] : kOld) {
    EXPECT_NE(manifest.find("f " + std::to_string(text.size()) + " " + name + "\n"),
              std::string::npos)
        << name << " in:\n"
        << manifest;
  }
  EXPECT_NE(manifest.find("d figures\n"), std::string::npos);
  EXPECT_NE(manifest.find("d methods/pd\n"), std::string::npos);
  // The files themselves are as written: the manifest is an extra file.
  Files expected = kOld;
  expected["figures"] = expected["methods"] = expected["methods/pd"] = "<dir>";
  expected[OutputDirectory::kManifestFile] = manifest;
  EXPECT_EQ(snapshot(root_ / "out"), expected);
}

// The example: a directory holding summary.json and a user's files is not an
// earlier output; --force refuses it, naming the foreign entries, and removes nothing.
TEST_F(OutputDirectoryTest, ForceRefusesADirectoryWithoutManifestNamingItsEntries) {
  const fs::path u = root_ / "u";
  writeText(u / "precious.txt", "x\n");
  writeText(u / "summary.json", "{}\n");
  fs::create_directories(u / "sub");
  const Files before = snapshot(u);
  const std::string problem = OutputDirectory::check(u.string(), true);
  EXPECT_NE(problem.find("not a safetwist output"), std::string::npos) << problem;
  EXPECT_NE(problem.find("precious.txt"), std::string::npos) << problem;
  EXPECT_NE(problem.find("sub/"), std::string::npos) << problem;
  // Even a directory named summary.json does not make it an output.
  const fs::path v = root_ / "v";
  fs::create_directories(v / "summary.json");
  writeText(v / "data.bin", "1");
  EXPECT_NE(OutputDirectory::check(v.string(), true), "");
  EXPECT_EQ(snapshot(u), before);
}

TEST_F(OutputDirectoryTest, ForceReplacesAnEarlierOutputEntirely) {
  const fs::path out = root_ / "out";
  writeOutput(out, kOld);
  EXPECT_NE(OutputDirectory::check(out.string(), false).find("--force"), std::string::npos);
  EXPECT_EQ(OutputDirectory::check(out.string(), true), "");
  writeOutput(out, kNew);
  EXPECT_EQ(snapshot(out), committed(root_ / "scratch", kNew));
  // Nothing left beside it: no temporary or aside directory.
  for (const auto& entry : fs::directory_iterator(root_)) {
    const std::string name = entry.path().filename().string();
    EXPECT_TRUE(name == "out" || name == "precious.txt" || name == "mine") << name;
  }
  expectUserFilesIntact();
}

// README: an empty DIR is replaced by --force.
TEST_F(OutputDirectoryTest, ForceReplacesAnEmptyDirectory) {
  const fs::path out = root_ / "empty";
  fs::create_directories(out);
  EXPECT_NE(OutputDirectory::check(out.string(), false), "");
  EXPECT_EQ(OutputDirectory::check(out.string(), true), "");
  writeOutput(out, kNew);
  EXPECT_EQ(snapshot(out), committed(root_ / "scratch", kNew));
}

TEST_F(OutputDirectoryTest, ForceRefusesAnOutputWithAnEntryItsManifestDoesNotList) {
  const fs::path out = root_ / "out";
  writeOutput(out, kOld);
  writeText(out / "figures" / "notes.txt", "mine");
  fs::create_directories(out / "extra" / "deeper");
  const Files before = snapshot(out);
  const std::string problem = OutputDirectory::check(out.string(), true);
  EXPECT_NE(problem.find("figures/notes.txt"), std::string::npos) << problem;
  EXPECT_NE(problem.find("extra/"), std::string::npos) << problem;
  // A foreign directory is named once, not with what is below it.
  EXPECT_EQ(problem.find("extra/deeper"), std::string::npos) << problem;
  EXPECT_EQ(problem.find("log.csv"), std::string::npos) << problem;
  EXPECT_EQ(snapshot(out), before);
}

TEST_F(OutputDirectoryTest, ForceRefusesAnOutputWhoseFileChangedOrBecameALink) {
  const fs::path out = root_ / "out";
  writeOutput(out, kOld);
  writeText(out / "log.csv", "edited by the user, longer than before\n");
  EXPECT_NE(OutputDirectory::check(out.string(), true).find("log.csv"), std::string::npos);
  // A listed directory replaced by a link to the user's data, which holds a file of the
  // listed name and size: the link is foreign, and what it points to is never looked into
  // (followed, the directory would pass for the output and the user's file be removed).
  const fs::path second = root_ / "second";
  writeOutput(second, kOld);
  fs::remove_all(second / "figures");
  const fs::path pictures = root_ / "pictures";
  writeText(pictures / "fig1.png", std::string(kOld.at("figures/fig1.png").size(), 'u'));
  fs::create_directory_symlink(pictures, second / "figures");
  const std::string problem = OutputDirectory::check(second.string(), true);
  EXPECT_NE(problem.find("did not write: figures"), std::string::npos) << problem;
  EXPECT_THROW(writeOutput(second, kNew), std::runtime_error);
  EXPECT_EQ(snapshot(pictures), (Files{{"fig1.png", "uuuuuuuuuu"}}));
  expectUserFilesIntact();
}

TEST_F(OutputDirectoryTest, AManifestSafetwistDidNotWriteIsNotValid) {
  const fs::path out = root_ / "out";
  writeOutput(out, {{"a.txt", "a"}});
  const fs::path manifest = out / OutputDirectory::kManifestFile;
  const std::string header = std::string(OutputDirectory::kManifestFormat) + "\n";
  for (const std::string& text :
       {std::string("safetwist-manifest 0\nf 1 a.txt\n"), header + "f 1 ../precious.txt\n",
        header + "f 1 a.txt\nf 1 a.txt\n", header + "f one a.txt\n", header + "x a.txt\n",
        header + "f 1 /a.txt\n", header + "f 1 a/./b\n", header + "f 1 a\\q\n"}) {
    writeText(manifest, text);
    EXPECT_NE(OutputDirectory::check(out.string(), true).find("not a safetwist output"),
              std::string::npos)
        << text;
  }
  // An escaped name round-trips: a file with a newline and a backslash in its name.
  const fs::path odd = root_ / "odd";
  writeOutput(odd, {{"a\nb\\c", "x"}});
  EXPECT_EQ(OutputDirectory::check(odd.string(), true), "");
}

TEST_F(OutputDirectoryTest, ALinkIsNeverAnOutput) {
  writeOutput(root_ / "real", kOld);
  fs::create_directory_symlink(root_ / "real", root_ / "alias");
  EXPECT_NE(OutputDirectory::check((root_ / "alias").string(), true).find("symbolic link"),
            std::string::npos);
}

/// Runs `body` with the working directory `dir`, then restores it.
template <class F>
void inDirectory(const fs::path& dir, F body) {
  const fs::path before = fs::current_path();
  fs::current_path(dir);
  body();
  fs::current_path(before);
}

// `--out "$PWD" --force`: refused by what it is, not by its name.
TEST_F(OutputDirectoryTest, TheWorkingDirectoryIsNeverAnOutput) {
  const fs::path work = root_ / "work";
  writeOutput(work, kOld);  // even an earlier output, if it is where we stand
  inDirectory(work, [&] {
    for (const std::string& name : {work.string(), work.string() + "/", std::string("../work")}) {
      EXPECT_NE(OutputDirectory::check(name, true).find("working directory"), std::string::npos)
          << name;
    }
  });
  // Nor any directory that holds it.
  inDirectory(work / "figures", [&] {
    EXPECT_NE(OutputDirectory::check(work.string(), true).find("working directory"),
              std::string::npos);
  });
}

TEST_F(OutputDirectoryTest, NoDirectoryHoldingAnInputIsAnOutput) {
  const fs::path project = root_ / "project";
  writeOutput(project, {{"s.yaml", "name: s\n"}, {"models/arm.xml", "<mujoco/>"}});
  fs::create_directory_symlink(project, root_ / "link");
  // The scenario, named through a link; the model, as the loader opened it.
  const std::vector<std::string> inputs = {(root_ / "link" / "s.yaml").string(),
                                           (project / "models" / "arm.xml").string()};
  for (const fs::path& out : {project, project / "models"}) {
    EXPECT_NE(OutputDirectory::check(out.string(), true, inputs).find("which this command reads"),
              std::string::npos)
        << out;
  }
  EXPECT_EQ(OutputDirectory::check(project.string(), true), "");  // without the inputs: ours
  // The link alone: compared after resolving it, not by name.
  EXPECT_NE(OutputDirectory::check(project.string(), true, {inputs[0]}), "");
  // merge: its shard directories are inputs too.
  const std::vector<std::string> shards = {(project / "models").string()};
  EXPECT_NE(OutputDirectory::check(project.string(), true, shards), "");
  EXPECT_NE(OutputDirectory::check((project / "models").string(), true, shards), "");
}

TEST_F(OutputDirectoryTest, HomeAndTheRootAreNeverAnOutput) {
  const fs::path home = root_ / "home";
  writeOutput(home, kOld);
  const char* saved = std::getenv("HOME");
  const std::string previous = saved != nullptr ? saved : "";
  setenv("HOME", home.c_str(), 1);
  EXPECT_NE(OutputDirectory::check(home.string(), true).find("$HOME"), std::string::npos);
  EXPECT_NE(OutputDirectory::check(root_.string(), true).find("$HOME"), std::string::npos);
  if (saved != nullptr) {
    setenv("HOME", previous.c_str(), 1);
  } else {
    unsetenv("HOME");
  }
  EXPECT_NE(OutputDirectory::check("/", true), "");
  EXPECT_NE(OutputDirectory::check("//", true), "");
  EXPECT_NE(OutputDirectory::check("/tmp/..", true), "");
}

TEST_F(OutputDirectoryTest, NamesTooLongForTheFileSystemAreRefused) {
  const long name_max = pathconf(root_.c_str(), _PC_NAME_MAX);
  ASSERT_GT(name_max, 20);
  const auto max = static_cast<std::size_t>(name_max);
  // One component too long; one that fits, but not with ".partial-PID" or ".failed".
  for (const std::size_t length : {max + 1, max, max - 6}) {
    const std::string name = (root_ / std::string(length, 'a')).string();
    EXPECT_NE(OutputDirectory::check(name, false).find("too long"), std::string::npos) << length;
  }
  // A name that leaves room for every derived name passes.
  const std::string pid = std::to_string(getpid());
  const std::size_t fits =
      max - std::string(".").size() - std::string(".failed.replaced-").size() - pid.size();
  EXPECT_EQ(OutputDirectory::check((root_ / std::string(fits, 'a')).string(), false), "");
  EXPECT_NE(OutputDirectory::check((root_ / std::string(fits + 1, 'a')).string(), false), "");
  // A whole path too long, of short components.
  std::string deep = root_.string();
  while (deep.size() < PATH_MAX) deep += "/d";
  EXPECT_NE(OutputDirectory::check(deep, false).find("too long"), std::string::npos);
}

TEST_F(OutputDirectoryTest, ALeftoverTemporaryDirectoryIsNeitherReusedNorRemoved) {
  const fs::path out = root_ / "out";
  OutputDirectory output(out.string(), false);
  writeText(output.temporary() / "someone.txt", "not this process's");
  EXPECT_NE(OutputDirectory::check(out.string(), false).find("exists"), std::string::npos);
  EXPECT_THROW(output.begin(), std::runtime_error);
  EXPECT_EQ(output.fail("test"), fs::path());
  EXPECT_EQ(snapshot(output.temporary()), (Files{{"someone.txt", "not this process's"}}));
  EXPECT_FALSE(fs::exists(output.failedPath()));
}

// Entries that appear in DIR while the command runs: the command fails and DIR is untouched.
TEST_F(OutputDirectoryTest, CommitRefusesAnOutputThatGainedAForeignEntryDuringTheRun) {
  const fs::path out = root_ / "out";
  writeOutput(out, kOld);
  ASSERT_EQ(OutputDirectory::check(out.string(), true), "");
  OutputDirectory output(out.string(), true);
  const fs::path& temporary = output.begin();
  for (const auto& [name, text] : kNew) writeText(temporary / name, text);
  writeText(out / "added-meanwhile.txt", "mine");
  const Files before = snapshot(out);
  EXPECT_THROW(output.commit(), std::runtime_error);
  EXPECT_EQ(snapshot(out), before);
  // The new output is kept as a failure, DIR still untouched.
  EXPECT_EQ(output.fail("DIR changed"), output.failedPath());
  EXPECT_EQ(readText(output.failedPath() / "runs.csv"), "run\n1\n");
  EXPECT_EQ(snapshot(out), before);
}

TEST_F(OutputDirectoryTest, CommitWithoutForceRefusesAnOutputThatAppeared) {
  const fs::path out = root_ / "out";
  OutputDirectory output(out.string(), false);
  writeText(output.begin() / "log.csv", "new");
  fs::create_directories(out);  // even empty: without --force nothing is replaced
  EXPECT_THROW(output.commit(), std::runtime_error);
  EXPECT_TRUE(fs::is_empty(out));
}

// A failing run never replaces a DIR.failed that is not an earlier safetwist output.
TEST_F(OutputDirectoryTest, FailKeepsAUsersFailedDirectoryAndSaysWhereThePartialOutputIs) {
  const fs::path out = root_ / "out";
  const fs::path failed = root_ / "out.failed";
  for (const int variant : {0, 1, 2}) {
    fs::remove_all(failed);
    if (variant == 0) writeText(failed / "FAILED.txt", "the user's own notes");
    if (variant == 1) fs::create_directories(failed);  // empty: not ours either
    if (variant == 2) fs::create_directory_symlink(root_ / "mine", failed);
    const Files before = snapshot(failed);
    OutputDirectory output(out.string(), false);
    writeText(output.begin() / "log.csv", "partial");
    const fs::path kept = output.fail("diverged");
    EXPECT_EQ(kept, output.failedAsidePath()) << variant;
    EXPECT_EQ(readText(kept / "log.csv"), "partial");
    EXPECT_NE(readText(kept / OutputDirectory::kReasonFile).find("reason: diverged"),
              std::string::npos);
    EXPECT_EQ(snapshot(failed), before) << variant;
    EXPECT_NE(kept.filename().string().find(".failed"), std::string::npos);
    fs::remove_all(kept);
  }
  expectUserFilesIntact();
  EXPECT_FALSE(fs::exists(out));
}

TEST_F(OutputDirectoryTest, FailReplacesAnEarlierFailureOfItsOwn) {
  const fs::path out = root_ / "out";
  OutputDirectory first(out.string(), false);
  writeText(first.begin() / "old.csv", "first");
  ASSERT_EQ(first.fail("first"), first.failedPath());
  OutputDirectory second(out.string(), false);
  writeText(second.begin() / "log.csv", "second");
  EXPECT_EQ(second.fail("second"), second.failedPath());
  const Files failed = snapshot(second.failedPath());
  EXPECT_EQ(failed.count("old.csv"), 0U);
  EXPECT_EQ(failed.at("log.csv"), "second");
  EXPECT_EQ(failed.count(OutputDirectory::kManifestFile), 1U);
  // The failed directory is itself refused as a DIR.failed once the user adds to it.
  writeText(second.failedPath() / "analysis.txt", "mine");
  OutputDirectory third(out.string(), false);
  writeText(third.begin() / "log.csv", "third");
  EXPECT_EQ(third.fail("third"), third.failedAsidePath());
  EXPECT_EQ(readText(second.failedPath() / "analysis.txt"), "mine");
}

TEST_F(OutputDirectoryTest, WithoutExchangeTheOldOutputIsSetAsideThenRemoved) {
  const fs::path out = root_ / "out";
  writeOutput(out, kOld);
  OutputDirectory output(out.string(), true);
  output.setTestHooks({nullptr, true});
  const fs::path& temporary = output.begin();
  for (const auto& [name, text] : kNew) writeText(temporary / name, text);
  output.commit();
  EXPECT_EQ(snapshot(out), committed(root_ / "scratch", kNew));
  EXPECT_FALSE(fs::exists(output.asidePath()));
  EXPECT_FALSE(fs::exists(output.temporary()));
}

// ---- kill injection ---------------------------------------------------------------------

enum class Operation { kCommit, kFail };

/// In a child process: writes `kNew` and commits it over DIR (or fails it over DIR.failed),
/// raising `signal` at the `stop_at`-th step (never if 0). Returns the wait status.
int runChild(const fs::path& out, Operation operation, bool exchange_unsupported, int stop_at,
             int signal) {
  const pid_t pid = fork();
  if (pid == 0) {
    int steps = 0;
    OutputDirectory output(out.string(), true);
    output.setTestHooks({[&](const char*) {
                           if (++steps == stop_at) raise(signal);
                         },
                         exchange_unsupported});
    try {
      const fs::path& temporary = output.begin();
      for (const auto& [name, text] : kNew) writeText(temporary / name, text);
      if (operation == Operation::kCommit) {
        output.commit();
      } else if (output.fail("stopped") != output.failedPath()) {
        _exit(3);
      }
    } catch (...) {
      _exit(4);
    }
    _exit(0);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  return status;
}

/// The number of steps one uninterrupted operation takes (counted in this process).
int countSteps(const fs::path& out, Operation operation, bool exchange_unsupported) {
  int steps = 0;
  OutputDirectory output(out.string(), true);
  output.setTestHooks({[&](const char*) { ++steps; }, exchange_unsupported});
  const fs::path& temporary = output.begin();
  for (const auto& [name, text] : kNew) writeText(temporary / name, text);
  if (operation == Operation::kCommit) {
    output.commit();
  } else {
    output.fail("stopped");
  }
  return steps;
}

/// The old output (DIR, and an earlier DIR.failed) as a command of the parent writes them.
void writeOldOutputs(const fs::path& out) {
  writeOutput(out, kOld);
  OutputDirectory failed(out.string(), false);
  const fs::path& temporary = failed.begin();
  for (const auto& [name, text] : kOld) writeText(temporary / name, text);
  ASSERT_EQ(failed.fail("earlier"), failed.failedPath());
}

TEST_F(OutputDirectoryTest, AKilledReplacementLeavesTheOldOrTheNewOutputComplete) {
  const fs::path out = root_ / "out";
  const fs::path failed = root_ / "out.failed";
  for (const Operation operation : {Operation::kCommit, Operation::kFail}) {
    for (const bool exchange_unsupported : {false, true}) {
      // The expected states: old and new, measured from uninterrupted runs.
      const fs::path target = operation == Operation::kCommit ? out : failed;
      writeOldOutputs(out);
      const Files old_out = snapshot(out), old_target = snapshot(target);
      const int steps = countSteps(out, operation, exchange_unsupported);
      const Files new_target = snapshot(target);
      ASSERT_NE(old_target, new_target);
      ASSERT_GE(steps, 5);
      fs::remove_all(out);
      fs::remove_all(failed);
      for (int k = 1; k <= steps + 1; ++k) {  // steps + 1: never stopped
        for (const int signal : {SIGKILL, SIGTERM}) {
          SCOPED_TRACE(testing::Message()
                       << (operation == Operation::kCommit ? "commit" : "fail")
                       << (exchange_unsupported ? " without exchange" : "") << ", stopped at step "
                       << k << " of " << steps << " by signal " << signal);
          writeOldOutputs(out);
          const int status = runChild(out, operation, exchange_unsupported, k, signal);
          if (k <= steps) {
            ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == signal) << status;
          } else {
            ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << status;
          }
          // The target is the complete old or the complete new output; without exchange it
          // may be absent between the two renames, both complete under their hidden names.
          const Files now = snapshot(target);
          std::vector<Files> hidden;
          for (const auto& entry : fs::directory_iterator(root_)) {
            const std::string name = entry.path().filename().string();
            if (name == "out" || name == "out.failed" || name == "precious.txt" || name == "mine") {
              continue;
            }
            // Anything else is a leftover whose name says it is not a finished output.
            EXPECT_TRUE(name.rfind(".out.", 0) == 0 &&
                        (name.find(".partial-") != std::string::npos ||
                         name.find(".replaced-") != std::string::npos))
                << name;
            hidden.push_back(snapshot(entry.path()));
          }
          if (now.empty() && exchange_unsupported) {
            EXPECT_NE(std::find(hidden.begin(), hidden.end(), old_target), hidden.end());
            EXPECT_NE(std::find(hidden.begin(), hidden.end(), new_target), hidden.end());
          } else {
            EXPECT_TRUE(now == old_target || now == new_target);
          }
          if (k > steps) {
            EXPECT_EQ(now, new_target);
            EXPECT_TRUE(hidden.empty());
          }
          if (operation == Operation::kFail) {
            EXPECT_EQ(snapshot(out), old_out);
          }
          expectUserFilesIntact();
          // Clean up for the next case, leftovers included.
          for (const auto& entry : fs::directory_iterator(root_)) {
            const std::string name = entry.path().filename().string();
            if (name != "precious.txt" && name != "mine") fs::remove_all(entry.path());
          }
        }
      }
    }
  }
}

}  // namespace
}  // namespace safetwist::cli
