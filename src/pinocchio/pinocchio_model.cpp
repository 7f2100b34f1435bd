// PinocchioModel and describeUrdf: the one translation unit of safetwist that includes
// Pinocchio's headers (slow to compile; the algorithms themselves are Pinocchio's explicit
// instantiations for double, called here with plain Eigen::VectorXd arguments so that no
// other instantiation is compiled).

#include "safetwist/pinocchio/pinocchio_model.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

#include <console_bridge/console.h>
#include <pinocchio/algorithm/aba.hpp>
#include <pinocchio/algorithm/crba.hpp>
#include <pinocchio/algorithm/rnea.hpp>
#include <pinocchio/parsers/urdf.hpp>
#include <urdf_parser/urdf_parser.h>

#include "safetwist/common/error.hpp"
#include "safetwist/common/input_file.hpp"

namespace safetwist::pinocchio {
namespace {

namespace pin = ::pinocchio;

/// The largest URDF read (as MujocoModel's limit): a robot description is kilobytes.
constexpr std::uintmax_t kMaxUrdfBytes = std::uintmax_t{16} << 20;  // 16 MiB

/// urdfdom reports its parse errors through console_bridge, which prints them to stderr by
/// default; this handler keeps them for the ConfigError instead. console_bridge's handler
/// is process-wide, hence the mutex around each parse.
class CollectingHandler final : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level < console_bridge::CONSOLE_BRIDGE_LOG_ERROR) return;
    if (!messages.empty()) messages += "; ";
    messages += text;
  }
  std::string messages;
};

std::mutex& parserMutex() {
  static std::mutex m;
  return m;
}

/// One line: the parser's message without its trailing newlines.
std::string oneLine(std::string text) {
  std::replace(text.begin(), text.end(), '\n', ' ');
  while (!text.empty() && text.back() == ' ') text.pop_back();
  return text;
}

std::string readUrdf(const std::string& file) {
  if (pathKind(file) == PathKind::kMissing) throw ConfigError(file + ": cannot load: no such file");
  return readBoundedFile(file, "URDF file", kMaxUrdfBytes);
}

/// Pinocchio's model of the URDF text, and urdfdom's tree of it (for the links' masses and
/// fixed joints, which Pinocchio merges away).
struct Parsed {
  pin::Model model;
  ::urdf::ModelInterfaceSharedPtr tree;
};

Parsed parse(const std::string& file) {
  const std::string xml = readUrdf(file);
  std::lock_guard<std::mutex> lock(parserMutex());
  CollectingHandler handler;
  console_bridge::useOutputHandler(&handler);
  Parsed parsed;
  std::string failure;
  try {
    parsed.tree = ::urdf::parseURDF(xml);
    if (parsed.tree) pin::urdf::buildModel(parsed.tree, parsed.model);
  } catch (const std::exception& e) {
    failure = e.what();
  }
  console_bridge::restorePreviousOutputHandler();
  if (!parsed.tree || !failure.empty()) {
    std::string message = handler.messages;
    if (!failure.empty()) message += (message.empty() ? "" : "; ") + failure;
    if (message.empty()) message = "not a valid URDF";
    throw ConfigError(file + ": cannot load: " + oneLine(message));
  }
  return parsed;
}

/// The URDF type of a Pinocchio joint that safetwist refuses, for the message.
std::string refusedJointKind(const pin::JointModel& joint) {
  const std::string type = joint.shortname();
  if (type == "JointModelFreeFlyer") return "floating";
  if (type == "JointModelPlanar") return "planar";
  return type;
}

bool isPrismatic(const pin::JointModel& joint) {
  const std::string type = joint.shortname();
  return type.rfind("JointModelP", 0) == 0 && type != "JointModelPlanar";
}

/// Throws unless every joint is one coordinate (revolute, prismatic: nq = nv = 1) or a
/// continuous joint (nq = 2, nv = 1), and there is at least one.
void checkJoints(const pin::Model& model, const std::string& file) {
  for (pin::JointIndex j = 1; j < static_cast<pin::JointIndex>(model.njoints); ++j) {
    const pin::JointModel& joint = model.joints[j];
    const bool one = joint.nq() == 1 && joint.nv() == 1;
    const bool continuous = joint.nq() == 2 && joint.nv() == 1;
    if (!one && !continuous) {
      throw ConfigError(file + ": joint '" + model.names[j] + "' is a " + refusedJointKind(joint) +
                        " joint; only revolute, continuous and prismatic joints are supported "
                        "(fixed joints are merged)");
    }
  }
  if (model.nv < 1) throw ConfigError(file + ": expected at least one moving joint, got 0");
}

