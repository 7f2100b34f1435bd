// Fuzz target: the --set parser (fuzz/README.md).
//
// The bytes are --set arguments, one per line ("KEY=VALUE"), applied to a fixed valid
// scenario (the paper's arm and constraints, 0.01 s) by scenario::loadScenarioFromString,
// as `safetwist run base.yaml --set LINE1 --set LINE2 ...` would. The scenario_loader
// target fuzzes whole files; this one starts from a file that loads, so that its inputs
// reach every section's validation through overrides.
//
// Properties (a violation aborts, see fuzz_check.hpp):
//   - a bad override ends in a ScenarioError whose message starts with the file name; no
//     other exception, no crash, no sanitizer finding, no hang;
//   - a scenario that loads keeps the loader's invariants: n = 3 joints everywhere, a
//     finite positive duration and rate, the initial state inside the hard set, finite
//     gains; and its simulator is made and takes 3 ticks with finite logged values.

#include <cmath>
#include <cstdint>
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

constexpr const char* kFileName = "base.yaml";
constexpr std::size_t kMaxInput = std::size_t{16} * 1024;
constexpr std::size_t kMaxOverrides = 16;
/// Skip simulating scenarios whose log would be large (makeSimulator preallocates it).
constexpr double kMaxTicks = 2000;

const char* kBase = R"(name: base
duration: 0.01
control_rate: 1000
robot:
  type: planar3r_lumped
  theta: [1.0425, 0.4398, 0.1788, 0.1742, 0.02809, 0.04047]
  viscous_friction: 2.6e-4
trajectory:
  type: paper
  amplitude: [1.5, 0.6, 0.9]
controller:
  type: adaptive_super_twisting
  c: 50
  alpha: [2, 2, 2]
  rho: 50
  kappa: 0.01
  sigma0: 0.2
constraints:
  - {w: [1, 1, 1], b: -3, tolerance: 0.1}
  - {w: [0, 1, 0], b: -0.4, tolerance: 0.1}
safety:
  method: reference_shaping
)";

void checkLoaded(const scenario::Scenario& s) {
  SAFETWIST_FUZZ_CHECK(s.robot && s.controller_model && s.trajectory && s.controller.law,
                       "a loaded scenario lacks a part");
  const int n = s.robot->dof();
  SAFETWIST_FUZZ_CHECK(s.controller_model->dof() == n && s.trajectory->dof() == n &&
                           s.controller.build(s.controller_model->clone())->dof() == n,
                       "dof mismatch");
  const auto& st = s.settings;
  SAFETWIST_FUZZ_CHECK(std::isfinite(st.duration) && st.duration > 0.0, "duration %g", st.duration);
  SAFETWIST_FUZZ_CHECK(std::isfinite(st.control_rate) && st.control_rate > 0.0, "control_rate %g",
                       st.control_rate);
  SAFETWIST_FUZZ_CHECK(
      st.q0.size() == n && st.q0.allFinite() && st.q_dot0.size() == n && st.q_dot0.allFinite(),
      "initial state");
  for (std::size_t i = 0; i < s.constraints.size(); ++i) {
    const auto& c = s.constraints[i];
    SAFETWIST_FUZZ_CHECK(c.w.size() == n && c.w.allFinite() && std::isfinite(c.b) &&
                             std::isfinite(c.tolerance) && c.tolerance >= 0.0,
                         "constraint %zu", i + 1);
    SAFETWIST_FUZZ_CHECK(c.w.dot(st.q0) + c.b <= 0.0 || !std::isfinite(c.w.dot(st.q0)),
                         "the initial state violates constraint %zu", i + 1);
  }
  for (const auto& [key, v] : s.controller.parameters.entries()) {
    const safetwist::ParameterSpec* spec = s.controller.law->schema.find(key);
    SAFETWIST_FUZZ_CHECK(spec != nullptr, "controller parameter %s not in the schema", key.c_str());
    SAFETWIST_FUZZ_CHECK(
        !v.present || !spec->isNumeric() ||
            (v.numbers.allFinite() &&
             (spec->shape != safetwist::ParameterShape::kPerJoint || v.numbers.size() == n)),
        "controller parameter %s", key.c_str());
  }
}

void checkTicks(const scenario::Scenario& s) {
  if (!(s.settings.duration * s.settings.control_rate <= kMaxTicks)) return;
  if (s.settings.actuation.delay_ticks > 1000) return;
  std::unique_ptr<safetwist::sim::Simulator> simulator;
  try {
    simulator = s.makeSimulator();
  } catch (const safetwist::ConfigError& e) {
    SAFETWIST_FUZZ_CHECK(false, "makeSimulator rejected a loaded scenario: %s", e.what());
  }
  for (int k = 0; k < 3 && !simulator->done(); ++k) {
    const Status status = simulator->step();
    if (status != Status::kOk && !safetwist::sim::Simulator::isWarning(status)) break;
    const auto& log = simulator->log();
    for (int col = 0; col < static_cast<int>(log.columns().size()); ++col) {
      SAFETWIST_FUZZ_CHECK(std::isfinite(log.at(k, col)), "tick %d: status %s but %s = %g", k,
                           safetwist::toString(status).data(), log.columns()[col].c_str(),
                           log.at(k, col));
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) { return 0; }

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > kMaxInput) return 0;
  const std::string text(reinterpret_cast<const char*>(data), size);
  for (const char* special : {"/dev", "/proc", "/sys"}) {
    if (text.find(special) != std::string::npos) return 0;
  }
  std::vector<std::string> overrides;
  for (std::size_t at = 0; at < text.size() && overrides.size() < kMaxOverrides;) {
    std::size_t end = text.find('\n', at);
    if (end == std::string::npos) end = text.size();
    overrides.push_back(text.substr(at, end - at));
    at = end + 1;
  }
  std::optional<scenario::Scenario> loaded;
  try {
    loaded.emplace(scenario::loadScenarioFromString(kBase, kFileName, overrides));
  } catch (const scenario::ScenarioError& e) {
    SAFETWIST_FUZZ_CHECK(std::string(e.what()).rfind(kFileName, 0) == 0,
                         "ScenarioError message does not start with the file name: %s", e.what());
    return 0;
  } catch (const safetwist::ConfigError& e) {
    SAFETWIST_FUZZ_CHECK(false, "a ConfigError escaped the loader unwrapped: %s", e.what());
  } catch (const std::exception& e) {
    SAFETWIST_FUZZ_CHECK(false, "unexpected exception %s: %s", typeid(e).name(), e.what());
  }
  checkLoaded(*loaded);
  checkTicks(*loaded);
  return 0;
}
