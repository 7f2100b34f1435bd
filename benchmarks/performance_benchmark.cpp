// The performance benchmarks: what a control tick, a whole run, its log, a sweep and the
// safety layer cost, each reported against its own anchor measured in the same run (the
// ratio table after Google Benchmark's table: one row per benchmark and anchor, ratio =
// median time / median anchor time; ratio_reporter.hpp, and anchors() at the end here).
//
//   cmake --build build --target performance_benchmark
//   build/benchmarks/performance_benchmark --benchmark_repetitions=5
//   --benchmark_report_aggregates_only=true
//
// (a quick check: --benchmark_min_time=0.05; Debian 12's benchmark 1.7.1 takes a plain
// number of seconds). The whole program takes about two minutes with 5 repetitions.
//
// What is measured, and against what:
//   1. BM_ControllerStep_*: one control tick of the paper's method, the safety layer
//      (ReferenceShaper::shape on the scenario's constraints) then AdaptiveSuperTwisting::step
//      (computed torque through its model), cycling through 1024 random states and
//      references drawn before the timed loop (half of the q_d outside the tightened set).
//      3R with the full model (Planar3rLumped::paper()), 3R with scenarios/paper.yaml's own
//      model (constant inertia + the robot's bias), 7-DoF Panda with MujocoModel and the 15
//      constraints of scenarios/panda-limits.yaml. Anchors, same arm and same states: one
//      mj_forward, one mj_step (the file's integrator: RK4 in both files) on an mjModel /
//      mjData of our own, and one inverse-dynamics call of the controller's model alone
//      (the floor of computed torque).
//   2. BM_PaperRun_EndToEnd: scenarios/paper.yaml, 70 s = 70 001 ticks with RK4, with its
//      metrics and summary.json text (what `safetwist run` computes, in memory). Anchor: 70 000
//      RK4 mj_step calls of models/planar3r_paper.xml. Also its parts against the run:
//      building the simulator, building + running it, the metrics, summary.json's text.
//   3. BM_PaperRun_WithLogCsv / BM_LogCsv_WriteOnly: the same run and then log.csv as the
//      CLI writes it (SimulationLog::writeCsv), into a temporary directory; bytes/s (of
//      real time: the writing waits for the kernel too).
//      Anchor: the end-to-end run (so the ratio is 1 + the share the log adds).
//   4. BM_Sweep_RobustMismatch: runSweep of scenarios/robust-mismatch.yaml (the paper run
//      with a +-30 % controller-model mismatch drawn per run), 8 runs of 70 s per
//      iteration, on 1 and 2 threads (real time); runs_per_s. The 2-thread case is
//      anchored at the 1-thread case: ratio < 0.56 means a speed-up of 1.8 or more. Only
//      on an otherwise idle machine: the load_1min counter shows other processes' load.
//   5. BM_ReferenceShaper_Random{3D,7D}/r and BM_CbfQpFilter_Random{3D_3R,7D_Panda}/r: the
//      safety layer alone on random sets of r = 2, 8, 32 constraints (fixed seeds). The
//      r = 2 case is anchored at the inverse dynamics of its arm (3R for the shaper, whose
//      cost does not depend on a model, and for the 3R filter; the Panda's for the Panda
//      filter), and r = 8, 32 at r = 2 of the same family, so their ratios are the scaling
//      in r.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <memory>
#include <random>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <benchmark/benchmark.h>
#include <mujoco/mujoco.h>

#include "safetwist/common/status.hpp"
#include "safetwist/control/adaptive_super_twisting.hpp"
#include "safetwist/model/planar3r_lumped.hpp"
#include "safetwist/mujoco/mujoco_model.hpp"
#include "safetwist/safety/cbf_qp_filter.hpp"
#include "safetwist/safety/linear_constraint_set.hpp"
#include "safetwist/safety/reference_shaper.hpp"
#include "safetwist/scenario/run_summary.hpp"
#include "safetwist/scenario/scenario.hpp"
#include "safetwist/scenario/sweep.hpp"
#include "safetwist/sim/metrics.hpp"
#include "safetwist/sim/simulator.hpp"

