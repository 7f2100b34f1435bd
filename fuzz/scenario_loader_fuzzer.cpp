// Fuzz target: the scenario loader (fuzz/README.md).
//
// The bytes are a scenario file's text, given to safetwist::scenario::loadScenarioFromString.
// Leading lines "#set KEY=VALUE" (YAML comments, so the text stays the same document) are
// also passed as --set overrides, so that applyOverride is fuzzed too.
//
// Properties (a violation aborts, see fuzz_check.hpp):
//   - bad input ends in a ScenarioError whose message starts with the file name (the
//     loader's contract: "FILE:LINE:COLUMN: KEY: expected ..., got ..."); no other
//     exception type, no crash, no sanitizer finding (ASan, UBSan: e.g. a float-to-integer
//     conversion out of range), no hang or unbounded allocation;
//   - a scenario that loads is consistent: every part present and sized by the robot's n
//     joints, every number finite and in its documented range, the initial state in the
//     hard constraint set;
//   - such a scenario builds its simulator (makeSimulator never rejects what the loader
//     accepted) when its log is small enough to allocate quickly, and a few ticks run with
//     a documented status and finite logged values while the status is ok or a warning.
//
// Relative paths inside a scenario (robot files, CSV trajectories) resolve against the
// current directory; LLVMFuzzerInitialize makes that scenarios/, as for the shipped files.
// Inputs that name device or process files (/dev, /proc, /sys) are skipped.

#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <optional>
#include <string>
#include <typeinfo>
#include <vector>

#include "safetwist/common/error.hpp"
#include "safetwist/scenario/scenario.hpp"

#include "fuzz_check.hpp"

namespace {

namespace scenario = safetwist::scenario;
using safetwist::Status;
using safetwist::Vector;

constexpr const char* kFileName = "fuzz.yaml";
/// Inputs longer than this are skipped (libFuzzer's -max_len is smaller by default).
constexpr std::size_t kMaxInput = std::size_t{64} * 1024;
/// makeSimulator preallocates the whole log (ticks x columns doubles): build it only when
/// that stays small, so that every input runs in milliseconds.
constexpr double kMaxLogEntries = 4e6;
constexpr int kTicks = 3;

bool allFinite(const Vector& v) {
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    if (!std::isfinite(v[i])) return false;
  }
  return true;
}

bool sizedFinite(const Vector& v, int n) { return v.size() == n && allFinite(v); }
bool emptyOrSizedFinite(const Vector& v, int n) { return v.size() == 0 || sizedFinite(v, n); }
bool nonNegative(const Vector& v) { return (v.array() >= 0.0).all(); }

