// The task-space and self-collision barriers on the Panda (models/panda.xml), per control
// tick, against one mj_step of the same model measured in the same run (the ratio table
// after Google Benchmark's table: ratio = median time / median anchor time; one row per
// anchor, RK4 and Euler; ratio_reporter.hpp).
//
//   cmake --build build --target task_space_benchmark
//   build/benchmarks/task_space_benchmark --benchmark_repetitions=5
//   --benchmark_report_aggregates_only=true
//
// (a quick check: --benchmark_min_time=0.05). About a minute with 5 repetitions.
//
// The barriers (barrierPairs() below, the first m of one list of 64, m = 1, 4, 16, 64):
// pieces on the last links (the flange site as a sphere of 4 cm; the capsules of links 7, 6
// and 4, the sphere of link 5, all geoms of the file) against twelve obstacles (a table and
// two walls as half-spaces, three spheres, two oriented boxes, two capsules, one of them
// moving as a sum of sines, two cylinders), and four self-collision pairs against the upper
// arm (link 2's capsule). The first 1 is the hand against the table, the first 4 add a
// sphere, a box and the hand against the upper arm; the first 16 hold every obstacle type,
// every piece type and two self-collision pairs.
//
// The workload, per barrier count: a 2 s periodic desired trajectory (2000 ticks at 1 kHz)
// that drives the hand down through the table and back, sweeping sideways (q1) past the
// sphere and the box; and, drawn from it before the timed loops, a closed-loop run of the
// same 2000 ticks (MuJoCo plant, RK4 at 1 ms, tau applied as qfrc_applied, joint-limit
// forces off so that the plant is the stages' model) per safety stage and barrier count,
// which gives each timed call the measured state (and, for the CBF filter, the nominal
// torque) that it has in a real run, so that some barriers are active (counters: mean
// active rows per call, the share of calls with a row active, the smallest h of the run's
// states in mm: the references for the governor, the measured states for the filter; the
// filter's run with 4 barriers dips to about -5 mm where link 6's capsule, parallel to a
// face of box_1, has its closest point jump from one end to the other, a kink of h). The
// timed loops replay these 2000 ticks cyclically, resetting the governor and the controller
// when the cycle restarts (1 reset per 2000 ticks, timed), so that every timed call repeats
// the closed-loop run's call bit for bit.
//
// What is measured:
//   BM_Anchor_MjStep_{RK4,Euler}: one mj_step of models/panda.xml (its own mjModel / mjData,
//     ctrl = qfrc_applied = 0) with qpos, qvel set to the closed-loop states first.
//   BM_Evaluate/m: TaskSpaceBarriers::evaluate (h, g, h_t, c of the m barriers: one
//     mj_kinematics, mj_comPos, mj_comVel, then mj_jac and mj_jacDot per body carrying a
//     piece, then the m feature distances) at the governor run's reference states.
//   BM_Governor/m: ReferenceGovernor::shape per tick (defaults(1 ms): only the m barriers).
//   BM_CbfFilter/m: CbfQpFilter::filter per tick (defaults(); the controller's model
//     MujocoModel of the same file: M(q) and the bias through MuJoCo).
//   BM_Tick_Governor/m, BM_Tick_CbfFilter/m: the whole controller tick, the safety stage and
//     the law: governor.shape then AdaptiveSuperTwisting::step on (q, q', q_r, q_r', q_r'')
//     (computed torque: one inverse dynamics of the controller's model), or the law on
//     (q, q', q_d, q_d', q_d'') then filter.filter on its torque. The goal is
//     <= 10 us with 16 barriers (1 % of a 1 kHz period).
//   BM_Tick_LawOnly: the law alone on the CBF run's states, the floor of both ticks.
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <benchmark/benchmark.h>
#include <mujoco/mujoco.h>