#include "ratio_reporter.hpp"

namespace {

using safetwist::Status;
using safetwist::Vector;
namespace control = safetwist::control;
namespace fs = std::filesystem;
namespace model = safetwist::model;
namespace mj = safetwist::mujoco;
namespace safety = safetwist::safety;
namespace scenario = safetwist::scenario;
namespace sim = safetwist::sim;

constexpr int kCount = 1024;    // random inputs per benchmark, cycled through
constexpr long kSweepRuns = 8;  // runs per iteration of the sweep benchmarks
constexpr int kMuJoCoSteps = 70000;

std::string sourcePath(const std::string& relative) {
  return std::string(SAFETWIST_SOURCE_DIR) + "/" + relative;
}

// ---- inputs (drawn once, outside every timed loop) --------------------------------------

Vector uniformVector(std::mt19937& rng, const Vector& low, const Vector& high) {
  Vector x(low.size());
  for (Eigen::Index j = 0; j < x.size(); ++j) {
    x[j] = std::uniform_real_distribution<double>(low[j], high[j])(rng);
  }
  return x;
}
Vector uniformVector(std::mt19937& rng, int n, double low, double high) {
  return uniformVector(rng, Vector::Constant(n, low), Vector::Constant(n, high));
}

bool insideTightened(const safety::LinearConstraintSet& set, const Vector& q) {
  Vector s(set.size());
  set.tightenedValues(q, s);
  return set.size() == 0 || s.maxCoeff() <= 0.0;
}

/// kCount points from `draw`, alternately inside and outside the tightened set of `set`
/// (rejection sampling): exactly half of them outside.
template <class Draw>
std::vector<Vector> halfOutside(const safety::LinearConstraintSet& set, Draw draw) {
  std::vector<Vector> points;
  while (static_cast<int>(points.size()) < kCount) {
    Vector q = draw();
    if (insideTightened(set, q) == (points.size() % 2 == 0)) points.push_back(std::move(q));
  }
  return points;
}

/// A controller-step workload: the measured state (q, q') and the desired (q_d, q_d',
/// q_d'') of each tick; also the inputs of the anchors (q, q' and q_d'' as the
/// acceleration of the inverse dynamics).
struct ArmInputs {
  std::vector<Vector> q, v, qd, vd, ad;
};

/// The paper's arm: q uniform in [-3, 3]^3 (q1 + q2 + q3 reaches +-9), q' in [-1, 1]^3,
/// q_d in [-3.5, 3.5]^3 (half outside |q1 + q2 + q3| <= 2.9), q_d' in [-1, 1]^3, q_d'' in
/// [-3, 3]^3.
const ArmInputs& inputs3R() {
  static const ArmInputs in = [] {
    const safety::LinearConstraintSet set(
        3, {{Eigen::Vector3d(1, 1, 1), -3.0, 0.1}, {Eigen::Vector3d(-1, -1, -1), -3.0, 0.1}});
    std::mt19937 rng(1);
    ArmInputs result;
    result.qd = halfOutside(set, [&] { return uniformVector(rng, 3, -3.5, 3.5); });
    for (int k = 0; k < kCount; ++k) {
      result.q.push_back(uniformVector(rng, 3, -3.0, 3.0));
      result.v.push_back(uniformVector(rng, 3, -1.0, 1.0));
      result.vd.push_back(uniformVector(rng, 3, -1.0, 1.0));
      result.ad.push_back(uniformVector(rng, 3, -3.0, 3.0));
    }
    return result;
  }();
  return in;
}

const scenario::Scenario& pandaScenario() {
  static const scenario::Scenario s =
      scenario::loadScenario(sourcePath("scenarios/panda-limits.yaml"));
  return s;
}
safety::LinearConstraintSet pandaConstraints() {
  return safety::LinearConstraintSet(7, pandaScenario().constraints);
}

/// The Panda: q uniform inside its joint ranges (models/panda.xml) shrunk by 0.05 rad, so
/// that MuJoCo's joint-limit constraints stay inactive in the mj_step anchor; q' in
/// [-1, 1]^7; q_d in the ranges widened by 0.3 rad, half of them outside the 15 tightened
/// constraints of panda-limits.yaml; q_d' in [-1, 1]^7, q_d'' in [-3, 3]^7.
const ArmInputs& inputsPanda() {
  static const ArmInputs in = [] {
    const mj::MujocoModel panda(sourcePath("models/panda.xml"));
    const mjModel& m = panda.mjModelRef();
    Vector low(m.nq), high(m.nq);
    for (int j = 0; j < m.nq; ++j) {
      const std::ptrdiff_t joint = j;
      low[j] = m.jnt_range[2 * joint];
      high[j] = m.jnt_range[2 * joint + 1];
    }
    const safety::LinearConstraintSet set = pandaConstraints();
    std::mt19937 rng(2);
    ArmInputs result;
    result.qd = halfOutside(set, [&] {
      return uniformVector(rng, low - Vector::Constant(m.nq, 0.3),
                           high + Vector::Constant(m.nq, 0.3));
    });
    for (int k = 0; k < kCount; ++k) {
      result.q.push_back(uniformVector(rng, low + Vector::Constant(m.nq, 0.05),
                                       high - Vector::Constant(m.nq, 0.05)));
      result.v.push_back(uniformVector(rng, 7, -1.0, 1.0));
      result.vd.push_back(uniformVector(rng, 7, -1.0, 1.0));
      result.ad.push_back(uniformVector(rng, 7, -3.0, 3.0));
    }
    return result;
  }();
  return in;
}

// ---- 1. the controller step and its anchors --------------------------------------------

/// An mjModel and mjData of our own, loaded by mj_loadXML with the file's options.
struct MjArm {
  mj::MjModelPtr model;
  mj::MjDataPtr data;
  explicit MjArm(const std::string& file) {
    char error[1000] = "";
    model.reset(mj_loadXML(file.c_str(), nullptr, error, sizeof(error)));
    if (!model) throw std::runtime_error(file + ": " + error);
    data.reset(mj_makeData(model.get()));
  }
};

/// One MuJoCo call per iteration (mj_forward or mj_step), with qpos, qvel set to the
/// workload's q, q' first (ctrl = qfrc_applied = 0): the physics engine's own cost of one
/// evaluation / one step of the same arm at the same states.
void mujocoAnchor(benchmark::State& state, const char* file, const ArmInputs& in,
                  void (*call)(const mjModel*, mjData*)) {
  MjArm arm(sourcePath(file));
  const mjModel* m = arm.model.get();
  mjData* d = arm.data.get();
  int k = 0;
  for (auto _ : state) {
    mju_copy(d->qpos, in.q[k].data(), static_cast<int>(m->nq));
    mju_copy(d->qvel, in.v[k].data(), static_cast<int>(m->nv));
    call(m, d);
    benchmark::DoNotOptimize(d->qacc);
    benchmark::ClobberMemory();
    k = (k + 1) % kCount;
  }
}

void BM_Anchor_MjForward_3R(benchmark::State& state) {
  mujocoAnchor(state, "models/planar3r_paper.xml", inputs3R(), mj_forward);
}
void BM_Anchor_MjStep_3R(benchmark::State& state) {
  mujocoAnchor(state, "models/planar3r_paper.xml", inputs3R(), mj_step);
}
void BM_Anchor_InverseDynamics_3R(benchmark::State& state) {
  // Planar3rLumped::paper() (the project's usual anchor, as in control_loop_benchmark).
  safetwist::benchmarks::runInverseDynamicsAnchor(state, inputs3R().q, inputs3R().v, inputs3R().ad);
}
void BM_Anchor_MjForward_Panda(benchmark::State& state) {
  mujocoAnchor(state, "models/panda.xml", inputsPanda(), mj_forward);
}
void BM_Anchor_MjStep_Panda(benchmark::State& state) {
  mujocoAnchor(state, "models/panda.xml", inputsPanda(), mj_step);
}
void BM_Anchor_InverseDynamics_Panda(benchmark::State& state) {
  // MujocoModel::inverseDynamics (mj_fwdPosition, mj_fwdVelocity, mj_mulM), the Panda's floor.
  mj::MujocoModel panda(sourcePath("models/panda.xml"));
  const ArmInputs& in = inputsPanda();
  Vector tau(7);
  int k = 0;
  for (auto _ : state) {
    panda.inverseDynamics(in.q[k], in.v[k], in.ad[k], tau);
    benchmark::DoNotOptimize(tau.data());
    benchmark::ClobberMemory();
    k = (k + 1) % kCount;
  }
}
BENCHMARK(BM_Anchor_MjForward_3R);
BENCHMARK(BM_Anchor_MjStep_3R);
BENCHMARK(BM_Anchor_InverseDynamics_3R);
BENCHMARK(BM_Anchor_MjForward_Panda);
BENCHMARK(BM_Anchor_MjStep_Panda);
BENCHMARK(BM_Anchor_InverseDynamics_Panda);

/// The gains of a scenario whose controller is adaptive_super_twisting.
control::AdaptiveSuperTwistingGains astGains(const scenario::Scenario& s) {
  return control::AdaptiveSuperTwistingGains::schema().build(s.controller.parameters);
}

/// One tick: shape (q_d, q_d', q_d'') -> (q_r, q_r', q_r''), then the controller at the
/// measured (q, q'). The controller is reset each time the 1024 inputs start over, so its
/// adapted gains stay those of a bounded sequence (1 reset per 1024 ticks, in the timing).
void controllerStep(benchmark::State& state, std::unique_ptr<model::DynamicsModel> controller_model,
                    const control::AdaptiveSuperTwistingGains& gains,
                    const safety::LinearConstraintSet& constraints, const ArmInputs& in) {
  const int n = controller_model->dof();
  safety::ReferenceShaper shaper(constraints);
  control::AdaptiveSuperTwisting controller(std::move(controller_model), gains);
  Vector qr(n), vr(n), ar(n), tau(n);
  int k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(shaper.shape(in.qd[k], in.vd[k], in.ad[k], qr, vr, ar));
    benchmark::DoNotOptimize(controller.step({in.q[k], in.v[k], qr, vr, ar}, 1e-3, tau));
    benchmark::DoNotOptimize(tau.data());
    benchmark::ClobberMemory();
    if (++k == kCount) {
      k = 0;
      controller.reset();
    }
  }
}

