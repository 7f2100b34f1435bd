// Fuzz target: the CSV trajectory reader (fuzz/README.md).
//
// The first byte chooses the number of joints n (1 + byte mod 7); the rest is the text of
// a CSV trajectory file, given to trajectory::parseCsvTrajectory.
//
// Properties (a violation aborts, see fuzz_check.hpp):
//   - a malformed table ends in a ConfigError whose message starts with the source name
//     ("traj.csv:LINE: ..." or "traj.csv: ..."); no other exception, no crash, no
//     sanitizer finding, no hang;
//   - a table that loads has n joints, and its trajectory is finite wherever it is
//     sampled: at every knot, between knots, before the first and after the last (the
//     loader's promise is a trajectory the simulator can follow from tick 0).

#include <cmath>
#include <cstdint>
#include <exception>
#include <optional>
#include <sstream>
#include <string>
#include <typeinfo>

#include "safetwist/common/error.hpp"
#include "safetwist/trajectory/csv_trajectory.hpp"

#include "fuzz_check.hpp"

namespace {

namespace tr = safetwist::trajectory;
using safetwist::Vector;

constexpr const char* kSource = "traj.csv";
constexpr std::size_t kMaxInput = std::size_t{64} * 1024;

void checkSample(const tr::TabulatedTrajectory& trajectory, double t) {
  const int n = trajectory.dof();
  Vector q(n), v(n), a(n);
  trajectory.sample(t, q, v, a);
  SAFETWIST_FUZZ_CHECK(q.allFinite() && v.allFinite() && a.allFinite(),
                       "the trajectory is not finite at t = %.17g", t);
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) { return 0; }

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1 || size > kMaxInput) return 0;
  const int n = 1 + data[0] % 7;
  std::istringstream in(std::string(reinterpret_cast<const char*>(data + 1), size - 1));
  std::optional<tr::TabulatedTrajectory> trajectory;
  try {
    trajectory.emplace(tr::parseCsvTrajectory(in, n, kSource));
  } catch (const safetwist::ConfigError& e) {
    SAFETWIST_FUZZ_CHECK(std::string(e.what()).rfind(kSource, 0) == 0,
                         "message does not start with the source name: %s", e.what());
    return 0;
  } catch (const std::exception& e) {
    SAFETWIST_FUZZ_CHECK(false, "unexpected exception %s: %s", typeid(e).name(), e.what());
  }
  SAFETWIST_FUZZ_CHECK(trajectory->dof() == n, "dof %d, expected %d", trajectory->dof(), n);
  const Vector& times = trajectory->times();
  const Eigen::Index knots = times.size();
  SAFETWIST_FUZZ_CHECK(knots >= 2, "%ld knots", static_cast<long>(knots));
  checkSample(*trajectory, times[0] - 1.0);
  checkSample(*trajectory, times[knots - 1] + 1.0);
  for (Eigen::Index k = 0; k < knots; ++k) {
    checkSample(*trajectory, times[k]);
    if (k + 1 < knots) checkSample(*trajectory, 0.5 * (times[k] + times[k + 1]));
  }
  return 0;
}
