// LinearConstraintSet: one test per precondition, the empty-set rejection and its message,
// and the constraint values.

#include "safetwist/safety/linear_constraint_set.hpp"

#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "safetwist/common/error.hpp"

namespace safetwist::safety {
namespace {

using Eigen::Vector2d;
using Eigen::Vector3d;

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// The message of the ConfigError thrown by LinearConstraintSet(dof, constraints), or "" if
// it did not throw.
std::string constructionError(int dof, std::vector<LinearConstraint> constraints) {
  try {
    LinearConstraintSet set(dof, std::move(constraints));
  } catch (const ConfigError& error) {
    return error.what();
  }
  return "";
}

// The list of constraints that the empty-set message names: "constraints <list> conflict",
// numbered from 1 as in a scenario file.
std::string namedConflict(const std::string& message) {
  const std::string start = "constraints ";
  const std::string end = " conflict";
  const auto end_position = message.find(end);
  if (end_position == std::string::npos) return "<no conflict named>";
  const auto start_position = message.rfind(start, end_position);
  if (start_position == std::string::npos) return "<no conflict named>";
  return message.substr(start_position + start.size(),
                        end_position - start_position - start.size());
}

const LinearConstraint kValid{Vector3d(1, 1, 1), -3.0, 0.1};

TEST(LinearConstraintSetValidation, AcceptsValidDuplicateDependentAndEmptyLists) {
  EXPECT_NO_THROW(LinearConstraintSet(3, {}));
  EXPECT_NO_THROW(LinearConstraintSet(3, {kValid, kValid, kValid}));
  // Third normal = first + second; all three compatible.
  EXPECT_NO_THROW(LinearConstraintSet(
      2, {{Vector2d(1, 0), -1.0, 0.0}, {Vector2d(0, 1), -1.0, 0.0}, {Vector2d(1, 1), -2.0, 0.0}}));
  const LinearConstraintSet empty(4, {});
  EXPECT_EQ(empty.size(), 0);
  EXPECT_EQ(empty.dof(), 4);
  EXPECT_EQ(empty.normals().rows(), 0);
  EXPECT_EQ(empty.normals().cols(), 4);
}

TEST(LinearConstraintSetValidation, RejectsNonPositiveDof) {
  const std::string message = constructionError(0, {});
  EXPECT_NE(message.find("expected dof >= 1"), std::string::npos) << message;
  EXPECT_NE(message.find("got 0"), std::string::npos) << message;
}

TEST(LinearConstraintSetValidation, RejectsWrongSizeOfW) {
  const std::string message = constructionError(3, {kValid, {Vector2d(1, 1), 0.0, 0.0}});
  EXPECT_NE(message.find("constraint 2: w: expected 3 values (one per joint), got 2"),
            std::string::npos)
      << message;
}

TEST(LinearConstraintSetValidation, RejectsZeroW) {
  const std::string message = constructionError(3, {kValid, kValid, {Vector3d::Zero(), -1.0, 0.0}});
  EXPECT_NE(message.find("constraint 3: w is the zero vector"), std::string::npos) << message;
}

TEST(LinearConstraintSetValidation, RejectsWWhoseNormUnderflows) {
  const std::string message = constructionError(2, {{Vector2d(1e-200, 0.0), 0.0, 0.0}});
  EXPECT_NE(message.find("constraint 1: ||w||"), std::string::npos) << message;
  EXPECT_NE(message.find("rescale"), std::string::npos) << message;
}

TEST(LinearConstraintSetValidation, RejectsNanInW) {
  const std::string message = constructionError(3, {{Vector3d(1, kNan, 0), 0.0, 0.0}});
  EXPECT_NE(message.find("constraint 1: w[2] = nan; expected finite values"), std::string::npos)
      << message;
}

TEST(LinearConstraintSetValidation, RejectsInfInW) {
  const std::string message = constructionError(3, {kValid, {Vector3d(0, 0, -kInf), 0.0, 0.0}});
  EXPECT_NE(message.find("constraint 2: w[3] = -inf"), std::string::npos) << message;
}

TEST(LinearConstraintSetValidation, RejectsNonFiniteB) {
  EXPECT_NE(constructionError(3, {{Vector3d(1, 0, 0), kNan, 0.0}})
                .find("constraint 1: b = nan; expected a finite value"),
            std::string::npos);
  EXPECT_NE(
      constructionError(3, {kValid, {Vector3d(1, 0, 0), kInf, 0.0}}).find("constraint 2: b = inf"),
      std::string::npos);
}

TEST(LinearConstraintSetValidation, RejectsNegativeTolerance) {
  const std::string message = constructionError(3, {kValid, {Vector3d(1, 0, 0), -1.0, -0.1}});
  EXPECT_NE(message.find("constraint 2: tolerance = -0.1; expected a finite value >= 0"),
            std::string::npos)
      << message;
}

TEST(LinearConstraintSetValidation, RejectsNonFiniteTolerance) {
  EXPECT_NE(
      constructionError(3, {{Vector3d(1, 0, 0), -1.0, kNan}}).find("constraint 1: tolerance = nan"),
      std::string::npos);
  EXPECT_NE(
      constructionError(3, {{Vector3d(1, 0, 0), -1.0, kInf}}).find("constraint 1: tolerance = inf"),
      std::string::npos);
}

TEST(LinearConstraintSetEmptySet, NamesExactlyTheTwoConflictingConstraints) {
  // q1 <= 0 (index 1) and q1 >= 1 (index 3) conflict; 0, 2 and 4 are unrelated but 0 is
  // violated at the origin (so it is active when the conflict is found) and 2 involves q1.
  const std::string message = constructionError(3, {
                                                       {Vector3d(0, -1, 0), 1.0, 0.0},  // q2 >= 1
                                                       {Vector3d(1, 0, 0), 0.0, 0.0},   // q1 <= 0
                                                       {Vector3d(1, 1, 0), -10.0, 0.0},
                                                       {Vector3d(-1, 0, 0), 1.0, 0.0},  // q1 >= 1
                                                       {Vector3d(0, 0, 1), -5.0, 0.0},
                                                   });
  EXPECT_EQ(namedConflict(message), "2 and 4") << message;
  EXPECT_NE(message.find("safe set S is empty"), std::string::npos) << message;
  EXPECT_NE(message.find("already conflict"), std::string::npos) << message;  // hard set too
}

TEST(LinearConstraintSetEmptySet, NamesAllThreeSidesOfAnEmptyTriangle) {
  // q1 >= 1 (1), q2 >= 1 (3), q1 + q2 <= 1 (4): no point; 0 and 2 concern q3 only.
  const std::string message = constructionError(3, {
                                                       {Vector3d(0, 0, 1), -2.0, 0.0},
                                                       {Vector3d(-1, 0, 0), 1.0, 0.0},
                                                       {Vector3d(0, 0, -1), -2.0, 0.0},
                                                       {Vector3d(0, -1, 0), 1.0, 0.0},
                                                       {Vector3d(1, 1, 0), -1.0, 0.0},
                                                   });
  EXPECT_EQ(namedConflict(message), "2, 4 and 5") << message;
}

TEST(LinearConstraintSetEmptySet, BlamesTheTolerancesWhenOnlyTheTightenedSetIsEmpty) {
  // Hard: 0 <= q1 <= 1 (nonempty). Tightened by 0.6 on both sides: 0.6 <= q1 <= 0.4, empty.
  const std::string message = constructionError(
      2, {{Vector2d(1, 0), -1.0, 0.6}, {Vector2d(0, 1), -1.0, 0.0}, {Vector2d(-1, 0), 0.0, 0.6}});
  EXPECT_EQ(namedConflict(message), "1 and 3") << message;
  EXPECT_NE(message.find("reduce the tolerances"), std::string::npos) << message;
  // With smaller tolerances the same constraints are accepted.
  EXPECT_NO_THROW(LinearConstraintSet(
      2, {{Vector2d(1, 0), -1.0, 0.4}, {Vector2d(0, 1), -1.0, 0.0}, {Vector2d(-1, 0), 0.0, 0.4}}));
}

TEST(LinearConstraintSetEmptySet, RejectsTheScaledOppositeOfAConstraint) {
  // 2 q1 + 2 q2 <= -2 and -(q1 + q2) <= 0: q1 + q2 <= -1 and >= 0.
  const std::string message =
      constructionError(2, {{Vector2d(2, 2), 2.0, 0.0}, {Vector2d(-1, -1), 0.0, 0.0}});
  EXPECT_EQ(namedConflict(message), "1 and 2") << message;
}

TEST(LinearConstraintSetValues, HardAndTightenedValues) {
  const LinearConstraintSet set(3, {{Vector3d(1, 1, 1), -3.0, 0.1},
                                    {Vector3d(-1, -1, -1), -3.0, 0.1},
                                    {Vector3d(0, 2, 0), 1.0, 0.0}});
  const Vector q = Vector3d(1.0, 2.0, 0.5);  // sum 3.5
  Vector phi(3), s(3);
  set.hardValues(q, phi);
  set.tightenedValues(q, s);
  EXPECT_DOUBLE_EQ(phi(0), 0.5);
  EXPECT_DOUBLE_EQ(phi(1), -6.5);
  EXPECT_DOUBLE_EQ(phi(2), 5.0);
  EXPECT_DOUBLE_EQ(s(0), 0.6);
  EXPECT_DOUBLE_EQ(s(1), -6.4);
  EXPECT_DOUBLE_EQ(s(2), 5.0);
  EXPECT_EQ(set.normals().row(1), Eigen::RowVector3d(-1, -1, -1));
  EXPECT_EQ(set.constraints().size(), 3u);
  EXPECT_EQ(set.tightenedOffsets()(0), -2.9);
  EXPECT_EQ(set.hardOffsets()(0), -3.0);
}

TEST(LinearConstraintSetValues, CopiesAreIndependentAndValid) {
  const LinearConstraintSet original(3, {kValid});
  // NOLINTNEXTLINE(performance-unnecessary-copy-initialization): the copy is under test
  LinearConstraintSet copy = original;  // the simulator copies sets
  EXPECT_EQ(copy.size(), 1);
  EXPECT_EQ(copy.normals(), original.normals());
}

}  // namespace
}  // namespace safetwist::safety