const scenario::Scenario& paperScenario() {
  static const scenario::Scenario s = scenario::loadScenario(sourcePath("scenarios/paper.yaml"));
  return s;
}
safety::LinearConstraintSet paperConstraints() {
  return safety::LinearConstraintSet(3, paperScenario().constraints);
}

void BM_ControllerStep_3R_FullModel(benchmark::State& state) {
  // Controller model = the plant's model, Planar3rLumped::paper(); gains of paper.yaml.
  controllerStep(state, std::make_unique<model::Planar3rLumped>(model::Planar3rLumped::paper()),
                 astGains(paperScenario()), paperConstraints(), inputs3R());
}
void BM_ControllerStep_3R_PaperModel(benchmark::State& state) {
  // paper.yaml's own controller model: ConstantInertiaModel diag(0.8, 0.5, 0.35) with the
  // robot's bias (as loaded from the file).
  controllerStep(state, paperScenario().controller_model->clone(), astGains(paperScenario()),
                 paperConstraints(), inputs3R());
}
void BM_ControllerStep_Panda(benchmark::State& state) {
  // MujocoModel of models/panda.xml; gains and 15 constraints of panda-limits.yaml.
  controllerStep(state, std::make_unique<mj::MujocoModel>(sourcePath("models/panda.xml")),
                 astGains(pandaScenario()), pandaConstraints(), inputsPanda());
}
BENCHMARK(BM_ControllerStep_3R_FullModel);
BENCHMARK(BM_ControllerStep_3R_PaperModel);
BENCHMARK(BM_ControllerStep_Panda);

