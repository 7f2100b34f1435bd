// The projection of ReferenceShaper on random constraint sets (n = 2..7, r = 1..12) with
// duplicates, scaled duplicates, dependent rows, opposite pairs and corners where many
// constraints meet: feasibility, the KKT conditions, agreement with a brute-force projection
// over all active subsets, and q_r == q_d inside S.

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <ostream>
#include <random>
#include <vector>

#include <Eigen/LU>
#include <Eigen/SVD>
#include <gtest/gtest.h>

#include "safetwist/safety/polyhedral_projector.hpp"
#include "safetwist/safety/reference_shaper.hpp"

#include "support/random.hpp"

namespace safetwist {
// Readable Status values in gtest failure messages.
inline void PrintTo(Status status, std::ostream* os) { *os << toString(status); }
}  // namespace safetwist

namespace safetwist::safety {
namespace {

using safetwist::testing::uniform;

struct RandomProblem {
  std::vector<LinearConstraint> constraints;
  Vector feasible_point;        // q0, feasible by construction
  std::vector<int> through_q0;  // constraints with s_i(q0) = 0
};

Vector randomNormal(std::mt19937& rng, int n) {
  return testing::standardNormal(rng, n) *
         std::exp(testing::uniform(rng, -1.0, 1.0));  // norms between ~0.4 and ~2.7 times sqrt(n)
}

// Every constraint holds at q0; ~40% pass through q0 (margin 0), which makes corners where
// several (often dependent) constraints are active at once.
RandomProblem makeProblem(std::mt19937& rng, int n, int r) {
  RandomProblem problem;
  problem.feasible_point = Vector(n);
  for (int j = 0; j < n; ++j) problem.feasible_point(j) = uniform(rng, -1.0, 1.0);
  const Vector& q0 = problem.feasible_point;
  for (int i = 0; i < r; ++i) {
    const double kind = uniform(rng, 0.0, 1.0);
    const auto& previous = problem.constraints;
    LinearConstraint c;
    bool through = false;
    if (i > 0 && kind < 0.12) {  // exact duplicate
      const int k = std::uniform_int_distribution<int>(0, i - 1)(rng);
      c = previous[k];
      through = std::find(problem.through_q0.begin(), problem.through_q0.end(), k) !=
                problem.through_q0.end();
    } else if (i > 0 && kind < 0.24) {  // scaled duplicate: same half-spaces Phi and S
      const int k = std::uniform_int_distribution<int>(0, i - 1)(rng);
      const double alpha = std::exp(uniform(rng, -2.0, 2.0));
      c = {alpha * previous[k].w, alpha * previous[k].b, alpha * previous[k].tolerance};
      through = std::find(problem.through_q0.begin(), problem.through_q0.end(), k) !=
                problem.through_q0.end();
    } else {
      if (i > 1 && kind < 0.42) {  // linear combination of two earlier normals
        const int k1 = std::uniform_int_distribution<int>(0, i - 1)(rng);
        const int k2 = std::uniform_int_distribution<int>(0, i - 1)(rng);
        c.w = uniform(rng, -2.0, 2.0) * previous[k1].w + uniform(rng, -2.0, 2.0) * previous[k2].w;
        if (c.w.norm() < 1e-3) c.w = randomNormal(rng, n);
      } else if (i > 0 && kind < 0.52) {  // opposite of an earlier one: a slab
        const int k = std::uniform_int_distribution<int>(0, i - 1)(rng);
        c.w = -previous[k].w;
      } else {
        c.w = randomNormal(rng, n);
      }
      c.tolerance = uniform(rng, 0.0, 0.2);
      through = uniform(rng, 0.0, 1.0) < 0.4;
      const double margin = through ? 0.0 : uniform(rng, 0.0, 1.0);
      c.b = -c.w.dot(q0) - c.tolerance - margin;
    }
    if (through) problem.through_q0.push_back(i);
    problem.constraints.push_back(c);
  }
  return problem;
}

// Brute force: the projection is the projection onto the affine hull of some subset of
// constraints with independent normals (at most n of them); try them all, keep the closest
// feasible candidate.
Vector bruteForceProjection(const LinearConstraintSet& set, const Vector& qd) {
  const int n = set.dof(), r = set.size();
  const Matrix& W = set.normals();
  const Vector& c = set.tightenedOffsets();
  Vector best = qd;
  double best_distance = std::numeric_limits<double>::infinity();
  for (unsigned mask = 0; mask < (1u << r); ++mask) {
    const int k = __builtin_popcount(mask);
    if (k > n) continue;
    Matrix Ws(k, n);
    Vector cs(k);
    for (int i = 0, row = 0; i < r; ++i) {
      if (mask & (1u << i)) {
        Ws.row(row) = W.row(i);
        cs(row) = c(i);
        ++row;
      }
    }
    Vector candidate = qd;
    if (k > 0) {
      const Matrix gram = Ws * Ws.transpose();
      Eigen::FullPivLU<Matrix> lu(gram);
      lu.setThreshold(1e-10);
      if (lu.rank() < k) continue;  // dependent: another subset gives the same point
      candidate = qd - Ws.transpose() * lu.solve(Ws * qd + cs);
    }
    const Vector s = W * candidate + c;
    if (r > 0 && s.maxCoeff() > 1e-9) continue;
    const double distance = (candidate - qd).norm();
    if (distance < best_distance) {
      best_distance = distance;
      best = candidate;
    }
  }
  return best;
}

TEST(ProjectionRandom, FeasibleKktAndClosestOnRandomSets) {
  std::mt19937 rng(20240611);
  int solves = 0, brute_force_checks = 0, corner_checks = 0, inside_checks = 0;
  int most_iterations = 0, max_active = 0;
  for (int n = 2; n <= 7; ++n) {
    for (int r = 1; r <= 12; ++r) {
      for (int trial = 0; trial < 4; ++trial) {
        const RandomProblem problem = makeProblem(rng, n, r);
        const LinearConstraintSet set(n, problem.constraints);
        ReferenceShaper shaper(set);
        const Matrix& W = set.normals();
        const Vector& c = set.tightenedOffsets();
        for (int sample = 0; sample < 8; ++sample) {
          Vector qd(n);
          bool expect_q0 = false;
          if (sample == 0 && !problem.through_q0.empty()) {
            // q_d = q0 + a positive combination of normals of constraints through q0: q0 is
            // then the projection (KKT holds at q0).
            qd = problem.feasible_point;
            for (int i : problem.through_q0) qd += uniform(rng, 0.1, 2.0) * W.row(i).transpose();
            expect_q0 = true;
          } else {
            for (int j = 0; j < n; ++j) qd(j) = uniform(rng, -1.0, 1.0);
            qd = problem.feasible_point + uniform(rng, 0.0, 5.0) * qd;
          }
          Vector qr(n);
          ASSERT_EQ(shaper.project(qd, qr), Status::kOk) << "n=" << n << " r=" << r;
          ++solves;
          most_iterations = std::max(most_iterations, shaper.iterations());
          max_active = std::max(max_active, shaper.activeCount());
          ASSERT_TRUE(qr.allFinite());
          EXPECT_LE(shaper.projector().workingSetSize(), n);
          for (int i : shaper.projector().workingSet()) {
            EXPECT_NE(std::find(shaper.activeIndices().begin(), shaper.activeIndices().end(), i),
                      shaper.activeIndices().end());  // working set within the tight set
          }

          // KKT: feasibility, lambda >= 0, complementarity, stationarity.
          const Vector s = W * qr + c;
          Vector residual = qd - qr;
          for (int i = 0; i < r; ++i) {
            const double lambda = shaper.multiplier(i);
            EXPECT_LE(s(i), 1e-9) << "constraint " << i;
            EXPECT_GE(lambda, 0.0);
            EXPECT_LE(std::abs(lambda * s(i)), 1e-9) << "constraint " << i;
            residual -= lambda * W.row(i).transpose();
          }
          EXPECT_LE(residual.lpNorm<Eigen::Infinity>(), 1e-9 * (1.0 + qd.norm()));

          if (r > 0 && (W * qd + c).maxCoeff() <= 0.0) {
            EXPECT_EQ(qr, qd);  // inside: unchanged bit for bit
            ++inside_checks;
          }
          if (expect_q0) {
            EXPECT_LE((qr - problem.feasible_point).norm(), 1e-9);
            ++corner_checks;
          }
          if (r <= 10 && n <= 5) {
            const Vector brute = bruteForceProjection(set, qd);
            EXPECT_LE((qr - qd).norm(), (brute - qd).norm() + 1e-9);
            EXPECT_LE((qr - brute).norm(), 1e-6) << "n=" << n << " r=" << r;
            ++brute_force_checks;
          }
        }
      }
    }
  }
  EXPECT_GT(brute_force_checks, 500);
  EXPECT_GT(corner_checks, 100);
  EXPECT_GT(inside_checks, 20);
  EXPECT_GE(max_active, 5);  // corners with many active constraints did occur
  RecordProperty("solves", solves);
  RecordProperty("most_iterations", most_iterations);
  std::printf(
      "[ info ] %d solves, %d brute-force checks, %d corner checks, %d inside; "
      "most iterations %d, largest active set %d\n",
      solves, brute_force_checks, corner_checks, inside_checks, most_iterations, max_active);
}

TEST(ProjectionRandom, DerivativeProjectorIsTheTangentProjectorOfTheActiveSet) {
  // eq. (32): P = I - W_A^+ W_A for A = the constraints tight at q_r (computed here by an SVD
  // of W_A, which may be rank deficient), and q_r = P q_d - W_B^T (W_B W_B^T)^-1 beta_B for
  // the solver's independent working set B.
  std::mt19937 rng(7);
  int checked = 0, degenerate = 0;
  for (int n = 2; n <= 7; ++n) {
    for (int trial = 0; trial < 30; ++trial) {
      const RandomProblem problem = makeProblem(rng, n, 2 * n);
      const LinearConstraintSet set(n, problem.constraints);
      ReferenceShaper shaper(set);
      Vector qd(n), v(n), qr(n), qr_dot(n), qr_ddot(n);
      for (int j = 0; j < n; ++j) {
        qd(j) = problem.feasible_point(j) + uniform(rng, -4.0, 4.0);
        v(j) = uniform(rng, -1.0, 1.0);
      }
      if (trial % 3 == 0 && !problem.through_q0.empty()) {  // land on the corner at q0
        qd = problem.feasible_point;
        for (int i : problem.through_q0)
          qd += uniform(rng, 0.1, 2.0) * set.normals().row(i).transpose();
      }
      ASSERT_EQ(shaper.shape(qd, v, v, qr, qr_dot, qr_ddot), Status::kOk);
      EXPECT_EQ(qr_dot, qr_ddot);
      const Vector s = set.normals() * qr + set.tightenedOffsets();

      // The active set is exactly the set of tight constraints.
      const auto active = shaper.activeIndices();
      for (int i = 0; i < set.size(); ++i) {
        const bool is_active = std::find(active.begin(), active.end(), i) != active.end();
        if (is_active) {
          EXPECT_GE(s(i), -1e-9) << i;
        } else if (shaper.activeCount() > 0) {
          EXPECT_LT(s(i), -1e-12) << i;
        }
      }

      const int k = shaper.activeCount();
      Matrix P = Matrix::Identity(n, n);
      if (k > 0) {
        Matrix Wa(k, n);
        for (int a = 0; a < k; ++a) Wa.row(a) = set.normals().row(active[a]);
        Eigen::JacobiSVD<Matrix> svd(Wa, Eigen::ComputeFullV);
        const double largest = svd.singularValues()(0);
        int rank = 0;
        for (int a = 0; a < svd.singularValues().size(); ++a) {
          rank += svd.singularValues()(a) > 1e-9 * largest;
        }
        P -= svd.matrixV().leftCols(rank) * svd.matrixV().leftCols(rank).transpose();
        EXPECT_EQ(rank, shaper.projector().tangentCodimension());
        if (k > rank) ++degenerate;
      }
      EXPECT_LE((P * v - qr_dot).norm(), 1e-9);

      const auto working = shaper.projector().workingSet();
      const int kb = static_cast<int>(working.size());
      if (kb > 0) {
        Matrix Wb(kb, n);
        Vector beta(kb);
        for (int a = 0; a < kb; ++a) {
          Wb.row(a) = set.normals().row(working[a]);
          beta(a) = set.tightenedOffsets()(working[a]);
        }
        const Matrix gram_inverse = (Wb * Wb.transpose()).inverse();
        const Matrix Pb = Matrix::Identity(n, n) - Wb.transpose() * gram_inverse * Wb;
        const Vector eq32 = Pb * qd - Wb.transpose() * gram_inverse * beta;
        EXPECT_LE((eq32 - qr).norm(), 1e-8);
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 100);
  EXPECT_GT(degenerate, 10);  // corners with redundant tight constraints were exercised
}

TEST(ProjectionRandom, SafeSetThatIsASinglePointIsAcceptedAndFound) {
  // w_1^T q + c_1 <= 0, w_2^T q + c_2 <= 0 and -(w_1 + w_2)^T q - (c_1 + c_2) <= 0 through one
  // point q0 of R^2: S = {q0}. The third row is the reversed sum of the first two, so at q0
  // its value is pure rounding of that combination: neither the constructor nor the solver
  // may call the set empty.
  std::mt19937 rng(31);
  for (int trial = 0; trial < 300; ++trial) {
    const Eigen::Vector2d q0(uniform(rng, -2.0, 2.0), uniform(rng, -2.0, 2.0));
    // w_1 and w_2 nearly antiparallel: the third normal -(w_1 + w_2) is ~1e6 times shorter
    // than they are, so rounding in its value at q0 exceeds its own relative tolerance.
    const double spread = std::exp(uniform(rng, 0.0, 14.0));  // up to ~1e6
    const Eigen::Vector2d w1(spread, uniform(rng, 0.5, 2.0));
    const Eigen::Vector2d w2(-spread * (1.0 + uniform(rng, -1e-6, 1e-6)), uniform(rng, 0.5, 2.0));
    const double c1 = -w1.dot(q0), c2 = -w2.dot(q0);
    std::vector<LinearConstraint> constraints = {
        {w1, c1, 0.0}, {w2, c2, 0.0}, {-(w1 + w2), -(c1 + c2), 0.0}};
    std::unique_ptr<ReferenceShaper> shaper;
    ASSERT_NO_THROW(shaper = std::make_unique<ReferenceShaper>(LinearConstraintSet(2, constraints)))
        << "trial " << trial;
    Vector qr(2);
    for (int sample = 0; sample < 5; ++sample) {
      const Eigen::Vector2d qd(uniform(rng, -5.0, 5.0), uniform(rng, -5.0, 5.0));
      ASSERT_EQ(shaper->project(qd, qr), Status::kOk) << "trial " << trial;
      EXPECT_LE((qr - q0).norm(), 1e-9 * (1.0 + spread)) << "trial " << trial;
    }
  }
}

TEST(ProjectionRandom, NearlyParallelConstraintsStillSatisfyKkt) {
  // Rows that are perturbed copies of earlier rows (relative angle 1e-6..1e-4) make the
  // working set ill-conditioned (multipliers up to ~1e6); without the final refinement the
  // rounding of many steps leaves q_r visibly off the projection.
  std::mt19937 rng(5150);
  std::normal_distribution<double> normal(0.0, 1.0);
  double worst_stationarity = 0.0;
  for (int problem_index = 0; problem_index < 300; ++problem_index) {
    const int n = 3 + problem_index % 6;
    const int r = n + 2 + problem_index % 9;
    RandomProblem problem = makeProblem(rng, n, r);
    // Replace every third row by a near-copy of an earlier row through the same point q0.
    for (int i = 2; i < r; i += 3) {
      const int k = std::uniform_int_distribution<int>(0, i - 1)(rng);
      LinearConstraint& c = problem.constraints[i];
      c.w = problem.constraints[k].w;
      const double angle = std::exp(uniform(rng, std::log(1e-6), std::log(1e-4)));
      for (int j = 0; j < n; ++j) c.w(j) += angle * c.w.norm() * normal(rng);
      c.b = -c.w.dot(problem.feasible_point) - c.tolerance;
    }
    const LinearConstraintSet set(n, problem.constraints);
    ReferenceShaper shaper(set);
    const Matrix& W = set.normals();
    const Vector& c = set.tightenedOffsets();
    for (int sample = 0; sample < 10; ++sample) {
      Vector qd(n);
      for (int j = 0; j < n; ++j) qd(j) = problem.feasible_point(j) + 3.0 * normal(rng);
      Vector qr(n);
      ASSERT_EQ(shaper.project(qd, qr), Status::kOk);
      const Vector s = W * qr + c;
      Vector residual = qd - qr;
      double multiplier_scale = 0.0;
      for (int i = 0; i < r; ++i) {
        const double lambda = shaper.multiplier(i);
        EXPECT_LE(s(i), 1e-9);
        EXPECT_GE(lambda, 0.0);
        EXPECT_LE(std::abs(lambda * s(i)), 1e-9 * (1.0 + lambda * W.row(i).norm()));
        residual -= lambda * W.row(i).transpose();
        multiplier_scale += lambda * W.row(i).norm();
      }
      // Stationarity relative to the size of the terms that cancel in sum_i lambda_i w_i.
      const double stationarity = residual.norm() / (1.0 + qd.norm() + multiplier_scale);
      worst_stationarity = std::max(worst_stationarity, stationarity);
      EXPECT_LE(stationarity, 1e-12) << "problem " << problem_index;
    }
  }
  std::printf("[ info ] nearly parallel rows: worst relative stationarity %.3g\n",
              worst_stationarity);
}

TEST(ProjectionRandom, InfeasibilityCertificateIsAFarkasCertificate) {
  // Random empty sets: a feasible random set plus the reversal of a positive combination of
  // some of its constraints, shifted so that it cannot hold. PolyhedralProjector must return
  // kInfeasible with y >= 0, sum y_i w_i = 0, sum y_i c_i > 0.
  std::mt19937 rng(99);
  for (int n = 2; n <= 6; ++n) {
    for (int trial = 0; trial < 20; ++trial) {
      const int r = n + 2;
      Matrix W(r + 1, n);
      Vector c(r + 1);
      for (int i = 0; i < r; ++i) {
        W.row(i) = randomNormal(rng, n).transpose();
        c(i) = uniform(rng, -1.0, 0.0);  // the origin is feasible
      }
      // Row r = -(W_0 + W_1 + W_2), c_r chosen so that sum of rows 0,1,2,r gives c > 0.
      W.row(r) = -(W.row(0) + W.row(1) + W.row(2));
      c(r) = -(c(0) + c(1) + c(2)) + 0.5;
      PolyhedralProjector projector(W, c);
      Vector target(n);
      for (int j = 0; j < n; ++j) target(j) = uniform(rng, -3.0, 3.0);
      ASSERT_EQ(projector.solve(target), Status::kInfeasible);
      const auto indices = projector.conflictingConstraints();
      const auto weights = projector.conflictWeights();
      ASSERT_GE(indices.size(), 2u);
      Vector combination = Vector::Zero(n);
      double offset = 0.0;
      for (std::size_t k = 0; k < indices.size(); ++k) {
        EXPECT_GT(weights[k], 0.0);
        combination += weights[k] * W.row(indices[k]).transpose();
        offset += weights[k] * c(indices[k]);
      }
      EXPECT_LE(
          combination.norm(),
          1e-9 * (1.0 + Eigen::Map<const Eigen::VectorXd>(weights.data(), weights.size()).norm()));
      EXPECT_GT(offset, 0.0);
      for (std::size_t k = 1; k < indices.size(); ++k) EXPECT_LT(indices[k - 1], indices[k]);
    }
  }
}

}  // namespace
}  // namespace safetwist::safety
