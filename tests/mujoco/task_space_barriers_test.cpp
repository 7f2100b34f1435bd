// TaskSpaceBarriers on the Panda (models/panda.xml): every kind of robot piece (a site's
// point, a sphere and a capsule declared on a body, the file's own capsule and sphere geoms)
// against every obstacle type, fixed and moving, and self-collision pairs, checked against
// central finite differences of the group's own values; on the paper's planar arm the
// point-versus-half-space barrier against PlanarTipHalfPlaneBarrier; and the real-time rule
// for the group, the governor and the CBF filter that keep it.

#include "safetwist/mujoco/task_space_barriers.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "safetwist/mujoco/mujoco_model.hpp"
#include "safetwist/safety/cbf_qp_filter.hpp"
#include "safetwist/safety/position_barrier.hpp"
#include "safetwist/safety/reference_constraint_set.hpp"
#include "safetwist/safety/reference_governor.hpp"
#include "safetwist/trajectory/sine_sum_trajectory.hpp"

#include "support/allocation_counter.hpp"
#include "support/random.hpp"

namespace safetwist::mujoco {
namespace {

using geometry::ShapeType;

const std::string kPanda = std::string(SAFETWIST_SOURCE_DIR) + "/models/panda.xml";
const std::string kPlanar = std::string(SAFETWIST_SOURCE_DIR) + "/models/planar3r_paper.xml";

Eigen::Matrix3d rotation(double angle, const Eigen::Vector3d& axis) {
  return Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
}

const char* featureKind(const geometry::Feature& f) {
  if (!f.isPoint()) return "capsule";
  return f.radius > 0.0 ? "sphere" : "point";
}

// The obstacles: one of each type near the Panda's workspace, tilted, and the same five
// again moving along a sum of two sines (about 0.3 m/s, 1 m/s^2 at most).
std::vector<ObstacleShape> obstaclesOfEveryType() {
  std::vector<ObstacleShape> out;
  ObstacleShape table;
  table.name = "table";
  table.shape.type = ShapeType::kHalfSpace;
  table.rotation =
      Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), Eigen::Vector3d(0.2, 0.1, 1.0))
          .toRotationMatrix();
  table.position = Eigen::Vector3d(0.0, 0.0, 0.25);
  out.push_back(table);
  ObstacleShape ball;
  ball.name = "ball";
  ball.shape.type = ShapeType::kSphere;
  ball.shape.radius = 0.12;
  ball.position = Eigen::Vector3d(0.45, 0.1, 0.45);
  out.push_back(ball);
  ObstacleShape forearm;
  forearm.name = "forearm";
  forearm.shape.type = ShapeType::kCapsule;
  forearm.shape.radius = 0.07;
  forearm.shape.half_length = 0.2;
  forearm.position = Eigen::Vector3d(0.3, -0.3, 0.6);
  forearm.rotation = rotation(1.1, Eigen::Vector3d(1, 0.4, -0.2));
  out.push_back(forearm);
  ObstacleShape box;
  box.name = "box";
  box.shape.type = ShapeType::kBox;
  box.shape.half_sizes = Eigen::Vector3d(0.15, 0.1, 0.08);
  box.position = Eigen::Vector3d(0.4, 0.3, 0.3);
  box.rotation = rotation(0.7, Eigen::Vector3d(0.3, -1, 0.5));
  out.push_back(box);
  ObstacleShape can;
  can.name = "can";
  can.shape.type = ShapeType::kCylinder;
  can.shape.radius = 0.1;
  can.shape.half_length = 0.15;
  can.position = Eigen::Vector3d(-0.2, 0.4, 0.5);
  can.rotation = rotation(0.9, Eigen::Vector3d(-0.5, 0.2, 1));
  out.push_back(can);
  std::vector<trajectory::SineTerm> terms(2);
  terms[0].amplitude = Eigen::Vector3d(0.1, 0.05, 0.08);
  terms[0].frequency = 0.4;
  terms[0].phase = 0.3;
  terms[1].amplitude = Eigen::Vector3d(0.03, -0.06, 0.02);
  terms[1].frequency = 1.1;
  terms[1].phase = 1.0;
  const auto path = std::make_shared<trajectory::SineSumTrajectory>(3, terms);
  for (int k = 0; k < 5; ++k) {
    ObstacleShape moving = out[k];
    moving.name = out[k].name + "_moving";
    moving.path = path;
    out.push_back(moving);
  }
  return out;
}