/// +-infinity for Pinocchio's "no limit" (it keeps +-max or inf where the file has none).
double limitValue(double x) {
  constexpr double kHuge = 1e300;
  if (std::isnan(x)) return model::kUnlimited;
  if (x >= kHuge) return model::kUnlimited;
  if (x <= -kHuge) return -model::kUnlimited;
  return x;
}

}  // namespace

struct PinocchioModel::Impl {
  pin::Model model;
  pin::Data data;
  // Per joint i (0-based, model order): its first configuration index and whether it is a
  // continuous joint (q maps to (cos q, sin q)).
  std::vector<int> q_index;
  std::vector<char> continuous;
  Eigen::VectorXd q_pin;      // nq
  Eigen::VectorXd v, a, tau;  // nv
  Eigen::VectorXd damping;    // nv

  explicit Impl(pin::Model m) : model(std::move(m)), data(model) {
    const int n = model.nv;
    for (pin::JointIndex j = 1; j < static_cast<pin::JointIndex>(model.njoints); ++j) {
      q_index.push_back(model.joints[j].idx_q());
      continuous.push_back(model.joints[j].nq() == 2 ? 1 : 0);
    }
    q_pin = pin::neutral(model);
    v = Eigen::VectorXd::Zero(n);
    a = Eigen::VectorXd::Zero(n);
    tau = Eigen::VectorXd::Zero(n);
    damping = model.damping;
  }
  Impl(const Impl& other)
      : model(other.model),
        data(model),
        q_index(other.q_index),
        continuous(other.continuous),
        q_pin(other.q_pin),
        v(other.v),
        a(other.a),
        tau(other.tau),
        damping(other.damping) {}

  // q (one coordinate per joint) into Pinocchio's configuration.
  void setConfiguration(ConstVectorRef q) noexcept {
    const int n = static_cast<int>(q_index.size());
    for (int i = 0; i < n; ++i) {
      const int k = q_index[i];
      if (continuous[i]) {
        q_pin[k] = std::cos(q[i]);
        q_pin[k + 1] = std::sin(q[i]);
      } else {
        q_pin[k] = q[i];
      }
    }
  }
  void setState(ConstVectorRef q, ConstVectorRef vel) noexcept {
    setConfiguration(q);
    v = vel;
  }
};

int PinocchioModel::dofOf(const Impl& impl) noexcept { return impl.model.nv; }

std::unique_ptr<PinocchioModel::Impl> PinocchioModel::loadImpl(const std::string& file) {
  Parsed parsed = parse(file);
  checkJoints(parsed.model, file);
  return std::make_unique<Impl>(std::move(parsed.model));
}

PinocchioModel::PinocchioModel(const std::string& file) : PinocchioModel(file, loadImpl(file)) {}

PinocchioModel::PinocchioModel(std::string file, std::unique_ptr<Impl> impl)
    : DynamicsModel(dofOf(*impl)), file_(std::move(file)), impl_(std::move(impl)) {
  // Every moving joint must move some mass or inertia, or M is singular everywhere (MuJoCo
  // refuses such a file at compile time too); checked once at q = 0.
  const int n = dof();
  Matrix mass(n, n);
  massMatrix(Vector::Zero(n), mass);
  Eigen::LLT<Matrix> factor(mass);
  if (factor.info() != Eigen::Success || !mass.allFinite()) {
    throw ConfigError(file_ +
                      ": the mass matrix is not positive definite at q = 0 (a joint that moves "
                      "no mass or inertia?)");
  }
}

PinocchioModel::PinocchioModel(const PinocchioModel& other)
    : DynamicsModel(other), file_(other.file_), impl_(std::make_unique<Impl>(*other.impl_)) {}

PinocchioModel::~PinocchioModel() = default;

std::string PinocchioModel::name() const {
  return "pinocchio:" + std::filesystem::path(file_).stem().string();
}

const Vector& PinocchioModel::damping() const noexcept { return impl_->damping; }

// A non-finite input never reaches Pinocchio: its kinematics assert on NaN where assertions
// are on (e.g. TransformRevolute::se3Action's isApprox check), and the result would be NaN
// anyway. The outputs are then NaN, as for any failure.
namespace {
bool finite(ConstVectorRef x) noexcept { return x.allFinite(); }
}  // namespace

void PinocchioModel::inverseDynamics(ConstVectorRef q, ConstVectorRef v, ConstVectorRef a,
                                     VectorRef tau) noexcept {
  if (!finite(q) || !finite(v) || !finite(a)) {
    tau.setConstant(std::numeric_limits<double>::quiet_NaN());
    return;
  }
  Impl& m = *impl_;
  m.setState(q, v);
  m.a = a;
  try {
    pin::rnea(m.model, m.data, m.q_pin, m.v, m.a);
    tau = m.data.tau + m.damping.cwiseProduct(m.v);
  } catch (...) {
    ++engine_errors_;
    tau.setConstant(std::numeric_limits<double>::quiet_NaN());
  }
}

