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
//     table, and its summary is written without an exception, is valid UTF-8 and holds no
//     bare word but true, false and null (a nan or inf written as a number would be one);
//   - a merge that succeeds has exactly `runs` rows, numbered 0, 1, ..., runs - 1 in order.

#include <cctype>
#include <cstdint>
#include <exception>
#include <optional>
#include <string>
#include <typeinfo>
#include <vector>

#include "safetwist/common/error.hpp"
#include "safetwist/scenario/sweep.hpp"

#include "fuzz_check.hpp"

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
auto expectOnlyConfigError(const std::string& where, Read read) -> std::optional<decltype(read())> {
  try {
    return read();
  } catch (const safetwist::ConfigError& e) {
    SAFETWIST_FUZZ_CHECK(startsWith(e.what(), where), "message does not start with %s: %s",
                         where.c_str(), e.what());
  } catch (const std::exception& e) {
    SAFETWIST_FUZZ_CHECK(false, "%s: unexpected exception %s: %s", where.c_str(), typeid(e).name(),
                         e.what());
  }
  return std::nullopt;
}

/// True if `text` is valid UTF-8 (shortest forms, no surrogates, at most U+10FFFF).
bool validUtf8(const std::string& text) {
  for (std::size_t i = 0; i < text.size();) {
    const auto c = static_cast<unsigned char>(text[i]);
    std::size_t length = c < 0x80                 ? 1
                         : c >= 0xC2 && c <= 0xDF ? 2
                         : c >= 0xE0 && c <= 0xEF ? 3
                         : c >= 0xF0 && c <= 0xF4 ? 4
                                                  : 0;
    if (length == 0 || i + length > text.size()) return false;
    std::uint32_t code = length == 1 ? c : c & (0x7F >> length);
    for (std::size_t k = 1; k < length; ++k) {
      const auto next = static_cast<unsigned char>(text[i + k]);
      if ((next & 0xC0) != 0x80) return false;
      code = (code << 6) | (next & 0x3F);
    }
    if ((length == 3 && code < 0x800) || (length == 4 && code < 0x10000) ||
        (code >= 0xD800 && code <= 0xDFFF) || code > 0x10FFFF) {
      return false;
    }
    i += length;
  }
  return true;
}

/// The bare words of a JSON text (outside its strings): JSON allows true, false and null
/// only, so a nan or inf written as a number shows here. Returns the first other word.
std::string unexpectedBareWord(const std::string& json) {
  bool in_string = false;
  for (std::size_t i = 0; i < json.size(); ++i) {
    const char c = json[i];
    if (in_string) {
      if (c == '\\')
        ++i;
      else if (c == '"')
        in_string = false;
      continue;
    }
    if (c == '"') {
      in_string = true;
    } else if (std::isalpha(static_cast<unsigned char>(c)) != 0 &&
               (i == 0 || std::isalnum(static_cast<unsigned char>(json[i - 1])) == 0)) {
      std::size_t end = i;
      while (end < json.size() && std::isalpha(static_cast<unsigned char>(json[end])) != 0) ++end;
      const std::string word = json.substr(i, end - i);
      // e and E are exponents of numbers (1e-05): they follow a digit, so are not reached.
      if (word != "true" && word != "false" && word != "null") return word;
      i = end - 1;
    }
  }
  return "";
}

void checkSummary(const sc::SweepIdentity& id, const sc::RunsTable& table) {
  std::string json;
  try {
    json = sc::sweepSummaryJson(id, table);
  } catch (const std::exception& e) {
    SAFETWIST_FUZZ_CHECK(false, "sweepSummaryJson threw %s on a table that parsed: %s",
                         typeid(e).name(), e.what());
  }
  SAFETWIST_FUZZ_CHECK(validUtf8(json), "the summary is not valid UTF-8");
  const std::string word = unexpectedBareWord(json);
  SAFETWIST_FUZZ_CHECK(word.empty(), "the summary has the bare word '%s'", word.c_str());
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
    const auto id = expectOnlyConfigError(
        dir + "/sweep.txt", [&] { return sc::parseIdentity(parts[2 * k], dir + "/sweep.txt"); });
    const std::string runs_text = 2 * k + 1 < parts.size() ? parts[2 * k + 1] : "";
    const auto table = expectOnlyConfigError(
        dir + "/runs.csv", [&] { return sc::parseRunsCsv(runs_text, dir + "/runs.csv"); });
    if (table) {
      const auto again = expectOnlyConfigError(
          dir + "/again.csv", [&] { return sc::parseRunsCsv(table->text(), dir + "/again.csv"); });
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
  const auto table =
      expectOnlyConfigError("merge:", [&] { return sc::mergeShards(ids, tables, merged); });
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
