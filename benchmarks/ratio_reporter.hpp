#pragma once
// A Google Benchmark console reporter that also prints, after the table, each benchmark's
// time divided by a named anchor's time measured in the same run (the median aggregate
// when --benchmark_repetitions is given, else the single run), so that results read as
// machine-independent ratios; and that anchor, shared by the benchmark programs.
//
// Two ways to name the anchors:
//   - one anchor for every benchmark (RatioReporter(anchor), runWithRatios(argc, argv,
//     anchor)): control_loop_benchmark, safety_benchmark;
//   - anchors per benchmark (RatioReporter(AnchorMap), runWithRatios(argc, argv,
//     AnchorMap)): performance_benchmark. Each benchmark names one anchor or more (one
//     table row per anchor); a benchmark that is not a key of the map (an anchor itself)
//     is listed once, without a ratio.
// A benchmark's name here is its function name, plus "/ARGS" when it has arguments
// ("BM_Shaper/8") and "/threads:N" when it runs on Google Benchmark's threads; the
// "/real_time", "/iterations:..." and aggregate suffixes are not part of it. Times are the
// real (wall-clock) time per iteration, converted to seconds, so benchmarks in different
// units (ns, ms) compare correctly.

#include <algorithm>
#include <cstdio>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include <benchmark/benchmark.h>

#include "safetwist/common/types.hpp"
#include "safetwist/model/planar3r_lumped.hpp"

namespace safetwist::benchmarks {

/// benchmark name (see the file comment) -> the names of its anchors (one or more).
using AnchorMap = std::map<std::string, std::vector<std::string>>;

class RatioReporter : public benchmark::ConsoleReporter {
 public:
  /// One anchor for all: prints "ratio to the anchor A" and one line per benchmark.
  explicit RatioReporter(std::string anchor) : anchor_(std::move(anchor)) {}
  /// Anchors per benchmark: prints a table benchmark, median, anchor, anchor median,
  /// ratio, in the order the benchmarks ran, one row per (benchmark, anchor).
  explicit RatioReporter(AnchorMap anchors) : anchors_(std::move(anchors)), per_benchmark_(true) {}

  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& run : runs) {
      if (run.error_occurred) continue;
      const bool median = run.aggregate_name == "median";
      if (run.run_type == Run::RT_Aggregate && !median) continue;
      const std::string name = nameOf(run);
      if (!times_.contains(name)) order_.push_back(name);
      if (median || !seen_median_.contains(name)) {
        times_[name] = run.GetAdjustedRealTime() / benchmark::GetTimeUnitMultiplier(run.time_unit);
      }
      if (median) seen_median_[name] = true;
    }
    ConsoleReporter::ReportRuns(runs);
  }

  void Finalize() override {
    ConsoleReporter::Finalize();
    if (per_benchmark_) {
      printTable();
      return;
    }
    const auto anchor = times_.find(anchor_);
    if (anchor == times_.end() || anchor->second <= 0) return;
    std::printf("\nratio to the anchor %s (%.1f ns), same run:\n", anchor_.c_str(),
                anchor->second * 1e9);
    for (const auto& [name, time] : times_) {
      std::printf("  %-34s %8.2f x  (%.1f ns)\n", name.c_str(), time / anchor->second, time * 1e9);
    }
  }

  /// The name a run is known by in the anchor map (file comment).
  static std::string nameOf(const Run& run) {
    std::string name = run.run_name.function_name;
    if (!run.run_name.args.empty()) name += "/" + run.run_name.args;
    if (!run.run_name.threads.empty()) name += "/" + run.run_name.threads;
    return name;
  }

 private:
  // "123 ns", "4.56 us", "78.9 ms", "1.23 s".
  static std::string formatTime(double seconds) {
    const char* unit = "s";
    double value = seconds;
    if (seconds < 1e-6) {
      unit = "ns";
      value = seconds * 1e9;
    } else if (seconds < 1e-3) {
      unit = "us";
      value = seconds * 1e6;
    } else if (seconds < 1.0) {
      unit = "ms";
      value = seconds * 1e3;
    }
    char buffer[32];
    std::snprintf(buffer, sizeof(buffer), "%.4g %s", value, unit);
    return buffer;
  }

  void printTable() const {
    std::size_t width = 9, anchor_width = 6;  // "benchmark", "anchor"
    for (const std::string& name : order_) {
      width = std::max(width, name.size());
      const auto anchors = anchors_.find(name);
      if (anchors == anchors_.end()) continue;
      for (const std::string& anchor : anchors->second) {
        anchor_width = std::max(anchor_width, anchor.size());
      }
    }
    const int w = static_cast<int>(width), aw = static_cast<int>(anchor_width);
    std::printf(
        "\nper-benchmark ratios, same run: time = median real time per iteration over the "
        "repetitions\n(the single run without --benchmark_repetitions); ratio = time / anchor "
        "time\n\n");
    std::printf("%-*s  %11s  %-*s  %13s  %9s\n", w, "benchmark", "median", aw, "anchor",
                "anchor median", "ratio");
    for (const std::string& name : order_) {
      const std::string time = formatTime(times_.at(name));
      const auto anchors = anchors_.find(name);
      if (anchors == anchors_.end() || anchors->second.empty()) {
        std::printf("%-*s  %11s  -\n", w, name.c_str(), time.c_str());
        continue;
      }
      for (const std::string& anchor : anchors->second) {
        const auto anchor_time = times_.find(anchor);
        if (anchor_time == times_.end() || anchor_time->second <= 0) {
          std::printf("%-*s  %11s  %-*s  %13s\n", w, name.c_str(), time.c_str(), aw, anchor.c_str(),
                      "(not run)");
          continue;
        }
        std::printf("%-*s  %11s  %-*s  %13s  %9.4g\n", w, name.c_str(), time.c_str(), aw,
                    anchor.c_str(), formatTime(anchor_time->second).c_str(),
                    times_.at(name) / anchor_time->second);
      }
    }
  }

  std::string anchor_;
  AnchorMap anchors_;
  bool per_benchmark_ = false;
  std::map<std::string, double> times_;  // seconds
  std::map<std::string, bool> seen_median_;
  std::vector<std::string> order_;  // first report order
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

/// The same with anchors per benchmark (AnchorMap: benchmark name -> anchor names).
inline int runWithRatios(int argc, char** argv, AnchorMap anchors) {
  benchmark::Initialize(&argc, argv);
  RatioReporter reporter(std::move(anchors));
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  return 0;
}

}  // namespace safetwist::benchmarks
