// Sweeps and merge under bad input and tight resources: malformed shards are refused with
// FILE:LINE:COLUMN, shards of another sweep (another --set, another input file) are refused,
// --runs and --jobs are bounded, a thread that cannot be started does not end the process,
// a sweep keeps no per-run log, and a run that stops is that run's result.

#include <sys/resource.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <system_error>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "safetwist/scenario/comparison.hpp"
#include "safetwist/scenario/seeds.hpp"
#include "safetwist/scenario/sweep.hpp"
#include "safetwist/sim/metrics.hpp"
#include "safetwist/sim/sha256.hpp"

#include "support/mujoco.hpp"

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define SAFETWIST_SANITIZED 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
#define SAFETWIST_SANITIZED 1
#endif
#endif

namespace safetwist::scenario {
namespace {

const std::string kPaper = std::string(SAFETWIST_SOURCE_DIR) + "/scenarios/paper.yaml";

/// The paper scenario cut to 1.5 s with model and disturbance draws (a few ms per run).
Scenario shortUncertain(const std::vector<std::string>& extra = {}) {
  std::vector<std::string> overrides = {
      "duration=1.5",
      "uncertainty={controller_model: {relative: 0.3}, disturbance_scale: {min: 0.5, max: 3}}",
  };
  overrides.insert(overrides.end(), extra.begin(), extra.end());
  return loadScenario(kPaper, overrides);
}

/// The message of the ConfigError that `f` throws ("" and a failure if none).
template <typename F>
std::string errorOf(F&& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected a ConfigError";
  return "";
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

// ---- SHA-256 ---------------------------------------------------------------------------

TEST(Sha256, Fips180TestVectors) {
  // FIPS 180-2 appendix B.1 and B.2 (one and two blocks), B.3 (a million 'a'), and the empty
  // message.
  EXPECT_EQ(sim::sha256Hex("abc"),
            "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(sim::sha256Hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  EXPECT_EQ(sim::sha256Hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  // A million 'a' given in uneven pieces (the block buffer's edges: 1, 63, 64, 65 bytes).
  const std::string a(1000000, 'a');
  sim::Sha256 hash;
  std::size_t at = 0;
  for (std::size_t piece : {1, 63, 64, 65, 127}) {
    hash.update(a.data() + at, piece);
    at += piece;
  }
  hash.update(a.data() + at, a.size() - at);
  const auto digest = hash.digest();
  char hex[65];
  for (std::size_t i = 0; i < 32; ++i) std::snprintf(hex + 2 * i, 3, "%02x", digest[i]);
  EXPECT_EQ(std::string(hex), "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
}

TEST(Sha256, FileDigestIsTheDigestOfItsContentsAndAMissingFileIsAnError) {
  const auto path = std::filesystem::temp_directory_path() /
                    ("safetwist-sha-" + std::to_string(::getpid()) + ".txt");
  {
    std::ofstream out(path, std::ios::binary);
    out << "abc";
  }
  EXPECT_EQ(sim::sha256FileHex(path.string()), sim::sha256Hex("abc"));
  std::filesystem::remove(path);
  EXPECT_TRUE(contains(errorOf([&] { sim::sha256FileHex(path.string()); }), path.string()));
}

// ---- malformed runs.csv and sweep.txt --------------------------------------------------

/// A valid runs.csv of N hand-made runs of a sweep with seed S (no simulation), with one
/// drawn column.
std::string handMadeRunsCsv(long n, std::uint64_t seed, int shard_index = 1, int shard_count = 1) {
  std::vector<SweepRun> runs;
  for (long i = shard_index - 1; i < n; i += shard_count) {
    SweepRun r;
    r.index = i;
    r.seed = runSeed(seed, static_cast<std::uint64_t>(i));
    r.drawn = {{"disturbance_scale", 1.0 + 0.25 * static_cast<double>(i)}};
    r.stopped_at = 2.0;
    r.metrics.max_constraint_value = -0.5 + 0.1 * static_cast<double>(i);
    runs.push_back(r);
  }
  return runsCsv(runs);
}

/// The runs.csv text with `from` replaced by `to` once (which must occur).
std::string edited(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

/// Every column of the text's header, without `name`, in every line.
std::string withoutColumn(const std::string& text, const std::string& name) {
  std::vector<std::vector<std::string>> lines;
  std::stringstream in(text);
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> cells;
    std::stringstream cs(line);
    for (std::string c; std::getline(cs, c, ',');) cells.push_back(c);
    lines.push_back(cells);
  }
  const auto j = std::find(lines[0].begin(), lines[0].end(), name) - lines[0].begin();
  std::string out;
  for (auto& cells : lines) {
    cells.erase(cells.begin() + j);
    for (std::size_t k = 0; k < cells.size(); ++k) out += (k ? "," : "") + cells[k];
    out += '\n';
  }
  return out;
}

TEST(MergeInput, AWellFormedTableReadsBackByteForByte) {
  const std::string text = handMadeRunsCsv(4, 9);
  EXPECT_EQ(parseRunsCsv(text, "s/runs.csv").text(), text);
}

TEST(MergeInput, MalformedRunsCsvNamesFileLineColumnAndWhatWasExpected) {
  const std::string good = handMadeRunsCsv(3, 9);
  const std::string seed1 = std::to_string(runSeed(9, 1));
  const auto check = [](const std::string& text, const std::string& location,
                        const std::string& expected) {
    const std::string message = errorOf([&] { parseRunsCsv(text, "d/runs.csv"); });
    EXPECT_TRUE(contains(message, "d/runs.csv:" + location + ": ")) << message;
    EXPECT_TRUE(contains(message, expected)) << message;
  };
  // Columns missing from the header (today: a segfault, or std::bad_alloc).
  const std::string no_status = withoutColumn(good, "status");
  check(no_status, "1:" + std::to_string(no_status.find("stopped_at") + 1),
        "expected the column 'status' of a sweep's runs.csv, got 'stopped_at'");
  const std::string no_max = withoutColumn(good, "max_constraint_value");
  check(no_max, "1:" + std::to_string(no_max.find("violation_time") + 1),
        "expected the column 'max_constraint_value' of a sweep's runs.csv, got 'violation_time'");
  check(edited(good, "gamma_min\n", "gamma_min,extra\n"),
        "1:" + std::to_string(good.find("gamma_min") + 11), "expected the end of the header");
  check("seed,run\n", "1:1", "expected the column 'run'");
  check("", "1:1", "got an empty file");
  // Cells that are not what the column holds (today: "stod", "stol", or accepted).
  check(edited(good, "\n1,", "\n1.5x,"), "3:1", "run: expected a run index");
  check(edited(good, "\n1," + seed1, "\n1,12ab"), "3:3", "seed: expected a seed");
  check(edited(good, "\n1," + seed1, "\n1,-1"), "3:3", "seed: expected a seed");
  check(edited(good, "\n1," + seed1 + ",1.25,ok", "\n1," + seed1 + ",1.25,fine"),
        "3:" + std::to_string(3 + seed1.size() + 6), "status: expected a status (ok, ");
  check(edited(good, "\n1," + seed1 + ",1.25,ok,2,", "\n1," + seed1 + ",1.25,ok,two,"),
        "3:" + std::to_string(3 + seed1.size() + 9), "stopped_at: expected a number, got 'two'");
  check(edited(good, "\n1," + seed1 + ",1.25", "\n1," + seed1 + ", 1.25"),
        "3:" + std::to_string(3 + seed1.size() + 1), "disturbance_scale: expected a number");
  check(edited(good, "\n1," + seed1 + ",", "\n1," + seed1 + ",,"), "3:1", "expected 19 columns");
  // Line ends: CRLF (today: accepted by accident or a misleading message), a file cut short.
  std::string crlf;
  for (char c : good) crlf += c == '\n' ? std::string("\r\n") : std::string(1, c);
  check(crlf, "1:" + std::to_string(good.find('\n') + 1), "carriage return");
  const std::string cut = good.substr(0, good.size() - 5);
  check(cut, "4:" + std::to_string(cut.size() - cut.rfind('\n')),
        "expected a line end at the end of the file");
  // A drawn column's name becomes a key of summary.json: printable UTF-8 only (found by the
  // merge fuzzer: a name with bytes that are not UTF-8 made summary.json invalid).
  check(edited(good, "disturbance_scale,", "disturbance\xff_scale,"), "1:10",
        "expected a drawn column name, got 'disturbance\\xff_scale' (byte 12 (0xff) is not UTF-8)");
  check(edited(good, "disturbance_scale,", "disturbance\x01_scale,"), "1:10",
        "byte 12 is a control character");
}

TEST(MergeInput, SummaryOfATableWithoutItsColumnsIsAnErrorNotACrash) {
  RunsTable table;  // made by hand, not by parseRunsCsv
  table.header = {"run", "seed", "stopped_at"};
  table.rows = {{"0", "1", "2"}};
  EXPECT_TRUE(contains(errorOf([&] {
                         sweepSummaryJson({"x", 1, 0, 1, 1, "", {}}, table);
                       }),
                       "no column 'status'"));
}

TEST(MergeInput, MalformedSweepTxtNamesFileLineColumnAndWhatWasExpected) {
  SweepIdentity id{
      "paper", 3, 9, 1, 2, sim::sha256Hex("text"), {{"/m/a.xml", sim::sha256Hex("a")}}};
  const std::string good = identityText(id);
  // It reads back as written.
  const SweepIdentity back = parseIdentity(good, "d/sweep.txt");
  EXPECT_EQ(identityText(back), good);
  EXPECT_EQ(back.inputs, id.inputs);
  const auto check = [](const std::string& text, const std::string& location,
                        const std::string& expected) {
    const std::string message = errorOf([&] { parseIdentity(text, "d/sweep.txt"); });
    EXPECT_TRUE(contains(message, "d/sweep.txt" + location)) << message;
    EXPECT_TRUE(contains(message, expected)) << message;
  };
  check(edited(good, "runs=3", "runs=3x"), ":2:6: ", "runs: expected a whole number from 1 to");
  check(edited(good, "runs=3", "runs=0"), ":2:6: ", "runs: expected a whole number from 1 to");
  check(edited(good, "seed=9", "seed=-9"), ":3:6: ", "seed: expected a whole number below 2^64");
  check(edited(good, "shard=1/2", "shard=3/2"), ":4:7: ", "expected K/M with 1 <= K <= M");
  check(edited(good, "shard=1/2", "shard=1"), ":4:7: ", "expected K/M with 1 <= K <= M");
  check(edited(good, "scenario_sha256=", "scenario_sha256=x"),
        ":5:17: ", "expected 64 lowercase hexadecimal digits");
  check(edited(good, "input=", "input=zz"), ":6:7: ", "expected SHA256 PATH");
  check(edited(good, "runs=3\n", "runs=3\nruns=3\n"), ":3:1: ", "'runs' appears twice");
  check(edited(good, "runs=3\n", "runs=3\ncolour=red\n"), ":3:1: ", "unknown key 'colour'");
  check(edited(good, "runs=3\n", "runs=3\njunk\n"), ":3:1: ", "expected KEY=VALUE");
  check(edited(good, "runs=3\n", "runs=3\r\n"), ":2:7: ", "carriage return");
  // The name reaches summary.json and messages: the loader's rule for names.
  check(edited(good, "scenario=paper", "scenario=pa\xffper"),
        ":1:10: ", "expected the scenario's name, got 'pa\\xffper' (byte 3 (0xff) is not UTF-8)");
  check(edited(good, "scenario=paper", "scenario=.."), ":1:10: ", "'.' and '..' name directories");
  // A sweep.txt without the digests (an older safetwist) is refused, not merged blindly.
  check("scenario=paper\nruns=3\nseed=9\nshard=1/2\n", ": ", "'scenario_sha256' is missing");
}

// ---- shards of another sweep -----------------------------------------------------------

/// The identities and hand-made tables of shards 1/2 and 2/2 of a 4-run sweep with seed 9,
/// the second shard's identity from `other`.
void twoShards(const SweepIdentity& first, const SweepIdentity& second,
               std::vector<SweepIdentity>& ids, std::vector<RunsTable>& tables) {
  ids = {first, second};
  ids[0].shard_index = 1;
  ids[1].shard_index = 2;
  ids[0].shard_count = ids[1].shard_count = 2;
  tables = {parseRunsCsv(handMadeRunsCsv(4, 9, 1, 2), "a"),
            parseRunsCsv(handMadeRunsCsv(4, 9, 2, 2), "b")};
}

TEST(MergeIdentity, ShardsOfAnotherSetOrAnotherInputFileAreRefusedSayingWhatDiffers) {
  SweepOptions o;
  o.runs = 4;
  o.seed = 9;
  const Scenario base = shortUncertain();
  const SweepIdentity a = sweepIdentity(base, o);
  EXPECT_EQ(a.scenario_sha256, sim::sha256Hex(base.resolved_text));
  std::vector<SweepIdentity> ids;
  std::vector<RunsTable> tables;
  SweepIdentity merged;
  // The same sweep merges (and the identity does not depend on the shard).
  twoShards(a, sweepIdentity(shortUncertain(), o), ids, tables);
  EXPECT_EQ(mergeShards(ids, tables, merged).rows.size(), 4u);
  EXPECT_EQ(merged.scenario_sha256, a.scenario_sha256);
  // Another --set: same name, runs and seed, another scenario as run.
  twoShards(a, sweepIdentity(shortUncertain({"controller.alpha=0.5"}), o), ids, tables);
  std::string message = errorOf([&] { mergeShards(ids, tables, merged, {"s1", "s2"}); });
  EXPECT_TRUE(contains(message, "s2 is from another sweep than s1")) << message;
  EXPECT_TRUE(contains(message, "the scenario as run (its text after every --set) differs"))
      << message;

  SAFETWIST_SKIP_WITHOUT_MUJOCO();  // the rest runs the Panda scenario
  // Another input file of the same name: a CSV trajectory whose contents changed.
  const auto dir =
      std::filesystem::temp_directory_path() / ("safetwist-identity-" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  std::string yaml;
  {
    std::ifstream in(std::string(SAFETWIST_SOURCE_DIR) + "/scenarios/panda-limits.yaml");
    yaml.assign(std::istreambuf_iterator<char>(in), {});
  }
  const std::string source = std::string(SAFETWIST_SOURCE_DIR) + "/scenarios/";
  const std::string model = "file: " + source + "../models/panda.xml";
  yaml =
      edited(edited(yaml, "file: ../models/panda.xml", model), "file: ../models/panda.xml", model);
  std::filesystem::copy_file(source + "data/panda_trajectory.csv", dir / "t.csv");
  yaml = edited(yaml, "file: data/panda_trajectory.csv", "file: t.csv");
  {
    std::ofstream out(dir / "panda.yaml", std::ios::binary);
    out << yaml;
  }
  const std::string scenario_file = (dir / "panda.yaml").string();
  const Scenario first = loadScenario(scenario_file);
  ASSERT_FALSE(first.input_files.empty());
  const SweepIdentity before = sweepIdentity(first, o);
  {
    std::ofstream out(dir / "t.csv", std::ios::app);
    out << "\n";  // the same trajectory, another file
  }
  const SweepIdentity after = sweepIdentity(loadScenario(scenario_file), o);
  std::filesystem::remove_all(dir);
  EXPECT_EQ(before.scenario_sha256, after.scenario_sha256);  // the text is the same
  twoShards(before, after, ids, tables);
  message = errorOf([&] { mergeShards(ids, tables, merged, {"s1", "s2"}); });
  EXPECT_TRUE(contains(message, "s2 is from another sweep than s1")) << message;
  EXPECT_TRUE(contains(message, "t.csv, differs from")) << message;
  // A shard that read fewer files.
  SweepIdentity fewer = after;
  fewer.inputs.clear();
  twoShards(before, fewer, ids, tables);
  EXPECT_TRUE(contains(errorOf([&] { mergeShards(ids, tables, merged); }), "input files, not"));
}

TEST(MergeIdentity, RowsThatDoNotBelongToTheirShardAreRefused) {
  SweepIdentity id{"paper", 4, 9, 1, 2, sim::sha256Hex("x"), {}};
  std::vector<SweepIdentity> ids;
  std::vector<RunsTable> tables;
  SweepIdentity merged;
  twoShards(id, id, ids, tables);
  // A seed that is not runSeed(S, i) (a shard of another seed, edited by hand).
  tables[1].rows[0][1] = "12345";
  EXPECT_TRUE(contains(errorOf([&] { mergeShards(ids, tables, merged); }),
                       "run 1: expected the seed " + std::to_string(runSeed(9, 1))));
  // Shard 2's rows in shard 1's directory.
  twoShards(id, id, ids, tables);
  std::swap(tables[0], tables[1]);
  EXPECT_TRUE(
      contains(errorOf([&] { mergeShards(ids, tables, merged); }), "not a run of shard 1/2"));
  // An index beyond N (today: "run 4 is missing").
  twoShards(id, id, ids, tables);
  tables[1].rows[0][0] = "5";
  EXPECT_TRUE(contains(errorOf([&] { mergeShards(ids, tables, merged); }),
                       "run 5: expected a run index below runs = 4"));
}

// ---- bounds: --runs, --jobs, runs x ticks ----------------------------------------------

TEST(SweepBounds, JobsAboveTheLimitAreRefusedNamingTheLimit) {
  const Scenario s = shortUncertain();
  SweepOptions o;
  o.runs = 2;
  o.jobs = 40000;
  const int limit = maxSweepJobs();
  EXPECT_EQ(limit, 4 * static_cast<int>(std::max(std::thread::hardware_concurrency(), 1U)));
  std::string message = errorOf([&] { runSweep(s, o); });
  EXPECT_TRUE(
      contains(message, "--jobs: expected a whole number from 1 to " + std::to_string(limit)))
      << message;
  EXPECT_TRUE(contains(message, "got 40000")) << message;
  o.jobs = limit + 1;
  EXPECT_TRUE(contains(errorOf([&] { runSweep(s, o); }), "--jobs"));
  o.jobs = 0;
  EXPECT_TRUE(contains(errorOf([&] { runSweep(s, o); }), "--jobs"));
  o.jobs = limit;  // the limit itself is allowed
  EXPECT_EQ(runSweep(s, o).size(), 2u);
}

TEST(SweepBounds, RunsAndRunsTimesTicksAreBoundedBeforeAnyRun) {
  SweepOptions o;
  o.runs = kMaxSweepRuns + 1;
  EXPECT_TRUE(contains(errorOf([&] { checkSweepOptions(o); }),
                       "--runs: expected a whole number from 1 to 1000000"));
  o.runs = std::numeric_limits<long>::max();
  EXPECT_TRUE(contains(errorOf([&] { runSweep(shortUncertain(), o); }), "--runs"));
  // 501 runs of 19999 s at 1 kHz (about the longest run the loader takes): 1.002e10 ticks,
  // just above the bound. Refused at once (the runs would take hours).
  const Scenario long_runs = shortUncertain({"duration=19999"});
  o.runs = 501;
  const std::string message = errorOf([&] { checkSweepOptions(o, long_runs); });
  EXPECT_TRUE(contains(message, "--runs: 501 runs x 19999001 ticks")) << message;
  EXPECT_TRUE(contains(message, "more than the 1e+10 a sweep may take")) << message;
  // Shard 2 of 2 holds 250 of the 501 runs: 5.0e9 ticks, within the bound.
  o.shard_index = 2;
  o.shard_count = 2;
  EXPECT_NO_THROW(checkSweepOptions(o, long_runs));
  // runSweep refuses before any run: 1e6 runs of 10001 ticks (a run that finished would
  // throw from the progress callback, and not a ConfigError).
  SweepOptions many;
  many.runs = 1000000;
  many.progress = [](long, long) { throw std::runtime_error("a run was started"); };
  EXPECT_TRUE(contains(errorOf([&] { runSweep(shortUncertain({"duration=10"}), many); }),
                       "--runs: 1000000 runs x 10001 ticks"));
}

#ifndef SAFETWIST_SANITIZED
/// In this (child) process: limits the address space to what it uses plus 6 MiB, less than
/// a thread's stack, and runs the sweep. 0 if it gives `expected`; 3 if other runs; 4 if a
/// thread could still be started (the test would prove nothing); 5 if the limit failed.
int sweepWithoutRoomForThreads(const Scenario& s, const SweepOptions& o,
                               const std::string& expected) {
  long pages = 0;
  if (std::FILE* statm = std::fopen("/proc/self/statm", "r")) {
    if (std::fscanf(statm, "%ld", &pages) != 1) pages = 0;
    std::fclose(statm);
  }
  if (pages == 0) return 5;
  rlimit limit{};
  limit.rlim_cur = limit.rlim_max =
      static_cast<rlim_t>(pages) * static_cast<rlim_t>(::sysconf(_SC_PAGESIZE)) + (6 << 20);
  if (::setrlimit(RLIMIT_AS, &limit) != 0) return 5;
  try {
    std::thread probe([] {});
    probe.join();
    return 4;
  } catch (const std::system_error&) {
  }
  return runsCsv(runSweep(s, o)) == expected ? 0 : 3;
}

TEST(SweepBounds, ThreadsThatCannotBeStartedLeaveTheRunsToThoseThatCould) {
  // A sweep asked for 4 threads where none can be started gives the runs of a sweep on one
  // thread (today: std::system_error escapes runSweep, or std::terminate with threads left
  // joinable).
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  const Scenario s = shortUncertain();
  SweepOptions o;
  o.runs = 3;
  o.seed = 4;
  const std::string expected = runsCsv(runSweep(s, o));
  o.jobs = 4;
  EXPECT_EXIT(std::_Exit(sweepWithoutRoomForThreads(s, o, expected)), ::testing::ExitedWithCode(0),
              "");
}
#endif

// ---- memory: a sweep keeps no per-run log ----------------------------------------------

TEST(SweepMemory, StreamedMetricsAreTheWholeLogsMetricsBitForBit) {
  // The sweep's runs keep only the latest row and accumulate their metrics row by row; the
  // metrics must be those of the full log, to the bit, for every metric in runs.csv.
  const Scenario s = shortUncertain({"duration=2.5", "measurement={position_noise: 1.0e-4}",
                                     "disturbance.random={rms: 0.1, bandwidth: 5}"});
  RunVariation v = s.drawVariation(runSeed(3, 1));
  auto full = s.makeSimulator(v);
  ASSERT_EQ(full->run(), Status::kOk);
  const sim::Metrics whole =
      sim::computeMetrics(full->log(), full->constraints(), full->controlPeriod());
  v.keep_log = false;
  auto latest = s.makeSimulator(v);
  EXPECT_EQ(latest->log().capacity(), 1);
  sim::MetricsAccumulator accumulator(latest->log(), latest->constraints(),
                                      latest->controlPeriod());
  while (!latest->done()) {
    ASSERT_EQ(latest->step(), Status::kOk);
    accumulator.add(latest->log(), 0);
  }
  EXPECT_EQ(latest->log().rows(), 1);
  EXPECT_EQ(latest->log().rowsLogged(), full->log().rows());
  EXPECT_EQ(latest->stoppedAt(), full->stoppedAt());
  const sim::Metrics streamed = accumulator.finish();
  for (const OutcomeColumn& c : outcomeColumns()) {
    EXPECT_EQ(c.get(0, 0, streamed), c.get(0, 0, whole)) << c.name;
  }
  EXPECT_EQ(streamed.gamma_final, whole.gamma_final);
  EXPECT_EQ(streamed.rms_tracking_error_per_joint, whole.rms_tracking_error_per_joint);
  EXPECT_EQ(streamed.ticks, whole.ticks);
  // ... and runSweep's row for that run is the same as the full log's.
  SweepOptions o;
  o.runs = 2;
  o.seed = 3;
  const std::vector<SweepRun> runs = runSweep(s, o);
  for (const OutcomeColumn& c : outcomeColumns()) {
    EXPECT_EQ(c.get(0, 0, runs[1].metrics), c.get(0, 0, whole)) << c.name;
  }
  EXPECT_EQ(runs[1].stopped_at, full->stoppedAt());
}

// ---- README promises -------------------------------------------------------------------

TEST(SweepPromises, ARunThatStopsIsThatRunsResultNotAnAbortOfTheSweep) {
  // alpha = 1e9 makes the adaptive gain overflow: every run stops at tick 4.
  const Scenario s = shortUncertain({"controller.alpha=1e9"});
  SweepOptions o;
  o.runs = 3;
  o.jobs = 2;
  std::vector<SweepRun> runs;
  ASSERT_NO_THROW(runs = runSweep(s, o));
  ASSERT_EQ(runs.size(), 3u);
  for (const SweepRun& r : runs) {
    EXPECT_EQ(r.status, Status::kNonFiniteOutput);
    EXPECT_GT(r.stopped_at, 0.0);
    EXPECT_LT(r.stopped_at, 0.1);
    EXPECT_EQ(r.metrics.ticks, 4);  // the metrics of the ticks before the stop
  }
  const RunsTable table = parseRunsCsv(runsCsv(runs), "runs.csv");
  const auto status = std::find(table.header.begin(), table.header.end(), "status");
  ASSERT_NE(status, table.header.end());
  for (const auto& row : table.rows) {
    EXPECT_EQ(row[static_cast<std::size_t>(status - table.header.begin())], "non_finite_output");
  }
  EXPECT_TRUE(
      contains(sweepSummaryJson({"x", 3, 0, 1, 1, "", {}}, table), "\"non_finite_output\": 3"));
}

TEST(SweepPromises, AMethodThatStopsInCompareIsThatMethodsRowAndTheOthersRun) {
  const Scenario base = loadScenario(kPaper, {"duration=1.5", "controller.alpha=1e9"});
  const auto prepared = prepareComparison(
      base, [](const std::vector<std::string>& all) { return loadScenario(kPaper, all); },
      {"duration=1.5", "controller.alpha=1e9"},
      {"adaptive_super_twisting+reference_shaping", "pd+reference_shaping"});
  ASSERT_EQ(prepared.size(), 2u);
  std::vector<ComparisonRow> rows;
  for (const auto& [method, scenario] : prepared) {
    std::unique_ptr<sim::Simulator> simulator;
    ASSERT_NO_THROW(rows.push_back(runComparisonMethod(method, scenario, simulator)));
  }
  EXPECT_EQ(rows[0].status, Status::kNonFiniteOutput);
  EXPECT_LT(rows[0].stopped_at, 0.1);
  EXPECT_EQ(rows[1].status, Status::kOk);
  EXPECT_DOUBLE_EQ(rows[1].stopped_at, 1.5);
  const std::string csv = comparisonCsv(rows);
  EXPECT_TRUE(contains(csv,
                       "\nadaptive_super_twisting+reference_shaping,adaptive_super_twisting,"
                       "reference_shaping,non_finite_output,"))
      << csv;
  EXPECT_TRUE(contains(csv, "\npd+reference_shaping,pd,reference_shaping,ok,")) << csv;
}

TEST(SweepPromises, RunSeedsDependOnlyOnTheSweepSeedAndTheRunIndex) {
  // splitMix64(splitMix64(S) ^ splitMix64(i + 1)) (seeds.hpp), worked out independently of
  // the code (with Python's integers):
  //   runSeed(0, 0) = 15204172177749531820, runSeed(5, 2) = 1051328968802242488,
  //   runSeed(3, 6) = 12359040808785015427.
  EXPECT_EQ(runSeed(0, 0), 15204172177749531820ULL);
  EXPECT_EQ(runSeed(5, 2), 1051328968802242488ULL);
  EXPECT_EQ(runSeed(3, 6), 12359040808785015427ULL);
  // The sweep's seed column is that, whatever --jobs and --shard.
  const Scenario s = shortUncertain();
  SweepOptions o;
  o.runs = 7;
  o.seed = 3;
  std::vector<std::string> tables;
  for (int jobs : {1, 2, 3}) {
    o.jobs = jobs;
    const std::vector<SweepRun> runs = runSweep(s, o);
    ASSERT_EQ(runs.size(), 7u);
    EXPECT_EQ(runs[6].seed, 12359040808785015427ULL);
    tables.push_back(runsCsv(runs));
  }
  EXPECT_EQ(tables[0], tables[1]);
  EXPECT_EQ(tables[0], tables[2]);
  o.jobs = 1;
  o.shard_index = 3;
  o.shard_count = 3;  // runs 2 and 5
  const std::vector<SweepRun> shard = runSweep(s, o);
  ASSERT_EQ(shard.size(), 2u);
  EXPECT_EQ(shard[0].index, 2);
  EXPECT_EQ(shard[0].seed, runSeed(3, 2));
  o.shard_count = 7;
  o.shard_index = 7;  // run 6 alone
  const std::vector<SweepRun> last = runSweep(s, o);
  ASSERT_EQ(last.size(), 1u);
  EXPECT_EQ(last[0].seed, 12359040808785015427ULL);
  // ... and its row is the unsharded sweep's row 6.
  const RunsTable whole = parseRunsCsv(tables[0], "whole");
  EXPECT_EQ(parseRunsCsv(runsCsv(last), "last").rows[0], whole.rows[6]);
}

}  // namespace
}  // namespace safetwist::scenario
