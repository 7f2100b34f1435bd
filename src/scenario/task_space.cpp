#include "task_space.hpp"

#include <algorithm>
#include <fstream>
#include <limits>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Geometry>

#include "safetwist/registry/builtin.hpp"
#include "safetwist/scenario/run_summary.hpp"
#include "safetwist/sim/csv_number.hpp"
#include "safetwist/trajectory/csv_trajectory.hpp"
#include "safetwist/trajectory/sine_sum_trajectory.hpp"

#if SAFETWIST_WITH_MUJOCO
#include "safetwist/mujoco/task_space_barriers.hpp"
#endif

namespace safetwist::scenario::detail {

namespace {

bool anyKey(MapReader& top) {
  bool any = false;
  for (const char* key : kTaskSpaceKeys) any = top.has(key) || any;
  return any;
}

const char* firstKey(MapReader& top) {
  for (const char* key : kTaskSpaceKeys) {
    if (top.has(key)) return key;
  }
  return kTaskSpaceKeys[0];
}

}  // namespace

#if !SAFETWIST_WITH_MUJOCO

void readTaskSpace(const Context& ctx, MapReader& top, Scenario&) {
  if (!anyKey(top)) return;
  const char* key = firstKey(top);
  ctx.fail(top.node()[key], key,
           "the task-space and self-collision barriers compute the robot's kinematics with "
           "MuJoCo, and this build has no MuJoCo (SAFETWIST_WITH_MUJOCO=OFF)",
           kMissingFromBuildHint);
}

void checkTaskSpaceStart(const Context&, const YAML::Node&, const Scenario&, bool) {}

#else

namespace {

using mujoco::BarrierPair;
using mujoco::ObstacleShape;
using mujoco::RobotGeometryIndex;
using mujoco::RobotPiece;

std::string listNames(const std::vector<std::string>& names, std::size_t max = 40) {
  std::vector<std::string> shown;
  for (const std::string& n : names) {
    if (!n.empty() && shown.size() < max) shown.push_back(n);
  }
  std::string out = MapReader::join(shown);
  if (names.size() > max) out += ", ...";
  return out.empty() ? "none" : out;
}

/// "" when `name` can stand in the columns it gives log.csv (phi_<piece>-<obstacle>) and
/// task_space.csv (<piece>_x0, ...), which are written unquoted: ASCII letters, digits, '_',
/// '-' and '.'. Else what is wrong with it (a comma or a quote would shift every column
/// after it).
std::string columnNameProblem(const std::string& name) {
  if (name.empty()) return "expected a non-empty name";
  for (const char c : name) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '_' || c == '-' || c == '.';
    if (!ok) {
      return "the name '" + printable(name) + "' has '" + printable(std::string(1, c)) +
             "': a barrier's name is a column of log.csv, written unquoted; use letters, "
             "digits, '_', '-' and '.'";
    }
  }
  return "";
}

/// The rotation taking local z to the unit vector u.
Eigen::Matrix3d zTo(const Eigen::Vector3d& u) {
  return Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), u).toRotationMatrix();
}

Eigen::Vector3d point3(MapReader& in, const std::string& key, const char* hint) {
  const Vector v = in.vector(key, 3, false, hint);
  return Eigen::Vector3d(v[0], v[1], v[2]);
}

double radiusOf(MapReader& in, const std::string& key = "radius") {
  const double r = in.number(key);
  if (!(r > 0.0)) {
    in.context().fail(in.node()[key], in.key(key),
                      "expected a radius > 0 (m), got " + formatNumber(r),
                      "a point has no radius: leave the key out");
  }
  return r;
}

/// The pieces the scenario and the file offer, by name.
class PieceTable {
 public:
  PieceTable(const Context& ctx, const RobotGeometryIndex& index) : ctx_(ctx), index_(index) {}

