#pragma once
// One sample of a trajectory, for the trajectory tests.

#include "safetwist/trajectory/trajectory.hpp"

namespace safetwist::testing {

struct Sample {
  Vector q, v, a;
};

inline Sample sampleAt(const trajectory::Trajectory& trajectory, double t) {
  Sample s{Vector(trajectory.dof()), Vector(trajectory.dof()), Vector(trajectory.dof())};
  trajectory.sample(t, s.q, s.v, s.a);
  return s;
}

}  // namespace safetwist::testing
