#include "safetwist/model/planar_arm.hpp"

#include <cmath>
#include <iterator>
#include <sstream>
#include <utility>

#include "safetwist/common/error.hpp"
#include "safetwist/model/model_entry.hpp"

namespace safetwist::model {
namespace {

// 2-D cross product (z component): a x b = a_x b_y - a_y b_x.
inline double cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) noexcept {
  return a.x() * b.y() - a.y() * b.x();
}

// e rotated by +90 degrees: d/dphi (cos phi, sin phi) = (-sin phi, cos phi).
inline Eigen::Vector2d perpendicular(const Eigen::Vector2d& e) noexcept { return {-e.y(), e.x()}; }

void checkLinkVector(const std::string& what, const Vector& values, long n) {
  checkSize("planar_arm." + what, values.size(), n, "one per link");
}

enum class Sign { kPositive, kNonNegative, kAny };

void checkEntries(const std::string& what, const Vector& values, Sign sign) {
  for (Eigen::Index i = 0; i < values.size(); ++i) {
    const double x = values[i];
    const bool ok =
        std::isfinite(x) && (sign == Sign::kAny || (sign == Sign::kPositive && x > 0.0) ||
                             (sign == Sign::kNonNegative && x >= 0.0));
    if (!ok) {
      const char* expected = sign == Sign::kPositive      ? "a finite value > 0"
                             : sign == Sign::kNonNegative ? "a finite value >= 0"
                                                          : "a finite value";
      throw ConfigError("planar_arm." + what + "[" + std::to_string(i + 1) + "]: expected " +
                        expected + ", got " + formatNumber(x));
    }
  }
}

// Validates and normalises (empty friction -> zeros). Returns the validated copy.
PlanarArmParameters validated(const PlanarArmParameters& p) {
  const long n = p.masses.size();
  if (n < 1) {
    throw ConfigError("planar_arm.masses: expected at least one link, got 0 values");
  }
  checkLinkVector("lengths", p.lengths, n);
  checkLinkVector("com_distances", p.com_distances, n);
  checkLinkVector("inertias", p.inertias, n);
  checkEntries("masses", p.masses, Sign::kPositive);
  checkEntries("lengths", p.lengths, Sign::kPositive);
  checkEntries("com_distances", p.com_distances, Sign::kAny);
  // I_i > 0 keeps M positive definite for every q: the rotational part of the kinetic
  // energy, sum_i I_i (v_1 + ... + v_i)^2 / 2, vanishes only at v = 0.
  checkEntries("inertias", p.inertias, Sign::kPositive);
  if (!p.gravity.allFinite()) {
    throw ConfigError("planar_arm.gravity: expected 2 finite values, got (" +
                      formatNumber(p.gravity.x()) + ", " + formatNumber(p.gravity.y()) + ")");
  }
  PlanarArmParameters out = p;
  if (out.viscous_friction.size() == 0) out.viscous_friction = Vector::Zero(n);
  if (out.coulomb_friction.size() == 0) out.coulomb_friction = Vector::Zero(n);
  checkLinkVector("viscous_friction", out.viscous_friction, n);
  checkLinkVector("coulomb_friction", out.coulomb_friction, n);
  checkEntries("viscous_friction", out.viscous_friction, Sign::kNonNegative);
  checkEntries("coulomb_friction", out.coulomb_friction, Sign::kNonNegative);
  return out;
}

}  // namespace

PlanarArm::PlanarArm(const PlanarArmParameters& parameters)
    : PlanarArm(validated(parameters), ValidatedTag{}) {}

PlanarArm::PlanarArm(PlanarArmParameters validated_parameters, ValidatedTag)
    : DynamicsModel(static_cast<int>(validated_parameters.masses.size())),
      parameters_(std::move(validated_parameters)),
      directions_(2, dof()),
      com_accelerations_(2, dof()),
      angular_accelerations_(dof()),
      zero_(Vector::Zero(dof())),
      unit_(Vector::Zero(dof())) {}

