// The contract every tracking law shares through ComputedTorqueController
// (tracking_controller.hpp), run on each law of issue 3 on the paper's 3R arm: reset(),
// clone(), the non-finite contract (NaN, +Inf and -Inf at every entry of every input, and
// in every entry of the model's output: issue 7), size checks and the no-allocation rule
// of step().

#include <cmath>
#include <functional>
#include <limits>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "safetwist/control/adaptive_super_twisting.hpp"
#include "safetwist/control/computed_torque_pd.hpp"
#include "safetwist/control/shtessel_adaptive_super_twisting.hpp"
#include "safetwist/control/sliding_mode_controller.hpp"
#include "safetwist/model/planar3r_lumped.hpp"
#include "safetwist/registry/builtin.hpp"

#include "support/allocation_counter.hpp"
#include "support/poisoned.hpp"
#include "support/random.hpp"

namespace safetwist::control {
namespace {

std::unique_ptr<model::DynamicsModel> robot() {
  return std::make_unique<model::Planar3rLumped>(model::Planar3rLumped::paper());
}

struct Law {
  std::string type;
  /// The law on the given controller model.
  std::function<std::unique_ptr<TrackingController>(std::unique_ptr<model::DynamicsModel>)> build;
  /// The law on the paper's arm.
  std::unique_ptr<TrackingController> make() const { return build(robot()); }
};

std::ostream& operator<<(std::ostream& out, const Law& law) { return out << law.type; }

/// Every registered law (registry/builtin.hpp), with its schema's example values (the defaults,
/// and each required gain at a representative value), so that a newly registered law is
/// held to the contract without editing this file.
std::vector<Law> allLaws() {
  std::vector<Law> laws;
  for (const TrackingLawEntry& entry : registry::trackingLaws().entries()) {
    laws.push_back({entry.name, [&entry](std::unique_ptr<model::DynamicsModel> m) {
                      return entry.make(std::move(m), entry.schema.example(3));
                    }});
  }
  return laws;
}

/// A fixed sequence of random ticks (5 vectors of 3 each), the same for every law.
class Inputs {
 public:
  explicit Inputs(int ticks, unsigned seed = 5) {
    std::mt19937 rng(seed);
    for (int k = 0; k < 5 * ticks; ++k) values_.push_back(testing::uniform(rng, 3, -1.0, 1.0));
  }
  int size() const { return static_cast<int>(values_.size() / 5); }
  TrackingInput operator[](int k) const {
    const std::size_t i = 5 * static_cast<std::size_t>(k);
    return {values_[i], values_[i + 1], values_[i + 2], values_[i + 3], values_[i + 4]};
  }
  Vector& field(int k, int f) { return values_[5 * k + f]; }

