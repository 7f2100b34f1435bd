#include "safetwist/trajectory/csv_trajectory.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <future>
#include <initializer_list>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "safetwist/common/error.hpp"
#include "safetwist/common/input_file.hpp"

namespace safetwist::trajectory {
namespace {

namespace fs = std::filesystem;
using Interpolation = TabulatedTrajectory::Interpolation;

class CsvTrajectoryTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    directory_ = fs::temp_directory_path() /
                 ("safetwist_trajectory_csv_" + std::to_string(::getpid()) + "_" + info->name());
    fs::remove_all(directory_);
    fs::create_directories(directory_);
  }
  void TearDown() override { fs::remove_all(directory_); }

  std::string write(const std::string& name, const std::string& contents) {
    const fs::path path = directory_ / name;
    std::ofstream(path, std::ios::binary) << contents;
    return path.string();
  }

  // Loading must throw ConfigError whose message contains every needle.
  static void expectError(const std::string& path, int dof,
                          std::initializer_list<std::string> needles) {
    try {
      (void)loadCsvTrajectory(path, dof);
      ADD_FAILURE() << "expected ConfigError for " << path;
    } catch (const ConfigError& error) {
      const std::string message = error.what();
      for (const std::string& needle : needles) {
        EXPECT_NE(message.find(needle), std::string::npos)
            << "message \"" << message << "\" lacks \"" << needle << "\"";
      }
    }
  }

  fs::path directory_;
};

TEST_F(CsvTrajectoryTest, LoadsPositionsOnlyAsNaturalSpline) {
  const std::string path = write("positions.csv",
                                 "t,q1,q2\n"
                                 "0.0, 0.0, 1.0\n"
                                 "1.0, 1.0, 1.5\n"
                                 "2.0, 0.0, 2.0\n");
  const TabulatedTrajectory trajectory = loadCsvTrajectory(path, 2);
  EXPECT_EQ(trajectory.dof(), 2);
  EXPECT_EQ(trajectory.sampleCount(), 3);
  EXPECT_EQ(trajectory.interpolation(), Interpolation::kNaturalCubicSpline);
  Vector q(2), v(2), a(2);
  trajectory.sample(0.5, q, v, a);
  EXPECT_NEAR(q[0], 0.6875, 1e-14);  // the hand-computed spline of tabulated_trajectory_test
  EXPECT_NEAR(q[1], 1.25, 1e-14);    // joint 2 is linear
  EXPECT_NEAR(v[1], 0.5, 1e-14);
  EXPECT_NEAR(a[1], 0.0, 1e-14);
}

TEST_F(CsvTrajectoryTest, LoadsVelocitiesAndAccelerationsWithAnyAcceptedSpelling) {
  const std::string contents_v =
      "# a cubic Hermite table\n"
      "\n"
      "time, q1, qdot1\r\n"
      "0, 0, 1\r\n"
      "  # comment inside\n"
      "+1.5, 2, -1e-1\r\n";
  TabulatedTrajectory cubic = loadCsvTrajectory(write("v.csv", contents_v), 1);
  EXPECT_EQ(cubic.interpolation(), Interpolation::kCubicHermite);
  Vector q(1), v(1), a(1);
  cubic.sample(1.5, q, v, a);
  EXPECT_DOUBLE_EQ(q[0], 2.0);
  EXPECT_NEAR(v[0], -0.1, 1e-14);

  const std::string contents_a =
      "\xEF\xBB\xBFT,Q1,Q2,v1,QD2,a1,qddot2\n"
      "0,0,0,0,0,0,0\n"
      "1,1,2,0.5,0.25,3,-4\n";
  TabulatedTrajectory quintic = loadCsvTrajectory(write("a.csv", contents_a), 2);
  EXPECT_EQ(quintic.interpolation(), Interpolation::kQuinticHermite);
  Vector q2(2), v2(2), a2(2);
  quintic.sample(1.0, q2, v2, a2);
  EXPECT_NEAR(q2[1], 2.0, 1e-13);
  EXPECT_NEAR(v2[0], 0.5, 1e-13);
  EXPECT_NEAR(v2[1], 0.25, 1e-13);
  EXPECT_NEAR(a2[0], 3.0, 1e-12);
  EXPECT_NEAR(a2[1], -4.0, 1e-12);
}

TEST_F(CsvTrajectoryTest, ParsesFromAStream) {
  std::istringstream input("t,q1\n0,1\n2,3\n");
  const TabulatedTrajectory trajectory = parseCsvTrajectory(input, 1, "<memory>");
  EXPECT_DOUBLE_EQ(trajectory.endTime(), 2.0);
}

