#include "safetwist/sim/simulator.hpp"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "safetwist/common/error.hpp"
#include "safetwist/sim/metrics.hpp"

#include "sim/loop_setup.hpp"
#include "support/allocation_counter.hpp"

namespace safetwist::sim {
namespace {

using test::LoopSetup;
using test::makeSimulator;
using test::twoLinkArm;

Vector finalState(Simulator& sim) {
  EXPECT_EQ(sim.run(), Status::kOk);
  Vector x(4);
  x << sim.position(), sim.velocity();
  return x;
}

TEST(Simulator, TicksAndLogLayout) {
  LoopSetup setup;
  auto sim = makeSimulator(setup);
  ASSERT_EQ(sim.run(), Status::kOk);
  const SimulationLog& log = sim.log();
  // Ticks at t = 0, 1 ms, ..., 2 s: 2001 rows.
  ASSERT_EQ(log.rows(), 2001);
  EXPECT_EQ(log.columns().size(), 1u + 9 * 2 + 2);
  EXPECT_EQ(log.columns()[log.q()], "q1");
  EXPECT_EQ(log.columns()[log.qDot() + 1], "q_dot2");
  EXPECT_EQ(log.columns()[log.qd()], "qd1");
  EXPECT_EQ(log.columns()[log.qr() + 1], "qr2");
  EXPECT_EQ(log.columns()[log.gamma() + 1], "gamma2");
  EXPECT_EQ(log.columns()[log.phi() + 1], "phi2");
  EXPECT_DOUBLE_EQ(log.at(1000, log.time()), 1.0);
  EXPECT_EQ(log.at(0, log.q()), 0.1);
  EXPECT_EQ(log.at(0, log.q() + 1), -0.2);
  for (long k : {0L, 500L, 2000L}) {
    const double s = log.at(k, log.q()) + log.at(k, log.q() + 1);
    EXPECT_NEAR(log.at(k, log.phi()), s - 1.0, 1e-15);
    EXPECT_NEAR(log.at(k, log.phi() + 1), -s - 1.0, 1e-15);
    // e = q - q_r in the log.
    EXPECT_NEAR(log.at(k, log.error()), log.at(k, log.q()) - log.at(k, log.qr()), 1e-15);
  }
}

TEST(Simulator, WithoutShapingTheReferenceIsTheDesiredTrajectory) {
  LoopSetup setup;
  setup.shaping = false;
  auto sim = makeSimulator(setup);
  ASSERT_EQ(sim.run(), Status::kOk);
  const auto& log = sim.log();
  bool outside = false;
  for (long k = 0; k < log.rows(); ++k) {
    for (int j = 0; j < 2; ++j) EXPECT_EQ(log.at(k, log.qr() + j), log.at(k, log.qd() + j));
    outside |= std::abs(log.at(k, log.qd()) + log.at(k, log.qd() + 1)) > 0.95;
  }
  EXPECT_TRUE(outside) << "the test trajectory should leave the tightened set";
  // With shaping, q_r stays in the tightened set |q1 + q2| <= 0.95.
  LoopSetup shaped;
  auto sim2 = makeSimulator(shaped);
  ASSERT_EQ(sim2.run(), Status::kOk);
  for (long k = 0; k < sim2.log().rows(); ++k) {
    EXPECT_LE(std::abs(sim2.log().at(k, log.qr()) + sim2.log().at(k, log.qr() + 1)), 0.95 + 1e-12);
  }
}

TEST(Simulator, ATorqueStageFiltersTheControllerTorqueAndKeepsTheConstraint) {
  // No reference stage: the controller tracks q_d, which leaves the set; the CBF filter on
  // the exact model and without disturbance keeps h = -(phi + delta) >= 0 up to the
  // sampling of tau (a few 1e-3 here).
  LoopSetup setup;
  setup.cbf = true;
  setup.disturbed = false;
  auto sim = makeSimulator(setup);
  ASSERT_EQ(sim.torqueStage()->typeName(), std::string("cbf_qp"));
  ASSERT_EQ(sim.referenceStage(), nullptr);
  ASSERT_EQ(sim.run(), Status::kOk);
  const auto& log = sim.log();
  double worst = -1.0;
  bool outside = false;
  for (long k = 0; k < log.rows(); ++k) {
    for (int j = 0; j < 2; ++j) EXPECT_EQ(log.at(k, log.qr() + j), log.at(k, log.qd() + j));
    worst = std::max({worst, log.at(k, log.phi()), log.at(k, log.phi() + 1)});
    outside |= std::abs(log.at(k, log.qd()) + log.at(k, log.qd() + 1)) > 1.0;
  }
  EXPECT_TRUE(outside) << "q_d should leave the hard set";
  EXPECT_LE(worst, -0.05 + 5e-3);
  // The same run without any stage crosses the hard bound.
  LoopSetup open;
  open.shaping = false;
  open.disturbed = false;
  auto unsafe = makeSimulator(open);
  ASSERT_EQ(unsafe.run(), Status::kOk);
  double unsafe_worst = -1.0;
  for (long k = 0; k < unsafe.log().rows(); ++k) {
    unsafe_worst = std::max(unsafe_worst, unsafe.log().at(k, log.phi()));
  }
  EXPECT_GT(unsafe_worst, 0.1);
  // The tick with the filter allocates nothing either.
  auto again = makeSimulator(setup);
  for (int k = 0; k < 10; ++k) again.step();
  testing::AllocationScope scope;
  for (int k = 0; k < 1500; ++k) again.step();
  EXPECT_EQ(scope.count(), 0u);
}

TEST(Simulator, Rk4SubstepsConvergeAtFourthOrderAndEulerAtFirst) {
  // The controller holds tau over each 1 ms period, so refining the plant integration
  // (substeps) converges to the exact sampled-data closed loop. A reference with 64 RK4
  // substeps stands for the exact solution. Halving the step divides the RK4 error by
  // about 2^4 = 16 and the Euler error by about 2.
  auto run = [](Integrator integrator, int substeps) {
    LoopSetup s;
    s.integrator = integrator;
    s.substeps = substeps;
    s.duration = 0.5;
    auto sim = makeSimulator(s);
    return finalState(sim);
  };
  const Vector exact = run(Integrator::kRk4, 64);
  const double rk1 = (run(Integrator::kRk4, 1) - exact).norm();
  const double rk2 = (run(Integrator::kRk4, 2) - exact).norm();
  const double eu4 = (run(Integrator::kEuler, 4) - exact).norm();
  const double eu8 = (run(Integrator::kEuler, 8) - exact).norm();
  EXPECT_GT(rk1 / rk2, 10.0);
  EXPECT_LT(rk1 / rk2, 25.0);
  EXPECT_GT(eu4 / eu8, 1.6);
  EXPECT_LT(eu4 / eu8, 2.5);
  EXPECT_LT(rk1, eu8);
}

TEST(Simulator, StepAllocatesNothing) {
  LoopSetup setup;
  auto sim = makeSimulator(setup);
  for (int k = 0; k < 10; ++k) sim.step();  // warm-up
  std::size_t allocations = 0;
  {
    testing::AllocationScope scope;
    for (int k = 0; k < 1500; ++k) sim.step();  // crosses the active-set changes
    allocations = scope.count();
  }
  EXPECT_EQ(allocations, 0u);
}

TEST(Simulator, RejectsBadSettings) {
  auto expectThrow = [](auto change, const char* needle) {
    SimulationSettings settings;
    settings.q0 = Eigen::Vector2d::Zero();
    settings.q_dot0 = Eigen::Vector2d::Zero();
    change(settings);
    try {
      Simulator sim(std::make_unique<model::PlanarArm>(twoLinkArm()),
                    std::make_unique<trajectory::PaperTrajectory>(Eigen::Vector2d(0.5, 0.3)),
                    safety::LinearConstraintSet(2, {}), SafetyStages{},
                    std::make_unique<control::AdaptiveSuperTwisting>(
                        std::make_unique<model::PlanarArm>(twoLinkArm()),
                        control::AdaptiveSuperTwistingGains::defaults(2)),
                    nullptr, settings);
      FAIL() << "expected ConfigError about " << needle;
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  expectThrow([](SimulationSettings& s) { s.duration = 0.0; }, "duration");
  expectThrow([](SimulationSettings& s) { s.control_rate = -1.0; }, "control_rate");
  // The numbers as given (formatNumber), not rounded to 6 decimals ("-0.000000").
  expectThrow([](SimulationSettings& s) { s.duration = -2.5e-7; },
              "duration: expected a finite number > 0, got -2.5e-07");
  expectThrow([](SimulationSettings& s) { s.control_rate = -1e-300; },
              "control_rate: expected a finite number > 0, got -1e-300");
  expectThrow([](SimulationSettings& s) { s.substeps = 0; }, "substeps");
  expectThrow([](SimulationSettings& s) { s.q0 = Vector::Zero(3); }, "initial_state.q");
  expectThrow([](SimulationSettings& s) { s.q_dot0 = Vector::Zero(1); }, "initial_state.q_dot");
  // Measurement and actuation faults (issue 4): sizes, signs, finiteness.
  const double inf = std::numeric_limits<double>::infinity();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  expectThrow([](SimulationSettings& s) { s.measurement.position_noise = Vector::Zero(3); },
              "measurement.position_noise: expected 2 values (one per joint), got 3");
  expectThrow(
      [](SimulationSettings& s) { s.measurement.position_noise = Eigen::Vector2d(0.1, -1e-3); },
      "measurement.position_noise: expected finite numbers >= 0");
  expectThrow(
      [&](SimulationSettings& s) { s.measurement.velocity_noise = Eigen::Vector2d(inf, 0.0); },
      "measurement.velocity_noise: expected finite numbers >= 0");
  expectThrow([](SimulationSettings& s) { s.measurement.velocity_noise = Vector::Zero(1); },
              "measurement.velocity_noise: expected 2 values (one per joint), got 1");
  expectThrow(
      [&](SimulationSettings& s) {
        s.measurement.position_resolution = Eigen::Vector2d(nan, 1e-3);
      },
      "measurement.position_resolution: expected finite numbers >= 0");
  expectThrow([](SimulationSettings& s) { s.measurement.position_resolution = Vector::Zero(3); },
              "measurement.position_resolution: expected 2 values (one per joint)");
  expectThrow([](SimulationSettings& s) { s.actuation.torque_limit = Eigen::Vector2d(1.0, 0.0); },
              "actuation.torque_limit: expected numbers > 0");
  expectThrow([&](SimulationSettings& s) { s.actuation.torque_limit = Eigen::Vector2d(nan, 1.0); },
              "actuation.torque_limit: expected numbers > 0");
  expectThrow([](SimulationSettings& s) { s.actuation.torque_limit = Vector::Ones(1); },
              "actuation.torque_limit: expected 2 values (one per joint)");
  expectThrow([](SimulationSettings& s) { s.actuation.delay_ticks = -1; },
              "actuation.delay_ticks: expected >= 0, got -1");
}

TEST(SineDisturbance, SumsTermsByHand) {
  std::vector<SineTerm> terms = {
      {Eigen::Vector2d(0.3, 0.2), Eigen::Vector2d(2.0, 4.0), Eigen::Vector2d::Zero()},
      {Eigen::Vector2d(1.0, 0.0), Eigen::Vector2d(1.0, 1.0), Eigen::Vector2d(M_PI / 2, 0.0)}};
  SineDisturbance d(2, terms);
  Vector tau(2);
  d.evaluate(0.7, tau);
  EXPECT_NEAR(tau[0], 0.3 * std::sin(1.4) + std::cos(0.7), 1e-15);
  EXPECT_NEAR(tau[1], 0.2 * std::sin(2.8), 1e-15);
  terms[0].omega = Vector::Zero(3);
  EXPECT_THROW(SineDisturbance(2, terms), ConfigError);
}

TEST(Metrics, HandMadeLog) {
  // Two joints, one constraint, four ticks at 1 ms; settle_time = 0.002 keeps ticks 2, 3.
  SimulationLog log(2, 1, 4);
  const int cols = static_cast<int>(log.columns().size());
  auto row = [&](double t, double e1, double e2, double tau1, double tau2, double gamma1,
                 double phi) {
    std::vector<double> v(static_cast<std::size_t>(cols), 0.0);
    v[0] = t;
    v[static_cast<std::size_t>(log.error())] = e1;
    v[static_cast<std::size_t>(log.error()) + 1] = e2;
    v[static_cast<std::size_t>(log.tau())] = tau1;
    v[static_cast<std::size_t>(log.tau()) + 1] = tau2;
    v[static_cast<std::size_t>(log.gamma())] = gamma1;
    v[static_cast<std::size_t>(log.phi())] = phi;
    v[static_cast<std::size_t>(log.sigma())] = 10.0 * t;  // sigma = (10 t, 0)
    ASSERT_TRUE(log.append(v.data()));
  };
  row(0.000, 9.0, 9.0, 1.0, 0.0, 0.0, -0.5);
  row(0.001, 9.0, 9.0, 2.0, 0.0, -1.0, 0.2);
  row(0.002, 3.0, 0.0, 0.0, 4.0, 2.0, 0.1);
  row(0.003, 0.0, -4.0, 1.0, 4.0, 0.5, -0.1);
  EXPECT_FALSE(log.append(std::vector<double>(static_cast<std::size_t>(cols)).data()));
  safety::LinearConstraintSet constraints(2, {{Eigen::Vector2d(1.0, 0.0), -10.0, 0.0}});
  const Metrics m = computeMetrics(log, constraints, 0.001, 0.002);
  EXPECT_DOUBLE_EQ(m.max_constraint_value, 0.2);
  EXPECT_DOUBLE_EQ(m.violation_time, 0.002);  // ticks 1 and 2
  EXPECT_DOUBLE_EQ(m.rms_tracking_error, std::sqrt((9.0 + 16.0) / 2.0));
  EXPECT_DOUBLE_EQ(m.max_tracking_error, 4.0);
  EXPECT_DOUBLE_EQ(m.rms_tracking_error_per_joint[0], std::sqrt(9.0 / 2.0));
  EXPECT_DOUBLE_EQ(m.max_tracking_error_per_joint[0], 3.0);
  EXPECT_DOUBLE_EQ(m.rms_torque, std::sqrt((1.0 + 4.0 + 16.0 + 1.0 + 16.0) / 4.0));
  // |2-1| + |0-2| + |1-0| on joint 1, |4-0| on joint 2, over 0.003 s.
  EXPECT_NEAR(m.torque_variation, 8.0 / 0.003, 1e-9);
  EXPECT_DOUBLE_EQ(m.gamma_max, 2.0);
  EXPECT_DOUBLE_EQ(m.gamma_min, -1.0);
  EXPECT_DOUBLE_EQ(m.gamma_final[0], 0.5);
  // q_d = 0 in every row: phi(q_d) = -10.
  EXPECT_DOUBLE_EQ(m.max_desired_constraint_value, -10.0);
  // ||sigma|| over the settled ticks 2 and 3: max 10 * 0.003.
  EXPECT_DOUBLE_EQ(m.max_sigma_norm, 0.03);
  // (The error to the safe desired q_d*, with q_d outside the set, is checked by
  // SafeTrackingErrorProjectsTheDesiredTrajectoryOntoTheTightenedSet.)
}

/// A log row of `log` with every entry 0 but time t, q, q_d and the phi columns.
std::vector<double> metricsRow(const SimulationLog& log, double t, const Vector& q,
                               const Vector& qd, const Vector& phi) {
  std::vector<double> v(log.columns().size(), 0.0);
  v[0] = t;
  for (int j = 0; j < log.dof(); ++j) {
    v[static_cast<std::size_t>(log.q()) + static_cast<std::size_t>(j)] = q[j];
    v[static_cast<std::size_t>(log.qd()) + static_cast<std::size_t>(j)] = qd[j];
  }
  for (int i = 0; i < log.constraintCount(); ++i) {
    v[static_cast<std::size_t>(log.phi()) + static_cast<std::size_t>(i)] = phi[i];
  }
  return v;
}

TEST(Metrics, AConstraintValueOfExactlyZeroIsOnTheBoundNotAViolation) {
  // phi <= 0 is the hard constraint: a tick with max_i phi_i = 0 exactly keeps it and does
  // not count towards violation_time; only phi > 0 does. Two constraints, five ticks at 1 ms:
  // max_i phi_i = -1, 0, 0 (one row on the bound, the other inside), 0.25, 0.
  SimulationLog log(1, 2, 5);
  const Vector zero = Vector::Zero(1);
  const double phi[5][2] = {{-1.0, -2.0}, {0.0, -1.0}, {-3.0, 0.0}, {0.25, 0.0}, {0.0, 0.0}};
  for (int k = 0; k < 5; ++k) {
    const std::vector<double> v =
        metricsRow(log, 1e-3 * k, zero, zero, Eigen::Vector2d(phi[k][0], phi[k][1]));
    ASSERT_TRUE(log.append(v.data()));
  }
  const safety::LinearConstraintSet constraints(
      1, {{Vector::Constant(1, 1.0), -1.0, 0.0}, {Vector::Constant(1, -1.0), -1.0, 0.0}});
  const Metrics m = computeMetrics(log, constraints, 1e-3, 0.0);
  EXPECT_EQ(m.max_constraint_value, 0.25);
  EXPECT_DOUBLE_EQ(m.violation_time, 1e-3);  // tick 3 only

  // Without the positive tick the maximum is 0 exactly: the constraint held, no violation.
  SimulationLog held(1, 2, 3);
  for (int k = 0; k < 3; ++k) {
    const std::vector<double> v =
        metricsRow(held, 1e-3 * k, zero, zero, Eigen::Vector2d(phi[k][0], phi[k][1]));
    ASSERT_TRUE(held.append(v.data()));
  }
  const Metrics h = computeMetrics(held, constraints, 1e-3, 0.0);
  EXPECT_EQ(h.max_constraint_value, 0.0);
  EXPECT_EQ(h.violation_time, 0.0);
}

TEST(Metrics, SafeTrackingErrorProjectsTheDesiredTrajectoryOntoTheTightenedSet) {
  // Two joints, the constraint q1 - 1 <= 0 tightened by 0.25: S = {q1 <= 0.75}. q_d* is
  // the point of S nearest to q_d; by hand:
  //   tick 0 (t = 0, before settle_time = 1 ms, not counted): q_d = (5, 5), q = (-5, -5);
  //   tick 1: q_d = (2, 3) outside S, q_d* = (0.75, 3); q = (1, 2.5), e = (0.25, -0.5);
  //   tick 2: q_d = (0.5, -1) inside S, q_d* = q_d;     q = (0.5, -0.625), e = (0, 0.375).
  // rms = sqrt((0.0625 + 0.25 + 0.140625) / 2), max = 0.5. (Against the hard set q1 <= 1
  // tick 1's error would be (0, -0.5), against q_d itself (-1, -0.5).)
  SimulationLog log(2, 1, 3);
  const Vector qd[3] = {Eigen::Vector2d(5.0, 5.0), Eigen::Vector2d(2.0, 3.0),
                        Eigen::Vector2d(0.5, -1.0)};
  const Vector q[3] = {Eigen::Vector2d(-5.0, -5.0), Eigen::Vector2d(1.0, 2.5),
                       Eigen::Vector2d(0.5, -0.625)};
  for (int k = 0; k < 3; ++k) {
    const std::vector<double> v =
        metricsRow(log, 1e-3 * k, q[k], qd[k], Vector::Constant(1, q[k][0] - 1.0));
    ASSERT_TRUE(log.append(v.data()));
  }
  const safety::LinearConstraintSet constraints(2, {{Eigen::Vector2d(1.0, 0.0), -1.0, 0.25}});
  const Metrics m = computeMetrics(log, constraints, 1e-3, 1e-3);
  EXPECT_DOUBLE_EQ(m.rms_safe_tracking_error, std::sqrt((0.0625 + 0.25 + 0.140625) / 2.0));
  EXPECT_DOUBLE_EQ(m.max_safe_tracking_error, 0.5);
  // phi(q_d) over every tick (tick 0 included): 5 - 1.
  EXPECT_DOUBLE_EQ(m.max_desired_constraint_value, 4.0);
  // The error columns of the log are 0 here: the error to q_r is a different metric.
  EXPECT_EQ(m.rms_tracking_error, 0.0);
}

TEST(Metrics, HighFrequencyShareSeparatesSlowFromFastTorque) {
  // tau1 = sin(2 pi 1 t) (1 Hz) + 0.5 sin(2 pi 200 t): power ratio 0.25 / 1.25 = 0.2 above
  // a 50 Hz cut-off.
  const long ticks = 4096;
  SimulationLog log(1, 0, ticks);
  std::vector<double> v(log.columns().size(), 0.0);
  for (long k = 0; k < ticks; ++k) {
    const double t = 1e-3 * static_cast<double>(k);
    v[0] = t;
    v[static_cast<std::size_t>(log.tau())] =
        std::sin(2 * M_PI * 1.0 * t) + 0.5 * std::sin(2 * M_PI * 200.0 * t);
    log.append(v.data());
  }
  const Metrics m = computeMetrics(log, safety::LinearConstraintSet(1, {}), 1e-3, 0.0, 50.0);
  EXPECT_NEAR(m.torque_high_frequency_share, 0.2, 0.02);
}

TEST(Metrics, HighFrequencyShareIsExactOnWholeFrequencyBins) {
  // Two joints, 4096 ticks (a power of two: no zero padding), cosines on whole bins of the
  // periodogram, so their powers are exactly (A N / 2)^2 (Parseval for a single bin) and the
  // share is known in closed form: joint 1 = cos(bin 8) + 0.5 cos(bin 1000), joint 2 =
  // cos(bin 1500); bins 1000 and 1500 lie above 50 Hz (bin width 1 / 4.096 s), bin 8 below:
  // share = (0.25 + 1) / (1.25 + 1) = 5/9. Checks the FFT, its twiddle table and the reuse of
  // its buffer across joints to rounding.
  const long ticks = 4096;
  SimulationLog log(2, 0, ticks);
  std::vector<double> v(log.columns().size(), 0.0);
  const auto bin = [&](int k, long n) {
    return std::cos(2.0 * M_PI * k * static_cast<double>(n) / static_cast<double>(ticks));
  };
  for (long k = 0; k < ticks; ++k) {
    v[0] = 1e-3 * static_cast<double>(k);
    v[static_cast<std::size_t>(log.tau())] = bin(8, k) + 0.5 * bin(1000, k);
    v[static_cast<std::size_t>(log.tau()) + 1] = bin(1500, k);
    log.append(v.data());
  }
  const Metrics m = computeMetrics(log, safety::LinearConstraintSet(2, {}), 1e-3, 0.0, 50.0);
  EXPECT_NEAR(m.torque_high_frequency_share, 5.0 / 9.0, 1e-12);
  // A 400 Hz cut-off lies above bins 1000 (244 Hz) and 1500 (366 Hz): share 0.
  const Metrics all_low = computeMetrics(log, safety::LinearConstraintSet(2, {}), 1e-3, 0.0, 400.0);
  EXPECT_NEAR(all_low.torque_high_frequency_share, 0.0, 1e-12);
}

}  // namespace
}  // namespace safetwist::sim