// ---- 2. the paper's scenario end to end ---------------------------------------------------

/// What `safetwist run` computes after the run, in memory: the metrics and summary.json.
std::string summaryOf(const scenario::Scenario& s, const sim::Simulator& simulator, Status status) {
  const sim::Metrics metrics =
      sim::computeMetrics(simulator.log(), simulator.constraints(), simulator.controlPeriod());
  return scenario::summaryJson(s, metrics, status, simulator.stoppedAt(),
                               simulator.stopDescription());
}

void BM_PaperRun_EndToEnd(benchmark::State& state) {
  // Timed per iteration: makeSimulator() (clones the models, trajectory and disturbance
  // and allocates the 70 001-row log: ~15 us, BM_PaperRun_MakeSimulator, as the log's
  // pages are only touched, hence paid for, during the run; cheap, so it is included),
  // the 70 s run (70 001 ticks, RK4), computeMetrics and summaryJson. Not timed: loading
  // the YAML (once). This is `safetwist run` without writing files and figures.
  const scenario::Scenario& s = paperScenario();
  long ticks = 0;
  for (auto _ : state) {
    const auto simulator = s.makeSimulator();
    const Status status = simulator->run();
    const std::string summary = summaryOf(s, *simulator, status);
    benchmark::DoNotOptimize(summary.data());
    ticks += simulator->log().rows();
  }
  state.counters["ticks_per_s"] =
      benchmark::Counter(static_cast<double>(ticks), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_PaperRun_EndToEnd)->Unit(benchmark::kMillisecond);

void BM_PaperRun_MakeSimulator(benchmark::State& state) {
  // The part of the end-to-end run that builds the simulator.
  const scenario::Scenario& s = paperScenario();
  for (auto _ : state) {
    auto simulator = s.makeSimulator();
    benchmark::DoNotOptimize(simulator.get());
  }
}
BENCHMARK(BM_PaperRun_MakeSimulator)->Unit(benchmark::kMillisecond);

void BM_PaperRun_SimulatorOnly(benchmark::State& state) {
  // The part that builds and runs the simulator (70 001 ticks), without the metrics.
  const scenario::Scenario& s = paperScenario();
  for (auto _ : state) {
    const auto simulator = s.makeSimulator();
    benchmark::DoNotOptimize(simulator->run());
    benchmark::DoNotOptimize(simulator->log().rows());
  }
}
BENCHMARK(BM_PaperRun_SimulatorOnly)->Unit(benchmark::kMillisecond);

void BM_PaperRun_Metrics(benchmark::State& state) {
  // The part that computes the metrics (sim::computeMetrics), on a finished run's log.
  const scenario::Scenario& s = paperScenario();
  const auto simulator = s.makeSimulator();
  benchmark::DoNotOptimize(simulator->run());
  for (auto _ : state) {
    const sim::Metrics metrics =
        sim::computeMetrics(simulator->log(), simulator->constraints(), simulator->controlPeriod());
    benchmark::DoNotOptimize(metrics.max_constraint_value);
  }
}
BENCHMARK(BM_PaperRun_Metrics)->Unit(benchmark::kMillisecond);

void BM_PaperRun_SummaryJson(benchmark::State& state) {
  // The part that writes summary.json's text from the metrics.
  const scenario::Scenario& s = paperScenario();
  const auto simulator = s.makeSimulator();
  const Status status = simulator->run();
  const sim::Metrics metrics =
      sim::computeMetrics(simulator->log(), simulator->constraints(), simulator->controlPeriod());
  for (auto _ : state) {
    const std::string summary = scenario::summaryJson(s, metrics, status, simulator->stoppedAt(),
                                                      simulator->stopDescription());
    benchmark::DoNotOptimize(summary.data());
  }
}
BENCHMARK(BM_PaperRun_SummaryJson)->Unit(benchmark::kMillisecond);

void BM_Anchor_MuJoCo70kRK4_3R(benchmark::State& state) {
  // models/planar3r_paper.xml with RK4 at 1 ms (set explicitly; the file says the same),
  // from q = q' = 0 (mj_resetData each iteration), 70 000 mj_step calls with the constant
  // qfrc_applied = (0.3, 0.2, 0.1) N m (the amplitudes of the paper's disturbance), so the
  // arm spins up and moves through many configurations: what MuJoCo alone needs to
  // simulate the 70 s of the paper's arm, with no controller.
  MjArm arm(sourcePath("models/planar3r_paper.xml"));
  mjModel* m = arm.model.get();
  mjData* d = arm.data.get();
  m->opt.integrator = mjINT_RK4;
  m->opt.timestep = 0.001;
  for (auto _ : state) {
    mj_resetData(m, d);
    d->qfrc_applied[0] = 0.3;
    d->qfrc_applied[1] = 0.2;
    d->qfrc_applied[2] = 0.1;
    for (int k = 0; k < kMuJoCoSteps; ++k) mj_step(m, d);
    benchmark::DoNotOptimize(d->qpos);
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_Anchor_MuJoCo70kRK4_3R)->Unit(benchmark::kMillisecond);

// ---- 3. logging ---------------------------------------------------------------------------

/// A fresh directory under the system's temporary directory, removed with everything in it
/// when this goes out of scope.
struct TemporaryDirectory {
  fs::path path;
  TemporaryDirectory() {
    static int counter = 0;
    path =
        fs::temp_directory_path() / ("safetwist-performance-benchmark-" +
                                     std::to_string(::getpid()) + "-" + std::to_string(counter++));
    fs::create_directories(path);
  }
  ~TemporaryDirectory() {
    std::error_code ignored;
    fs::remove_all(path, ignored);
  }
  TemporaryDirectory(const TemporaryDirectory&) = delete;
  TemporaryDirectory& operator=(const TemporaryDirectory&) = delete;
};

void BM_PaperRun_WithLogCsv(benchmark::State& state) {
  // BM_PaperRun_EndToEnd, then log.csv written as `safetwist run` writes it
  // (SimulationLog::writeCsv: every tick, every column, shortest round-trip numbers), into
  // a temporary directory (overwritten each iteration). Bytes = the size of log.csv.
  const scenario::Scenario& s = paperScenario();
  const TemporaryDirectory directory;
  const std::string file = (directory.path / "log.csv").string();
  std::int64_t bytes = 0;
  for (auto _ : state) {
    const auto simulator = s.makeSimulator();
    const Status status = simulator->run();
    const std::string summary = summaryOf(s, *simulator, status);
    benchmark::DoNotOptimize(summary.data());
    simulator->log().writeCsv(file);
    bytes += static_cast<std::int64_t>(fs::file_size(file));
  }
  state.SetBytesProcessed(bytes);
}
BENCHMARK(BM_PaperRun_WithLogCsv)->UseRealTime()->Unit(benchmark::kMillisecond);

void BM_LogCsv_WriteOnly(benchmark::State& state) {
  // Only the writing of log.csv, from a finished run's log: the writer's throughput.
  const scenario::Scenario& s = paperScenario();
  const auto simulator = s.makeSimulator();
  benchmark::DoNotOptimize(simulator->run());
  const TemporaryDirectory directory;
  const std::string file = (directory.path / "log.csv").string();
  std::int64_t bytes = 0;
  for (auto _ : state) {
    simulator->log().writeCsv(file);
    bytes += static_cast<std::int64_t>(fs::file_size(file));
  }
  state.SetBytesProcessed(bytes);
  state.counters["rows"] = static_cast<double>(simulator->log().rows());
}
BENCHMARK(BM_LogCsv_WriteOnly)->UseRealTime()->Unit(benchmark::kMillisecond);

// ---- 4. sweeps ----------------------------------------------------------------------------

void BM_Sweep_RobustMismatch(benchmark::State& state) {
  // runSweep with 8 runs of scenarios/robust-mismatch.yaml (seed 1: the same 8 drawn models
  // every iteration, whatever the thread count) on state.range(0) threads; the runs' metrics
  // are computed, nothing is written. Real time, since the work is on the sweep's threads.
  static const scenario::Scenario s =
      scenario::loadScenario(sourcePath("scenarios/robust-mismatch.yaml"));
  scenario::SweepOptions options;
  options.runs = kSweepRuns;
  options.seed = 1;
  options.jobs = static_cast<int>(state.range(0));
  // The 1-minute load average before the runs: above ~1 another process holds a core and
  // the 2-thread case cannot scale (the machine has 2 cores, shared).
  double load[1] = {0.0};
  if (getloadavg(load, 1) == 1) state.counters["load_1min"] = load[0];
  double runs = 0;
  for (auto _ : state) {
    const std::vector<scenario::SweepRun> result = scenario::runSweep(s, options);
    benchmark::DoNotOptimize(result.data());
    runs += static_cast<double>(result.size());
  }
  state.counters["runs_per_s"] = benchmark::Counter(runs, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_Sweep_RobustMismatch)->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);

// ---- 5. the safety layer alone ------------------------------------------------------------

/// r random constraints in n-D: unit normals uniform on the sphere, hard offsets b_i in
/// [-2, -1] (the origin is inside by at least 1 in every constraint), tolerance 0.05; the
/// q_d along random directions at a distance uniform in [0, 3] from the origin, exactly
/// half outside the tightened set; q_d', q_d'' in [-1, 1]^n. For the CBF filter: measured
/// q inside the tightened set (same draw, rejection), q' in [-1, 1]^n, tau_nom in
/// [-20, 20]^n. Seed 100 n + r.
struct RandomSet {
  safety::LinearConstraintSet set;
  std::vector<Vector> qd, vd, ad, q, v, tau;
};

safety::LinearConstraintSet randomConstraints(std::mt19937& rng, int n, int r) {
  std::normal_distribution<double> normal;
  std::uniform_real_distribution<double> offset(-2.0, -1.0);
  std::vector<safety::LinearConstraint> constraints;
  for (int i = 0; i < r; ++i) {
    const Vector w = Vector::NullaryExpr(n, [&] { return normal(rng); }).normalized();
    constraints.push_back({w, offset(rng), 0.05});
  }
  return safety::LinearConstraintSet(n, std::move(constraints));
}

const RandomSet& randomSet(int n, int r) {
  static std::map<std::pair<int, int>, std::unique_ptr<RandomSet>> sets;
  auto& entry = sets[{n, r}];
  if (!entry) {
    std::mt19937 rng(static_cast<std::mt19937::result_type>(100 * n + r));
    auto set = randomConstraints(rng, n, r);
    std::normal_distribution<double> normal;
    std::uniform_real_distribution<double> radius(0.0, 3.0);
    const auto draw = [&] {
      return Vector(Vector::NullaryExpr(n, [&] { return normal(rng); }).normalized() * radius(rng));
    };
    entry = std::make_unique<RandomSet>(RandomSet{set, halfOutside(set, draw), {}, {}, {}, {}, {}});
    for (int k = 0; k < kCount; ++k) {
      entry->vd.push_back(uniformVector(rng, n, -1.0, 1.0));
      entry->ad.push_back(uniformVector(rng, n, -1.0, 1.0));
      Vector q = draw();
      while (!insideTightened(set, q)) q = draw();
      entry->q.push_back(q);
      entry->v.push_back(uniformVector(rng, n, -1.0, 1.0));
      entry->tau.push_back(uniformVector(rng, n, -20.0, 20.0));
    }
  }
  return *entry;
}

void shaperOnRandomSet(benchmark::State& state, int n) {
  const RandomSet& in = randomSet(n, static_cast<int>(state.range(0)));
  safety::ReferenceShaper shaper(in.set);
  Vector qr(n), vr(n), ar(n);
  int k = 0;
  long active = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(shaper.shape(in.qd[k], in.vd[k], in.ad[k], qr, vr, ar));
    benchmark::DoNotOptimize(qr.data());
    benchmark::ClobberMemory();
    active += shaper.activeCount();
    k = (k + 1) % kCount;
  }
  // Mean |A| per call (over all calls, inside ones count 0).
  state.counters["mean_active"] =
      static_cast<double>(active) / static_cast<double>(state.iterations());
}

void cbfOnRandomSet(benchmark::State& state, int n, std::unique_ptr<model::DynamicsModel> m) {
  const RandomSet& in = randomSet(n, static_cast<int>(state.range(0)));
  safety::CbfQpFilter filter(in.set, std::move(m));
  Vector tau(n);
  int k = 0;
  long active = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(filter.filter(in.q[k], in.v[k], in.tau[k], tau));
    benchmark::DoNotOptimize(tau.data());
    benchmark::ClobberMemory();
    active += filter.activeCount() > 0;
    k = (k + 1) % kCount;
  }
  state.counters["active_share"] =
      static_cast<double>(active) / static_cast<double>(state.iterations());
}

