#include "registry_bindings.hpp"

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include "safetwist/common/parameters.hpp"
#include "safetwist/common/registry.hpp"
#include "safetwist/control/law_entry.hpp"
#include "safetwist/model/dynamics_model.hpp"
#include "safetwist/model/model_entry.hpp"
#include "safetwist/registry/builtin.hpp"
#include "safetwist/safety/linear_constraint_set.hpp"
#include "safetwist/safety/reference_constraint_set.hpp"
#include "safetwist/safety/safety_stage.hpp"
#include "safetwist/safety/stage_entry.hpp"
#include "safetwist/scenario/comparison.hpp"
#include "safetwist/scenario/scenario.hpp"
#include "safetwist/trajectory/trajectory.hpp"
#include "safetwist/trajectory/trajectory_entry.hpp"

namespace py = pybind11;

namespace safetwist::python {
namespace {

/// A parameter's value in Python: a float (or an int for a whole number) for a one-number
/// shape, a float64 array for a list, a str for a word, None when absent.
py::object toPython(const ParameterSpec& spec, const ParameterValue& v) {
  if (!v.present) return py::none();
  if (!spec.isNumeric()) return py::str(v.word);
  if (spec.shape == ParameterShape::kWholeNumber) {
    return py::int_(static_cast<long long>(v.numbers[0]));
  }
  if (spec.shape == ParameterShape::kScalar) return py::float_(v.numbers[0]);
  return py::cast(v.numbers);
}

/// The default of a spec in Python (None for a required or optional parameter).
py::object defaultOf(const ParameterSpec& spec) {
  if (spec.presence != ParameterPresence::kDefault) return py::none();
  if (!spec.isNumeric()) return py::str(spec.default_word);
  if (spec.shape == ParameterShape::kFixedList) return py::cast(spec.default_list);
  if (spec.shape == ParameterShape::kWholeNumber) {
    return py::int_(static_cast<long long>(spec.default_number));
  }
  return py::float_(spec.default_number);
}

}  // namespace

py::dict toDict(const ParameterSchema& schema, const ParameterValues& values) {
  py::dict out;
  for (const ParameterSpec& spec : schema.specs()) {
    out[py::str(spec.key)] =
        values.contains(spec.key) ? toPython(spec, values.at(spec.key)) : py::none();
  }
  return out;
}

namespace {

/// The number of dimensions of a numpy array (or anything with `ndim`), -1 for other objects.
long arrayDimensions(const py::handle& obj) {
  return py::hasattr(obj, "ndim") ? obj.attr("ndim").cast<long>() : -1;
}

/// How the scenario loader describes a value it did not expect: 'abc', a list of 2, a map.
std::string describePython(const py::handle& obj) {
  if (obj.is_none()) return "nothing";
  if (py::isinstance<py::dict>(obj)) return "a map";
  if (py::isinstance<py::str>(obj)) return "'" + obj.cast<std::string>() + "'";
  if (py::hasattr(obj, "__len__") && arrayDimensions(obj) != 0) {
    return "a list of " + std::to_string(py::len(obj));
  }
  return "'" + py::str(obj).cast<std::string>() + "'";
}

/// One number from Python: a float, an int or a numpy scalar; not a bool (true is not 1 in
/// a scenario file) and not text. Throws ParameterError naming `key` (and the 1-based index).
double toNumber(const py::handle& obj, const std::string& key, int index) {
  const bool number = !py::isinstance<py::bool_>(obj) && !py::isinstance<py::str>(obj) &&
                      arrayDimensions(obj) <= 0 && PyNumber_Check(obj.ptr()) != 0;
  const double x = number ? PyFloat_AsDouble(obj.ptr()) : 0.0;
  if (!number || PyErr_Occurred()) {
    PyErr_Clear();
    throw ParameterError(key, index, "expected a number, got " + describePython(obj));
  }
  return x;
}

/// A list, a tuple or a numpy array of at least one dimension; not text or a map.
bool isList(const py::handle& obj) {
  if (py::isinstance<py::str>(obj) || py::isinstance<py::dict>(obj)) return false;
  const long dimensions = arrayDimensions(obj);
  return dimensions >= 1 || (dimensions < 0 && PySequence_Check(obj.ptr()) != 0);
}

/// `given` (key -> value) as ParameterValues for `schema`, each value checked against its
/// shape as the scenario loader reads it (one number, a list of numbers, a word); None is an
/// absent value. Counts, bounds and unknown keys are left to ParameterSchema::complete(),
/// which words them as the loader does.
ParameterValues fromDict(const ParameterSchema& schema, const py::dict& given, int n,
                         const std::string& section) {
  ParameterValues out;
  for (const auto& [k, obj] : given) {
    if (!py::isinstance<py::str>(k)) {
      throw ParameterError(section, 0, "expected a key name, got " + describePython(k));
    }
    const std::string name = k.cast<std::string>();
    const std::string key = dottedKey(section, name);
    const ParameterSpec* spec = schema.find(name);
    if (obj.is_none()) {
      out.setAbsent(name);
      continue;
    }
    if (!spec) {
      out.setWord(name, "");  // complete() names the unknown key
      continue;
    }
    if (!spec->isNumeric()) {
      if (!py::isinstance<py::str>(obj)) {
        throw ParameterError(key, 0, "expected a word, got " + describePython(obj));
      }
      out.setWord(name, obj.cast<std::string>());
      continue;
    }
    if (!spec->isList()) {
      out.setNumber(name, toNumber(obj, key, 0));
      continue;
    }
    if (isList(obj)) {
      const py::sequence list = arrayDimensions(obj) >= 1
                                    ? py::sequence(obj.attr("tolist")())
                                    : py::reinterpret_borrow<py::sequence>(obj);
      Vector v(static_cast<Eigen::Index>(py::len(list)));
      for (Eigen::Index i = 0; i < v.size(); ++i) {
        v[i] = toNumber(list[static_cast<std::size_t>(i)], key, static_cast<int>(i + 1));
      }
      out.setVector(name, std::move(v));
    } else if (spec->shape == ParameterShape::kPerJoint && !py::isinstance<py::dict>(obj)) {
      out.setNumber(name, toNumber(obj, key, 0));
    } else {
      // As the loader words a value that is not a list where one is expected.
      std::string expected = "a list of numbers";
      if (spec->shape == ParameterShape::kPerJoint) {
        expected = "a list of " + std::to_string(n) + " numbers or one number";
      } else if (spec->shape == ParameterShape::kJointList) {
        expected = "a list of " + std::to_string(n) + " numbers";
      } else if (spec->shape == ParameterShape::kFixedList) {
        expected = "a list of " + std::to_string(spec->size) + " numbers";
      }
      throw ParameterError(key, 0, "expected " + expected + ", got " + describePython(obj));
    }
  }
  return out;
}

/// `given` completed for n joints by `schema` and validated (ParameterSchema::complete());
/// `build` then makes the entry from the complete values. A ParameterError is rethrown as the
/// scenario loader reports it: a bound violated by one number that stood for all joints names
/// the key without an index (failAtParameter).
template <class Build>
auto completeAndBuild(const ParameterSchema& schema, const py::dict& given, int n,
                      const std::string& section, Build build) {
  const ParameterValues values = fromDict(schema, given, n, section);
  try {
    return build(schema.complete(values, n, section));
  } catch (const ParameterError& e) {
    const std::string prefix = section.empty() ? "" : section + ".";
    const std::string name = e.key().rfind(prefix, 0) == 0 ? e.key().substr(prefix.size()) : "";
    if (e.index() > 0 && values.has(name) && values.at(name).numbers.size() == 1) {
      throw ParameterError(e.key(), 0, e.message(), e.hint());
    }
    throw;
  }
}

/// A factory's ParameterError named as the loader names it: inside `section` (a model's or a
/// trajectory's factory names its keys without the section).
[[noreturn]] void rethrowInSection(const ParameterError& e, const std::string& section) {
  if (e.key().rfind(section + ".", 0) == 0) throw e;
  throw ParameterError(dottedKey(section, e.key()), e.index(), e.message(), e.hint());
}

/// The working directory: where relative file names given from Python resolve (as
/// scenario_from_dict's).
std::string workingDirectory() {
  return py::module_::import("os").attr("getcwd")().cast<std::string>();
}

/// What every kind of entry shows: name, summary, documentation, schema.
template <class Entry>
py::class_<Entry> bindEntry(py::module_& m, const char* python_name, const char* doc) {
  return py::class_<Entry>(m, python_name, doc)
      .def_readonly("name", &Entry::name)
      .def_readonly("summary", &Entry::summary, "One line: what the entry is.")
      .def_readonly("documentation", &Entry::documentation,
                    "The entry's documentation (Markdown), as docs/scenario.md prints it.")
      .def_property_readonly(
          "schema", [](const Entry& e) -> const ParameterSchema& { return e.schema; },
          py::return_value_policy::reference_internal)
      .def_property_readonly(
          "parameters",
          [](const Entry& e) -> const std::vector<ParameterSpec>& { return e.schema.specs(); },
          py::return_value_policy::reference_internal, "The schema's parameters, in order.")
      .def("__repr__", [python_name](const Entry& e) {
        return std::string("<safetwist.") + python_name + " '" + e.name + "'>";
      });
}

/// The entries of a registry, as references into it (the built-in registries live as long
/// as the program).
template <class Entry>
std::vector<const Entry*> entriesOf(const Registry<Entry>& registry) {
  std::vector<const Entry*> out;
  for (const Entry& e : registry.entries()) out.push_back(&e);
  return out;
}

}  // namespace

void bindInterfaces(py::module_& m) {
  const auto require_size = [](const char* what, const Vector& v, int n) {
    if (v.size() != n) {
      throw ConfigError(std::string(what) + ": expected " + std::to_string(n) + " entries, got " +
                        std::to_string(v.size()));
    }
  };
  py::class_<safety::ReferenceStage>(
      m, "ReferenceStage",
      "A safety stage between the trajectory and the controller: q_d -> q_r (safety_stage.hpp).")
      .def_property_readonly("dof", &safety::ReferenceStage::dof)
      .def_property_readonly(
          "type_name", [](const safety::ReferenceStage& s) { return std::string(s.typeName()); })
      .def(
          "shape",
          [require_size](safety::ReferenceStage& self, const Vector& qd, const Vector& qd_dot,
                         const Vector& qd_ddot) {
            const int n = self.dof();
            require_size("qd", qd, n);
            require_size("qd_dot", qd_dot, n);
            require_size("qd_ddot", qd_ddot, n);
            Vector qr(n), qr_dot(n), qr_ddot(n);
            const Status status = self.shape(qd, qd_dot, qd_ddot, qr, qr_dot, qr_ddot);
            return py::make_tuple(qr, qr_dot, qr_ddot, std::string(toString(status)));
          },
          py::arg("qd"), py::arg("qd_dot"), py::arg("qd_ddot"),
          "(q_r, q_r', q_r'', status), each (n,), from q_d, q_d', q_d'' (n,).")
      .def_property_readonly("active_count", &safety::ReferenceStage::activeCount,
                             "Constraints active in the last shape().")
      .def_property_readonly("non_finite_events", &safety::ReferenceStage::nonFiniteEvents);

  py::class_<safety::TorqueStage>(
      m, "TorqueStage",
      "A safety stage between the controller and the plant: tau_nom -> tau (safety_stage.hpp).")
      .def_property_readonly("dof", &safety::TorqueStage::dof)
      .def_property_readonly("type_name",
                             [](const safety::TorqueStage& s) { return std::string(s.typeName()); })
      .def(
          "filter",
          [require_size](safety::TorqueStage& self, const Vector& q, const Vector& q_dot,
                         const Vector& tau_nominal) {
            const int n = self.dof();
            require_size("q", q, n);
            require_size("q_dot", q_dot, n);
            require_size("tau_nominal", tau_nominal, n);
            Vector tau(n);
            const Status status = self.filter(q, q_dot, tau_nominal, tau);
            return py::make_tuple(tau, std::string(toString(status)));
          },
          py::arg("q"), py::arg("q_dot"), py::arg("tau_nominal"),
          "(tau (n,), status) from the measured q, q' and the controller's torque (n,).")
      .def_property_readonly("active_count", &safety::TorqueStage::activeCount,
                             "Safety conditions active in the last filter().")
      .def_property_readonly("non_finite_events", &safety::TorqueStage::nonFiniteEvents);

  py::class_<trajectory::Trajectory>(m, "Trajectory", "A desired motion q_d(t).")
      .def_property_readonly("dof", &trajectory::Trajectory::dof)
      .def(
          "sample",
          [](const trajectory::Trajectory& self, double t) {
            const int n = self.dof();
            Vector q(n), v(n), a(n);
            self.sample(t, q, v, a);
            return py::make_tuple(q, v, a);
          },
          py::arg("t"), "(q_d, q_d', q_d'') at time t [s], each (n,).");
}

void bindRegistries(py::module_& m, py::handle config_error) {
  // ParameterError -> safetwist.ConfigError with the message of what() (as the loader's,
  // without a file position) and the key, index, message and hint as attributes. Registered
  // after ConfigError's translator, so tried before it.
  static py::handle error_type = config_error;
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const ParameterError& e) {
      py::object error = error_type(e.what());
      error.attr("key") = e.key();
      error.attr("index") = e.index();
      error.attr("message") = e.message();
      error.attr("hint") = e.hint();
      PyErr_SetObject(error_type.ptr(), error.ptr());
    }
  });

  py::class_<ParameterSpec>(m, "Parameter",
                            "One parameter of a registered entry, declared once in C++ "
                            "(common/parameters.hpp).")
      .def_readonly("key", &ParameterSpec::key)
      .def_property_readonly(
          "shape", [](const ParameterSpec& s) { return std::string(toString(s.shape)); },
          "scalar, per_joint (n values or one number), joint_list (n values), fixed_list "
          "(size values), list (1 to size values), whole_number, choice or text.")
      .def_property_readonly(
          "presence", [](const ParameterSpec& s) { return std::string(toString(s.presence)); },
          "required, default (omitted: the default) or optional (omitted: absent).")
      .def_property_readonly("default", &defaultOf,
                             "The default (float, int, array or str); None if required or "
                             "optional.")
      .def_property_readonly(
          "bound", [](const ParameterSpec& s) { return s.range.describe(); },
          "The bound every number must keep: '> 0', 'in [0, 1]', '' for "
          "none.")
      .def_property_readonly("min", [](const ParameterSpec& s) { return s.range.min; })
      .def_property_readonly("max", [](const ParameterSpec& s) { return s.range.max; })
      .def_property_readonly("min_open", [](const ParameterSpec& s) { return s.range.min_open; })
      .def_property_readonly("max_open", [](const ParameterSpec& s) { return s.range.max_open; })
      .def_readonly("choices", &ParameterSpec::choices)
      .def_readonly("size", &ParameterSpec::size)
      .def_readonly("unit", &ParameterSpec::unit)
      .def_readonly("text", &ParameterSpec::text, "One line of documentation.")
      .def_readonly("hint", &ParameterSpec::hint)
      .def("describe", &ParameterSpec::describeValue,
           "The shape, bound and unit as the documentation prints them.")
      .def("__repr__", [](const ParameterSpec& s) {
        return "<safetwist.Parameter '" + s.key + "': " + s.describeValue() + ">";
      });

  py::class_<ParameterSchema>(m, "ParameterSchema", "The parameters of one registered entry.")
      .def_property_readonly("parameters", &ParameterSchema::specs,
                             py::return_value_policy::reference_internal)
      .def_property_readonly("keys", &ParameterSchema::keys)
      .def(
          "__getitem__",
          [](const ParameterSchema& s, const std::string& key) -> const ParameterSpec& {
            if (const ParameterSpec* spec = s.find(key)) return *spec;
            throw py::key_error(key);
          },
          py::return_value_policy::reference_internal)
      .def("__len__", [](const ParameterSchema& s) { return s.specs().size(); })
      .def(
          "defaults", [](const ParameterSchema& s, int n) { return toDict(s, s.defaults(n)); },
          py::arg("dof"),
          "key -> default for dof joints (None: optional); ConfigError if a key is required.")
      .def(
          "example", [](const ParameterSchema& s, int n) { return toDict(s, s.example(n)); },
          py::arg("dof"),
          "The defaults with every required parameter at a valid representative value: "
          "parameters that build the entry, for tests and examples.")
      .def(
          "complete",
          [](const ParameterSchema& s, const py::dict& given, int n, const std::string& section) {
            return completeAndBuild(s, given, n, section,
                                    [&](const ParameterValues& v) { return toDict(s, v); });
          },
          py::arg("parameters"), py::arg("dof"), py::arg("section") = "",
          "The parameters completed for dof joints (defaults filled in, one number broadcast "
          "to n) and validated as the scenario loader does; ConfigError naming the key.")
      .def("markdown_table", &ParameterSchema::markdownTable,
           "The documentation table of docs/scenario.md.");

  // ---- tracking laws ----------------------------------------------------------------------
  py::class_<control::LawPreset>(m, "LawPreset",
                                 "A named controller of `safetwist compare` (CONTROLLER of "
                                 "CONTROLLER+SAFETY).")
      .def_readonly("name", &control::LawPreset::name)
      .def_readonly("text", &control::LawPreset::text)
      .def(
          "overrides",
          [](const control::LawPreset& p, const scenario::Scenario& s) {
            // What compare applies for this controller name on s (its safety unchanged).
            return scenario::resolveMethods(s, {p.name}).front().overrides;
          },
          py::arg("scenario"),
          "The --set assignments that turn the scenario's controller into this preset (as "
          "`safetwist compare` does).")
      .def("__repr__",
           [](const control::LawPreset& p) { return "<safetwist.LawPreset '" + p.name + "'>"; });

  bindEntry<control::TrackingLawEntry>(m, "TrackingLaw",
                                       "A registered tracking law (`controller.type`).")
      .def_readonly("presets", &control::TrackingLawEntry::presets);

  m.def(
      "tracking_laws", [] { return entriesOf(registry::trackingLaws()); },
      py::return_value_policy::reference,
      "Every registered tracking law (`controller.type`), in registration order.");
  m.def(
      "_make_controller",
      [](const std::string& type, const model::DynamicsModel& model, const py::dict& parameters) {
        const control::TrackingLawEntry& law = registry::trackingLaws().at(type);
        return completeAndBuild(
            law.schema, parameters, model.dof(), "controller",
            [&](const ParameterValues& values) { return law.make(model.clone(), values); });
      },
      py::arg("type"), py::arg("model"), py::arg("parameters"));

  // ---- robot models -----------------------------------------------------------------------
  bindEntry<model::ModelEntry>(m, "ModelType", "A registered robot model type (`robot.type`).")
      .def_property_readonly(
          "dof_source",
          [](const model::ModelEntry& e) {
            switch (e.dof_source) {
              case model::DofSource::kFixed:
                return std::string("fixed");
              case model::DofSource::kListLength:
                return std::string("list_length");
              case model::DofSource::kFile:
                break;
            }
            return std::string("file");
          },
          "How n is found: fixed (fixed_dof), list_length (the length of dof_key) or file.")
      .def_readonly("fixed_dof", &model::ModelEntry::fixed_dof)
      .def_readonly("dof_key", &model::ModelEntry::dof_key)
      .def_property_readonly(
          "example", [](const model::ModelEntry& e) { return toDict(e.schema, e.example); },
          "Valid values of the required keys (a file named relative to the repository).");

  m.def(
      "model_types", [] { return entriesOf(registry::models()); },
      py::return_value_policy::reference,
      "Every registered robot model type (`robot.type`), in registration order.");
  m.def(
      "_make_model",
      [](const std::string& type, const py::dict& parameters) {
        const model::ModelEntry& entry = registry::models().at(type);
        const ParameterValues given = fromDict(entry.schema, parameters, 1, "robot");
        int n = 0;  // kFile: the file's, checked by the factory
        if (entry.dof_source == model::DofSource::kFixed) n = entry.fixed_dof;
        if (entry.dof_source == model::DofSource::kListLength && given.has(entry.dof_key)) {
          n = static_cast<int>(given.at(entry.dof_key).numbers.size());
        }
        const std::string directory = workingDirectory();
        return completeAndBuild(entry.schema, parameters, n, "robot",
                                [&](const ParameterValues& v) {
                                  try {
                                    return entry.make(v, {directory, nullptr, 0}).model;
                                  } catch (const ParameterError& e) {
                                    rethrowInSection(e, "robot");
                                  }
                                });
      },
      py::arg("type"), py::arg("parameters"));

  // ---- trajectories -----------------------------------------------------------------------
  bindEntry<trajectory::TrajectoryEntry>(m, "TrajectoryType",
                                         "A registered trajectory type (`trajectory.type`).")
      .def_property_readonly(
          "example",
          [](const trajectory::TrajectoryEntry& e) { return toDict(e.schema, e.example); },
          "Valid values of the required keys for example_dof joints.")
      .def_readonly("example_dof", &trajectory::TrajectoryEntry::example_dof);

  m.def(
      "trajectory_types", [] { return entriesOf(registry::trajectories()); },
      py::return_value_policy::reference,
      "Every registered trajectory type (`trajectory.type`), in registration order.");
  m.def(
      "_make_trajectory",
      [](const std::string& type, int dof, const py::dict& parameters) {
        const trajectory::TrajectoryEntry& entry = registry::trajectories().at(type);
        const std::string directory = workingDirectory();
        return completeAndBuild(entry.schema, parameters, dof, "trajectory",
                                [&](const ParameterValues& v) {
                                  try {
                                    return entry.make(v, {dof, directory, nullptr}).trajectory;
                                  } catch (const ParameterError& e) {
                                    rethrowInSection(e, "trajectory");
                                  }
                                });
      },
      py::arg("type"), py::arg("dof"), py::arg("parameters"));

  // ---- safety stages ----------------------------------------------------------------------
  py::class_<safety::StagePreset>(m, "StagePreset",
                                  "A named safety stage of `safetwist compare` (SAFETY of "
                                  "CONTROLLER+SAFETY).")
      .def_readonly("name", &safety::StagePreset::name)
      .def_readonly("text", &safety::StagePreset::text)
      .def_readonly("block", &safety::StagePreset::block, "The `safety` block, flow YAML.")
      .def("__repr__",
           [](const safety::StagePreset& p) { return "<safetwist.StagePreset '" + p.name + "'>"; });

  bindEntry<safety::SafetyStageEntry>(m, "SafetyStage",
                                      "A registered safety stage (`safety.method`).")
      .def_property_readonly(
          "kind",
          [](const safety::SafetyStageEntry& e) {
            switch (e.kind) {
              case safety::StageKind::kReference:
                return std::string("reference");
              case safety::StageKind::kTorque:
                return std::string("torque");
              case safety::StageKind::kNone:
                break;
            }
            return std::string("none");
          },
          "reference (q_d -> q_r, a ReferenceStage), torque (tau_nom -> tau, a TorqueStage) "
          "or none.")
      .def_readonly("keeps_general_constraints",
                    &safety::SafetyStageEntry::keeps_general_constraints)
      .def_readonly("needs_constraints", &safety::SafetyStageEntry::needs_constraints)
      .def_readonly("presets", &safety::SafetyStageEntry::presets);

  m.def(
      "safety_stages", [] { return entriesOf(registry::safetyStages()); },
      py::return_value_policy::reference,
      "Every registered safety stage (`safety.method`), in registration order.");
  m.def(
      "_make_stage",
      [](const std::string& method, const model::DynamicsModel& model,
         std::vector<safety::LinearConstraint> constraints, double control_period,
         const py::dict& parameters) -> py::object {
        const safety::SafetyStageEntry& stage = registry::safetyStages().at(method);
        const safety::LinearConstraintSet linear(model.dof(), std::move(constraints));
        const safety::ReferenceConstraintSet general(linear);
        safety::BuiltStage built = completeAndBuild(
            stage.schema, parameters, model.dof(), "safety", [&](const ParameterValues& v) {
              return stage.make(v, {linear, general, model, control_period});
            });
        if (built.reference) return py::cast(std::move(built.reference));
        if (built.torque) return py::cast(std::move(built.torque));
        return py::none();
      },
      py::arg("method"), py::arg("model"), py::arg("constraints"), py::arg("control_period"),
      py::arg("parameters"));
}

}  // namespace safetwist::python