void PlanarArm::computeDirections(ConstVectorRef q) noexcept {
  double phi = 0.0;
  for (int i = 0; i < dof(); ++i) {
    phi += q[i];  // absolute angle phi_i = q_1 + ... + q_i
    directions_(0, i) = std::cos(phi);
    directions_(1, i) = std::sin(phi);
  }
}

void PlanarArm::newtonEuler(ConstVectorRef v, ConstVectorRef a,
                            const Eigen::Vector2d& base_acceleration, VectorRef tau) noexcept {
  const Vector& m = parameters_.masses;
  const Vector& l = parameters_.lengths;
  const Vector& lc = parameters_.com_distances;
  const Vector& inertia = parameters_.inertias;
  const int n = dof();

  // Forward pass. Angular velocity/acceleration of link i are partial sums of v and a. A
  // point at distance r along link i from its origin o_i accelerates as
  //   a_o + alpha r e_perp - omega^2 r e.
  // Starting from a_o1 = -gravity folds gravity into the inertial forces.
  double omega = 0.0;
  double alpha = 0.0;
  Eigen::Vector2d origin_acceleration = base_acceleration;
  for (int i = 0; i < n; ++i) {
    omega += v[i];
    alpha += a[i];
    const Eigen::Vector2d e = directions_.col(i);
    const Eigen::Vector2d tangential = alpha * perpendicular(e) - omega * omega * e;
    com_accelerations_.col(i) = origin_acceleration + lc[i] * tangential;
    origin_acceleration += l[i] * tangential;
    angular_accelerations_[i] = alpha;
  }

  // Backward pass. f_i is the force and n_i the moment that link i-1 exerts on link i at
  // joint i; f_{n+1} = 0, n_{n+1} = 0.
  //   Newton:              f_i = f_{i+1} + m_i a_ci
  //   Euler about joint i: n_i = n_{i+1} + I_i alpha_i + m_i lc_i e_i x a_ci + l_i e_i x f_{i+1}
  Eigen::Vector2d force = Eigen::Vector2d::Zero();
  double moment = 0.0;
  for (int i = n - 1; i >= 0; --i) {
    const Eigen::Vector2d e = directions_.col(i);
    const Eigen::Vector2d com_acceleration = com_accelerations_.col(i);
    moment += inertia[i] * angular_accelerations_[i] + m[i] * lc[i] * cross(e, com_acceleration) +
              l[i] * cross(e, force);
    force += m[i] * com_acceleration;
    tau[i] = moment;
  }
}

void PlanarArm::addFriction(ConstVectorRef v, VectorRef tau) const noexcept {
  for (int i = 0; i < dof(); ++i) {
    tau[i] += parameters_.viscous_friction[i] * v[i] + parameters_.coulomb_friction[i] * sgn(v[i]);
  }
}

void PlanarArm::inverseDynamics(ConstVectorRef q, ConstVectorRef v, ConstVectorRef a,
                                VectorRef tau) noexcept {
  computeDirections(q);
  newtonEuler(v, a, -parameters_.gravity, tau);
  addFriction(v, tau);
}

void PlanarArm::massMatrix(ConstVectorRef q, MatrixRef mass) noexcept {
  computeDirections(q);
  const Eigen::Vector2d no_gravity = Eigen::Vector2d::Zero();
  for (int j = 0; j < dof(); ++j) {
    unit_[j] = 1.0;
    newtonEuler(zero_, unit_, no_gravity, mass.col(j));
    unit_[j] = 0.0;
  }
  // Column j of the pass gives M_ij for every i; keep the lower triangle and mirror it so
  // that M is exactly symmetric.
  for (int j = 0; j < dof(); ++j) {
    for (int i = 0; i < j; ++i) mass(i, j) = mass(j, i);
  }
}

void PlanarArm::bias(ConstVectorRef q, ConstVectorRef v, VectorRef bias) noexcept {
  computeDirections(q);
  newtonEuler(v, zero_, -parameters_.gravity, bias);
  addFriction(v, bias);
}

std::unique_ptr<DynamicsModel> PlanarArm::clone() const {
  return std::make_unique<PlanarArm>(*this);
}