#include "safetwist/control/adaptive_super_twisting.hpp"
#include "safetwist/geometry/distance.hpp"
#include "safetwist/mujoco/mujoco_model.hpp"
#include "safetwist/mujoco/task_space_barriers.hpp"
#include "safetwist/safety/cbf_qp_filter.hpp"
#include "safetwist/safety/reference_constraint_set.hpp"
#include "safetwist/safety/reference_governor.hpp"
#include "safetwist/scenario/scenario.hpp"
#include "safetwist/trajectory/sine_sum_trajectory.hpp"

#include "ratio_reporter.hpp"

namespace {

using safetwist::Vector;
namespace control = safetwist::control;
namespace geometry = safetwist::geometry;
namespace mj = safetwist::mujoco;
namespace safety = safetwist::safety;
namespace scenario = safetwist::scenario;
namespace trajectory = safetwist::trajectory;

constexpr int kDof = 7;
constexpr double kDt = 1e-3;
constexpr int kTicks = 2000;     // one period of the desired trajectory (2 s at 1 kHz)
constexpr double kPeriod = 2.0;  // s
constexpr double kPi = std::numbers::pi;

std::string sourcePath(const std::string& relative) {
  return std::string(SAFETWIST_SOURCE_DIR) + "/" + relative;
}
const std::string& pandaFile() {
  static const std::string file = sourcePath("models/panda.xml");
  return file;
}

// ---- the barriers -------------------------------------------------------------------------

const mj::RobotGeometryIndex& pandaIndex() {
  static const mj::RobotGeometryIndex index(pandaFile());
  return index;
}

/// The robot's pieces: 0 the hand (flange site, r = 4 cm), 1-4 the geoms of links 7, 6, 5
/// and 4 (capsule, capsule, sphere, capsule), 5 the upper arm (link 2's capsule).
std::vector<mj::RobotPiece> allPieces() {
  const mj::RobotGeometryIndex& index = pandaIndex();
  std::vector<mj::RobotPiece> pieces;
  mj::RobotPiece hand = index.sitePiece(index.site("flange"), 0.04);
  hand.name = "hand";
  pieces.push_back(hand);
  for (const char* geom :
       {"link7_visual", "link6_visual", "link5_visual", "link4_visual_b", "link2_visual"}) {
    std::string type;
    mj::RobotPiece piece = index.geomPiece(index.geom(geom), type);
    if (piece.body < 0) throw std::runtime_error(std::string(geom) + " is a " + type);
    piece.name = geom;
    pieces.push_back(piece);
  }
  return pieces;
}
constexpr int kUpperArm = 5;
constexpr int kObstaclePieces = 5;  // pieces 0-4 meet the obstacles

Eigen::Matrix3d rotation(double angle, const Eigen::Vector3d& axis) {
  return Eigen::AngleAxisd(angle, axis).toRotationMatrix();
}

geometry::Shape shape(geometry::ShapeType type, double radius, double half_length = 0.0,
                      Eigen::Vector3d half_sizes = Eigen::Vector3d::Zero()) {
  geometry::Shape s;
  s.type = type;
  s.radius = radius;
  s.half_length = half_length;
  s.half_sizes = half_sizes;
  return s;
}

/// Twelve obstacles around the workspace (the hand moves in x 0.45-0.65 m, z 0.35-0.6 m,
/// |y| <= 0.25 m).
std::vector<mj::ObstacleShape> allObstacles() {
  using geometry::ShapeType;
  const Eigen::Vector3d x = Eigen::Vector3d::UnitX(), y = Eigen::Vector3d::UnitY(),
                        z = Eigen::Vector3d::UnitZ();
  std::vector<mj::ObstacleShape> o;
  const auto add = [&](const char* name, geometry::Shape s, Eigen::Vector3d p,
                       Eigen::Matrix3d r = Eigen::Matrix3d::Identity()) {
    o.push_back({name, s, p, r, nullptr});
  };
  add("table", shape(ShapeType::kHalfSpace, 0.0), {0.0, 0.0, 0.45});  // 0
  add("wall_front", shape(ShapeType::kHalfSpace, 0.0), {0.8, 0.0, 0.0},
      rotation(-kPi / 2, y));  // local z = world -x                                // 1
  add("wall_side", shape(ShapeType::kHalfSpace, 0.0), {0.0, -0.4, 0.0},
      rotation(-kPi / 2, x));  // local z = world +y                                // 2
  add("ball_1", shape(ShapeType::kSphere, 0.08), {0.55, 0.25, 0.62});  // 3
  add("ball_2", shape(ShapeType::kSphere, 0.05), {0.3, -0.25, 0.9});   // 4
  add("ball_3", shape(ShapeType::kSphere, 0.1), {0.75, -0.2, 0.3});    // 5
  add("box_1", shape(ShapeType::kBox, 0.0, 0.0, {0.1, 0.08, 0.05}), {0.6, -0.3, 0.55},
      rotation(0.3, z));  // 6
  add("box_2", shape(ShapeType::kBox, 0.0, 0.0, {0.05, 0.2, 0.1}), {0.2, 0.35, 0.3},
      rotation(0.2, x));  // 7
  // A forearm across the workspace (axis along y), sweeping up and down at the
  // trajectory's frequency.
  add("forearm", shape(ShapeType::kCapsule, 0.05, 0.15), {0.5, 0.0, 0.9}, rotation(kPi / 2, x));
  o.back().path = std::make_shared<trajectory::SineSumTrajectory>(
      3, std::vector<trajectory::SineTerm>{{Eigen::Vector3d(0.0, 0.1, 0.1), 1.0 / kPeriod, 0.0}});
  add("post", shape(ShapeType::kCapsule, 0.04, 0.1), {0.35, 0.4, 0.6});      // 9
  add("can_1", shape(ShapeType::kCylinder, 0.06, 0.1), {0.45, -0.35, 0.6});  // 10
  add("can_2", shape(ShapeType::kCylinder, 0.04, 0.2), {0.85, 0.1, 0.6},
      rotation(kPi / 2, y));  // 11
  return o;
}

/// The 64 barriers in a fixed order (the file comment): piece index, obstacle index or -1
/// for the upper arm. The first 16 are chosen to mix every kind; then the remaining
/// piece-obstacle pairs in order, then the remaining self-collision pairs.
struct PairIndex {
  int piece, obstacle;
};
std::vector<PairIndex> pairOrder() {
  std::vector<PairIndex> order = {
      {0, 0}, {1, 3}, {2, 6}, {0, -1}, {3, 8}, {4, 10}, {1, 0}, {0, 1},
      {2, 0}, {4, 0}, {0, 3}, {1, -1}, {0, 6}, {3, 2},  {1, 8}, {2, 11},
  };
  const auto listed = [&](int p, int o) {
    for (const PairIndex& e : order) {
      if (e.piece == p && e.obstacle == o) return true;
    }
    return false;
  };
  const int obstacles = static_cast<int>(allObstacles().size());
  for (int p = 0; p < kObstaclePieces; ++p) {
    for (int o = 0; o < obstacles; ++o) {
      if (!listed(p, o)) order.push_back({p, o});
    }
  }
  for (int p = 0; p < 4; ++p) {
    if (!listed(p, -1)) order.push_back({p, -1});
  }
  if (order.size() != 64) throw std::logic_error("expected 64 barriers");
  return order;
}

/// The first m barriers, with only the pieces they use (each piece's body costs a Jacobian
/// and its rate per evaluation). Margins: 2 cm to obstacles, 1 cm between pieces.
mj::TaskSpaceBarriers makeBarriers(int m) {
  const std::vector<mj::RobotPiece> all = allPieces();
  const std::vector<mj::ObstacleShape> obstacles = allObstacles();
  const std::vector<PairIndex> order = pairOrder();
  std::vector<mj::RobotPiece> pieces;
  std::map<int, int> kept;  // index in all -> index in pieces
  const auto use = [&](int p) {
    if (!kept.contains(p)) {
      kept[p] = static_cast<int>(pieces.size());
      pieces.push_back(all[p]);
    }
    return kept[p];
  };
  std::vector<mj::BarrierPair> pairs;
  for (int j = 0; j < m; ++j) {
    const PairIndex& e = order[j];
    mj::BarrierPair pair;
    pair.piece = use(e.piece);
    if (e.obstacle >= 0) {
      pair.obstacle = e.obstacle;
      pair.margin = 0.02;
      pair.name = all[e.piece].name + "-" + obstacles[e.obstacle].name;
    } else {
      pair.other_piece = use(kUpperArm);
      pair.margin = 0.01;
      pair.name = all[e.piece].name + "-" + all[kUpperArm].name;
    }
    pairs.push_back(pair);
  }
  return mj::TaskSpaceBarriers(pandaIndex(), pieces, obstacles, pairs);
}

// ---- the workload -------------------------------------------------------------------------

/// q_d(t) = q_home + (1 - cos(w t))/2 dq + sin(w t) s, w = 2 pi / 2 s: from the home
/// posture of scenarios/panda-limits.yaml the flange goes down by 0.21 m, to 7 cm below the
/// table top (z = 0.45 m) at t = 1 s, while q1 swings by +-0.45 rad.
struct Desired {
  std::vector<Vector> q, v, a;
  std::vector<double> t;
};
const Desired& desired() {
  static const Desired d = [] {
    const Vector home = (Vector(kDof) << 0.0, -0.3, 0.0, -2.0, 0.0, 1.8, 0.8).finished();
    const Vector dip = (Vector(kDof) << 0.0, 0.6, 0.0, 0.2, 0.0, 0.3, 0.0).finished();
    const Vector swing = (Vector(kDof) << 0.45, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0).finished();
    const double w = 2.0 * kPi / kPeriod;
    Desired out;
    for (int k = 0; k < kTicks; ++k) {
      const double t = k * kDt;
      out.t.push_back(t);
      out.q.push_back(home + 0.5 * (1.0 - std::cos(w * t)) * dip + std::sin(w * t) * swing);
      out.v.push_back(0.5 * w * std::sin(w * t) * dip + w * std::cos(w * t) * swing);
      out.a.push_back(0.5 * w * w * std::cos(w * t) * dip - w * w * std::sin(w * t) * swing);
    }
    return out;
  }();
  return d;
}

const control::AdaptiveSuperTwistingGains& gains() {
  // scenarios/panda-limits.yaml's law (the Panda's tuning of the paper's method).
  static const control::AdaptiveSuperTwistingGains g =
      control::AdaptiveSuperTwistingGains::schema().build(
          scenario::loadScenario(sourcePath("scenarios/panda-limits.yaml")).controller.parameters);
  return g;
}
std::unique_ptr<mj::MujocoModel> controllerModel() {
  return std::make_unique<mj::MujocoModel>(pandaFile());
}

safety::ReferenceConstraintSet constraintsWith(int m) {
  safety::ReferenceConstraintSet set(kDof);
  set.addGroup(makeBarriers(m));
  return set;
}
safety::ReferenceGovernor makeGovernor(int m) {
  return safety::ReferenceGovernor(constraintsWith(m),
                                   safety::ReferenceGovernorSettings::defaults(kDt));
}
safety::CbfQpFilter makeFilter(int m) {
  return safety::CbfQpFilter(constraintsWith(m), controllerModel(),
                             safety::CbfQpSettings::defaults());
}

/// An mjModel / mjData of our own for the plant and the anchors.
struct MjArm {
  mj::MjModelPtr model;
  mj::MjDataPtr data;
  explicit MjArm(int integrator) {
    char error[1000] = "";
    model.reset(mj_loadXML(pandaFile().c_str(), nullptr, error, sizeof(error)));
    if (!model) throw std::runtime_error(pandaFile() + ": " + error);
    model->opt.integrator = integrator;
    model->opt.timestep = kDt;
    data.reset(mj_makeData(model.get()));
  }
};

/// One closed-loop run of the 2000 ticks: the measured (q, q') of every tick, the stage's
/// inputs and outputs; plant RK4 at 1 ms from q = q_d(0), q' = 0.
struct ClosedLoop {
  std::vector<Vector> q, v;         // measured
  std::vector<Vector> qr, vr, ar;   // governor: its outputs
  std::vector<Vector> tau_nominal;  // CBF filter: the law's torque
};

enum class Stage { kGovernor, kCbfFilter };

ClosedLoop closedLoop(Stage stage, int m) {
  MjArm plant(mjINT_RK4);
  mjModel* pm = plant.model.get();
  // No joint-limit constraint forces: the plant is then exactly the stages' and the law's
  // model (as the simulator's RK4 plant on MujocoModel is), so the run shows the stages
  // acting, not the model error of a joint hitting its end stop.
  pm->opt.disableflags |= mjDSBL_CONSTRAINT;
  mjData* pd = plant.data.get();
  const Desired& des = desired();
  mju_copy(pd->qpos, des.q[0].data(), kDof);
  mju_zero(pd->qvel, kDof);
  safety::ReferenceGovernor governor = makeGovernor(m);
  safety::CbfQpFilter filter = makeFilter(m);
  control::AdaptiveSuperTwisting law(controllerModel(), gains());
  ClosedLoop run;
  Vector q(kDof), v(kDof), qr(kDof), vr(kDof), ar(kDof), tau_nominal(kDof), tau(kDof);
  for (int k = 0; k < kTicks; ++k) {
    q = Eigen::Map<const Vector>(pd->qpos, kDof);
    v = Eigen::Map<const Vector>(pd->qvel, kDof);
    run.q.push_back(q);
    run.v.push_back(v);
    if (stage == Stage::kGovernor) {
      governor.setTime(des.t[k]);
      governor.shape(des.q[k], des.v[k], des.a[k], qr, vr, ar);
      law.step({q, v, qr, vr, ar}, kDt, tau);
      run.qr.push_back(qr);
      run.vr.push_back(vr);
      run.ar.push_back(ar);
    } else {
      law.step({q, v, des.q[k], des.v[k], des.a[k]}, kDt, tau_nominal);
      filter.setTime(des.t[k]);
      filter.filter(q, v, tau_nominal, tau);
      run.tau_nominal.push_back(tau_nominal);
    }
    mju_copy(pd->qfrc_applied, tau.data(), kDof);
    mj_step(pm, pd);
  }
  return run;
}

const ClosedLoop& closedLoopRun(Stage stage, int m) {
  static std::map<std::pair<int, int>, ClosedLoop> runs;
  const auto key = std::make_pair(static_cast<int>(stage), m);
  if (!runs.contains(key)) runs[key] = closedLoop(stage, m);
  return runs.at(key);
}

/// Counters of a stage's activity over the timed calls, and the smallest barrier value of
/// the workload (measured states for the filter, references for the governor).
void activityCounters(benchmark::State& state, long active_rows, long active_calls, double min_h) {
  const double calls = static_cast<double>(state.iterations());
  state.counters["mean_active"] = static_cast<double>(active_rows) / calls;
  state.counters["active_share"] = static_cast<double>(active_calls) / calls;
  state.counters["min_h_mm"] = 1e3 * min_h;
}

double smallestValue(int m, const std::vector<Vector>& q, const std::vector<double>& t) {
  mj::TaskSpaceBarriers barriers = makeBarriers(m);
  Vector h(m);
  double smallest = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < q.size(); ++k) {
    barriers.values(q[k], t[k], h);
    smallest = std::min(smallest, h.minCoeff());
  }
  return smallest;
}

