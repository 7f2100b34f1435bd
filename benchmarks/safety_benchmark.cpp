// Timings of the CBF safety filter and of its QP, as ratios against a named anchor measured
// in the same run: one inverse-dynamics call of the paper's 3R model (as in
// control_loop_benchmark). The QP min ||x - x_t||^2 s.t. G x <= g is solved by CbfQp (the
// dual active-set projector with rows set in place) and by NLopt's SLSQP (objective and
// constraints with gradients, xtol_rel 1e-10, the optimiser object built once) on the same
// problems (tests/safety/slsqp_qp.hpp, shared with the tests):
//   3 x 2:  the filter's own rows (3) on the paper's arm at random states;
//   7 x 14: a box on each of 7 joints, rows +-(M^-1 e_j)^T with a random SPD M (the CBF rows
//           of joint limits), random feasible bounds.
//
//   build/benchmarks/safety_benchmark --benchmark_repetitions=9
//
// prints Google Benchmark's table and then, per benchmark, median time / median anchor time.
// The SLSQP benchmarks report max_rel_diff, the largest ||x_slsqp - x_cbfqp|| / (1 + ||x||)
// over their problems, so that the two are known to solve the same QPs.
#include <algorithm>
#include <memory>
#include <random>
#include <vector>

#include <Eigen/LU>
#include <benchmark/benchmark.h>

#include "safetwist/model/planar3r_lumped.hpp"
#include "safetwist/safety/cbf_qp.hpp"
#include "safetwist/safety/cbf_qp_filter.hpp"
#include "safetwist/safety/reference_governor.hpp"
#include "safetwist/safety/reference_shaper.hpp"
#include "safetwist/trajectory/paper_trajectory.hpp"

#include "ratio_reporter.hpp"
#include "safety/slsqp_qp.hpp"

namespace {

using safetwist::Matrix;
using safetwist::Vector;
namespace model = safetwist::model;
namespace safety = safetwist::safety;

constexpr int kCount = 256;

safety::LinearConstraintSet paperConstraints() {
  return safety::LinearConstraintSet(
      3, {{Eigen::Vector3d(1, 1, 1), -3.0, 0.1}, {Eigen::Vector3d(-1, -1, -1), -3.0, 0.1}});
}

std::unique_ptr<model::Planar3rLumped> paperRobot() {
  return std::make_unique<model::Planar3rLumped>(model::Planar3rLumped::paper());
}

Vector uniformVector(std::mt19937& rng, int n, double low, double high) {
  std::uniform_real_distribution<double> u(low, high);
  return Vector::NullaryExpr(n, [&] { return u(rng); });
}

/// Filter inputs: states near the paper's bound q1 + q2 + q3 = 2.9, so that the condition
/// binds for about a quarter of them (the active_share counter).
struct FilterInputs {
  std::vector<Vector> q, v, tau;
  FilterInputs() {
    std::mt19937 rng(1);
    for (int k = 0; k < kCount; ++k) {
      q.push_back(uniformVector(rng, 3, 0.5, 1.0));
      v.push_back(uniformVector(rng, 3, -1.0, 1.0));
      tau.push_back(uniformVector(rng, 3, -20.0, 20.0));
    }
  }
};
const FilterInputs& filterInputs() {
  static const FilterInputs in;
  return in;
}

struct Qp {
  Matrix G;
  Vector g, target;
};

/// The filter's rows (3) at the filter inputs.
std::vector<Qp> filterQps() {
  safety::CbfQpFilter filter(paperConstraints(), paperRobot());
  std::vector<Qp> qps;
  Vector tau(3);
  for (int k = 0; k < kCount; ++k) {
    const FilterInputs& in = filterInputs();
    filter.filter(in.q[k], in.v[k], in.tau[k], tau);
    qps.push_back({filter.conditionMatrix(), filter.conditionBound(), in.tau[k]});
  }
  return qps;
}

/// Joint boxes on 7 joints: G = [M^-1; -M^-1], M random SPD, g such that a random x0 is
/// feasible, target x0 + noise (some rows bind).
std::vector<Qp> boxQps() {
  constexpr int n = 7;
  std::mt19937 rng(2);
  std::vector<Qp> qps;
  for (int k = 0; k < kCount; ++k) {
    const Matrix A = uniformVector(rng, n * n, -1.0, 1.0).reshaped(n, n);
    const Matrix mass = A * A.transpose() + 0.5 * Matrix::Identity(n, n);
    const Matrix inverse = mass.inverse();
    Qp qp{Matrix(2 * n, n), Vector(2 * n), Vector(n)};
    qp.G << inverse, -inverse;
    const Vector x0 = uniformVector(rng, n, -5.0, 5.0);
    qp.g = qp.G * x0 + uniformVector(rng, 2 * n, 0.0, 1.0);
    qp.target = x0 + uniformVector(rng, n, -10.0, 10.0);
    qps.push_back(qp);
  }
  return qps;
}

const std::vector<Qp>& qps(int n) {
  static const std::vector<Qp> small = filterQps(), large = boxQps();
  return n == 3 ? small : large;
}

void BM_Anchor_InverseDynamics(benchmark::State& state) {
  const FilterInputs& in = filterInputs();  // tau serves as the acceleration
  safetwist::benchmarks::runInverseDynamicsAnchor(state, in.q, in.v, in.tau);
}
BENCHMARK(BM_Anchor_InverseDynamics);

void BM_CbfQpFilter_Paper3R(benchmark::State& state) {
  safety::CbfQpFilter filter(paperConstraints(), paperRobot());
  const FilterInputs& in = filterInputs();
  Vector tau(3);
  int k = 0, active = 0;
  for (auto _ : state) {
    filter.filter(in.q[k], in.v[k], in.tau[k], tau);
    benchmark::DoNotOptimize(tau.data());
    active += filter.activeCount() > 0;
    k = (k + 1) % kCount;
  }
  state.counters["active_share"] =
      static_cast<double>(active) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_CbfQpFilter_Paper3R);

void qpByProjector(benchmark::State& state, int n) {
  const std::vector<Qp>& problems = qps(n);
  safety::CbfQp qp(n, static_cast<int>(problems[0].g.size()), 1e6);
  int k = 0;
  for (auto _ : state) {
    qp.solve(problems[k].G, problems[k].g, problems[k].target);
    benchmark::DoNotOptimize(qp.solution().data());
    k = (k + 1) % kCount;
  }
}

void qpBySlsqp(benchmark::State& state, int n) {
  const std::vector<Qp>& problems = qps(n);
  const int r = static_cast<int>(problems[0].g.size());
  safetwist::testing::SlsqpQp slsqp(n, r, /*xtol_rel=*/1e-10, /*constraint_tolerance=*/1e-10);
  int k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(slsqp.solve(problems[k].G, problems[k].g, problems[k].target));
    k = (k + 1) % kCount;
  }
  // Same answers as the projector?
  safety::CbfQp qp(n, r, 1e6);
  double max_difference = 0.0;
  for (const Qp& problem : problems) {
    slsqp.solve(problem.G, problem.g, problem.target);
    qp.solve(problem.G, problem.g, problem.target);
    max_difference = std::max(
        max_difference, (slsqp.solution() - qp.solution()).norm() / (1.0 + qp.solution().norm()));
  }
  state.counters["max_rel_diff"] = max_difference;
}

