// featureDistance (geometry/distance.hpp) against MuJoCo's own mj_geomDistance: sphere and
// capsule geoms (the robot's features) against plane, sphere, capsule, box and cylinder geoms
// (MuJoCo's sizes: capsule and cylinder = radius, half-length along z; box = half sizes; a
// plane is the half-space below its z = 0), at random placements written into the model's
// geom_pos and geom_quat (all geoms in the world body, so that geom_xpos = geom_pos).
//
// Bounds. For separated geoms D is the distance between the two solids, as
// mj_geomDistance's: within 1e-12 m for every pair whose MuJoCo distance is closed-form
// (measured: within 1e-15 m), and 1e-9 m for a capsule against a cylinder, which MuJoCo's
// iterative convex solver handles (its accuracy set by mjOption::ccd_tolerance and
// ccd_iterations, mjmodel.h: 1e-6 and 50 by default, 1e-12 and 1000 in the MJCF below;
// measured: 5e-12 m). For overlapping geoms the two quantities differ by definition where
// the feature is a capsule and the shape a box or a cylinder: D is the deepest point of the
// capsule's core (min_s d(y(s)) - radius, the barrier's quantity), MuJoCo's value the depth
// of its contact; those differences are only printed. Elsewhere (a sphere's centre; a
// capsule against a plane, sphere or capsule) they coincide, bound 1e-12 m.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <random>
#include <string>

#include <Eigen/Geometry>
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include "safetwist/geometry/distance.hpp"

namespace safetwist::geometry {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;

constexpr char kModel[] = R"(<mujoco>
  <option ccd_tolerance="1e-12" ccd_iterations="1000"/>
  <worldbody>
    <body name="feature_sphere" mocap="true"><geom name="feature_sphere" type="sphere" size="0.08"/></body>
    <body name="feature_capsule" mocap="true"><geom name="feature_capsule" type="capsule" size="0.06 0.2"/></body>
    <body name="plane" mocap="true"><geom name="plane" type="plane" size="0 0 1"/></body>
    <body name="sphere" mocap="true"><geom name="sphere" type="sphere" size="0.25"/></body>
    <body name="capsule" mocap="true"><geom name="capsule" type="capsule" size="0.12 0.3"/></body>
    <body name="box" mocap="true"><geom name="box" type="box" size="0.2 0.3 0.15"/></body>
    <body name="cylinder" mocap="true"><geom name="cylinder" type="cylinder" size="0.2 0.35"/></body>
  </worldbody>
</mujoco>)";

struct ModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
struct DataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};

Eigen::Vector4d randomQuaternion(std::mt19937& rng) {
  std::normal_distribution<double> normal(0.0, 1.0);
  Eigen::Vector4d q(normal(rng), normal(rng), normal(rng), normal(rng));
  return q / q.norm();
}

double uniform(std::mt19937& rng, double low, double high) {
  return std::uniform_real_distribution<double>(low, high)(rng);
}