// ---- the benchmarks -----------------------------------------------------------------------

void mjStepAnchor(benchmark::State& state, int integrator) {
  // The CBF run with 16 barriers gives the states (q, q').
  const ClosedLoop& run = closedLoopRun(Stage::kCbfFilter, 16);
  MjArm arm(integrator);
  const mjModel* m = arm.model.get();
  mjData* d = arm.data.get();
  int k = 0;
  for (auto _ : state) {
    mju_copy(d->qpos, run.q[k].data(), kDof);
    mju_copy(d->qvel, run.v[k].data(), kDof);
    mj_step(m, d);
    benchmark::DoNotOptimize(d->qacc);
    benchmark::ClobberMemory();
    k = (k + 1) % kTicks;
  }
}
void BM_Anchor_MjStep_RK4(benchmark::State& state) { mjStepAnchor(state, mjINT_RK4); }
void BM_Anchor_MjStep_Euler(benchmark::State& state) { mjStepAnchor(state, mjINT_EULER); }
BENCHMARK(BM_Anchor_MjStep_RK4);
BENCHMARK(BM_Anchor_MjStep_Euler);

void BM_Evaluate(benchmark::State& state) {
  const int m = static_cast<int>(state.range(0));
  const ClosedLoop& run = closedLoopRun(Stage::kGovernor, m);
  const Desired& des = desired();
  mj::TaskSpaceBarriers barriers = makeBarriers(m);
  safety::BarrierTerms terms;
  terms.resize(m, kDof);
  int k = 0;
  for (auto _ : state) {
    barriers.evaluate(run.qr[k], run.vr[k], des.t[k], terms);
    benchmark::DoNotOptimize(terms.value.data());
    benchmark::DoNotOptimize(terms.gradient.data());
    benchmark::ClobberMemory();
    k = (k + 1) % kTicks;
  }
  // The bodies carrying pieces: one mj_jac and one mj_jacDot each per evaluation.
  std::vector<int> bodies;
  for (const mj::RobotPiece& p : barriers.pieces()) {
    if (std::find(bodies.begin(), bodies.end(), p.body) == bodies.end()) bodies.push_back(p.body);
  }
  state.counters["bodies"] = static_cast<double>(bodies.size());
}
BENCHMARK(BM_Evaluate)->Arg(1)->Arg(4)->Arg(16)->Arg(64);

