// safetwist: the command-line program. Parse arguments, load, run, write; nothing else.
//
//   safetwist run SCENARIO.yaml --out DIR [--set KEY=VALUE]... [--no-figures]
//   safetwist check SCENARIO.yaml [--set KEY=VALUE]...
//
// Exit status: 0 success; 1 the run failed (non-finite state, figures could not be drawn);
// 2 bad input (a scenario or argument error), in which case nothing is written.

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "safetwist/scenario/run_summary.hpp"
#include "safetwist/scenario/scenario.hpp"
#include "safetwist/sim/metrics.hpp"

extern char** environ;

namespace fs = std::filesystem;
using safetwist::Status;

namespace {

constexpr int kExitRunFailed = 1;
constexpr int kExitBadInput = 2;

/// The figure script: $SAFETWIST_FIGURES_SCRIPT, else the source tree's, else the installed.
std::string figuresScript() {
  if (const char* env = std::getenv("SAFETWIST_FIGURES_SCRIPT")) return env;
  if (fs::exists(SAFETWIST_FIGURES_SCRIPT_SOURCE)) return SAFETWIST_FIGURES_SCRIPT_SOURCE;
  return SAFETWIST_FIGURES_SCRIPT_INSTALLED;
}

/// Debian's python3 has numpy and matplotlib; a python3 earlier on PATH may not.
std::string python() {
  if (const char* env = std::getenv("SAFETWIST_PYTHON")) return env;
  if (fs::exists("/usr/bin/python3")) return "/usr/bin/python3";
  return "python3";
}

int runProcess(const std::vector<std::string>& args) {
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  pid_t pid = 0;
  if (posix_spawnp(&pid, argv[0], nullptr, nullptr, argv.data(), environ) != 0) return -1;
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

/// Moves the finished temporary directory to DIR. An existing DIR is replaced only if it
/// is a previous safetwist output (it holds summary.json) or empty.
void commitOutput(const fs::path& temporary, const fs::path& out) {
  if (fs::exists(out)) {
    if (!fs::is_directory(out) || (!fs::exists(out / "summary.json") && !fs::is_empty(out))) {
      throw std::runtime_error(out.string() +
                               " exists and is not a safetwist output directory; not replacing it");
    }
    fs::remove_all(out);
  }
  fs::rename(temporary, out);
}

int commandRun(const std::string& scenario_path, const std::string& out_dir,
               const std::vector<std::string>& overrides, bool figures, bool quiet) {
  // 1. Load and validate everything before anything is written.
  safetwist::scenario::Scenario scenario;
  std::unique_ptr<safetwist::sim::Simulator> simulator;
  try {
    scenario = safetwist::scenario::loadScenario(scenario_path, overrides);
    simulator = scenario.makeSimulator();
  } catch (const safetwist::ConfigError& e) {
    std::cerr << "safetwist: error: " << e.what() << "\n";
    return kExitBadInput;
  }
  const fs::path out = fs::path(out_dir).lexically_normal();
  if (out.empty() || out == "." || out == "/") {
    std::cerr << "safetwist: error: --out: refusing to write into '" << out_dir << "'\n";
    return kExitBadInput;
  }

  // 2. Run.
  const Status status = simulator->run();
  const auto& log = simulator->log();
  const double stopped_at = log.rows() > 0 ? log.at(log.rows() - 1, log.time()) : 0.0;
  if (status != Status::kOk) {
    std::cerr << "safetwist: the simulation stopped at t = " << stopped_at
              << " s: " << safetwist::toString(status) << "\n";
  }
  const safetwist::sim::Metrics metrics = safetwist::sim::computeMetrics(
      log, simulator->constraints(), simulator->controlPeriod());

  // 3. Write into a temporary directory beside DIR, then move it into place.
  const fs::path parent = out.has_parent_path() ? out.parent_path() : fs::path(".");
  const fs::path temporary =
      parent / ("." + out.filename().string() + ".partial-" + std::to_string(getpid()));
  int exit_code = status == Status::kOk ? 0 : kExitRunFailed;
  try {
    fs::create_directories(parent);
    fs::remove_all(temporary);
    fs::create_directories(temporary);
    log.writeCsv((temporary / "log.csv").string());
    writeFile(temporary / "summary.json",
              safetwist::scenario::summaryJson(scenario, metrics, status, stopped_at));
    if (figures) {
      fs::create_directories(temporary / "figures");
      const int rc = runProcess({python(), figuresScript(), (temporary / "log.csv").string(),
                                 (temporary / "summary.json").string(),
                                 (temporary / "figures").string()});
      if (rc != 0) {
        std::cerr << "safetwist: warning: the figure script failed (" << python() << " "
                  << figuresScript() << "); log.csv and summary.json are complete\n";
        exit_code = kExitRunFailed;
      }
    }
    commitOutput(temporary, out);
  } catch (const std::exception& e) {
    std::error_code ignored;
    fs::remove_all(temporary, ignored);
    std::cerr << "safetwist: error: " << e.what() << "\n";
    return kExitRunFailed;
  }
  if (!quiet) {
    std::cout << safetwist::scenario::summaryText(scenario, metrics, status)
              << "  output                 " << out.string() << "/\n";
  }
  return exit_code;
}

int commandCheck(const std::string& scenario_path, const std::vector<std::string>& overrides) {
  try {
    const auto scenario = safetwist::scenario::loadScenario(scenario_path, overrides);
    auto simulator = scenario.makeSimulator();
    std::cout << scenario_path << ": ok (" << scenario.name << ", " << scenario.robot->dof()
              << " joints, " << simulator->tickCount() << " ticks)\n";
    return 0;
  } catch (const safetwist::ConfigError& e) {
    std::cerr << "safetwist: error: " << e.what() << "\n";
    return kExitBadInput;
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"safetwist: safe adaptive super-twisting tracking control of Euler-Lagrange "
               "systems"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("safetwist 0.1.0"));

  std::string scenario_path, out_dir;
  std::vector<std::string> overrides;
  bool no_figures = false, quiet = false;

  CLI::App* run = app.add_subcommand("run", "Run a scenario and write log.csv, summary.json "
                                            "and figures/ to --out");
  run->add_option("scenario", scenario_path, "Scenario file (YAML)")->required();
  run->add_option("--out,-o", out_dir, "Output directory")->required();
  run->add_option("--set", overrides, "Override a scenario key: KEY=VALUE, e.g. "
                                      "safety.method=none (repeatable)");
  run->add_flag("--no-figures", no_figures, "Do not draw the figures");
  run->add_flag("--quiet,-q", quiet, "No summary on stdout");

  CLI::App* check = app.add_subcommand("check", "Validate a scenario file and exit");
  check->add_option("scenario", scenario_path, "Scenario file (YAML)")->required();
  check->add_option("--set", overrides, "Override a scenario key: KEY=VALUE (repeatable)");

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
  if (*run) return commandRun(scenario_path, out_dir, overrides, !no_figures, quiet);
  return commandCheck(scenario_path, overrides);
}
