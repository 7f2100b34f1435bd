// Timings of the real-time steps of one control tick, reported as ratios against a named
// anchor measured in the same run: the anchor is one inverse-dynamics call of the paper's
// robot model (RNEA^, what computed torque costs at least).
//
//   build/benchmarks/control_loop_benchmark --benchmark_repetitions=9
//
// prints Google Benchmark's table and then, per benchmark, median time / median anchor time.
#include <memory>
#include <random>
#include <string>

#include <benchmark/benchmark.h>

#include "safetwist/control/adaptive_super_twisting.hpp"
#include "safetwist/model/constant_inertia_model.hpp"
#include "safetwist/model/planar3r_lumped.hpp"
#include "safetwist/safety/reference_shaper.hpp"
#include "safetwist/scenario/scenario.hpp"

#include "ratio_reporter.hpp"

namespace {

using safetwist::Vector;
namespace model = safetwist::model;

std::unique_ptr<model::Planar3rLumped> paperRobot() {
  return std::make_unique<model::Planar3rLumped>(model::Planar3rLumped::kPaperTheta,
                                                 Eigen::Vector3d::Constant(2.6e-4));
}

/// Inputs drawn once, outside the timed loops.
struct Inputs {
  static constexpr int kCount = 1024;
  std::vector<Vector> q, v, a;
  Inputs() {
    std::mt19937 rng(1);
    std::uniform_real_distribution<double> u(-3.0, 3.0);
    for (int k = 0; k < kCount; ++k) {
      q.push_back(Vector::NullaryExpr(3, [&] { return u(rng); }));
      v.push_back(Vector::NullaryExpr(3, [&] { return u(rng); }));
      a.push_back(Vector::NullaryExpr(3, [&] { return u(rng); }));
    }
  }
};
const Inputs& inputs() {
  static const Inputs in;
  return in;
}

void BM_Anchor_InverseDynamics(benchmark::State& state) {
  safetwist::benchmarks::runInverseDynamicsAnchor(state, inputs().q, inputs().v, inputs().a);
}
BENCHMARK(BM_Anchor_InverseDynamics);

void BM_ControllerStep(benchmark::State& state) {
  safetwist::control::AdaptiveSuperTwisting controller(
      paperRobot(), safetwist::control::AdaptiveSuperTwistingGains::defaults(3));
  Vector tau(3);
  int k = 0;
  for (auto _ : state) {
    const int j = (k + 1) % Inputs::kCount;
    controller.step({inputs().q[k], inputs().v[k], inputs().q[j], inputs().v[j], inputs().a[j]},
                    1e-3, tau);
    benchmark::DoNotOptimize(tau.data());
    k = j;
  }
}
BENCHMARK(BM_ControllerStep);

void BM_ReferenceShaperStep(benchmark::State& state) {
  // The paper's two constraints; about half of the random q_d lie outside the set.
  safetwist::safety::ReferenceShaper shaper(safetwist::safety::LinearConstraintSet(
      3, {{Eigen::Vector3d(1, 1, 1), -3.0, 0.1}, {Eigen::Vector3d(-1, -1, -1), -3.0, 0.1}}));
  Vector qr(3), vr(3), ar(3);
  int k = 0;
  for (auto _ : state) {
    shaper.shape(inputs().q[k], inputs().v[k], inputs().a[k], qr, vr, ar);
    benchmark::DoNotOptimize(qr.data());
    k = (k + 1) % Inputs::kCount;
  }
}
BENCHMARK(BM_ReferenceShaperStep);

void BM_ForwardDynamics(benchmark::State& state) {
  auto robot = paperRobot();
  Vector acc(3);
  int k = 0;
  for (auto _ : state) {
    robot->forwardDynamics(inputs().q[k], inputs().v[k], inputs().a[k], acc);
    benchmark::DoNotOptimize(acc.data());
    k = (k + 1) % Inputs::kCount;
  }
}
BENCHMARK(BM_ForwardDynamics);

void BM_SimulatorTick_PaperScenario(benchmark::State& state) {
  // One whole tick of scenarios/paper.yaml: trajectory, safety layer, controller, four
  // forward-dynamics calls of RK4, log. The 70 s run restarts when it ends.
  const auto scenario = safetwist::scenario::loadScenario(std::string(SAFETWIST_SOURCE_DIR) +
                                                          "/scenarios/paper.yaml");
  auto sim = scenario.makeSimulator();
  for (auto _ : state) {
    if (sim->done()) {
      state.PauseTiming();
      sim = scenario.makeSimulator();
      state.ResumeTiming();
    }
    benchmark::DoNotOptimize(sim->step());
  }
}
BENCHMARK(BM_SimulatorTick_PaperScenario);

}  // namespace

int main(int argc, char** argv) {
  return safetwist::benchmarks::runWithRatios(argc, argv, "BM_Anchor_InverseDynamics");
}