void BM_Governor(benchmark::State& state) {
  const int m = static_cast<int>(state.range(0));
  const ClosedLoop& run = closedLoopRun(Stage::kGovernor, m);
  const Desired& des = desired();
  safety::ReferenceGovernor governor = makeGovernor(m);
  Vector qr(kDof), vr(kDof), ar(kDof);
  long active_rows = 0, active_calls = 0;
  int k = 0;
  for (auto _ : state) {
    governor.setTime(des.t[k]);
    benchmark::DoNotOptimize(governor.shape(des.q[k], des.v[k], des.a[k], qr, vr, ar));
    benchmark::DoNotOptimize(qr.data());
    benchmark::ClobberMemory();
    active_rows += governor.activeCount();
    active_calls += governor.activeCount() > 0;
    if (++k == kTicks) {
      k = 0;
      governor.reset();
    }
  }
  activityCounters(state, active_rows, active_calls, smallestValue(m, run.qr, des.t));
}
BENCHMARK(BM_Governor)->Arg(1)->Arg(4)->Arg(16)->Arg(64);

void BM_CbfFilter(benchmark::State& state) {
  const int m = static_cast<int>(state.range(0));
  const ClosedLoop& run = closedLoopRun(Stage::kCbfFilter, m);
  const Desired& des = desired();
  safety::CbfQpFilter filter = makeFilter(m);
  Vector tau(kDof);
  long active_rows = 0, active_calls = 0;
  int k = 0;
  for (auto _ : state) {
    filter.setTime(des.t[k]);
    benchmark::DoNotOptimize(filter.filter(run.q[k], run.v[k], run.tau_nominal[k], tau));
    benchmark::DoNotOptimize(tau.data());
    benchmark::ClobberMemory();
    active_rows += filter.activeCount();
    active_calls += filter.activeCount() > 0;
    k = (k + 1) % kTicks;
  }
  activityCounters(state, active_rows, active_calls, smallestValue(m, run.q, des.t));
}
BENCHMARK(BM_CbfFilter)->Arg(1)->Arg(4)->Arg(16)->Arg(64);

