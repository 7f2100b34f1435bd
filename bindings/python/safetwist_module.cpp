// The `safetwist._safetwist` extension module: thin pybind11 bindings of the C++ library
// (issue 9). Names follow the C++ API in Python's snake_case; arrays are numpy float64
// vectors (n,) and matrices (n, n) in and out, copied at the boundary (the C++ real-time
// paths keep their own preallocated buffers). ConfigError and ScenarioError arrive as
// safetwist.ConfigError (a ValueError) with the C++ message unchanged.
#include <algorithm>
#include <array>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <pybind11/eigen.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "safetwist/common/error.hpp"
#include "safetwist/common/status.hpp"
#include "safetwist/control/adaptive_super_twisting.hpp"
#include "safetwist/model/dynamics_model.hpp"
#include "safetwist/model/planar3r_lumped.hpp"
#include "safetwist/model/planar_arm.hpp"
#if SAFETWIST_WITH_MUJOCO
#include "safetwist/mujoco/mujoco_model.hpp"
#endif
#include "safetwist/safety/linear_constraint_set.hpp"
#include "safetwist/safety/reference_shaper.hpp"
#include "safetwist/scenario/comparison.hpp"
#include "safetwist/scenario/run_summary.hpp"
#include "safetwist/scenario/scenario.hpp"
#include "safetwist/scenario/sweep.hpp"
#include "safetwist/sim/metrics.hpp"
#include "safetwist/sim/simulator.hpp"
#include "safetwist/version.hpp"

#include "registry_bindings.hpp"

namespace py = pybind11;
using safetwist::Matrix;
using safetwist::Status;
using safetwist::Vector;
namespace control = safetwist::control;
namespace model = safetwist::model;
namespace safety = safetwist::safety;
namespace scenario = safetwist::scenario;
namespace sim = safetwist::sim;

namespace {

std::string statusName(Status s) { return std::string(safetwist::toString(s)); }

/// The log's columns: name -> (ticks,) array of the values log.csv holds, bit for bit.
py::dict logColumns(const sim::SimulationLog& log) {
  py::dict columns;
  const auto& names = log.columns();
  for (std::size_t j = 0; j < names.size(); ++j) {
    Vector column(log.rows());
    for (long k = 0; k < log.rows(); ++k) column[k] = log.at(k, static_cast<int>(j));
    columns[py::str(names[j])] = column;
  }
  return columns;
}

/// A run that the physics engine ended with an internal error: safetwist.EngineError (a
/// RuntimeError) in Python.
class EngineError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The run of a scenario as the CLI's `run` does it, in memory: the log's columns as numpy
/// arrays (the values log.csv holds, bit for bit), summary.json's text and the status.
py::dict runScenario(const scenario::Scenario& s) {
  std::unique_ptr<sim::Simulator> simulator = s.makeSimulator();
  Status status = Status::kOk;
  {
    py::gil_scoped_release release;
    status = simulator->run();
  }
  if (simulator->stopReason().status == Status::kEngineError) {
    // MuJoCo failed inside the run (e.g. its stack overflowed on contacts): an error, not a
    // result (the CLI's exit 1 and DIR.failed).
    throw EngineError("the simulation " + simulator->stopDescription());
  }
  const sim::SimulationLog& log = simulator->log();
  const sim::Metrics metrics =
      sim::computeMetrics(log, simulator->constraints(), simulator->controlPeriod());
  py::dict result;
  result["log"] = logColumns(log);
  result["summary_json"] =
      scenario::summaryJson(s, metrics, status, simulator->stoppedAt(),
                            simulator->stopDescription(), simulator->engineWarnings(), &log);
  result["status"] = statusName(status);
  result["stop_reason"] = status == Status::kOk ? std::string() : simulator->stopDescription();
  return result;
}

/// `safetwist compare` in memory: comparison.csv's text and, per method, summary.json's
/// text (and with logs, its log columns).
py::dict compareScenario(const scenario::ScenarioLoader& load,
                         const std::vector<std::string>& overrides,
                         const std::vector<std::string>& methods, bool logs) {
  auto prepared = scenario::prepareComparison(load(overrides), load, overrides, methods);
  std::vector<scenario::ComparisonRow> rows;
  py::dict per_method;
  for (const auto& [method, s] : prepared) {
    std::unique_ptr<sim::Simulator> simulator;
    {
      py::gil_scoped_release release;
      rows.push_back(scenario::runComparisonMethod(method, s, simulator));
    }
    const scenario::ComparisonRow& row = rows.back();
    py::dict entry;
    entry["summary_json"] =
        scenario::summaryJson(s, row.metrics, row.status, row.stopped_at,
                              simulator->stopDescription(), simulator->engineWarnings());
    entry["status"] = statusName(row.status);
    if (logs) entry["log"] = logColumns(simulator->log());
    per_method[py::str(method.name)] = entry;
  }
  py::dict result;
  result["comparison_csv"] = scenario::comparisonCsv(rows);
  result["methods"] = per_method;
  return result;
}

/// `safetwist sweep` in memory: runs.csv's and summary.json's text.
py::dict sweepScenario(const scenario::Scenario& s, long runs, std::uint64_t seed, int jobs) {
  scenario::SweepOptions options;
  options.runs = runs;
  options.seed = seed;
  options.jobs = jobs;
  std::vector<scenario::SweepRun> results;
  {
    py::gil_scoped_release release;
    results = scenario::runSweep(s, options);
  }
  const std::string runs_csv = scenario::runsCsv(results);
  scenario::SweepIdentity id;  // what summary.json shows: name, N, seed, shard 1/1
  id.scenario = s.name;
  id.runs = runs;
  id.seed = seed;
  py::dict result;
  result["runs_csv"] = runs_csv;
  result["summary_json"] =
      scenario::sweepSummaryJson(id, scenario::parseRunsCsv(runs_csv, "runs.csv"));
  return result;
}

}  // namespace