double PlanarArm::kineticEnergy(ConstVectorRef q, ConstVectorRef v) const noexcept {
  // p_ci' = p_oi' + omega_i lc_i e_perp,i ;  p_o(i+1)' = p_oi' + omega_i l_i e_perp,i.
  const PlanarArmParameters& p = parameters_;
  double phi = 0.0;
  double omega = 0.0;
  Eigen::Vector2d origin_velocity = Eigen::Vector2d::Zero();
  double energy = 0.0;
  for (int i = 0; i < dof(); ++i) {
    phi += q[i];
    omega += v[i];
    const Eigen::Vector2d e_perp(-std::sin(phi), std::cos(phi));
    const Eigen::Vector2d com_velocity = origin_velocity + omega * p.com_distances[i] * e_perp;
    energy += 0.5 * (p.masses[i] * com_velocity.squaredNorm() + p.inertias[i] * omega * omega);
    origin_velocity += omega * p.lengths[i] * e_perp;
  }
  return energy;
}

double PlanarArm::potentialEnergy(ConstVectorRef q) const noexcept {
  const PlanarArmParameters& p = parameters_;
  double phi = 0.0;
  Eigen::Vector2d origin = Eigen::Vector2d::Zero();
  double energy = 0.0;
  for (int i = 0; i < dof(); ++i) {
    phi += q[i];
    const Eigen::Vector2d e(std::cos(phi), std::sin(phi));
    energy -= p.masses[i] * p.gravity.dot(origin + p.com_distances[i] * e);
    origin += p.lengths[i] * e;
  }
  return energy;
}

Eigen::Vector2d PlanarArm::endEffectorPosition(ConstVectorRef q) const noexcept {
  double phi = 0.0;
  Eigen::Vector2d tip = Eigen::Vector2d::Zero();
  for (int i = 0; i < dof(); ++i) {
    phi += q[i];
    tip += parameters_.lengths[i] * Eigen::Vector2d(std::cos(phi), std::sin(phi));
  }
  return tip;
}

namespace {

using Bound = DynamicsModel::ParameterBound;

// The parameter kinds of PlanarArm, in parameterNames() order, with their constraints (as
// in validated(): I_i > 0 keeps M positive definite for every q).
struct ParameterKind {
  const char* name;
  Vector PlanarArmParameters::*values;
  Bound bound;
};
constexpr ParameterKind kParameterKinds[] = {
    {"mass", &PlanarArmParameters::masses, Bound::kPositive},
    {"com_distance", &PlanarArmParameters::com_distances, Bound::kAny},
    {"inertia", &PlanarArmParameters::inertias, Bound::kPositive},
    {"viscous_friction", &PlanarArmParameters::viscous_friction, Bound::kNonNegative},
    {"coulomb_friction", &PlanarArmParameters::coulomb_friction, Bound::kNonNegative},
};

}  // namespace

std::vector<std::string> PlanarArm::parameterNames() const {
  std::vector<std::string> names;
  for (const ParameterKind& kind : kParameterKinds) {
    for (int i = 1; i <= dof(); ++i) {
      names.push_back(std::string(kind.name) + "_" + std::to_string(i));
    }
  }
  return names;
}

Vector PlanarArm::parameters() const {
  const int n = dof();
  Vector p(static_cast<Eigen::Index>(std::size(kParameterKinds)) * n);
  Eigen::Index offset = 0;
  for (const ParameterKind& kind : kParameterKinds) {
    p.segment(offset, n) = parameters_.*kind.values;
    offset += n;
  }
  return p;
}

std::unique_ptr<DynamicsModel> PlanarArm::withParameters(ConstVectorRef p) const {
  checkParameterCount(p);
  const std::vector<std::string> names = parameterNames();
  const int n = dof();
  PlanarArmParameters changed = parameters_;  // lengths and gravity stay
  Eigen::Index offset = 0;
  for (const ParameterKind& kind : kParameterKinds) {
    for (int i = 0; i < n; ++i) {
      checkParameterValue(names[static_cast<std::size_t>(offset + i)], p[offset + i], kind.bound);
    }
    changed.*kind.values = p.segment(offset, n);
    offset += n;
  }
  return std::make_unique<PlanarArm>(changed);
}