TEST_F(CsvTrajectoryTest, MissingFile) {
  const std::string path = (directory_ / "does_not_exist.csv").string();
  expectError(path, 3, {path, "not found"});
  expectError(directory_.string(), 3, {"directory"});
}

TEST_F(CsvTrajectoryTest, WrongColumnCountInHeader) {
  const std::string path = write("header_count.csv", "t,q1,q2,q3,v1\n0,0,0,0,0\n1,0,0,0,0\n");
  expectError(path, 3, {path + ":1:", "4, 7 or 10", "found 5 columns"});
}

TEST_F(CsvTrajectoryTest, WrongColumnCountInRow) {
  const std::string path = write("row_count.csv",
                                 "t,q1,q2\n"
                                 "0,0,0\n"
                                 "1,0,0\n"
                                 "2,0\n");
  expectError(path, 2, {path + ":4:", "expected 3 columns", "found 2"});
}

TEST_F(CsvTrajectoryTest, NaNEntry) {
  const std::string path = write("nan.csv",
                                 "# header follows\n"
                                 "t,q1,q2\n"
                                 "0,0,0\n"
                                 "1,nan,0\n"
                                 "2,0,0\n");
  expectError(path, 2, {path + ":4:", "column 2 (q1)", "finite", "'nan'"});
}

TEST_F(CsvTrajectoryTest, InfEntryInTime) {
  const std::string path = write("inf.csv", "t,q1\n0,0\ninf,1\n");
  expectError(path, 1, {path + ":3:", "column 1 (t)", "finite", "'inf'"});
}

TEST_F(CsvTrajectoryTest, NonNumericAndEmptyEntries) {
  expectError(write("text.csv", "t,q1\n0,0\n1,abc\n"), 1,
              {":3:", "column 2 (q1)", "expected a number, found 'abc'"});
  expectError(write("empty_field.csv", "t,q1,v1\n0,0,0\n1,,0\n"), 1,
              {":3:", "column 2 (q1)", "empty field"});
  expectError(write("two_numbers.csv", "t,q1\n0,0\n1,1 2\n"), 1, {":3:", "'1 2'"});
  expectError(write("out_of_range.csv", "t,q1\n0,0\n1,1e999\n"), 1, {":3:", "range"});
}

TEST_F(CsvTrajectoryTest, NonMonotonicTimeNamesTheLine) {
  const std::string path = write("time.csv",
                                 "t,q1\n"
                                 "0.0,0\n"
                                 "0.5,0\n"
                                 "\n"
                                 "0.4,0\n");
  expectError(
      path, 1,
      {path + ":5:", "time 0.4 is not greater than the time 0.5 on line 3", "strictly increasing"});
  // A repeated time is not strictly increasing either.
  expectError(write("repeat.csv", "t,q1\n0,0\n1,0\n1,1\n"), 1, {":4:", "not greater"});
}

TEST_F(CsvTrajectoryTest, TooFewRows) {
  const std::string one = write("one.csv", "t,q1\n0,0\n");
  expectError(one, 1, {one, "at least 2 data rows", "cubic spline needs two knots", "found 1"});
  const std::string none = write("none.csv", "# nothing\nt,q1\n");
  expectError(none, 1, {"at least 2 data rows", "found 0", "header on line 2"});
  const std::string empty = write("empty.csv", "");
  expectError(empty, 1, {empty, "found no header"});
}

TEST_F(CsvTrajectoryTest, BadHeaderNames) {
  expectError(write("bad_time.csv", "time_s,q1\n0,0\n1,0\n"), 1,
              {":1:", "header column 1", "expected 't'", "found 'time_s'"});
  expectError(write("bad_q.csv", "t,q1,x2\n0,0,0\n1,0,0\n"), 2,
              {":1:", "header column 3", "expected 'q2'", "found 'x2'"});
  expectError(write("bad_order.csv", "t,q2,q1\n0,0,0\n1,0,0\n"), 2,
              {"header column 2", "expected 'q1'", "found 'q2'"});
  expectError(write("bad_v.csv", "t,q1,speed1\n0,0,0\n1,0,0\n"), 1,
              {"header column 3", "'v1' (or 'qd1', 'qdot1', 'q_dot1')", "found 'speed1'"});
  expectError(write("bad_a.csv", "t,q1,v1,acc1\n0,0,0,0\n1,0,0,0\n"), 1,
              {"header column 4", "'a1' (or 'qdd1', 'qddot1')"});
  // No header at all: the first data row is taken as the header and rejected.
  expectError(write("no_header.csv", "0,0\n1,0\n"), 1, {":1:", "found '0'", "header"});
}