void BM_Qp3x2_CbfQpProjector(benchmark::State& state) { qpByProjector(state, 3); }
void BM_Qp3x2_NloptSlsqp(benchmark::State& state) { qpBySlsqp(state, 3); }
void BM_Qp7x14_CbfQpProjector(benchmark::State& state) { qpByProjector(state, 7); }
void BM_Qp7x14_NloptSlsqp(benchmark::State& state) { qpBySlsqp(state, 7); }
BENCHMARK(BM_Qp3x2_CbfQpProjector);
BENCHMARK(BM_Qp3x2_NloptSlsqp);
BENCHMARK(BM_Qp7x14_CbfQpProjector);
BENCHMARK(BM_Qp7x14_NloptSlsqp);

/// The paper's q_d, q_d', q_d'' at every tick of its 70 s at 1 kHz.
struct PaperDesired {
  std::vector<Vector> q, v, a;
  PaperDesired() {
    safetwist::trajectory::PaperTrajectory trajectory(Eigen::Vector3d(1.5, 0.6, 0.9));
    for (int k = 0; k <= 70000; ++k) {
      q.emplace_back(3);
      v.emplace_back(3);
      a.emplace_back(3);
      trajectory.sample(k * 1e-3, q.back(), v.back(), a.back());
    }
  }
};
const PaperDesired& paperDesired() {
  static const PaperDesired desired;
  return desired;
}

safety::LinearConstraintSet paperSet() {
  return safety::LinearConstraintSet(
      3, {{Eigen::Vector3d(1, 1, 1), -3.0, 0.1}, {Eigen::Vector3d(-1, -1, -1), -3.0, 0.1}});
}

/// One tick of a reference stage along the paper's trajectory (restarting after 70 s), the
/// per-tick cost of the safety layer in the paper's run.
template <class Stage>
void referenceStageAlongThePaperTrajectory(benchmark::State& state, Stage& stage) {
  const PaperDesired& d = paperDesired();
  Vector qr(3), vr(3), ar(3);
  std::size_t k = 0;
  for (auto _ : state) {
    stage.shape(d.q[k], d.v[k], d.a[k], qr, vr, ar);
    benchmark::DoNotOptimize(qr.data());
    if (++k == d.q.size()) k = 0;
  }
}

void BM_ReferenceShaper_PaperTrajectory(benchmark::State& state) {
  safety::ReferenceShaper shaper(paperSet());
  referenceStageAlongThePaperTrajectory(state, shaper);
}
BENCHMARK(BM_ReferenceShaper_PaperTrajectory);

void BM_ReferenceGovernor_PaperTrajectory(benchmark::State& state) {
  const auto settings = safety::ReferenceGovernorSettings::defaults(1e-3);
  safety::ReferenceGovernor governor(safety::ReferenceConstraintSet(paperSet()), settings);
  referenceStageAlongThePaperTrajectory(state, governor);
}
BENCHMARK(BM_ReferenceGovernor_PaperTrajectory);

}  // namespace

int main(int argc, char** argv) {
  return safetwist::benchmarks::runWithRatios(argc, argv, "BM_Anchor_InverseDynamics");
}
