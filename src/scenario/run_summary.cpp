#include "safetwist/scenario/run_summary.hpp"

#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

#include "safetwist/sim/json_writer.hpp"

namespace safetwist::scenario {

void writeParameters(sim::JsonWriter& j, const ParameterSchema& schema,
                     const ParameterValues& values) {
  j.beginObject();
  for (const ParameterSpec& spec : schema.specs()) {
    j.key(spec.key);
    const ParameterValue& v = values.at(spec.key);
    if (!v.present) {
      j.null();
    } else if (!spec.isNumeric()) {
      j.value(v.word);
    } else if (spec.isList()) {
      j.value(v.numbers);
    } else {
      j.value(v.numbers[0]);
    }
  }
  j.endObject();
}

std::string summaryJson(const Scenario& s, const sim::Metrics& m, Status status, double stopped_at,
                        const std::string& stop_reason, long mujoco_warnings,
                        const sim::SimulationLog* log) {
  sim::JsonWriter j;
  j.beginObject();
  j.key("scenario").value(s.name);
  j.key("source").value(s.source_path);
  j.key("status").value(std::string(toString(status)));
  if (!stop_reason.empty()) j.key("stop_reason").value(stop_reason);
  j.key("stopped_at").value(stopped_at);
  j.key("dof").value(s.robot->dof());
  j.key("robot").value(s.robot_description);
  j.key("controller_model").value(s.controller_model_description);
  j.key("trajectory").value(s.trajectory_description);
  j.key("controller").value(s.controller.type());
  j.key("safety").value(s.safety.method());
  j.key("disturbance").value(s.disturbance_description);
  j.key("duration").value(s.settings.duration);
  j.key("control_rate").value(s.settings.control_rate);
  j.key("integrator")
      .value(s.mujoco_plant                                   ? s.robot_type->name
             : s.settings.integrator == sim::Integrator::kRk4 ? "rk4"
                                                              : "euler");
  j.key("substeps").value(s.settings.substeps);
  // MuJoCo's warnings over the run (contact or constraint buffer full, ...): MuJoCo plant only.
  if (mujoco_warnings >= 0) j.key("mujoco_warnings").value(mujoco_warnings);
  // What became of the robot file's own actuators: a plant that steps itself only.
  if (s.mujoco_plant) {
    j.key("plant").beginObject();
    j.key("file_actuators")
        .value(s.file_actuators == model::FileActuators::kKeep ? "kept" : "disabled");
    j.key("actuators").beginArray();
    for (const std::string& name : s.plant_actuators) j.value(name);
    j.endArray();
    j.endObject();
  }
  j.key("gains");
  writeParameters(j, s.controller.law->schema, s.controller.parameters);
  // The stage's settings under its method's name (nothing for a stage without parameters).
  if (s.safety.stage && !s.safety.stage->schema.specs().empty()) {
    j.key(s.safety.method());
    writeParameters(j, s.safety.stage->schema, s.safety.parameters);
  }
  // Faults and uncertainty (issue 4): what the run saw, as configured.
  j.key("seed").value(std::to_string(s.seed));
  const sim::MeasurementSettings& meas = s.settings.measurement;
  j.key("measurement").beginObject();
  j.key("position_noise").value(meas.position_noise);
  j.key("velocity_noise").value(meas.velocity_noise);
  j.key("position_resolution").value(meas.position_resolution);
  j.key("velocity_from_differences").value(meas.velocity_from_differences);
  j.endObject();
  j.key("actuation").beginObject();
  j.key("torque_limit").value(s.settings.actuation.torque_limit);
  j.key("delay_ticks").value(s.settings.actuation.delay_ticks);
  j.endObject();
  const DisturbanceSpec& d = s.disturbance_spec;
  j.key("disturbance_parts").beginObject();
  j.key("sines").value(static_cast<long>(d.sines.size()));
  j.key("steps").value(static_cast<long>(d.steps.size()));
  j.key("random_rms").value(d.random_rms);
  j.key("random_bandwidth").value(d.random_bandwidth);
  j.key("bound");
  if (d.bound) {
    j.value(*d.bound);
  } else {
    j.null();
  }
  j.endObject();
  const UncertaintySpec& u = s.uncertainty;
  j.key("uncertainty").beginObject();
  j.key("controller_model_relative").value(u.model_relative);
  j.key("controller_model_distribution")
      .value(u.model_distribution == UncertaintySpec::Distribution::kUniform ? "uniform"
                                                                             : "normal");
  j.key("controller_model_parameters").beginArray();
  for (const auto& name : u.model_parameters) j.value(name);
  j.endArray();
  j.key("disturbance_scale");
  if (u.disturbance_scale) {
    j.beginArray().value(u.disturbance_scale->first).value(u.disturbance_scale->second).endArray();
  } else {
    j.null();
  }
  j.endObject();
  j.key("workspace").beginArray();
  for (const WorkspacePlane& w : s.workspace) {
    j.beginObject();
    j.key("normal").value(Vector(w.normal));
    j.key("offset").value(w.offset);
    j.key("tolerance").value(w.tolerance);
    j.key("lengths").value(w.lengths);
    j.endObject();
  }
  j.endArray();
  if (!s.task_space.empty()) writeTaskSpaceJson(j, s, log, 1.0 / s.settings.control_rate);
  j.key("constraints").beginArray();
  for (const auto& c : s.constraints) {
    j.beginObject();
    j.key("w").value(c.w);
    j.key("b").value(c.b);
    j.key("tolerance").value(c.tolerance);
    j.endObject();
  }
  j.endArray();
  // What was taken from the robot's file (absent when nothing was: the other summaries are
  // as before).
  if (!s.model_limits.empty()) {
    const ModelLimits& ml = s.model_limits;
    j.key("limits_from_model").beginObject();
    j.key("file").value(ml.file);
    j.key("position_limits").beginArray();
    for (const ModelLimits::Position& p : ml.position) {
      j.beginObject();
      j.key("entry").value(p.entry);
      j.key("margin").value(p.margin);
      j.key("tolerance").value(p.tolerance);
      j.key("joints").beginArray();
      for (const int k : p.joints) j.value(ml.joints[k]);
      j.endArray();
      j.key("lower").value(p.lower);
      j.key("upper").value(p.upper);
      // 1-based, inclusive: the entries of "constraints" (and the phi columns) it generated.
      j.key("constraints")
          .beginArray()
          .value(p.first_constraint + 1)
          .value(p.first_constraint + 2 * static_cast<int>(p.joints.size()))
          .endArray();
      j.endObject();
    }
    j.endArray();
    j.key("velocity_limits");
    if (ml.velocity) {
      j.beginObject();
      j.key("entry").value(ml.velocity->entry);
      j.key("scale").value(ml.velocity->scale);
      j.key("velocity_limit").value(ml.velocity->limit);
      j.key("kept_by").value(ml.velocity->kept_by);
      j.endObject();
    } else {
      j.null();
    }
    j.key("torque_limit");
    if (ml.torque_limit) {
      j.value(*ml.torque_limit);
    } else {
      j.null();
    }
    j.endObject();
  }
  // The metrics (method.md section 7).
  j.key("ticks").value(m.ticks);
  j.key("settle_time").value(m.settle_time);
  j.key("max_constraint_value").value(m.max_constraint_value);
  j.key("violation_time").value(m.violation_time);
  j.key("max_desired_constraint_value").value(m.max_desired_constraint_value);
  j.key("rms_tracking_error").value(m.rms_tracking_error);
  j.key("max_tracking_error").value(m.max_tracking_error);
  j.key("rms_tracking_error_per_joint").value(m.rms_tracking_error_per_joint);
  j.key("max_tracking_error_per_joint").value(m.max_tracking_error_per_joint);
  j.key("rms_safe_tracking_error").value(m.rms_safe_tracking_error);
  j.key("max_safe_tracking_error").value(m.max_safe_tracking_error);
  j.key("rms_torque").value(m.rms_torque);
  j.key("torque_variation").value(m.torque_variation);
  j.key("torque_high_frequency_share").value(m.torque_high_frequency_share);
  j.key("high_frequency_cutoff").value(m.high_frequency_cutoff);
  j.key("max_sigma_norm").value(m.max_sigma_norm);
  j.key("gamma_max").value(m.gamma_max);
  j.key("gamma_min").value(m.gamma_min);
  j.key("gamma_final").value(m.gamma_final);
  j.endObject();
  return j.str();
}

namespace {

/// Six significant digits, as the rest of the printed summary (summary.json has them all).
std::string printed(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.6g", v);
  return buffer;
}

}  // namespace

std::string modelLimitsText(const Scenario& s) {
  const ModelLimits& ml = s.model_limits;
  if (ml.empty()) return "";
  const int n = static_cast<int>(ml.joints.size());
  std::vector<std::string> position(n), velocity(n), torque(n);
  for (const ModelLimits::Position& p : ml.position) {
    for (std::size_t k = 0; k < p.joints.size(); ++k) {
      const auto i = static_cast<Eigen::Index>(k);
      position[p.joints[k]] =
          "[" + printed(p.lower[i] + p.margin) + ", " + printed(p.upper[i] - p.margin) + "]";
    }
  }
  for (int j = 0; j < n; ++j) {
    if (ml.velocity) velocity[j] = "|q'| <= " + printed(ml.velocity->limit[j]);
    if (ml.torque_limit) torque[j] = "|tau| <= " + printed((*ml.torque_limit)[j]);
  }
  std::string out = "  limits from " + ml.file + ":";
  for (const ModelLimits::Position& p : ml.position) {
    out +=
        " constraints[" + std::to_string(p.entry) + "] position, margin " + printed(p.margin) + ";";
  }
  if (ml.velocity) {
    out += " constraints[" + std::to_string(ml.velocity->entry) + "] velocity x " +
           printed(ml.velocity->scale) + " (kept by " + ml.velocity->kept_by + ");";
  }
  if (ml.torque_limit) out += " actuation.torque_limit;";
  out.back() = '\n';
  std::size_t width = 0;
  for (const std::string& name : ml.joints) width = std::max(width, name.size());
  std::size_t position_width = 0, velocity_width = 0;
  for (int j = 0; j < n; ++j) {
    position_width = std::max(position_width, position[j].size());
    velocity_width = std::max(velocity_width, velocity[j].size());
  }
  for (int j = 0; j < n; ++j) {
    std::string line = "    q" + std::to_string(j + 1) + (j + 1 < 10 ? "  " : " ") + ml.joints[j];
    line.append(width - ml.joints[j].size(), ' ');
    if (position_width > 0)
      line += "  " + position[j] + std::string(position_width - position[j].size(), ' ');
    if (velocity_width > 0)
      line += "  " + velocity[j] + std::string(velocity_width - velocity[j].size(), ' ');
    if (!torque[j].empty()) line += "  " + torque[j];
    while (!line.empty() && line.back() == ' ') line.pop_back();
    out += line + "\n";
  }
  return out;
}

std::string fileActuatorsNotice(const Scenario& s) {
  if (!s.mujoco_plant || s.plant_actuators.empty()) return "";
  const bool one = s.plant_actuators.size() == 1;
  std::string names;
  for (const std::string& name : s.plant_actuators) names += (names.empty() ? "" : ", ") + name;
  const std::string subject =
      "the robot file's " +
      (one ? "actuator (" + names + ") is "
           : std::to_string(s.plant_actuators.size()) + " actuators (" + names + ") are ");
  if (s.file_actuators == model::FileActuators::kKeep) {
    return subject + "kept (integrator.file_actuators: keep), with ctrl = 0, beside the " +
           "controller's torque";
  }
  return subject + "disabled: the controller's torque is the only actuation " +
         "(integrator.file_actuators: keep keeps " + (one ? "it)" : "them)");
}

std::string summaryText(const Scenario& s, const sim::Metrics& m, Status status) {
  char buffer[1024];
  std::snprintf(buffer, sizeof(buffer),
                "scenario %s: %s, %ld ticks, safety %s\n"
                "  max constraint value   %+.4g  (%s)\n"
                "  violation time         %.4g s\n"
                "  rms tracking error     %.4g rad  (t >= %g s)\n"
                "  max tracking error     %.4g rad\n"
                "  rms torque             %.4g N m\n"
                "  torque variation       %.4g N m/s\n"
                "  gamma                  min %.4g, max |.| %.4g\n",
                s.name.c_str(), std::string(toString(status)).c_str(), m.ticks,
                s.safety.method().c_str(), m.max_constraint_value,
                m.max_constraint_value <= 0.0 ? "hard constraints held" : "VIOLATED",
                m.violation_time, m.rms_tracking_error, m.settle_time, m.max_tracking_error,
                m.rms_torque, m.torque_variation, m.gamma_min, m.gamma_max);
  std::string text = buffer;
  // The limits taken from the robot's file after the first line (nothing otherwise).
  const std::size_t first_line = text.find('\n');
  if (first_line != std::string::npos) text.insert(first_line + 1, modelLimitsText(s));
  return text;
}

}  // namespace safetwist::scenario
