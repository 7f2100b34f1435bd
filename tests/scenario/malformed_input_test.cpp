// The catalogue of malformed scenario files (issue 7): every case is one edit of a shipped
// scenario, written to a file and loaded as a user's file is. Each must be refused with a
// ScenarioError whose message names the key, says what was expected, and (for an edit in
// the file rather than a --set) gives file:line:column. No case may be accepted, crash, or
// throw any other exception type.
//
// The families (README "Reliability" counts them): YAML syntax; missing keys; unknown or
// duplicate keys; wrong types; wrong sizes against the number of joints; out-of-range
// values; non-finite numbers; bad choices; constraint sets (zero normal, empty tightened
// set, initial state outside); resource bounds; referenced files; YAML tags; quoted numbers
// and booleans; a second document; names (UTF-8, control characters, '.', '..', '/'); the
// compare block; numbers printed exactly; nesting depth; --set overrides.

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "safetwist/scenario/scenario.hpp"

#include "support/mujoco.hpp"

namespace safetwist::scenario {
namespace {

namespace fs = std::filesystem;

std::string readText(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

struct MalformedCase {
  const char* family;
  const char* base;  ///< shipped scenario file name
  std::string from;  ///< text of the base to replace ("" appends `to` at the end)
  std::string to;
  std::vector<std::string> needles;  ///< each must appear in the message
  std::vector<std::string> overrides = {};
};

std::ostream& operator<<(std::ostream& out, const MalformedCase& c) {
  const auto shorten = [](const std::string& text) {
    return text.size() > 200
               ? text.substr(0, 200) + "... (" + std::to_string(text.size()) + " bytes)"
               : text;
  };
  return out << c.family << ": '" << shorten(c.from) << "' -> '" << shorten(c.to) << "'";
}

// Shorthand: the paper scenario (3 joints) and the planar wall (workspace, governor).
constexpr const char* kPaper = "paper.yaml";
constexpr const char* kWall = "planar-wall.yaml";
constexpr const char* kRobust = "robust-all.yaml";

const std::vector<MalformedCase>& catalogue() {
  static const std::vector<MalformedCase> cases = {
      // YAML syntax
      {"syntax", kPaper, "duration: 70.0", "duration: [70.0", {"not valid YAML"}},
      {"syntax",
       kPaper,
       "integrator: {method: rk4, substeps: 1}",
       "\tintegrator: {}",
       {"not valid YAML"}},
      {"syntax", kPaper, "name: paper", "name: 'paper", {"not valid YAML"}},
      {"syntax", kPaper, "controller:\n", "controller: x: y\n", {"not valid YAML"}},
      // missing keys
      {"missing", kPaper, "duration: 70.0", "", {"duration", "required key is missing"}},
      {"missing", kPaper, "control_rate: 1000.0", "", {"control_rate", "missing"}},
      {"missing", kPaper, "  type: planar3r_lumped\n", "", {"robot.type", "missing"}},
      {"missing", kPaper, "  type: adaptive_super_twisting\n", "", {"controller.type", "missing"}},
      {"missing", kPaper, "  amplitude: [1.5, 0.6, 0.9]", "", {"trajectory.amplitude", "missing"}},
      {"missing",
       kPaper,
       "  - {w: [1, 1, 1], b: -3, tolerance: 0.1}",
       "  - {w: [1, 1, 1], tolerance: 0.1}",
       {"constraints[1].b", "missing"}},
      // unknown and duplicate keys
      {"unknown",
       kPaper,
       "control_rate:",
       "control_rte:",
       {"control_rte", "unknown key", "did you mean 'control_rate'"}},
      {"unknown", kPaper, "  kappa: 0.01", "  kapa: 0.01", {"controller.kapa", "unknown key"}},
      {"unknown",
       kPaper,
       "  sigma0: 0.2",
       "  sigma0: 0.2\n  sigma_0: 0.2",
       {"controller.sigma_0", "unknown key"}},
      {"unknown", kPaper, "", "colour: red\n", {"colour", "unknown key"}},
      {"unknown",
       kPaper,
       "{method: rk4, substeps: 1}",
       "{method: rk4, substep: 1}",
       {"integrator.substep", "unknown key"}},
      {"unknown", kWall, "offset: 0.8,", "ofset: 0.8,", {"workspace[1].ofset", "unknown key"}},
      {"duplicate",
       kPaper,
       "duration: 70.0",
       "duration: 70.0\nduration: 7.0",
       {"duration", "duplicate key", "first given on line"}},
      {"duplicate", kPaper, "  rho: 50", "  rho: 50\n  rho: 5", {"controller.rho", "duplicate"}},
      {"duplicate",
       kPaper,
       "{method: rk4, substeps: 1}",
       "{method: rk4, method: euler}",
       {"integrator.method", "duplicate"}},
      // wrong types
      {"type",
       kPaper,
       "duration: 70.0",
       "duration: soon",
       {"duration", "expected a number", "'soon'"}},
      {"type", kPaper, "duration: 70.0", "duration: [70]", {"duration", "expected a number"}},
      {"type", kPaper, "  c: 50", "  c: {value: 50}", {"controller.c", "expected"}},
      {"type",
       kPaper,
       "amplitude: [1.5, 0.6, 0.9]",
       "amplitude: big",
       {"trajectory.amplitude", "expected"}},
      {"type",
       kPaper,
       "constraints:\n  - {w: [1, 1, 1], b: -3, tolerance: 0.1}\n  - {w: [-1, -1, -1], b: -3, "
       "tolerance: 0.1}",
       "constraints: 3",
       {"constraints", "expected a list"}},
      {"type",
       kPaper,
       "  method: reference_shaping",
       "  method: [reference_shaping]",
       {"safety.method", "expected"}},
      {"type",
       kPaper,
       "initial_state: {q: [0, 0, 0], q_dot: [0, 0, 0]}",
       "initial_state: [0, 0, 0]",
       {"initial_state", "expected a map"}},
      {"type",
       kPaper,
       "{method: rk4, substeps: 1}",
       "{method: rk4, substeps: two}",
       {"integrator.substeps", "expected a number"}},
      {"type",
       kPaper,
       "initial_state: {q: [0, 0, 0], q_dot: [0, 0, 0]}",
       "initial_state: {q: [0, 0, 0], allow_outside: maybe}",
       {"initial_state.allow_outside", "true or false"}},
      // sizes against the number of joints
      {"size",
       kPaper,
       "amplitude: [1.5, 0.6, 0.9]",
       "amplitude: [1.5, 0.6]",
       {"trajectory.amplitude", "expected 3 values", "got 2"}},
      {"size",
       kPaper,
       "{q: [0, 0, 0], q_dot",
       "{q: [0, 0, 0, 0], q_dot",
       {"initial_state.q", "expected 3 values", "got 4"}},
      {"size", kPaper, "  alpha: 2", "  alpha: [2, 2]", {"controller.alpha", "3"}},
      {"size",
       kPaper,
       "theta: [1.0425, 0.4398, 0.1788, 0.1742, 0.02809, 0.04047]",
       "theta: [1.0425, 0.4398]",
       {"robot.theta", "expected 6 values"}},
      {"size",
       kPaper,
       "inertia: [0.8, 0.5, 0.35]",
       "inertia: [0.8, 0.5]",
       {"controller_model.inertia", "got 2"}},
      {"size", kPaper, "{w: [1, 1, 1], b: -3", "{w: [1, 1], b: -3", {"constraints[1].w", "got 2"}},
      {"size",
       kPaper,
       "{amplitude: [0.3, 0.2, 0.1], omega: [2, 4, 3]}",
       "{amplitude: [0.3, 0.2, 0.1], omega: [2, 4]}",
       {"disturbance.sines[1].omega", "got 2"}},
      {"size",
       kRobust,
       "torque_limit: [15, 8, 4]",
       "torque_limit: [15, 8]",
       {"actuation.torque_limit", "got 2"}},
      {"size", kWall, "normal: [0, 1]", "normal: [0, 1, 0]", {"workspace[1].normal", "expected 2"}},
      // ranges
      {"range", kPaper, "duration: 70.0", "duration: 0", {"duration", "> 0"}},
      {"range", kPaper, "duration: 70.0", "duration: -5", {"duration", "> 0"}},
      {"range", kPaper, "control_rate: 1000.0", "control_rate: 0", {"control_rate", "> 0"}},
      {"range",
       kPaper,
       "control_rate: 1000.0",
       "control_rate: 0.5",
       {"case.yaml:7:15", "control_rate", "at least 1 Hz", "got 0.5"}},
      {"range", kPaper, "substeps: 1}", "substeps: 0}", {"integrator.substeps", "[1, 10000]"}},
      {"range", kPaper, "substeps: 1}", "substeps: 1.5}", {"integrator.substeps", "whole number"}},
      {"range", kPaper, "  c: 50", "  c: 0", {"controller.c", "> 0"}},
      {"range", kPaper, "  alpha: 2", "  alpha: -2", {"controller.alpha", "> 0"}},
      {"range", kPaper, "  rho: 50", "  rho: -1", {"controller.rho", ">= 0"}},
      {"range", kPaper, "  kappa: 0.01", "  kappa: -0.01", {"controller.kappa", ">= 0"}},
      {"range", kPaper, "  sigma0: 0.2", "  sigma0: -0.2", {"controller.sigma0", ">= 0"}},
      {"range", kPaper, "  gamma0: 0", "  gamma0: -1", {"controller.gamma0", ">= 0"}},
      {"range",
       kPaper,
       "b: -3, tolerance: 0.1}\n  - {w: [-1",
       "b: -3, tolerance: -0.1}\n  - {w: [-1",
       {"constraints[1].tolerance", ">= 0"}},
      {"range", kPaper, "omega: 0.39269908169872414", "omega: 0", {"trajectory.omega", "> 0"}},
      {"range",
       kPaper,
       "omega: 0.39269908169872414",
       "omega: 0.39269908169872414\n  half_cycles: 4294967302",
       {"trajectory.half_cycles", "[0, 1000000]"}},
      {"range",
       kPaper,
       "viscous_friction: 2.6e-4",
       "viscous_friction: -1",
       {"viscous_friction", ">= 0"}},
      {"range", kPaper, "theta: [1.0425,", "theta: [0.1,", {"robot", "positive definite"}},
      {"range",
       kPaper,
       "inertia: [0.8, 0.5, 0.35]",
       "inertia: [0, 0.5, 0.35]",
       {"controller_model", "positive definite"}},
      {"range", kPaper, "", "seed: -1\n", {"seed", ">= 0"}},
      {"range", kPaper, "", "seed: 2.5\n", {"seed", "whole number"}},
      {"range",
       kRobust,
       "position_noise: 2.0e-5",
       "position_noise: -2.0e-5",
       {"measurement.position_noise", ">= 0"}},
      {"range",
       kRobust,
       "encoder_counts: 131072",
       "encoder_counts: 0",
       {"measurement.encoder_counts", "> 0"}},
      {"range",
       kRobust,
       "delay_ticks: 1",
       "delay_ticks: -1",
       {"actuation.delay_ticks", "[0, 100000]"}},
      {"range",
       kRobust,
       "torque_limit: [15, 8, 4]",
       "torque_limit: [15, 0, 4]",
       {"actuation.torque_limit", "> 0"}},
      {"range",
       kRobust,
       "{relative: 0.3, distribution: uniform}",
       "{relative: -0.3, distribution: uniform}",
       {"uncertainty.controller_model.relative", "> 0"}},
      {"range", kWall, "tolerance: 0.02}", "tolerance: -0.02}", {"workspace[1].tolerance", ">= 0"}},
      {"range",
       kPaper,
       "  method: reference_shaping",
       "  method: cbf_qp\n  k0: -1",
       {"safety.k0", "> 0"}},
      {"range",
       kPaper,
       "  method: reference_shaping",
       "  method: cbf_qp\n  k0: 100\n  k1: 1",
       {"safety.k1", "k1^2 >= 4 k0"}},
      {"range",
       kPaper,
       "  method: reference_shaping",
       "  method: reference_governor\n  velocity_limit: 0",
       {"safety.velocity_limit", "> 0"}},
      // non-finite numbers
      {"non-finite", kPaper, "duration: 70.0", "duration: .inf", {"duration", "finite"}},
      {"non-finite",
       kPaper,
       "control_rate: 1000.0",
       "control_rate: .nan",
       {"control_rate", "finite"}},
      {"non-finite", kPaper, "  c: 50", "  c: .nan", {"controller.c", "finite"}},
      {"non-finite",
       kPaper,
       "{q: [0, 0, 0], q_dot: [0, 0, 0]}",
       "{q: [0, 0, 0], q_dot: [-.inf, 0, 0]}",
       {"initial_state.q_dot[1]", "finite"}},
      {"duplicate",
       kPaper,
       "{q: [0, 0, 0], q_dot: [0, 0, 0]}",
       "{q: [0, 0, 0], q_dot: [0, 0, 0], qdot: [0, 0, 0]}",
       {"initial_state.qdot", "given together with initial_state.q_dot"}},
      {"non-finite",
       kPaper,
       "{w: [1, 1, 1], b: -3",
       "{w: [1, .nan, 1], b: -3",
       {"constraints[1].w", "finite"}},
      {"non-finite",
       kPaper,
       "{amplitude: [0.3, 0.2, 0.1]",
       "{amplitude: [0.3, .inf, 0.1]",
       {"disturbance.sines[1].amplitude", "finite"}},
      {"non-finite",
       kRobust,
       "torque_limit: [15, 8, 4]",
       "torque_limit: [15, .inf, 4]",
       {"actuation.torque_limit", "finite"}},
      // choices
      {"choice",
       kPaper,
       "type: paper",
       "type: papr",
       {"trajectory.type", "expected one of", "did you mean 'paper'"}},
      {"choice",
       kPaper,
       "type: planar3r_lumped",
       "type: planar4r",
       {"robot.type", "expected one of"}},
      {"choice",
       kPaper,
       "type: adaptive_super_twisting",
       "type: adaptive_supertwisting",
       {"controller.type", "did you mean"}},
      {"choice", kPaper, "method: rk4", "method: rk5", {"integrator.method", "expected one of"}},
      {"choice",
       kPaper,
       "method: reference_shaping",
       "method: magic",
       {"safety.method", "expected one of"}},
      {"choice", kPaper, "method: rk4", "method: mujoco", {"integrator.method", "mujoco"}},
      // constraint sets
      {"constraints",
       kPaper,
       "{w: [1, 1, 1], b: -3",
       "{w: [0, 0, 0], b: -3",
       {"constraints", "zero vector"}},
      {"constraints",
       kPaper,
       "{w: [-1, -1, -1], b: -3, tolerance: 0.1}",
       "{w: [-1, -1, -1], b: -3, tolerance: 6.5}",
       {"constraints", "empty", "constraints 1 and 2 conflict"}},
      {"constraints",
       kPaper,
       "{q: [0, 0, 0],",
       "{q: [2, 2, 0],",
       {"initial_state.q", "violates constraint 1", "allow_outside"}},
      {"constraints",
       kWall,
       "{q: [0, 0, 0],",
       "{q: [1.5, 0, 0],",
       {"initial_state.q", "workspace[1]", "allow_outside"}},
      {"constraints",
       kPaper,
       "constraints:\n",
       "unused_constraints:\n",
       {"unused_constraints", "unknown key"}},
      {"constraints",
       kWall,
       "method: reference_governor",
       "method: reference_shaping",
       {"safety.method", "workspace"}},
      // resource bounds
      {"bounds",
       kPaper,
       "control_rate: 1000.0",
       "control_rate: 1.0e9",
       {"duration", "ticks", "at most"}},
      {"bounds", kPaper, "duration: 70.0", "duration: 1.0e12", {"duration", "ticks"}},
      {"bounds",
       kPaper,
       "substeps: 1}",
       "substeps: 100000}",
       {"integrator.substeps", "[1, 10000]"}},
      {"bounds", kRobust, "delay_ticks: 1", "delay_ticks: 1.0e9", {"actuation.delay_ticks"}},
      // referenced files
      {"files",
       kPaper,
       "type: paper\n  amplitude: [1.5, 0.6, 0.9]      # q0\n  start: 3.0                      # "
       "s\n  omega: 0.39269908169872414      # pi/8 rad/s",
       "type: csv\n  file: no_such.csv",
       {"trajectory", "no_such.csv", "not found"}},
      {"files", kPaper,
       "type: planar3r_lumped\n  theta: [1.0425, 0.4398, 0.1788, 0.1742, 0.02809, 0.04047]\n  "
       "viscous_friction: 2.6e-4",
       "type: mujoco\n  file: no_such.xml",
       SAFETWIST_WITH_MUJOCO
           ? std::vector<std::string>{"robot", "no_such.xml"}
           : std::vector<std::string>{"robot.type", "needs MuJoCo", "SAFETWIST_WITH_MUJOCO=OFF"}},
      // YAML tags: a scenario is plain data, never an object to construct
      {"tags", kPaper, "duration: 70.0", "duration: !!str 70.0", {"duration", "YAML tags"}},
      {"tags",
       kPaper,
       "duration: 70.0",
       "duration: !!python/object:os.system 70.0",
       {"duration", "YAML tags", "python/object"}},
      {"tags",
       kPaper,
       "  type: planar3r_lumped",
       "  type: !local planar3r_lumped",
       {"robot.type", "YAML tags", "'!local'"}},
      {"tags",
       kPaper,
       "initial_state: {q:",
       "initial_state: !!map {q:",
       {"initial_state", "YAML tags"}},
      // quoted numbers and booleans: text, not a value
      {"quoted",
       kPaper,
       "duration: 70.0",
       "duration: \"70.0\"",
       {"duration", "expected a number, got the quoted text '70.0'"}},
      {"quoted", kPaper, "  c: 50", "  c: '50'", {"controller.c", "quoted text '50'"}},
      {"quoted",
       kPaper,
       "amplitude: [1.5, 0.6, 0.9]",
       "amplitude: [1.5, \"0.6\", 0.9]",
       {"trajectory.amplitude[2]", "quoted"}},
      {"quoted",
       kPaper,
       "q_dot: [0, 0, 0]}",
       "q_dot: [0, 0, 0], allow_outside: \"true\"}",
       {"initial_state.allow_outside", "true or false", "quoted text 'true'"}},
      {"quoted",
       kPaper,
       "q_dot: [0, 0, 0]}",
       "q_dot: [0, 0, 0], allow_outside: yes}",
       {"initial_state.allow_outside", "expected true or false, got 'yes'"}},
      {"quoted",
       kPaper,
       "q_dot: [0, 0, 0]}",
       "q_dot: [0, 0, 0], allow_outside: True}",
       {"initial_state.allow_outside", "got 'True'"}},
      // one document per file
      {"documents", kPaper, "", "---\nname: other\n", {"second YAML document", "'---'"}},
      {"documents", kPaper, "", "...\n---\nduration: 1\n", {"second YAML document"}},
      // names that reach summary.json and file names
      {"names",
       kPaper,
       "name: paper",
       "name: \"pa\\x01per\"",
       {"name", "control character", "pa\\x01per"}},
      {"names", kPaper, "name: paper", "name: \"pa\\tper\"", {"name", "control character"}},
      {"names", kPaper, "name: paper", "name: pa\xff\xfeper", {"name", "not UTF-8", "0xff"}},
      {"names", kPaper, "name: paper", "name: \"pa\xc0\xafper\"", {"name", "not UTF-8"}},
      {"names", kPaper, "name: paper", "name: ..", {"name", "'.' and '..'"}},
      {"names", kPaper, "name: paper", "name: a/b", {"name", "'/'"}},
      {"names", kPaper, "", "compare: {methods: [..]}\n", {"compare.methods[1]", "'..'"}},
      {"names", kPaper, "", "compare: {methods: [pd+none, ../x]}\n", {"compare.methods[2]", "'/'"}},
      {"names",
       kPaper,
       "",
       "compare: {methods: [\"pd\\n+none\"]}\n",
       {"compare.methods[1]", "control character"}},
      {"names",
       kPaper,
       "",
       "compare: {controllers: {..: {type: pd, kp: 1, kd: 1}}}\n",
       {"compare.controllers..", "one word"}},
      {"names",
       kPaper,
       "",
       "compare: {safety: {\"a\\u0085b\": {method: none}}}\n",
       {"compare.safety.a\\xc2\\x85b", "control character"}},
      // the compare block, checked at load (compare would fail on it later)
      {"compare",
       kPaper,
       "",
       "compare:\n  methods: [adaptive_super_twisting+none, nosuch+none]\n",
       {"case.yaml:50:43: compare.methods[2]: method 'nosuch+none'", "unknown controller 'nosuch'",
        "known: "}},
      {"compare",
       kPaper,
       "",
       "compare:\n  methods: [pd+nosafety]\n",
       {"compare.methods[1]", "unknown safety stage 'nosafety'"}},
      {"compare",
       kPaper,
       "",
       "compare:\n  methods: [pd+none, pd+none]\n",
       {"compare.methods[2]", "listed twice", "compare.methods[1]"}},
      {"compare",
       kPaper,
       "",
       "compare:\n  methods: [mine+none]\n  controllers: {other: {type: pd}}\n",
       {"compare.methods[1]", "unknown controller 'mine'", "other"}},
      {"compare",
       kPaper,
       "",
       "compare:\n  methods: [pd+none+clamp]\n",
       {"compare.methods[1]", "unknown safety stage 'none+clamp'"}},
      // numbers are printed as they were read (shortest round-trip form)
      {"numbers",
       kPaper,
       "substeps: 1}",
       "substeps: 1.0000000001}",
       {"integrator.substeps", "expected a whole number, got 1.0000000001"}},
      {"numbers",
       kPaper,
       "  c: 50",
       "  c: -0.30000000000000004",
       {"controller.c", "got -0.30000000000000004"}},
      // nesting, bounded before the YAML parser recurses
      {"nesting",
       kPaper,
       "",
       std::string("deep: ") + std::string(500, '[') + std::string(500, ']') + "\n",
       {"case.yaml:49:70: nesting too deep", "64 levels"}},
      {"nesting",
       kPaper,
       "",
       std::string("deep: ") + std::string(100000, '{') + "\n",
       {"nesting too deep"}},
      {"nesting",
       kPaper,
       "",
       "deep:\n" +
           [] {
             std::string s;
             for (int i = 0; i < 70; ++i) s += "- ";
             return s + "x\n";
           }(),
       {"nesting too deep"}},
      {"nesting",
       kPaper,
       "",
       "deep:\n" +
           [] {
             std::string s;
             for (int i = 0; i < 70; ++i)
               s += std::string(static_cast<std::size_t>(i + 1), ' ') + "k:\n";
             return s;
           }(),
       {"nesting too deep"}},
      {"nesting",
       kPaper,
       "",
       "a: &a [1, 1, 1, 1, 1, 1, 1, 1, 1, 1]\n" +
           [] {
             std::string s;  // 10^8 values once the aliases are expanded
             for (char c = 'b'; c < 'j'; ++c) {
               s += std::string(1, c) + ": &" + c + " [*" + static_cast<char>(c - 1);
               for (int k = 0; k < 9; ++k) s += std::string(", *") + static_cast<char>(c - 1);
               s += "]\n";
             }
             return s;
           }(),
       {"more than 1000000 values"}},
      // sizes bounded before anything is built from them
      {"bounds",
       kWall,
       "masses: [2.0, 1.2, 0.6]",
       "masses: [" +
           [] {
             std::string s = "1";
             for (int i = 1; i < 5000; ++i) s += ", 1";
             return s;
           }() +
           "]",
       {"robot.masses", "expected at most 64 values, got 5000"}},
      {"bounds",
       kPaper,
       "",
       "# " + std::string(std::size_t{1} << 20, 'x') + "\n",
       {"larger than the limit of 1 MiB"}},
      {"bounds",
       kPaper,
       "amplitude: [1.5, 0.6, 0.9]",
       "amplitude: [" +
           [] {
             std::string s = "0";  // 300 kB: within the byte bound, refused before it is parsed
             for (int i = 1; i < 150000; ++i) s += ",0";
             return s;
           }() +
           "]",
       {"case.yaml:24:", "more than 100000 values"}},
      // --set overrides (the file is the shipped one)
      {"override",
       kPaper,
       "",
       "",
       {"case.yaml: --set controller.rho=abc: controller.rho: expected a number, got 'abc'"},
       {"controller.rho=abc"}},
      {"override",
       kPaper,
       "",
       "",
       {"--set controller.rho=\"5\": controller.rho", "quoted text '5'"},
       {"controller.rho=\"5\""}},
      {"override",
       kPaper,
       "",
       "",
       {"--set controller.rho=!!str 5", "YAML tags"},
       {"controller.rho=!!str 5"}},
      {"override",
       kPaper,
       "",
       "",
       {"--set integrator.substeps=1.0000000001", "got 1.0000000001"},
       {"integrator.substeps=1.0000000001"}},
      {"override",
       kPaper,
       "",
       "",
       {"--set initial_state.allow_outside=yes", "true or false"},
       {"initial_state.allow_outside=yes"}},
      {"override", kPaper, "", "", {"--set name=..", "'.' and '..'"}, {"name=.."}},
      {"override",
       kPaper,
       "",
       "",
       {"--set name=a\\x7fb: name", "control character"},
       {"name=a\x7f"
        "b"}},
      {"override",
       kPaper,
       "",
       "",
       {"--set controller", "more than one YAML document"},
       {"controller.rho=5\n---\n6"}},
      {"override",
       kPaper,
       "",
       "",
       {"--set controller.rho", "nesting too deep"},
       {"controller.rho=" + std::string(300, '[')}},
      {"override",
       kPaper,
       "",
       "",
       {"--set compare.methods=[nosuch]", "compare.methods[1]", "unknown controller"},
       {"compare.methods=[nosuch]"}},
      // A key inside a --set block: the --set, not line 1 of the file.
      {"override",
       kPaper,
       "",
       "",
       {"--set safety={method: cbf_qp, k0: -1}: safety.k0", "> 0"},
       {"safety={method: cbf_qp, k0: -1}"}},
      {"override",
       kPaper,
       "",
       "",
       {"--set trajectory.omega=0", "trajectory.omega"},
       {"trajectory.omega=0"}},
      {"override", kPaper, "", "", {"--set", "KEY=VALUE"}, {"controller.c"}},
      {"override",
       kPaper,
       "",
       "",
       {": --set controller.c=-5: controller.c: expected > 0, got -5"},
       {"controller.c=-5"}},
      {"override", kPaper, "", "", {"controller.gain", "unknown key"}, {"controller.gain=3"}},
      {"override", kPaper, "", "", {"--set", "empty key"}, {"controller..c=3"}},
      {"override",
       kPaper,
       "",
       "",
       {": --set duration=.nan: duration: expected a finite number"},
       {"duration=.nan"}},
  };
  return cases;
}

class MalformedScenario : public ::testing::TestWithParam<MalformedCase> {
 protected:
  void SetUp() override {
    // The pid: ctest runs each case in its own process, two at a time, and under ASan the
    // fixture's address (and the time-based seed) can be the same in both.
    dir_ = fs::temp_directory_path() / ("safetwist-malformed-" + std::to_string(::getpid()) + "-" +
                                        std::to_string(reinterpret_cast<std::uintptr_t>(this)));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_P(MalformedScenario, IsRefusedWithAMessageNamingTheKey) {
  const MalformedCase& c = GetParam();
  const fs::path base = fs::path(SAFETWIST_SOURCE_DIR) / "scenarios" / c.base;
  std::string text = readText(base);
  ASSERT_FALSE(text.empty()) << base;
  const bool edited = c.from.size() + c.to.size() > 0;
  if (c.from.empty()) {
    text += c.to;
  } else {
    const auto at = text.find(c.from);
    ASSERT_NE(at, std::string::npos) << "the base file no longer contains '" << c.from << "'";
    text.replace(at, c.from.size(), c.to);
  }
  // Beside the shipped file's folder layout, so that relative model paths resolve alike.
  fs::create_directories(dir_ / "scenarios");
  const fs::path file = dir_ / "scenarios" / "case.yaml";
  std::ofstream(file) << text;

  std::string message;
  try {
    loadScenario(file.string(), c.overrides);
    FAIL() << "accepted: " << c;
  } catch (const ScenarioError& e) {
    message = e.what();
  } catch (const std::exception& e) {
    FAIL() << "threw something other than a ScenarioError (" << e.what() << "): " << c;
  }
  for (const std::string& needle : c.needles) {
    EXPECT_NE(message.find(needle), std::string::npos)
        << c << "\nmessage: " << message << "\nmissing: " << needle;
  }
  // Every message starts with the file; an error inside the file gives line and column.
  EXPECT_EQ(message.rfind(file.string(), 0), 0u) << message;
  const bool names_a_file = message.find(".csv") != std::string::npos ||
                            message.find(".xml") != std::string::npos ||
                            message.find("larger than the limit") != std::string::npos;
  if (edited && c.overrides.empty() && !names_a_file) {
    EXPECT_TRUE(std::regex_search(message, std::regex("case\\.yaml:[0-9]+:[0-9]+: ")))
        << "no file:line:column in: " << message;
  }
  // An error in a --set points at the --set, never at a line of the file it did not edit.
  if (!c.overrides.empty()) {
    EXPECT_FALSE(std::regex_search(message, std::regex("case\\.yaml:[0-9]+")))
        << "a --set error with a line of the file: " << message;
  }
}

std::string caseName(const ::testing::TestParamInfo<MalformedCase>& info) {
  std::string name = std::string(info.param.family) + "_" + std::to_string(info.index);
  for (char& ch : name) {
    if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
  }
  return name;
}

INSTANTIATE_TEST_SUITE_P(Catalogue, MalformedScenario, ::testing::ValuesIn(catalogue()), caseName);

// The feature matters: the same edits with the bad value put right all load (so each case
// above fails for the reason it names, not because the base file or the harness is broken).
TEST(MalformedScenarioCatalogue, TheBaseFilesLoad) {
  for (const char* base : {kPaper, kWall, kRobust}) {
    EXPECT_NO_THROW(loadScenario((fs::path(SAFETWIST_SOURCE_DIR) / "scenarios" / base).string()))
        << base;
  }
}

TEST(MalformedScenarioCatalogue, AStartOutsideIsAcceptedWhenTheScenarioSaysSo) {
  const std::string paper = (fs::path(SAFETWIST_SOURCE_DIR) / "scenarios" / kPaper).string();
  const Scenario s =
      loadScenario(paper, {"initial_state={q: [2, 2, 0], allow_outside: true}", "duration=1"});
  EXPECT_EQ(s.settings.q0[0], 2.0);
  auto simulator = s.makeSimulator();
  EXPECT_EQ(simulator->run(), Status::kOk);
}

// Duplicate and linearly dependent constraints are accepted and handled: the paper's set with
// each constraint given twice and once scaled by 2 gives the same motion as the set itself,
// behind every safety stage that takes linear constraints.
TEST(MalformedScenarioCatalogue, DuplicateAndDependentConstraintsGiveTheSameRun) {
  const std::string paper = (fs::path(SAFETWIST_SOURCE_DIR) / "scenarios" / kPaper).string();
  const std::string redundant =
      "constraints=[{w: [1, 1, 1], b: -3, tolerance: 0.1}, {w: [1, 1, 1], b: -3, tolerance: 0.1},"
      " {w: [2, 2, 2], b: -6, tolerance: 0.2}, {w: [-1, -1, -1], b: -3, tolerance: 0.1},"
      " {w: [-2, -2, -2], b: -6, tolerance: 0.2}]";
  for (const char* method : {"reference_shaping", "reference_governor", "cbf_qp", "clamp"}) {
    const std::vector<std::string> common = {"duration=8", std::string("safety.method=") + method};
    std::vector<std::string> with = common;
    with.push_back(redundant);
    auto plain = loadScenario(paper, common).makeSimulator();
    auto doubled = loadScenario(paper, with).makeSimulator();
    ASSERT_EQ(plain->run(), Status::kOk) << method;
    ASSERT_EQ(doubled->run(), Status::kOk) << method;
    const auto& a = plain->log();
    const auto& b = doubled->log();
    ASSERT_EQ(a.rows(), b.rows());
    double worst = 0.0;
    for (long k = 0; k < a.rows(); ++k) {
      for (int j = 0; j < 3; ++j) {
        worst = std::max(worst, std::abs(a.at(k, a.q() + j) - b.at(k, b.q() + j)));
      }
    }
    // The constraints touch (the desired trajectory leaves the set near t = 5 s); the two
    // active sets differ only by copies, so the projections agree to rounding.
    EXPECT_LT(worst, 1e-9) << method;
  }
}

}  // namespace
}  // namespace safetwist::scenario
