// Issue 7: when a part of the loop goes non-finite (the trajectory, the plant, the
// controller's model, a safety stage), the simulator stops the episode at that tick, says
// why (StopReason, describe()), keeps a log that is finite up to there, and does nothing
// more. Also: log decimation for long runs.

#include <cmath>
#include <limits>
#include <memory>
#include <string>

#include <gtest/gtest.h>

#include "safetwist/common/error.hpp"
#include "safetwist/control/adaptive_super_twisting.hpp"
#include "safetwist/model/planar_arm.hpp"
#include "safetwist/safety/cbf_qp_filter.hpp"
#include "safetwist/safety/reference_constraint_set.hpp"
#include "safetwist/safety/reference_governor.hpp"
#include "safetwist/safety/reference_shaper.hpp"
#include "safetwist/sim/simulator.hpp"
#include "safetwist/trajectory/paper_trajectory.hpp"

#include "sim/loop_setup.hpp"
#include "support/allocation_counter.hpp"
#include "support/poisoned.hpp"

namespace safetwist {
inline void PrintTo(Status status, std::ostream* os) { *os << toString(status); }
}  // namespace safetwist

namespace safetwist::sim {
namespace {

using testing::Poison;
using testing::PoisonedBarrier;
using testing::PoisonedModel;
using testing::PoisonedOutput;
using testing::PoisonedTrajectory;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr long kBadTick = 500;  // t = 0.5 s

/// Where the poison goes.
enum class Target { kTrajectory, kPlant, kController, kTorqueStage, kReferenceStage };
enum class Stage { kShaper, kGovernor, kCbf };

struct Fault {
  Target target = Target::kTrajectory;
  PoisonedOutput output = PoisonedOutput::kInverseDynamics;
  Stage stage = Stage::kShaper;
  int entry = 0;
  double value = kNaN;
};

/// The loop of loop_setup.hpp (2-link arm with gravity, the paper's law on the exact model,
/// |q1 + q2| <= 1), with the part named by the fault wrapped in its poisoned twin.
struct PoisonedLoop {
  std::shared_ptr<Poison> poison = std::make_shared<Poison>();
  std::unique_ptr<Simulator> sim;

  explicit PoisonedLoop(const Fault& f) {
    poison->entry = f.entry;
    poison->value = f.value;
    auto off = std::make_shared<Poison>();  // for the parts not under test
    auto poisonFor = [&](Target t) { return f.target == t ? poison : off; };
    auto arm = [&](Target t) {
      return std::make_unique<PoisonedModel>(std::make_unique<model::PlanarArm>(test::twoLinkArm()),
                                             poisonFor(t), f.output);
    };
    const std::vector<safety::LinearConstraint> constraints = {
        {Eigen::Vector2d(1.0, 1.0), -1.0, 0.05}, {Eigen::Vector2d(-1.0, -1.0), -1.0, 0.05}};
    SafetyStages stages;
    switch (f.stage) {
      case Stage::kShaper:
        stages.reference =
            std::make_unique<safety::ReferenceShaper>(safety::LinearConstraintSet(2, constraints));
        break;
      case Stage::kGovernor: {
        safety::ReferenceConstraintSet set(safety::LinearConstraintSet(2, constraints));
        set.addBarrier(PoisonedBarrier(2, 1.5, poisonFor(Target::kReferenceStage), f.output));
        const auto settings = safety::ReferenceGovernorSettings::defaults(1e-3);
        stages.reference = std::make_unique<safety::ReferenceGovernor>(set, settings);
        break;
      }
      case Stage::kCbf:
        stages.torque = std::make_unique<safety::CbfQpFilter>(
            safety::LinearConstraintSet(2, constraints), arm(Target::kTorqueStage));
        break;
    }
    SimulationSettings settings;
    settings.duration = 2.0;
    settings.q0 = Eigen::Vector2d(0.1, -0.2);
    settings.q_dot0 = Eigen::Vector2d::Zero();
    sim = std::make_unique<Simulator>(
        arm(Target::kPlant),
        std::make_unique<PoisonedTrajectory>(std::make_unique<trajectory::PaperTrajectory>(
                                                 Eigen::Vector2d(0.5, 0.3), 0.2, M_PI / 2, 2),
                                             poisonFor(Target::kTrajectory), f.output),
        safety::LinearConstraintSet(2, constraints), std::move(stages),
        std::make_unique<control::AdaptiveSuperTwisting>(
            arm(Target::kController), control::AdaptiveSuperTwistingGains::defaults(2)),
        nullptr, settings);
  }