void checkLoaded(const scenario::Scenario& s) {
  SAFETWIST_FUZZ_CHECK(s.robot && s.controller_model && s.trajectory && s.controller.law,
                       "a loaded scenario lacks a part");
  const int n = s.robot->dof();
  const int law_dof = s.controller.build(s.controller_model->clone())->dof();
  SAFETWIST_FUZZ_CHECK(n >= 1, "robot with %d joints", n);
  SAFETWIST_FUZZ_CHECK(s.controller_model->dof() == n && s.trajectory->dof() == n && law_dof == n,
                       "dof mismatch: robot %d, controller model %d, trajectory %d, controller %d",
                       n, s.controller_model->dof(), s.trajectory->dof(), law_dof);

  const safetwist::sim::SimulationSettings& st = s.settings;
  SAFETWIST_FUZZ_CHECK(std::isfinite(st.duration) && st.duration > 0.0, "duration %g", st.duration);
  SAFETWIST_FUZZ_CHECK(std::isfinite(st.control_rate) && st.control_rate > 0.0, "control_rate %g",
                       st.control_rate);
  SAFETWIST_FUZZ_CHECK(st.substeps >= 1, "substeps %d", st.substeps);
  SAFETWIST_FUZZ_CHECK(sizedFinite(st.q0, n) && sizedFinite(st.q_dot0, n), "initial state");
  const auto& m = st.measurement;
  SAFETWIST_FUZZ_CHECK(
      emptyOrSizedFinite(m.position_noise, n) && nonNegative(m.position_noise) &&
          emptyOrSizedFinite(m.velocity_noise, n) && nonNegative(m.velocity_noise) &&
          emptyOrSizedFinite(m.position_resolution, n) && nonNegative(m.position_resolution),
      "measurement settings");
  SAFETWIST_FUZZ_CHECK(emptyOrSizedFinite(st.actuation.torque_limit, n) &&
                           (st.actuation.torque_limit.array() > 0.0).all() &&
                           st.actuation.delay_ticks >= 0,
                       "actuation settings");

  for (std::size_t i = 0; i < s.constraints.size(); ++i) {
    const auto& c = s.constraints[i];
    SAFETWIST_FUZZ_CHECK(sizedFinite(c.w, n) && std::isfinite(c.b) && std::isfinite(c.tolerance) &&
                             c.tolerance >= 0.0,
                         "constraint %zu", i);
    // The initial state lies in the hard set.
    SAFETWIST_FUZZ_CHECK(c.w.dot(st.q0) + c.b <= 0.0 || !std::isfinite(c.w.dot(st.q0)),
                         "initial state violates constraint %zu", i);
  }
  SAFETWIST_FUZZ_CHECK(s.safety.stage != nullptr, "no safety stage (not even none)");
  if (s.safety.stage->needs_constraints) {
    bool has_limits = false;
    for (const std::string& key : s.safety.stage->constraint_parameters) {
      has_limits = has_limits || s.safety.parameters.has(key);
    }
    SAFETWIST_FUZZ_CHECK(
        !s.constraints.empty() || (s.safety.stage->keeps_general_constraints &&
                                   (!s.workspace.empty() || !s.task_space.empty() || has_limits)),
        "safety method %s with nothing to keep", s.safety.method().c_str());
  }
  // The task-space barriers: both groups or neither, one barrier per entry, every margin and
  // tolerance finite and >= 0, and only a stage that keeps them (or none) beside them.
  SAFETWIST_FUZZ_CHECK((s.task_space_hard != nullptr) == !s.task_space.empty() &&
                           (s.task_space_kept != nullptr) == !s.task_space.empty(),
                       "task-space groups without barriers, or barriers without groups");
  if (!s.task_space.empty()) {
    SAFETWIST_FUZZ_CHECK(s.task_space_hard->size() == static_cast<int>(s.task_space.size()) &&
                             s.task_space_kept->size() == s.task_space_hard->size() &&
                             s.task_space_hard->dof() == n,
                         "task-space group sizes");
    SAFETWIST_FUZZ_CHECK(s.safety.stage->keeps_general_constraints ||
                             s.safety.stage->kind == safetwist::safety::StageKind::kNone,
                         "task-space barriers with safety method %s", s.safety.method().c_str());
  }
  for (const auto& b : s.task_space) {
    SAFETWIST_FUZZ_CHECK(std::isfinite(b.margin) && b.margin >= 0.0 && std::isfinite(b.tolerance) &&
                             b.tolerance >= 0.0,
                         "barrier %s: margin %g, tolerance %g", b.name.c_str(), b.margin,
                         b.tolerance);
  }
  for (std::size_t i = 0; i < s.workspace.size(); ++i) {
    const auto& w = s.workspace[i];
    SAFETWIST_FUZZ_CHECK(sizedFinite(w.lengths, n) && w.normal.allFinite() &&
                             std::isfinite(w.offset) && std::isfinite(w.tolerance) &&
                             w.tolerance >= 0.0,
                         "workspace %zu", i);
  }
  for (const auto& [key, v] : s.controller.parameters.entries()) {
    const safetwist::ParameterSpec* spec = s.controller.law->schema.find(key);
    SAFETWIST_FUZZ_CHECK(spec != nullptr, "controller parameter %s not in the schema", key.c_str());
    SAFETWIST_FUZZ_CHECK(
        !v.present || !spec->isNumeric() ||
            (allFinite(v.numbers) &&
             (spec->shape != safetwist::ParameterShape::kPerJoint || v.numbers.size() == n)),
        "controller parameter %s", key.c_str());
  }
  for (const auto& [key, v] : s.safety.parameters.entries()) {
    const safetwist::ParameterSpec* spec = s.safety.stage->schema.find(key);
    SAFETWIST_FUZZ_CHECK(spec != nullptr, "safety parameter %s not in the schema", key.c_str());
    const bool per_joint = spec->shape == safetwist::ParameterShape::kPerJoint;
    SAFETWIST_FUZZ_CHECK(!v.present || !spec->isNumeric() ||
                             (allFinite(v.numbers) && (!per_joint || v.numbers.size() == n)),
                         "safety parameter %s", key.c_str());
  }

  const auto& d = s.disturbance_spec;
  for (const auto& t : d.sines) {
    SAFETWIST_FUZZ_CHECK(
        sizedFinite(t.amplitude, n) && sizedFinite(t.omega, n) && sizedFinite(t.phase, n),
        "disturbance sine term");
  }
  for (const auto& t : d.steps) {
    SAFETWIST_FUZZ_CHECK(std::isfinite(t.time) && sizedFinite(t.amplitude, n),
                         "disturbance step term");
  }
  SAFETWIST_FUZZ_CHECK(emptyOrSizedFinite(d.random_rms, n) && nonNegative(d.random_rms) &&
                           (d.random_rms.size() == 0 ||
                            (std::isfinite(d.random_bandwidth) && d.random_bandwidth > 0.0)) &&
                           d.random_components >= 1 && (!d.bound || *d.bound > 0.0),
                       "random disturbance");
  SAFETWIST_FUZZ_CHECK(d.empty() == (s.disturbance == nullptr), "disturbance built iff described");
  if (s.disturbance) {
    SAFETWIST_FUZZ_CHECK(s.disturbance->dof() == n, "disturbance dof %d", s.disturbance->dof());
  }
  const auto& u = s.uncertainty;
  SAFETWIST_FUZZ_CHECK(
      std::isfinite(u.model_relative) && u.model_relative >= 0.0 && u.model_relative < 1.0,
      "uncertainty relative %g", u.model_relative);
  if (u.disturbance_scale) {
    SAFETWIST_FUZZ_CHECK(u.disturbance_scale->first >= 0.0 &&
                             u.disturbance_scale->second >= u.disturbance_scale->first &&
                             std::isfinite(u.disturbance_scale->second),
                         "uncertainty disturbance_scale");
  }
}

