// safetwist margin: bisection on the tolerance delta over sweeps (issue 5).

#include "safetwist/scenario/margin.hpp"

#include <cmath>

#include <gtest/gtest.h>

namespace safetwist::scenario {
namespace {

const std::string kPaper = std::string(SAFETWIST_SOURCE_DIR) + "/scenarios/paper.yaml";

/// The paper scenario shortened to 2 s and sped up so that q_d leaves the set twice.
Scenario shortPaper() {
  return loadScenario(kPaper, {"duration=2", "trajectory.start=0.2", "trajectory.omega=3"});
}

TEST(Margin, TheBracketEndsAreOnEitherSideAndTheResultHoldsEveryRun) {
  const Scenario s = shortPaper();
  MarginOptions o;
  o.sweep.runs = 1;  // deterministic scenario: one run per delta
  o.low = 0.0;
  o.high = 0.2;
  o.steps = 6;
  const MarginResult r = findMargin(s, o);
  ASSERT_TRUE(r.delta.has_value());
  ASSERT_TRUE(r.failed_below.has_value()) << "with delta = 0 the transients must cross the bound";
  EXPECT_LT(*r.failed_below, *r.delta);
  EXPECT_LE(*r.delta - *r.failed_below, (o.high - o.low) / std::pow(2.0, o.steps) + 1e-15);
  ASSERT_EQ(r.steps.size(), 2u + 6u);
  for (const MarginStep& step : r.steps) {
    const bool held = step.held == static_cast<long>(step.runs.size());
    EXPECT_EQ(held, step.worst_constraint_value <= 0.0);
    if (step.delta == *r.delta) {
      EXPECT_TRUE(held);
    }
    if (step.delta == *r.failed_below) {
      EXPECT_FALSE(held);
    }
  }
  // The runs are those of a sweep with that tolerance: re-running one step reproduces it.
  SweepOptions again = o.sweep;
  again.tolerance = r.steps.back().delta;
  EXPECT_EQ(runsCsv(runSweep(s, again)), runsCsv(r.steps.back().runs));
  // 95 % upper bound on the violation probability after N clean runs: 1 - 0.05^(1/N).
  MarginOptions ten = o;
  ten.sweep.runs = 10;
  ten.steps = 0;
  // (1 - 0.05^0.1 = 0.258866..., bounded at the precision it is written here.)
  EXPECT_NEAR(findMargin(s, ten).violation_probability_upper_95, 0.25887, 5e-6);
}

TEST(Margin, BadOptionsAndATooLargeDeltaAreErrors) {
  const Scenario s = shortPaper();
  MarginOptions o;
  o.low = 0.3;
  o.high = 0.1;
  EXPECT_THROW(findMargin(s, o), ConfigError);
  o.low = 0.0;
  o.high = 4.0;  // -3 <= q1+q2+q3 <= 3 tightened by 4 is empty
  EXPECT_THROW(findMargin(s, o), ConfigError);
  o.high = 0.2;
  o.steps = -1;
  EXPECT_THROW(findMargin(s, o), ConfigError);
}

}  // namespace
}  // namespace safetwist::scenario