  /// `robot_geometry`: every entry a named piece.
  void readDeclared(const YAML::Node& node) {
    if (!node.IsDefined() || node.IsNull()) return;
    if (!node.IsMap()) {
      ctx_.fail(node, "robot_geometry",
                "expected a map of named pieces, e.g. hand: {body: link7, pos: [0, 0, 0.1], "
                "radius: 0.05}, got " +
                    describe(node));
    }
    for (const auto& entry : node) {
      const std::string name = entry.first.Scalar();
      const std::string key = "robot_geometry." + printable(name);
      if (const std::string problem = columnNameProblem(name); !problem.empty()) {
        ctx_.fail(entry.first, key, problem);
      }
      MapReader in(ctx_, entry.second, key);
      RobotPiece piece;
      const int kinds = int(in.has("site")) + int(in.has("geom")) + int(in.has("body"));
      if (kinds != 1) {
        ctx_.fail(entry.second, key,
                  "expected exactly one of site, geom or body, got " + std::to_string(kinds),
                  "{site: NAME}, {geom: NAME} (a sphere or capsule of the file), or {body: "
                  "NAME, pos: [x, y, z]} with radius for a sphere, or {body: NAME, from: [..], "
                  "to: [..], radius: r} for a capsule");
      }
      if (in.has("site")) {
        const int site = lookup(in, "site", index_.site(in.text("site")), index_.siteNames());
        piece = index_.sitePiece(site, in.has("radius") ? radiusOf(in) : 0.0);
      } else if (in.has("geom")) {
        const int geom = lookup(in, "geom", index_.geom(in.text("geom")), index_.geomNames());
        piece = geomPiece(in.node()["geom"], key + ".geom", geom);
      } else {
        piece.body = lookup(in, "body", index_.body(in.text("body")), index_.bodyNames());
        if (in.has("from") || in.has("to")) {
          piece.feature.p0 = point3(in, "from", "m, in the body's frame");
          piece.feature.p1 = point3(in, "to", "m, in the body's frame");
          if (piece.feature.p0 == piece.feature.p1) {
            ctx_.fail(in.node()["to"], key + ".to", "a capsule needs two different end points",
                      "for a sphere give pos and radius");
          }
          piece.feature.radius = radiusOf(in);
        } else {
          piece.feature.p0 = piece.feature.p1 =
              in.has("pos") ? point3(in, "pos", "m, in the body's frame") : Eigen::Vector3d::Zero();
          piece.feature.radius = in.has("radius") ? radiusOf(in) : 0.0;
        }
      }
      in.finish();
      piece.name = name;
      declared_.push_back(piece);
    }
  }

  /// The pieces a name in `collision` or `self_collision` stands for: a robot_geometry
  /// entry, a sphere or capsule geom of the file, every sphere and capsule geom of a body of
  /// the file, or a site (a point). Returns indices into pieces().
  std::vector<int> resolve(const YAML::Node& at, const std::string& key, const std::string& name) {
    for (std::size_t i = 0; i < declared_.size(); ++i) {
      if (declared_[i].name == name) return {add(declared_[i])};
    }
    if (const int geom = index_.geom(name); geom >= 0) return {add(geomPiece(at, key, geom))};
    if (const int body = index_.body(name); body >= 1) {
      std::vector<int> out;
      for (int geom : index_.bodyGeoms(body)) {
        if (std::optional<RobotPiece> piece = sphereOrCapsule(geom)) out.push_back(add(*piece));
      }
      if (out.empty()) {
        ctx_.fail(at, key, "body '" + name + "' has no sphere or capsule geom in " + index_.file(),
                  "declare its geometry in robot_geometry, e.g. " + name + "_piece: {body: " +
                      name + ", from: [0, 0, 0], to: [0, 0, 0.1], radius: 0.05}");
      }
      return out;
    }
    if (const int site = index_.site(name); site >= 0) {
      RobotPiece piece = index_.sitePiece(site, 0.0);
      piece.name = name;
      return {add(piece)};
    }
    std::vector<std::string> known;
    for (const RobotPiece& p : declared_) known.push_back(p.name);
    std::vector<std::string> all = known;
    for (const auto& list : {index_.geomNames(), index_.bodyNames(), index_.siteNames()}) {
      all.insert(all.end(), list.begin(), list.end());
    }
    ctx_.fail(at, key,
              "no piece of the robot named '" + name + "' (robot_geometry: " + listNames(known) +
                  "; bodies of " + index_.file() + ": " + listNames(index_.bodyNames()) + ")",
              MapReader::closest(name, all).empty() ? "name a robot_geometry entry, or a body, "
                                                      "geom or site of the file"
                                                    : MapReader::closest(name, all));
  }

