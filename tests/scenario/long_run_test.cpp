// Issue 7, "long runs": one simulated hour of the paper scenario at 1 kHz (3.6 million
// ticks), stepped tick by tick, twice:
//
//   1. scenarios/paper.yaml with the gamma >= 0 guard (controller.gamma_min = 0) and the
//      paper trajectory's oscillation stretched over the hour (trajectory.half_cycles =
//      446: ramp-up 3..11 s, oscillation 11..3579 s, ramp-down 3579..3587 s, rest after),
//      so that the active set of the shaper changes every 8 s, 450 times: the demanding
//      case. Checked: no stop, the integrators (plant state, xi, gamma, u) finite, the hard
//      constraint kept, memory flat, and the README's figures (max |gamma| 14.4 in the
//      first 70 s and 19.3 over the hour; rms error 0.0132 rad over the first three
//      periods and 0.0137 over the last three), each on both sides at the precision it is
//      printed: the run is deterministic. max |xi| over the hour is the one of the first
//      70 s, exactly.
//   2. scenarios/paper.yaml as written (the law as printed; q_d at rest from 67 s on) with
//      only the duration changed. Checked: no stop, everything finite, the hard
//      constraint kept, memory flat. The law as printed is NOT stationary over an hour:
//      its gamma, which changes sign (README), keeps swinging and slowly grows, and the
//      error at rest grows with it (README: max |gamma| 20.7 in the first 70 s, 37.4 over
//      the hour; rms error 0.033 rad in [1, 70] s, 0.20 rad in [3530, 3600] s). These are
//      bounded on both sides at the README's precision, as measurements of the drift, not
//      claims of the method.
//
// Memory flat: the allocation counter sees no allocation over the stepping loop, and VmRSS
// (/proc/self/status) grows by less than 1 MB from before the loop to after it. VmRSS is
// not deterministic (README: +388 kB on one machine, +0 kB on another), so it gets an
// upper bound only, chosen from what may legitimately become resident during the loop:
// the preallocated decimated log as its rows are first written (361 rows of 30 doubles,
// 85 kB) and code and data pages touched for the first time (a few hundred kB). A leak of
// one byte every 3 ticks would exceed it (3.6 million ticks). The log keeps one row in
// 10000 (SimulationSettings::log_decimation; one row per tick would be 3.6 million
// preallocated rows, ~860 MB).
//
// Why the tracking bound of run 1 holds. On the oscillation q_d is 16 s periodic, and the
// loop (plant, shaper, controller) is time-invariant but for the disturbance (periods
// pi, pi/2 and 2 pi/3 s), so once gamma has adapted the error repeats from period to period
// up to the disturbance's phase, which windows of several periods average over. The
// comparison uses windows of three periods with the same phase of q_d: [11, 59] s (the
// first three, gamma still growing from 0) and [3531, 3579] s (the last three), and the 70 s
// windows the issue names, [1, 70] s and [3530, 3600] s (the last one ends in the
// ramp-down and at rest, where the error is smaller). Measured, the ratios are about 1.0
// (0.0137 / 0.0132 and 0.0115 / 0.0124).

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "safetwist/control/adaptive_super_twisting.hpp"
#include "safetwist/scenario/scenario.hpp"
#include "safetwist/sim/simulator.hpp"

#include "support/allocation_counter.hpp"

