// What a run of a sweep changes against its scenario (issue 4): the disturbance built from
// its description with a scale and a seed, the drawn controller model, and the simulator
// that puts them together.

#include <algorithm>
#include <random>

#include "safetwist/safety/position_barrier.hpp"
#include "safetwist/scenario/scenario.hpp"
#include "safetwist/scenario/seeds.hpp"
#include "safetwist/sim/csv_number.hpp"

namespace safetwist::scenario {

std::unique_ptr<sim::Disturbance> DisturbanceSpec::build(int dof, double scale,
                                                         std::uint64_t seed) const {
  if (empty()) return nullptr;
  std::vector<std::unique_ptr<sim::Disturbance>> parts;
  if (!sines.empty()) {
    std::vector<sim::SineTerm> scaled = sines;
    for (auto& t : scaled) t.amplitude *= scale;
    parts.push_back(std::make_unique<sim::SineDisturbance>(dof, std::move(scaled)));
  }
  if (!steps.empty()) {
    std::vector<sim::StepTerm> scaled = steps;
    for (auto& t : scaled) t.amplitude *= scale;
    parts.push_back(std::make_unique<sim::StepDisturbance>(dof, std::move(scaled)));
  }
  if (random_rms.size() > 0) {
    parts.push_back(std::make_unique<sim::RandomTorqueDisturbance>(
        dof, scale * random_rms, random_bandwidth, seed, random_components));
  }
  std::unique_ptr<sim::Disturbance> sum =
      parts.size() == 1 ? std::move(parts.front())
                        : std::make_unique<sim::SumDisturbance>(dof, std::move(parts));
  if (bound) return std::make_unique<sim::NormBoundedDisturbance>(std::move(sum), *bound);
  return sum;
}

std::string DisturbanceSpec::describe() const {
  if (empty()) return "none";
  std::vector<std::string> parts;
  if (!sines.empty()) parts.push_back(std::to_string(sines.size()) + " sine term(s)");
  if (!steps.empty()) parts.push_back(std::to_string(steps.size()) + " step(s)");
  if (random_rms.size() > 0) {
    parts.push_back("random torque below " + formatNumber(random_bandwidth) + " Hz");
  }
  std::string out;
  for (const auto& p : parts) out += (out.empty() ? "" : " + ") + p;
  if (bound) out += ", bounded by " + formatNumber(*bound) + " N m";
  return out;
}

safety::ReferenceConstraintSet Scenario::generalConstraints(
    const safety::LinearConstraintSet& set) const {
  safety::ReferenceConstraintSet general(set);
  for (const WorkspacePlane& w : workspace) {
    general.addBarrier(
        safety::PlanarTipHalfPlaneBarrier(w.lengths, w.normal, w.offset, w.tolerance));
  }
  if (task_space_kept) general.addGroup(*task_space_kept);
  return general;
}

RunVariation Scenario::nominal() const {
  RunVariation v;
  v.seed = seed;
  return v;
}

RunVariation Scenario::drawVariation(std::uint64_t run_seed) const {
  RunVariation v;
  v.seed = run_seed;
  // Each kind of draw has its own stream, so that adding one does not change the others.
  if (uncertainty.drawsModel()) {
    // Independent relative errors; a draw that makes the model invalid (e.g. the lumped
    // th of a bias model with an indefinite M) is drawn again from the same stream, so
    // the distribution is the stated one conditioned on a valid model.
    std::mt19937_64 rng(subSeed(run_seed, SeedStream::kModel));
    const std::vector<std::string> names = controller_model->parameterNames();
    const Vector p = controller_model->parameters();
    const auto& chosen = uncertainty.model_parameters;
    const double r = uncertainty.model_relative;
    constexpr int kMaxAttempts = 1000;
    int attempt = 0;
    for (;; ++attempt) {
      v.model_errors = Vector::Zero(static_cast<Eigen::Index>(names.size()));
      for (std::size_t i = 0; i < names.size(); ++i) {
        if (!chosen.empty() && std::find(chosen.begin(), chosen.end(), names[i]) == chosen.end()) {
          continue;
        }
        v.model_errors[static_cast<Eigen::Index>(i)] =
            uncertainty.model_distribution == UncertaintySpec::Distribution::kUniform
                ? uniformDraw(rng, -r, r)
                : std::clamp(r * sim::standardNormal(rng), -3.0 * r, 3.0 * r);
      }
      try {
        controller_model->withParameters(p.cwiseProduct(Vector::Ones(p.size()) + v.model_errors));
        break;
      } catch (const ConfigError& e) {
        if (attempt + 1 == kMaxAttempts) {
          throw ConfigError("uncertainty.controller_model: no valid model in " +
                            std::to_string(kMaxAttempts) + " draws (last: " + e.what() +
                            "); make `relative` smaller or draw fewer parameters");
        }
      }
    }
    for (std::size_t i = 0; i < names.size(); ++i) {
      if (chosen.empty() || std::find(chosen.begin(), chosen.end(), names[i]) != chosen.end()) {
        v.drawn.emplace_back("mismatch." + names[i], v.model_errors[static_cast<Eigen::Index>(i)]);
      }
    }
    v.drawn.emplace_back("mismatch_redraws", attempt);
  }
  if (uncertainty.disturbance_scale) {
    std::mt19937_64 rng(subSeed(run_seed, SeedStream::kDisturbanceScale));
    v.disturbance_scale = uniformDraw(rng, uncertainty.disturbance_scale->first,
                                      uncertainty.disturbance_scale->second);
    v.drawn.emplace_back("disturbance_scale", v.disturbance_scale);
  }
  return v;
}

std::unique_ptr<sim::Simulator> Scenario::makeSimulator(const RunVariation& variation) const {
  const int n = robot->dof();
  // The controller's model of this run: the loaded one, or its parameters times 1 + epsilon.
  std::unique_ptr<model::DynamicsModel> model = controller_model->clone();
  if (variation.model_errors.size() > 0) {
    const Vector p = controller_model->parameters();
    if (p.size() != variation.model_errors.size()) {
      throw ConfigError("uncertainty: the run's model errors do not match the model's " +
                        std::to_string(p.size()) + " parameters");
    }
    model = controller_model->withParameters(
        p.cwiseProduct((Vector::Ones(p.size()) + variation.model_errors)));
  }
  std::vector<safety::LinearConstraint> run_constraints = constraints;
  if (variation.tolerance) {
    for (auto& c : run_constraints) c.tolerance = *variation.tolerance;
  }
  const safety::LinearConstraintSet set(n, run_constraints);  // validates a drawn tolerance
  safety::BuiltStage built =
      safety.build({set, generalConstraints(set), *model, 1.0 / settings.control_rate});
  sim::SafetyStages stages{std::move(built.reference), std::move(built.torque)};
  sim::SimulationSettings run_settings = settings;
  run_settings.seed = subSeed(variation.seed, SeedStream::kMeasurement);
  run_settings.keep_log = variation.keep_log;
  auto simulator = std::make_unique<sim::Simulator>(
      robot->clone(), trajectory->clone(), set, std::move(stages),
      controller.build(std::move(model)),
      disturbance_spec.build(n, variation.disturbance_scale,
                             subSeed(variation.seed, SeedStream::kDisturbance)),
      run_settings);
  if (mujoco_plant) {
    simulator->setPlantStepper(robot_type->plant_stepper(*robot, robot_file, {file_actuators}));
  }
  return simulator;
}

}  // namespace safetwist::scenario
