// No heap allocation in the real-time path of the safety layer.
//
// Counting uses the shared counter of tests/support, which interposes malloc and its
// relatives, so it sees Eigen's allocations (std::malloc) as well as operator new's. The
// sanity tests below show it catches both a plain `new` and an Eigen::VectorXd temporary, so
// a zero count is meaningful.

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "safetwist/safety/linear_constraint_set.hpp"
#include "safetwist/safety/reference_shaper.hpp"

#include "support/allocation_counter.hpp"

namespace {

// Counts the allocations made while it is alive.
class AllocationCounter {
 public:
  AllocationCounter() { safetwist::testing::armAllocationCounter(); }
  ~AllocationCounter() { safetwist::testing::disarmAllocationCounter(); }
  long stop() {
    safetwist::testing::disarmAllocationCounter();
    return static_cast<long>(safetwist::testing::allocationCount());
  }
};

// Keeps the optimiser from removing an allocation whose result is otherwise unused.
template <typename T>
void escape(T* pointer) {
  asm volatile("" : : "g"(pointer) : "memory");
}

}  // namespace

namespace safetwist::safety {
namespace {

TEST(AllocationCounterSanity, CatchesOperatorNew) {
  AllocationCounter counter;
  int* value = new int(3);
  escape(value);
  delete value;
  EXPECT_GE(counter.stop(), 1);
}

TEST(AllocationCounterSanity, CatchesAnEigenVectorTemporary) {
  const Vector a = Vector::Constant(7, 1.0), b = Vector::Constant(7, 2.0);
  AllocationCounter counter;
  Vector sum = a + b;  // a heap-allocated VectorXd: the kind of mistake the real test guards
  escape(sum.data());
  const long allocations = counter.stop();
  EXPECT_GE(allocations, 1);
  EXPECT_EQ(sum(0), 3.0);
}

TEST(AllocationCounterSanity, IsSilentWhenNothingAllocates) {
  Vector a = Vector::Constant(7, 1.0);
  const Vector b = Vector::Constant(7, 2.0);
  AllocationCounter counter;
  a += b;  // in place: no allocation
  escape(a.data());
  EXPECT_EQ(counter.stop(), 0);
}

TEST(ReferenceShaperRealTime, ShapeAndProjectNeverAllocate) {
  // Six joints, nine constraints including a duplicate, a scaled duplicate, a dependent row,
  // an opposite pair and several through one corner, so that the active set changes size and
  // membership from call to call.
  constexpr int n = 6;
  std::mt19937 rng(4242);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::vector<LinearConstraint> constraints;
  Vector w0(n), w1(n), w2(n);
  for (int j = 0; j < n; ++j) {
    w0(j) = normal(rng);
    w1(j) = normal(rng);
    w2(j) = normal(rng);
  }
  constraints.push_back({w0, -1.0, 0.1});
  constraints.push_back({w1, -1.0, 0.1});
  constraints.push_back({w2, -1.0, 0.0});
  constraints.push_back({w0, -1.0, 0.1});        // duplicate
  constraints.push_back({3.0 * w1, -3.0, 0.3});  // scaled duplicate
  constraints.push_back({w0 + w1, -2.0, 0.2});   // dependent, through the same corner
  constraints.push_back({-w2, -1.0, 0.0});       // opposite of 2: slab
  Vector e(n);
  e.setZero();
  e(0) = 1.0;
  constraints.push_back({e, -0.5, 0.05});
  constraints.push_back({-e, -0.5, 0.05});
  ReferenceShaper shaper(LinearConstraintSet(n, constraints));
  const LinearConstraintSet& set = shaper.constraints();

  // Inputs precomputed outside the counted region; a few hold NaN.
  constexpr int kCalls = 4000;
  std::vector<Vector> qd(kCalls, Vector(n)), qd_dot(kCalls, Vector(n)), qd_ddot(kCalls, Vector(n));
  std::uniform_real_distribution<double> scale(0.0, 4.0);
  for (int k = 0; k < kCalls; ++k) {
    const double s = scale(rng);
    for (int j = 0; j < n; ++j) {
      qd[k](j) = s * normal(rng);
      qd_dot[k](j) = normal(rng);
      qd_ddot[k](j) = normal(rng);
    }
    if (k % 997 == 5) qd[k](2) = std::numeric_limits<double>::quiet_NaN();
  }
  Vector qr(n), qr_dot(n), qr_ddot(n), phi(set.size()), s_values(set.size());
  // |A| can exceed n here: the redundant constraints pass through q_r (activeCount()).
  std::vector<int> active_count_histogram(set.size() + 1, 0);
  std::vector<long> status_histogram(8, 0);
  double checksum = 0.0;
  int active_set_changes = 0;
  int previous_first_active = -2;

  AllocationCounter counter;
  for (int k = 0; k < kCalls; ++k) {
    const Status status = (k % 3 == 0)
                              ? shaper.project(qd[k], qr)
                              : shaper.shape(qd[k], qd_dot[k], qd_ddot[k], qr, qr_dot, qr_ddot);
    ++status_histogram[static_cast<int>(status)];
    ++active_count_histogram[shaper.activeCount()];
    const int first_active = shaper.activeCount() > 0 ? shaper.activeIndices()[0] : -1;
    active_set_changes += (first_active != previous_first_active);
    previous_first_active = first_active;
    for (int i = 0; i < set.size(); ++i) checksum += shaper.multiplier(i);
    set.hardValues(qr, phi);
    set.tightenedValues(qr, s_values);
    checksum += phi(0) + s_values(1) + qr_dot(0);
  }
  const long allocations = counter.stop();

  EXPECT_EQ(allocations, 0) << "heap allocations in " << kCalls << " real-time calls";
  EXPECT_GT(status_histogram[static_cast<int>(Status::kOk)], kCalls - 10);
  EXPECT_GE(status_histogram[static_cast<int>(Status::kNonFiniteInput)], 3);
  // The active set really changed: all sizes 0..3 occurred, and membership changed often.
  for (int size = 0; size <= 3; ++size) EXPECT_GT(active_count_histogram[size], 10) << size;
  EXPECT_GT(active_set_changes, 500);
  EXPECT_TRUE(std::isfinite(checksum));
}

}  // namespace
}  // namespace safetwist::safety
