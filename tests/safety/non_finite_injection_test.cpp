// Issue 7, "in the loop": NaN, +Inf and -Inf injected into every entry of every input of
// every safety stage, and into every output of the models and barriers they call. For
// each injection the stage must return the non-finite status (kSingularMatrix for a CBF
// mass matrix, as documented), write only finite values, write its documented safe output
// (safety_stage.hpp), count the event, and recover: the next clean call gives what a twin
// stage that never saw the bad value gives (bit for bit), or for the governor, whose
// reference is a state, what its header documents (the (G1) advance from the failed
// call's outputs, then the snap back onto q_d, after which it equals the twin again).

#include <cmath>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "safetwist/model/planar3r_lumped.hpp"
#include "safetwist/safety/cbf_qp_filter.hpp"
#include "safetwist/safety/reference_clamp.hpp"
#include "safetwist/safety/reference_constraint_set.hpp"
#include "safetwist/safety/reference_governor.hpp"
#include "safetwist/safety/reference_shaper.hpp"

#include "safety/safety_test_support.hpp"
#include "support/poisoned.hpp"

namespace safetwist::safety {
namespace {

using testing::Poison;
using testing::PoisonedBarrier;
using testing::PoisonedModel;
using testing::PoisonedOutput;

constexpr double kDt = 1e-3;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
const double kBadValues[] = {kNaN, kInf, -kInf};
constexpr int kWarmUp = 20;  // clean ticks before the injection

std::string valueName(double v) { return std::isnan(v) ? "nan" : (v > 0 ? "+inf" : "-inf"); }

// ---- Reference stages ---------------------------------------------------------------------

/// (q_d, q_d', q_d'') at tick k: smooth sines around `centre` (3 joints).
struct ReferenceInput {
  Vector v[3];  // q_d, q_d', q_d''
};

ReferenceInput referenceInput(int k, const Eigen::Vector3d& centre) {
  const double t = k * kDt;
  const Eigen::Vector3d amplitude(0.3, 0.2, 0.1), omega(1.0, 0.7, 1.3);
  ReferenceInput in;
  for (Vector& v : in.v) v = Vector::Zero(3);
  for (int j = 0; j < 3; ++j) {
    const double phase = omega[j] * t + j;
    in.v[0][j] = centre[j] + amplitude[j] * std::sin(phase);
    in.v[1][j] = amplitude[j] * omega[j] * std::cos(phase);
    in.v[2][j] = -amplitude[j] * omega[j] * omega[j] * std::sin(phase);
  }
  return in;
}

struct ReferenceOutput {
  Status status = Status::kOk;
  Vector v[3];  // q_r, q_r', q_r''
  bool finite() const { return v[0].allFinite() && v[1].allFinite() && v[2].allFinite(); }
  bool operator==(const ReferenceOutput& o) const {
    return status == o.status && v[0] == o.v[0] && v[1] == o.v[1] && v[2] == o.v[2];
  }
};

ReferenceOutput shape(ReferenceStage& stage, const ReferenceInput& in) {
  ReferenceOutput out;
  for (Vector& v : out.v) v = Vector::Constant(3, 12345.0);  // overwritten
  out.status = stage.shape(in.v[0], in.v[1], in.v[2], out.v[0], out.v[1], out.v[2]);
  return out;
}

enum class Kind { kProjection, kGovernor };

struct ReferenceCase {
  std::string name;
  Kind kind;
  Eigen::Vector3d centre;  // of the clean q_d
  // Builds the stage; `poison` reaches the governor's barrier.
  std::function<std::unique_ptr<ReferenceStage>(std::shared_ptr<Poison>, PoisonedOutput)> make;
};

ReferenceGovernorSettings governorSettings() { return ReferenceGovernorSettings::defaults(kDt); }

std::vector<ReferenceCase> referenceCases() {
  // Outside S (q1 + q2 + q3 about 3.5 > 2.9): the projection is active at every tick.
  const Eigen::Vector3d outside(2.0, 1.0, 0.5);
  // Well inside every constraint: the governor follows q_d exactly (snapped) and no row of
  // its QP binds, so its braking acceleration is exactly -Kd q_r'.
  const Eigen::Vector3d inside(0.2, -0.1, 0.3);
  auto shaper = [](const std::shared_ptr<Poison>&,
                   PoisonedOutput) -> std::unique_ptr<ReferenceStage> {
    return std::make_unique<ReferenceShaper>(testing::paperConstraints());
  };
  auto clamp = [](const std::shared_ptr<Poison>&,
                  PoisonedOutput) -> std::unique_ptr<ReferenceStage> {
    return std::make_unique<ReferenceClamp>(testing::paperConstraints());
  };
  auto governor = [](std::shared_ptr<Poison> poison,
                     PoisonedOutput which) -> std::unique_ptr<ReferenceStage> {
    ReferenceConstraintSet set(testing::paperConstraints());
    set.addBarrier(PoisonedBarrier(3, 1.5, std::move(poison), which));  // q1 <= 1.5
    set.setVelocityLimits(Vector::Constant(3, 5.0));
    return std::make_unique<ReferenceGovernor>(set, governorSettings());
  };
  return {{"reference_shaping/inside", Kind::kProjection, inside, shaper},
          {"reference_shaping/outside", Kind::kProjection, outside, shaper},
          {"clamp/inside", Kind::kProjection, inside, clamp},
          {"clamp/outside", Kind::kProjection, outside, clamp},
          {"reference_governor", Kind::kGovernor, inside, governor}};
}

/// The governor's (G1) advance from outputs o: (q + dt q' + dt^2/2 a, q' + dt a).
void advanceG1(const ReferenceOutput& o, Vector& q, Vector& v) {
  q = o.v[0] + kDt * o.v[1] + (0.5 * kDt * kDt) * o.v[2];
  v = o.v[1] + kDt * o.v[2];
}

/// After a governor's failed call at tick k (outputs `bad`), runs it and its twin on clean
/// input: the first clean tick is the (G1) advance of `bad` (to the snap tolerance), and
/// within 3 s both follow q_d exactly again, bit for bit.
void expectGovernorRecovers(ReferenceStage& stage, ReferenceStage& twin, const ReferenceCase& c,
                            int k, const ReferenceOutput& bad) {
  const auto& governor = dynamic_cast<const ReferenceGovernor&>(stage);
  Vector q_next, v_next;
  advanceG1(bad, q_next, v_next);
  const ReferenceOutput first = shape(stage, referenceInput(k + 1, c.centre));
  shape(twin, referenceInput(k + 1, c.centre));
  EXPECT_EQ(first.status, Status::kOk);
  EXPECT_TRUE(first.finite());
  for (int j = 0; j < 3; ++j) {
    EXPECT_NEAR(first.v[0][j], q_next[j], governor.settings().sync_position_tolerance);
  }
  int resynchronized_at = -1;
  for (int m = k + 2; m < k + 3000; ++m) {
    const ReferenceOutput a = shape(stage, referenceInput(m, c.centre));
    const ReferenceOutput b = shape(twin, referenceInput(m, c.centre));
    ASSERT_TRUE(a.finite());
    if (a == b && governor.synchronized()) {
      resynchronized_at = m;
      break;
    }
  }
  EXPECT_GT(resynchronized_at, 0) << "the governor did not snap back onto q_d within 3 s";
  for (int m = resynchronized_at + 1; m < resynchronized_at + 200; ++m) {
    ASSERT_EQ(shape(stage, referenceInput(m, c.centre)), shape(twin, referenceInput(m, c.centre)));
  }
}

TEST(NonFiniteInjection, EveryEntryOfEveryReferenceStageInput) {
  const char* input_names[] = {"q_d", "q_d'", "q_d''"};
  for (const ReferenceCase& c : referenceCases()) {
    for (int input = 0; input < 3; ++input) {
      for (int joint = 0; joint < 3; ++joint) {
        for (double bad_value : kBadValues) {
          SCOPED_TRACE(c.name + ": " + input_names[input] + " joint " + std::to_string(joint + 1) +
                       " = " + valueName(bad_value));
          auto poison = std::make_shared<Poison>();
          auto stage = c.make(poison, PoisonedOutput::kPosition);
          auto twin = c.make(poison, PoisonedOutput::kPosition);
          ReferenceOutput previous;
          for (int k = 0; k < kWarmUp; ++k) {
            previous = shape(*stage, referenceInput(k, c.centre));
            ASSERT_EQ(previous, shape(*twin, referenceInput(k, c.centre)));
            ASSERT_EQ(previous.status, Status::kOk);
          }
          // "outside": the projection is active; "inside": q_r = q_d.
          EXPECT_EQ(stage->activeCount() > 0, c.centre.sum() > 2.9);
          ReferenceInput in = referenceInput(kWarmUp, c.centre);
          in.v[input][joint] = bad_value;
          const ReferenceOutput bad = shape(*stage, in);
          const ReferenceOutput clean = shape(*twin, referenceInput(kWarmUp, c.centre));
          EXPECT_EQ(bad.status, Status::kNonFiniteInput);
          // The documented safe output is not what the clean call gives at this tick, so
          // the checks below tell a stage that held (or braked) from one that ignored the
          // bad entry: the reference moves here (q_d' != 0), the safe one does not.
          EXPECT_EQ(clean.status, Status::kOk);
          EXPECT_NE(bad.v[1], clean.v[1]);
          EXPECT_TRUE(bad.finite());
          EXPECT_EQ(stage->nonFiniteEvents(), 1);
          EXPECT_EQ(twin->nonFiniteEvents(), 0);
          if (c.kind == Kind::kProjection) {
            // The held reference (the last valid q_r) at rest.
            EXPECT_EQ(bad.v[0], previous.v[0]);
            EXPECT_EQ(bad.v[1], Vector::Zero(3));
            EXPECT_EQ(bad.v[2], Vector::Zero(3));
            // Recovery: the next clean call is the twin's, bit for bit.
            for (int k = kWarmUp + 1; k < kWarmUp + 5; ++k) {
              EXPECT_EQ(shape(*stage, referenceInput(k, c.centre)),
                        shape(*twin, referenceInput(k, c.centre)));
            }
          } else {
            // Braking: no snap, (G1) from the last outputs, a_r = -Kd q_r' (no row binds).
            Vector q_next, v_next;
            advanceG1(previous, q_next, v_next);
            for (int j = 0; j < 3; ++j) {
              EXPECT_NEAR(bad.v[0][j], q_next[j], 1e-15);
              EXPECT_NEAR(bad.v[1][j], v_next[j], 1e-15);
            }
            EXPECT_EQ(stage->activeCount(), 0);
            const Vector braking = -governorSettings().damping[0] * bad.v[1];
            for (int j = 0; j < 3; ++j) EXPECT_NEAR(bad.v[2][j], braking[j], 1e-12);
            expectGovernorRecovers(*stage, *twin, c, kWarmUp, bad);
          }
        }
      }
    }
  }
}

TEST(NonFiniteInjection, GovernorBeforeItsFirstValidInputOutputsZerosAndThenStartsAfresh) {
  const ReferenceCase c = referenceCases().back();
  for (int input = 0; input < 3; ++input) {
    for (int joint = 0; joint < 3; ++joint) {
      for (double bad_value : kBadValues) {
        SCOPED_TRACE(std::to_string(input) + "/" + std::to_string(joint) + " " +
                     valueName(bad_value));
        auto stage = c.make(std::make_shared<Poison>(), PoisonedOutput::kPosition);
        auto fresh = c.make(std::make_shared<Poison>(), PoisonedOutput::kPosition);
        ReferenceInput in = referenceInput(0, c.centre);
        in.v[input][joint] = bad_value;
        const ReferenceOutput bad = shape(*stage, in);
        EXPECT_EQ(bad.status, Status::kNonFiniteInput);
        for (const Vector& v : bad.v) EXPECT_EQ(v, Vector::Zero(3));
        EXPECT_EQ(stage->nonFiniteEvents(), 1);
        // The first valid call initialises the state as a fresh governor's first call.
        for (int k = 1; k < 50; ++k) {
          ASSERT_EQ(shape(*stage, referenceInput(k, c.centre)),
                    shape(*fresh, referenceInput(k, c.centre)));
        }
      }
    }
  }
}

TEST(NonFiniteInjection, GovernorBarrierReturningNonFiniteValuesHolds) {
  // value(), every entry of gradient() and curvature() of the governor's barrier.
  const ReferenceCase c = referenceCases().back();
  struct Output {
    PoisonedOutput which;
    int entries;
    const char* name;
  };
  const Output outputs[] = {{PoisonedOutput::kPosition, 1, "h"},
                            {PoisonedOutput::kVelocity, 3, "grad h"},
                            {PoisonedOutput::kAcceleration, 1, "curvature"}};
  for (const Output& output : outputs) {
    for (int entry = 0; entry < output.entries; ++entry) {
      for (double bad_value : kBadValues) {
        SCOPED_TRACE(std::string(output.name) + "[" + std::to_string(entry) +
                     "] = " + valueName(bad_value));
        auto poison = std::make_shared<Poison>();
        poison->entry = entry;
        poison->value = bad_value;
        auto stage = c.make(poison, output.which);
        auto twin = c.make(std::make_shared<Poison>(), output.which);
        ReferenceOutput previous;
        for (int k = 0; k < kWarmUp; ++k) {
          previous = shape(*stage, referenceInput(k, c.centre));
          ASSERT_EQ(previous, shape(*twin, referenceInput(k, c.centre)));
        }
        poison->on = true;
        const ReferenceOutput bad = shape(*stage, referenceInput(kWarmUp, c.centre));
        poison->on = false;
        shape(*twin, referenceInput(kWarmUp, c.centre));
        EXPECT_EQ(bad.status, Status::kNonFiniteOutput);
        EXPECT_TRUE(bad.finite());
        EXPECT_EQ(stage->nonFiniteEvents(), 1);
        // Hold: q_r is this tick's state ((G1), or the snap onto q_d within its tolerance),
        // at rest.
        Vector q_next, v_next;
        advanceG1(previous, q_next, v_next);
        const auto& governor = dynamic_cast<const ReferenceGovernor&>(*stage);
        for (int j = 0; j < 3; ++j) {
          EXPECT_NEAR(bad.v[0][j], q_next[j], governor.settings().sync_position_tolerance);
        }
        EXPECT_EQ(bad.v[1], Vector::Zero(3));
        EXPECT_EQ(bad.v[2], Vector::Zero(3));
        expectGovernorRecovers(*stage, *twin, c, kWarmUp, bad);
      }
    }
  }
}

// ---- The torque stage (CBF-QP filter) ------------------------------------------------------

/// (q, q', tau_nom) at tick k: near the constraint q1 + q2 + q3 <= 2.9 and moving towards
/// it, so that the QP's condition binds at some ticks.
struct TorqueInput {
  Vector v[3];
};

TorqueInput torqueInput(int k) {
  const double t = k * kDt;
  TorqueInput in;
  in.v[0] = Eigen::Vector3d(1.0, 0.9, 0.8) + 0.05 * Eigen::Vector3d(std::sin(t), std::cos(t), 0);
  in.v[1] = Eigen::Vector3d(0.4, 0.3 + 0.1 * std::sin(3 * t), 0.2);
  in.v[2] = Eigen::Vector3d(20.0 + 5.0 * std::cos(2 * t), 10.0, 5.0);  // pushes outwards
  return in;
}

struct TorqueOutput {
  Status status = Status::kOk;
  Vector tau;
  bool operator==(const TorqueOutput& o) const { return status == o.status && tau == o.tau; }
};

TorqueOutput filter(TorqueStage& stage, const TorqueInput& in) {
  TorqueOutput out{Status::kOk, Vector::Constant(3, 12345.0)};
  out.status = stage.filter(in.v[0], in.v[1], in.v[2], out.tau);
  return out;
}

struct TorqueCase {
  std::string name;
  CbfQpMetric metric;
  bool barrier;
};

std::unique_ptr<CbfQpFilter> makeFilter(const TorqueCase& c, const std::shared_ptr<Poison>& poison,
                                        PoisonedOutput which) {
  ReferenceConstraintSet set(testing::paperConstraints());
  if (c.barrier) set.addBarrier(PoisonedBarrier(3, 1.5, poison, which));  // q1 <= 1.5
  CbfQpSettings settings = CbfQpSettings::defaults();
  settings.metric = c.metric;
  return std::make_unique<CbfQpFilter>(
      set,
      std::make_unique<PoisonedModel>(
          std::make_unique<model::Planar3rLumped>(model::Planar3rLumped::paper()), poison, which),
      settings);
}

const TorqueCase kTorqueCases[] = {
    {"cbf_qp/torque", CbfQpMetric::kTorque, false},
    {"cbf_qp/acceleration", CbfQpMetric::kAcceleration, false},
    {"cbf_qp/torque+barrier", CbfQpMetric::kTorque, true},
    {"cbf_qp/acceleration+barrier", CbfQpMetric::kAcceleration, true}};

/// Runs kWarmUp clean ticks on both, one tick with the poison on (stage) or the input
/// changed by `corrupt`, then checks the status, the output, the counters and recovery.
void injectIntoFilter(const TorqueCase& c, const std::shared_ptr<Poison>& poison,
                      PoisonedOutput which, const std::function<void(TorqueInput&)>& corrupt,
                      Status expected, bool expect_nominal) {
  auto stage = makeFilter(c, poison, which);
  auto twin = makeFilter(c, std::make_shared<Poison>(), which);
  int binding = 0;  // warm-up ticks at which a condition binds (tau != tau_nom)
  for (int k = 0; k < kWarmUp; ++k) {
    ASSERT_EQ(filter(*stage, torqueInput(k)), filter(*twin, torqueInput(k)));
    binding += stage->activeCount() > 0;
  }
  EXPECT_EQ(binding, kWarmUp) << "the clean input should make the QP bind";
  TorqueInput in = torqueInput(kWarmUp);
  if (corrupt) corrupt(in);
  poison->on = !corrupt;
  const TorqueOutput bad = filter(*stage, in);
  poison->on = false;
  const TorqueOutput clean = filter(*twin, torqueInput(kWarmUp));
  EXPECT_EQ(bad.status, expected);
  EXPECT_TRUE(bad.tau.allFinite()) << bad.tau.transpose();
  if (expected == Status::kSingularMatrix) {
    EXPECT_EQ(stage->singularCount(), 1);
    EXPECT_EQ(stage->nonFiniteEvents(), 0);
  } else {
    EXPECT_EQ(stage->nonFiniteEvents(), 1);
    // tau = tau_nom if that is finite, else 0; neither is what the clean call gives at
    // this tick (a condition binds), so a filter that ignored the bad entry fails here.
    EXPECT_EQ(bad.tau, expect_nominal ? in.v[2] : Vector::Zero(3));
    EXPECT_EQ(clean.status, Status::kOk);
    EXPECT_NE(clean.tau, torqueInput(kWarmUp).v[2]);
    EXPECT_NE(clean.tau, Vector::Zero(3));
  }
  EXPECT_EQ(twin->nonFiniteEvents(), 0);
  for (int k = kWarmUp + 1; k < kWarmUp + 5; ++k) {
    EXPECT_EQ(filter(*stage, torqueInput(k)), filter(*twin, torqueInput(k))) << "tick " << k;
  }
}

TEST(NonFiniteInjection, EveryEntryOfEveryTorqueStageInput) {
  const char* input_names[] = {"q", "q'", "tau_nom"};
  for (const TorqueCase& c : kTorqueCases) {
    for (int input = 0; input < 3; ++input) {
      for (int joint = 0; joint < 3; ++joint) {
        for (double bad_value : kBadValues) {
          SCOPED_TRACE(c.name + ": " + input_names[input] + " joint " + std::to_string(joint + 1) +
                       " = " + valueName(bad_value));
          injectIntoFilter(
              c, std::make_shared<Poison>(), PoisonedOutput::kBias,
              [&](TorqueInput& in) { in.v[input][joint] = bad_value; }, Status::kNonFiniteInput,
              /*expect_nominal=*/input != 2);
        }
      }
    }
  }
}

TEST(NonFiniteInjection, TorqueStageModelAndBarrierReturningNonFiniteValues) {
  struct Output {
    PoisonedOutput which;
    int entries;
    bool needs_barrier;
    Status expected;
    const char* name;
  };
  // A non-finite bias or barrier value: kNonFiniteOutput, tau = tau_nom. A non-finite
  // mass matrix: kSingularMatrix, the last positive-definite factor of M (documented).
  const Output outputs[] = {
      {PoisonedOutput::kBias, 3, false, Status::kNonFiniteOutput, "bias"},
      {PoisonedOutput::kMassMatrix, 3, false, Status::kSingularMatrix, "M diagonal"},
      {PoisonedOutput::kPosition, 1, true, Status::kNonFiniteOutput, "barrier h"},
      {PoisonedOutput::kVelocity, 3, true, Status::kNonFiniteOutput, "barrier grad h"},
      {PoisonedOutput::kAcceleration, 1, true, Status::kNonFiniteOutput, "barrier curvature"}};
  for (const TorqueCase& c : kTorqueCases) {
    for (const Output& output : outputs) {
      if (output.needs_barrier && !c.barrier) continue;
      for (int entry = 0; entry < output.entries; ++entry) {
        for (double bad_value : kBadValues) {
          SCOPED_TRACE(c.name + ": " + output.name + "[" + std::to_string(entry) +
                       "] = " + valueName(bad_value));
          auto poison = std::make_shared<Poison>();
          poison->entry = entry;
          poison->value = bad_value;
          injectIntoFilter(c, poison, output.which, nullptr, output.expected, true);
        }
      }
    }
  }
}

}  // namespace
}  // namespace safetwist::safety
