#include "safetwist/scenario/sweep.hpp"

#include <algorithm>
#include <atomic>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <sstream>
#include <system_error>
#include <thread>

#include "safetwist/scenario/seeds.hpp"
#include "safetwist/sim/csv_number.hpp"
#include "safetwist/sim/json_writer.hpp"
#include "safetwist/sim/sha256.hpp"

#include "text_checks.hpp"

namespace safetwist::scenario {
namespace {

/// One cell of a line and the 0-based offset of its first character in the line.
struct Cell {
  std::string text;
  std::size_t offset = 0;
};

std::vector<Cell> splitCells(const std::string& line) {
  std::vector<Cell> out;
  std::size_t start = 0;
  for (;;) {
    const std::size_t comma = line.find(',', start);
    out.push_back({line.substr(start, comma - start), start});
    if (comma == std::string::npos) return out;
    start = comma + 1;
  }
}

/// `text` split at '\n' into lines (without it); throws ConfigError "<where>:L:C: ..." for
/// a carriage return or a missing final line end (a file cut short).
std::vector<std::string> splitLines(const std::string& text, const std::string& where) {
  std::vector<std::string> lines;
  std::size_t start = 0;
  while (start < text.size()) {
    const std::size_t end = text.find('\n', start);
    std::string line =
        text.substr(start, end == std::string::npos ? std::string::npos : end - start);
    const std::string at = where + ":" + std::to_string(lines.size() + 1) + ":";
    if (const auto cr = line.find('\r'); cr != std::string::npos) {
      throw ConfigError(at + std::to_string(cr + 1) +
                        ": expected LF line ends, got a carriage return (CRLF line ends? the "
                        "file was converted: use the file as safetwist wrote it)");
    }
    if (end == std::string::npos) {
      throw ConfigError(at + std::to_string(line.size() + 1) +
                        ": expected a line end at the end of the file (was it cut short?)");
    }
    lines.push_back(std::move(line));
    start = end + 1;
  }
  return lines;
}

/// A whole number in 0..max written in decimal digits only, or nothing.
std::optional<std::uint64_t> wholeNumber(const std::string& text, std::uint64_t max) {
  if (text.empty() || text.size() > 20 ||
      text.find_first_not_of("0123456789") != std::string::npos) {
    return std::nullopt;
  }
  std::uint64_t value = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error != std::errc() || end != text.data() + text.size() || value > max) return std::nullopt;
  return value;
}

/// A number as runsCsv() writes it (shortest round trip, or nan, inf, -inf), or nothing.
std::optional<double> csvNumber(const std::string& text) {
  double value = 0.0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (text.empty() || error != std::errc() || end != text.data() + text.size()) return std::nullopt;
  return value;
}

/// Every status name (toString over the enumerators, which are contiguous from kOk).
const std::vector<std::string>& statusNames() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> out;
    for (int s = 0; toString(static_cast<Status>(s)) != "unknown"; ++s) {
      out.emplace_back(toString(static_cast<Status>(s)));
    }
    return out;
  }();
  return names;
}

std::string joined(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& name : names) out += (out.empty() ? "" : ", ") + name;
  return out;
}