void PinocchioModel::massMatrix(ConstVectorRef q, MatrixRef mass) noexcept {
  if (!finite(q)) {
    mass.setConstant(std::numeric_limits<double>::quiet_NaN());
    return;
  }
  Impl& m = *impl_;
  m.setConfiguration(q);
  try {
    pin::crba(m.model, m.data, m.q_pin, pin::Convention::WORLD);
    // CRBA fills the upper triangle only (and leaves the rest of data.M as it was).
    const Eigen::MatrixXd& upper = m.data.M;
    const Eigen::Index n = upper.rows();
    for (Eigen::Index j = 0; j < n; ++j) {
      for (Eigen::Index i = 0; i <= j; ++i) mass(i, j) = mass(j, i) = upper(i, j);
    }
  } catch (...) {
    ++engine_errors_;
    mass.setConstant(std::numeric_limits<double>::quiet_NaN());
  }
}

void PinocchioModel::bias(ConstVectorRef q, ConstVectorRef v, VectorRef bias) noexcept {
  if (!finite(q) || !finite(v)) {
    bias.setConstant(std::numeric_limits<double>::quiet_NaN());
    return;
  }
  Impl& m = *impl_;
  m.setState(q, v);
  try {
    pin::nonLinearEffects(m.model, m.data, m.q_pin, m.v);
    bias = m.data.nle + m.damping.cwiseProduct(m.v);
  } catch (...) {
    ++engine_errors_;
    bias.setConstant(std::numeric_limits<double>::quiet_NaN());
  }
}

Status PinocchioModel::forwardDynamics(ConstVectorRef q, ConstVectorRef v, ConstVectorRef tau,
                                       VectorRef a) noexcept {
  if (!finite(q) || !finite(v) || !finite(tau)) {
    a.setConstant(std::numeric_limits<double>::quiet_NaN());
    return accelerationStatus(q, v, tau, a);  // kNonFiniteInput
  }
  Impl& m = *impl_;
  m.setState(q, v);
  m.tau = tau - m.damping.cwiseProduct(m.v);
  try {
    pin::aba(m.model, m.data, m.q_pin, m.v, m.tau, pin::Convention::WORLD);
    a = m.data.ddq;
  } catch (...) {
    ++engine_errors_;
    a.setConstant(std::numeric_limits<double>::quiet_NaN());
  }
  if (a.allFinite()) return Status::kOk;
  // Not finite: a singular M, a non-finite input or an overflow; the Cholesky path of the
  // base class tells which (and sets a = 0 for a singular M).
  return DynamicsModel::forwardDynamics(q, v, tau, a);
}

std::unique_ptr<model::DynamicsModel> PinocchioModel::clone() const {
  return std::unique_ptr<model::DynamicsModel>(new PinocchioModel(*this));
}

model::RobotDescription describeUrdf(const std::string& file) {
  Parsed parsed = parse(file);
  const pin::Model& model = parsed.model;
  checkJoints(model, file);
  model::RobotDescription d;
  d.file = file;
  d.format = "URDF";
  for (pin::JointIndex j = 1; j < static_cast<pin::JointIndex>(model.njoints); ++j) {
    const pin::JointModel& joint = model.joints[j];
    model::JointDescription out;
    out.name = model.names[j];
    out.type = isPrismatic(joint) ? "slide" : "hinge";
    if (joint.nq() == 1) {  // a continuous joint (nq = 2) has no position limits
      out.lower = limitValue(model.lowerPositionLimit[joint.idx_q()]);
      out.upper = limitValue(model.upperPositionLimit[joint.idx_q()]);
    }
    out.velocity_limit = limitValue(model.upperVelocityLimit[joint.idx_v()]);
    out.effort_limit = limitValue(model.upperEffortLimit[joint.idx_v()]);
    d.joints.push_back(std::move(out));
  }
  // Links in Pinocchio's order (its BODY frames: depth first from the root), with urdfdom's
  // data: the link's own <inertial> mass, its parent link and the joint that attaches it.
  for (const pin::Frame& frame : model.frames) {
    if (frame.type != pin::BODY) continue;
    const ::urdf::LinkConstSharedPtr link = parsed.tree->getLink(frame.name);
    if (!link) continue;
    const ::urdf::LinkConstSharedPtr parent = link->getParent();
    const std::string parent_name = parent ? parent->name : "";
    const bool fixed = link->parent_joint && link->parent_joint->type == ::urdf::Joint::FIXED;
    if (parent && fixed && !link->inertial) {
      d.sites.push_back({link->name, parent_name});
      continue;
    }
    d.bodies.push_back({link->name, parent_name, link->inertial ? link->inertial->mass : 0.0});
  }
  return d;
}

}  // namespace safetwist::pinocchio
