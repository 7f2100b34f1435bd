#pragma once
// Fault injection for the non-finite tests (issue 7): a model, a trajectory and a position
// barrier that wrap a real one and, while their Poison is on, overwrite one entry of one of
// their outputs with a chosen value (NaN, +Inf, -Inf). The Poison is shared (clones see
// the same switch), so a test can turn it on after the wrapped object was moved into a
// controller, a safety stage or a simulator.

#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <utility>

#include "safetwist/model/dynamics_model.hpp"
#include "safetwist/safety/position_barrier.hpp"
#include "safetwist/trajectory/trajectory.hpp"

namespace safetwist::testing {

struct Poison {
  bool on = false;
  double value = std::numeric_limits<double>::quiet_NaN();
  int entry = 0;  // 0-based joint (the mass matrix: the diagonal entry (entry, entry))
};

/// Which output of a model, trajectory or barrier the poison overwrites.
enum class PoisonedOutput {
  kInverseDynamics,  // model: tau of inverseDynamics()
  kMassMatrix,       // model: M(entry, entry)
  kBias,             // model: bias()
  kPosition,         // trajectory: q_d;    barrier: value()
  kVelocity,         // trajectory: q_d';   barrier: gradient()
  kAcceleration,     // trajectory: q_d'';  barrier: curvature()
};

class PoisonedModel final : public model::DynamicsModel {
 public:
  PoisonedModel(std::unique_ptr<model::DynamicsModel> inner, std::shared_ptr<Poison> poison,
                PoisonedOutput which)
      : DynamicsModel(inner->dof()),
        inner_(std::move(inner)),
        poison_(std::move(poison)),
        which_(which) {}

  std::string name() const override { return "poisoned_" + inner_->name(); }
  void inverseDynamics(ConstVectorRef q, ConstVectorRef v, ConstVectorRef a,
                       VectorRef tau) noexcept override {
    inner_->inverseDynamics(q, v, a, tau);
    if (active(PoisonedOutput::kInverseDynamics)) tau[poison_->entry] = poison_->value;
  }
  void massMatrix(ConstVectorRef q, MatrixRef mass) noexcept override {
    inner_->massMatrix(q, mass);
    if (active(PoisonedOutput::kMassMatrix)) mass(poison_->entry, poison_->entry) = poison_->value;
  }
  void bias(ConstVectorRef q, ConstVectorRef v, VectorRef b) noexcept override {
    inner_->bias(q, v, b);
    if (active(PoisonedOutput::kBias)) b[poison_->entry] = poison_->value;
  }
  std::unique_ptr<model::DynamicsModel> clone() const override {
    return std::make_unique<PoisonedModel>(inner_->clone(), poison_, which_);
  }

 private:
  bool active(PoisonedOutput output) const noexcept { return poison_->on && which_ == output; }

  std::unique_ptr<model::DynamicsModel> inner_;
  std::shared_ptr<Poison> poison_;
  PoisonedOutput which_;
};

class PoisonedTrajectory final : public trajectory::Trajectory {
 public:
  PoisonedTrajectory(std::unique_ptr<trajectory::Trajectory> inner, std::shared_ptr<Poison> poison,
                     PoisonedOutput which)
      : inner_(std::move(inner)), poison_(std::move(poison)), which_(which) {}

  int dof() const noexcept override { return inner_->dof(); }
  void sample(double t, VectorRef q, VectorRef v, VectorRef a) const noexcept override {
    inner_->sample(t, q, v, a);
    if (!poison_->on) return;
    VectorRef& out = which_ == PoisonedOutput::kPosition   ? q
                     : which_ == PoisonedOutput::kVelocity ? v
                                                           : a;
    out[poison_->entry] = poison_->value;
  }
  std::unique_ptr<trajectory::Trajectory> clone() const override {
    return std::make_unique<PoisonedTrajectory>(inner_->clone(), poison_, which_);
  }

 private:
  std::unique_ptr<trajectory::Trajectory> inner_;
  std::shared_ptr<Poison> poison_;
  PoisonedOutput which_;
};

/// h(q) = limit - q_0 (a half-space on joint 0, the same as a linear constraint), with its
/// value, gradient or curvature poisoned.
class PoisonedBarrier final : public safety::PositionBarrier {
 public:
  PoisonedBarrier(int dof, double limit, std::shared_ptr<Poison> poison, PoisonedOutput which)
      : dof_(dof), limit_(limit), poison_(std::move(poison)), which_(which) {}

  int dof() const noexcept override { return dof_; }
  double value(ConstVectorRef q) const noexcept override {
    return active(PoisonedOutput::kPosition) ? poison_->value : limit_ - q[0];
  }
  void gradient(ConstVectorRef, VectorRef g) const noexcept override {
    g.setZero();
    g[0] = -1.0;
    if (active(PoisonedOutput::kVelocity)) g[poison_->entry] = poison_->value;
  }
  double curvature(ConstVectorRef, ConstVectorRef) const noexcept override {
    return active(PoisonedOutput::kAcceleration) ? poison_->value : 0.0;
  }
  std::unique_ptr<safety::PositionBarrier> clone() const override {
    return std::make_unique<PoisonedBarrier>(*this);
  }

 private:
  bool active(PoisonedOutput output) const noexcept { return poison_->on && which_ == output; }

  int dof_;
  double limit_;
  std::shared_ptr<Poison> poison_;
  PoisonedOutput which_;
};

}  // namespace safetwist::testing
