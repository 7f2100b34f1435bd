// Fuzz target: loading a robot file through MuJoCo (fuzz/README.md).
//
// The bytes are an MJCF file (or a URDF one, when they contain "<robot"), written to a
// file of this process's own temporary directory and loaded by mujoco::MujocoModel, as a
// scenario's `robot: {type: mujoco, file: ...}` is. MuJoCo itself is Debian's binary, not
// instrumented: the coverage that guides this target is the project's side of the loading
// path (the resource bounds read before MuJoCo, the joint checks after it); the dictionary
// fuzz/model_loader.dict supplies MJCF's words.
//
// Properties (a violation aborts, see fuzz_check.hpp):
//   - a file that cannot be a robot ends in a ConfigError whose message starts with the
//     file's path (or that of the included file at fault); no other exception, no crash, no exit
//     from inside MuJoCo, no wait on standard input, no sanitizer finding in the project's code, no
//     hang;
//   - a model that loads has at least one joint and, where its mass matrix at q = 0 is
//     finite, a symmetric one;
//   - its clone gives the same inverse dynamics bit for bit.

#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <typeinfo>

#include "safetwist/common/error.hpp"
#include "safetwist/mujoco/mujoco_model.hpp"

#include "fuzz_check.hpp"

namespace {

namespace fs = std::filesystem;
using safetwist::Matrix;
using safetwist::Vector;

constexpr std::size_t kMaxInput = std::size_t{32} * 1024;
/// Bigger models are skipped after loading (the dynamics calls are O(n^2) and more).
constexpr int kMaxDof = 64;

fs::path& directory() {
  static fs::path dir;
  return dir;
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  directory() = fs::temp_directory_path() / ("safetwist-model-fuzz-" + std::to_string(getpid()));
  fs::create_directories(directory());
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > kMaxInput) return 0;
  const std::string text(reinterpret_cast<const char*>(data), size);
  // Includes and meshes resolve against the temporary directory; device and process
  // files are not fuzzed.
  for (const char* special : {"/dev", "/proc", "/sys"}) {
    if (text.find(special) != std::string::npos) return 0;
  }
  const bool urdf = text.find("<robot") != std::string::npos;
  const fs::path file = directory() / (urdf ? "robot.urdf" : "robot.xml");
  {
    std::ofstream out(file, std::ios::binary | std::ios::trunc);
    out << text;
  }
  std::unique_ptr<safetwist::mujoco::MujocoModel> model;
  try {
    model = std::make_unique<safetwist::mujoco::MujocoModel>(file.string());
  } catch (const safetwist::ConfigError& e) {
    // It names the file, or the included file that is at fault: one of the same directory,
    // or an absolute path written in the input (<include file="/...">).
    const std::string message = e.what();
    const std::string named = message.substr(0, message.find(": "));
    SAFETWIST_FUZZ_CHECK(
        message.rfind(directory().string() + "/", 0) == 0 ||
            (!named.empty() && named[0] == '/' && text.find(named) != std::string::npos),
        "message does not start with the file: %s", e.what());
    return 0;
  } catch (const std::exception& e) {
    SAFETWIST_FUZZ_CHECK(false, "unexpected exception %s: %s", typeid(e).name(), e.what());
  }
  const int n = model->dof();
  SAFETWIST_FUZZ_CHECK(n >= 1, "a model with %d joints loaded", n);
  if (n > kMaxDof) return 0;
  const Vector zero = Vector::Zero(n);
  Matrix mass(n, n);
  model->massMatrix(zero, mass);
  if (mass.allFinite()) {  // MuJoCo accepts huge or tiny inertias: symmetry must still hold
    SAFETWIST_FUZZ_CHECK(mass.isApprox(mass.transpose(), 1e-12) || mass.norm() == 0.0,
                         "the mass matrix is not symmetric");
  }
  Vector tau(n), tau_clone(n);
  model->inverseDynamics(zero, zero, zero, tau);
  const auto clone = model->clone();
  clone->inverseDynamics(zero, zero, zero, tau_clone);
  SAFETWIST_FUZZ_CHECK(
      (tau.array() == tau_clone.array()).all() || (!tau.allFinite() && !tau_clone.allFinite()),
      "the clone's inverse dynamics differ");
  return 0;
}
