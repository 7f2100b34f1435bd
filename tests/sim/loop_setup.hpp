#pragma once
// The closed loop the simulator tests run: a 2-link arm in a vertical plane (nonlinear
// dynamics, gravity), the paper's adaptive super-twisting law on the exact model, the
// paper trajectory, two constraints |q1 + q2| <= 1 and the sine disturbance of the paper's
// first two joints; every part can be changed through LoopSetup.

#include <cmath>
#include <memory>
#include <vector>

#include "safetwist/control/adaptive_super_twisting.hpp"
#include "safetwist/model/planar_arm.hpp"
#include "safetwist/safety/cbf_qp_filter.hpp"
#include "safetwist/safety/reference_shaper.hpp"
#include "safetwist/sim/simulator.hpp"
#include "safetwist/trajectory/paper_trajectory.hpp"

namespace safetwist::sim::test {

inline model::PlanarArmParameters twoLinkArm() {
  model::PlanarArmParameters p;
  p.masses = Eigen::Vector2d(1.0, 0.8);
  p.lengths = Eigen::Vector2d(0.5, 0.4);
  p.com_distances = Eigen::Vector2d(0.25, 0.2);
  p.inertias = Eigen::Vector2d(0.02, 0.012);
  p.gravity = Eigen::Vector2d(0.0, -9.81);
  p.viscous_friction = Eigen::Vector2d(0.01, 0.01);
  return p;
}

struct LoopSetup {
  Integrator integrator = Integrator::kRk4;
  int substeps = 1;
  double duration = 2.0;
  bool shaping = true;
  bool cbf = false;  // a CBF torque stage (on the exact model) instead of shaping
  bool disturbed = true;
  const Disturbance* disturbance = nullptr;  // when set (and disturbed): a clone of it
  std::vector<safety::LinearConstraint> constraints = {{Eigen::Vector2d(1.0, 1.0), -1.0, 0.05},
                                                       {Eigen::Vector2d(-1.0, -1.0), -1.0, 0.05}};
  MeasurementSettings measurement;
  ActuationSettings actuation;
  std::uint64_t seed = 0;
};

inline Simulator makeSimulator(const LoopSetup& s) {
  SimulationSettings settings;
  settings.duration = s.duration;
  settings.control_rate = 1000.0;
  settings.integrator = s.integrator;
  settings.substeps = s.substeps;
  settings.q0 = Eigen::Vector2d(0.1, -0.2);
  settings.q_dot0 = Eigen::Vector2d::Zero();
  settings.measurement = s.measurement;
  settings.actuation = s.actuation;
  settings.seed = s.seed;
  auto controller = std::make_unique<control::AdaptiveSuperTwisting>(
      std::make_unique<model::PlanarArm>(twoLinkArm()),
      control::AdaptiveSuperTwistingGains::defaults(2));
  std::vector<SineTerm> terms = {
      {Eigen::Vector2d(0.3, 0.2), Eigen::Vector2d(2.0, 4.0), Eigen::Vector2d::Zero()}};
  SafetyStages stages;
  if (s.cbf) {
    stages.torque =
        std::make_unique<safety::CbfQpFilter>(safety::LinearConstraintSet(2, s.constraints),
                                              std::make_unique<model::PlanarArm>(twoLinkArm()));
  } else if (s.shaping) {
    stages.reference =
        std::make_unique<safety::ReferenceShaper>(safety::LinearConstraintSet(2, s.constraints));
  }
  std::unique_ptr<Disturbance> disturbance;
  if (s.disturbed) {
    disturbance =
        s.disturbance ? s.disturbance->clone() : std::make_unique<SineDisturbance>(2, terms);
  }
  return Simulator(
      std::make_unique<model::PlanarArm>(twoLinkArm()),
      std::make_unique<trajectory::PaperTrajectory>(Eigen::Vector2d(0.5, 0.3), 0.2, M_PI / 2, 2),
      safety::LinearConstraintSet(2, s.constraints), std::move(stages), std::move(controller),
      std::move(disturbance), settings);
}

}  // namespace safetwist::sim::test