PlanarArm PlanarArm::withScaledInertia(double k) const {
  requirePositiveFactor("planar_arm.withScaledInertia", k);
  PlanarArmParameters scaled = parameters_;
  scaled.masses *= k;
  scaled.inertias *= k;
  return PlanarArm(scaled);
}

/// The most joints a planar_arm of a scenario may have (the length of `masses`): a bound
/// checked on the list's length before anything is built from it.
constexpr int kMaxPlanarArmJoints = 64;

ModelEntry planarArmEntry() {
  ModelEntry e;
  e.name = "planar_arm";
  e.summary = "an n-link planar revolute arm from physical link parameters";
  e.documentation =
      "An n-link planar revolute arm described by physical parameters; its inverse dynamics "
      "uses recursive Newton-Euler. n is the length of `masses` (at most " +
      std::to_string(kMaxPlanarArmJoints) +
      "). q_i is the angle of link i relative to link i-1; F_i = f_v,i q_i' + f_c,i sgn(q_i'), "
      "with sgn(0) = 0.";
  e.schema = ParameterSchema({
      {.key = "masses",
       .shape = ParameterShape::kList,
       .range = ParameterRange::positive(),
       .size = kMaxPlanarArmJoints,
       .unit = "kg",
       .text = "m_i; their number is n"},
      {.key = "lengths",
       .shape = ParameterShape::kJointList,
       .range = ParameterRange::positive(),
       .unit = "m",
       .text = "l_i, from joint i to joint i+1"},
      {.key = "com_distances",
       .shape = ParameterShape::kJointList,
       .unit = "m",
       .text = "lc_i: the centre of mass along link i, measured from joint i"},
      {.key = "inertias",
       .shape = ParameterShape::kJointList,
       .range = ParameterRange::positive(),
       .unit = "kg m^2",
       .text = "I_i, about the centre of mass"},
      {.key = "gravity",
       .shape = ParameterShape::kFixedList,
       .presence = ParameterPresence::kDefault,
       .default_list = Eigen::Vector2d::Zero(),
       .size = 2,
       .unit = "m/s^2",
       .text = "x and y in the arm's plane; [0, -9.81] is a vertical plane with y up"},
      {.key = "viscous_friction",
       .shape = ParameterShape::kPerJoint,
       .presence = ParameterPresence::kDefault,
       .default_number = 0.0,
       .range = ParameterRange::nonNegative(),
       .unit = "N m s/rad",
       .text = "f_v,i"},
      {.key = "coulomb_friction",
       .shape = ParameterShape::kPerJoint,
       .presence = ParameterPresence::kDefault,
       .default_number = 0.0,
       .range = ParameterRange::nonNegative(),
       .unit = "N m",
       .text = "f_c,i"},
  });
  e.dof_source = DofSource::kListLength;
  e.planar = true;  // a planar revolute chain: `workspace:` applies
  e.dof_key = "masses";
  e.example.setVector("masses", Vector::Constant(3, 1.0));
  e.example.setVector("lengths", Vector::Constant(3, 0.5));
  e.example.setVector("com_distances", Vector::Constant(3, 0.25));
  e.example.setVector("inertias", Vector::Constant(3, 0.02));
  e.make = [](const ParameterValues& v, const ModelContext&) -> BuiltModel {
    PlanarArmParameters p;
    p.masses = v.vector("masses");
    p.lengths = v.vector("lengths");
    p.com_distances = v.vector("com_distances");
    p.inertias = v.vector("inertias");
    p.gravity = v.vector("gravity");
    p.viscous_friction = v.vector("viscous_friction");
    p.coulomb_friction = v.vector("coulomb_friction");
    return {std::make_unique<PlanarArm>(p), "planar_arm"};
  };
  return e;
}

}  // namespace safetwist::model