struct PandaSetup {
  RobotGeometryIndex index{kPanda};
  std::vector<RobotPiece> pieces;
  std::vector<ObstacleShape> obstacles = obstaclesOfEveryType();
  std::vector<BarrierPair> pairs;

  int addPiece(RobotPiece piece, const std::string& name) {
    piece.name = name;
    pieces.push_back(piece);
    return static_cast<int>(pieces.size()) - 1;
  }
  int geom(const std::string& name) {
    std::string type;
    RobotPiece piece = index.geomPiece(index.geom(name), type);
    EXPECT_GE(piece.body, 1) << name << " is a " << type;
    return addPiece(piece, name);
  }

  PandaSetup() {
    const int flange = addPiece(index.sitePiece(index.site("flange"), 0.0), "flange");
    RobotPiece sphere;
    sphere.body = index.body("panda_link6");
    sphere.feature.p0 = sphere.feature.p1 = Eigen::Vector3d(0.04, 0.02, -0.03);
    sphere.feature.radius = 0.06;
    const int link6_sphere = addPiece(sphere, "link6_sphere");
    RobotPiece capsule;
    capsule.body = index.body("panda_link3");
    capsule.feature.p0 = Eigen::Vector3d(0.0, 0.0, -0.05);
    capsule.feature.p1 = Eigen::Vector3d(0.08, 0.02, 0.06);
    capsule.feature.radius = 0.05;
    const int link3_capsule = addPiece(capsule, "link3_capsule");
    const int link4_b = geom("link4_visual_b");  // capsule of the file
    const int link5 = geom("link5_visual");      // sphere of the file
    const int link7 = geom("link7_visual");
    const int link2 = geom("link2_visual");
    for (int p : {flange, link6_sphere, link3_capsule, link4_b, link5}) {
      for (int o = 0; o < static_cast<int>(obstacles.size()); ++o) {
        BarrierPair pair;
        pair.piece = p;
        pair.obstacle = o;
        pair.margin = 0.01;
        pair.name = pieces[p].name + "-" + obstacles[o].name;
        pairs.push_back(pair);
      }
    }
    // Self-collision, bodies at least two joints apart (4-7, 2-5, 3-6, 2-7).
    const int self[][2] = {
        {link7, link4_b}, {link5, link2}, {link3_capsule, link6_sphere}, {flange, link2}};
    for (const auto& s : self) {
      EXPECT_FALSE(index.adjacent(pieces[s[0]].body, pieces[s[1]].body));
      BarrierPair pair;
      pair.piece = s[0];
      pair.other_piece = s[1];
      pair.margin = 0.02;
      pair.name = pieces[s[0]].name + "-" + pieces[s[1]].name;
      pairs.push_back(pair);
    }
  }

  Vector randomQ(std::mt19937& rng) const {
    const mjModel& m = index.model();
    Vector q(m.nq);
    for (int i = 0; i < m.nq; ++i) {
      q[i] = testing::uniform(rng, m.jnt_range[2 * i], m.jnt_range[2 * i + 1]);
    }
    return q;
  }
};