void BM_Tick_Governor(benchmark::State& state) {
  const int m = static_cast<int>(state.range(0));
  const ClosedLoop& run = closedLoopRun(Stage::kGovernor, m);
  const Desired& des = desired();
  safety::ReferenceGovernor governor = makeGovernor(m);
  control::AdaptiveSuperTwisting law(controllerModel(), gains());
  Vector qr(kDof), vr(kDof), ar(kDof), tau(kDof);
  long active_rows = 0, active_calls = 0;
  int k = 0;
  for (auto _ : state) {
    governor.setTime(des.t[k]);
    benchmark::DoNotOptimize(governor.shape(des.q[k], des.v[k], des.a[k], qr, vr, ar));
    benchmark::DoNotOptimize(law.step({run.q[k], run.v[k], qr, vr, ar}, kDt, tau));
    benchmark::DoNotOptimize(tau.data());
    benchmark::ClobberMemory();
    active_rows += governor.activeCount();
    active_calls += governor.activeCount() > 0;
    if (++k == kTicks) {
      k = 0;
      governor.reset();
      law.reset();
    }
  }
  activityCounters(state, active_rows, active_calls, smallestValue(m, run.qr, des.t));
}
BENCHMARK(BM_Tick_Governor)->Arg(1)->Arg(4)->Arg(16)->Arg(64);

