// The Pinocchio backend against two independent implementations of the same URDFs: MuJoCo
// (MujocoModel, MuJoCo's own URDF import) and Orocos KDL (a chain built here from urdfdom's
// parse of the file, as kdl_parser does), on every URDF test robot of the repository:
// models/panda.urdf, tests/mujoco/data/planar3r_urdf.xml (continuous joints) and
// tests/pinocchio/data/damped_arm.urdf (prismatic, unaligned and continuous joints with
// damping, a massive link merged through a fixed joint). Also: ABA inverts RNEA, the four
// calls allocate nothing, and what the loader refuses.

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <kdl/chain.hpp>
#include <kdl/chaindynparam.hpp>
#include <kdl/chainidsolver_recursive_newton_euler.hpp>
#include <urdf_parser/urdf_parser.h>

#include "safetwist/common/error.hpp"
#include "safetwist/mujoco/mujoco_model.hpp"
#include "safetwist/pinocchio/pinocchio_model.hpp"

#include "support/allocation_counter.hpp"
#include "support/random.hpp"

namespace safetwist::pinocchio {
namespace {

std::string sourceFile(const std::string& relative) {
  return std::string(SAFETWIST_SOURCE_DIR) + "/" + relative;
}

const std::vector<std::string>& testRobots() {
  static const std::vector<std::string> files = {
      sourceFile("models/panda.urdf"), sourceFile("tests/mujoco/data/planar3r_urdf.xml"),
      sourceFile("tests/pinocchio/data/damped_arm.urdf")};
  return files;
}

double relativeDifference(const Matrix& a, const Matrix& b) {
  const double scale = std::max(b.cwiseAbs().maxCoeff(), 1e-300);
  return (a - b).cwiseAbs().maxCoeff() / scale;
}

// ---- KDL from urdfdom's tree ---------------------------------------------------------------

KDL::Frame frameOf(const ::urdf::Pose& pose) {
  return KDL::Frame(
      KDL::Rotation::Quaternion(pose.rotation.x, pose.rotation.y, pose.rotation.z, pose.rotation.w),
      KDL::Vector(pose.position.x, pose.position.y, pose.position.z));
}

// The link's inertia about its centre of mass, in the link frame.
KDL::RigidBodyInertia inertiaOf(const ::urdf::Link& link) {
  if (!link.inertial) return KDL::RigidBodyInertia::Zero();
  const ::urdf::Inertial& in = *link.inertial;
  const KDL::Frame origin = frameOf(in.origin);
  Eigen::Matrix3d tensor;
  tensor << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
  Eigen::Matrix3d r;
  for (int i = 0; i < 3; ++i) {
    for (int k = 0; k < 3; ++k) r(i, k) = origin.M(i, k);
  }
  const Eigen::Matrix3d ic = r * tensor * r.transpose();
  return KDL::RigidBodyInertia(
      in.mass, origin.p,
      KDL::RotationalInertia(ic(0, 0), ic(1, 1), ic(2, 2), ic(0, 1), ic(0, 2), ic(1, 2)));
}

struct KdlArm {
  KDL::Chain chain;
  std::vector<double> damping;  // per moving joint
};

// The chain from the root link down, each link one segment (its joint in the parent link's
// frame, as kdl_parser builds it); the files here are chains.
KdlArm kdlArmOf(const std::string& file) {
  const ::urdf::ModelInterfaceSharedPtr tree = ::urdf::parseURDFFile(file);
  EXPECT_TRUE(tree) << file;
  KdlArm arm;
  ::urdf::LinkConstSharedPtr link = tree->getRoot();
  while (!link->child_links.empty()) {
    EXPECT_EQ(link->child_links.size(), 1u) << file << ": not a chain at " << link->name;
    link = link->child_links.front();
    const ::urdf::Joint& joint = *link->parent_joint;
    const KDL::Frame origin = frameOf(joint.parent_to_joint_origin_transform);
    const KDL::Vector axis(joint.axis.x, joint.axis.y, joint.axis.z);
    KDL::Joint kdl_joint(joint.name, KDL::Joint::None);
    switch (joint.type) {
      case ::urdf::Joint::REVOLUTE:
      case ::urdf::Joint::CONTINUOUS:
        kdl_joint = KDL::Joint(joint.name, origin.p, origin.M * axis, KDL::Joint::RotAxis);
        break;
      case ::urdf::Joint::PRISMATIC:
        kdl_joint = KDL::Joint(joint.name, origin.p, origin.M * axis, KDL::Joint::TransAxis);
        break;
      case ::urdf::Joint::FIXED:
        break;
      default:
        ADD_FAILURE() << file << ": joint type " << joint.type;
    }
    if (joint.type != ::urdf::Joint::FIXED) {
      arm.damping.push_back(joint.dynamics ? joint.dynamics->damping : 0.0);
    }
    arm.chain.addSegment(KDL::Segment(link->name, kdl_joint, origin, inertiaOf(*link)));
  }
  return arm;
}

// ---- cross-checks ----------------------------------------------------------------------------

struct Worst {
  double mass = 0.0, bias = 0.0, rnea = 0.0;
};

TEST(PinocchioCrossCheck, AgreesWithMujocoOnEveryTestUrdf) {
  for (const std::string& file : testRobots()) {
    PinocchioModel pin(file);
    mujoco::MujocoModel mj(file);
    const int n = pin.dof();
    ASSERT_EQ(mj.dof(), n) << file;
    std::mt19937 rng(11);
    Worst worst;
    Matrix m_pin(n, n), m_mj(n, n);
    Vector b_pin(n), b_mj(n), t_pin(n), t_mj(n);
    for (int k = 0; k < 200; ++k) {
      const Vector q = testing::uniform(rng, n, -2.0, 2.0);
      const Vector v = testing::uniform(rng, n, -3.0, 3.0);
      const Vector a = testing::uniform(rng, n, -5.0, 5.0);
      pin.massMatrix(q, m_pin);
      mj.massMatrix(q, m_mj);
      pin.bias(q, v, b_pin);
      mj.bias(q, v, b_mj);
      pin.inverseDynamics(q, v, a, t_pin);
      mj.inverseDynamics(q, v, a, t_mj);
      worst.mass = std::max(worst.mass, relativeDifference(m_pin, m_mj));
      worst.bias = std::max(worst.bias, relativeDifference(b_pin, b_mj));
      worst.rnea = std::max(worst.rnea, relativeDifference(t_pin, t_mj));
    }
    std::cout << file << ", Pinocchio against MuJoCo: max relative difference M " << worst.mass
              << ", bias " << worst.bias << ", inverse dynamics " << worst.rnea << "\n";
    EXPECT_LT(worst.mass, 1e-9) << file;
    EXPECT_LT(worst.bias, 1e-9) << file;
    EXPECT_LT(worst.rnea, 1e-9) << file;
  }
}

TEST(PinocchioCrossCheck, AgreesWithKdlOnEveryTestUrdf) {
  for (const std::string& file : testRobots()) {
    PinocchioModel pin(file);
    const KdlArm arm = kdlArmOf(file);
    const int n = pin.dof();
    ASSERT_EQ(static_cast<int>(arm.chain.getNrOfJoints()), n) << file;
    const KDL::Vector gravity(0.0, 0.0, -9.81);
    KDL::ChainDynParam dynamics(arm.chain, gravity);
    KDL::ChainIdSolver_RNE rne(arm.chain, gravity);
    std::mt19937 rng(12);
    Worst worst;
    Matrix m_pin(n, n), m_kdl(n, n);
    Vector b_pin(n), b_kdl(n), t_pin(n), t_kdl(n);
    for (int k = 0; k < 200; ++k) {
      const Vector q = testing::uniform(rng, n, -2.0, 2.0);
      const Vector v = testing::uniform(rng, n, -3.0, 3.0);
      const Vector a = testing::uniform(rng, n, -5.0, 5.0);
      KDL::JntArray kq(n), kv(n), ka(n), coriolis(n), grav(n), torques(n);
      KDL::JntSpaceInertiaMatrix h(n);
      for (int i = 0; i < n; ++i) kq(i) = q[i], kv(i) = v[i], ka(i) = a[i];
      ASSERT_EQ(dynamics.JntToMass(kq, h), 0);
      ASSERT_EQ(dynamics.JntToCoriolis(kq, kv, coriolis), 0);
      ASSERT_EQ(dynamics.JntToGravity(kq, grav), 0);
      KDL::Wrenches no_wrenches(arm.chain.getNrOfSegments(), KDL::Wrench::Zero());
      ASSERT_GE(rne.CartToJnt(kq, kv, ka, no_wrenches, torques), 0);
      for (int i = 0; i < n; ++i) {
        const double damping = arm.damping[i] * v[i];  // KDL has no joint damping
        b_kdl[i] = coriolis(i) + grav(i) + damping;
        t_kdl[i] = torques(i) + damping;
        for (int j = 0; j < n; ++j) m_kdl(i, j) = h(i, j);
      }
      pin.massMatrix(q, m_pin);
      pin.bias(q, v, b_pin);
      pin.inverseDynamics(q, v, a, t_pin);
      worst.mass = std::max(worst.mass, relativeDifference(m_pin, m_kdl));
      worst.bias = std::max(worst.bias, relativeDifference(b_pin, b_kdl));
      worst.rnea = std::max(worst.rnea, relativeDifference(t_pin, t_kdl));
    }
    std::cout << file << ", Pinocchio against KDL: max relative difference M " << worst.mass
              << ", bias " << worst.bias << ", inverse dynamics " << worst.rnea << "\n";
    EXPECT_LT(worst.mass, 1e-9) << file;
    EXPECT_LT(worst.bias, 1e-9) << file;
    EXPECT_LT(worst.rnea, 1e-9) << file;
  }
}

TEST(PinocchioModel, AbaInvertsRnea) {
  for (const std::string& file : testRobots()) {
    PinocchioModel pin(file);
    const int n = pin.dof();
    std::mt19937 rng(13);
    double worst = 0.0;
    Vector tau(n), a_back(n);
    for (int k = 0; k < 200; ++k) {
      const Vector q = testing::uniform(rng, n, -2.0, 2.0);
      const Vector v = testing::uniform(rng, n, -3.0, 3.0);
      const Vector a = testing::uniform(rng, n, -5.0, 5.0);
      pin.inverseDynamics(q, v, a, tau);
      ASSERT_EQ(pin.forwardDynamics(q, v, tau, a_back), Status::kOk);
      worst = std::max(worst, (a_back - a).cwiseAbs().maxCoeff() / a.cwiseAbs().maxCoeff());
    }
    EXPECT_LT(worst, 1e-9) << file;
  }
}

TEST(PinocchioModel, MassMatrixIsSymmetricAndBiasIncludesDamping) {
  const std::string file = sourceFile("tests/pinocchio/data/damped_arm.urdf");
  PinocchioModel pin(file);
  ASSERT_EQ(pin.dof(), 3);
  EXPECT_EQ(pin.damping(), Eigen::Vector3d(2.0, 0.5, 0.1));
  Matrix mass(3, 3);
  const Vector q = Eigen::Vector3d(0.1, -0.7, 2.5);
  pin.massMatrix(q, mass);
  EXPECT_EQ(mass, mass.transpose());  // exactly: the lower triangle is a copy
  // bias(q, v) - bias(q, -v) = 2 damping v: the velocity-quadratic terms cancel.
  const Vector v = Eigen::Vector3d(0.3, -0.2, 0.5);
  Vector plus(3), minus(3);
  pin.bias(q, v, plus);
  pin.bias(q, -v, minus);
  const Vector expected = 2.0 * pin.damping().cwiseProduct(v);
  EXPECT_LT((plus - minus - expected).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(PinocchioModel, TheFourCallsAllocateNothing) {
  for (const std::string& file : testRobots()) {
    PinocchioModel pin(file);
    const int n = pin.dof();
    const Vector q = Vector::LinSpaced(n, 0.1, 0.9), v = Vector::LinSpaced(n, -1, 1);
    const Vector a = Vector::LinSpaced(n, 2, -2);
    Vector tau(n), bias(n), a_out(n);
    Matrix mass(n, n);
    safetwist::testing::AllocationScope counter;
    pin.inverseDynamics(q, v, a, tau);
    pin.massMatrix(q, mass);
    pin.bias(q, v, bias);
    const Status status = pin.forwardDynamics(q, v, tau, a_out);
    EXPECT_EQ(counter.count(), 0u) << file;
    EXPECT_EQ(status, Status::kOk);
  }
}

TEST(PinocchioModel, CloneComputesTheSame) {
  PinocchioModel pin(sourceFile("models/panda.urdf"));
  const std::unique_ptr<model::DynamicsModel> copy = pin.clone();
  const Vector q = Vector::LinSpaced(7, -0.5, 0.5), v = Vector::LinSpaced(7, 1, -1);
  Vector a(7), b(7);
  pin.bias(q, v, a);
  copy->bias(q, v, b);
  EXPECT_EQ(a, b);
  EXPECT_EQ(copy->name(), "pinocchio:panda");
}

TEST(PinocchioModel, NonFiniteInputGivesNonFiniteOutputAndStatus) {
  PinocchioModel pin(sourceFile("models/panda.urdf"));
  Vector q = Vector::Zero(7), v = Vector::Zero(7), tau = Vector::Zero(7), a(7);
  q[2] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(pin.forwardDynamics(q, v, tau, a), Status::kNonFiniteInput);
  pin.bias(q, v, tau);
  EXPECT_FALSE(tau.allFinite());
}

// ---- what the loader refuses, and describeUrdf ---------------------------------------------

void expectConfigError(const std::string& file, const std::vector<std::string>& parts) {
  try {
    PinocchioModel model(file);
    ADD_FAILURE() << file << " loaded";
  } catch (const ConfigError& e) {
    const std::string message = e.what();
    for (const std::string& part : parts) {
      EXPECT_NE(message.find(part), std::string::npos) << message << "\nexpected: " << part;
    }
  }
}

TEST(PinocchioModel, RefusesFloatingPlanarAndMalformedFilesNamingWhat) {
  const std::string data = sourceFile("tests/pinocchio/data/");
  expectConfigError(data + "floating.urdf",
                    {"floating.urdf: joint 'base_float' is a floating joint",
                     "only revolute, continuous and prismatic"});
  expectConfigError(data + "planar.urdf", {"planar.urdf: joint 'table' is a planar joint"});
  expectConfigError(data + "no_such.urdf", {"no_such.urdf: cannot load: no such file"});
  expectConfigError(sourceFile("models/planar3r_paper.xml"), {"planar3r_paper.xml: cannot load: "});
  expectConfigError(data + "only_fixed.urdf", {"expected at least one moving joint, got 0"});
}

TEST(DescribeUrdf, JointsLimitsBodiesAndSites) {
  const model::RobotDescription d =
      describeUrdf(sourceFile("tests/pinocchio/data/damped_arm.urdf"));
  EXPECT_EQ(d.format, "URDF");
  ASSERT_EQ(d.joints.size(), 3u);
  EXPECT_EQ(d.joints[0].name, "slide");
  EXPECT_EQ(d.joints[0].type, "slide");
  EXPECT_EQ(d.joints[0].lower, -0.5);
  EXPECT_EQ(d.joints[0].upper, 0.4);
  EXPECT_EQ(d.joints[0].velocity_limit, 1.5);
  EXPECT_EQ(d.joints[0].effort_limit, 200.0);
  EXPECT_EQ(d.joints[1].type, "hinge");
  EXPECT_EQ(d.joints[1].lower, -2.0);
  EXPECT_EQ(d.joints[1].upper, 1.5);
  // The continuous joint: no position limits (not Pinocchio's +-1.01 on cos and sin).
  EXPECT_EQ(d.joints[2].name, "wrist");
  EXPECT_EQ(d.joints[2].lower, -model::kUnlimited);
  EXPECT_EQ(d.joints[2].upper, model::kUnlimited);
  EXPECT_FALSE(d.joints[2].hasPositionLimits());
  EXPECT_EQ(d.joints[2].velocity_limit, 4.0);
  EXPECT_EQ(d.joints[2].effort_limit, 5.0);
  // Links with their own masses (the fixed-joint hand too); tcp is a site of hand.
  std::vector<std::string> names;
  for (const model::BodyDescription& b : d.bodies) names.push_back(b.name);
  EXPECT_EQ(names, (std::vector<std::string>{"base", "carriage", "upper_arm", "forearm", "hand"}));
  EXPECT_EQ(d.bodies[0].parent, "");
  EXPECT_EQ(d.bodies[4].parent, "forearm");
  EXPECT_DOUBLE_EQ(d.totalMass(), 3.0 + 1.5 + 0.8 + 0.4);
  ASSERT_EQ(d.sites.size(), 1u);
  EXPECT_EQ(d.sites[0].name, "tcp");
  EXPECT_EQ(d.sites[0].body, "hand");
}

TEST(DescribeUrdf, AJointWithoutLimitIsUnlimited) {
  // planar3r_urdf.xml: continuous joints without <limit>.
  const model::RobotDescription d = describeUrdf(sourceFile("tests/mujoco/data/planar3r_urdf.xml"));
  ASSERT_EQ(d.joints.size(), 3u);
  for (const model::JointDescription& j : d.joints) {
    EXPECT_EQ(j.lower, -model::kUnlimited) << j.name;
    EXPECT_EQ(j.upper, model::kUnlimited) << j.name;
    EXPECT_EQ(j.velocity_limit, model::kUnlimited) << j.name;
    EXPECT_EQ(j.effort_limit, model::kUnlimited) << j.name;
  }
}

}  // namespace
}  // namespace safetwist::pinocchio
