// Fuzz target: the readers of `safetwist merge` (fuzz/README.md).
//
// The bytes are up to three shards, each a sweep.txt and a runs.csv, separated by lines
// "%%": SWEEP1 %% RUNS1 [%% SWEEP2 %% RUNS2 [%% SWEEP3 %% RUNS3]]. They go through what
// merge does with the files of its shard directories: parseIdentity, parseRunsCsv,
// mergeShards and sweepSummaryJson.
//
// Properties (a violation aborts, see fuzz_check.hpp):
//   - a malformed file ends in a ConfigError whose message starts with the file's name
//     ("shardK/sweep.txt: ...", "shardK/runs.csv: ..."); mergeShards's own errors start
//     with "merge:"; no other exception, no crash, no sanitizer finding;
//   - a table that parses writes back (RunsTable::text) to text that parses to the same
//     table, and its summary is written without an exception and holds no bare nan or inf
//     (JSON has neither);
//   - a merge that succeeds has exactly `runs` rows, numbered 0, 1, ..., runs - 1 in order.

#include <cstdint>
#include <exception>
#include <optional>
#include <string>
#include <typeinfo>
#include <vector>

#include "fuzz_check.hpp"
#include "safetwist/common/error.hpp"
#include "safetwist/scenario/sweep.hpp"

namespace {

namespace sc = safetwist::scenario;

constexpr std::size_t kMaxInput = std::size_t{64} * 1024;

std::vector<std::string> segments(const std::string& text) {
  std::vector<std::string> out(1);
  std::size_t at = 0;
  while (at <= text.size()) {
    std::size_t end = text.find('\n', at);
    if (end == std::string::npos) end = text.size();
    const std::string line = text.substr(at, end - at);
    if (line == "%%") {
      out.emplace_back();
    } else {
      out.back() += line;
      if (end < text.size()) out.back() += '\n';
    }
    at = end + 1;
  }
  return out;
}

bool startsWith(const std::string& text, const std::string& prefix) {
  return text.rfind(prefix, 0) == 0;
}

/// Runs `read`, which may throw only a ConfigError whose message starts with `where`.
template <class Read>
auto expectOnlyConfigError(const std::string& where, Read read)
    -> std::optional<decltype(read())> {
  try {
    return read();
  } catch (const safetwist::ConfigError& e) {
    SAFETWIST_FUZZ_CHECK(startsWith(e.what(), where), "message does not start with %s: %s",
                         where.c_str(), e.what());
  } catch (const std::exception& e) {
    SAFETWIST_FUZZ_CHECK(false, "%s: unexpected exception %s: %s", where.c_str(),
                         typeid(e).name(), e.what());
  }
  return std::nullopt;
}

void checkSummary(const sc::SweepIdentity& id, const sc::RunsTable& table) {
  std::string json;
  try {
    json = sc::sweepSummaryJson(id, table);
  } catch (const std::exception& e) {
    SAFETWIST_FUZZ_CHECK(false, "sweepSummaryJson threw %s on a table that parsed: %s",
                         typeid(e).name(), e.what());
  }
  for (const char* bare : {": nan", ": inf", ": -inf", ":nan", ":inf", ":-inf"}) {
    SAFETWIST_FUZZ_CHECK(json.find(bare) == std::string::npos, "summary has '%s'", bare);
  }
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) { return 0; }

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > kMaxInput) return 0;
  const std::vector<std::string> parts =
      segments(std::string(reinterpret_cast<const char*>(data), size));
  std::vector<sc::SweepIdentity> ids;
  std::vector<sc::RunsTable> tables;
  bool all_parsed = true;
  for (std::size_t k = 0; k < 3 && 2 * k < parts.size(); ++k) {
    const std::string dir = "shard" + std::to_string(k + 1);
    const auto id = expectOnlyConfigError(dir + "/sweep.txt", [&] {
      return sc::parseIdentity(parts[2 * k], dir + "/sweep.txt");
    });
    const std::string runs_text = 2 * k + 1 < parts.size() ? parts[2 * k + 1] : "";
    const auto table = expectOnlyConfigError(dir + "/runs.csv", [&] {
      return sc::parseRunsCsv(runs_text, dir + "/runs.csv");
    });
    if (table) {
      const auto again = expectOnlyConfigError(dir + "/again.csv", [&] {
        return sc::parseRunsCsv(table->text(), dir + "/again.csv");
      });
      SAFETWIST_FUZZ_CHECK(again && again->header == table->header && again->rows == table->rows,
                           "%s/runs.csv does not survive text() and parsing again", dir.c_str());
      if (id) checkSummary(*id, *table);
    }
    if (!id || !table) {
      all_parsed = false;
      continue;
    }
    ids.push_back(*id);
    tables.push_back(*table);
  }
  if (!all_parsed || ids.empty()) return 0;
  sc::SweepIdentity merged;
  const auto table = expectOnlyConfigError("merge:", [&] {
    return sc::mergeShards(ids, tables, merged);
  });
  if (!table) return 0;
  SAFETWIST_FUZZ_CHECK(static_cast<long>(table->rows.size()) == merged.runs,
                       "merged %zu rows of a sweep of %ld runs", table->rows.size(), merged.runs);
  for (std::size_t i = 0; i < table->rows.size(); ++i) {
    SAFETWIST_FUZZ_CHECK(!table->rows[i].empty() && table->rows[i][0] == std::to_string(i),
                         "merged row %zu is run '%s'", i,
                         table->rows[i].empty() ? "" : table->rows[i][0].c_str());
  }
  checkSummary(merged, *table);
  return 0;
}