// Which smooth piece of D a barrier's witness lies on: the feature's end (s* = 0, inside,
// 1) and the region of the shape's surface closest to it (face, edge, vertex, side, rim, cap;
// inside a box or a cylinder, the nearest face). Inside one such piece D is smooth; across
// two, D'' (and for a point inside a box, D') jumps, and a finite difference across the
// switch measures neither side.
int region(const TaskSpaceBarriers& group, int j) {
  const geometry::FeatureDistance& fd = group.lastDistance(j);
  const BarrierPair& pair = group.pairs()[j];
  // Newton's s* may stop an ulp or two short of an end where the end is the minimiser.
  const int s_class = fd.s <= 1e-12 ? 0 : (fd.s >= 1.0 - 1e-12 ? 2 : 1);
  int shape_class = 0;
  if (pair.obstacle >= 0) {
    const ObstacleShape& o = group.obstacles()[pair.obstacle];
    const Eigen::Vector3d y =
        o.rotation.transpose() * (fd.witness - group.obstaclePosition(pair.obstacle));
    const geometry::Shape& s = o.shape;
    switch (s.type) {
      case ShapeType::kHalfSpace:
      case ShapeType::kSphere:
        break;
      case ShapeType::kCapsule:
        shape_class = y.z() < -s.half_length ? 0 : (y.z() > s.half_length ? 2 : 1);
        break;
      case ShapeType::kBox: {
        int code = 0;
        for (int i = 2; i >= 0; --i) {
          code = 3 * code + (y[i] < -s.half_sizes[i] ? 0 : (y[i] > s.half_sizes[i] ? 2 : 1));
        }
        if (code == 13) {  // inside: the nearest face
          Eigen::Index face;
          (y.cwiseAbs() - s.half_sizes).maxCoeff(&face);
          code = 100 + 2 * static_cast<int>(face) + (y[face] > 0.0);
        }
        shape_class = code;
        break;
      }
      case ShapeType::kCylinder: {
        const double rho = y.head<2>().norm();
        const bool side = rho > s.radius;
        const bool cap = std::abs(y.z()) > s.half_length;
        shape_class = int(side) + 2 * int(cap) + 4 * int(y.z() > 0.0 && cap);
        if (!side && !cap)
          shape_class =
              rho - s.radius > std::abs(y.z()) - s.half_length ? 10 : 11 + int(y.z() > 0.0);
        break;
      }
    }
  } else {
    // The other piece: a sphere (one region) or a capsule along its core p0-p1.
    const geometry::Feature& other = group.pieces()[pair.other_piece].feature;
    if (!other.isPoint()) {
      const Eigen::Vector3d a = group.pieceWorld(pair.other_piece, false);
      const Eigen::Vector3d b = group.pieceWorld(pair.other_piece, true);
      const double u = (fd.witness - a).dot(b - a) / (b - a).squaredNorm();
      shape_class = u < 0.0 ? 0 : (u > 1.0 ? 2 : 1);
    }
  }
  return 1000 * s_class + shape_class;
}

std::string pairType(const TaskSpaceBarriers& group, int j) {
  const BarrierPair& pair = group.pairs()[j];
  const std::string piece = featureKind(group.pieces()[pair.piece].feature);
  if (pair.obstacle >= 0) {
    const ObstacleShape& o = group.obstacles()[pair.obstacle];
    return piece + "-" + geometry::shapeTypeName(o.shape.type) + (o.path ? " (moving)" : "");
  }
  return "self " + piece + "-" + featureKind(group.pieces()[pair.other_piece].feature);
}

struct Errors {
  long checked = 0;
  long skipped = 0;
  double gradient = 0.0, time_rate = 0.0, curvature = 0.0;
};

