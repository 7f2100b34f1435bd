// Every model method except construction and clone() must be allocation-free. This file
// interposes malloc/calloc/realloc (glibc's own entry points do the work) and the global
// operator new for the whole test_model program, and counts calls while a guard is active.

#include <atomic>
#include <cstddef>
#include <cstdlib>
#include <new>

#include <gtest/gtest.h>

#include "safetwist/model/constant_inertia_model.hpp"
#include "safetwist/model/planar3r_lumped.hpp"
#include "safetwist/model/planar_arm.hpp"

extern "C" {
void* __libc_malloc(std::size_t size);
void* __libc_calloc(std::size_t count, std::size_t size);
void* __libc_realloc(void* pointer, std::size_t size);
}

namespace {

std::atomic<bool> g_counting{false};
std::atomic<long> g_allocations{0};

inline void noteAllocation() {
  if (g_counting.load(std::memory_order_relaxed)) {
    g_allocations.fetch_add(1, std::memory_order_relaxed);
  }
}

}  // namespace

extern "C" {
void* malloc(std::size_t size) {
  noteAllocation();
  return __libc_malloc(size);
}
void* calloc(std::size_t count, std::size_t size) {
  noteAllocation();
  return __libc_calloc(count, size);
}
void* realloc(void* pointer, std::size_t size) {
  noteAllocation();
  return __libc_realloc(pointer, size);
}
}

void* operator new(std::size_t size) {
  noteAllocation();
  if (void* p = __libc_malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void operator delete(void* pointer) noexcept { std::free(pointer); }
void operator delete(void* pointer, std::size_t) noexcept { std::free(pointer); }

namespace safetwist::model {
namespace {

// Counts allocations made while alive.
class AllocationCounter {
 public:
  AllocationCounter() {
    g_allocations.store(0);
    g_counting.store(true);
  }
  ~AllocationCounter() { g_counting.store(false); }
  long count() const { return g_allocations.load(); }
};

PlanarArmParameters verticalArm(int n) {
  PlanarArmParameters p;
  p.masses = Vector::Constant(n, 1.0);
  p.lengths = Vector::Constant(n, 0.4);
  p.com_distances = Vector::Constant(n, 0.2);
  p.inertias = Vector::Constant(n, 0.02);
  p.gravity = Eigen::Vector2d(0.0, -9.81);
  p.viscous_friction = Vector::Constant(n, 0.1);
  p.coulomb_friction = Vector::Constant(n, 0.05);
  return p;
}

// Runs every DynamicsModel method once with caller-owned buffers; returns allocations.
long allocationsOfInterface(DynamicsModel& model) {
  const int n = model.dof();
  const Vector q = Vector::LinSpaced(n, 0.1, 0.9), v = Vector::LinSpaced(n, -1, 1);
  const Vector a = Vector::LinSpaced(n, 2, -2);
  Vector tau(n), bias(n), a_out(n);
  Matrix mass(n, n);
  AllocationCounter counter;
  model.inverseDynamics(q, v, a, tau);
  model.massMatrix(q, mass);
  model.bias(q, v, bias);
  const Status status = model.forwardDynamics(q, v, tau, a_out);
  const long count = counter.count();
  EXPECT_EQ(status, Status::kOk);
  return count;
}

TEST(AllocationFree, CounterSeesAllocations) {
  // The interposition works: a heap-backed Eigen vector and a plain new are both counted.
  void* (*volatile allocate)(std::size_t) = &std::malloc;
  AllocationCounter counter;
  void* p = allocate(64);
  Vector x = Vector::Random(100);
  volatile double sink = x.sum();
  (void)sink;
  int* y = new int(3);
  const long count = counter.count();
  delete y;
  std::free(p);
  EXPECT_GE(count, 3);
}

TEST(AllocationFree, Planar3rLumped) {
  Planar3rLumped model = Planar3rLumped::paper();
  EXPECT_EQ(allocationsOfInterface(model), 0);
  const Vector q = Eigen::Vector3d(0.1, 0.2, 0.3), v = Eigen::Vector3d(1, 2, 3);
  Matrix coriolis(3, 3);
  AllocationCounter counter;
  model.coriolisMatrix(q, v, coriolis);
  EXPECT_EQ(counter.count(), 0);
}

TEST(AllocationFree, PlanarArm) {
  for (int n : {1, 3, 7}) {
    PlanarArm arm(verticalArm(n));
    EXPECT_EQ(allocationsOfInterface(arm), 0) << "n = " << n;
    const Vector q = Vector::LinSpaced(n, 0.1, 0.9), v = Vector::LinSpaced(n, -1, 1);
    AllocationCounter counter;
    volatile double sink = arm.kineticEnergy(q, v) + arm.potentialEnergy(q) +
                           arm.endEffectorPosition(q).x();
    (void)sink;
    EXPECT_EQ(counter.count(), 0) << "n = " << n;
  }
}

TEST(AllocationFree, ConstantInertiaModel) {
  ConstantInertiaModel model(Matrix::Identity(4, 4) * 0.5,
                             std::make_unique<PlanarArm>(verticalArm(4)));
  EXPECT_EQ(allocationsOfInterface(model), 0);
}

}  // namespace
}  // namespace safetwist::model