  /// The file's sphere and capsule geoms that take part in contacts, and the declared pieces.
  std::vector<int> collisionPieces() {
    std::vector<int> out;
    for (const RobotPiece& p : declared_) out.push_back(add(p));
    for (long g = 0; g < index_.model().ngeom; ++g) {
      const int geom = static_cast<int>(g);
      if (!index_.collides(geom) || index_.geomBody(geom) < 1) continue;
      if (std::optional<RobotPiece> piece = sphereOrCapsule(geom)) out.push_back(add(*piece));
    }
    return out;
  }

  const std::vector<RobotPiece>& pieces() const { return pieces_; }

 private:
  int lookup(MapReader& in, const std::string& key, int id, const std::vector<std::string>& names) {
    if (id >= 0) return id;
    const std::string name = in.text(key);
    const std::string what = key == "body" ? "bodies" : key + "s";
    ctx_.fail(in.node()[key], in.key(key),
              "no " + key + " '" + name + "' in " + index_.file() + " (" + what + ": " +
                  listNames(names) + ")",
              MapReader::closest(name, names));
  }

  /// A sphere or capsule geom as a piece named after it; nothing for another type.
  std::optional<RobotPiece> sphereOrCapsule(int geom) const {
    std::string type;
    RobotPiece piece = index_.geomPiece(geom, type);
    if (piece.body < 0) return std::nullopt;
    piece.name = geomName(geom);
    return piece;
  }

  RobotPiece geomPiece(const YAML::Node& at, const std::string& key, int geom) {
    std::string type;
    RobotPiece piece = index_.geomPiece(geom, type);
    if (piece.body < 0) {
      ctx_.fail(at, key,
                "geom '" + geomName(geom) + "' is a " + type +
                    "; a piece of the robot is a point, a sphere or a capsule",
                "declare a capsule or sphere around it in robot_geometry");
    }
    if (piece.body < 1) ctx_.fail(at, key, "geom '" + geomName(geom) + "' is fixed to the world");
    piece.name = geomName(geom);
    return piece;
  }

  std::string geomName(int geom) const {
    const std::string name = index_.model().names + index_.model().name_geomadr[geom];
    return name.empty() ? index_.bodyName(index_.geomBody(geom)) + "_geom" + std::to_string(geom)
                        : name;
  }

  int add(const RobotPiece& piece) {
    for (std::size_t i = 0; i < pieces_.size(); ++i) {
      if (pieces_[i].name == piece.name) return static_cast<int>(i);
    }
    pieces_.push_back(piece);
    return static_cast<int>(pieces_.size()) - 1;
  }

  const Context& ctx_;
  const RobotGeometryIndex& index_;
  std::vector<RobotPiece> declared_;
  std::vector<RobotPiece> pieces_;  // those the barriers use
};

std::shared_ptr<const trajectory::Trajectory> readMotion(const Context& ctx, const YAML::Node& node,
                                                         const std::string& key) {
  MapReader in(ctx, node, key);
  if (in.has("sines") == in.has("csv")) {
    ctx.fail(node, key, "expected one of sines or csv",
             "sines: [{amplitude: [x, y, z], frequency: Hz, phase: rad}], or csv: FILE with "
             "columns t, q1, q2, q3 (the offset in m)");
  }
  std::shared_ptr<const trajectory::Trajectory> path;
  if (in.has("sines")) {
    const YAML::Node list = in.required("sines");
    if (!list.IsSequence() || list.size() == 0 || list.size() > 64) {
      ctx.fail(list, key + ".sines", "expected a list of 1 to 64 terms, got " + describe(list));
    }
    std::vector<trajectory::SineTerm> terms;
    for (std::size_t k = 0; k < list.size(); ++k) {
      MapReader term(ctx, list[k], key + ".sines[" + std::to_string(k + 1) + "]");
      trajectory::SineTerm t;
      t.amplitude = term.vector("amplitude", 3, false, "m: x, y, z");
      term.required("frequency");  // no default: a missing one is named
      t.frequency = term.nonNegative("frequency", 0.0);
      t.phase = term.number("phase", 0.0);
      term.finish();
      terms.push_back(std::move(t));
    }
    path = std::make_shared<trajectory::SineSumTrajectory>(3, std::move(terms));
  } else {
    // The `csv` trajectory type's own loader (its path rules, its record of files read),
    // with 3 channels.
    ParameterValues table;
    table.setWord("file", in.text("csv"));
    try {
      path = trajectory::csvTrajectoryEntry()
                 .make(table, {3, ctx.directory, ctx.files_read.get()})
                 .trajectory;
    } catch (const ConfigError& e) {
      ctx.fail(node["csv"], key + ".csv", e.what());
    }
  }
  in.finish();
  return path;
}

