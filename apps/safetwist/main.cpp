// safetwist: the command-line program. Parse arguments, load, run, write; nothing else.
//
//   safetwist run SCENARIO.yaml --out DIR [--set KEY=VALUE]... [--no-figures]
//   safetwist compare SCENARIO.yaml --out DIR [--methods A+B,...] [--set KEY=VALUE]...
//                     [--logs] [--no-figures]
//   safetwist sweep SCENARIO.yaml --runs N --out DIR [--seed S] [--jobs J] [--shard K/M]
//                   [--set KEY=VALUE]... [--no-figures]
//   safetwist merge DIR1 DIR2 ... --out DIR [--no-figures]
//   safetwist margin SCENARIO.yaml --runs N --out DIR [--seed S] [--jobs J] [--low A]
//                    [--high B] [--steps K] [--set KEY=VALUE]...
//   safetwist check SCENARIO.yaml [--set KEY=VALUE]...
//   safetwist robot FILE [--type TYPE] [--scenario]
//
// Every command that writes takes --force to replace an existing DIR, which it does only if
// DIR is empty or an earlier safetwist output (its .safetwist-manifest lists everything in
// it), in one atomic exchange; the working directory, $HOME, / and any directory holding a
// file the command reads are never an output (output_directory.hpp, docs/scenario.md).
//
// Exit status: 0 success; 1 the run failed (non-finite state, a write failed, figures could
// not be drawn): the partial output is then in DIR.failed with the reason in FAILED.txt, or
// in DIR.failed-PID if DIR.failed is not an earlier safetwist output (figures: DIR is
// complete but for them); 2 bad input (a scenario or argument error), in which case nothing
// is written.

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "safetwist/scenario/comparison.hpp"
#include "safetwist/scenario/margin.hpp"
#include "safetwist/scenario/robot_report.hpp"
#include "safetwist/scenario/run_summary.hpp"
#include "safetwist/scenario/scenario.hpp"
#include "safetwist/scenario/schema_reference.hpp"
#include "safetwist/scenario/sweep.hpp"
#include "safetwist/sim/csv_number.hpp"
#include "safetwist/sim/metrics.hpp"
#include "safetwist/version.hpp"

#include "output_directory.hpp"

namespace fs = std::filesystem;
using safetwist::Status;
using safetwist::cli::OutputDirectory;

