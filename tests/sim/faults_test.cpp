// Measurement and actuation faults of the simulator (issue 4): each is checked exactly where
// it is exact, statistically (with stated bounds) where it is random, and each is shown to
// change the run, so that a simulator that ignored it fails here.

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>

#include <gtest/gtest.h>

#include "safetwist/sim/simulator.hpp"

#include "sim/loop_setup.hpp"
#include "support/allocation_counter.hpp"
#include "support/diagonal_model.hpp"

namespace safetwist::sim {
namespace {

using test::LoopSetup;
using test::makeSimulator;

/// Per tick k (column k): what the controller saw and the torques, read after step().
struct Trace {
  Matrix q, q_dot, q_m, q_dot_m, computed, applied;  // 2 x ticks; q, q_dot true, at tick k
  long ticks = 0;
};

Trace record(Simulator& sim) {
  Trace tr;
  const long n = sim.tickCount();
  for (Matrix* m : {&tr.q, &tr.q_dot, &tr.q_m, &tr.q_dot_m, &tr.computed, &tr.applied}) {
    m->resize(sim.dof(), n);
  }
  for (long k = 0; k < n; ++k) {
    tr.q.col(k) = sim.position();
    tr.q_dot.col(k) = sim.velocity();
    const Status s = sim.step();
    EXPECT_TRUE(s == Status::kOk || Simulator::isWarning(s)) << "tick " << k;
    tr.q_m.col(k) = sim.measuredPosition();
    tr.q_dot_m.col(k) = sim.measuredVelocity();
    tr.computed.col(k) = sim.computedTorque();
    tr.applied.col(k) = sim.appliedTorque();
  }
  tr.ticks = n;
  return tr;
}

/// True when the two logs hold the same doubles bit for bit.
bool sameLog(const SimulationLog& a, const SimulationLog& b) {
  if (a.rows() != b.rows() || a.columns() != b.columns()) return false;
  for (long r = 0; r < a.rows(); ++r) {
    for (int c = 0; c < static_cast<int>(a.columns().size()); ++c) {
      const double x = a.at(r, c), y = b.at(r, c);
      if (std::bit_cast<std::uint64_t>(x) != std::bit_cast<std::uint64_t>(y)) return false;
    }
  }
  return true;
}

TEST(Faults, OffByDefaultTheControllerSeesTheTrueStateAndThePlantGetsTheComputedTorque) {
  LoopSetup setup;
  auto sim = makeSimulator(setup);
  const Trace tr = record(sim);
  EXPECT_EQ(tr.q_m, tr.q);
  EXPECT_EQ(tr.q_dot_m, tr.q_dot);
  EXPECT_EQ(tr.applied, tr.computed);
  // All-zero vectors and infinite limits are "off" too: the same log bit for bit.
  LoopSetup zeros;
  zeros.measurement.position_noise = Vector::Zero(2);
  zeros.measurement.velocity_noise = Vector::Zero(2);
  zeros.measurement.position_resolution = Vector::Zero(2);
  zeros.actuation.torque_limit = Vector::Constant(2, std::numeric_limits<double>::infinity());
  zeros.seed = 99;
  auto off = makeSimulator(zeros);
  ASSERT_EQ(off.run(), Status::kOk);
  EXPECT_TRUE(sameLog(off.log(), sim.log()));
}

TEST(Faults, ADelayShiftsTheAppliedTorqueByExactlyItsTicks) {
  for (int delay : {1, 3}) {
    SCOPED_TRACE(delay);
    LoopSetup setup;
    setup.actuation.delay_ticks = delay;
    auto sim = makeSimulator(setup);
    const Trace tr = record(sim);
    for (long k = 0; k < tr.ticks; ++k) {
      if (k < delay) {
        EXPECT_TRUE(tr.applied.col(k).isZero(0.0)) << "tick " << k;
      } else {
        ASSERT_EQ(tr.applied.col(k), tr.computed.col(k - delay)) << "tick " << k;
      }
      // the log's tau columns hold the applied torque
      EXPECT_EQ(sim.log().at(k, sim.log().tau()), tr.applied(0, k));
      EXPECT_EQ(sim.log().at(k, sim.log().tau() + 1), tr.applied(1, k));
    }
    // Tick 0 sees the same state as the undelayed run, so it computes the same torque bit
    // for bit; the plant then gets 0 instead of it, so the state after tick 0 differs.
    LoopSetup plain;
    auto undelayed = makeSimulator(plain);
    const Trace ref = record(undelayed);
    EXPECT_EQ(tr.computed.col(0), ref.computed.col(0));
    EXPECT_FALSE(ref.computed.col(0).isZero(0.0));
    EXPECT_NE(tr.q_dot.col(1), ref.q_dot.col(1));
  }
}

TEST(Faults, ThePlantGetsTheDelayedTorque) {
  // A plant with q'' = (tau - d q') / m and no gravity, at rest: with a 1-tick delay it gets
  // tau = 0 over the first period and stays exactly at rest; without the delay it moves.
  auto run = [](int delay) {
    SimulationSettings settings;
    settings.duration = 0.01;
    settings.q0 = Eigen::Vector2d(0.1, -0.2);
    settings.q_dot0 = Eigen::Vector2d::Zero();
    settings.actuation.delay_ticks = delay;
    auto plant = [] {
      return std::make_unique<testing::DiagonalModel>(Eigen::Vector2d(1.0, 2.0),
                                                      Eigen::Vector2d(0.1, 0.1));
    };
    Simulator sim(
        plant(),
        std::make_unique<trajectory::PaperTrajectory>(Eigen::Vector2d(0.5, 0.3), 0.2, M_PI / 2, 2),
        safety::LinearConstraintSet(2, {}), SafetyStages{},
        std::make_unique<control::AdaptiveSuperTwisting>(
            plant(), control::AdaptiveSuperTwistingGains::defaults(2)),
        nullptr, settings);
    EXPECT_EQ(sim.step(), Status::kOk);
    EXPECT_FALSE(sim.computedTorque().isZero(0.0));
    Vector x(4);
    x << sim.position(), sim.velocity();
    return x;
  };
  const Vector rest = (Vector(4) << 0.1, -0.2, 0.0, 0.0).finished();
  EXPECT_EQ(run(1), rest);
  EXPECT_NE(run(0), rest);
}

TEST(Faults, SaturationClampsEachJointAtItsLimitAndLeavesSmallerTorquesAlone) {
  LoopSetup setup;
  setup.actuation.torque_limit = Eigen::Vector2d(3.0, 1.0);
  auto sim = makeSimulator(setup);
  const Trace tr = record(sim);
  long clamped = 0, passed = 0;
  for (long k = 0; k < tr.ticks; ++k) {
    for (int j = 0; j < 2; ++j) {
      const double limit = setup.actuation.torque_limit[j];
      const double tau = tr.computed(j, k), applied = tr.applied(j, k);
      EXPECT_LE(std::abs(applied), limit);
      if (std::abs(tau) > limit) {
        ASSERT_EQ(applied, std::copysign(limit, tau)) << "tick " << k << " joint " << j;
        ++clamped;
      } else {
        ASSERT_EQ(applied, tau) << "tick " << k << " joint " << j;
        ++passed;
      }
    }
  }
  // Both branches are exercised (the limits are chosen inside the torque range of the run).
  EXPECT_GT(clamped, 20);
  EXPECT_GT(passed, 20);
}

TEST(Faults, PositionAndVelocityNoiseHaveTheirStandardDeviationZeroMeanAndNoMemory) {
  // N = 10001 draws per joint. For Gaussian w with std s: the sample mean has standard error
  // s / sqrt(N), the sample std s / sqrt(2 (N - 1)), the lag-1 sample autocorrelation
  // 1 / sqrt(N); each is checked to 5 standard errors (a false failure has probability
  // below 1e-5 per check).
  LoopSetup setup;
  setup.duration = 10.0;
  setup.measurement.position_noise = Eigen::Vector2d(1e-4, 3e-4);
  setup.measurement.velocity_noise = Eigen::Vector2d(2e-3, 1e-3);
  setup.seed = 7;
  auto sim = makeSimulator(setup);
  const Trace tr = record(sim);
  const double n = static_cast<double>(tr.ticks);
  auto check = [&](const Matrix& w, const Vector& std_dev, const char* what) {
    for (int j = 0; j < 2; ++j) {
      SCOPED_TRACE(std::string(what) + " joint " + std::to_string(j));
      const double s = std_dev[j];
      const double mean = w.row(j).mean();
      const double sample_std = std::sqrt((w.row(j).array() - mean).square().sum() / (n - 1.0));
      EXPECT_LE(std::abs(mean), 5.0 * s / std::sqrt(n));
      EXPECT_LE(std::abs(sample_std - s), 5.0 * s / std::sqrt(2.0 * (n - 1.0)));
      const auto centred = (w.row(j).array() - mean).eval();
      const double lag1 =
          (centred.head(tr.ticks - 1) * centred.tail(tr.ticks - 1)).sum() / centred.square().sum();
      EXPECT_LE(std::abs(lag1), 5.0 / std::sqrt(n));
    }
  };
  check(tr.q_m - tr.q, setup.measurement.position_noise, "q_m - q");
  check(tr.q_dot_m - tr.q_dot, setup.measurement.velocity_noise, "q'_m - q'");
  // The log's q and dq columns are the true state, not the measured one.
  const SimulationLog& log = sim.log();
  for (long k : {0L, 1L, 5000L, tr.ticks - 1}) {
    EXPECT_EQ(log.at(k, log.q()), tr.q(0, k));
    EXPECT_EQ(log.at(k, log.qDot() + 1), tr.q_dot(1, k));
    EXPECT_NE(log.at(k, log.q()), tr.q_m(0, k));
  }
}

TEST(Faults, NoiseIsDeterministicPerSeedAndItsStreamsAreIndependent) {
  LoopSetup setup;
  setup.measurement.position_noise = Eigen::Vector2d(1e-3, 1e-3);
  setup.measurement.velocity_noise = Eigen::Vector2d(1e-2, 1e-2);
  setup.seed = 42;
  auto a = makeSimulator(setup);
  auto b = makeSimulator(setup);
  ASSERT_EQ(a.run(), Status::kOk);
  ASSERT_EQ(b.run(), Status::kOk);
  EXPECT_TRUE(sameLog(a.log(), b.log()));
  setup.seed = 43;
  auto c = makeSimulator(setup);
  ASSERT_EQ(c.run(), Status::kOk);
  EXPECT_FALSE(sameLog(a.log(), c.log()));
  // The position noise does not depend on whether velocity noise is drawn: q_m - q is the
  // same noise sequence (up to the rounding of q + w, as q differs between the runs).
  setup.seed = 42;
  auto with_velocity = makeSimulator(setup);
  setup.measurement.velocity_noise.resize(0);
  auto without_velocity = makeSimulator(setup);
  const Trace t1 = record(with_velocity), t2 = record(without_velocity);
  EXPECT_NE(t1.q, t2.q);
  EXPECT_LE(((t1.q_m - t1.q) - (t2.q_m - t2.q)).cwiseAbs().maxCoeff(), 1e-15);
}

TEST(Faults, QuantisationGivesMultiplesOfTheResolutionWithinHalfAQuantum) {
  LoopSetup setup;
  setup.measurement.position_resolution = Eigen::Vector2d(2.0 * M_PI / 4096, 1e-3);
  auto sim = makeSimulator(setup);
  const Trace tr = record(sim);
  for (long k = 0; k < tr.ticks; ++k) {
    for (int j = 0; j < 2; ++j) {
      const double r = setup.measurement.position_resolution[j];
      const double qm = tr.q_m(j, k);
      // an integer multiple of r (r * round(q_m / r) reproduces q_m exactly) ...
      ASSERT_EQ(qm, r * std::round(qm / r)) << "tick " << k << " joint " << j;
      // ... and the nearest one to q: |q_m - q| <= r / 2 (up to the rounding of r * m)
      ASSERT_LE(std::abs(qm - tr.q(j, k)), 0.5 * r + 1e-15) << "tick " << k << " joint " << j;
    }
  }
  EXPECT_EQ(tr.q_dot_m, tr.q_dot);  // the velocity is still measured directly
}

TEST(Faults, FiniteDifferenceVelocityIsTheDifferenceOfMeasuredPositions) {
  LoopSetup setup;
  setup.measurement.velocity_from_differences = true;
  setup.measurement.position_noise = Eigen::Vector2d(1e-4, 1e-4);
  setup.measurement.position_resolution = Eigen::Vector2d(1e-4, 1e-4);
  setup.measurement.velocity_noise = Eigen::Vector2d(1.0, 1.0);  // not used with differences
  auto sim = makeSimulator(setup);
  const Trace tr = record(sim);
  const double dt = sim.controlPeriod();
  EXPECT_TRUE(tr.q_dot_m.col(0).isZero(0.0));
  for (long k = 1; k < tr.ticks; ++k) {
    for (int j = 0; j < 2; ++j) {
      ASSERT_EQ(tr.q_dot_m(j, k), (tr.q_m(j, k) - tr.q_m(j, k - 1)) / dt)
          << "tick " << k << " joint " << j;
    }
  }
}

TEST(Faults, EachFaultChangesTheRun) {
  LoopSetup plain;
  auto reference = makeSimulator(plain);
  ASSERT_EQ(reference.run(), Status::kOk);
  const auto faults = std::vector<std::pair<const char*, void (*)(LoopSetup&)>>{
      {"position_noise",
       [](LoopSetup& s) { s.measurement.position_noise = Eigen::Vector2d(1e-4, 0.0); }},
      {"velocity_noise",
       [](LoopSetup& s) { s.measurement.velocity_noise = Eigen::Vector2d(0.0, 1e-3); }},
      {"position_resolution",
       [](LoopSetup& s) { s.measurement.position_resolution = Eigen::Vector2d(1e-3, 0.0); }},
      {"velocity_from_differences",
       [](LoopSetup& s) { s.measurement.velocity_from_differences = true; }},
      {"torque_limit",
       [](LoopSetup& s) {
         s.actuation.torque_limit = Eigen::Vector2d(std::numeric_limits<double>::infinity(), 1.0);
       }},
      {"delay_ticks", [](LoopSetup& s) { s.actuation.delay_ticks = 1; }},
  };
  for (const auto& [name, apply] : faults) {
    SCOPED_TRACE(name);
    LoopSetup setup;
    apply(setup);
    auto sim = makeSimulator(setup);
    ASSERT_EQ(sim.run(), Status::kOk);
    // the true trajectory of the plant differs
    bool differs = false;
    const SimulationLog& a = sim.log();
    const SimulationLog& b = reference.log();
    for (long k = 0; k < a.rows() && !differs; ++k) differs = a.at(k, a.q()) != b.at(k, b.q());
    EXPECT_TRUE(differs);
  }
}

TEST(Faults, StepAllocatesNothingWithEveryFaultOn) {
  std::vector<std::unique_ptr<Disturbance>> terms;
  terms.push_back(std::make_unique<RandomTorqueDisturbance>(2, Eigen::Vector2d(0.2, 0.1), 5.0, 3));
  terms.push_back(std::make_unique<StepDisturbance>(
      2, std::vector<StepTerm>{{0.5, Eigen::Vector2d(0.1, -0.1)}}));
  const NormBoundedDisturbance disturbance(std::make_unique<SumDisturbance>(2, std::move(terms)),
                                           0.25);
  for (bool differences : {false, true}) {
    SCOPED_TRACE(differences);
    LoopSetup setup;
    setup.disturbance = &disturbance;
    setup.measurement.position_noise = Eigen::Vector2d(1e-4, 1e-4);
    setup.measurement.velocity_noise = Eigen::Vector2d(1e-3, 1e-3);
    setup.measurement.position_resolution = Eigen::Vector2d(1e-4, 1e-4);
    setup.measurement.velocity_from_differences = differences;
    setup.actuation.torque_limit = Eigen::Vector2d(3.0, 1.0);
    setup.actuation.delay_ticks = 2;
    setup.seed = 5;
    auto sim = makeSimulator(setup);
    for (int k = 0; k < 10; ++k) sim.step();  // warm-up
    testing::AllocationScope scope;
    for (int k = 0; k < 1500; ++k) sim.step();
    EXPECT_EQ(scope.count(), 0u);
  }
}

}  // namespace
}  // namespace safetwist::sim