ObstacleShape readObstacle(const Context& ctx, const std::string& name, const YAML::Node& node) {
  const std::string key = "obstacles." + name;
  MapReader in(ctx, node, key);
  std::vector<std::string> types;
  for (const geometry::ShapeType t : geometry::kAllShapeTypes)
    types.push_back(geometry::shapeTypeName(t));
  const std::string type = in.text("type");
  ObstacleShape o;
  o.name = name;
  if (type == "half_space") {
    o.shape.type = geometry::ShapeType::kHalfSpace;
    const Eigen::Vector3d normal = point3(in, "normal", "the normal out of the solid, x, y, z");
    // stableNorm: the normal's length may overflow a plain norm (|normal| > 1e154) and
    // then gave a wrong plane.
    const double length = normal.stableNorm();
    if (!(length > 0.0)) ctx.fail(node["normal"], key + ".normal", "expected a nonzero normal");
    const double offset = in.number("offset");
    const Eigen::Vector3d unit = normal / length;
    o.rotation = zTo(unit);
    o.position = unit * (offset / length);
  } else if (type == "sphere") {
    o.shape.type = geometry::ShapeType::kSphere;
    o.position = point3(in, "pos", "m, x, y, z");
    o.shape.radius = radiusOf(in);
  } else if (type == "capsule" || type == "cylinder") {
    o.shape.type =
        type == "capsule" ? geometry::ShapeType::kCapsule : geometry::ShapeType::kCylinder;
    const Eigen::Vector3d from = point3(in, "from", "m, x, y, z");
    const Eigen::Vector3d to = point3(in, "to", "m, x, y, z");
    if (!((to - from).norm() > 0.0)) {
      ctx.fail(node["to"], key + ".to", "expected an end point different from `from`");
    }
    o.position = 0.5 * (from + to);
    o.rotation = zTo((to - from).normalized());
    o.shape.half_length = 0.5 * (to - from).norm();
    o.shape.radius = radiusOf(in);
  } else if (type == "box") {
    o.shape.type = geometry::ShapeType::kBox;
    o.position = point3(in, "pos", "m, x, y, z");
    const Vector size = in.boundedVector("size", 3, "half sizes in m", true);
    o.shape.half_sizes = Eigen::Vector3d(size[0], size[1], size[2]);
    if (in.has("quat")) {
      const Vector q = in.vector("quat", 4, false, "w, x, y, z");
      if (!(q.norm() > 0.0)) ctx.fail(node["quat"], key + ".quat", "expected a nonzero quaternion");
      o.rotation = Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized().toRotationMatrix();
    }
  } else if (type == "mesh") {
    ctx.fail(node["type"], key + ".type",
             "mesh obstacles are not supported: the distances here are closed forms for " +
                 MapReader::join(types) + ", exact with their derivatives",
             "cover the mesh with boxes, capsules or cylinders");
  } else {
    ctx.fail(node["type"], key + ".type",
             "expected one of " + MapReader::join(types) + ", got '" + type + "'",
             MapReader::closest(type, types));
  }
  if (in.has("motion")) o.path = readMotion(ctx, in.required("motion"), key + ".motion");
  in.finish();
  return o;
}

std::vector<std::string> namesOf(const Context& ctx, const YAML::Node& node,
                                 const std::string& key) {
  std::vector<std::string> out;
  if (node.IsScalar()) return {node.Scalar()};
  if (!node.IsSequence() || node.size() == 0) {
    ctx.fail(node, key, "expected a name or a list of names, got " + describe(node));
  }
  for (const auto& item : node) {
    if (!item.IsScalar()) ctx.fail(item, key, "expected a name, got " + describe(item));
    out.push_back(item.Scalar());
  }
  return out;
}

}  // namespace