TEST(TaskSpaceBarriers, GradientTimeRateAndCurvatureMatchFiniteDifferencesForEveryPairType) {
  // At 1500 random configurations (q uniform in the joint ranges, q' uniform in
  // [-1.5, 1.5] rad/s, t in [0, 10] s), central differences with step 1e-6 (rad, s):
  //   (a) g_i   against (h(q + eps e_i, t) - h(q - eps e_i, t)) / 2 eps, h from values();
  //   (b) h_t   against (h(q, t + eps) - h(q, t - eps)) / 2 eps;
  //   (c) c     against d/dt of h' = g^T q' + h_t along (q + tau q', t + tau): the central
  //             difference of h'(q +- eps q', t +- eps) (= q'^T Hess q' + 2 q'^T grad h_t +
  //             h_tt).
  // Errors relative to max(|g|_inf, 1 m) for (a) (1 m ~ the Panda's reach, the size of
  // grad h), max(|h_t|, 1 m/s) for (b) and max(|c|, |q'|^2 x 1 m) for (c). A barrier whose
  // witness changes smooth piece of D (region()) at any of the points a difference uses is
  // skipped for that configuration: counted, and at most 2 % of each pair type.
  PandaSetup setup;
  TaskSpaceBarriers group(setup.index, setup.pieces, setup.obstacles, setup.pairs);
  const int n = group.dof();
  const int m = group.size();
  ASSERT_EQ(n, 7);
  safety::BarrierTerms terms, plus, minus;
  terms.resize(m, n);
  plus.resize(m, n);
  minus.resize(m, n);
  Vector h(m), hp(m), hm(m), check(m);
  std::vector<int> base_region(m);
  std::vector<char> smooth(m);
  std::map<std::string, Errors> errors;
  std::mt19937 rng(20261218);
  constexpr double eps = 1e-6;
  constexpr int kConfigurations = 1500;
  const auto keep = [&](int j) {  // false once the witness left the base region
    if (region(group, j) != base_region[j]) smooth[j] = 0;
  };
  for (int k = 0; k < kConfigurations; ++k) {
    const Vector q = setup.randomQ(rng);
    const Vector v = testing::uniform(rng, n, -1.5, 1.5);
    const double t = testing::uniform(rng, 0.0, 10.0);
    group.evaluate(q, v, t, terms);
    for (int j = 0; j < m; ++j) {
      base_region[j] = region(group, j);
      smooth[j] = 1;
    }
    group.values(q, t, check);
    ASSERT_TRUE(terms.value.allFinite());
    ASSERT_EQ((check - terms.value).cwiseAbs().maxCoeff(), 0.0) << "values() != evaluate()";
    Matrix fd_gradient(m, n);
    for (int i = 0; i < n; ++i) {
      Vector qp = q, qm = q;
      qp[i] += eps;
      qm[i] -= eps;
      group.values(qp, t, hp);
      for (int j = 0; j < m; ++j) keep(j);
      group.values(qm, t, hm);
      for (int j = 0; j < m; ++j) keep(j);
      fd_gradient.col(i) = (hp - hm) / (2.0 * eps);
    }
    group.values(q, t + eps, hp);
    for (int j = 0; j < m; ++j) keep(j);
    group.values(q, t - eps, hm);
    for (int j = 0; j < m; ++j) keep(j);
    const Vector fd_time_rate = (hp - hm) / (2.0 * eps);
    group.evaluate(q + eps * v, v, t + eps, plus);
    for (int j = 0; j < m; ++j) keep(j);
    group.evaluate(q - eps * v, v, t - eps, minus);
    for (int j = 0; j < m; ++j) keep(j);
    for (int j = 0; j < m; ++j) {
      Errors& e = errors[pairType(group, j)];
      if (!smooth[j]) {
        ++e.skipped;
        continue;
      }
      ++e.checked;
      const double g_scale = std::max(terms.gradient.row(j).cwiseAbs().maxCoeff(), 1.0);
      e.gradient = std::max(
          e.gradient, (terms.gradient.row(j) - fd_gradient.row(j)).cwiseAbs().maxCoeff() / g_scale);
      e.time_rate = std::max(e.time_rate, std::abs(terms.time_rate[j] - fd_time_rate[j]) /
                                              std::max(std::abs(terms.time_rate[j]), 1.0));
      const double rate_plus = plus.gradient.row(j).dot(v) + plus.time_rate[j];
      const double rate_minus = minus.gradient.row(j).dot(v) + minus.time_rate[j];
      const double fd_curvature = (rate_plus - rate_minus) / (2.0 * eps);
      e.curvature =
          std::max(e.curvature, std::abs(terms.curvature[j] - fd_curvature) /
                                    std::max(std::abs(terms.curvature[j]), v.squaredNorm()));
    }
  }
  std::printf("%-28s %8s %8s %10s %10s %10s\n", "pair type", "checked", "skipped", "grad", "h_t",
              "c");
  for (const auto& [type, e] : errors) {
    std::printf("%-28s %8ld %8ld %10.2e %10.2e %10.2e\n", type.c_str(), e.checked, e.skipped,
                e.gradient, e.time_rate, e.curvature);
    EXPECT_GE(e.checked, 1000) << type;
    EXPECT_LE(static_cast<double>(e.skipped), 0.02 * static_cast<double>(e.checked + e.skipped))
        << type;
    EXPECT_LE(e.gradient, 1e-6) << type;
    EXPECT_LE(e.time_rate, 1e-6) << type;
    EXPECT_LE(e.curvature, 1e-6) << type;
  }
  // 3 piece kinds x 5 obstacle types x fixed and moving, and the 4 self-collision types.
  EXPECT_EQ(errors.size(), 34u);
}

