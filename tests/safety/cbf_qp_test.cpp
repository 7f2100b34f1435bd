// The QP of the CBF filter, min ||x - x_t||^2 s.t. G x <= g, solved by PolyhedralProjector
// with its rows replaced in place (CbfQp, as the filter uses it): the KKT conditions and
// NLopt's SLSQP on random feasible problems, the in-place row replacement itself (sizes,
// non-finite entries, zero rows), and the infeasible case through the relaxed QP (5).

#include "safetwist/safety/cbf_qp.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "safetwist/common/error.hpp"
#include "safetwist/safety/polyhedral_projector.hpp"

#include "safety/safety_test_support.hpp"
#include "safety/slsqp_qp.hpp"
#include "support/random.hpp"

namespace safetwist::safety {
namespace {

using safetwist::testing::uniform;

struct QpProblem {
  Matrix G;       // r x n
  Vector g;       // r
  Vector target;  // n
};

// Feasible by construction: G x0 <= g with ~40% of the rows tight at x0. With `degenerate`,
// rows are also duplicates, scaled duplicates, negated (slabs) and combinations of earlier
// ones; row norms vary over e^{-2}..e^{2}, and the problem is scaled by `scale`.
QpProblem makeFeasibleProblem(std::mt19937& rng, int n, int r, bool degenerate, double scale) {
  QpProblem p{Matrix(r, n), Vector(r), Vector(n)};
  const Vector x0 = scale * testing::standardNormal(rng, n);
  for (int i = 0; i < r; ++i) {
    const double kind = uniform(rng, 0.0, 1.0);
    const int k = i > 0 ? std::uniform_int_distribution<int>(0, i - 1)(rng) : 0;
    if (degenerate && i > 0 && kind < 0.1) {
      p.G.row(i) = p.G.row(k);
    } else if (degenerate && i > 0 && kind < 0.2) {
      p.G.row(i) = std::exp(uniform(rng, -2.0, 2.0)) * p.G.row(k);
    } else if (degenerate && i > 0 && kind < 0.3) {
      p.G.row(i) = -p.G.row(k);
    } else if (degenerate && i > 1 && kind < 0.4) {
      const int l = std::uniform_int_distribution<int>(0, i - 1)(rng);
      p.G.row(i) = uniform(rng, 0.2, 2.0) * p.G.row(k) + uniform(rng, 0.2, 2.0) * p.G.row(l);
    } else {
      p.G.row(i) = std::exp(uniform(rng, -2.0, 2.0)) * testing::standardNormal(rng, n).transpose();
    }
    const bool tight = uniform(rng, 0.0, 1.0) < 0.4;
    const double margin = tight ? 0.0 : scale * uniform(rng, 0.0, 1.0) * p.G.row(i).norm();
    p.g(i) = p.G.row(i).dot(x0) + margin;
  }
  p.target = x0 + scale * uniform(rng, 0.0, 4.0) * testing::standardNormal(rng, n);
  return p;
}

// max over the KKT conditions of (4) (of (5) with slack s), each relative to the rounding
// scale of the quantity it checks, so that the bounds hold whatever the problem's scale:
//   stationarity  ||x - x_t + G^T lambda||_inf / (||x_t|| + ||x|| + || |G|^T lambda ||)
//   primal        max_i (G_i x - s_i - g_i) / (|G_i| |x| + |g_i| + s_i)
//   dual          max_i -lambda_i / ||lambda||_inf
//   complementary max_i |lambda_i (G_i x - s_i - g_i)| / (||lambda||_inf (|G_i||x| + |g_i| + s_i))
struct KktResiduals {
  double stationarity = 0, primal = 0, dual = 0, complementarity = 0;
};
KktResiduals kktResiduals(const QpProblem& p, const Vector& x, const Vector& lambda,
                          const Vector& slack = Vector()) {
  KktResiduals res;
  const Vector s = slack.size() ? slack : Vector::Zero(p.g.size());
  constexpr double kTiny = std::numeric_limits<double>::min();
  res.stationarity =
      (x - p.target + p.G.transpose() * lambda).lpNorm<Eigen::Infinity>() /
      (p.target.norm() + x.norm() + (p.G.cwiseAbs().transpose() * lambda).norm() + kTiny);
  const double lambda_scale = (lambda.size() ? lambda.lpNorm<Eigen::Infinity>() : 0.0) + kTiny;
  for (int i = 0; i < p.g.size(); ++i) {
    const double row_scale = p.G.row(i).cwiseAbs().dot(x.cwiseAbs()) + std::abs(p.g(i)) + s(i);
    const double value = p.G.row(i).dot(x) - s(i) - p.g(i);
    res.primal = std::max(res.primal, value / row_scale);
    res.dual = std::max(res.dual, -lambda(i) / lambda_scale);
    res.complementarity =
        std::max(res.complementarity, std::abs(lambda(i) * value) / (lambda_scale * row_scale));
  }
  return res;
}

TEST(CbfQpRandom, KktConditionsHoldOnRandomFeasibleProblems) {
  std::mt19937 rng(31337);
  int solves = 0, constrained = 0;
  KktResiduals worst;
  for (int n = 1; n <= 7; ++n) {
    for (int r = 1; r <= 14; ++r) {
      CbfQp qp(n, r, 1e6);  // one instance: its rows are replaced in place at every solve
      for (int trial = 0; trial < 12; ++trial) {
        const double scale = std::pow(10.0, uniform(rng, -3.0, 3.0));
        const QpProblem p = makeFeasibleProblem(rng, n, r, /*degenerate=*/true, scale);
        ASSERT_EQ(qp.solve(p.G, p.g, p.target), Status::kOk) << "n=" << n << " r=" << r;
        ASSERT_FALSE(qp.relaxed());
        const Vector& x = qp.solution();
        ASSERT_TRUE(x.allFinite());
        const KktResiduals res = kktResiduals(p, x, qp.multipliers());
        // README: "meets the KKT conditions to 1e-14 relative" (below 1.5e-14).
        EXPECT_LE(res.stationarity, 1.5e-14) << "n=" << n << " r=" << r << " trial " << trial;
        EXPECT_LE(res.primal, 1.5e-14) << "n=" << n << " r=" << r << " trial " << trial;
        EXPECT_LE(res.dual, 0.0);
        EXPECT_LE(res.complementarity, 1.5e-14) << "n=" << n << " r=" << r << " trial " << trial;
        worst.stationarity = std::max(worst.stationarity, res.stationarity);
        worst.primal = std::max(worst.primal, res.primal);
        worst.complementarity = std::max(worst.complementarity, res.complementarity);
        if ((p.G * p.target - p.g).maxCoeff() <= 0.0) {
          EXPECT_EQ(x, p.target);  // feasible target: unchanged bit for bit
        } else {
          ++constrained;
          EXPECT_GT(qp.activeCount(), 0);
        }
        ++solves;
      }
    }
  }
  EXPECT_GT(constrained, solves / 2);
  // The deterministic worst case is the README's figure, 1e-14 at its precision: the
  // primal residual (measured 1.2e-14; stationarity 1.1e-16, complementarity 6.8e-15).
  const double worst_kkt = std::max({worst.stationarity, worst.primal, worst.complementarity});
  EXPECT_GE(worst_kkt, 0.5e-14);
  EXPECT_LE(worst_kkt, 1.5e-14);
  std::printf(
      "[ info ] %d solves; worst relative stationarity %.2g, primal %.2g, "
      "complementarity %.2g\n",
      solves, worst.stationarity, worst.primal, worst.complementarity);
}

TEST(CbfQpRandom, AgreesWithNloptSlsqp) {
  // Generic rows (SLSQP is not meant for degenerate constraint sets), same instance reused.
  std::mt19937 rng(4711);
  int compared = 0;
  double worst = 0.0;
  for (int n = 1; n <= 7; ++n) {
    for (int r = 1; r <= 14; ++r) {
      CbfQp qp(n, r, 1e6);
      testing::SlsqpQp slsqp(n, r, /*xtol_rel=*/1e-13, /*constraint_tolerance=*/1e-12);
      for (int trial = 0; trial < 4; ++trial) {
        const QpProblem p = makeFeasibleProblem(rng, n, r, /*degenerate=*/false, 1.0);
        ASSERT_EQ(qp.solve(p.G, p.g, p.target), Status::kOk);
        ASSERT_GT(slsqp.solve(p.G, p.g, p.target), 0) << "SLSQP failed: n=" << n << " r=" << r;
        const Vector reference = slsqp.solution();
        const double difference = (qp.solution() - reference).norm() / (1.0 + reference.norm());
        // README: "agrees with NLopt's SLSQP to 3e-13" (below 3.5e-13).
        EXPECT_LE(difference, 3.5e-13) << "n=" << n << " r=" << r << " trial " << trial;
        // The projector's objective is never worse than SLSQP's (both feasible to rounding).
        EXPECT_LE((qp.solution() - p.target).norm(),
                  (reference - p.target).norm() * (1.0 + 1e-9) + 1e-12);
        worst = std::max(worst, difference);
        ++compared;
      }
    }
  }
  // The deterministic worst case is the README's figure at its precision (measured 3.4e-13
  // with Debian 12's NLopt 2.7.1).
  EXPECT_GE(worst, 2.5e-13);
  EXPECT_LE(worst, 3.5e-13);
  std::printf("[ info ] %d problems; worst relative difference to SLSQP %.2g\n", compared, worst);
}

TEST(PolyhedralProjectorSetConstraints, RejectsWrongSizesAndNonFiniteEntriesAndKeepsRows) {
  PolyhedralProjector projector(Matrix::Identity(2, 2), Vector::Constant(2, -1.0));  // x <= 1
  const Vector target = Eigen::Vector2d(3.0, -4.0);
  ASSERT_EQ(projector.solve(target), Status::kOk);
  const Vector before = projector.solution();
  EXPECT_EQ(before, Eigen::Vector2d(1.0, -4.0));

  EXPECT_EQ(projector.setConstraints(Matrix::Identity(3, 2), Vector::Zero(3)),
            Status::kSizeMismatch);
  EXPECT_EQ(projector.setConstraints(Matrix::Identity(2, 3), Vector::Zero(2)),
            Status::kSizeMismatch);
  EXPECT_EQ(projector.setConstraints(Matrix::Identity(2, 2), Vector::Zero(3)),
            Status::kSizeMismatch);
  Matrix bad = Matrix::Identity(2, 2);
  bad(1, 0) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(projector.setConstraints(bad, Vector::Zero(2)), Status::kNonFiniteInput);
  bad(1, 0) = 1e300;  // finite entries, but ||w_1|| overflows
  bad(1, 1) = 1e300;
  EXPECT_EQ(projector.setConstraints(bad, Vector::Zero(2)), Status::kNonFiniteInput);
  EXPECT_EQ(projector.setConstraints(Matrix::Identity(2, 2),
                                     Vector::Constant(2, std::numeric_limits<double>::infinity())),
            Status::kNonFiniteInput);
  // Nothing was changed by the rejected calls.
  ASSERT_EQ(projector.solve(target), Status::kOk);
  EXPECT_EQ(projector.solution(), before);

  // A real replacement: x1 + x2 <= 0 twice (duplicate): projection of (3, -4) is itself;
  // of (3, 1): (1, -1).
  Matrix rows(2, 2);
  rows << 1, 1, 1, 1;
  ASSERT_EQ(projector.setConstraints(rows, Vector::Zero(2)), Status::kOk);
  ASSERT_EQ(projector.solve(target), Status::kOk);
  EXPECT_EQ(projector.solution(), target);
  ASSERT_EQ(projector.solve(Eigen::Vector2d(3.0, 1.0)), Status::kOk);
  EXPECT_NEAR(projector.solution()(0), 1.0, 1e-15);
  EXPECT_NEAR(projector.solution()(1), -1.0, 1e-15);
}

TEST(PolyhedralProjectorSetConstraints, ZeroRowsAreSatisfiedOrInfeasibleWithoutNaN) {
  PolyhedralProjector projector(Matrix::Identity(2, 2), Vector::Zero(2));
  Matrix rows = Matrix::Zero(2, 2);
  rows(1, 0) = 1.0;  // row 0: 0^T x + c_0 <= 0; row 1: x1 <= 1
  Vector offsets(2);
  offsets << 0.0, -1.0;  // c_0 = 0: satisfied everywhere
  ASSERT_EQ(projector.setConstraints(rows, offsets), Status::kOk);
  ASSERT_EQ(projector.solve(Eigen::Vector2d(5.0, 7.0)), Status::kOk);
  EXPECT_EQ(projector.solution(), Eigen::Vector2d(1.0, 7.0));
  EXPECT_EQ(projector.multiplier(0), 0.0);
  EXPECT_EQ(projector.multiplier(1), 4.0);
  ASSERT_EQ(projector.tightCount(), 1);  // the zero row is on no face
  EXPECT_EQ(projector.tightIndices()[0], 1);

  offsets(0) = 1e-300;  // 0 <= -1e-300: no point satisfies it
  ASSERT_EQ(projector.setConstraints(rows, offsets), Status::kOk);
  ASSERT_EQ(projector.solve(Eigen::Vector2d(5.0, 7.0)), Status::kInfeasible);
  EXPECT_EQ(projector.solution(), Eigen::Vector2d(5.0, 7.0));
  ASSERT_EQ(projector.conflictingConstraints().size(), 1u);
  EXPECT_EQ(projector.conflictingConstraints()[0], 0);
  EXPECT_EQ(projector.conflictWeights()[0], 1.0);
  EXPECT_TRUE(projector.multipliers().allFinite());
}

// Relaxed QP (5) by hand: x <= -1 and x >= 1 (G = [1; -1], g = [-1; -1]), x_t = 0. By
// symmetry x = 0; then s = max(0, G x - g) = (1, 1) and lambda = rho s = (rho, rho), so
// x - x_t + G^T lambda = rho - rho = 0.
TEST(CbfQpInfeasible, RelaxedSolutionOfConflictingPairByHand) {
  const double rho = 100.0;
  CbfQp qp(1, 2, rho);
  Matrix G(2, 1);
  G << 1.0, -1.0;
  const Vector g = Eigen::Vector2d(-1.0, -1.0);
  ASSERT_EQ(qp.solve(G, g, Vector::Zero(1)), Status::kInfeasible);
  EXPECT_TRUE(qp.relaxed());
  EXPECT_NEAR(qp.solution()(0), 0.0, 1e-14);
  EXPECT_NEAR(qp.relaxation()(0), 1.0, 1e-14);
  EXPECT_NEAR(qp.relaxation()(1), 1.0, 1e-14);
  EXPECT_NEAR(qp.multipliers()(0), rho, 1e-10);
  EXPECT_NEAR(qp.multipliers()(1), rho, 1e-10);
  // The certificate of (4): 1 * row 0 + 1 * row 1 has G-part 0 and g-part -2 < 0.
  EXPECT_EQ(qp.projector().conflictingConstraints().size(), 2u);

  // An off-centre target: x_t = 3. Stationarity x - 3 + rho (s0 - s1) = 0 with
  // s0 = x + 1, s1 = 1 - x (both rows violated): x (1 + 2 rho) = 3, x = 3 / 201.
  ASSERT_EQ(qp.solve(G, g, Vector::Constant(1, 3.0)), Status::kInfeasible);
  EXPECT_NEAR(qp.solution()(0), 3.0 / (1.0 + 2.0 * rho), 1e-14);
  EXPECT_NEAR(qp.relaxation()(0), 1.0 + 3.0 / 201.0, 1e-13);
  EXPECT_NEAR(qp.relaxation()(1), 1.0 - 3.0 / 201.0, 1e-13);
}

TEST(CbfQpInfeasible, RelaxedKktOnRandomConflictingProblems) {
  std::mt19937 rng(2718);
  for (int n = 1; n <= 7; ++n) {
    for (int r = 2; r <= 14; ++r) {
      const double rho = std::pow(10.0, uniform(rng, 0.0, 6.0));
      CbfQp qp(n, r, rho);
      for (int trial = 0; trial < 4; ++trial) {
        QpProblem p = makeFeasibleProblem(rng, n, r, /*degenerate=*/true, 1.0);
        // Make rows 0 and 1 a conflicting pair: G_1 = -a G_0, g_1 < -a g_0.
        const double a = std::exp(uniform(rng, -1.0, 1.0));
        p.G.row(1) = -a * p.G.row(0);
        p.g(1) = -a * p.g(0) - uniform(rng, 0.1, 2.0) * a * p.G.row(0).norm();
        ASSERT_EQ(qp.solve(p.G, p.g, p.target), Status::kInfeasible) << "n=" << n << " r=" << r;
        ASSERT_TRUE(qp.relaxed());
        const Vector& x = qp.solution();
        const Vector& s = qp.relaxation();
        const Vector& lambda = qp.multipliers();
        ASSERT_TRUE(x.allFinite() && s.allFinite() && lambda.allFinite());
        // KKT of (5): stationarity in x and s, lambda >= 0, G x - s <= g, complementarity.
        const KktResiduals res = kktResiduals(p, x, lambda, s);
        EXPECT_LE(res.stationarity, 1e-11) << "n=" << n << " r=" << r;
        EXPECT_LE(res.primal, 1e-12);
        EXPECT_LE(res.dual, 0.0);
        EXPECT_LE(res.complementarity, 1e-10);
        EXPECT_LE((rho * s - lambda).lpNorm<Eigen::Infinity>(),
                  1e-10 * (1.0 + lambda.lpNorm<Eigen::Infinity>()));
        EXPECT_GE(s.minCoeff(), 0.0);
        EXPECT_GT(s(0) + s(1), 0.0);  // the conflict costs some relaxation
      }
    }
  }
}

TEST(CbfQpErrors, ConstructorAndInputChecks) {
  EXPECT_THROW(CbfQp(0, 1, 1.0), ConfigError);
  EXPECT_THROW(CbfQp(2, -1, 1.0), ConfigError);
  try {
    static_cast<void>(CbfQp(2, 1, 0.0));
    ADD_FAILURE() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("safety.relaxation_weight"), std::string::npos);
  }
  CbfQp qp(2, 1, 1.0);
  const Matrix G = Matrix::Ones(1, 2);
  EXPECT_EQ(qp.solve(Matrix::Ones(2, 2), Vector::Zero(1), Vector::Zero(2)), Status::kSizeMismatch);
  EXPECT_EQ(qp.solve(G, Vector::Zero(1), Vector::Zero(3)), Status::kSizeMismatch);
  EXPECT_EQ(qp.solve(G, Vector::Constant(1, NAN), Vector::Zero(2)), Status::kNonFiniteInput);
  EXPECT_EQ(qp.solve(G, Vector::Zero(1), Vector::Constant(2, INFINITY)), Status::kNonFiniteInput);
  EXPECT_TRUE(qp.solution().allFinite());
  // r = 0: the unconstrained minimum.
  CbfQp empty(3, 0, 1.0);
  const Vector target = Eigen::Vector3d(1, 2, 3);
  ASSERT_EQ(empty.solve(Matrix(0, 3), Vector(0), target), Status::kOk);
  EXPECT_EQ(empty.solution(), target);
}

}  // namespace
}  // namespace safetwist::safety