/// Builds the simulator of `variation` (when its log is small) and runs a few ticks.
void checkSimulator(const scenario::Scenario& s, const scenario::RunVariation& variation) {
  const int n = s.robot->dof();
  const double ticks = s.settings.duration * s.settings.control_rate + 1.0;
  const double columns = 1.0 + 9.0 * n + static_cast<double>(s.constraints.size()) +
                         static_cast<double>(s.workspace.size());
  if (!(ticks * columns <= kMaxLogEntries)) return;
  if (s.settings.actuation.delay_ticks > 100000) return;
  std::unique_ptr<safetwist::sim::Simulator> simulator;
  try {
    simulator = s.makeSimulator(variation);
  } catch (const safetwist::ConfigError& e) {
    SAFETWIST_FUZZ_CHECK(false, "makeSimulator rejected a loaded scenario: %s", e.what());
  }
  SAFETWIST_FUZZ_CHECK(simulator && simulator->dof() == n, "makeSimulator: simulator dof");
  for (int k = 0; k < kTicks && !simulator->done(); ++k) {
    const Status status = simulator->step();
    SAFETWIST_FUZZ_CHECK(status != Status::kSizeMismatch,
                         "tick %d: kSizeMismatch in a validated simulator", k);
    if (status != Status::kOk && !safetwist::sim::Simulator::isWarning(status)) break;  // stopped
    const auto& log = simulator->log();
    SAFETWIST_FUZZ_CHECK(log.rows() == k + 1, "tick %d: status %s, %ld log rows", k,
                         safetwist::toString(status).data(), log.rows());
    for (int col = 0; col < static_cast<int>(log.columns().size()); ++col) {
      SAFETWIST_FUZZ_CHECK(std::isfinite(log.at(k, col)), "tick %d: status %s but %s = %g", k,
                           safetwist::toString(status).data(), log.columns()[col].c_str(),
                           log.at(k, col));
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  if (chdir(SAFETWIST_SOURCE_DIR "/scenarios") != 0) {
    std::perror("scenario_loader_fuzzer: chdir " SAFETWIST_SOURCE_DIR "/scenarios");
    std::abort();
  }
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > kMaxInput) return 0;
  const std::string text(reinterpret_cast<const char*>(data), size);
  for (const char* special : {"/dev", "/proc", "/sys"}) {
    if (text.find(special) != std::string::npos) return 0;
  }
  std::vector<std::string> overrides;
  for (std::size_t at = 0; text.compare(at, 5, "#set ") == 0;) {
    std::size_t end = text.find('\n', at);
    if (end == std::string::npos) end = text.size();
    overrides.push_back(text.substr(at + 5, end - at - 5));
    at = end + 1;
    if (at >= text.size()) break;
  }

  std::optional<scenario::Scenario> loaded;
  try {
    loaded.emplace(scenario::loadScenarioFromString(text, kFileName, overrides));
  } catch (const scenario::ScenarioError& e) {
    const std::string message = e.what();
    SAFETWIST_FUZZ_CHECK(message.rfind(kFileName, 0) == 0,
                         "ScenarioError message does not start with the file name: %s",
                         message.c_str());
    return 0;
  } catch (const safetwist::ConfigError& e) {
    SAFETWIST_FUZZ_CHECK(false, "a ConfigError escaped the loader unwrapped (no file:line): %s",
                         e.what());
  } catch (const std::exception& e) {
    SAFETWIST_FUZZ_CHECK(false, "unexpected exception %s: %s", typeid(e).name(), e.what());
  }
  const scenario::Scenario& s = *loaded;
  checkLoaded(s);
  checkSimulator(s, s.nominal());
  if (s.uncertainty.drawsModel() || s.uncertainty.disturbance_scale) {
    std::optional<scenario::RunVariation> variation;
    try {
      variation = s.drawVariation(1);
    } catch (const safetwist::ConfigError&) {
      // documented: no valid model in 1000 draws
    }
    if (variation) checkSimulator(s, *variation);
  }
  return 0;
}