/// Runs `simulator` to its end like Simulator::run(), giving `metrics` every row as it is
/// logged (the log may keep only its latest row).
Status runAccumulating(sim::Simulator& simulator, sim::MetricsAccumulator& metrics) {
  const sim::SimulationLog& log = simulator.log();
  long taken = log.rowsLogged();
  if (simulator.stopped()) return simulator.stopReason().status;
  while (!simulator.done()) {
    const Status s = simulator.step();
    if (log.rowsLogged() > taken) {  // step() logs at most one row
      metrics.add(log, log.rows() - 1);
      taken = log.rowsLogged();
    }
    if (s != Status::kOk && !sim::Simulator::isWarning(s)) return s;
  }
  return Status::kOk;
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

int maxSweepJobs() {
  return 4 * static_cast<int>(std::max(std::thread::hardware_concurrency(), 1U));
}

void checkSweepOptions(const SweepOptions& o) {
  if (o.runs < 1 || o.runs > kMaxSweepRuns) {
    throw ConfigError("--runs: expected a whole number from 1 to " + std::to_string(kMaxSweepRuns) +
                      " (more: shard the sweep or split it over seeds), got " +
                      std::to_string(o.runs));
  }
  if (o.jobs < 1 || o.jobs > maxSweepJobs()) {
    throw ConfigError("--jobs: expected a whole number from 1 to " +
                      std::to_string(maxSweepJobs()) + " (4 x the " +
                      std::to_string(maxSweepJobs() / 4) + " hardware threads), got " +
                      std::to_string(o.jobs));
  }
  if (o.shard_count < 1 || o.shard_index < 1 || o.shard_index > o.shard_count) {
    throw ConfigError("--shard: expected K/M with 1 <= K <= M, got " +
                      std::to_string(o.shard_index) + "/" + std::to_string(o.shard_count));
  }
}

void checkSweepOptions(const SweepOptions& o, const Scenario& scenario) {
  checkSweepOptions(o);
  const sim::SimulationSettings& settings = scenario.settings;
  const double ticks = std::round(settings.duration * settings.control_rate) + 1.0;
  if (!std::isfinite(ticks)) return;  // the simulator names the bad duration or rate
  // This shard's runs: i = K-1, K-1+M, ... below N.
  const long runs = (o.runs - o.shard_index) / o.shard_count + 1;
  const double total = static_cast<double>(runs) * ticks;
  if (total > kMaxSweepTicks) {
    char text[512];
    std::snprintf(text, sizeof(text),
                  "--runs: %ld runs x %.0f ticks (duration x control_rate + 1) = %.3g ticks, more "
                  "than the %.0e a sweep may take: fewer runs, a shorter duration, or shards",
                  runs, ticks, total, kMaxSweepTicks);
    throw ConfigError(text);
  }
}

SweepIdentity sweepIdentity(const Scenario& scenario, const SweepOptions& o) {
  SweepIdentity id{scenario.name, o.runs, o.seed, o.shard_index, o.shard_count, {}, {}};
  id.scenario_sha256 = sim::sha256Hex(scenario.resolved_text);
  for (const std::string& file : scenario.input_files) {
    id.inputs.emplace_back(file, sim::sha256FileHex(file));
  }
  return id;
}

std::vector<SweepRun> runSweep(const Scenario& scenario, const SweepOptions& o) {
  checkSweepOptions(o, scenario);
  std::vector<long> indices;
  for (long i = o.shard_index - 1; i < o.runs; i += o.shard_count) indices.push_back(i);
  std::vector<SweepRun> runs(indices.size());
  // Draw every variation first: cheap, and drawVariation() rejects an invalid drawn model,
  // the one part that differs between runs. The rest (stages, tolerance, sizes) is the same
  // for every run, so building the first run's simulator validates it before any run.
  std::vector<RunVariation> variations;
  variations.reserve(indices.size());
  for (long i : indices) {
    variations.push_back(scenario.drawVariation(runSeed(o.seed, i)));
    variations.back().tolerance = o.tolerance;
    variations.back().keep_log = false;  // only the metrics are kept: accumulated per row
  }
  if (!variations.empty()) scenario.makeSimulator(variations.front()).reset();

  std::atomic<std::size_t> next{0};
  std::atomic<bool> failed{false};
  std::mutex lock;  // guards progress and the first failure
  long finished = 0;
  std::exception_ptr failure;
  // Every exception stays on its thread until the join (one escaping a std::thread would
  // end the process); the first is rethrown on the caller's thread, and the others stop.
  auto worker = [&]() noexcept {
    try {
      for (std::size_t k = next++; k < indices.size() && !failed; k = next++) {
        std::unique_ptr<sim::Simulator> simulator = scenario.makeSimulator(variations[k]);
        const sim::SimulationLog& log = simulator->log();
        const long rows = (simulator->tickCount() - 1) / simulator->settings().log_decimation + 1;
        sim::MetricsAccumulator metrics(log, simulator->constraints(), simulator->controlPeriod(),
                                        1.0, 50.0, rows);
        SweepRun& r = runs[k];
        r.index = indices[k];
        r.seed = variations[k].seed;
        r.drawn = variations[k].drawn;
        r.status = runAccumulating(*simulator, metrics);
        r.stopped_at = simulator->stoppedAt();
        r.safety_warnings = simulator->safetyWarnings();
        simulator.reset();  // its memory goes before the spectrum's
        r.metrics = metrics.finish();
        if (o.progress) {
          std::lock_guard<std::mutex> guard(lock);
          o.progress(++finished, static_cast<long>(indices.size()));
        }
      }
    } catch (...) {
      std::lock_guard<std::mutex> guard(lock);
      if (!failure) failure = std::current_exception();
      failed = true;
    }
  };
  const int threads =
      std::min<int>(o.jobs, static_cast<int>(std::max<std::size_t>(indices.size(), 1)));
  std::vector<std::thread> pool;
  pool.reserve(static_cast<std::size_t>(threads - 1));
  for (int t = 1; t < threads; ++t) {
    try {
      pool.emplace_back(worker);
    } catch (const std::system_error&) {
      break;  // no more threads to be had (process or memory limits): run on those started
    }
  }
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
  const std::vector<std::string> lines = splitLines(text, where);
  const auto at = [&](std::size_t line, std::size_t offset) {
    return where + ":" + std::to_string(line) + ":" + std::to_string(offset + 1) + ": ";
  };
  if (lines.empty()) {
    throw ConfigError(where +
                      ":1:1: expected the header of a sweep's runs.csv (run,seed,...), "
                      "got an empty file");
  }
  // The header: run, seed, the drawn columns, status, then outcomeColumns() in order.
  RunsTable table;
  const std::vector<Cell> header = splitCells(lines[0]);
  for (const Cell& c : header) table.header.push_back(c.text);
  const auto expect_name = [&](std::size_t j, const std::string& name) {
    if (j >= header.size()) {
      throw ConfigError(at(1, lines[0].size()) + "expected the column '" + name +
                        "' of a sweep's runs.csv, got the end of the header");
    }
    if (header[j].text != name) {
      throw ConfigError(at(1, header[j].offset) + "expected the column '" + name +
                        "' of a sweep's runs.csv, got '" + header[j].text + "'");
    }
  };
  expect_name(0, "run");
  expect_name(1, "seed");
  // The drawn columns run up to status (or, when status is missing, to the first outcome
  // column, where status is then expected).
  const auto is_outcome = [](const std::string& name) {
    return std::any_of(outcomeColumns().begin(), outcomeColumns().end(),
                       [&](const OutcomeColumn& c) { return name == c.name; });
  };
  std::size_t status_column = 2;
  std::set<std::string> drawn;
  for (; status_column < header.size(); ++status_column) {
    const std::string& name = header[status_column].text;
    if (name == "status" || is_outcome(name)) break;
    if (name.empty() || !drawn.insert(name).second || name == "run" || name == "seed") {
      throw ConfigError(at(1, header[status_column].offset) +
                        "expected a drawn column (mismatch.NAME, disturbance_scale, ...) or "
                        "'status', got '" +
                        detail::printable(name) + "'" + (name.empty() ? "" : " again"));
    }
    // The names become summary.json's keys: printable UTF-8 only.
    if (const std::string problem = detail::nameProblem(name); !problem.empty()) {
      throw ConfigError(at(1, header[status_column].offset) +
                        "expected a drawn column name, got '" + detail::printable(name) + "' (" +
                        problem + ")");
    }
  }
  expect_name(status_column, "status");
  for (std::size_t c = 0; c < outcomeColumns().size(); ++c) {
    expect_name(status_column + 1 + c, outcomeColumns()[c].name);
  }
  if (header.size() > status_column + 1 + outcomeColumns().size()) {
    const Cell& extra = header[status_column + 1 + outcomeColumns().size()];
    throw ConfigError(at(1, extra.offset) + "expected the end of the header after '" +
                      outcomeColumns().back().name + "', got '" + extra.text + "'");
  }
  // The rows.
  for (std::size_t l = 1; l < lines.size(); ++l) {
    const std::size_t number = l + 1;
    const std::vector<Cell> cells = splitCells(lines[l]);
    if (cells.size() != header.size()) {
      throw ConfigError(at(number, 0) + "expected " + std::to_string(header.size()) +
                        " columns (as in the header), got " + std::to_string(cells.size()));
    }
    for (std::size_t j = 0; j < cells.size(); ++j) {
      const Cell& c = cells[j];
      const std::string prefix = at(number, c.offset) + table.header[j] + ": ";
      if (j == 0 && !wholeNumber(c.text, static_cast<std::uint64_t>(kMaxSweepRuns) - 1)) {
        throw ConfigError(prefix + "expected a run index (a whole number from 0 to " +
                          std::to_string(kMaxSweepRuns - 1) + "), got '" + c.text + "'");
      }
      if (j == 1 && !wholeNumber(c.text, UINT64_MAX)) {
        throw ConfigError(prefix + "expected a seed (a whole number below 2^64), got '" + c.text +
                          "'");
      }
      if (j == status_column &&
          std::find(statusNames().begin(), statusNames().end(), c.text) == statusNames().end()) {
        throw ConfigError(prefix + "expected a status (" + joined(statusNames()) + "), got '" +
                          c.text + "'");
      }
      if (j >= 2 && j != status_column && !csvNumber(c.text)) {
        throw ConfigError(prefix + "expected a number, got '" + c.text + "'");
      }
    }
    std::vector<std::string> row;
    row.reserve(cells.size());
    for (const Cell& c : cells) row.push_back(c.text);
    table.rows.push_back(std::move(row));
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
  // The table comes from parseRunsCsv() (which checks every cell); a table made otherwise
  // is still refused cleanly.
  const auto column = [&](const std::string& name) {
    const auto at = std::find(table.header.begin(), table.header.end(), name);
    if (at == table.header.end()) throw ConfigError("runs.csv: no column '" + name + "'");
    return static_cast<std::size_t>(at - table.header.begin());
  };
  const auto number = [&](const std::vector<std::string>& row, std::size_t c) {
    const std::optional<double> value = c < row.size() ? csvNumber(row[c]) : std::nullopt;
    if (!value) throw ConfigError("runs.csv: " + table.header[c] + ": expected a number");
    return *value;
  };
  const std::size_t status_column = column("status");
  std::map<std::string, long> statuses;
  for (const auto& row : table.rows) {
    if (row.size() != table.header.size()) throw ConfigError("runs.csv: a row has other columns");
    ++statuses[row[status_column]];
  }
  j.key("status").beginObject();
  for (const auto& [status, count] : statuses) j.key(status).value(count);
  j.endObject();
  const std::size_t constraint_column = column("max_constraint_value");
  long held = 0;
  for (const auto& row : table.rows) held += number(row, constraint_column) <= 0.0;
  j.key("constraint_held_share")
      .value(table.rows.empty()
                 ? 0.0
                 : static_cast<double>(held) / static_cast<double>(table.rows.size()));
  j.key("metrics").beginObject();
  for (std::size_t c = 2; c < table.header.size(); ++c) {
    if (c == status_column || table.rows.empty()) continue;
    std::vector<double> values;
    for (const auto& row : table.rows) values.push_back(number(row, c));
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
  std::string out =
      "scenario=" + id.scenario + "\nruns=" + std::to_string(id.runs) +
      "\nseed=" + std::to_string(id.seed) + "\nshard=" + std::to_string(id.shard_index) + "/" +
      std::to_string(id.shard_count) + "\nscenario_sha256=" + id.scenario_sha256 + "\n";
  for (const auto& [path, digest] : id.inputs) out += "input=" + digest + " " + path + "\n";
  return out;
}

namespace {

bool isDigest(const std::string& text) {
  return text.size() == 64 && text.find_first_not_of("0123456789abcdef") == std::string::npos;
}

}  // namespace

SweepIdentity parseIdentity(const std::string& text, const std::string& where) {
  SweepIdentity id;
  std::set<std::string> seen;
  const std::vector<std::string> lines = splitLines(text, where);
  for (std::size_t l = 0; l < lines.size(); ++l) {
    const std::string& line = lines[l];
    const std::string at = where + ":" + std::to_string(l + 1) + ":";
    const auto eq = line.find('=');
    if (eq == std::string::npos || eq == 0) {
      throw ConfigError(at + "1: expected KEY=VALUE, got '" + line + "'");
    }
    const std::string key = line.substr(0, eq), value = line.substr(eq + 1);
    const std::string value_at = at + std::to_string(eq + 2) + ": " + key + ": ";
    if (key != "input" && !seen.insert(key).second) {
      throw ConfigError(at + "1: '" + key + "' appears twice");
    }
    if (key == "scenario") {
      if (value.empty()) throw ConfigError(value_at + "expected the scenario's name, got nothing");
      // The name goes into summary.json and messages, as the loader's rule for names says.
      if (const std::string problem = detail::nameProblem(value); !problem.empty()) {
        throw ConfigError(value_at + "expected the scenario's name, got '" +
                          detail::printable(value) + "' (" + problem + ")");
      }
      id.scenario = value;
    } else if (key == "runs") {
      const auto runs = wholeNumber(value, static_cast<std::uint64_t>(kMaxSweepRuns));
      if (!runs || *runs < 1) {
        throw ConfigError(value_at + "expected a whole number from 1 to " +
                          std::to_string(kMaxSweepRuns) + ", got '" + value + "'");
      }
      id.runs = static_cast<long>(*runs);
    } else if (key == "seed") {
      const auto seed = wholeNumber(value, UINT64_MAX);
      if (!seed)
        throw ConfigError(value_at + "expected a whole number below 2^64, got '" + value + "'");
      id.seed = *seed;
    } else if (key == "shard") {
      const auto slash = value.find('/');
      const auto index = wholeNumber(value.substr(0, slash), INT32_MAX);
      const auto count = slash == std::string::npos
                             ? std::nullopt
                             : wholeNumber(value.substr(slash + 1), INT32_MAX);
      if (!index || !count || *index < 1 || *index > *count) {
        throw ConfigError(value_at + "expected K/M with 1 <= K <= M, got '" + value + "'");
      }
      id.shard_index = static_cast<int>(*index);
      id.shard_count = static_cast<int>(*count);
    } else if (key == "scenario_sha256") {
      if (!isDigest(value)) {
        throw ConfigError(value_at + "expected 64 lowercase hexadecimal digits, got '" + value +
                          "'");
      }
      id.scenario_sha256 = value;
    } else if (key == "input") {
      const std::string digest = value.substr(0, 64);
      if (!isDigest(digest) || value.size() < 66 || value[64] != ' ') {
        throw ConfigError(value_at +
                          "expected SHA256 PATH (64 lowercase hexadecimal digits, a "
                          "space, the file's path), got '" +
                          value + "'");
      }
      id.inputs.emplace_back(value.substr(65), digest);
    } else {
      throw ConfigError(at + "1: unknown key '" + key +
                        "' (expected scenario, runs, seed, shard, scenario_sha256, input)");
    }
  }
  for (const char* key : {"scenario", "runs", "seed", "shard", "scenario_sha256"}) {
    if (!seen.contains(key)) {
      throw ConfigError(where + ": '" + key + "' is missing (" +
                        (std::string(key) == "scenario_sha256"
                             ? "written by an older safetwist? run that shard again"
                             : "not a sweep's sweep.txt?") +
                        ")");
    }
  }
  return id;
}

RunsTable mergeShards(const std::vector<SweepIdentity>& ids, const std::vector<RunsTable>& tables,
                      SweepIdentity& merged, const std::vector<std::string>& names) {
  if (ids.empty() || tables.size() != ids.size()) {
    throw ConfigError("merge: no shard directories given");
  }
  const auto name = [&](std::size_t k) {
    return k < names.size() ? names[k] : "shard " + std::to_string(k + 1);
  };
  const SweepIdentity& first = ids.front();
  RunsTable out;
  out.header = tables.front().header;
  std::vector<std::pair<long, const std::vector<std::string>*>> rows;  // (run index, row)
  for (std::size_t k = 0; k < ids.size(); ++k) {
    const SweepIdentity& id = ids[k];
    const std::string which = name(k);
    const std::string another = "merge: " + which + " is from another sweep than " + name(0) + ": ";
    if (id.scenario != first.scenario) {
      throw ConfigError(another + "scenario '" + id.scenario + "', not '" + first.scenario + "'");
    }
    if (id.runs != first.runs || id.seed != first.seed || id.shard_count != first.shard_count) {
      throw ConfigError(another + "runs, seed, shard count " + std::to_string(id.runs) + ", " +
                        std::to_string(id.seed) + ", " + std::to_string(id.shard_count) + ", not " +
                        std::to_string(first.runs) + ", " + std::to_string(first.seed) + ", " +
                        std::to_string(first.shard_count));
    }
    if (id.scenario_sha256 != first.scenario_sha256) {
      throw ConfigError(another +
                        "the scenario as run (its text after every --set) differs "
                        "(scenario_sha256 " +
                        id.scenario_sha256 + ", not " + first.scenario_sha256 + ")");
    }
    if (id.inputs.size() != first.inputs.size()) {
      throw ConfigError(another + "it read " + std::to_string(id.inputs.size()) +
                        " input files, not " + std::to_string(first.inputs.size()));
    }
    for (std::size_t f = 0; f < id.inputs.size(); ++f) {
      if (id.inputs[f].second != first.inputs[f].second) {
        throw ConfigError(another + "input file " + std::to_string(f + 1) + ", " +
                          id.inputs[f].first + ", differs from " + first.inputs[f].first +
                          " (sha256 " + id.inputs[f].second + ", not " + first.inputs[f].second +
                          ")");
      }
    }
    if (tables[k].header != out.header) {
      throw ConfigError("merge: " + which + " has other columns than " + name(0));
    }
    for (const auto& row : tables[k].rows) {
      const auto index = wholeNumber(row.at(0), static_cast<std::uint64_t>(kMaxSweepRuns));
      const std::uint64_t seed = wholeNumber(row.at(1), UINT64_MAX).value_or(0);
      const std::string run = "merge: " + which + ": run " + row[0] + ": ";
      if (!index || static_cast<long>(*index) >= first.runs) {
        throw ConfigError(run + "expected a run index below runs = " + std::to_string(first.runs));
      }
      if (static_cast<long>(*index % static_cast<std::uint64_t>(id.shard_count)) !=
          id.shard_index - 1) {
        throw ConfigError(run + "not a run of shard " + std::to_string(id.shard_index) + "/" +
                          std::to_string(id.shard_count) + " (its runs i have i mod " +
                          std::to_string(id.shard_count) + " = " +
                          std::to_string(id.shard_index - 1) + ")");
      }
      if (seed != runSeed(first.seed, *index)) {
        throw ConfigError(run + "expected the seed " + std::to_string(runSeed(first.seed, *index)) +
                          " (run " + row[0] + " of a sweep with seed " +
                          std::to_string(first.seed) + "), got " + row[1]);
      }
      rows.emplace_back(static_cast<long>(*index), &row);
    }
  }
  std::sort(rows.begin(), rows.end(),
            [](const auto& a, const auto& b) { return a.first < b.first; });
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const long index = rows[i].first;
    if (index != static_cast<long>(i)) {
      throw ConfigError("merge: run " +
                        std::to_string(std::min<long>(index, static_cast<long>(i))) +
                        (index < static_cast<long>(i) ? " appears twice" : " is missing"));
    }
  }
  if (static_cast<long>(rows.size()) != first.runs) {
    throw ConfigError("merge: " + std::to_string(rows.size()) + " runs of " +
                      std::to_string(first.runs) + " (a shard is missing)");
  }
  out.rows.reserve(rows.size());
  for (const auto& [_, row] : rows) out.rows.push_back(*row);
  merged = first;
  merged.shard_index = 1;
  merged.shard_count = 1;
  return out;
}

}  // namespace safetwist::scenario
