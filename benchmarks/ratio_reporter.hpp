#pragma once
// A Google Benchmark console reporter that also prints, after the table, each benchmark's
// time divided by a named anchor's time measured in the same run (the median aggregate
// when --benchmark_repetitions is given, else the single run), so that results read as
// machine-independent ratios; and that anchor, shared by the benchmark programs.

#include <cstdio>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include <benchmark/benchmark.h>

#include "safetwist/common/types.hpp"
#include "safetwist/model/planar3r_lumped.hpp"

namespace safetwist::benchmarks {

class RatioReporter : public benchmark::ConsoleReporter {
 public:
  explicit RatioReporter(std::string anchor) : anchor_(std::move(anchor)) {}

  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& run : runs) {
      const bool median = run.aggregate_name == "median";
      if (run.run_type == Run::RT_Aggregate && !median) continue;
      const std::string name = run.run_name.function_name;
      if (median || !seen_median_.contains(name)) times_[name] = run.GetAdjustedRealTime();
      if (median) seen_median_[name] = true;
    }
    ConsoleReporter::ReportRuns(runs);
  }

  void Finalize() override {
    ConsoleReporter::Finalize();
    const auto anchor = times_.find(anchor_);
    if (anchor == times_.end() || anchor->second <= 0) return;
    std::printf("\nratio to the anchor %s (%.1f ns), same run:\n", anchor_.c_str(),
                anchor->second);
    for (const auto& [name, time] : times_) {
      std::printf("  %-34s %8.2f x  (%.1f ns)\n", name.c_str(), time / anchor->second, time);
    }
  }

 private:
  std::string anchor_;
  std::map<std::string, double> times_;
  std::map<std::string, bool> seen_median_;
};

/// The anchor: one inverse-dynamics call of the paper's 3R model (what computed torque
/// costs at least) per iteration, cycling through the given states (3 entries each).
inline void runInverseDynamicsAnchor(benchmark::State& state, const std::vector<Vector>& q,
                                     const std::vector<Vector>& v, const std::vector<Vector>& a) {
  model::Planar3rLumped robot = model::Planar3rLumped::paper();
  Vector tau(3);
  std::size_t k = 0;
  for (auto _ : state) {
    robot.inverseDynamics(q[k], v[k], a[k], tau);
    benchmark::DoNotOptimize(tau.data());
    k = (k + 1) % q.size();
  }
}

/// The main() of a benchmark program: runs the registered benchmarks with a RatioReporter
/// against `anchor`.
inline int runWithRatios(int argc, char** argv, const char* anchor) {
  benchmark::Initialize(&argc, argv);
  RatioReporter reporter(anchor);
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  return 0;
}

}  // namespace safetwist::benchmarks