 private:
  std::vector<Vector> values_;
};

/// The torques of running controller over ticks [from, to) of inputs.
std::vector<Vector> run(TrackingController& controller, const Inputs& inputs, int from, int to) {
  std::vector<Vector> taus;
  Vector tau(3);
  for (int k = from; k < to; ++k) {
    EXPECT_EQ(controller.step(inputs[k], 1e-3, tau), Status::kOk);
    taus.push_back(tau);
  }
  return taus;
}

class TrackingControllerContract : public ::testing::TestWithParam<Law> {};

TEST_P(TrackingControllerContract, TypeNameAndDof) {
  auto controller = GetParam().make();
  EXPECT_EQ(std::string(controller->typeName()), GetParam().type);
  EXPECT_EQ(controller->dof(), 3);
  EXPECT_EQ(controller->model().dof(), 3);
  EXPECT_EQ(controller->gainUsed().size(), 3);
}

TEST_P(TrackingControllerContract, ResetRestoresTheInitialState) {
  auto fresh = GetParam().make();
  auto used = GetParam().make();
  const Vector initial_gain = fresh->gainUsed();
  const Inputs inputs(100);
  run(*used, inputs, 0, 60);
  Vector tau(3);
  used->step(inputs[0], std::nan(""), tau);  // one counted event
  used->reset();
  EXPECT_EQ(used->nonFiniteEvents(), 0);
  EXPECT_EQ(used->trackingError(), Vector::Zero(3));
  EXPECT_EQ(used->slidingVariable(), Vector::Zero(3));
  EXPECT_EQ(used->gainUsed(), initial_gain);
  // From the reset state the torques are those of a fresh controller, bit for bit.
  EXPECT_EQ(run(*used, inputs, 0, 100), run(*fresh, inputs, 0, 100));
}

TEST_P(TrackingControllerContract, CloneIsIndependentAndStartsFromTheResetState) {
  auto original = GetParam().make();
  auto twin = GetParam().make();
  auto fresh = GetParam().make();
  const Inputs inputs(200);
  run(*original, inputs, 0, 50);
  run(*twin, inputs, 0, 50);
  auto copy = original->clone();
  EXPECT_EQ(std::string(copy->typeName()), GetParam().type);
  EXPECT_NE(&copy->model(), &original->model());
  // The clone behaves as a fresh controller ...
  EXPECT_EQ(run(*copy, inputs, 100, 200), run(*fresh, inputs, 100, 200));
  // ... and stepping it did not disturb the original, which goes on like its twin.
  EXPECT_EQ(run(*original, inputs, 50, 100), run(*twin, inputs, 50, 100));
}

TEST_P(TrackingControllerContract, NonFiniteInputGivesZeroTorqueAndLeavesTheStateUnchanged) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  for (int field = 0; field < 5; ++field) {
    for (double bad : {nan, inf, -inf}) {
      for (int joint : {0, 1, 2}) {
        auto controller = GetParam().make();
        auto twin = GetParam().make();
        Inputs inputs(3);
        run(*controller, inputs, 0, 1);
        run(*twin, inputs, 0, 1);
        const Vector gain = controller->gainUsed(), sigma = controller->slidingVariable();
        const double good = inputs.field(1, field)[joint];
        inputs.field(1, field)[joint] = bad;
        Vector tau = Vector::Constant(3, 7.0);
        EXPECT_EQ(controller->step(inputs[1], 1e-3, tau), Status::kNonFiniteInput);
        EXPECT_EQ(tau, Vector::Zero(3));
        EXPECT_EQ(controller->nonFiniteEvents(), 1);
        EXPECT_EQ(controller->gainUsed(), gain);
        EXPECT_EQ(controller->slidingVariable(), sigma);
        EXPECT_TRUE(controller->trackingError().allFinite());
        inputs.field(1, field)[joint] = good;
        // The next good tick is the one the twin, which never saw the bad input, gives.
        EXPECT_EQ(run(*controller, inputs, 1, 3), run(*twin, inputs, 1, 3))
            << "field " << field << " value " << bad;
      }
    }
  }
}

TEST_P(TrackingControllerContract, InvalidPeriodIsRejectedAndTheNextCleanTickIsUnaffected) {
  // Not finite, <= 0, or above kMaxControlPeriod: dt = 1e308 used to return ok and leave the
  // adaptive gain at about 5e306, after which every clean tick overflowed to tau = 0.
  const double inf = std::numeric_limits<double>::infinity();
  for (double dt :
       {std::nan(""), inf, -inf, 0.0, -0.0, -1e-3, 1e308, std::nextafter(kMaxControlPeriod, 2.0)}) {
    auto controller = GetParam().make();
    auto twin = GetParam().make();
    const Inputs inputs(3);
    run(*controller, inputs, 0, 1);
    run(*twin, inputs, 0, 1);
    Vector tau = Vector::Constant(3, 7.0);
    EXPECT_EQ(controller->step(inputs[1], dt, tau), Status::kInvalidPeriod) << dt;
    EXPECT_EQ(tau, Vector::Zero(3));
    EXPECT_EQ(controller->nonFiniteEvents(), 1);
    EXPECT_EQ(run(*controller, inputs, 1, 3), run(*twin, inputs, 1, 3)) << dt;
  }
  EXPECT_EQ(toString(Status::kInvalidPeriod), "invalid_period");
}

TEST_P(TrackingControllerContract, ThePeriodLimitItselfIsAccepted) {
  auto controller = GetParam().make();
  const Inputs inputs(3);
  Vector tau(3);
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(controller->step(inputs[k], kMaxControlPeriod, tau), Status::kOk);
    EXPECT_TRUE(tau.allFinite());
  }
  EXPECT_EQ(controller->nonFiniteEvents(), 0);
}

