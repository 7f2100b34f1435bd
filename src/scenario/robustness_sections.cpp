#include "robustness_sections.hpp"

#include <cmath>
#include <limits>

namespace safetwist::scenario::detail {
namespace {

/// A model parameter's name in the spelling of earlier versions, where planar3r_lumped's
/// were theta1..theta6 and viscous_friction1..viscous_friction3 (also after "bias."): the
/// name with '_' before its final digits ("theta4" -> "theta_4"), as every name is spelt
/// now (NAME_i, i the 1-based joint or entry). "" if the name does not end that way.
std::string currentSpelling(const std::string& name) {
  const std::size_t digits = name.find_last_not_of("0123456789");
  if (digits == std::string::npos || digits + 1 == name.size() || name[digits] == '_' ||
      name[digits] == '.') {
    return "";
  }
  return name.substr(0, digits + 1) + "_" + name.substr(digits + 1);
}

}  // namespace

void readDisturbance(const Context& ctx, const YAML::Node& node, int n, Scenario& s) {
  s.disturbance_description = "none";
  if (!node.IsDefined() || node.IsNull()) return;
  MapReader in(ctx, node, "disturbance");
  DisturbanceSpec& spec = s.disturbance_spec;
  auto list = [&](const std::string& key, const char* what) {
    const YAML::Node items = in.optional(key);
    if (items.IsDefined() && !items.IsNull() && !items.IsSequence()) {
      ctx.fail(items, "disturbance." + key, std::string("expected a list of ") + what);
    }
    return items.IsDefined() && !items.IsNull() ? items : YAML::Node(YAML::NodeType::Sequence);
  };
  const YAML::Node sines = list("sines", "{amplitude, omega, phase}");
  for (std::size_t k = 0; k < sines.size(); ++k) {
    MapReader term(ctx, sines[k], "disturbance.sines[" + std::to_string(k + 1) + "]");
    sim::SineTerm t;
    t.amplitude = term.vector("amplitude", n, true, "N m, one per joint");
    t.omega = term.vector("omega", n, true, "rad/s, one per joint");
    t.phase = term.vector("phase", n, true, "rad, one per joint", Vector::Zero(n));
    term.finish();
    spec.sines.push_back(std::move(t));
  }
  const YAML::Node steps = list("steps", "{time, amplitude}");
  for (std::size_t k = 0; k < steps.size(); ++k) {
    MapReader term(ctx, steps[k], "disturbance.steps[" + std::to_string(k + 1) + "]");
    sim::StepTerm t;
    t.time = term.number("time");
    t.amplitude = term.vector("amplitude", n, true, "N m, one per joint");
    term.finish();
    spec.steps.push_back(std::move(t));
  }
  if (in.has("random")) {
    MapReader random(ctx, in.optional("random"), "disturbance.random");
    spec.random_rms = random.boundedVector("rms", n, "N m, one per joint");
    spec.random_bandwidth = random.positive("bandwidth");
    const long components = random.integer("components", spec.random_components);
    if (components < 1 || components > 4096) {
      ctx.fail(random.node()["components"], "disturbance.random.components",
               "expected a whole number in [1, 4096], got " + std::to_string(components));
    }
    spec.random_components = static_cast<int>(components);
    random.finish();
  }
  if (in.has("bound")) spec.bound = in.positive("bound");
  in.finish();
  try {
    s.disturbance = spec.build(n, 1.0, 0);
  } catch (const ConfigError& e) {
    ctx.fail(node, "disturbance", e.what());
  }
  s.disturbance_description = spec.describe();
}

void readMeasurement(const Context& ctx, const YAML::Node& node, int n,
                     sim::MeasurementSettings& out) {
  if (!node.IsDefined() || node.IsNull()) return;
  MapReader in(ctx, node, "measurement");
  if (in.has("position_noise")) {
    out.position_noise = in.boundedVector("position_noise", n, "rad, one per joint");
  }
  if (in.has("velocity_noise")) {
    out.velocity_noise = in.boundedVector("velocity_noise", n, "rad/s, one per joint");
  }
  if (in.has("position_resolution") && in.has("encoder_counts")) {
    ctx.fail(node, "measurement", "give position_resolution or encoder_counts, not both");
  }
  if (in.has("position_resolution")) {
    out.position_resolution =
        in.boundedVector("position_resolution", n, "rad, one per joint", true);
  }
  if (in.has("encoder_counts")) {  // counts per revolution: quantum 2 pi / counts
    const Vector counts = in.boundedVector("encoder_counts", n, "counts per revolution", true);
    out.position_resolution = (2.0 * M_PI) * counts.cwiseInverse();
  }
  out.velocity_from_differences = in.boolean("velocity_from_differences", false);
  in.finish();
}

void readActuation(const Context& ctx, const YAML::Node& node, int n, sim::ActuationSettings& out,
                   const std::function<Vector(const YAML::Node&)>& from_model) {
  if (!node.IsDefined() || node.IsNull()) return;
  MapReader in(ctx, node, "actuation");
  if (in.has("torque_limit")) {
    const YAML::Node limit = in.optional("torque_limit");
    if (limit.IsScalar() && !isQuoted(limit) && limit.Scalar() == "from_model") {
      out.torque_limit = from_model(limit);
    } else {
      out.torque_limit = in.boundedVector("torque_limit", n, "N m, one per joint", true);
    }
  }
  const long delay = in.integer("delay_ticks", 0);
  if (delay < 0 || delay > 100000) {
    ctx.fail(node["delay_ticks"], "actuation.delay_ticks",
             "expected a whole number in [0, 100000], got " + std::to_string(delay));
  }
  out.delay_ticks = static_cast<int>(delay);
  in.finish();
}

void readUncertainty(const Context& ctx, const YAML::Node& node, const model::DynamicsModel& model,
                     UncertaintySpec& out) {
  if (!node.IsDefined() || node.IsNull()) return;
  MapReader in(ctx, node, "uncertainty");
  if (in.has("controller_model")) {
    MapReader m(ctx, in.optional("controller_model"), "uncertainty.controller_model");
    out.model_relative = m.positive("relative");
    static const std::string kUniform = "uniform";
    out.model_distribution = m.choice("distribution", {"uniform", "normal"}, &kUniform) == "uniform"
                                 ? UncertaintySpec::Distribution::kUniform
                                 : UncertaintySpec::Distribution::kNormal;
    // A factor 1 + epsilon must stay > 0: |epsilon| < 1 (uniform), 3 r < 1 (normal, clipped).
    const double reach = out.model_distribution == UncertaintySpec::Distribution::kUniform
                             ? out.model_relative
                             : 3.0 * out.model_relative;
    if (!(reach < 1.0)) {
      ctx.fail(m.node()["relative"], "uncertainty.controller_model.relative",
               "expected a value that keeps every factor 1 + epsilon > 0 (uniform: < 1, "
               "normal: < 1/3, clipped at 3 standard deviations), got " +
                   formatNumber(out.model_relative));
    }
    const std::vector<std::string> names = model.parameterNames();
    if (names.empty()) {
      ctx.fail(m.node(), "uncertainty.controller_model",
               "the controller model (" + model.name() + ") has no parameters to draw");
    }
    if (m.has("parameters")) {
      const YAML::Node list = m.optional("parameters");
      if (!list.IsSequence() || list.size() == 0) {
        ctx.fail(list, "uncertainty.controller_model.parameters",
                 "expected a list of parameter names, got " + describe(list));
      }
      const auto known = [&](const std::string& name) {
        return !name.empty() && std::find(names.begin(), names.end(), name) != names.end();
      };
      for (const auto& item : list) {
        std::string name = item.IsScalar() ? item.Scalar() : "";
        // The earlier spelling (theta1) still reads as the current one (theta_1).
        if (!known(name) && known(currentSpelling(name))) name = currentSpelling(name);
        if (!known(name)) {
          ctx.fail(item, "uncertainty.controller_model.parameters",
                   "unknown parameter '" + name + "' of the controller model",
                   "its parameters: " + MapReader::join(names));
        }
        out.model_parameters.push_back(name);
      }
    }
    m.finish();
  }
  if (in.has("disturbance_scale")) {
    MapReader d(ctx, in.optional("disturbance_scale"), "uncertainty.disturbance_scale");
    const double lo = d.number("min");
    const double hi = d.number("max");
    if (!(lo >= 0.0) || !(hi >= lo)) {
      ctx.fail(
          d.node(), "uncertainty.disturbance_scale",
          "expected 0 <= min <= max, got min " + formatNumber(lo) + ", max " + formatNumber(hi));
    }
    d.finish();
    out.disturbance_scale = std::make_pair(lo, hi);
  }
  in.finish();
}

}  // namespace safetwist::scenario::detail