void BM_ReferenceShaper_Random3D(benchmark::State& state) { shaperOnRandomSet(state, 3); }
void BM_ReferenceShaper_Random7D(benchmark::State& state) { shaperOnRandomSet(state, 7); }
void BM_CbfQpFilter_Random3D_3R(benchmark::State& state) {
  cbfOnRandomSet(state, 3, std::make_unique<model::Planar3rLumped>(model::Planar3rLumped::paper()));
}
void BM_CbfQpFilter_Random7D_Panda(benchmark::State& state) {
  cbfOnRandomSet(state, 7, std::make_unique<mj::MujocoModel>(sourcePath("models/panda.xml")));
}
BENCHMARK(BM_ReferenceShaper_Random3D)->Arg(2)->Arg(8)->Arg(32);
BENCHMARK(BM_ReferenceShaper_Random7D)->Arg(2)->Arg(8)->Arg(32);
BENCHMARK(BM_CbfQpFilter_Random3D_3R)->Arg(2)->Arg(8)->Arg(32);
BENCHMARK(BM_CbfQpFilter_Random7D_Panda)->Arg(2)->Arg(8)->Arg(32);

/// Each benchmark's anchors (benchmarks not listed are anchors: no ratio).
safetwist::benchmarks::AnchorMap anchors() {
  safetwist::benchmarks::AnchorMap a;
  // A controller step against one mj_step, one mj_forward and one inverse dynamics (the
  // floor) of the same arm.
  const auto arm = [](const std::string& suffix) {
    return std::vector<std::string>{"BM_Anchor_MjStep" + suffix, "BM_Anchor_MjForward" + suffix,
                                    "BM_Anchor_InverseDynamics" + suffix};
  };
  a["BM_ControllerStep_3R_FullModel"] = arm("_3R");
  a["BM_ControllerStep_3R_PaperModel"] = arm("_3R");
  a["BM_ControllerStep_Panda"] = arm("_Panda");
  a["BM_PaperRun_EndToEnd"] = {"BM_Anchor_MuJoCo70kRK4_3R"};
  a["BM_PaperRun_MakeSimulator"] = {"BM_PaperRun_EndToEnd"};
  a["BM_PaperRun_SimulatorOnly"] = {"BM_PaperRun_EndToEnd"};
  a["BM_PaperRun_Metrics"] = {"BM_PaperRun_EndToEnd"};
  a["BM_PaperRun_SummaryJson"] = {"BM_PaperRun_EndToEnd"};
  a["BM_PaperRun_WithLogCsv"] = {"BM_PaperRun_EndToEnd"};
  a["BM_LogCsv_WriteOnly"] = {"BM_PaperRun_EndToEnd"};
  a["BM_Sweep_RobustMismatch/1"] = {"BM_PaperRun_EndToEnd"};       // ~8 if a sweep run = a run
  a["BM_Sweep_RobustMismatch/2"] = {"BM_Sweep_RobustMismatch/1"};  // < 0.56: >= 1.8x
  const std::pair<const char*, const char*> families[] = {
      {"BM_ReferenceShaper_Random3D", "BM_Anchor_InverseDynamics_3R"},
      {"BM_ReferenceShaper_Random7D", "BM_Anchor_InverseDynamics_3R"},
      {"BM_CbfQpFilter_Random3D_3R", "BM_Anchor_InverseDynamics_3R"},
      {"BM_CbfQpFilter_Random7D_Panda", "BM_Anchor_InverseDynamics_Panda"}};
  for (const auto& [family, anchor] : families) {
    const std::string base = std::string(family) + "/2";
    a[base] = {anchor};
    a[std::string(family) + "/8"] = {base};
    a[std::string(family) + "/32"] = {base};
  }
  return a;
}

}  // namespace

int main(int argc, char** argv) {
  return safetwist::benchmarks::runWithRatios(argc, argv, anchors());
}