TEST(GeometryAgainstMujoco, FeatureDistancesMatchMjGeomDistance) {
  char message[1000] = "";
  mjSpec* spec = mj_parseXMLString(kModel, nullptr, message, sizeof(message));
  ASSERT_NE(spec, nullptr) << message;
  std::unique_ptr<mjModel, ModelDeleter> model(mj_compile(spec, nullptr));
  mj_deleteSpec(spec);
  ASSERT_NE(model, nullptr);
  mjModel* m = model.get();
  std::unique_ptr<mjData, DataDeleter> data(mj_makeData(m));
  mjData* d = data.get();
  auto id = [&](const char* name) { return mj_name2id(m, mjOBJ_GEOM, name); };

  struct ShapeGeom {
    const char* name;
    ShapeType type;
    bool iterative_against_capsule;  // MuJoCo's convex solver for a capsule feature
  };
  const ShapeGeom shapes[] = {{"plane", ShapeType::kHalfSpace, false},
                              {"sphere", ShapeType::kSphere, false},
                              {"capsule", ShapeType::kCapsule, false},
                              {"box", ShapeType::kBox, false},
                              {"cylinder", ShapeType::kCylinder, true}};
  const char* features[] = {"feature_sphere", "feature_capsule"};

  std::mt19937 rng(4242);
  const int placements = 400;
  for (const char* feature_name : features) {
    const int gf = id(feature_name);
    ASSERT_GE(gf, 0);
    Feature feature;
    feature.radius = m->geom_size[3 * gf];
    if (m->geom_type[gf] == mjGEOM_CAPSULE) {
      feature.p0 = Vector3d(0, 0, -m->geom_size[3 * gf + 1]);
      feature.p1 = -feature.p0;
    }
    for (const ShapeGeom& sg : shapes) {
      const int gs = id(sg.name);
      ASSERT_GE(gs, 0);
      Shape shape;
      shape.type = sg.type;
      shape.radius = m->geom_size[3 * gs];
      shape.half_length = m->geom_size[3 * gs + 1];
      shape.half_sizes =
          Vector3d(m->geom_size[3 * gs], m->geom_size[3 * gs + 1], m->geom_size[3 * gs + 2]);
      const Vector3d reach =
          sg.type == ShapeType::kHalfSpace ? Vector3d(1.0, 1.0, 0.4)
          : sg.type == ShapeType::kBox
              ? Vector3d(shape.half_sizes + Vector3d::Constant(0.4))
              : Vector3d::Constant(std::max(shape.radius, shape.half_length) + shape.radius + 0.4);
      const bool capsule_feature = m->geom_type[gf] == mjGEOM_CAPSULE;
      const bool iterative = capsule_feature && sg.iterative_against_capsule;
      const bool same_overlap =
          !capsule_feature || (sg.type != ShapeType::kBox && sg.type != ShapeType::kCylinder);
      int separated = 0;
      int overlapping = 0;
      double separated_error = 0.0;
      double overlapping_error = 0.0;
      double normal_error = 0.0;
      for (int k = 0; k < placements; ++k) {
        const Vector3d pb(uniform(rng, -1, 1), uniform(rng, -1, 1), uniform(rng, -1, 1));
        const Eigen::Vector4d qb = randomQuaternion(rng);
        const Eigen::Vector4d qa = randomQuaternion(rng);
        const int mocap_s = m->body_mocapid[m->geom_bodyid[gs]];
        const int mocap_f = m->body_mocapid[m->geom_bodyid[gf]];
        for (int i = 0; i < 4; ++i) {
          d->mocap_quat[4 * mocap_s + i] = qb(i);
          d->mocap_quat[4 * mocap_f + i] = qa(i);
        }
        const Matrix3d rb =
            Eigen::Quaterniond(qb(0), qb(1), qb(2), qb(3)).normalized().toRotationMatrix();
        const Vector3d local(uniform(rng, -reach.x(), reach.x()),
                             uniform(rng, -reach.y(), reach.y()),
                             uniform(rng, -reach.z(), reach.z()));
        const Vector3d pa = pb + rb * local;
        for (int i = 0; i < 3; ++i) {
          d->mocap_pos[3 * mocap_s + i] = pb(i);
          d->mocap_pos[3 * mocap_f + i] = pa(i);
        }
        mj_kinematics(m, d);
        RigidMotion a, b;
        a.position = Eigen::Map<const Vector3d>(d->geom_xpos + 3 * gf);
        a.rotation =
            Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(d->geom_xmat + 9 * gf);
        b.position = Eigen::Map<const Vector3d>(d->geom_xpos + 3 * gs);
        b.rotation =
            Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(d->geom_xmat + 9 * gs);
        const FeatureDistance ours = featureDistance(feature, a, shape, b);
        mjtNum fromto[6] = {0, 0, 0, 0, 0, 0};
        const double theirs = mj_geomDistance(m, d, gf, gs, 100.0, fromto);
        const double error = std::abs(ours.value - theirs);
        if (ours.value > 1e-6) {
          ++separated;
          separated_error = std::max(separated_error, error);
          EXPECT_LE(error, iterative ? 1e-9 : 1e-12)
              << feature_name << " vs " << sg.name << " #" << k << ": ours " << ours.value
              << ", MuJoCo " << theirs;
          // fromto runs from the feature's surface to the shape's: along -n.
          const Vector3d along =
              Vector3d(fromto[3] - fromto[0], fromto[4] - fromto[1], fromto[5] - fromto[2]);
          if (along.norm() > 1e-3) {
            normal_error = std::max(normal_error, (along.normalized() + ours.normal).norm());
          }
        } else if (ours.value < -1e-6) {
          ++overlapping;
          overlapping_error = std::max(overlapping_error, error);
          if (same_overlap) {
            EXPECT_LE(error, 1e-12)
                << feature_name << " vs " << sg.name << " #" << k << " (overlapping): ours "
                << ours.value << ", MuJoCo " << theirs;
          }
        }
      }
      std::printf(
          "%-15s vs %-8s separated %3d: max |D - mj_geomDistance| %.2e m (normal "
          "%.2e); overlapping %3d: %.2e m\n",
          feature_name, sg.name, separated, separated_error, normal_error, overlapping,
          overlapping_error);
      EXPECT_GE(separated, placements / 5) << feature_name << " vs " << sg.name;
      EXPECT_LE(normal_error, iterative ? 1e-5 : 1e-9) << feature_name << " vs " << sg.name;
    }
  }
}

}  // namespace
}  // namespace safetwist::geometry
