#include "safetwist/scenario/sweep.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <thread>

#include "safetwist/scenario/seeds.hpp"
#include "safetwist/sim/csv_number.hpp"
#include "safetwist/sim/json_writer.hpp"

namespace safetwist::scenario {
namespace {

std::vector<std::string> splitLine(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream in(line);
  for (std::string cell; std::getline(in, cell, ',');) out.push_back(cell);
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

}  // namespace

const std::vector<OutcomeColumn>& outcomeColumns() {
  using M = sim::Metrics;
  static const std::vector<OutcomeColumn> columns = {
      {"stopped_at", [](double stopped_at, long, const M&) { return stopped_at; }},
      {"safety_warnings",
       [](double, long warnings, const M&) { return static_cast<double>(warnings); }},
      {"max_constraint_value", [](double, long, const M& m) { return m.max_constraint_value; }},
      {"violation_time", [](double, long, const M& m) { return m.violation_time; }},
      {"max_desired_constraint_value",
       [](double, long, const M& m) { return m.max_desired_constraint_value; }},
      {"rms_tracking_error", [](double, long, const M& m) { return m.rms_tracking_error; }},
      {"max_tracking_error", [](double, long, const M& m) { return m.max_tracking_error; }},
      {"rms_safe_tracking_error",
       [](double, long, const M& m) { return m.rms_safe_tracking_error; }},
      {"max_safe_tracking_error",
       [](double, long, const M& m) { return m.max_safe_tracking_error; }},
      {"rms_torque", [](double, long, const M& m) { return m.rms_torque; }},
      {"torque_variation", [](double, long, const M& m) { return m.torque_variation; }},
      {"torque_high_frequency_share",
       [](double, long, const M& m) { return m.torque_high_frequency_share; }},
      {"max_sigma_norm", [](double, long, const M& m) { return m.max_sigma_norm; }},
      {"gamma_max", [](double, long, const M& m) { return m.gamma_max; }},
      {"gamma_min", [](double, long, const M& m) { return m.gamma_min; }},
  };
  return columns;
}

double percentile(std::vector<double> values, double p) {
  std::sort(values.begin(), values.end());  // sorted from here on
  const double position = p * static_cast<double>(values.size() - 1);
  const auto below = static_cast<std::size_t>(std::floor(position));
  const std::size_t above = std::min(below + 1, values.size() - 1);
  const double fraction = position - static_cast<double>(below);
  return values[below] + fraction * (values[above] - values[below]);
}

std::vector<SweepRun> runSweep(const Scenario& scenario, const SweepOptions& o) {
  if (o.runs < 1) throw ConfigError("--runs: expected a whole number >= 1, got " + std::to_string(o.runs));
  if (o.jobs < 1) throw ConfigError("--jobs: expected a whole number >= 1, got " + std::to_string(o.jobs));
  if (o.shard_count < 1 || o.shard_index < 1 || o.shard_index > o.shard_count) {
    throw ConfigError("--shard: expected K/M with 1 <= K <= M, got " +
                      std::to_string(o.shard_index) + "/" + std::to_string(o.shard_count));
  }
  std::vector<long> indices;
  for (long i = o.shard_index - 1; i < o.runs; i += o.shard_count) indices.push_back(i);
  std::vector<SweepRun> runs(indices.size());
  // Draw every variation first: cheap, and drawVariation() rejects an invalid drawn model,
  // the one part that differs between runs. The rest (stages, tolerance, sizes) is the same
  // for every run, so building the first run's simulator validates it before any run.
  std::vector<RunVariation> variations;
  for (long i : indices) {
    variations.push_back(scenario.drawVariation(runSeed(o.seed, i)));
    variations.back().tolerance = o.tolerance;
  }
  if (!variations.empty()) scenario.makeSimulator(variations.front()).reset();

  std::atomic<std::size_t> next{0};
  std::mutex lock;  // guards progress and the first failure
  long finished = 0;
  std::exception_ptr failure;
  auto worker = [&] {
    for (std::size_t k = next++; k < indices.size(); k = next++) {
      std::unique_ptr<sim::Simulator> simulator;
      try {
        simulator = scenario.makeSimulator(variations[k]);
      } catch (...) {  // rethrown on the caller's thread after the join
        std::lock_guard<std::mutex> guard(lock);
        if (!failure) failure = std::current_exception();
        return;
      }
      SweepRun& r = runs[k];
      r.index = indices[k];
      r.seed = variations[k].seed;
      r.drawn = variations[k].drawn;
      r.status = simulator->run();
      const auto& log = simulator->log();
      r.stopped_at = simulator->stoppedAt();
      r.safety_warnings = simulator->safetyWarnings();
      r.metrics = sim::computeMetrics(log, simulator->constraints(), simulator->controlPeriod());
      if (o.progress) {
        std::lock_guard<std::mutex> guard(lock);
        o.progress(++finished, static_cast<long>(indices.size()));
      }
    }
  };
  const int threads = std::min<int>(o.jobs, static_cast<int>(std::max<std::size_t>(indices.size(), 1)));
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);
  return runs;
}

std::string runsCsv(const std::vector<SweepRun>& runs) {
  std::string out = "run,seed";
  if (!runs.empty()) {
    for (const auto& [name, _] : runs.front().drawn) out += "," + name;
  }
  out += ",status";
  for (const OutcomeColumn& c : outcomeColumns()) out += std::string(",") + c.name;
  out += '\n';
  for (const SweepRun& r : runs) {
    out += std::to_string(r.index) + ',' + std::to_string(r.seed);
    for (const auto& [_, value] : r.drawn) {
      out += ',';
      sim::appendShortestDouble(out, value);
    }
    out += ',' + std::string(toString(r.status));
    for (const OutcomeColumn& c : outcomeColumns()) {
      out += ',';
      sim::appendShortestDouble(out, c.get(r.stopped_at, r.safety_warnings, r.metrics));
    }
    out += '\n';
  }
  return out;
}

std::string RunsTable::text() const {
  auto join = [](const std::vector<std::string>& cells) {
    std::string line;
    for (std::size_t j = 0; j < cells.size(); ++j) line += (j ? "," : "") + cells[j];
    return line + "\n";
  };
  std::string out = join(header);
  for (const auto& row : rows) out += join(row);
  return out;
}

RunsTable parseRunsCsv(const std::string& text, const std::string& where) {
  RunsTable table;
  std::stringstream in(text);
  std::string line;
  if (!std::getline(in, line) || line.rfind("run,seed,", 0) != 0) {
    throw ConfigError(where + ": line 1: expected the header of a sweep's runs.csv (run,seed,...)");
  }
  table.header = splitLine(line);
  for (long number = 2; std::getline(in, line); ++number) {
    std::vector<std::string> cells = splitLine(line);
    if (cells.size() != table.header.size()) {
      throw ConfigError(where + ": line " + std::to_string(number) + ": expected " +
                        std::to_string(table.header.size()) + " columns, got " +
                        std::to_string(cells.size()));
    }
    table.rows.push_back(std::move(cells));
  }
  return table;
}

std::string sweepSummaryJson(const SweepIdentity& id, const RunsTable& table) {
  sim::JsonWriter j;
  j.beginObject();
  j.key("scenario").value(id.scenario);
  j.key("runs").value(id.runs);
  j.key("seed").value(std::to_string(id.seed));
  j.key("shard").value(std::to_string(id.shard_index) + "/" + std::to_string(id.shard_count));
  j.key("runs_in_table").value(static_cast<long>(table.rows.size()));
  const auto column = [&](const std::string& name) {
    return static_cast<std::size_t>(
        std::find(table.header.begin(), table.header.end(), name) - table.header.begin());
  };
  const std::size_t status_column = column("status");
  std::map<std::string, long> statuses;
  for (const auto& row : table.rows) ++statuses[row[status_column]];
  j.key("status").beginObject();
  for (const auto& [status, count] : statuses) j.key(status).value(count);
  j.endObject();
  const std::size_t constraint_column = column("max_constraint_value");
  long held = 0;
  for (const auto& row : table.rows) held += std::stod(row[constraint_column]) <= 0.0;
  j.key("constraint_held_share")
      .value(table.rows.empty() ? 0.0 : static_cast<double>(held) / static_cast<double>(table.rows.size()));
  j.key("metrics").beginObject();
  for (std::size_t c = 2; c < table.header.size(); ++c) {
    if (c == status_column || table.rows.empty()) continue;
    std::vector<double> values;
    for (const auto& row : table.rows) values.push_back(std::stod(row[c]));
    std::sort(values.begin(), values.end());
    j.key(table.header[c]).beginObject();
    j.key("min").value(values.front());
    j.key("p50").value(percentile(values, 0.50));
    j.key("p95").value(percentile(values, 0.95));
    j.key("p99").value(percentile(values, 0.99));
    j.key("max").value(values.back());
    j.endObject();
  }
  j.endObject();
  j.endObject();
  return j.str();
}

std::string identityText(const SweepIdentity& id) {
  return "scenario=" + id.scenario + "\nruns=" + std::to_string(id.runs) +
         "\nseed=" + std::to_string(id.seed) + "\nshard=" + std::to_string(id.shard_index) +
         "/" + std::to_string(id.shard_count) + "\n";
}

SweepIdentity parseIdentity(const std::string& text, const std::string& where) {
  SweepIdentity id;
  std::stringstream in(text);
  std::set<std::string> seen;
  try {
    for (std::string line; std::getline(in, line);) {
      const auto eq = line.find('=');
      if (eq == std::string::npos) throw ConfigError("expected KEY=VALUE, got '" + line + "'");
      const std::string key = line.substr(0, eq), value = line.substr(eq + 1);
      seen.insert(key);
      if (key == "scenario") id.scenario = value;
      else if (key == "runs") id.runs = std::stol(value);
      else if (key == "seed") id.seed = std::stoull(value);
      else if (key == "shard") {
        const auto slash = value.find('/');
        id.shard_index = std::stoi(value.substr(0, slash));
        id.shard_count = std::stoi(value.substr(slash + 1));
      } else {
        throw ConfigError("unknown key '" + key + "'");
      }
    }
  } catch (const ConfigError& e) {
    throw ConfigError(where + ": " + e.what());
  } catch (const std::exception&) {
    throw ConfigError(where + ": a value is not a number");
  }
  for (const char* key : {"scenario", "runs", "seed", "shard"}) {
    if (!seen.contains(key)) throw ConfigError(where + ": '" + key + "' is missing");
  }
  return id;
}

RunsTable mergeShards(const std::vector<SweepIdentity>& ids, const std::vector<RunsTable>& tables,
                      SweepIdentity& merged) {
  if (ids.empty()) throw ConfigError("merge: no shard directories given");
  const SweepIdentity& first = ids.front();
  RunsTable out;
  out.header = tables.front().header;
  for (std::size_t k = 0; k < ids.size(); ++k) {
    const SweepIdentity& id = ids[k];
    const std::string which = "shard " + std::to_string(k + 1);
    if (id.scenario != first.scenario || id.runs != first.runs || id.seed != first.seed ||
        id.shard_count != first.shard_count) {
      throw ConfigError("merge: " + which + " is from another sweep (scenario, runs, seed or "
                        "shard count differ from the first)");
    }
    if (tables[k].header != out.header) {
      throw ConfigError("merge: " + which + " has other columns than the first");
    }
    for (const auto& row : tables[k].rows) out.rows.push_back(row);
  }
  std::sort(out.rows.begin(), out.rows.end(), [](const auto& a, const auto& b) {
    return std::stol(a[0]) < std::stol(b[0]);
  });
  for (std::size_t i = 0; i < out.rows.size(); ++i) {
    const long index = std::stol(out.rows[i][0]);
    if (index != static_cast<long>(i)) {
      throw ConfigError("merge: run " + std::to_string(std::min<long>(index, static_cast<long>(i))) +
                        (index < static_cast<long>(i) ? " appears twice" : " is missing"));
    }
  }
  if (static_cast<long>(out.rows.size()) != first.runs) {
    throw ConfigError("merge: " + std::to_string(out.rows.size()) + " runs of " +
                      std::to_string(first.runs) + " (a shard is missing)");
  }
  merged = first;
  merged.shard_index = 1;
  merged.shard_count = 1;
  return out;
}

}  // namespace safetwist::scenario