namespace safetwist::scenario {
namespace {

/// VmRSS of this process [kB], from /proc/self/status (0 if unavailable).
long residentKilobytes() {
  std::ifstream status("/proc/self/status");
  std::string line;
  while (std::getline(status, line)) {
    if (line.rfind("VmRSS:", 0) == 0) return std::stol(line.substr(6));
  }
  return 0;
}

/// Over the ticks with from <= t <= to: sqrt(mean of ||e||^2), max |gamma_i|, max |xi_i|.
struct Window {
  double from, to;  // [s]
  double sum_squared_error = 0.0;
  long ticks = 0;
  double max_gamma = 0.0;
  double max_xi = 0.0;
  void add(double t, const Vector& e, const Vector& gamma, const Vector& xi) {
    if (t < from - 1e-9 || t > to + 1e-9) return;
    sum_squared_error += e.squaredNorm();
    ++ticks;
    max_gamma = std::max(max_gamma, gamma.cwiseAbs().maxCoeff());
    max_xi = std::max(max_xi, xi.cwiseAbs().maxCoeff());
  }
  double rmsError() const {
    return ticks ? std::sqrt(sum_squared_error / static_cast<double>(ticks)) : 0.0;
  }
};

struct HourRun {
  Window first70{1.0, 70.0}, last70{3530.0, 3600.0};
  Window first_periods{11.0, 59.0}, last_periods{3531.0, 3579.0};
  Window start{0.0, 70.0}, hour{0.0, 3600.0};
  double max_constraint = -1e300;  // max over ticks and i of phi_i(q) = w_i^T q + b_i
  long bad_tick = -1;              // the first tick that returned an error status
  std::string stop;
  long warnings = 0;
  std::size_t allocations = 0;
  long rss_before = 0, rss_after = 0;  // kB
  double wall = 0.0;                   // s, including loading and construction
};

/// Loads scenarios/paper.yaml with `overrides`, checks everything that does not depend on
/// the law's behaviour, and returns the measurements.
HourRun runHour(const std::vector<std::string>& overrides) {
  HourRun run;
  const auto wall_start = std::chrono::steady_clock::now();
  Scenario scenario = loadScenario(SAFETWIST_SOURCE_DIR "/scenarios/paper.yaml", overrides);
  scenario.settings.log_decimation = 10000;
  auto simulator = scenario.makeSimulator();
  EXPECT_EQ(simulator->tickCount(), 3600001);
  auto* law = dynamic_cast<control::AdaptiveSuperTwisting*>(&simulator->controller());
  if (!law) {
    ADD_FAILURE() << "expected the adaptive super-twisting law";
    return run;
  }
  const double dt = simulator->controlPeriod();
  Vector phi(simulator->constraints().size());
  Window* windows[] = {&run.first70,      &run.last70, &run.first_periods,
                       &run.last_periods, &run.start,  &run.hour};

  run.rss_before = residentKilobytes();
  {
    testing::AllocationScope scope;
    for (long k = 0; !simulator->done(); ++k) {
      const Status s = simulator->step();
      if (sim::Simulator::isWarning(s)) {
        ++run.warnings;
      } else if (s != Status::kOk && run.bad_tick < 0) {
        run.bad_tick = k;
      }
      const double t = static_cast<double>(k) * dt;
      // e = q - q_r of this tick (the measured state is exact in this scenario)
      for (Window* w : windows)
        w->add(t, law->trackingError(), law->gainUsed(), law->signIntegral());
      simulator->constraints().hardValues(simulator->position(), phi);  // the next tick's q
      run.max_constraint = std::max(run.max_constraint, phi.maxCoeff());
    }
    run.allocations = scope.count();
  }
  run.rss_after = residentKilobytes();
  run.stop = simulator->stopDescription();

  EXPECT_EQ(run.bad_tick, -1) << run.stop;
  EXPECT_FALSE(simulator->stopped());
  EXPECT_EQ(simulator->tick(), 3600001);
  // Memory flat.
  EXPECT_EQ(run.allocations, 0u);
  EXPECT_LT(run.rss_after - run.rss_before, 1024)
      << "VmRSS " << run.rss_before << " -> " << run.rss_after << " kB";
  // No drift to non-finite values: the plant's state, the law's integrators xi and gamma,
  // its super-twisting term u; no non-finite event anywhere.
  EXPECT_TRUE(simulator->position().allFinite());
  EXPECT_TRUE(simulator->velocity().allFinite());
  EXPECT_TRUE(law->slidingModeTerm().allFinite());
  EXPECT_TRUE(law->signIntegral().allFinite());
  EXPECT_TRUE(law->gamma().allFinite());
  EXPECT_EQ(law->nonFiniteEvents(), 0);
  EXPECT_EQ(simulator->referenceStage()->nonFiniteEvents(), 0);
  // The hard constraint -3 <= q1 + q2 + q3 <= 3 held all hour.
  EXPECT_LE(run.max_constraint, 0.0);
  // The decimated log: rows at t = 0, 10, ..., 3600 s, all finite.
  const sim::SimulationLog& log = simulator->log();
  EXPECT_EQ(log.rows(), 361);
  if (log.rows() == 361) {
    EXPECT_DOUBLE_EQ(log.at(360, log.time()), 3600.0);
  }
  bool finite = true;
  for (long r = 0; r < log.rows(); ++r) {
    for (int c = 0; c < static_cast<int>(log.columns().size()); ++c) {
      finite = finite && std::isfinite(log.at(r, c));
    }
  }
  EXPECT_TRUE(finite);

  run.wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  std::cout << "[ long run ] one hour at 1 kHz, " << simulator->tick() << " ticks, wall "
            << run.wall << " s\n"
            << "[ long run ] max |gamma|: first 70 s " << run.start.max_gamma << ", hour "
            << run.hour.max_gamma << "; max |xi|: first 70 s " << run.start.max_xi << ", hour "
            << run.hour.max_xi << "; final gamma " << law->gamma().transpose() << "\n"
            << "[ long run ] rms ||e|| [rad]: [1, 70] s " << run.first70.rmsError()
            << ", [3530, 3600] s " << run.last70.rmsError() << "; [11, 59] s "
            << run.first_periods.rmsError() << ", [3531, 3579] s " << run.last_periods.rmsError()
            << "\n"
            << "[ long run ] max phi(q) " << run.max_constraint << "; VmRSS " << run.rss_before
            << " -> " << run.rss_after << " kB; " << run.allocations << " allocations in the loop; "
            << run.warnings << " safety warnings\n";
  ::testing::Test::RecordProperty("wall_seconds", std::to_string(run.wall));
  ::testing::Test::RecordProperty("max_gamma_first_70s", std::to_string(run.start.max_gamma));
  ::testing::Test::RecordProperty("max_gamma_hour", std::to_string(run.hour.max_gamma));
  return run;
}

/// Expects `value` within [low, high]: a printed figure's rounding interval.
void expectWithin(double value, double low, double high, const char* what) {
  EXPECT_GE(value, low) << what;
  EXPECT_LE(value, high) << what;
}

TEST(LongRun, GuardedLawOverAnHourOfOscillationStaysFiniteBoundedAndFlat) {
  const HourRun run =
      runHour({"duration=3600", "trajectory.half_cycles=446", "controller.gamma_min=0"});
  // README "Reliability": max |gamma| 14.4 in the first 70 s and 19.3 over the hour.
  expectWithin(run.start.max_gamma, 14.35, 14.45, "max |gamma|, first 70 s");
  expectWithin(run.hour.max_gamma, 19.25, 19.35, "max |gamma|, hour");
  // xi = integral of sgn(sigma) reaches its largest value in the first 70 s (2.14).
  EXPECT_EQ(run.hour.max_xi, run.start.max_xi);
  expectWithin(run.start.max_xi, 2.135, 2.145, "max |xi|, first 70 s");
  // README: rms error 0.0137 rad over the last three periods against 0.0132 over the first
  // three; the 70 s windows (this file's comment): 0.0124 in [1, 70] s, 0.0115 at the end.
  expectWithin(run.first_periods.rmsError(), 0.01315, 0.01325, "rms e, [11, 59] s");
  expectWithin(run.last_periods.rmsError(), 0.01365, 0.01375, "rms e, [3531, 3579] s");
  expectWithin(run.first70.rmsError(), 0.01235, 0.01245, "rms e, [1, 70] s");
  expectWithin(run.last70.rmsError(), 0.01145, 0.01155, "rms e, [3530, 3600] s");
}

TEST(LongRun, ThePaperScenarioAsWrittenRunsAnHourFiniteAndFlat) {
  const HourRun run = runHour({"duration=3600"});
  // The measured drift of the law as printed (README): max |gamma| 20.7 -> 37.4, rms error
  // 0.033 -> 0.20 rad.
  expectWithin(run.start.max_gamma, 20.65, 20.75, "max |gamma|, first 70 s");
  expectWithin(run.hour.max_gamma, 37.35, 37.45, "max |gamma|, hour");
  expectWithin(run.first70.rmsError(), 0.0325, 0.0335, "rms e, [1, 70] s");
  expectWithin(run.last70.rmsError(), 0.195, 0.205, "rms e, [3530, 3600] s");
}

}  // namespace
}  // namespace safetwist::scenario