void readTaskSpace(const Context& ctx, MapReader& top, Scenario& s) {
  if (!anyKey(top)) return;
  const char* first = firstKey(top);
  const bool has_file = s.robot_type &&
                        (s.robot_type->name == "mujoco" || s.robot_type->name == "pinocchio") &&
                        !s.robot_file.empty();
  if (!has_file) {
    ctx.fail(top.node()[first], first,
             "task-space barriers need the robot's file for its kinematics (robot types mujoco "
             "and pinocchio); the robot (" +
                 s.robot_description + ") has none",
             "on a planar arm keep the tip in a half-plane with `workspace`");
  }
  std::unique_ptr<RobotGeometryIndex> index;
  try {
    index = std::make_unique<RobotGeometryIndex>(s.robot_file);
  } catch (const ConfigError& e) {
    ctx.fail(top.node()[first], first, e.what());
  }
  if (index->dof() != s.robot->dof()) {
    ctx.fail(top.node()[first], first,
             "MuJoCo reads " + std::to_string(index->dof()) + " joints from " + s.robot_file +
                 ", the robot has " + std::to_string(s.robot->dof()));
  }
  PieceTable table(ctx, *index);
  table.readDeclared(top.optional("robot_geometry"));

  std::vector<ObstacleShape> obstacles;
  const YAML::Node obstacle_node = top.optional("obstacles");
  if (obstacle_node.IsDefined() && !obstacle_node.IsNull()) {
    if (!obstacle_node.IsMap()) {
      ctx.fail(obstacle_node, "obstacles",
               "expected a map of named obstacles, e.g. table: {type: half_space, normal: [0, "
               "0, 1], offset: 0}, got " +
                   describe(obstacle_node));
    }
    for (const auto& entry : obstacle_node) {
      if (const std::string problem = columnNameProblem(entry.first.Scalar()); !problem.empty()) {
        ctx.fail(entry.first, "obstacles." + printable(entry.first.Scalar()), problem);
      }
      obstacles.push_back(readObstacle(ctx, entry.first.Scalar(), entry.second));
    }
  }
  std::vector<std::string> obstacle_names;
  for (const ObstacleShape& o : obstacles) obstacle_names.push_back(o.name);

  std::vector<BarrierPair> pairs;
  std::vector<TaskSpaceBarrierSpec> specs;
  const auto addPair = [&](const YAML::Node& at, const std::string& key, BarrierPair pair,
                           double tolerance) {
    // A name from the robot's file (a geom, body or site) becomes a column too.
    if (const std::string problem = columnNameProblem(pair.name); !problem.empty()) {
      ctx.fail(at, key, problem, "declare the piece in robot_geometry under another name");
    }
    for (const BarrierPair& p : pairs) {
      if (p.name == pair.name) {
        ctx.fail(at, key, "the barrier " + pair.name + " is given twice", "keep one");
      }
    }
    TaskSpaceBarrierSpec spec;
    spec.name = pair.name;
    spec.piece = table.pieces()[pair.piece].name;
    spec.self = pair.other_piece >= 0;
    spec.other = spec.self ? table.pieces()[pair.other_piece].name : obstacles[pair.obstacle].name;
    spec.margin = pair.margin;
    spec.tolerance = tolerance;
    specs.push_back(spec);
    pairs.push_back(std::move(pair));
  };

  const YAML::Node collision = top.optional("collision");
  if (collision.IsDefined() && !collision.IsNull()) {
    if (!collision.IsSequence()) {
      ctx.fail(collision, "collision",
               "expected a list of {robot, obstacle, margin}, got " + describe(collision));
    }
    for (std::size_t i = 0; i < collision.size(); ++i) {
      const std::string key = "collision[" + std::to_string(i + 1) + "]";
      MapReader in(ctx, collision[i], key);
      const double margin = in.nonNegative("margin", 0.0);
      const double tolerance = in.nonNegative("tolerance", 0.0);
      const YAML::Node robot = in.required("robot");
      const YAML::Node obstacle = in.required("obstacle");
      for (const std::string& o : namesOf(ctx, obstacle, key + ".obstacle")) {
        const auto it = std::find(obstacle_names.begin(), obstacle_names.end(), o);
        if (it == obstacle_names.end()) {
          ctx.fail(obstacle, key + ".obstacle",
                   "no obstacle '" + o + "' (obstacles: " + listNames(obstacle_names) + ")",
                   MapReader::closest(o, obstacle_names));
        }
        for (const std::string& r : namesOf(ctx, robot, key + ".robot")) {
          for (int piece : table.resolve(robot, key + ".robot", r)) {
            BarrierPair pair;
            pair.piece = piece;
            pair.obstacle = static_cast<int>(it - obstacle_names.begin());
            pair.margin = margin;
            pair.name = table.pieces()[piece].name + "-" + o;
            addPair(collision[i], key, std::move(pair), tolerance);
          }
        }
      }
      in.finish();
    }
  }

  const YAML::Node self = top.optional("self_collision");
  if (self.IsDefined() && !self.IsNull()) {
    MapReader in(ctx, self, "self_collision");
    const double margin = in.nonNegative("margin", 0.0);
    const double tolerance = in.nonNegative("tolerance", 0.0);
    const bool all_pairs = in.boolean("all_pairs", false);
    const auto bodyPair = [&](int a, int b) {
      return index->bodyName(table.pieces()[a].body) + "' and '" +
             index->bodyName(table.pieces()[b].body);
    };
    if (in.has("pairs")) {
      const YAML::Node list = in.required("pairs");
      if (!list.IsSequence()) {
        ctx.fail(list, "self_collision.pairs",
                 "expected a list of pairs [a, b], got " + describe(list));
      }
      for (std::size_t i = 0; i < list.size(); ++i) {
        const std::string key = "self_collision.pairs[" + std::to_string(i + 1) + "]";
        if (!list[i].IsSequence() || list[i].size() != 2 || !list[i][0].IsScalar() ||
            !list[i][1].IsScalar()) {
          ctx.fail(list[i], key, "expected a pair of names [a, b], got " + describe(list[i]));
        }
        for (int a : table.resolve(list[i][0], key, list[i][0].Scalar())) {
          for (int b : table.resolve(list[i][1], key, list[i][1].Scalar())) {
            const int body_a = table.pieces()[a].body;
            const int body_b = table.pieces()[b].body;
            if (body_a == body_b) {
              ctx.fail(list[i], key,
                       "both pieces are on body '" + index->bodyName(body_a) +
                           "': their distance never changes");
            }
            if (index->adjacent(body_a, body_b)) {
              ctx.fail(list[i], key,
                       "bodies '" + bodyPair(a, b) +
                           "' are adjacent (parent and child): the joint between them sets "
                           "their distance, and their geometry usually overlaps at the joint",
                       "pair bodies at least two joints apart");
            }
            if (index->excluded(body_a, body_b)) {
              ctx.fail(list[i], key,
                       "the file excludes contacts between bodies '" + bodyPair(a, b) +
                           "' (<contact><exclude>)",
                       "remove the pair, or the exclusion in the file");
            }
            BarrierPair pair;
            pair.piece = a;
            pair.other_piece = b;
            pair.margin = margin;
            pair.name = table.pieces()[a].name + "-" + table.pieces()[b].name;
            addPair(list[i], key, std::move(pair), tolerance);
          }
        }
      }
    }
    if (all_pairs) {
      const std::vector<int> pieces = table.collisionPieces();
      int added = 0;
      for (std::size_t i = 0; i < pieces.size(); ++i) {
        for (std::size_t j = i + 1; j < pieces.size(); ++j) {
          const RobotPiece& a = table.pieces()[pieces[i]];
          const RobotPiece& b = table.pieces()[pieces[j]];
          if (a.body == b.body || index->adjacent(a.body, b.body) ||
              index->excluded(a.body, b.body)) {
            continue;
          }
          const std::string name = a.name + "-" + b.name;
          bool known = false;
          for (const BarrierPair& p : pairs) known = known || p.name == name;
          if (known) continue;
          BarrierPair pair;
          pair.piece = pieces[i];
          pair.other_piece = pieces[j];
          pair.margin = margin;
          pair.name = name;
          addPair(self, "self_collision", std::move(pair), tolerance);
          ++added;
        }
      }
      if (added == 0) {
        ctx.fail(self["all_pairs"], "self_collision.all_pairs",
                 "no pair: " + s.robot_file +
                     " has no two sphere or capsule pieces on bodies that are neither adjacent "
                     "nor excluded (robot_geometry and the file's sphere and capsule geoms with "
                     "contype or conaffinity set)",
                 "declare the pieces in robot_geometry");
      }
    }
    if (!in.has("pairs") && !all_pairs) {
      ctx.fail(self, "self_collision", "expected pairs, or all_pairs: true");
    }
    in.finish();
  }
  if (pairs.empty()) {
    ctx.fail(top.node()[first], first,
             "no barrier: robot_geometry and obstacles take effect through collision and "
             "self_collision entries",
             "add collision: [{robot: PIECE, obstacle: OBSTACLE, margin: 0.02}]");
  }
  try {
    auto hard =
        std::make_shared<mujoco::TaskSpaceBarriers>(*index, table.pieces(), obstacles, pairs);
    std::vector<BarrierPair> kept_pairs = pairs;
    for (std::size_t j = 0; j < kept_pairs.size(); ++j) kept_pairs[j].margin += specs[j].tolerance;
    s.task_space_kept =
        std::make_shared<mujoco::TaskSpaceBarriers>(*index, table.pieces(), obstacles, kept_pairs);
    s.task_space_hard = hard;
  } catch (const ConfigError& e) {
    ctx.fail(top.node()[first], first, e.what());
  }
  s.task_space = std::move(specs);
  s.settings.measured_groups.push_back(s.task_space_hard);
}