TEST_P(TrackingControllerContract, NonFiniteTorqueIsReplacedByZeroAndDiscardsTheTick) {
  // q_r'' = 1e308 on every joint is finite, but M^ q_r'' overflows.
  auto controller = GetParam().make();
  auto twin = GetParam().make();
  Inputs inputs(3);
  run(*controller, inputs, 0, 1);
  run(*twin, inputs, 0, 1);
  const Vector gain = controller->gainUsed();
  const Vector good = inputs.field(1, 4);
  inputs.field(1, 4).setConstant(1e308);
  Vector tau = Vector::Constant(3, 7.0);
  EXPECT_EQ(controller->step(inputs[1], 1e-3, tau), Status::kNonFiniteOutput);
  EXPECT_EQ(tau, Vector::Zero(3));
  EXPECT_EQ(controller->nonFiniteEvents(), 1);
  EXPECT_EQ(controller->gainUsed(), gain);
  inputs.field(1, 4) = good;
  EXPECT_EQ(run(*controller, inputs, 1, 3), run(*twin, inputs, 1, 3));
}

TEST_P(TrackingControllerContract, NonFiniteModelOutputGivesZeroTorqueAndDiscardsTheTick) {
  // The controller's model returns NaN, +Inf or -Inf in one entry of its inverse dynamics
  // (issue 7: "a model that outputs NaN"), at every entry.
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  for (int entry = 0; entry < 3; ++entry) {
    for (double bad : {nan, inf, -inf}) {
      auto poison = std::make_shared<testing::Poison>();
      poison->entry = entry;
      poison->value = bad;
      auto controller = GetParam().build(std::make_unique<testing::PoisonedModel>(
          robot(), poison, testing::PoisonedOutput::kInverseDynamics));
      const Inputs inputs(4);
      run(*controller, inputs, 0, 1);
      const Vector gain = controller->gainUsed();
      poison->on = true;
      Vector tau = Vector::Constant(3, 7.0);
      EXPECT_EQ(controller->step(inputs[1], 1e-3, tau), Status::kNonFiniteOutput);
      poison->on = false;
      EXPECT_EQ(tau, Vector::Zero(3));
      EXPECT_EQ(controller->nonFiniteEvents(), 1);
      EXPECT_EQ(controller->gainUsed(), gain);
      EXPECT_TRUE(controller->slidingVariable().allFinite());
      // The law's state did not advance: the next ticks are those of a controller that
      // skipped tick 1.
      auto reference = GetParam().make();
      run(*reference, inputs, 0, 1);
      EXPECT_EQ(run(*controller, inputs, 2, 4), run(*reference, inputs, 2, 4))
          << "entry " << entry << " value " << bad;
    }
  }
}

TEST_P(TrackingControllerContract, WrongSizesAreRejected) {
  auto controller = GetParam().make();
  const Vector three = Vector::Constant(3, 0.1), two = Vector::Constant(2, 0.1);
  Vector tau(3), short_tau(2);
  for (int field = 0; field < 5; ++field) {
    const Vector* v[5] = {&three, &three, &three, &three, &three};
    v[field] = &two;
    EXPECT_EQ(controller->step({*v[0], *v[1], *v[2], *v[3], *v[4]}, 1e-3, tau),
              Status::kSizeMismatch);
  }
  EXPECT_EQ(controller->step({three, three, three, three, three}, 1e-3, short_tau),
            Status::kSizeMismatch);
  EXPECT_EQ(controller->nonFiniteEvents(), 0);
  EXPECT_EQ(controller->step({three, three, three, three, three}, 1e-3, tau), Status::kOk);
}

TEST_P(TrackingControllerContract, StepAndResetAllocateNothing) {
  auto controller = GetParam().make();
  Inputs inputs(200, 9);
  inputs.field(7, 0)[1] = std::nan("");  // one non-finite tick on the way
  Vector tau(3);
  std::size_t allocations = 0;
  {
    testing::AllocationScope scope;
    for (int k = 0; k < inputs.size(); ++k) controller->step(inputs[k], 1e-3, tau);
    controller->reset();
    controller->step(inputs[0], 1e-3, tau);
    allocations = scope.count();
  }
  EXPECT_EQ(allocations, 0u);
  EXPECT_EQ(controller->nonFiniteEvents(), 0);
}

INSTANTIATE_TEST_SUITE_P(AllLaws, TrackingControllerContract, ::testing::ValuesIn(allLaws()),
                         [](const ::testing::TestParamInfo<Law>& law) { return law.param.type; });

}  // namespace
}  // namespace safetwist::control