TEST(TaskSpaceBarriers, FixedObstaclesHaveNoTimeRateAndMovingOnesDo) {
  PandaSetup setup;
  TaskSpaceBarriers group(setup.index, setup.pieces, setup.obstacles, setup.pairs);
  safety::BarrierTerms terms;
  terms.resize(group.size(), group.dof());
  std::mt19937 rng(3);
  double largest_moving = 0.0;
  for (int k = 0; k < 200; ++k) {
    group.evaluate(setup.randomQ(rng), testing::uniform(rng, 7, -1.5, 1.5),
                   testing::uniform(rng, 0.0, 10.0), terms);
    for (int j = 0; j < group.size(); ++j) {
      const BarrierPair& pair = group.pairs()[j];
      const bool moving = pair.obstacle >= 0 && group.obstacles()[pair.obstacle].path;
      if (moving) {
        largest_moving = std::max(largest_moving, std::abs(terms.time_rate[j]));
      } else {
        // A fixed obstacle and a self pair: h_t = 0 exactly (barrier_group.hpp), not the
        // rounding of D' - g^T q'.
        EXPECT_EQ(terms.time_rate[j], 0.0) << group.name(j);
      }
    }
  }
  EXPECT_GT(largest_moving, 0.05);  // the path's speed reaches about 0.3 m/s
}

TEST(TaskSpaceBarriers, PlanarTipAgainstAHalfSpaceIsThePlanarTipHalfPlaneBarrier) {
  // models/planar3r_paper.xml: the arm in the world x-y plane, joints about +z, the site
  // "tip" at the end of link 3. PlanarTipHalfPlaneBarrier keeps n^T p <= d - margin,
  // h = d - margin - n^T p; the obstacle half-space is the solid {N^T x <= offset} with
  // h = N^T x - offset - margin. The same barrier: N = -(n, 0) (unit), offset = -d.
  RobotGeometryIndex index(kPlanar);
  ASSERT_EQ(index.dof(), 3);
  const Vector lengths = Eigen::Vector3d(0.43221787112851545, 0.3, 0.4);
  std::mt19937 rng(11);
  double worst_value = 0.0, worst_gradient = 0.0, worst_curvature = 0.0;
  for (int line = 0; line < 20; ++line) {
    const double angle = testing::uniform(rng, -M_PI, M_PI);
    const Eigen::Vector2d n(std::cos(angle), std::sin(angle));
    const double d = testing::uniform(rng, -0.8, 0.8);
    const double margin = testing::uniform(rng, 0.0, 0.05);
    const safety::PlanarTipHalfPlaneBarrier planar(lengths, n, d, margin);
    ObstacleShape wall;
    wall.name = "wall";
    wall.shape.type = geometry::ShapeType::kHalfSpace;
    const Eigen::Vector3d normal(-n.x(), -n.y(), 0.0);
    wall.rotation =
        Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), normal).toRotationMatrix();
    wall.position = normal * (-d);
    RobotPiece tip = index.sitePiece(index.site("tip"), 0.0);
    tip.name = "tip";
    BarrierPair pair;
    pair.name = "tip-wall";
    pair.piece = 0;
    pair.obstacle = 0;
    pair.margin = margin;
    TaskSpaceBarriers group(index, {tip}, {wall}, {pair});
    safety::BarrierTerms terms;
    terms.resize(1, 3);
    Vector g(3);
    for (int k = 0; k < 100; ++k) {
      const Vector q = testing::uniform(rng, 3, -M_PI, M_PI);
      const Vector v = testing::uniform(rng, 3, -3.0, 3.0);
      group.evaluate(q, v, testing::uniform(rng, 0.0, 10.0), terms);
      planar.gradient(q, g);
      worst_value = std::max(worst_value, std::abs(terms.value[0] - planar.value(q)));
      worst_gradient =
          std::max(worst_gradient, (terms.gradient.row(0).transpose() - g).cwiseAbs().maxCoeff());
      worst_curvature =
          std::max(worst_curvature, std::abs(terms.curvature[0] - planar.curvature(q, v)));
      EXPECT_EQ(terms.time_rate[0], 0.0);
    }
  }
  std::printf("planar tip vs half-plane: |dh| %.1e, |dg| %.1e, |dc| %.1e\n", worst_value,
              worst_gradient, worst_curvature);
  EXPECT_LE(worst_value, 1e-12);
  EXPECT_LE(worst_gradient, 1e-12);
  EXPECT_LE(worst_curvature, 1e-12);
}

