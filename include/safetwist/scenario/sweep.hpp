#pragma once
/// \file
/// Monte-Carlo sweeps (issue 4): N runs of a scenario, each with its own draws from the
/// scenario's `uncertainty` block and its own noise, in parallel, in shards, and merged.
///
/// Run i (0-based) has seed runSeed(S, i) (seeds.hpp), which depends on nothing else, so
/// the runs are the same whatever the number of threads; shard K of M (1-based K) runs the
/// indices i with i mod M = K - 1. A sweep's outputs are computed from its runs.csv text
/// alone (sweepSummaryJson() parses it), so merging shard outputs gives byte for byte what
/// the unsharded sweep writes.
///
/// Not real-time (each run allocates its simulator).

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "safetwist/common/status.hpp"
#include "safetwist/scenario/scenario.hpp"
#include "safetwist/sim/metrics.hpp"

namespace safetwist::scenario {

struct SweepOptions {
  long runs = 1;           ///< N >= 1, the whole sweep (all shards)
  std::uint64_t seed = 0;  ///< S
  int jobs = 1;            ///< threads >= 1
  int shard_index = 1;     ///< K, 1 <= K <= M
  int shard_count = 1;     ///< M >= 1
  /// If set: every constraint's tolerance in every run (RunVariation::tolerance).
  std::optional<double> tolerance;
  /// Called after each finished run with (finished, total of this shard), from the worker
  /// threads one at a time (under a lock). May be empty.
  std::function<void(long, long)> progress;
};

/// One finished run.
struct SweepRun {
  long index = 0;
  std::uint64_t seed = 0;
  std::vector<std::pair<std::string, double>> drawn;  ///< RunVariation::drawn
  Status status = Status::kOk;
  double stopped_at = 0.0;
  long safety_warnings = 0;
  sim::Metrics metrics;
};

/// One numeric column of runs.csv and comparison.csv, in both files' order: its name and
/// its value for a run that stopped at `stopped_at` [s] after `safety_warnings` warnings
/// with these metrics.
struct OutcomeColumn {
  const char* name;
  double (*get)(double stopped_at, long safety_warnings, const sim::Metrics& metrics);
};
/// stopped_at, safety_warnings, then every metric of summary.json that is a number.
const std::vector<OutcomeColumn>& outcomeColumns();

/// The bounds of a sweep, checked before any run: a larger sweep would hold more memory
/// (its draws, rows and runs.csv grow with N) or take longer than one process should
/// (ticks); shard it, or split it over seeds.
inline constexpr long kMaxSweepRuns = 1000000;  ///< N, the whole sweep
/// Runs of this shard x ticks per run.
inline constexpr double kMaxSweepTicks = 1e10;

/// The most threads a sweep takes: 4 x std::thread::hardware_concurrency() (4 x 1 when the
/// hardware does not say).
int maxSweepJobs();

/// Throws ConfigError naming --runs, --jobs or --shard when an option is out of its range
/// (runs 1..kMaxSweepRuns, jobs 1..maxSweepJobs(), 1 <= K <= M). runSweep() checks it too.
void checkSweepOptions(const SweepOptions& options);

/// The same, and this shard's runs x the scenario's ticks per run against kMaxSweepTicks.
void checkSweepOptions(const SweepOptions& options, const Scenario& scenario);

/// What identifies a sweep (written to sweep.txt, checked by merge): shards of one sweep
/// agree on everything here but the shard index.
struct SweepIdentity {
  std::string scenario;  ///< the scenario's name
  long runs = 0;         ///< N
  std::uint64_t seed = 0;
  int shard_index = 1;
  int shard_count = 1;
  /// SHA-256 (hex) of Scenario::resolved_text: the scenario as run, after every --set.
  std::string scenario_sha256;
  /// Every file the scenario read (Scenario::input_files, in order): (its path, SHA-256
  /// (hex) of its contents). merge compares the digests, not the paths (the shards of a
  /// sweep may run on machines with other directories).
  std::vector<std::pair<std::string, std::string>> inputs;
};

/// The identity of `options`' shard of a sweep of `scenario`; reads every input file.
/// Throws ConfigError if one cannot be read.
SweepIdentity sweepIdentity(const Scenario& scenario, const SweepOptions& options);

/// The p-quantile (p in [0, 1]) of values (not empty), interpolating linearly between the
/// order statistics (numpy's default): position p (N - 1) in the sorted values.
double percentile(std::vector<double> values, double p);

/// Runs this shard's runs of the sweep; the result is sorted by index. A run that stops
/// early (Simulator::stopReason()) is a result like any other: its status and the metrics
/// up to the stop. Throws ConfigError for bad options (checkSweepOptions(), naming --runs,
/// --jobs, --shard) or a drawn model that is invalid, before any run. Each run keeps only
/// its metrics (its log holds only the latest row, SimulationSettings::keep_log), so memory
/// does not grow with the runs' duration beyond the torque columns the spectrum needs. When
/// fewer threads can be started than asked (std::system_error), runs on those that could.
std::vector<SweepRun> runSweep(const Scenario& scenario, const SweepOptions& options);

/// runs.csv: a header `run,seed,<drawn>...,status,stopped_at,safety_warnings,<metrics>...`
/// and one row per run, numbers in shortest round-trip form.
std::string runsCsv(const std::vector<SweepRun>& runs);

/// runs.csv parsed back: the header and the rows as text (for merge and summaries).
struct RunsTable {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  std::string text() const;  ///< back to runs.csv, byte for byte
};
/// Checks the table as runsCsv() writes it: LF line ends, a final line end, the header
/// (run, seed, the drawn columns, status, outcomeColumns() in order), per row a run index
/// and a seed (whole numbers), a known status and numbers elsewhere. Throws ConfigError
/// "<where>:LINE:COLUMN: <column>: expected ..., got '...'" (1-based; the column counts
/// characters) on the first problem.
RunsTable parseRunsCsv(const std::string& text, const std::string& where);

/// summary.json of a sweep, from its runs.csv: the identity, and per numeric column (all
/// but run and seed) min, p50, p95, p99, max (percentiles by linear interpolation between
/// the order statistics, numpy's default), the share of runs with max_constraint_value <= 0
/// and the count of each status.
std::string sweepSummaryJson(const SweepIdentity& identity, const RunsTable& table);

/// sweep.txt: the identity as KEY=VALUE lines (scenario, runs, seed, shard K/M,
/// scenario_sha256, then one `input=SHA256 PATH` per input file); and back: throws
/// ConfigError "<where>:LINE:COLUMN: ..." on a malformed line or value, "<where>: ..." for a
/// missing key.
std::string identityText(const SweepIdentity& identity);
SweepIdentity parseIdentity(const std::string& text, const std::string& where);

/// Joins shard tables of one sweep (same scenario name, N, seed, shard count, scenario
/// digest, input file digests and header) into the table the unsharded sweep writes.
/// Throws ConfigError naming what differs (and the shard, by `names[k]` if given, else
/// "shard k+1"), a run that does not belong to its shard (index out of range, another
/// shard's index, a seed that is not runSeed(S, index)), or a run index that is missing or
/// duplicated.
RunsTable mergeShards(const std::vector<SweepIdentity>& ids, const std::vector<RunsTable>& tables,
                      SweepIdentity& merged, const std::vector<std::string>& names = {});

}  // namespace safetwist::scenario
