// MuJoCo's errors and warnings inside safetwist (src/mujoco/engine_guard.hpp): an error in
// mj_step becomes a status with MuJoCo's message instead of "Press Enter to exit" and
// exit(1); warnings are counted; nothing is printed; the handler is per thread. And the
// model file checks that run before MuJoCo reads a file: a regular file, bounded sizes.

#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include "safetwist/common/error.hpp"
#include "safetwist/mujoco/mujoco_model.hpp"
#include "safetwist/mujoco/mujoco_plant.hpp"

#include "../../src/mujoco/engine_guard.hpp"
#include "support/allocation_counter.hpp"

namespace safetwist::mujoco {
namespace {

namespace fs = std::filesystem;

std::string dataFile(const std::string& name) {
  return std::string(SAFETWIST_SOURCE_DIR) + "/tests/mujoco/data/" + name;
}

// The arm of the fixtures: joint1 at 1 rad puts 30 spheres into the wall, at 0 none.
const Vector kTouching = Eigen::Vector3d(1.0, 0.0, 0.0);
const Vector kFree = Eigen::Vector3d(0.0, 0.0, 0.0);

TEST(MujocoEngineErrors, AStackOverflowInMjStepIsAStatusWithMuJoCosMessage) {
  MujocoPlant plant(dataFile("stack_overflow_contacts.xml"));
  Vector tau = Vector::Zero(3);
  // Free of the wall the tiny stack suffices: the fixture fails on contacts only.
  Vector q = kFree, v = Vector::Zero(3);
  ASSERT_EQ(plant.step(1e-3, tau, q, v), Status::kOk);
  EXPECT_STREQ(plant.engineError(), "");
  ::testing::internal::CaptureStdout();
  ::testing::internal::CaptureStderr();
  q = kTouching;
  v.setZero();
  const Status status = plant.step(1e-3, tau, q, v);
  const std::string out = ::testing::internal::GetCapturedStdout();
  const std::string err = ::testing::internal::GetCapturedStderr();
  EXPECT_EQ(status, Status::kEngineError);
  // MuJoCo's message on one line (its line breaks become "; "), numbers included.
  EXPECT_STREQ(plant.engineError(),
               "MuJoCo: mj_stackAlloc: out of memory, stack overflow at PrimalAllocate, line 2288; "
               "max = 1976, available = 1952, requested = 2712, narena = 29600 (increase <size "
               "memory=\"...\"/>); nefc = 104, ncon = 26");
  EXPECT_EQ(out, "");  // not MuJoCo's "ERROR: ... Press Enter to exit"
  EXPECT_EQ(err, "");
  // MuJoCo left its data mid-step: the plant refuses to go on, even free of the wall.
  q = kFree;
  EXPECT_EQ(plant.step(1e-3, tau, q, v), Status::kEngineError);
  EXPECT_EQ(toString(Status::kEngineError), "engine_error");
}

TEST(MujocoEngineErrors, WarningsAreCountedPerStepAndNotPrinted) {
  MujocoPlant plant(dataFile("contact_full.xml"));
  Vector tau = Vector::Zero(3), q = kFree, v = Vector::Zero(3);
  ASSERT_EQ(plant.step(1e-3, tau, q, v), Status::kOk);
  EXPECT_EQ(plant.engineWarnings(), 0);  // free of the wall: no warning
  ::testing::internal::CaptureStdout();
  q = kTouching;
  v.setZero();
  ASSERT_EQ(plant.step(1e-3, tau, q, v), Status::kOk);  // a warning is not an error
  const long per_step = plant.engineWarnings();
  // MuJoCo warns once per step whose contacts do not fit (room for 2 of 26).
  EXPECT_GE(per_step, 1);
  EXPECT_LE(per_step, 30);
  for (int k = 0; k < 4; ++k) {
    q = kTouching;
    v.setZero();
    ASSERT_EQ(plant.step(1e-3, tau, q, v), Status::kOk);
  }
  EXPECT_EQ(::testing::internal::GetCapturedStdout(), "");  // MuJoCo prints "WARNING: ..."
  EXPECT_EQ(plant.engineWarnings(), 5 * per_step);
  q = kFree;
  v.setZero();
  ASSERT_EQ(plant.step(1e-3, tau, q, v), Status::kOk);
  EXPECT_EQ(plant.engineWarnings(), 5 * per_step);
  // A plant that is not MuJoCo reports none (-1: the key is left out of summary.json).
  struct NoEngine final : model::PlantStepper {
    int dof() const noexcept override { return 1; }
    Status step(double, ConstVectorRef, VectorRef, VectorRef) noexcept override {
      return Status::kOk;
    }
  } no_engine;
  EXPECT_EQ(no_engine.engineWarnings(), -1);
}

TEST(MujocoEngineErrors, ABadNumberThatMuJoCoResetsIsNotAValidStep) {
  // A torque of 1e308 overflows q''; MuJoCo then warns (BADQACC) and resets mjData to
  // the initial state, which used to come back as a finite state and kOk.
  MujocoPlant plant(dataFile("planar3r.xml"));
  Vector q = Eigen::Vector3d(0.3, 0.2, 0.1), v = Vector::Zero(3);
  const Vector tau = Vector::Constant(3, 1e308);
  ::testing::internal::CaptureStdout();
  EXPECT_EQ(plant.step(1e-3, tau, q, v), Status::kNonFiniteOutput);
  EXPECT_EQ(::testing::internal::GetCapturedStdout(), "");
  EXPECT_GE(plant.engineWarnings(), 1);
}

TEST(MujocoEngineErrors, NoMujocoLogFileInTheWorkingDirectory) {
  const fs::path before = fs::current_path();
  const fs::path dir = fs::temp_directory_path() / ("safetwist-mjlog-" + std::to_string(getpid()));
  fs::create_directories(dir);
  fs::current_path(dir);
  {
    MujocoPlant overflow(dataFile("stack_overflow_contacts.xml"));
    MujocoPlant warning(dataFile("contact_full.xml"));
    Vector tau = Vector::Zero(3), q = kTouching, v = Vector::Zero(3);
    EXPECT_EQ(overflow.step(1e-3, tau, q, v), Status::kEngineError);
    q = kTouching;
    v.setZero();
    EXPECT_EQ(warning.step(1e-3, tau, q, v), Status::kOk);
    EXPECT_GT(warning.engineWarnings(), 0);
  }
  const bool log_written = fs::exists(dir / "MUJOCO_LOG.TXT");
  fs::current_path(before);
  fs::remove_all(dir);
  EXPECT_FALSE(log_written);
}

TEST(MujocoEngineErrors, TheFailingStepAllocatesNothing) {
  MujocoPlant plant(dataFile("stack_overflow_contacts.xml"));
  Vector tau = Vector::Zero(3), q = kFree, v = Vector::Zero(3);
  plant.step(1e-3, tau, q, v);  // warm-up (this thread's handler state)
  q = kTouching;
  safetwist::testing::AllocationScope scope;
  EXPECT_EQ(plant.step(1e-3, tau, q, v), Status::kEngineError);
  EXPECT_EQ(scope.count(), 0u);
}

// ---- the guard itself ------------------------------------------------------------------

TEST(MujocoEngineGuard, AnErrorLeavesTheGuardedCallWithItsMessage) {
  char message[detail::kEngineMessageSize];
  bool after_error = false;
  EXPECT_FALSE(detail::guarded(message, [&after_error] {
    mju_error("deliberate");
    after_error = true;  // never reached: the handler does not return into MuJoCo
  }));
  EXPECT_STREQ(message, "deliberate");
  EXPECT_FALSE(after_error);
  int calls = 0;
  EXPECT_TRUE(detail::guarded(message, [&calls] { ++calls; }));
  EXPECT_EQ(calls, 1);
  EXPECT_STREQ(message, "");
  // Nested: the innermost call is the target; the outer one goes on.
  char inner[detail::kEngineMessageSize];
  bool inner_failed = false;
  EXPECT_TRUE(detail::guarded(
      message, [&] { inner_failed = !detail::guarded(inner, [] { mju_error("inner"); }); }));
  EXPECT_TRUE(inner_failed);
  EXPECT_STREQ(inner, "inner");
  // A long message is cut, NUL-terminated.
  const std::string long_message(2000, 'x');
  EXPECT_FALSE(detail::guarded(message, [&long_message] { mju_error(long_message.c_str()); }));
  EXPECT_EQ(std::string(message), std::string(detail::kEngineMessageSize - 1, 'x'));
}

TEST(MujocoEngineGuard, EachThreadGetsItsOwnErrors) {
  // Eight threads raise errors with their own text at once; each sees its own message, and
  // the threads that raise none are not disturbed.
  constexpr int kThreads = 8, kRounds = 2000;
  std::atomic<int> wrong{0};
  std::vector<std::thread> threads;
  threads.reserve(kThreads);
  for (int t = 0; t < kThreads; ++t) {
    threads.emplace_back([t, &wrong] {
      char message[detail::kEngineMessageSize];
      const std::string text = "thread " + std::to_string(t);
      for (int r = 0; r < kRounds; ++r) {
        const bool raise = (t % 2) == 0;
        const bool returned = detail::guarded(message, [raise, &text] {
          if (raise) mju_error(text.c_str());
        });
        if (returned == raise || (raise && text != message)) ++wrong;
      }
    });
  }
  for (auto& thread : threads) thread.join();
  EXPECT_EQ(wrong.load(), 0);
}

TEST(MujocoEngineGuardDeathTest, AnErrorOutsideAGuardedCallAbortsWithTheMessage) {
  detail::installEngineHandlers();
  EXPECT_DEATH(mju_error("stray"), "MuJoCo error outside a guarded call: stray");
}

// ---- model file checks ------------------------------------------------------------------

std::string loadError(const std::string& file) {
  try {
    MujocoModel model(file);
  } catch (const ConfigError& error) {
    return error.what();
  }
  return "(loaded)";
}

TEST(MujocoModelFile, SizesThatWouldAllocateGigabytesAreRefusedBeforeLoading) {
  const std::string file = dataFile("huge_user_values.xml");
  const auto start = std::chrono::steady_clock::now();
  const std::string message = loadError(file);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_EQ(message.rfind(file + ":5:20: ", 0), 0u) << message;  // file:line:column
  EXPECT_NE(message.find("nuser_jnt=\"100000000\": expected at most 1000"), std::string::npos)
      << message;
  EXPECT_LT(seconds, 1.0);  // MuJoCo itself took seconds and 2.4 GB
  EXPECT_THROW(MujocoPlant plant(file), ConfigError);
  // In an included file too (nstack = 1e9 numbers would be 8 GB in mj_makeData).
  const std::string included = loadError(dataFile("includes_huge_stack.xml"));
  EXPECT_EQ(included.rfind(dataFile("huge_stack_size.xml") + ":2:17: ", 0), 0u) << included;
  EXPECT_NE(included.find("nstack=\"1000000000\": expected at most 16777216"), std::string::npos)
      << included;
  // MuJoCo 3 and later size the arena in bytes, with a suffix: 64G = 64 * 1024^3.
  const std::string memory = loadError(dataFile("huge_memory.xml"));
  EXPECT_EQ(
      memory.rfind(dataFile("huge_memory.xml") + ":2:17: memory=\"64G\": expected at most "
                                                 "268435456 (bytes of MuJoCo's arena and stack)",
                   0),
      0u)
      << memory;
  // The bound itself is allowed (256M = 268435456 bytes): the check multiplies the suffix.
  EXPECT_EQ(loadError(dataFile("stack_overflow_contacts.xml")), "(loaded)");
}

TEST(MujocoModelFile, APathThatIsNotARegularFileIsRefusedWithoutReadingIt) {
  const std::string directory = dataFile("");
  EXPECT_NE(loadError(directory).find("not a regular file"), std::string::npos);
  // A FIFO with no writer: opening it would block for ever.
  const fs::path fifo = fs::temp_directory_path() / ("safetwist-fifo-" + std::to_string(getpid()));
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  const std::string message = loadError(fifo.string());
  fs::remove(fifo);
  EXPECT_EQ(message.rfind(fifo.string() + ": cannot load: not a regular file", 0), 0u) << message;
  EXPECT_NE(loadError("/dev/zero").find("not a regular file"), std::string::npos);
}

TEST(MujocoModelFile, AModelMuJoCoRejectsNamesTheFile) {
  const fs::path bad =
      fs::temp_directory_path() / ("safetwist-bad-" + std::to_string(getpid()) + ".xml");
  {
    std::FILE* f = std::fopen(bad.c_str(), "w");
    ASSERT_NE(f, nullptr);
    std::fputs(
        "<mujoco><worldbody><body><joint type=\"hinge\"/><geom size=\"-1\"/>"
        "</body></worldbody></mujoco>\n",
        f);
    std::fclose(f);
  }
  const std::string message = loadError(bad.string());
  fs::remove(bad);
  EXPECT_EQ(message.rfind(bad.string() + ": cannot load: ", 0), 0u) << message;
}

}  // namespace
}  // namespace safetwist::mujoco