namespace {

constexpr int kExitRunFailed = 1;
constexpr int kExitBadInput = 2;

/// Every error the program reports: "safetwist: error: MESSAGE" on stderr.
void printError(const std::string& message) {
  std::cerr << "safetwist: error: " << message << "\n";
}

/// What the plant does with the robot file's own actuators ("safetwist: note: ..." on
/// stderr, once per command), when it steps itself and the file declares some.
void printPlantNotice(const safetwist::scenario::Scenario& scenario, bool quiet) {
  const std::string notice = safetwist::scenario::fileActuatorsNotice(scenario);
  if (!quiet && !notice.empty()) std::cerr << "safetwist: note: " << notice << "\n";
}

/// --seed: digits only, below 2^64 (CLI11 would otherwise wrap -1 to 2^64 - 1).
const CLI::Validator kSeedValidator(
    [](std::string& text) -> std::string {
      if (text.empty() || text.find_first_not_of("0123456789") != std::string::npos) {
        return "expected a whole number >= 0, got '" + text + "'";
      }
      try {
        (void)std::stoull(text);
      } catch (const std::out_of_range&) {
        return "expected a whole number below 2^64, got '" + text + "'";
      }
      return "";
    },
    "UINT");

/// --runs and --jobs: digits only, from 1 to `max` (CLI11 alone says "Could not convert" for
/// "1e26" and lets 2^63 through to a sweep that allocates until it is killed).
CLI::Validator countValidator(long max, const std::string& why) {
  return CLI::Validator(
      [max, why](std::string& text) -> std::string {
        std::string expected = "expected a whole number from 1 to " + std::to_string(max) + why +
                               ", got '" + text + "'";
        if (text.empty() || text.size() > 18 ||
            text.find_first_not_of("0123456789") != std::string::npos) {
          return expected;
        }
        const long value = std::stol(text);
        return value >= 1 && value <= max ? "" : expected;
      },
      "1.." + std::to_string(max));
}
const CLI::Validator kRunsValidator =
    countValidator(safetwist::scenario::kMaxSweepRuns, " (more: shards, or several seeds)");
CLI::Validator jobsValidator() {
  const int max = safetwist::scenario::maxSweepJobs();
  return countValidator(max, " (4 x the " + std::to_string(max / 4) + " hardware threads)");
}

/// The directory holding the Python package `safetwist` whose safetwist.plot draws the
/// figures: $SAFETWIST_SCRIPTS_DIR, else the source tree's python/, else the installed copy.
std::string figuresPackageDir() {
  if (const char* env = std::getenv("SAFETWIST_SCRIPTS_DIR")) return env;
  const fs::path source = fs::path(SAFETWIST_SCRIPTS_SOURCE);
  if (fs::exists(source / "safetwist" / "plot.py")) return source.string();
  return SAFETWIST_SCRIPTS_INSTALLED;
}

/// Debian's python3 has numpy and matplotlib; a python3 earlier on PATH may not.
std::string python() {
  if (const char* env = std::getenv("SAFETWIST_PYTHON")) return env;
  if (fs::exists("/usr/bin/python3")) return "/usr/bin/python3";
  return "python3";
}

/// Runs args[0] (found on PATH) with args and the environment plus `extra_environment`
/// ("NAME=value" entries, which replace those of the same name); its exit status, or -1.
int runProcess(const std::vector<std::string>& args,
               const std::vector<std::string>& extra_environment = {}) {
  std::vector<char*> argv;
  argv.reserve(args.size() + 1);
  // NOLINTNEXTLINE(cppcoreguidelines-pro-type-const-cast): posix_spawnp does not write argv
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  std::vector<char*> envp;
  for (char** e = environ; *e != nullptr; ++e) {
    const std::string entry(*e);
    const bool replaced = std::any_of(extra_environment.begin(), extra_environment.end(),
                                      [&](const std::string& extra) {
                                        const auto name = extra.substr(0, extra.find('=') + 1);
                                        return entry.rfind(name, 0) == 0;
                                      });
    if (!replaced) envp.push_back(*e);
  }
  // NOLINTNEXTLINE(cppcoreguidelines-pro-type-const-cast): posix_spawnp does not write envp
  for (const auto& e : extra_environment) envp.push_back(const_cast<char*>(e.c_str()));
  envp.push_back(nullptr);
  pid_t pid = 0;
  if (posix_spawnp(&pid, argv[0], nullptr, nullptr, argv.data(), envp.data()) != 0) return -1;
  int status = 0;
  if (waitpid(pid, &status, 0) < 0) return -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

void writeFile(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  out.flush();
  if (!out) throw std::runtime_error("failed writing " + path.string());
}

/// Checks --out (and --force) before anything runs; prints the usage error and returns false
/// if DIR may not be written. `inputs`: what the command reads, which DIR may not hold.
bool validOutput(const std::string& out_dir, bool force,
                 const std::vector<std::string>& inputs = {}) {
  const std::string problem = OutputDirectory::check(out_dir, force, inputs);
  if (problem.empty()) return true;
  printError(problem);
  return false;
}

/// The files a scenario read (itself, its models and CSV files): never inside an output.
std::vector<std::string> inputsOf(const safetwist::scenario::Scenario& scenario) {
  std::vector<std::string> inputs = scenario.input_files;
  inputs.push_back(scenario.source_path);
  return inputs;
}

/// Draws the figures of the output directory `dir` into `figures` with
/// `python3 -m safetwist.plot DIR FIGURES` (the package from figuresPackageDir() first on
/// PYTHONPATH); on failure, warns that the other outputs (`complete`) are complete and
/// returns false.
bool drawFigures(const fs::path& dir, const fs::path& figures, const char* complete) {
  const std::string package_dir = figuresPackageDir();
  std::string python_path = "PYTHONPATH=" + package_dir;
  if (const char* existing = std::getenv("PYTHONPATH"); existing != nullptr && *existing) {
    python_path += std::string(":") + existing;
  }
  // -P: the working directory is not put first on sys.path, so a directory there named
  // safetwist cannot stand in for the package.
  const std::vector<std::string> args = {python(),         "-P",         "-m",
                                         "safetwist.plot", dir.string(), figures.string()};
  if (runProcess(args, {python_path}) == 0) return true;
  std::cerr << "safetwist: warning: the figures failed (" << python() << " -m safetwist.plot, from "
            << package_dir << "); " << complete << " are complete\n";
  return false;
}

/// A command that could not finish: its partial output moves to DIR.failed, with the reason
/// in DIR.failed/FAILED.txt, and DIR is left as it was.
int failOutput(OutputDirectory& output, const std::string& reason) {
  printError(reason);
  const fs::path kept = output.fail(reason);
  if (!kept.empty()) {
    std::cerr << "safetwist: the partial output is in " << kept.string() << "/ (reason in "
              << OutputDirectory::kReasonFile << "); " << output.path().string()
              << " was not written\n";
  }
  if (!kept.empty() && kept != output.failedPath()) {
    std::cerr << "safetwist: " << output.failedPath().string()
              << " is not an earlier safetwist output; it was left as it was\n";
  }
  return kExitRunFailed;
}

/// Runs a command's write phase `write` (output.begin() ... output.commit(); true if it
/// committed) and returns what it returns. Bad input found only then (a ConfigError, e.g. a
/// model drawn by a sweep) removes the temporary directory and goes on to main (exit 2,
/// nothing written); any other exception moves the partial output to DIR.failed: false, with
/// exit_code = 1.
template <class Write>
bool writeOrFail(OutputDirectory& output, int& exit_code, Write&& write) {
  try {
    return write();
  } catch (const safetwist::ConfigError&) {
    output.discard();
    throw;
  } catch (const std::exception& e) {
    exit_code = failOutput(output, e.what());
    return false;
  }
}

int commandRun(const std::string& scenario_path, const std::string& out_dir, bool force,
               const std::vector<std::string>& overrides, bool figures, bool quiet) {
  // 1. Load and validate everything before anything is written (a ConfigError goes to
  // main: exit 2).
  const safetwist::scenario::Scenario scenario =
      safetwist::scenario::loadScenario(scenario_path, overrides);
  const std::unique_ptr<safetwist::sim::Simulator> simulator = scenario.makeSimulator();
  const std::vector<std::string> inputs = inputsOf(scenario);
  if (!validOutput(out_dir, force, inputs)) return kExitBadInput;
  OutputDirectory output(out_dir, force, inputs);
  printPlantNotice(scenario, quiet);

  // 2. Run.
  const Status status = simulator->run();
  const auto& log = simulator->log();
  const double stopped_at = simulator->stoppedAt();
  std::string stop_reason;  // empty: the run finished
  if (status != Status::kOk) {
    // "the simulation stopped at t = 12.345 s (tick 12345): the controller (...) returned
    // non_finite_output: ..." (Simulator::stopReason(), sim::describe())
    stop_reason = "the simulation " + simulator->stopDescription();
  }
  const safetwist::sim::Metrics metrics =
      safetwist::sim::computeMetrics(log, simulator->constraints(), simulator->controlPeriod());

  // 3. Write into a temporary directory beside DIR, then move it into place; a run that
  // stopped early goes to DIR.failed instead, with the log up to the stop.
  int exit_code = 0;
  const bool written = writeOrFail(output, exit_code, [&] {
    const fs::path& temporary = output.begin();
    log.writeCsv((temporary / "log.csv").string());
    safetwist::scenario::writeTaskSpaceCsv(scenario, log, (temporary / "task_space.csv").string());
    writeFile(temporary / "summary.json",
              safetwist::scenario::summaryJson(scenario, metrics, status, stopped_at,
                                               simulator->stopDescription(),
                                               simulator->engineWarnings(), &log));
    if (!stop_reason.empty()) {
      exit_code = failOutput(output, stop_reason);
      return false;
    }
    if (figures) {
      fs::create_directories(temporary / "figures");
      if (!drawFigures(temporary, temporary / "figures", "log.csv and summary.json")) {
        exit_code = kExitRunFailed;
      }
    }
    output.commit();
    return true;
  });
  if (!written) return exit_code;
  if (!quiet) {
    std::cout << safetwist::scenario::summaryText(scenario, metrics, status)
              << "  output                 " << output.path().string() << "/\n";
  }
  return exit_code;
}

/// trace.csv of one compared method: t, the worst hard-constraint value max_i phi_i(q) and
/// of the desired trajectory max_i phi_i(q_d), ||q - q_r||, tau1..taun (6 significant
/// digits: for the overlay figures; log.csv has every column in full precision).
void writeTrace(const fs::path& path, const safetwist::sim::SimulationLog& log,
                const safetwist::safety::LinearConstraintSet& constraints) {
  const int n = log.dof(), r = log.constraintCount();
  std::ofstream out(path, std::ios::binary);
  out << "t,phi_max,phi_desired_max,error_norm";
  for (int j = 1; j <= n; ++j) out << ",tau" << j;
  out << "\n";
  const int r_linear = constraints.size();  // the log's phi may add measured barriers
  safetwist::Vector qd(n), phi_d(r_linear);
  char buffer[64];
  std::string line;
  for (long k = 0; k < log.rows(); ++k) {
    double phi = r > 0 ? -1e300 : 0.0, error = 0.0;
    for (int i = 0; i < r; ++i) phi = std::max(phi, log.at(k, log.phi() + i));
    for (int j = 0; j < n; ++j) {
      qd[j] = log.at(k, log.qd() + j);
      error += log.at(k, log.error() + j) * log.at(k, log.error() + j);
    }
    constraints.hardValues(qd, phi_d);
    std::snprintf(buffer, sizeof(buffer), "%.6g,%.6g,%.6g,%.6g", log.at(k, log.time()), phi,
                  r_linear > 0 ? phi_d.maxCoeff() : 0.0, std::sqrt(error));
    line = buffer;
    for (int j = 0; j < n; ++j) {
      std::snprintf(buffer, sizeof(buffer), ",%.6g", log.at(k, log.tau() + j));
      line += buffer;
    }
    line += '\n';
    out << line;
  }
  out.flush();
  if (!out) throw std::runtime_error("failed writing " + path.string());
}

/// comparison.csv, comparison.md and (if asked) the overlay figures; false if the figure
/// script failed.
bool writeComparison(const fs::path& temporary, const std::string& csv, const std::string& md,
                     bool figures) {
  writeFile(temporary / "comparison.csv", csv);
  writeFile(temporary / "comparison.md", md);
  if (!figures) return true;
  fs::create_directories(temporary / "figures");
  return drawFigures(temporary, temporary / "figures", "the tables");
}

/// Forward declaration: a sweep's outputs (defined with the sweep command below).
int writeSweep(const fs::path& temporary, const safetwist::scenario::SweepIdentity& id,
               const std::string& runs_csv, bool figures);

/// `compare --runs N`: every method over the same N runs of a sweep.
int compareOverSweep(const std::vector<std::pair<safetwist::scenario::ComparisonMethod,
                                                 safetwist::scenario::Scenario>>& prepared,
                     const safetwist::scenario::Scenario& base, OutputDirectory& output,
                     const safetwist::scenario::SweepOptions& options, bool figures, bool quiet) {
  namespace sc = safetwist::scenario;
  std::vector<sc::ComparisonSweepRow> rows;
  // Every method's bounds and identity (its resolved scenario and input files) before any run.
  std::vector<sc::SweepIdentity> ids;
  for (const auto& [method, scenario] : prepared) {
    sc::checkSweepOptions(options, scenario);
    ids.push_back(sc::sweepIdentity(scenario, options));
  }
  int exit_code = 0;
  const bool written = writeOrFail(output, exit_code, [&] {
    const fs::path& temporary = output.begin();
    for (std::size_t k = 0; k < prepared.size(); ++k) {
      const auto& [method, scenario] = prepared[k];
      sc::ComparisonSweepRow row{method.name, scenario.controller.type(), scenario.safety.method(),
                                 sc::runSweep(scenario, options)};
      const fs::path dir = temporary / "methods" / method.name;
      fs::create_directories(dir);
      writeSweep(dir, ids[k], sc::runsCsv(row.runs), false);
      if (!quiet) std::cerr << "  " << method.name << ": " << options.runs << " runs\n";
      rows.push_back(std::move(row));
    }
    if (!writeComparison(temporary, sc::comparisonSweepCsv(rows),
                         sc::comparisonSweepMarkdown(rows, base, options.seed), figures)) {
      exit_code = kExitRunFailed;
    }
    output.commit();
    return true;
  });
  if (!written) return exit_code;
  if (!quiet) {
    std::cout << sc::comparisonSweepMarkdown(rows, base, options.seed)
              << "  output: " << output.path().string() << "/\n";
  }
  return exit_code;
}

int commandCompare(const std::string& scenario_path, const std::string& out_dir, bool force,
                   const std::string& method_list, const std::vector<std::string>& overrides,
                   bool logs, bool figures, bool quiet,
                   const safetwist::scenario::SweepOptions& sweep) {
  namespace sc = safetwist::scenario;
  // 1. Load and validate every method before anything runs or is written.
  const sc::Scenario base = sc::loadScenario(scenario_path, overrides);
  std::vector<std::string> names;
  std::stringstream in(method_list);
  for (std::string name; std::getline(in, name, ',');) names.push_back(name);
  const std::vector<std::pair<sc::ComparisonMethod, sc::Scenario>> prepared = sc::prepareComparison(
      base,
      [&](const std::vector<std::string>& all) { return sc::loadScenario(scenario_path, all); },
      overrides, names);
  sc::checkSweepOptions(sweep);
  std::vector<std::string> inputs = inputsOf(base);
  for (const auto& [method, scenario] : prepared) {
    for (const std::string& file : inputsOf(scenario)) inputs.push_back(file);
  }
  if (!validOutput(out_dir, force, inputs)) return kExitBadInput;
  OutputDirectory output(out_dir, force, inputs);
  printPlantNotice(base, quiet);
  if (sweep.runs > 1) return compareOverSweep(prepared, base, output, sweep, figures, quiet);

  // 2. Run each method, writing its outputs into the temporary directory as it finishes.
  std::vector<sc::ComparisonRow> rows;
  int exit_code = 0;
  const bool written = writeOrFail(output, exit_code, [&] {
    const fs::path& temporary = output.begin();
    for (auto& [method, scenario] : prepared) {
      std::unique_ptr<safetwist::sim::Simulator> simulator;
      sc::ComparisonRow row = sc::runComparisonMethod(method, scenario, simulator);
      const Status status = row.status;
      const auto& log = simulator->log();
      if (status != Status::kOk) {
        std::cerr << "safetwist: method '" << row.method << "' " << simulator->stopDescription()
                  << "\n";
        exit_code = kExitRunFailed;
      }
      const fs::path dir = temporary / "methods" / row.method;
      fs::create_directories(dir);
      writeFile(dir / "summary.json",
                sc::summaryJson(scenario, row.metrics, status, row.stopped_at,
                                simulator->stopDescription(), simulator->engineWarnings(), &log));
      writeTrace(dir / "trace.csv", log, simulator->constraints());
      if (logs) log.writeCsv((dir / "log.csv").string());
      // The pieces' and moving obstacles' paths (the 3-D figures); nothing without barriers.
      sc::writeTaskSpaceCsv(scenario, log, (dir / "task_space.csv").string());
      if (!quiet) {
        std::cerr << "  " << row.method << ": max constraint value "
                  << row.metrics.max_constraint_value << ", rms error "
                  << row.metrics.rms_safe_tracking_error << " rad\n";
      }
      rows.push_back(std::move(row));
    }
    if (!writeComparison(temporary, sc::comparisonCsv(rows), sc::comparisonMarkdown(rows, base),
                         figures)) {
      exit_code = kExitRunFailed;
    }
    output.commit();
    return true;
  });
  if (!written) return exit_code;
  if (!quiet) {
    std::cout << sc::comparisonMarkdown(rows, base) << "  output: " << output.path().string()
              << "/\n";
  }
  return exit_code;
}

/// Reads a whole regular file of at most `limit` bytes (for merge); throws ConfigError naming
/// it (a FIFO or a device would hang or never end).
std::string readFile(const fs::path& path, std::uintmax_t limit) {
  std::error_code error;
  const fs::file_status status = fs::status(path, error);
  if (error || !fs::exists(status)) {
    throw safetwist::ConfigError(path.string() +
                                 ": cannot read (no such file: not a sweep output?)");
  }
  if (!fs::is_regular_file(status)) {
    throw safetwist::ConfigError(path.string() + ": expected a regular file (a sweep's output)");
  }
  const std::uintmax_t size = fs::file_size(path, error);
  if (error || size > limit) {
    throw safetwist::ConfigError(path.string() + ": larger than the " + std::to_string(limit) +
                                 " bytes a sweep's file may have");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw safetwist::ConfigError(path.string() + ": cannot read (not a sweep output?)");
  std::stringstream text;
  text << in.rdbuf();
  if (in.bad()) throw safetwist::ConfigError(path.string() + ": cannot read (a read failed)");
  return text.str();
}

/// Writes a sweep's runs.csv, summary.json, sweep.txt and figures into `temporary`.
int writeSweep(const fs::path& temporary, const safetwist::scenario::SweepIdentity& id,
               const std::string& runs_csv, bool figures) {
  namespace sc = safetwist::scenario;
  const sc::RunsTable table = sc::parseRunsCsv(runs_csv, "runs.csv");
  writeFile(temporary / "runs.csv", runs_csv);
  writeFile(temporary / "summary.json", sc::sweepSummaryJson(id, table));
  writeFile(temporary / "sweep.txt", sc::identityText(id));
  if (figures) {
    fs::create_directories(temporary / "figures");
    if (!drawFigures(temporary, temporary / "figures", "runs.csv and summary.json")) {
      return kExitRunFailed;
    }
  }
  return 0;
}

/// "K/M" -> (K, M); false if malformed.
bool parseShard(const std::string& text, int& index, int& count) {
  const auto slash = text.find('/');
  if (slash == std::string::npos) return false;
  try {
    std::size_t used = 0;
    index = std::stoi(text.substr(0, slash), &used);
    if (used != slash) return false;
    count = std::stoi(text.substr(slash + 1), &used);
    return used == text.size() - slash - 1;
  } catch (const std::exception&) {
    return false;
  }
}

int commandSweep(const std::string& scenario_path, const std::string& out_dir, bool force,
                 const std::vector<std::string>& overrides, long runs, std::uint64_t seed, int jobs,
                 const std::string& shard, bool figures, bool quiet) {
  namespace sc = safetwist::scenario;
  sc::SweepOptions options;
  options.runs = runs;
  options.seed = seed;
  options.jobs = jobs;
  if (!shard.empty() && !parseShard(shard, options.shard_index, options.shard_count)) {
    printError("--shard: expected K/M (e.g. 3/8), got '" + shard + "'");
    return kExitBadInput;
  }
  sc::checkSweepOptions(options);
  const sc::Scenario scenario = sc::loadScenario(scenario_path, overrides);
  sc::checkSweepOptions(options, scenario);  // runs x ticks, before any run
  const sc::SweepIdentity id = sc::sweepIdentity(scenario, options);
  const std::vector<std::string> inputs = inputsOf(scenario);
  if (!validOutput(out_dir, force, inputs)) return kExitBadInput;
  OutputDirectory output(out_dir, force, inputs);
  printPlantNotice(scenario, quiet);
  if (!quiet && isatty(STDERR_FILENO)) {
    options.progress = [](long done, long total) {
      const int width = 40;
      const int filled = static_cast<int>(width * done / std::max(total, 1L));
      std::cerr << "\r  [" << std::string(filled, '#') << std::string(width - filled, '.') << "] "
                << done << "/" << total << (done == total ? "\n" : "") << std::flush;
    };
  }
  // A ConfigError (a drawn model that is invalid) is bad input: main, exit 2.
  const std::vector<sc::SweepRun> results = sc::runSweep(scenario, options);
  int exit_code = 0;
  const bool written = writeOrFail(output, exit_code, [&] {
    exit_code = writeSweep(output.begin(), id, sc::runsCsv(results), figures);
    output.commit();
    return true;
  });
  if (!written) return exit_code;
  if (!quiet) {
    long held = 0;
    for (const auto& r : results) held += r.metrics.max_constraint_value <= 0.0;
    std::cout << "sweep " << scenario.name << ": " << results.size() << " runs (shard "
              << options.shard_index << "/" << options.shard_count << " of " << runs
              << "), hard constraints held in " << held << "\n  output " << output.path().string()
              << "/\n";
  }
  return exit_code;
}

/// The largest sweep.txt and runs.csv merge reads: a sweep.txt is a few lines per input
/// file; a runs.csv of kMaxSweepRuns runs is some hundred bytes per run.
constexpr std::uintmax_t kMaxIdentityBytes = std::uintmax_t{1} << 20;
constexpr std::uintmax_t kMaxRunsCsvBytes = std::uintmax_t{1} << 30;

int commandMerge(const std::vector<std::string>& inputs, const std::string& out_dir, bool force,
                 bool figures, bool quiet) {
  namespace sc = safetwist::scenario;
  if (!validOutput(out_dir, force, inputs)) return kExitBadInput;
  OutputDirectory output(out_dir, force, inputs);
  std::vector<sc::SweepIdentity> ids;
  std::vector<sc::RunsTable> tables;
  for (const std::string& dir : inputs) {
    const fs::path identity = fs::path(dir) / "sweep.txt", runs = fs::path(dir) / "runs.csv";
    ids.push_back(sc::parseIdentity(readFile(identity, kMaxIdentityBytes), identity.string()));
    tables.push_back(sc::parseRunsCsv(readFile(runs, kMaxRunsCsvBytes), runs.string()));
  }
  sc::SweepIdentity merged;
  const sc::RunsTable table = sc::mergeShards(ids, tables, merged, inputs);
  int exit_code = 0;
  const bool written = writeOrFail(output, exit_code, [&] {
    exit_code = writeSweep(output.begin(), merged, table.text(), figures);
    output.commit();
    return true;
  });
  if (!written) return exit_code;
  if (!quiet) {
    std::cout << "merged " << inputs.size() << " shards: " << table.rows.size() << " runs\n"
              << "  output " << output.path().string() << "/\n";
  }
  return exit_code;
}

int commandMargin(const std::string& scenario_path, const std::string& out_dir, bool force,
                  const std::vector<std::string>& overrides,
                  const safetwist::scenario::MarginOptions& options, bool quiet) {
  namespace sc = safetwist::scenario;
  sc::checkSweepOptions(options.sweep);
  const sc::Scenario scenario = sc::loadScenario(scenario_path, overrides);
  sc::checkSweepOptions(options.sweep, scenario);
  if (!validOutput(out_dir, force, inputsOf(scenario))) return kExitBadInput;
  printPlantNotice(scenario, quiet);
  const sc::MarginResult result = sc::findMargin(scenario, options);
  OutputDirectory output(out_dir, force, inputsOf(scenario));
  int exit_code = 0;
  const bool written = writeOrFail(output, exit_code, [&] {
    const fs::path& temporary = output.begin();
    writeFile(temporary / "margin.csv", sc::marginCsv(result));
    writeFile(temporary / "summary.json", sc::marginSummaryJson(scenario, options, result));
    for (std::size_t k = 0; k < result.steps.size(); ++k) {
      std::string delta;
      safetwist::sim::appendShortestDouble(delta, result.steps[k].delta);
      const fs::path dir = temporary / "steps" / (std::to_string(k + 1) + "-delta-" + delta);
      fs::create_directories(dir);
      writeFile(dir / "runs.csv", sc::runsCsv(result.steps[k].runs));
    }
    output.commit();
    return true;
  });
  if (!written) return exit_code;
  if (!quiet) {
    std::cout << "margin " << scenario.name << " (" << scenario.safety.method() << ", "
              << options.sweep.runs << " runs per delta): ";
    if (result.delta) {
      std::cout << "delta = " << *result.delta << " kept the hard constraints in every run";
      if (result.failed_below) std::cout << " (" << *result.failed_below << " did not)";
      std::cout << "; 95 % upper bound on the violation probability per run "
                << result.violation_probability_upper_95 << "\n";
    } else {
      std::cout << "no delta up to --high " << options.high << " kept every run\n";
    }
    std::cout << "  output " << output.path().string() << "/\n";
  }
  return 0;
}

int commandCheck(const std::string& scenario_path, const std::vector<std::string>& overrides) {
  const auto scenario = safetwist::scenario::loadScenario(scenario_path, overrides);
  auto simulator = scenario.makeSimulator();
  // The compare block as `compare` would use it: each listed method and named block.
  safetwist::scenario::validateComparison(
      scenario,
      [&](const std::vector<std::string>& all) {
        return safetwist::scenario::loadScenario(scenario_path, all);
      },
      overrides);
  printPlantNotice(scenario, false);
  std::cout << scenario_path << ": ok (" << scenario.name << ", " << scenario.robot->dof()
            << " joints, " << simulator->tickCount() << " ticks)\n"
            << safetwist::scenario::modelLimitsText(scenario)
            << safetwist::scenario::taskSpaceText(scenario);
  return 0;
}

/// `safetwist robot FILE`: what the file declares (joints and limits, bodies, sites,
/// actuators), or with --scenario a starting scenario for it, on stdout. A file that cannot
/// be read is a ConfigError (main: exit 2).
int commandRobot(const std::string& file, const std::string& type, bool scenario) {
  namespace sc = safetwist::scenario;
  const safetwist::model::ModelEntry& entry = sc::describingType(file, type);
  const safetwist::model::RobotDescription description = sc::describeRobot(file, entry);
  if (scenario) {
    safetwist::model::RobotDescription absolute = description;
    absolute.file = fs::absolute(file).lexically_normal().string();
    std::cout << sc::startingScenario(absolute, entry.name);
  } else {
    std::cout << sc::robotText(description, entry.name);
  }
  return 0;
}

/// `safetwist schema`: the reference of the registered entries (scenario/schema_reference.hpp)
/// of one section, or of every section, or a section's comparison presets, on stdout.
int commandSchema(const std::string& format, const std::string& kind, bool presets) {
  namespace sc = safetwist::scenario;
  try {
    if (presets) {
      std::cout << sc::markdownPresets(kind.empty() ? "controller" : kind);
    } else if (format == "json") {
      if (!kind.empty()) sc::markdownReference(kind);  // names an unknown kind
      std::cout << sc::jsonReference();
    } else if (!kind.empty()) {
      std::cout << sc::markdownReference(kind);
    } else {
      bool first = true;
      for (const std::string& k : sc::referenceKinds()) {
        std::cout << (first ? "" : "\n") << "## `" << k << "`\n\n" << sc::markdownReference(k);
        first = false;
      }
    }
    return 0;
  } catch (const safetwist::ConfigError& e) {
    std::cerr << "safetwist: error: " << e.what() << "\n";
    return kExitBadInput;
  }
}

}  // namespace

// Errors: each command returns its exit status, and whatever it throws reaches the catch
// blocks at the end of main, the one place that reports it: a ConfigError (bad input, also
// one found late, e.g. a model drawn by a sweep) exits 2, any other exception (out of memory,
// a filesystem error outside a command's write phase) exits 1, both with "safetwist: error:"
// and without aborting (tests/cli/promises_test.sh unexpected_exception_exits_1). Only an
// exception while the options below are declared, before the try (out of memory at start),
// would still end in std::terminate.
// NOLINTNEXTLINE(bugprone-exception-escape)
int main(int argc, char** argv) {
  CLI::App app{
      "safetwist: safe adaptive super-twisting tracking control of Euler-Lagrange "
      "systems"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("safetwist ") + safetwist::kVersion);

  std::string scenario_path, out_dir;
  std::vector<std::string> overrides;
  bool no_figures = false, quiet = false, force = false;

  CLI::App* run = app.add_subcommand("run",
                                     "Run a scenario and write log.csv, summary.json "
                                     "and figures/ to --out");
  run->add_option("scenario", scenario_path, "Scenario file (YAML)")->required();
  run->add_option("--out,-o", out_dir, "Output directory")->required();
  run->add_flag("--force", force, "Replace DIR if it exists (an earlier safetwist output)");
  run->add_option("--set", overrides,
                  "Override a scenario key: KEY=VALUE, e.g. "
                  "safety.method=none (repeatable)");
  run->add_flag("--no-figures", no_figures, "Do not draw the figures");
  run->add_flag("--quiet,-q", quiet, "No summary on stdout");

  std::string methods;
  bool logs = false;
  std::uint64_t seed = 0;
  int jobs = 1;
  CLI::App* compare =
      app.add_subcommand("compare",
                         "Run several methods (CONTROLLER+SAFETY) on one scenario and write "
                         "comparison.csv, comparison.md, figures/ and methods/<name>/ to --out");
  compare->add_option("scenario", scenario_path, "Scenario file (YAML)")->required();
  compare->add_option("--out,-o", out_dir, "Output directory")->required();
  compare->add_flag("--force", force, "Replace DIR if it exists (an earlier safetwist output)");
  compare->add_option("--methods,-m", methods,
                      "Comma-separated methods, e.g. adaptive_super_twisting+reference_shaping,"
                      "pd+cbf_qp (default: the scenario's compare.methods or the built-in list; "
                      "see docs/scenario.md)");
  compare->add_option("--set", overrides,
                      "Override a key of the base scenario: KEY=VALUE "
                      "(repeatable; applied before each method's changes)");
  compare->add_flag("--logs", logs, "Also write each method's full log.csv");
  long compare_runs = 1;
  compare
      ->add_option("--runs,-n", compare_runs,
                   "Compare over N runs of a sweep (the scenario's uncertainty block), the "
                   "same runs for every method")
      ->check(kRunsValidator);
  compare->add_option("--seed", seed, "Seed of the sweep (with --runs)")->check(kSeedValidator);
  compare->add_option("--jobs,-j", jobs, "Threads (with --runs)")->check(jobsValidator());
  compare->add_flag("--no-figures", no_figures, "Do not draw the figures");
  compare->add_flag("--quiet,-q", quiet, "No progress on stderr, no table on stdout");

  long runs = 0;
  std::string shard;
  CLI::App* sweep = app.add_subcommand(
      "sweep",
      "Run N episodes with random draws from the scenario's uncertainty block and "
      "write runs.csv, summary.json, sweep.txt and figures/ to --out");
  sweep->add_option("scenario", scenario_path, "Scenario file (YAML)")->required();
  sweep->add_option("--runs,-n", runs, "Number of runs N of the whole sweep")
      ->required()
      ->check(kRunsValidator);
  sweep->add_option("--out,-o", out_dir, "Output directory")->required();
  sweep->add_flag("--force", force, "Replace DIR if it exists (an earlier safetwist output)");
  sweep->add_option("--seed", seed, "Seed S of the sweep (run i uses a seed derived from S and i)")
      ->check(kSeedValidator);
  sweep->add_option("--jobs,-j", jobs, "Threads (the runs do not depend on it)")
      ->check(jobsValidator());
  sweep->add_option("--shard", shard, "K/M: run only shard K of M (runs i with i mod M = K-1)");
  sweep->add_option("--set", overrides, "Override a scenario key: KEY=VALUE (repeatable)");
  sweep->add_flag("--no-figures", no_figures, "Do not draw the figures");
  sweep->add_flag("--quiet,-q", quiet, "No progress bar, no summary");

  std::vector<std::string> shard_dirs;
  CLI::App* merge = app.add_subcommand(
      "merge", "Join the outputs of the shards of one sweep into what the unsharded sweep writes");
  merge->add_option("dirs", shard_dirs, "Shard output directories")->required();
  merge->add_option("--out,-o", out_dir, "Output directory")->required();
  merge->add_flag("--force", force, "Replace DIR if it exists (an earlier safetwist output)");
  merge->add_flag("--no-figures", no_figures, "Do not draw the figures");
  merge->add_flag("--quiet,-q", quiet, "No summary");

  safetwist::scenario::MarginOptions margin_options;
  CLI::App* margin = app.add_subcommand(
      "margin",
      "Find by bisection the smallest tolerance delta (on every constraint) for which "
      "all N runs of a sweep keep the hard constraints; writes margin.csv, "
      "summary.json and steps/");
  margin->add_option("scenario", scenario_path, "Scenario file (YAML)")->required();
  margin->add_option("--runs,-n", margin_options.sweep.runs, "Runs per tested delta")
      ->required()
      ->check(kRunsValidator);
  margin->add_option("--out,-o", out_dir, "Output directory")->required();
  margin->add_flag("--force", force, "Replace DIR if it exists (an earlier safetwist output)");
  margin->add_option("--seed", margin_options.sweep.seed, "Seed of the sweeps")
      ->check(kSeedValidator);
  margin->add_option("--jobs,-j", margin_options.sweep.jobs, "Threads")->check(jobsValidator());
  margin->add_option("--low", margin_options.low, "Lower end of the bracket of delta (default 0)");
  margin->add_option("--high", margin_options.high, "Upper end of the bracket (default 0.2)");
  margin->add_option("--steps", margin_options.steps, "Bisection steps (default 8)");
  margin->add_option("--set", overrides, "Override a scenario key: KEY=VALUE (repeatable)");
  margin->add_flag("--quiet,-q", quiet, "No summary");

  CLI::App* check = app.add_subcommand("check", "Validate a scenario file and exit");
  check->add_option("scenario", scenario_path, "Scenario file (YAML)")->required();
  check->add_option("--set", overrides, "Override a scenario key: KEY=VALUE (repeatable)");

  std::string robot_file, robot_type;
  bool robot_scenario = false;
  CLI::App* robot = app.add_subcommand(
      "robot",
      "Print what a robot file (MJCF, URDF) declares: joints with their ranges, velocity "
      "and effort limits, bodies and masses, sites, actuators; or a starting scenario");
  robot->add_option("file", robot_file, "Robot file (.xml: MJCF, .urdf: URDF)")->required();
  robot->add_option("--type", robot_type,
                    "The robot type that reads it (default by extension: mujoco)");
  robot->add_flag("--scenario", robot_scenario,
                  "Print a starting scenario for the file (YAML) instead");

  std::string schema_format = "markdown", schema_kind;
  bool schema_presets = false;
  CLI::App* schema = app.add_subcommand(
      "schema",
      "Print the reference of every registered tracking law, robot model, trajectory "
      "and safety stage (documentation, parameters, presets), as docs/scenario.md "
      "holds it");
  schema->add_option("kind", schema_kind,
                     "Only this section: controller, robot, trajectory or safety");
  schema->add_option("--format", schema_format, "markdown (default) or json")
      ->check(CLI::IsMember({"markdown", "json"}));
  schema->add_flag("--presets", schema_presets,
                   "The table of the section's presets of `compare` (Markdown)");

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return kExitBadInput;
  }
  // A run or a write that failed: the command reports it (exit 1, the partial output in
  // DIR.failed). Bad input and whatever else a command throws: the catch blocks below.
  try {
    if (*run) return commandRun(scenario_path, out_dir, force, overrides, !no_figures, quiet);
    if (*sweep) {
      return commandSweep(scenario_path, out_dir, force, overrides, runs, seed, jobs, shard,
                          !no_figures, quiet);
    }
    if (*schema) return commandSchema(schema_format, schema_kind, schema_presets);
    if (*robot) return commandRobot(robot_file, robot_type, robot_scenario);
    if (*merge) return commandMerge(shard_dirs, out_dir, force, !no_figures, quiet);
    if (*margin) {
      return commandMargin(scenario_path, out_dir, force, overrides, margin_options, quiet);
    }
    if (*compare) {
      safetwist::scenario::SweepOptions options;
      options.runs = compare_runs;
      options.seed = seed;
      options.jobs = jobs;
      return commandCompare(scenario_path, out_dir, force, methods, overrides, logs, !no_figures,
                            quiet, options);
    }
    return commandCheck(scenario_path, overrides);
  } catch (const safetwist::ConfigError& e) {  // bad input: nothing was written
    printError(e.what());
    return kExitBadInput;
  } catch (const std::exception& e) {
    printError(e.what());
    return kExitRunFailed;
  } catch (...) {
    printError("an unknown exception");
    return kExitRunFailed;
  }
}
