// Real-time discipline: signedDistance, featureDistance, featureShape, attached and the point
// motions allocate nothing (tests/support/allocation_counter interposes the C allocator,
// which operator new and Eigen both reach), on every shape type and feature kind.

#include <cstdlib>
#include <random>

#include <gtest/gtest.h>

#include "safetwist/geometry/distance.hpp"

#include "geometry/geometry_test_support.hpp"
#include "support/allocation_counter.hpp"

namespace safetwist::geometry {
namespace {

using namespace testing;

volatile double g_sink = 0.0;

TEST(GeometryAllocation, CounterSeesAnAllocation) {
  safetwist::testing::AllocationScope scope;
  void* volatile p = std::malloc(64);
  std::free(p);
  EXPECT_GE(scope.count(), 1u);
}

TEST(GeometryAllocation, DistancesAllocateNothing) {
  std::mt19937 rng(3);
  for (const FeatureKind kind : kFeatureKinds) {
    for (const ShapeType type : kShapeTypes) {
      const Feature feature = randomFeature(rng, kind);
      const Shape shape = randomShape(rng, type);
      const RigidMotion a =
          randomCurve(rng, uniformVector(rng, -1, 1), randomRotation(rng), 1.0).at(0.0);
      const RigidMotion b =
          randomCurve(rng, uniformVector(rng, -1, 1), randomRotation(rng), 1.0).at(0.0);
      const Eigen::Vector3d y = pointAround(rng, shape);
      safetwist::testing::AllocationScope scope;
      g_sink = g_sink + signedDistance(shape, y).value;
      g_sink = g_sink + featureDistance(feature, a, shape, b).second;
      RigidMotion frame;
      const Shape other = featureShape(feature, frame);
      g_sink = g_sink + featureDistance(feature, a, other, attached(b, frame)).second;
      g_sink = g_sink + a.pointAcceleration(y).norm() + a.pointVelocity(y).norm();
      EXPECT_EQ(scope.count(), 0u) << name(kind) << " vs " << name(type);
    }
  }
}

}  // namespace
}  // namespace safetwist::geometry