PYBIND11_MODULE(_safetwist, m) {
  m.doc() = "safetwist: safe adaptive super-twisting tracking control (C++ bindings)";
  // The version of the C++ library this extension was built from (safetwist/version.hpp),
  // the one `safetwist --version` prints; safetwist.__version__ is this.
  m.attr("__version__") = safetwist::kVersion;

  // ConfigError (and ScenarioError, derived from it) -> safetwist.ConfigError(message).
  const auto& config_error =
      py::register_exception<safetwist::ConfigError>(m, "ConfigError", PyExc_ValueError);
  // A MuJoCo error inside run() (Status::kEngineError) -> safetwist.EngineError(message).
  py::register_exception<EngineError>(m, "EngineError", PyExc_RuntimeError);

  // ---- models ---------------------------------------------------------------------------
  py::class_<model::DynamicsModel>(m, "DynamicsModel",
                                   "M(q) q'' + C(q,q') q' + G(q) + F(q') = tau; n = dof.")
      .def_property_readonly("dof", &model::DynamicsModel::dof)
      .def_property_readonly("name", &model::DynamicsModel::name)
      .def(
          "inverse_dynamics",
          [](model::DynamicsModel& self, const Vector& q, const Vector& v, const Vector& a) {
            const int n = self.dof();
            safetwist::checkSize("q", q.size(), n);
            safetwist::checkSize("v", v.size(), n);
            safetwist::checkSize("a", a.size(), n);
            Vector tau(n);
            self.inverseDynamics(q, v, a, tau);
            return tau;
          },
          py::arg("q"), py::arg("v"), py::arg("a"),
          "tau (n,) = M(q) a + C(q, v) v + G(q) + F(v); q, v, a: (n,).")
      .def(
          "mass_matrix",
          [](model::DynamicsModel& self, const Vector& q) {
            safetwist::checkSize("q", q.size(), self.dof());
            Matrix mass(self.dof(), self.dof());
            self.massMatrix(q, mass);
            return mass;
          },
          py::arg("q"), "M(q), (n, n), symmetric positive definite; q: (n,).")
      .def(
          "bias",
          [](model::DynamicsModel& self, const Vector& q, const Vector& v) {
            safetwist::checkSize("q", q.size(), self.dof());
            safetwist::checkSize("v", v.size(), self.dof());
            Vector b(self.dof());
            self.bias(q, v, b);
            return b;
          },
          py::arg("q"), py::arg("v"), "C(q, v) v + G(q) + F(v), (n,); q, v: (n,).")
      .def(
          "forward_dynamics",
          [](model::DynamicsModel& self, const Vector& q, const Vector& v, const Vector& tau) {
            const int n = self.dof();
            safetwist::checkSize("q", q.size(), n);
            safetwist::checkSize("v", v.size(), n);
            safetwist::checkSize("tau", tau.size(), n);
            Vector a(n);
            const Status status = self.forwardDynamics(q, v, tau, a);
            return py::make_tuple(a, statusName(status));
          },
          py::arg("q"), py::arg("v"), py::arg("tau"),
          "(a (n,), status): a = M(q)^-1 (tau - bias(q, v)); status 'ok', 'singular_matrix' "
          "(a = 0), or, when a is not finite, 'non_finite_input' (q, v or tau was not finite) "
          "or 'non_finite_output'.");

  py::class_<model::Planar3rLumped, model::DynamicsModel>(
      m, "Planar3rLumped", "The paper's planar 3R arm in lumped parameters th1..th6 (n = 3).")
      .def(py::init([](const std::vector<double>& theta, const Eigen::Vector3d& friction) {
             safetwist::checkSize("planar3r_lumped.theta", static_cast<long>(theta.size()), 6);
             std::array<double, 6> th{};
             std::copy(theta.begin(), theta.end(), th.begin());
             return model::Planar3rLumped(th, friction);
           }),
           py::arg("theta"), py::arg("viscous_friction"),
           "theta: 6 lumped parameters [kg m^2]; viscous_friction: (3,) [N m s/rad].")
      .def_static("paper", &model::Planar3rLumped::paper, "The paper's parameters.");

  py::class_<model::PlanarArm, model::DynamicsModel>(
      m, "PlanarArm", "An n-link planar arm by recursive Newton-Euler (relative angles).")
      .def(py::init([](const Vector& masses, const Vector& lengths, const Vector& com_distances,
                       const Vector& inertias, const Eigen::Vector2d& gravity,
                       const Vector& viscous_friction, const Vector& coulomb_friction) {
             model::PlanarArmParameters p;
             p.masses = masses;
             p.lengths = lengths;
             p.com_distances = com_distances;
             p.inertias = inertias;
             p.gravity = gravity;
             p.viscous_friction = viscous_friction;
             p.coulomb_friction = coulomb_friction;
             return model::PlanarArm(p);
           }),
           py::arg("masses"), py::arg("lengths"), py::arg("com_distances"), py::arg("inertias"),
           py::arg("gravity") = Eigen::Vector2d::Zero().eval(),
           py::arg("viscous_friction") = Vector(), py::arg("coulomb_friction") = Vector(),
           "masses [kg], lengths [m], com_distances [m], inertias about the COM [kg m^2]: (n,) "
           "each; gravity (2,) in the arm's plane [m/s^2]; frictions (n,) or empty.");

#if SAFETWIST_WITH_MUJOCO  // a build without MuJoCo has no safetwist.MujocoModel
  py::class_<safetwist::mujoco::MujocoModel, model::DynamicsModel>(
      m, "MujocoModel", "A DynamicsModel computed by MuJoCo from an MJCF or URDF file.")
      .def(py::init<const std::string&>(), py::arg("file"));
#endif

  // ---- controller -----------------------------------------------------------------------
  py::class_<control::AdaptiveSuperTwistingGains>(m, "AdaptiveSuperTwistingGains")
      .def(py::init<>())
      .def_static("defaults", &control::AdaptiveSuperTwistingGains::defaults, py::arg("dof"),
                  "The paper's Section 5 gains for dof joints.")
      .def_readwrite("c", &control::AdaptiveSuperTwistingGains::c)
      .def_readwrite("alpha", &control::AdaptiveSuperTwistingGains::alpha)
      .def_readwrite("rho", &control::AdaptiveSuperTwistingGains::rho)
      .def_readwrite("kappa", &control::AdaptiveSuperTwistingGains::kappa)
      .def_readwrite("sigma0", &control::AdaptiveSuperTwistingGains::sigma0)
      .def_readwrite("gamma0", &control::AdaptiveSuperTwistingGains::gamma0)
      .def_readwrite("gamma_min", &control::AdaptiveSuperTwistingGains::gamma_min)
      .def_readwrite("adapt", &control::AdaptiveSuperTwistingGains::adapt);

  py::class_<control::TrackingController>(
      m, "TrackingController",
      "Any tracking law of the library (computed torque with the law's feedback "
      "acceleration); Scenario.controller() gives the scenario's, of any type.")
      .def(
          "step",
          [](control::TrackingController& self, const Vector& q, const Vector& q_dot,
             const Vector& qr, const Vector& qr_dot, const Vector& qr_ddot, double dt) {
            const int n = self.dof();
            safetwist::checkSize("q", q.size(), n);
            safetwist::checkSize("q_dot", q_dot.size(), n);
            safetwist::checkSize("qr", qr.size(), n);
            safetwist::checkSize("qr_dot", qr_dot.size(), n);
            safetwist::checkSize("qr_ddot", qr_ddot.size(), n);
            Vector tau = Vector::Zero(n);
            const Status status = self.step({q, q_dot, qr, qr_dot, qr_ddot}, dt, tau);
            return py::make_tuple(tau, statusName(status));
          },
          py::arg("q"), py::arg("q_dot"), py::arg("qr"), py::arg("qr_dot"), py::arg("qr_ddot"),
          py::arg("dt"),
          "One control tick: (tau (n,), status). Inputs (n,) each, 0 < dt <= 1 [s]. On a "
          "non-finite input ('non_finite_input'), a dt that is not finite, <= 0 or > 1 s "
          "('invalid_period'), a non-finite torque ('non_finite_output') or a state update "
          "that would not be finite ('non_finite_state'), tau = 0 and the controller keeps its "
          "state.")
      .def("reset", &control::TrackingController::reset,
           "Back to the initial state (integrators, adapted gains, event counter).")
      .def_property_readonly("dof", &control::TrackingController::dof)
      .def_property_readonly(
          "type_name",
          [](const control::TrackingController& c) { return std::string(c.typeName()); })
      .def_property_readonly("tracking_error", &control::TrackingController::trackingError,
                             "e = q - q_r after the last step, (n,).")
      .def_property_readonly("sliding_variable", &control::TrackingController::slidingVariable,
                             "sigma = e' + c e after the last step, (n,).")
      .def_property_readonly("gain_used", &control::TrackingController::gainUsed,
                             "The gain logged as gamma in the last step, (n,).")
      .def_property_readonly("non_finite_events", &control::TrackingController::nonFiniteEvents);

  py::class_<control::AdaptiveSuperTwisting, control::TrackingController>(
      m, "AdaptiveSuperTwisting",
      "Computed torque with the paper's adaptive super-twisting term. The controller keeps its "
      "own copy of the model.")
      .def(py::init([](const model::DynamicsModel& controller_model,
                       const control::AdaptiveSuperTwistingGains& gains) {
             return std::make_unique<control::AdaptiveSuperTwisting>(controller_model.clone(),
                                                                     gains);
           }),
           py::arg("model"), py::arg("gains"))
      .def_property_readonly("gamma", &control::AdaptiveSuperTwisting::gamma,
                             "The gain gamma the next step will use, (n,).")
      .def_property_readonly("gamma_used", &control::AdaptiveSuperTwisting::gammaUsed)
      .def_property_readonly("sign_integral", &control::AdaptiveSuperTwisting::signIntegral,
                             "xi, the integral of sgn(sigma), (n,).");

  // ---- safety layer ---------------------------------------------------------------------
  safetwist::python::bindInterfaces(m);  // ReferenceStage, TorqueStage, Trajectory
  py::class_<safety::LinearConstraint>(m, "LinearConstraint",
                                       "w^T q + b <= 0, tightened by tolerance (eq. 31).")
      .def(py::init([](const Vector& w, double b, double tolerance) {
             return safety::LinearConstraint{w, b, tolerance};
           }),
           py::arg("w"), py::arg("b"), py::arg("tolerance") = 0.0)
      .def_readwrite("w", &safety::LinearConstraint::w)
      .def_readwrite("b", &safety::LinearConstraint::b)
      .def_readwrite("tolerance", &safety::LinearConstraint::tolerance);

  py::class_<safety::ReferenceShaper, safety::ReferenceStage>(
      m, "ReferenceShaper", "The paper's safety layer: q_r = projection of q_d onto S (eq. 32).")
      .def(py::init([](int dof, std::vector<safety::LinearConstraint> constraints) {
             return std::make_unique<safety::ReferenceShaper>(
                 safety::LinearConstraintSet(dof, std::move(constraints)));
           }),
           py::arg("dof"), py::arg("constraints"))
      .def(
          "shape",
          [](safety::ReferenceShaper& self, const Vector& qd, const Vector& qd_dot,
             const Vector& qd_ddot) {
            const int n = self.dof();
            safetwist::checkSize("qd", qd.size(), n);
            safetwist::checkSize("qd_dot", qd_dot.size(), n);
            safetwist::checkSize("qd_ddot", qd_ddot.size(), n);
            Vector qr(n), qr_dot(n), qr_ddot(n);
            const Status status = self.shape(qd, qd_dot, qd_ddot, qr, qr_dot, qr_ddot);
            return py::make_tuple(qr, qr_dot, qr_ddot, statusName(status));
          },
          py::arg("qd"), py::arg("qd_dot"), py::arg("qd_ddot"),
          "(q_r, q_r', q_r'', status), each (n,), from q_d, q_d', q_d'' (n,).");

  // ---- registries: every law (and its parameters) by name ------------------------------------
  safetwist::python::bindRegistries(m, config_error);

  // ---- scenarios ------------------------------------------------------------------------
  py::class_<scenario::Scenario>(m, "Scenario", "A validated scenario (see docs/scenario.md).")
      .def_readonly("name", &scenario::Scenario::name)
      .def_property_readonly("dof", [](const scenario::Scenario& s) { return s.robot->dof(); })
      .def_property_readonly("robot",
                             [](const scenario::Scenario& s) { return s.robot_description; })
      .def_property_readonly("controller_type",
                             [](const scenario::Scenario& s) { return s.controller.type(); })
      .def_property_readonly(
          "controller_parameters",
          [](const scenario::Scenario& s) {
            return safetwist::python::toDict(s.controller.law->schema, s.controller.parameters);
          },
          "The controller's parameters, complete (defaults filled in): key -> float, array, "
          "str or None (absent); make_controller(s.controller_type, s.controller_model(), "
          "**s.controller_parameters) builds the scenario's controller.")
      .def_property_readonly("safety_method",
                             [](const scenario::Scenario& s) { return s.safety.method(); })
      .def_property_readonly(
          "safety_parameters",
          [](const scenario::Scenario& s) {
            return s.safety.stage
                       ? safetwist::python::toDict(s.safety.stage->schema, s.safety.parameters)
                       : py::dict();
          },
          "The safety stage's parameters, complete, as controller_parameters.")
      .def_property_readonly(
          "constraints", [](const scenario::Scenario& s) { return s.constraints; },
          "The linear position constraints (`constraints`).")
      .def_property_readonly(
          "control_period",
          [](const scenario::Scenario& s) { return 1.0 / s.settings.control_rate; })
      .def(
          "controller",
          [](const scenario::Scenario& s) {
            return s.controller.build(s.controller_model->clone());
          },
          "A fresh copy of the scenario's controller (any type), in its initial state.")
      .def(
          "controller_model",
          [](const scenario::Scenario& s) { return s.controller_model->clone(); },
          "A copy of the controller's model (M^, C^, G^, F^).")
      .def(
          "desired",
          [](const scenario::Scenario& s, double t) {
            const int n = s.robot->dof();
            Vector q(n), v(n), a(n);
            s.trajectory->sample(t, q, v, a);
            return py::make_tuple(q, v, a);
          },
          py::arg("t"), "(q_d, q_d', q_d'') at time t [s], each (n,).");

  m.def("load_scenario", &scenario::loadScenario, py::arg("path"),
        py::arg("overrides") = std::vector<std::string>{},
        "Loads and validates a scenario file; overrides are the CLI's --set KEY=VALUE strings.");
  m.def("load_scenario_from_string", &scenario::loadScenarioFromString, py::arg("text"),
        py::arg("name"), py::arg("overrides") = std::vector<std::string>{},
        "The same from YAML (or JSON) text; name stands in for the path in error messages.");
  m.def(
      "compare",
      [](const std::string& path, const std::vector<std::string>& methods,
         const std::vector<std::string>& overrides, bool logs) {
        return compareScenario(
            [&](const std::vector<std::string>& all) { return scenario::loadScenario(path, all); },
            overrides, methods, logs);
      },
      py::arg("path"), py::arg("methods") = std::vector<std::string>{},
      py::arg("overrides") = std::vector<std::string>{}, py::arg("logs") = false,
      "`safetwist compare` of a scenario file, in memory: 'comparison_csv' (the text of "
      "comparison.csv) and 'methods' (name -> 'summary_json', 'status', with logs 'log').");
  m.def(
      "compare_from_string",
      [](const std::string& text, const std::string& name, const std::vector<std::string>& methods,
         const std::vector<std::string>& overrides, bool logs) {
        return compareScenario(
            [&](const std::vector<std::string>& all) {
              return scenario::loadScenarioFromString(text, name, all);
            },
            overrides, methods, logs);
      },
      py::arg("text"), py::arg("name"), py::arg("methods") = std::vector<std::string>{},
      py::arg("overrides") = std::vector<std::string>{}, py::arg("logs") = false,
      "The same from YAML (or JSON) text.");
  m.def("sweep", &sweepScenario, py::arg("scenario"), py::arg("runs"), py::arg("seed") = 0,
        py::arg("jobs") = 1,
        "`safetwist sweep` in memory: 'runs_csv' and 'summary_json' (the texts the CLI "
        "writes).");
  m.def("run", &runScenario, py::arg("scenario"),
        "Runs the scenario as `safetwist run` does, without files: a dict with 'log' (column "
        "name -> (ticks,) float64 array, the values of log.csv), 'summary_json' (the text of "
        "summary.json), 'status' and 'stop_reason'.");
}
