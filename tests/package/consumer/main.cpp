// A downstream program: the paper's controller on the paper's robot, one tick.
#include <cstdio>
#include <memory>

#include <safetwist/control/adaptive_super_twisting.hpp>
#include <safetwist/model/planar3r_lumped.hpp>
#include <safetwist/safety/reference_shaper.hpp>

int main() {
  using namespace safetwist;
  auto robot = std::make_unique<model::Planar3rLumped>(model::Planar3rLumped::kPaperTheta,
                                                       Eigen::Vector3d::Constant(2.6e-4));
  control::AdaptiveSuperTwisting controller(std::move(robot),
                                            control::AdaptiveSuperTwistingGains::defaults(3));
  safety::ReferenceShaper shaper(safety::LinearConstraintSet(
      3, {{Eigen::Vector3d(1, 1, 1), -3.0, 0.1}, {Eigen::Vector3d(-1, -1, -1), -3.0, 0.1}}));
  const Eigen::Vector3d q(0.1, 0.2, 0.3), v(0, 0, 0), qd(2, 2, 2), zero(0, 0, 0);
  Eigen::VectorXd qr(3), vr(3), ar(3), tau(3);
  if (shaper.shape(qd, zero, zero, qr, vr, ar) != Status::kOk) return 1;
  if (controller.step({q, v, qr, vr, ar}, 1e-3, tau) != Status::kOk) return 1;
  std::printf("q_r = [%g %g %g], tau = [%g %g %g]: tau %s\n", qr[0], qr[1], qr[2], tau[0], tau[1],
              tau[2], tau.allFinite() ? "finite" : "NOT finite");
  return tau.allFinite() ? 0 : 1;
}