TEST(TaskSpaceBarriers, EvaluationGovernorAndFilterAllocateNothing) {
  PandaSetup setup;
  TaskSpaceBarriers group(setup.index, setup.pieces, setup.obstacles, setup.pairs);
  const int n = group.dof();
  const int m = group.size();
  safety::ReferenceConstraintSet constraints(n);
  constraints.addGroup(group);
  safety::ReferenceGovernor governor(constraints,
                                     safety::ReferenceGovernorSettings::defaults(1e-3));
  safety::CbfQpSettings in_acceleration = safety::CbfQpSettings::defaults();
  in_acceleration.metric = safety::CbfQpMetric::kAcceleration;
  safety::CbfQpFilter acceleration_filter(constraints, std::make_unique<MujocoModel>(kPanda),
                                          in_acceleration);
  safety::CbfQpFilter torque_filter(constraints, std::make_unique<MujocoModel>(kPanda));
  std::mt19937 rng(8);
  constexpr int kCalls = 300;
  std::vector<Vector> q, v, tau_nom;
  std::vector<double> t;
  for (int k = 0; k < kCalls; ++k) {
    q.push_back(setup.randomQ(rng));
    v.push_back(testing::uniform(rng, n, -1.5, 1.5));
    tau_nom.push_back(testing::uniform(rng, n, -50.0, 50.0));
    t.push_back(testing::uniform(rng, 0.0, 10.0));
  }
  safety::BarrierTerms terms;
  terms.resize(m, n);
  Vector h(m), qr(n), qr_dot(n), qr_ddot(n), tau(n);
  const Vector zero = Vector::Zero(n);
  // Warm-up (first calls size nothing, but keep the counted loop the steady state).
  group.evaluate(q[0], v[0], t[0], terms);
  governor.shape(q[0], zero, zero, qr, qr_dot, qr_ddot);
  acceleration_filter.filter(q[0], v[0], tau_nom[0], tau);
  int active = 0;
  {
    safetwist::testing::AllocationScope scope;
    for (int k = 0; k < kCalls; ++k) {
      group.evaluate(q[k], v[k], t[k], terms);
      group.values(q[k], t[k], h);
      governor.setTime(t[k]);
      governor.shape(q[k], v[k], zero, qr, qr_dot, qr_ddot);
      active += governor.activeCount();
      acceleration_filter.setTime(t[k]);
      acceleration_filter.filter(q[k], v[k], tau_nom[k], tau);
      active += acceleration_filter.activeCount();
      torque_filter.setTime(t[k]);
      torque_filter.filter(q[k], v[k], tau_nom[k], tau);
      active += torque_filter.activeCount();
    }
    EXPECT_EQ(scope.count(), 0u);
  }
  EXPECT_TRUE(h.allFinite());
  EXPECT_TRUE(tau.allFinite());
  EXPECT_GT(active, 0);  // the random states put pieces inside obstacles: rows bind
}

}  // namespace
}  // namespace safetwist::mujoco
