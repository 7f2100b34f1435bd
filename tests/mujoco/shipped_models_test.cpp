// The robot files shipped in models/ (issue 6), loaded through MujocoModel.

#include <cmath>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "safetwist/model/planar3r_lumped.hpp"
#include "safetwist/mujoco/mujoco_model.hpp"

#include "support/random.hpp"

namespace safetwist::mujoco {
namespace {

std::string modelFile(const std::string& name) {
  return std::string(SAFETWIST_SOURCE_DIR) + "/models/" + name;
}

/// max |x - reference| / max |reference| over random states, for M, bias and ID.
struct Worst {
  double mass = 0.0, bias = 0.0, inverse = 0.0;
};
Worst compare(model::DynamicsModel& a, model::DynamicsModel& b, double q_range, unsigned seed) {
  std::mt19937 rng(seed);
  const int n = a.dof();
  Worst w;
  Matrix ma(n, n), mb(n, n);
  Vector ba(n), bb(n), ta(n), tb(n);
  auto rel = [](const Matrix& x, const Matrix& ref) {
    return (x - ref).cwiseAbs().maxCoeff() / std::max(ref.cwiseAbs().maxCoeff(), 1e-300);
  };
  for (int k = 0; k < 200; ++k) {
    const Vector q = testing::uniform(rng, n, -q_range, q_range);
    const Vector v = testing::uniform(rng, n, -2.0, 2.0);
    const Vector acc = testing::uniform(rng, n, -10.0, 10.0);
    a.massMatrix(q, ma);
    b.massMatrix(q, mb);
    a.bias(q, v, ba);
    b.bias(q, v, bb);
    a.inverseDynamics(q, v, acc, ta);
    b.inverseDynamics(q, v, acc, tb);
    w.mass = std::max(w.mass, rel(ma, mb));
    w.bias = std::max(w.bias, rel(ba, bb));
    w.inverse = std::max(w.inverse, rel(ta, tb));
  }
  return w;
}

TEST(ShippedModels, ThePapersArmInMjcfIsThePapersLumpedModel) {
  // models/planar3r_paper.xml was derived from the paper's th and friction: M, the bias
  // (C q' + F, no gravity in the horizontal plane) and inverse dynamics agree to 1e-9.
  MujocoModel mujoco(modelFile("planar3r_paper.xml"));
  model::Planar3rLumped lumped = model::Planar3rLumped::paper();
  const Worst w = compare(mujoco, lumped, M_PI, 1);
  EXPECT_LT(w.mass, 1e-9);
  EXPECT_LT(w.bias, 1e-9);
  EXPECT_LT(w.inverse, 1e-9);
}

TEST(ShippedModels, PandaUrdfAndMjcfAgree) {
  // The same kinematics and Gaz et al. inertials in both files. panda.xml stores each
  // inertia's principal axes (models/README.md), the URDF the full tensor, which MuJoCo
  // diagonalises at load: MuJoCo 2.2.2 did so to about 1e-7 per entry (this test allowed
  // 1e-6), MuJoCo 4.1 to rounding (3e-15 relative), so 1e-9 as for the planar files.
  MujocoModel mjcf(modelFile("panda.xml"));
  MujocoModel urdf(modelFile("panda.urdf"));
  ASSERT_EQ(mjcf.dof(), 7);
  ASSERT_EQ(urdf.dof(), 7);
  const Worst w = compare(mjcf, urdf, 1.5, 2);
  EXPECT_LT(w.mass, 1e-9);
  EXPECT_LT(w.bias, 1e-9);
  EXPECT_LT(w.inverse, 1e-9);
  // Gravity acts on the Panda: at q = 0 joint 2 carries the weight of the arm ahead of it
  // (a few N m), and joint 1 (a vertical axis) carries nothing.
  Vector g(7);
  mjcf.bias(Vector::Zero(7), Vector::Zero(7), g);
  EXPECT_NEAR(g[0], 0.0, 1e-9);
  EXPECT_GT(std::abs(g[1]), 0.1);
}

}  // namespace
}  // namespace safetwist::mujoco