void BM_Tick_CbfFilter(benchmark::State& state) {
  const int m = static_cast<int>(state.range(0));
  const ClosedLoop& run = closedLoopRun(Stage::kCbfFilter, m);
  const Desired& des = desired();
  safety::CbfQpFilter filter = makeFilter(m);
  control::AdaptiveSuperTwisting law(controllerModel(), gains());
  Vector tau_nominal(kDof), tau(kDof);
  long active_rows = 0, active_calls = 0;
  int k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(
        law.step({run.q[k], run.v[k], des.q[k], des.v[k], des.a[k]}, kDt, tau_nominal));
    filter.setTime(des.t[k]);
    benchmark::DoNotOptimize(filter.filter(run.q[k], run.v[k], tau_nominal, tau));
    benchmark::DoNotOptimize(tau.data());
    benchmark::ClobberMemory();
    active_rows += filter.activeCount();
    active_calls += filter.activeCount() > 0;
    if (++k == kTicks) {
      k = 0;
      law.reset();
    }
  }
  activityCounters(state, active_rows, active_calls, smallestValue(m, run.q, des.t));
}
BENCHMARK(BM_Tick_CbfFilter)->Arg(1)->Arg(4)->Arg(16)->Arg(64);

void BM_Tick_LawOnly(benchmark::State& state) {
  const ClosedLoop& run = closedLoopRun(Stage::kCbfFilter, 16);
  const Desired& des = desired();
  control::AdaptiveSuperTwisting law(controllerModel(), gains());
  Vector tau(kDof);
  int k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(
        law.step({run.q[k], run.v[k], des.q[k], des.v[k], des.a[k]}, kDt, tau));
    benchmark::DoNotOptimize(tau.data());
    benchmark::ClobberMemory();
    if (++k == kTicks) {
      k = 0;
      law.reset();
    }
  }
}
BENCHMARK(BM_Tick_LawOnly);

/// Every benchmark against one mj_step of the Panda, RK4 and Euler.
safetwist::benchmarks::AnchorMap anchors() {
  safetwist::benchmarks::AnchorMap a;
  const std::vector<std::string> steps = {"BM_Anchor_MjStep_RK4", "BM_Anchor_MjStep_Euler"};
  for (const char* family :
       {"BM_Evaluate", "BM_Governor", "BM_CbfFilter", "BM_Tick_Governor", "BM_Tick_CbfFilter"}) {
    for (int m : {1, 4, 16, 64}) a[std::string(family) + "/" + std::to_string(m)] = steps;
  }
  a["BM_Tick_LawOnly"] = steps;
  return a;
}

}  // namespace

int main(int argc, char** argv) {
  return safetwist::benchmarks::runWithRatios(argc, argv, anchors());
}