  /// Clean ticks 0..kBadTick-1, then the poisoned tick kBadTick; returns its status.
  Status runToTheFault() {
    for (long k = 0; k < kBadTick; ++k) {
      const Status s = sim->step();
      EXPECT_TRUE(s == Status::kOk || Simulator::isWarning(s)) << toString(s) << " at " << k;
    }
    EXPECT_FALSE(sim->stopped());
    poison->on = true;
    std::size_t allocations = 0;
    Status status = Status::kOk;
    {
      ::safetwist::testing::AllocationScope scope;
      status = sim->step();
      allocations = scope.count();
    }
    EXPECT_EQ(allocations, 0u) << "the stop allocated";
    return status;
  }
};

bool logIsFinite(const SimulationLog& log) {
  for (long r = 0; r < log.rows(); ++r) {
    for (int c = 0; c < static_cast<int>(log.columns().size()); ++c) {
      if (!std::isfinite(log.at(r, c))) return false;
    }
  }
  return true;
}

/// The common checks of a stop at kBadTick: reason, log (rows, finite), and that nothing
/// more happens.
void expectStopped(PoisonedLoop& loop, Status status, LoopPart part, long rows) {
  Simulator& sim = *loop.sim;
  const StopReason& r = sim.stopReason();
  EXPECT_TRUE(sim.stopped());
  EXPECT_TRUE(sim.done());
  EXPECT_EQ(r.part, part);
  EXPECT_EQ(r.status, status);
  EXPECT_EQ(r.tick, kBadTick);
  EXPECT_DOUBLE_EQ(r.time, 0.5);
  EXPECT_EQ(sim.log().rows(), rows);
  EXPECT_TRUE(logIsFinite(sim.log()));
  if (rows > 0) {
    EXPECT_DOUBLE_EQ(sim.log().at(rows - 1, sim.log().time()),
                     static_cast<double>(rows - 1) * 1e-3);
  }
  // After the stop (poison off again): step() and run() do nothing and repeat the status.
  loop.poison->on = false;
  const long tick = sim.tick();
  EXPECT_EQ(sim.step(), status);
  EXPECT_EQ(sim.run(), status);
  EXPECT_EQ(sim.tick(), tick);
  EXPECT_EQ(sim.log().rows(), rows);
  EXPECT_EQ(sim.stopReason().tick, kBadTick);
}

TEST(SimulatorStop, ANonFiniteTrajectoryStopsBeforeTheStagesAndNamesTheEntry) {
  for (double value : {kNaN, kInf, -kInf}) {
    PoisonedLoop loop({Target::kTrajectory, PoisonedOutput::kVelocity, Stage::kShaper, 1, value});
    EXPECT_EQ(loop.runToTheFault(), Status::kNonFiniteOutput);
    const StopReason r = loop.sim->stopReason();
    EXPECT_STREQ(r.quantity, "q_d'");
    EXPECT_EQ(r.joint, 1);
    expectStopped(loop, Status::kNonFiniteOutput, LoopPart::kTrajectory, kBadTick);
    // The stages never saw it.
    EXPECT_EQ(loop.sim->referenceStage()->nonFiniteEvents(), 0);
    EXPECT_EQ(loop.sim->controller().nonFiniteEvents(), 0);
  }
  PoisonedLoop loop({Target::kTrajectory, PoisonedOutput::kVelocity, Stage::kShaper, 1, kNaN});
  loop.runToTheFault();
  EXPECT_EQ(loop.sim->stopDescription(),
            "stopped at t = 0.5 s (tick 500): the trajectory's output was not finite "
            "(q_d' joint 2 = nan)");
}

TEST(SimulatorStop, EveryEntryOfTheTrajectory) {
  const PoisonedOutput outputs[] = {PoisonedOutput::kPosition, PoisonedOutput::kVelocity,
                                    PoisonedOutput::kAcceleration};
  const char* names[] = {"q_d", "q_d'", "q_d''"};
  for (int o = 0; o < 3; ++o) {
    for (int joint = 0; joint < 2; ++joint) {
      for (double value : {kNaN, kInf, -kInf}) {
        PoisonedLoop loop({Target::kTrajectory, outputs[o], Stage::kShaper, joint, value});
        EXPECT_EQ(loop.runToTheFault(), Status::kNonFiniteOutput);
        const StopReason& r = loop.sim->stopReason();
        EXPECT_EQ(r.part, LoopPart::kTrajectory);
        EXPECT_STREQ(r.quantity, names[o]);
        EXPECT_EQ(r.joint, joint);
        EXPECT_TRUE(std::isnan(value) ? std::isnan(r.value) : r.value == value);
        EXPECT_EQ(loop.sim->log().rows(), kBadTick);
        EXPECT_TRUE(logIsFinite(loop.sim->log()));
      }
    }
  }
}

TEST(SimulatorStop, ANonFinitePlantStopsAfterTheTickWasLogged) {
  // bias = +inf on joint 1: the forward dynamics, hence the RK4 state, go non-finite during
  // the step from t = 0.5 s; that tick's row (state and torque at 0.5 s) is in the log.
  PoisonedLoop loop({Target::kPlant, PoisonedOutput::kBias, Stage::kShaper, 0, kInf});
  EXPECT_EQ(loop.runToTheFault(), Status::kNonFiniteOutput);
  const StopReason r = loop.sim->stopReason();
  ASSERT_NE(r.quantity, nullptr);
  EXPECT_STREQ(r.quantity, "q");
  EXPECT_EQ(r.component, nullptr);
  EXPECT_FALSE(loop.sim->position().allFinite());
  expectStopped(loop, Status::kNonFiniteOutput, LoopPart::kPlant, kBadTick + 1);
  EXPECT_EQ(describe(r).rfind("stopped at t = 0.5 s (tick 500): the plant's step from this tick "
                              "returned non_finite_output: its state was not finite (q joint ",
                              0),
            0u)
      << describe(r);
}

TEST(SimulatorStop, ASingularPlantMassMatrixStopsWithItsStatus) {
  PoisonedLoop loop({Target::kPlant, PoisonedOutput::kMassMatrix, Stage::kShaper, 1, -1.0});
  EXPECT_EQ(loop.runToTheFault(), Status::kSingularMatrix);
  expectStopped(loop, Status::kSingularMatrix, LoopPart::kPlant, kBadTick + 1);
  EXPECT_NE(loop.sim->stopDescription().find("returned singular_matrix: a mass matrix was not "
                                             "positive definite"),
            std::string::npos);
}

TEST(SimulatorStop, ANonFiniteControllerModelStopsAtThatTick) {
  for (int entry = 0; entry < 2; ++entry) {
    for (double value : {kNaN, kInf, -kInf}) {
      PoisonedLoop loop(
          {Target::kController, PoisonedOutput::kInverseDynamics, Stage::kShaper, entry, value});
      EXPECT_EQ(loop.runToTheFault(), Status::kNonFiniteOutput);
      EXPECT_STREQ(loop.sim->stopReason().component, "adaptive_super_twisting");
      EXPECT_EQ(loop.sim->controller().nonFiniteEvents(), 1);
      EXPECT_EQ(loop.sim->computedTorque(), Vector::Zero(2).eval()) << "tau = 0 was not kept";
      expectStopped(loop, Status::kNonFiniteOutput, LoopPart::kController, kBadTick);
      EXPECT_EQ(loop.sim->stopDescription(),
                "stopped at t = 0.5 s (tick 500): the controller (adaptive_super_twisting) "
                "returned non_finite_output: the torque it computed was not finite; it output "
                "tau = 0");
    }
  }
}

TEST(SimulatorStop, ANonFiniteTorqueStageModelStopsAtThatTick) {
  PoisonedLoop loop({Target::kTorqueStage, PoisonedOutput::kBias, Stage::kCbf, 1, kNaN});
  EXPECT_EQ(loop.runToTheFault(), Status::kNonFiniteOutput);
  EXPECT_EQ(loop.sim->torqueStage()->nonFiniteEvents(), 1);
  expectStopped(loop, Status::kNonFiniteOutput, LoopPart::kTorqueStage, kBadTick);
  EXPECT_EQ(loop.sim->stopDescription(),
            "stopped at t = 0.5 s (tick 500): the torque stage (cbf_qp) returned "
            "non_finite_output: a value it computed was not finite");
}

TEST(SimulatorStop, ANonFiniteReferenceStageBarrierStopsAtThatTick) {
  PoisonedLoop loop(
      {Target::kReferenceStage, PoisonedOutput::kPosition, Stage::kGovernor, 0, kNaN});
  EXPECT_EQ(loop.runToTheFault(), Status::kNonFiniteOutput);
  EXPECT_EQ(loop.sim->referenceStage()->nonFiniteEvents(), 1);
  expectStopped(loop, Status::kNonFiniteOutput, LoopPart::kReferenceStage, kBadTick);
  EXPECT_EQ(loop.sim->stopDescription(),
            "stopped at t = 0.5 s (tick 500): the reference stage (reference_governor) returned "
            "non_finite_output: a value it computed was not finite");
}

TEST(SimulatorStop, ARunThatDoesNotStopHasNoReason) {
  PoisonedLoop loop({Target::kTrajectory, PoisonedOutput::kPosition});
  EXPECT_EQ(loop.sim->run(), Status::kOk);
  EXPECT_FALSE(loop.sim->stopped());
  EXPECT_EQ(loop.sim->stopReason().part, LoopPart::kNone);
  EXPECT_EQ(loop.sim->stopDescription(), "");
  EXPECT_EQ(loop.sim->log().rows(), 2001);
}

TEST(SimulatorLogDecimation, KeepsEveryMthRowOfTheFullLogAndOnlyThoseRows) {
  test::LoopSetup setup;
  auto full = test::makeSimulator(setup);
  ASSERT_EQ(full.run(), Status::kOk);
  for (long m : {1L, 7L, 1000L, 5000L}) {
    SCOPED_TRACE(m);
    // makeSimulator has no decimation knob: rebuild its loop with the setting changed.
    SimulationSettings settings = full.settings();
    settings.log_decimation = m;
    auto controller = std::make_unique<control::AdaptiveSuperTwisting>(
        std::make_unique<model::PlanarArm>(test::twoLinkArm()),
        control::AdaptiveSuperTwistingGains::defaults(2));
    SafetyStages stages;
    stages.reference = std::make_unique<safety::ReferenceShaper>(
        safety::LinearConstraintSet(2, setup.constraints));
    std::vector<SineTerm> terms = {
        {Eigen::Vector2d(0.3, 0.2), Eigen::Vector2d(2.0, 4.0), Eigen::Vector2d::Zero()}};
    Simulator decimated(
        std::make_unique<model::PlanarArm>(test::twoLinkArm()),
        std::make_unique<trajectory::PaperTrajectory>(Eigen::Vector2d(0.5, 0.3), 0.2, M_PI / 2, 2),
        safety::LinearConstraintSet(2, setup.constraints), std::move(stages), std::move(controller),
        std::make_unique<SineDisturbance>(2, terms), settings);
    ASSERT_EQ(decimated.run(), Status::kOk);
    const long rows = 2000 / m + 1;
    EXPECT_EQ(decimated.log().rows(), rows);
    EXPECT_EQ(decimated.log().capacity(), rows);
    for (long r = 0; r < rows; ++r) {
      for (int c = 0; c < static_cast<int>(full.log().columns().size()); ++c) {
        ASSERT_EQ(decimated.log().at(r, c), full.log().at(r * m, c)) << "row " << r << " col " << c;
      }
    }
    // The final state does not depend on the logging.
    EXPECT_EQ(decimated.position(), full.position());
  }
  SimulationSettings bad = full.settings();
  bad.log_decimation = 0;
  EXPECT_THROW(Simulator(std::make_unique<model::PlanarArm>(test::twoLinkArm()),
                         std::make_unique<trajectory::PaperTrajectory>(Eigen::Vector2d(0.5, 0.3),
                                                                       0.2, M_PI / 2, 2),
                         safety::LinearConstraintSet(2, setup.constraints), SafetyStages{},
                         std::make_unique<control::AdaptiveSuperTwisting>(
                             std::make_unique<model::PlanarArm>(test::twoLinkArm()),
                             control::AdaptiveSuperTwistingGains::defaults(2)),
                         nullptr, bad),
               ConfigError);
}

}  // namespace
}  // namespace safetwist::sim