void checkTaskSpaceStart(const Context& ctx, const YAML::Node& at, const Scenario& s,
                         bool allow_outside) {
  if (!s.task_space_hard || allow_outside) return;
  std::unique_ptr<safety::BarrierGroup> group = s.task_space_hard->clone();
  Vector h(group->size());
  group->values(s.settings.q0, 0.0, h);
  for (int j = 0; j < group->size(); ++j) {
    if (h[j] >= 0.0) continue;
    const TaskSpaceBarrierSpec& spec = s.task_space[j];
    ctx.fail(at, "initial_state.q",
             "puts '" + spec.piece + "' and '" + spec.other + "' " +
                 formatNumber(h[j] + spec.margin) + " m apart at t = 0, closer than the margin " +
                 formatNumber(spec.margin) + " m (barrier " + spec.name + ")",
             "start outside the obstacles, or set initial_state.allow_outside: true");
  }
}

#endif

}  // namespace safetwist::scenario::detail

namespace safetwist::scenario {

namespace {

/// The log's column of barrier `name` (phi_<name>), -1 if none.
int barrierColumn(const sim::SimulationLog& log, const std::string& name) {
  const std::vector<std::string>& columns = log.columns();
  const auto it = std::find(columns.begin(), columns.end(), "phi_" + name);
  return it == columns.end() ? -1 : static_cast<int>(it - columns.begin());
}

}  // namespace

void writeTaskSpaceJson(sim::JsonWriter& j, const Scenario& s, const sim::SimulationLog* log,
                        double control_period) {
  if (s.task_space.empty()) return;
  j.key("task_space").beginObject();
#if SAFETWIST_WITH_MUJOCO
  if (const auto* group = dynamic_cast<const mujoco::TaskSpaceBarriers*>(s.task_space_hard.get())) {
    j.key("pieces").beginArray();
    for (const mujoco::RobotPiece& p : group->pieces()) {
      j.beginObject();
      j.key("name").value(p.name);
      j.key("body").value(p.body);
      j.key("radius").value(p.feature.radius);
      j.key("capsule").value(!p.feature.isPoint());
      j.endObject();
    }
    j.endArray();
    j.key("obstacles").beginArray();
    for (const mujoco::ObstacleShape& o : group->obstacles()) {
      j.beginObject();
      j.key("name").value(o.name);
      j.key("type").value(geometry::shapeTypeName(o.shape.type));
      j.key("position").value(Vector(o.position));
      Vector rotation(9);
      for (int r = 0; r < 3; ++r) {
        for (int c = 0; c < 3; ++c) rotation[3 * r + c] = o.rotation(r, c);
      }
      j.key("rotation").value(rotation);
      j.key("radius").value(o.shape.radius);
      j.key("half_length").value(o.shape.half_length);
      j.key("half_sizes").value(Vector(o.shape.half_sizes));
      j.key("moving").value(o.path != nullptr);
      j.endObject();
    }
    j.endArray();
  }
#endif
  j.key("barriers").beginArray();
  for (const TaskSpaceBarrierSpec& b : s.task_space) {
    j.beginObject();
    j.key("name").value(b.name);
    j.key("piece").value(b.piece);
    j.key("other").value(b.other);
    j.key("self").value(b.self);
    j.key("margin").value(b.margin);
    j.key("tolerance").value(b.tolerance);
    const int column = log ? barrierColumn(*log, b.name) : -1;
    if (column >= 0 && log->rows() > 0 && !log->latestOnly()) {
      double min_distance = std::numeric_limits<double>::infinity();
      long violating = 0;
      for (long k = 0; k < log->rows(); ++k) {
        const double phi = log->at(k, column);  // -(distance - margin)
        min_distance = std::min(min_distance, b.margin - phi);
        if (phi > 0.0) ++violating;
      }
      j.key("min_distance").value(min_distance);
      j.key("violation_time").value(static_cast<double>(violating) * control_period);
    } else {
      j.key("min_distance").null();
      j.key("violation_time").null();
    }
    j.endObject();
  }
  j.endArray();
  j.endObject();
}

std::string taskSpaceText(const Scenario& s) {
  if (s.task_space.empty()) return "";
  std::size_t width = 0;
  for (const TaskSpaceBarrierSpec& b : s.task_space) width = std::max(width, b.name.size());
  std::string out = "  task-space barriers (" + std::to_string(s.task_space.size()) + "):\n";
  for (const TaskSpaceBarrierSpec& b : s.task_space) {
    out += "    " + b.name + std::string(width - b.name.size(), ' ') + "  " + b.piece + " vs " +
           (b.self ? "robot piece " : "obstacle ") + b.other +
           ", distance >= " + formatNumber(b.margin) +
           " m (kept: " + formatNumber(b.margin + b.tolerance) + " m)\n";
  }
  return out;
}

bool writeTaskSpaceCsv(const Scenario& s, const sim::SimulationLog& log, const std::string& path) {
#if SAFETWIST_WITH_MUJOCO
  const auto* hard = dynamic_cast<const mujoco::TaskSpaceBarriers*>(s.task_space_hard.get());
  if (!hard) return false;
  mujoco::TaskSpaceBarriers group(*hard);
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot write " + path);
  out << "t";
  for (const mujoco::RobotPiece& p : group.pieces()) {
    out << ',' << p.name << "_x0," << p.name << "_y0," << p.name << "_z0";
    if (!p.feature.isPoint()) out << ',' << p.name << "_x1," << p.name << "_y1," << p.name << "_z1";
  }
  for (const mujoco::ObstacleShape& o : group.obstacles()) {
    if (o.path) out << ',' << o.name << "_x," << o.name << "_y," << o.name << "_z";
  }
  out << '\n';
  const int n = log.dof();
  Vector q(n);
  Vector h(group.size());
  for (long k = 0; k < log.rows(); ++k) {
    for (int i = 0; i < n; ++i) q[i] = log.at(k, log.q() + i);
    const double t = log.at(k, log.time());
    group.values(q, t, h);
    std::string line;
    sim::appendShortestDouble(line, t);
    const auto put = [&line](const Eigen::Vector3d& x) {
      for (int c = 0; c < 3; ++c) {
        line += ',';
        sim::appendShortestDouble(line, x[c]);
      }
    };
    for (int p = 0; p < static_cast<int>(group.pieces().size()); ++p) {
      put(group.pieceWorld(p, false));
      if (!group.pieces()[p].feature.isPoint()) put(group.pieceWorld(p, true));
    }
    for (int o = 0; o < static_cast<int>(group.obstacles().size()); ++o) {
      if (group.obstacles()[o].path) put(group.obstaclePosition(o));
    }
    out << line << '\n';
  }
  if (!out) throw std::runtime_error("cannot write " + path);
  return true;
#else
  (void)s;
  (void)log;
  (void)path;
  return false;
#endif
}

}  // namespace safetwist::scenario
