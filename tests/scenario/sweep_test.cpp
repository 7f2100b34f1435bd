// Sweeps (issue 4): draws, determinism across threads, shards and merge, summaries.

#include "safetwist/scenario/sweep.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <set>

#include <gtest/gtest.h>

#include "safetwist/scenario/seeds.hpp"

namespace safetwist::scenario {
namespace {

const std::string kPaper = std::string(SAFETWIST_SOURCE_DIR) + "/scenarios/paper.yaml";

/// The paper scenario shortened to 1.5 s, its trajectory started at 0.2 s and sped up
/// (omega = 2 rad/s) so that q_d leaves the set within the run, with every kind of draw and
/// noise on.
Scenario shortUncertain(const std::vector<std::string>& extra = {}) {
  std::vector<std::string> overrides = {
      "duration=1.5",
      "trajectory.start=0.2",
      "trajectory.omega=2.0",
      "uncertainty={controller_model: {relative: 0.3}, disturbance_scale: {min: 0.5, max: 3}}",
      "measurement={position_noise: 1.0e-4, encoder_counts: 131072}",
      "disturbance.random={rms: 0.1, bandwidth: 5}",
  };
  overrides.insert(overrides.end(), extra.begin(), extra.end());
  return loadScenario(kPaper, overrides);
}

TEST(SweepSeeds, RunSeedsAreDistinctAndDependOnlyOnSeedAndIndex) {
  std::set<std::uint64_t> seen;
  for (std::uint64_t i = 0; i < 10000; ++i) seen.insert(runSeed(7, i));
  EXPECT_EQ(seen.size(), 10000u);  // no two runs of a sweep share a seed
  // The seed of a run is a function of (S, i) alone, the same in every build and on every
  // platform: splitMix64(splitMix64(7) ^ splitMix64(4)), worked out from seeds.hpp's
  // definition with Python's integers.
  EXPECT_EQ(runSeed(7, 3), 8498319673030426786ULL);
  EXPECT_NE(runSeed(7, 3), runSeed(8, 3));
  EXPECT_NE(subSeed(5, SeedStream::kModel), subSeed(5, SeedStream::kMeasurement));
  // The portable draws: uniform in [lo, hi), normal with mean 0 and variance 1.
  std::mt19937_64 rng(1);
  double sum = 0, sum_sq = 0;
  const int kDraws = 200000;
  for (int k = 0; k < kDraws; ++k) {
    const double u = uniformDraw(rng, -2.0, 3.0);
    ASSERT_GE(u, -2.0);
    ASSERT_LT(u, 3.0);
    const double z = sim::standardNormal(rng);
    sum += z;
    sum_sq += z * z;
  }
  // 5 standard errors: sd(mean) = 1/sqrt(N), sd(sample variance) ~ sqrt(2/N).
  EXPECT_NEAR(sum / kDraws, 0.0, 5.0 / std::sqrt(kDraws));
  EXPECT_NEAR(sum_sq / kDraws, 1.0, 5.0 * std::sqrt(2.0 / kDraws));
}

TEST(SweepDraws, ModelErrorsAndDisturbanceScaleStayInTheirRangesAndChangeTheRun) {
  const Scenario s = shortUncertain();
  const std::vector<std::string> names = s.controller_model->parameterNames();
  ASSERT_FALSE(names.empty());
  for (std::uint64_t i = 0; i < 50; ++i) {
    const RunVariation v = s.drawVariation(runSeed(1, i));
    ASSERT_EQ(v.model_errors.size(), static_cast<Eigen::Index>(names.size()));
    EXPECT_LE(v.model_errors.cwiseAbs().maxCoeff(), 0.3);
    EXPECT_GT(v.model_errors.cwiseAbs().maxCoeff(), 0.0);
    EXPECT_GE(v.disturbance_scale, 0.5);
    EXPECT_LE(v.disturbance_scale, 3.0);
    ASSERT_EQ(v.drawn.size(), names.size() + 2);
    EXPECT_EQ(v.drawn.front().first, "mismatch." + names.front());
    EXPECT_EQ(v.drawn[names.size()].first, "mismatch_redraws");
    EXPECT_EQ(v.drawn.back().first, "disturbance_scale");
  }
  // Same seed, same draws; the drawn model is what the controller gets.
  const RunVariation a = s.drawVariation(runSeed(1, 0));
  EXPECT_EQ(a.model_errors, s.drawVariation(runSeed(1, 0)).model_errors);
  auto nominal = s.makeSimulator();
  auto drawn = s.makeSimulator(a);
  const Vector p = s.controller_model->parameters();
  const Vector expected = p.cwiseProduct(Vector::Ones(p.size()) + a.model_errors);
  EXPECT_EQ(drawn->controller().model().parameters(), expected);
  ASSERT_EQ(nominal->run(), Status::kOk);
  ASSERT_EQ(drawn->run(), Status::kOk);
  const long last = nominal->log().rows() - 1;
  EXPECT_NE(nominal->log().at(last, nominal->log().tau()),
            drawn->log().at(last, drawn->log().tau()));
  // A subset of parameters draws only those.
  const Scenario subset = shortUncertain(
      {"uncertainty.controller_model={relative: 0.2, parameters: [" + names[1] + "]}"});
  const RunVariation v = subset.drawVariation(runSeed(1, 0));
  for (Eigen::Index k = 0; k < v.model_errors.size(); ++k) {
    if (k == 1) {
      EXPECT_NE(v.model_errors[k], 0.0);
    } else {
      EXPECT_EQ(v.model_errors[k], 0.0);
    }
  }
}

TEST(SweepDraws, UnknownParameterAndTooWideErrorsAreRejected) {
  EXPECT_THROW(shortUncertain({"uncertainty.controller_model={relative: 0.3, parameters: [nope]}"}),
               ScenarioError);
  EXPECT_THROW(shortUncertain({"uncertainty.controller_model={relative: 1.0}"}), ScenarioError);
  EXPECT_THROW(
      shortUncertain({"uncertainty.controller_model={relative: 0.4, distribution: normal}"}),
      ScenarioError);
  EXPECT_THROW(shortUncertain({"uncertainty.disturbance_scale={min: 2, max: 1}"}), ScenarioError);
}

TEST(Sweep, RunsAreTheSameWhateverTheNumberOfThreads) {
  const Scenario s = shortUncertain();
  SweepOptions one;
  one.runs = 6;
  one.seed = 11;
  SweepOptions two = one;
  two.jobs = 2;
  const std::string a = runsCsv(runSweep(s, one));
  const std::string b = runsCsv(runSweep(s, two));
  EXPECT_EQ(a, b);
  // ... and a different seed gives other runs.
  SweepOptions other = one;
  other.seed = 12;
  EXPECT_NE(a, runsCsv(runSweep(s, other)));
}

TEST(Sweep, ShardsMergeIntoTheUnshardedSweepByteForByte) {
  const Scenario s = shortUncertain();
  SweepOptions all;
  all.runs = 7;
  all.seed = 3;
  const std::vector<SweepRun> whole = runSweep(s, all);
  ASSERT_EQ(whole.size(), 7u);
  const SweepIdentity whole_id = sweepIdentity(s, all);
  const std::string whole_csv = runsCsv(whole);
  std::vector<SweepIdentity> ids;
  std::vector<RunsTable> tables;
  for (int k = 3; k >= 1; --k) {  // any order
    SweepOptions shard = all;
    shard.shard_index = k;
    shard.shard_count = 3;
    const std::vector<SweepRun> part = runSweep(s, shard);
    for (const SweepRun& r : part) EXPECT_EQ(r.index % 3, k - 1);
    ids.push_back(sweepIdentity(s, shard));
    tables.push_back(parseRunsCsv(runsCsv(part), "shard"));
  }
  SweepIdentity merged_id;
  const RunsTable merged = mergeShards(ids, tables, merged_id);
  EXPECT_EQ(merged.text(), whole_csv);
  EXPECT_EQ(identityText(merged_id), identityText(whole_id));
  EXPECT_EQ(sweepSummaryJson(merged_id, merged),
            sweepSummaryJson(whole_id, parseRunsCsv(whole_csv, "whole")));
  // A missing shard, a duplicated one and a shard of another sweep are refused.
  auto fails = [&](const std::vector<SweepIdentity>& i, const std::vector<RunsTable>& t,
                   const char* needle) {
    SweepIdentity out;
    try {
      mergeShards(i, t, out);
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
      return;
    }
    ADD_FAILURE() << "expected an error about " << needle;
  };
  fails({ids[0], ids[1]}, {tables[0], tables[1]}, "missing");
  fails({ids[0], ids[1], ids[2], ids[2]}, {tables[0], tables[1], tables[2], tables[2]}, "twice");
  SweepIdentity other = ids[1];
  other.seed = 4;
  fails({ids[0], other, ids[2]}, tables, "another sweep");
}

/// The number after "KEY": within the object "OBJECT": {...} of a JSON text.
double jsonNumber(std::string json, const std::string& object, const std::string& key) {
  json.erase(std::remove_if(json.begin(), json.end(), ::isspace), json.end());
  const auto at = json.find("\"" + object + "\":");
  if (at == std::string::npos) return std::nan("");
  if (key.empty()) return std::stod(json.substr(at + object.size() + 3));
  const auto k = json.find("\"" + key + "\":", at);
  return k == std::string::npos ? std::nan("") : std::stod(json.substr(k + key.size() + 3));
}

TEST(SweepSummary, StatisticsByHand) {
  // Five runs with max_constraint_value -0.3, -0.1, 0, 0.2, -0.2 and rms error 1..5:
  // sorted -0.3 -0.2 -0.1 0 0.2; p50 = -0.1; p95 at position 3.8: 0 + 0.8 * 0.2 = 0.16;
  // held (<= 0): 4 of 5.
  std::vector<SweepRun> runs(5);
  const double phi[] = {-0.3, -0.1, 0.0, 0.2, -0.2};
  for (int i = 0; i < 5; ++i) {
    runs[i].index = i;
    runs[i].metrics.max_constraint_value = phi[i];
    runs[i].metrics.rms_tracking_error = i + 1.0;
  }
  const std::string json =
      sweepSummaryJson({"x", 5, 0, 1, 1, "", {}}, parseRunsCsv(runsCsv(runs), "runs"));
  EXPECT_DOUBLE_EQ(jsonNumber(json, "constraint_held_share", ""), 0.8) << json;
  EXPECT_DOUBLE_EQ(jsonNumber(json, "max_constraint_value", "min"), -0.3);
  EXPECT_DOUBLE_EQ(jsonNumber(json, "max_constraint_value", "p50"), -0.1);
  EXPECT_NEAR(jsonNumber(json, "max_constraint_value", "p95"), 0.16, 1e-15);
  EXPECT_DOUBLE_EQ(jsonNumber(json, "max_constraint_value", "max"), 0.2);
  EXPECT_DOUBLE_EQ(jsonNumber(json, "rms_tracking_error", "p50"), 3.0);
  EXPECT_NEAR(jsonNumber(json, "rms_tracking_error", "p95"), 4.8, 1e-14);
  EXPECT_NEAR(jsonNumber(json, "rms_tracking_error", "p99"), 4.96, 1e-14);
}

TEST(Sweep, BadOptionsNameTheOption) {
  const Scenario s = shortUncertain();
  SweepOptions o;
  o.runs = 0;
  EXPECT_THROW(runSweep(s, o), ConfigError);
  o.runs = 2;
  o.shard_index = 3;
  o.shard_count = 2;
  try {
    runSweep(s, o);
    ADD_FAILURE();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("--shard"), std::string::npos);
  }
}

}  // namespace
}  // namespace safetwist::scenario
