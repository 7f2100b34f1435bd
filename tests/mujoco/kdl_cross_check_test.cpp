// The Panda's dynamics from MuJoCo against Orocos KDL, a second, independent
// implementation (issue 6). The KDL chain is built from the compiled MuJoCo model of
// models/panda.xml (body frames, joint axes, masses, centres of mass and inertia tensors), so
// the check is of the two dynamics algorithms; the file's data against the URDF and the
// DH table is checked in shipped_models_test.cpp and models/check_models.py.

#include <cmath>
#include <cstddef>
#include <random>
#include <string>

#include <gtest/gtest.h>
#include <kdl/chain.hpp>
#include <kdl/chaindynparam.hpp>

#include "safetwist/mujoco/mujoco_model.hpp"

#include "support/random.hpp"

namespace safetwist::mujoco {
namespace {

KDL::Rotation rotationOf(const mjtNum* quat) {  // MuJoCo (w, x, y, z)
  return KDL::Rotation::Quaternion(quat[1], quat[2], quat[3], quat[0]);
}

/// The serial chain of bodies 1..nbody-1 as KDL segments: the joint at the body's origin
/// in the parent frame, f_tip = the body's pose in its parent, the body's inertia about its
/// centre of mass in the body frame.
KDL::Chain chainOf(const mjModel& m) {
  KDL::Chain chain;
  for (std::ptrdiff_t b = 1; b < m.nbody; ++b) {  // ptrdiff_t: 3 * b indexes mjtNum arrays
    EXPECT_EQ(m.body_parentid[b], b - 1) << "not a serial chain";
    const KDL::Vector p(m.body_pos[3 * b], m.body_pos[3 * b + 1], m.body_pos[3 * b + 2]);
    const KDL::Rotation r = rotationOf(m.body_quat + 4 * b);
    KDL::Joint joint(KDL::Joint::None);
    if (m.body_jntnum[b] == 1) {
      const std::ptrdiff_t j = m.body_jntadr[b];
      const KDL::Vector axis(m.jnt_axis[3 * j], m.jnt_axis[3 * j + 1], m.jnt_axis[3 * j + 2]);
      const KDL::Vector at(m.jnt_pos[3 * j], m.jnt_pos[3 * j + 1], m.jnt_pos[3 * j + 2]);
      joint = KDL::Joint(p + r * at, r * axis, KDL::Joint::RotAxis);
    }
    const KDL::Rotation ri = rotationOf(m.body_iquat + 4 * b);
    Eigen::Matrix3d principal =
        Eigen::Vector3d(m.body_inertia[3 * b], m.body_inertia[3 * b + 1], m.body_inertia[3 * b + 2])
            .asDiagonal();
    Eigen::Matrix3d rot;
    for (int i = 0; i < 3; ++i) {
      for (int k = 0; k < 3; ++k) rot(i, k) = ri(i, k);
    }
    const Eigen::Matrix3d ic = rot * principal * rot.transpose();
    const KDL::RigidBodyInertia inertia(
        m.body_mass[b],
        KDL::Vector(m.body_ipos[3 * b], m.body_ipos[3 * b + 1], m.body_ipos[3 * b + 2]),
        KDL::RotationalInertia(ic(0, 0), ic(1, 1), ic(2, 2), ic(0, 1), ic(0, 2), ic(1, 2)));
    chain.addSegment(KDL::Segment(joint, KDL::Frame(r, p), inertia));
  }
  return chain;
}

TEST(KdlCrossCheck, PandaMassMatrixAndBiasAgreeWithKdl) {
  MujocoModel mujoco(std::string(SAFETWIST_SOURCE_DIR) + "/models/panda.xml");
  const mjModel& m = mujoco.mjModelRef();
  const KDL::Chain chain = chainOf(m);
  ASSERT_EQ(static_cast<int>(chain.getNrOfJoints()), 7);
  KDL::ChainDynParam dynamics(chain,
                              KDL::Vector(m.opt.gravity[0], m.opt.gravity[1], m.opt.gravity[2]));
  std::mt19937 rng(7);
  Matrix mass(7, 7);
  Vector bias(7);
  double worst_mass = 0.0, worst_bias = 0.0;
  for (int k = 0; k < 100; ++k) {
    const Vector q = testing::uniform(rng, 7, -1.5, 1.5);
    const Vector v = testing::uniform(rng, 7, -2.0, 2.0);
    KDL::JntArray kq(7), kv(7), coriolis(7), gravity(7);
    KDL::JntSpaceInertiaMatrix h(7);
    for (int i = 0; i < 7; ++i) kq(i) = q[i], kv(i) = v[i];
    ASSERT_EQ(dynamics.JntToMass(kq, h), 0);
    ASSERT_EQ(dynamics.JntToCoriolis(kq, kv, coriolis), 0);
    ASSERT_EQ(dynamics.JntToGravity(kq, gravity), 0);
    mujoco.massMatrix(q, mass);
    mujoco.bias(q, v, bias);  // C q' + G (no damping in panda.xml)
    Matrix kdl_mass(7, 7);
    Vector kdl_bias(7);
    for (int i = 0; i < 7; ++i) {
      kdl_bias[i] = coriolis(i) + gravity(i);  // tau = H q'' + C q' + G
      for (int j = 0; j < 7; ++j) kdl_mass(i, j) = h(i, j);
    }
    worst_mass = std::max(worst_mass,
                          (mass - kdl_mass).cwiseAbs().maxCoeff() / kdl_mass.cwiseAbs().maxCoeff());
    worst_bias = std::max(worst_bias,
                          (bias - kdl_bias).cwiseAbs().maxCoeff() / kdl_bias.cwiseAbs().maxCoeff());
  }
  std::cout << "Panda, MuJoCo against KDL: max relative difference M " << worst_mass << ", bias "
            << worst_bias << "\n";
  EXPECT_LT(worst_mass, 1e-9);
  EXPECT_LT(worst_bias, 1e-9);
}

}  // namespace
}  // namespace safetwist::mujoco