TEST_F(CsvTrajectoryTest, RejectsBadDof) {
  expectError(write("dof.csv", "t,q1\n0,0\n1,0\n"), 0, {"dof", "at least 1"});
}

}  // namespace
}  // namespace safetwist::trajectory

namespace safetwist::trajectory {
namespace {

// A character device never ends (/dev/zero read 4 GB before failing): refused unopened.
TEST_F(CsvTrajectoryTest, ADeviceIsRefusedBeforeReading) {
  expectError("/dev/zero", 1,
              {"/dev/zero", "expected a CSV trajectory file, found a character device"});
}

// A FIFO would block the reader in open() and read(): refused unopened, at once.
TEST_F(CsvTrajectoryTest, AFifoIsRefusedWithoutWaiting) {
  const fs::path fifo = fs::path(write("placeholder", "")).parent_path() / "table.csv";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  // A writer end held open: a reader that opens the FIFO gets this CSV and then waits for
  // more; the async wait below turns that into a failure instead of a hang.
  const int writer = ::open(fifo.c_str(), O_RDWR | O_NONBLOCK);
  ASSERT_GE(writer, 0);
  const std::string csv = "t,q1\n0,0\n1,1\n";
  ASSERT_EQ(::write(writer, csv.data(), csv.size()), static_cast<ssize_t>(csv.size()));
  auto result = std::async(std::launch::async, [&]() -> std::string {
    try {
      loadCsvTrajectory(fifo.string(), 1);
      return "accepted";
    } catch (const ConfigError& e) {
      return e.what();
    }
  });
  const bool in_time = result.wait_for(std::chrono::seconds(10)) == std::future_status::ready;
  ::close(writer);
  const std::string message = result.get();
  EXPECT_TRUE(in_time) << "the reader waited on the FIFO";
  EXPECT_NE(message.find(fifo.string() + ": expected a CSV trajectory file, found a FIFO"),
            std::string::npos)
      << message;
}

// The size bound is checked on the file before it is parsed, and says the limit.
TEST_F(CsvTrajectoryTest, TheReaderBoundsTheBytesItReads) {
  const std::string path = write("big.csv", "t,q1\n0,0\n1,1\n" + std::string(100, '#') + "\n");
  EXPECT_EQ(readBoundedFile(path, "CSV trajectory file", 1000).size(), 114u);
  try {
    readBoundedFile(path, "CSV trajectory file", 64);
    FAIL() << "read past the limit";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find(path + ": CSV trajectory file is 114 bytes, larger than "
                                                "the limit of 64 bytes"),
              std::string::npos)
        << e.what();
  }
  EXPECT_EQ(kMaxCsvTrajectoryBytes, std::uintmax_t{256} << 20);
}

// Finite entries whose interpolation is not finite (values near the largest double, knots
// 1e-300 s apart) passed `check` and gave NaN references at the first tick: refused at load.
TEST_F(CsvTrajectoryTest, AnInterpolationThatIsNotFiniteIsRefusedAtLoad) {
  expectError(write("huge.csv", "t,q1\n0,1e308\n1,-1e308\n"), 1,
              {"huge.csv", "natural_cubic_spline", "non-finite coefficients"});
  expectError(write("close.csv", "t,q1\n0,0\n1e-300,1\n2e-300,0\n"), 1,
              {"close.csv", "non-finite"});
  expectError(write("fast.csv", "t,q1,v1\n0,0,1e300\n1e-10,0,0\n"), 1,
              {"fast.csv", "cubic_hermite"});
  // Finite at both knots (q'' = 0 there), infinite between: the quintic's q'' peaks at
  // 5.77 / h^2 = 5.8e310 near s = 0.21. A check of t = 0 and the knots alone accepts it.
  expectError(write("between.csv", "t,q1,v1,a1\n0,0,0,0\n1e-155,1,0,0\n"), 1,
              {"between.csv", "quintic_hermite", "not finite between t = 0 and 1e-155"});
  // The same shapes at ordinary scales load, and are finite at t = 0 and at the knots.
  const TabulatedTrajectory ok = loadCsvTrajectory(write("ok.csv", "t,q1\n0,1\n1,-1\n2,0\n"), 1);
  Vector q(1), v(1), a(1);
  for (double t : {0.0, 1.0, 2.0}) {
    ok.sample(t, q, v, a);
    EXPECT_TRUE(q.allFinite() && v.allFinite() && a.allFinite()) << t;
  }
}

}  // namespace
}  // namespace safetwist::trajectory
