// Cell files. The reader validates every number where it stands, so that a message names its JSON path;
// the writer validates the description by reading its own output back.
#include "laserseq/io/cell_file.hpp"
#include "laserseq/io/urdf.hpp"

#include <cmath>
#include <numbers>
#include <sstream>
#include <utility>

#include "cell_json.hpp"
#include "json_util.hpp"
#include "laserseq/core/error.hpp"
#include "laserseq/kinematics/robots.hpp"

namespace laserseq::io {

using detail::Context;
using detail::Json;
using detail::Node;
using detail::OJson;

namespace detail {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

double positive(const Node& n, double value, const char* what) {
  if (!(value > 0)) n.fail(std::string(what) + " must be positive (value " + describe(n.json()) + ")");
  return value;
}

// A number of a joint limit, in range for a revolute joint (degrees in the file) or a prismatic one (unit).
double joint_value(const Node& n, bool angular, double scale) {
  if (angular) {
    const double max_deg = kMaxJointTurns * 360.0;
    std::ostringstream s;
    s << "a joint limit must lie within ±" << max_deg << "° (" << kMaxJointTurns << " turns)";
    return n.within(-max_deg, max_deg, s.str()) * scale;
  }
  return n.bounded_length();
}

// The most a speed (per = "/s") or an acceleration (per = "/s²") may be: `max_angular` °/s… or `max_linear` m/s….
struct RateBound {
  double max_angular;
  double max_linear;
  const char* per;
};
constexpr RateBound kSpeedBound{kMaxAngularSpeedDeg, kMaxLinearSpeed, "/s"};
constexpr RateBound kAccelerationBound{kMaxAngularAccelerationDeg, kMaxLinearAcceleration, "/s²"};

// A speed or acceleration limit: positive, and within `bound`.
double rate(const Node& n, bool angular, double scale, const RateBound& bound, const char* what) {
  const double max_angular = bound.max_angular, max_linear = bound.max_linear;
  const double v = positive(n, n.number() * scale, what);
  const double max = angular ? max_angular * kDeg : max_linear;
  if (!(v <= max)) {
    std::ostringstream s;
    s << what << " must be at most " << (angular ? max_angular : max_linear / n.context().metres_per_unit)
      << (angular ? "°" : (n.context().metres_per_unit == 1.0 ? " m" : " mm"))
      << bound.per << " (value " << describe(n.json()) << ")";
    n.fail(s.str());
  }
  return v;
}

// Limits of `joints` joints. `angular[j]`: joint j is an angle (degrees in the file) or a length (unit).
JointLimitsDescription read_limits(const Node& n, const std::vector<bool>& angular, const char* lo_key,
                                   const char* hi_key, const char* v_key, const char* a_key) {
  const std::size_t count = angular.size();
  const Node lo = n.at(lo_key), hi = n.at(hi_key), v = n.at(v_key);
  lo.expect_size(count);
  hi.expect_size(count);
  v.expect_size(count);
  JointLimitsDescription l;
  const double k = n.context().metres_per_unit;
  for (std::size_t j = 0; j < count; ++j) {
    const double s = angular[j] ? kDeg : k;
    l.lower.push_back(joint_value(lo[j], angular[j], s));
    l.upper.push_back(joint_value(hi[j], angular[j], s));
    l.max_velocity.push_back(
        rate(v[j], angular[j], s, kSpeedBound, "a speed limit"));
    if (l.lower[j] > l.upper[j])
      lo[j].fail("lower limit " + describe(lo[j].json()) + " exceeds upper limit " + describe(hi[j].json()) + " (" +
                 hi.path() + "[" + std::to_string(j) + "])");
  }
  if (const auto a = n.find(a_key)) {
    a->expect_size(count);
    for (std::size_t j = 0; j < count; ++j)
      l.max_acceleration.push_back(rate((*a)[j], angular[j], angular[j] ? kDeg : k, kAccelerationBound,
                                        "an acceleration limit"));
  }
  return l;
}

CollisionObject read_object(const Node& n) {
  n.expect_fields({"name", "type", "pose", "size", "radius", "length", "path", "unit"});
  CollisionObject o;
  if (const auto name = n.find("name")) o.name = name->string();
  if (const auto p = n.find("pose")) o.pose = read_pose(*p);
  const Node type = n.at("type");
  const std::string t = type.string();
  auto reject = [&](std::initializer_list<const char*> keys) {
    for (const char* k : keys)
      if (const auto f = n.find(k)) f->fail("not a field of a " + t);
  };
  if (t == "box") {
    o.shape = CollisionObject::Shape::kBox;
    const Node s = n.at("size");
    o.size = s.position();
    for (std::size_t i = 0; i < 3; ++i) positive(s[i], o.size[static_cast<Eigen::Index>(i)], "a box side");
    reject({"radius", "length", "path", "unit"});
  } else if (t == "sphere" || t == "cylinder") {
    o.shape = t == "sphere" ? CollisionObject::Shape::kSphere : CollisionObject::Shape::kCylinder;
    const Node r = n.at("radius");
    o.radius = positive(r, r.bounded_length(), "the radius");
    if (t == "cylinder") {
      const Node l = n.at("length");
      o.length = positive(l, l.bounded_length(), "the length");
      reject({"size", "path", "unit"});
    } else {
      reject({"size", "length", "path", "unit"});
    }
  } else if (t == "mesh") {
    o.shape = CollisionObject::Shape::kMesh;
    const Node p = n.at("path");
    o.path = p.string();
    if (o.path.empty()) p.fail("must not be empty");
    const Node u = n.at("unit");
    const std::string us = u.string();
    if (us == "m") {
      o.mesh_unit = LengthUnit::kMetre;
    } else if (us == "mm") {
      o.mesh_unit = LengthUnit::kMillimetre;
    } else {
      u.fail("expected \"m\" or \"mm\", got " + describe(u.json()));
    }
    reject({"size", "radius", "length"});
  } else {
    type.fail("expected \"box\", \"sphere\", \"cylinder\" or \"mesh\", got " + describe(type.json()));
  }
  return o;
}

std::vector<CollisionObject> read_objects(const Node& list) {
  std::vector<CollisionObject> v;
  for (std::size_t i = 0; i < list.size(); ++i) v.push_back(read_object(list[i]));
  return v;
}

RobotCollisionDescription read_robot_collision(const Node& n, bool urdf_robot) {
  n.expect_fields({"meshes", "unit", "capsules", "radii", "urdf"});
  RobotCollisionDescription c;
  if (const auto u = n.find("urdf")) {
    if (!urdf_robot) u->fail("only a robot of kind \"urdf\" has the URDF's collision geometry");
    if (!u->boolean()) u->fail("must be true (or give \"meshes\" or \"capsules\")");
    for (const char* other : {"meshes", "unit", "capsules", "radii"})
      if (const auto f = n.find(other)) f->fail("not a field of \"urdf\": true (the URDF says where its meshes are)");
    c.urdf = true;
    return c;
  }
  const auto meshes = n.find("meshes");
  const auto capsules = n.find("capsules");
  if (meshes && capsules) capsules->fail("give either \"meshes\" or \"capsules\", not both");
  if (!meshes && !capsules) n.fail("missing required field: \"meshes\" (a folder) or \"capsules\": true");
  if (meshes) {
    c.meshes = meshes->string();
    if (c.meshes.empty()) meshes->fail("must not be empty");
    if (const auto u = n.find("unit")) {
      const std::string us = u->string();
      if (us == "m") {
        c.mesh_unit = LengthUnit::kMetre;
      } else if (us == "mm") {
        c.mesh_unit = LengthUnit::kMillimetre;
      } else {
        u->fail("expected \"m\" or \"mm\", got " + describe(u->json()));
      }
    }
    if (const auto r = n.find("radii")) r->fail("not a field of meshes (radii go with \"capsules\")");
  } else {
    if (!capsules->boolean()) capsules->fail("must be true (or give \"meshes\")");
    if (const auto u = n.find("unit")) u->fail("not a field of capsules (the unit goes with \"meshes\")");
    if (const auto r = n.find("radii")) {
      r->expect_size(7);
      for (std::size_t i = 0; i < 7; ++i) c.capsule_radii.push_back(positive((*r)[i], (*r)[i].bounded_length(), "a radius"));
    }
  }
  return c;
}

OJson robot_collision_json(const RobotCollisionDescription& c, const WriteOptions& o) {
  OJson j = OJson::object();
  if (c.urdf) {
    if (!c.meshes.empty() || !c.capsule_radii.empty())
      throw Error("format_cell: robot.collision: the URDF's geometry given with meshes or capsule radii");
    j["urdf"] = true;
  } else if (!c.capsules()) {
    j["meshes"] = c.meshes;
    j["unit"] = unit_name(c.mesh_unit);
    if (!c.capsule_radii.empty()) throw Error("format_cell: robot.collision: capsule radii given with meshes");
  } else {
    j["capsules"] = true;
    if (!c.capsule_radii.empty()) {
      if (c.capsule_radii.size() != 7) throw Error("format_cell: robot.collision.radii: expected 7 radii");
      j["radii"] = out_lengths(c.capsule_radii, o);
    }
  }
  return j;
}

RobotDescription read_robot(const Node& n) {
  RobotDescription r;
  const Node kind = n.at("kind");
  r.kind = kind.string();
  if (r.kind == "urdf") {
    n.expect_fields({"kind", "urdf", "base_link", "tip_link", "base", "joint_limits", "collision"});
    UrdfRobotDescription u;
    u.file = n.at("urdf").string();
    if (u.file.empty()) n.at("urdf").fail("must not be empty");
    if (const auto b = n.find("base_link")) u.base_link = b->string();
    if (const auto t = n.find("tip_link")) u.tip_link = t->string();
    if (u.base_link.empty()) n.at("base_link").fail("must not be empty");
    if (u.tip_link.empty()) n.at("tip_link").fail("must not be empty");
    r.urdf = std::move(u);
  } else if (r.kind != "opw") {
    kind.fail("expected \"opw\" or \"urdf\", got " + describe(kind.json()));
  }
  if (r.kind == "opw") n.expect_fields({"kind", "model", "parameters", "base", "joint_limits", "collision"});
  const auto model = r.kind == "opw" ? n.find("model") : std::nullopt;
  const auto params = r.kind == "opw" ? n.find("parameters") : std::nullopt;
  if (r.kind == "opw" && model && params) params->fail("give either \"model\" or \"parameters\", not both");
  if (r.kind == "opw" && !model && !params)
    n.fail("missing required field: \"model\" (a parameter-set name) or \"parameters\"");
  if (model) {
    r.model = model->string();
    if (r.model.empty()) model->fail("must not be empty");
  }
  if (params) {
    params->expect_fields({"a1", "a2", "b", "c1", "c2", "c3", "c4", "offsets_deg", "signs"});
    OpwDescription p;
    p.a1 = params->at("a1").bounded_length();
    p.a2 = params->at("a2").bounded_length();
    p.b = params->at("b").bounded_length();
    p.c1 = params->at("c1").bounded_length();
    p.c2 = positive(params->at("c2"), params->at("c2").bounded_length(), "c2");
    p.c3 = params->at("c3").bounded_length();
    p.c4 = params->at("c4").bounded_length();
    if (p.c4 < 0) params->at("c4").fail("must be >= 0 (value " + describe(params->at("c4").json()) + ")");
    if (!(std::hypot(p.a2, p.c3) > 0)) params->at("c3").fail("a2 and c3 must not both be 0");
    const Node offsets = params->at("offsets_deg");
    offsets.expect_size(6);
    std::array<double, 6> off{};
    for (std::size_t j = 0; j < 6; ++j) off[j] = joint_value(offsets[j], true, kDeg);
    const Node signs = params->at("signs");
    const auto sg = signs.numbers(6);
    for (std::size_t j = 0; j < 6; ++j) {
      p.offsets[j] = off[j];
      if (sg[j] != 1.0 && sg[j] != -1.0) signs[j].fail("expected 1 or -1, got " + describe(signs[j].json()));
      p.signs[j] = sg[j];
    }
    r.opw = p;
  }
  r.base = read_pose(n.at("base"));
  if (const auto l = n.find("joint_limits")) {
    l->expect_fields({"lower_deg", "upper_deg", "speed_deg_s", "acceleration_deg_s2"});
    r.limits =
        read_limits(*l, std::vector<bool>(6, true), "lower_deg", "upper_deg", "speed_deg_s", "acceleration_deg_s2");
  }
  if (const auto c = n.find("collision")) r.collision = read_robot_collision(*c, r.kind == "urdf");
  return r;
}

ScannerDescription read_scanner(const Node& n) {
  n.expect_fields({"kind", "mount", "mirror_spacing", "working_distance", "mirrors", "focus", "housing"});
  ScannerDescription s;
  const Node kind = n.at("kind");
  s.kind = kind.string();
  if (s.kind != "two_mirror")
    kind.fail("expected \"two_mirror\" (the only scanner kind so far), got " + describe(kind.json()));
  s.mount = read_pose(n.at("mount"));
  s.mirror_spacing = positive(n.at("mirror_spacing"), n.at("mirror_spacing").bounded_length(), "mirror_spacing");
  s.working_distance =
      positive(n.at("working_distance"), n.at("working_distance").bounded_length(), "working_distance");
  const Node m = n.at("mirrors");
  m.expect_fields({"lower_deg", "upper_deg", "speed_deg_s", "acceleration_deg_s2"});
  const JointLimitsDescription ml =
      read_limits(m, {true, true}, "lower_deg", "upper_deg", "speed_deg_s", "acceleration_deg_s2");
  const Node f = n.at("focus");
  f.expect_fields({"lower", "upper", "speed", "acceleration"});
  JointLimitsDescription fl;
  fl.lower = {f.at("lower").bounded_length()};
  fl.upper = {f.at("upper").bounded_length()};
  fl.max_velocity = {rate(f.at("speed"), false, n.context().metres_per_unit, kSpeedBound, "the focus speed")};
  if (fl.lower[0] > fl.upper[0])
    f.at("lower").fail("lower limit " + describe(f.at("lower").json()) + " exceeds upper limit " +
                       describe(f.at("upper").json()));
  if (const auto a = f.find("acceleration"))
    fl.max_acceleration = {rate(*a, false, n.context().metres_per_unit, kAccelerationBound, "the focus acceleration")};
  if (ml.max_acceleration.empty() != fl.max_acceleration.empty())
    n.fail("give accelerations for both the mirrors and the focus, or for neither");
  s.limits = ml;
  s.limits.lower.push_back(fl.lower[0]);
  s.limits.upper.push_back(fl.upper[0]);
  s.limits.max_velocity.push_back(fl.max_velocity[0]);
  if (!fl.max_acceleration.empty()) s.limits.max_acceleration.push_back(fl.max_acceleration[0]);
  if (const auto h = n.find("housing")) {
    h->expect_fields({"size"});
    const Node size = h->at("size");
    const Vec3 v = size.position();
    for (std::size_t i = 0; i < 3; ++i) positive(size[i], v[static_cast<Eigen::Index>(i)], "a housing side");
    s.housing = v;
  }
  return s;
}

// The robot's position limits for checking the home: as given, or the named model's own; empty when
// neither is known (make_system then refuses the cell).
std::vector<std::pair<double, double>> robot_ranges(const RobotDescription& r) {
  std::vector<std::pair<double, double>> out;
  if (r.limits) {
    for (std::size_t j = 0; j < r.limits->lower.size(); ++j) out.emplace_back(r.limits->lower[j], r.limits->upper[j]);
  } else if (!r.opw && r.model == "KUKA KR 120 R2500 pro") {
    const auto l = kinematics::kr120r2500pro_limits();
    for (int j = 0; j < 6; ++j) out.emplace_back(l.lower[j], l.upper[j]);
  }
  return out;
}

// A home value inside [lo, hi] (its joint's range, named by `range`); `angular`: degrees in messages.
double home_value(const Node& n, double value, double lo, double hi, bool angular, const std::string& range) {
  constexpr double kSlack = 1e-9;
  if (value >= lo - kSlack && value <= hi + kSlack) return value;
  const double k = angular ? 1.0 / kDeg : 1.0 / n.context().metres_per_unit;
  std::ostringstream s;
  s << "the home value " << describe(n.json()) << " lies outside the joint's range [" << lo * k << ", " << hi * k
    << "]" << (angular ? "°" : "") << " (" << range << ")";
  n.fail(s.str());
}

// `home`: {robot_deg[6], mirrors_deg[2]?, focus?}, each value inside its joint's limits; the scanner joints
// that are not given at the middle of their ranges.
HomeDescription read_home(const Node& n, const RobotDescription& robot, const ScannerDescription& scanner) {
  n.expect_fields({"robot_deg", "mirrors_deg", "focus"});
  HomeDescription h;
  const auto ranges = robot_ranges(robot);
  const Node r = n.at("robot_deg");
  r.expect_size(6);
  for (std::size_t j = 0; j < 6; ++j) {
    const double v = r[j].angle();
    h.robot[j] = ranges.size() == 6 ? home_value(r[j], v, ranges[j].first, ranges[j].second, true,
                                                 "robot.joint_limits, joint a" + std::to_string(j + 1))
                                    : v;
  }
  const auto& l = scanner.limits;
  for (std::size_t j = 0; j < 3; ++j) h.scanner[j] = 0.5 * (l.lower[j] + l.upper[j]);
  if (const auto m = n.find("mirrors_deg")) {
    m->expect_size(2);
    for (std::size_t j = 0; j < 2; ++j)
      h.scanner[j] = home_value((*m)[j], (*m)[j].angle(), l.lower[j], l.upper[j], true,
                                "scanner.mirrors, mirror " + std::to_string(j + 1));
  }
  if (const auto f = n.find("focus"))
    h.scanner[2] = home_value(*f, f->bounded_length(), l.lower[2], l.upper[2], false, "scanner.focus");
  return h;
}

OJson limits_json(const JointLimitsDescription& l, const std::vector<bool>& angular, const WriteOptions& o,
                  const char* lo_key, const char* hi_key, const char* v_key, const char* a_key) {
  OJson j = OJson::object();
  auto conv = [&](const std::vector<double>& v) {
    OJson a = OJson::array();
    for (std::size_t i = 0; i < v.size(); ++i) a.push_back(angular[i] ? out_angle(v[i], o) : out_length(v[i], o));
    return a;
  };
  j[lo_key] = conv(l.lower);
  j[hi_key] = conv(l.upper);
  j[v_key] = conv(l.max_velocity);
  if (!l.max_acceleration.empty()) j[a_key] = conv(l.max_acceleration);
  return j;
}

OJson object_json(const CollisionObject& c, const WriteOptions& o) {
  OJson j = OJson::object();
  if (!c.name.empty()) j["name"] = c.name;
  switch (c.shape) {
    case CollisionObject::Shape::kBox:
      j["type"] = "box";
      j["size"] = {out_length(c.size.x(), o), out_length(c.size.y(), o), out_length(c.size.z(), o)};
      break;
    case CollisionObject::Shape::kSphere:
      j["type"] = "sphere";
      j["radius"] = out_length(c.radius, o);
      break;
    case CollisionObject::Shape::kCylinder:
      j["type"] = "cylinder";
      j["radius"] = out_length(c.radius, o);
      j["length"] = out_length(c.length, o);
      break;
    case CollisionObject::Shape::kMesh:
      j["type"] = "mesh";
      j["path"] = c.path;
      j["unit"] = unit_name(c.mesh_unit);
      break;
  }
  j["pose"] = pose_json(c.pose, o);
  return j;
}

OJson objects_json(const std::vector<CollisionObject>& v, const WriteOptions& o) {
  OJson a = OJson::array();
  for (const auto& c : v) a.push_back(object_json(c, o));
  return a;
}

}  // namespace

CellDescription read_cell_node(const Node& root) {
  check_header(root, "laserseq/cell");
  root.expect_fields({"format", "version", "unit", "name", "robot", "scanner", "workpiece", "obstacles", "home"});
  read_unit(root);
  CellDescription c;
  if (const auto name = root.find("name")) c.name = name->string();
  c.robot = read_robot(root.at("robot"));
  c.scanner = read_scanner(root.at("scanner"));
  const Node w = root.at("workpiece");
  w.expect_fields({"pose", "contours", "collision"});
  c.workpiece.pose = read_pose(w.at("pose"));
  if (const auto f = w.find("contours")) c.workpiece.contours = f->string();
  if (const auto col = w.find("collision")) c.workpiece.collision = read_objects(*col);
  if (const auto obs = root.find("obstacles")) c.obstacles = read_objects(*obs);
  if (const auto h = root.find("home")) c.home = read_home(*h, c.robot, c.scanner);
  return c;
}

OJson cell_json(const CellDescription& c, const WriteOptions& o) {
  OJson j = OJson::object();
  j["format"] = "laserseq/cell";
  j["version"] = 1;
  j["unit"] = unit_name(o.unit);
  if (!c.name.empty()) j["name"] = c.name;
  OJson r = OJson::object();
  r["kind"] = c.robot.kind;
  if (c.robot.kind == "urdf") {
    if (!c.robot.urdf) throw Error("format_cell: robot of kind \"urdf\" without its urdf description");
    r["urdf"] = c.robot.urdf->file;
    r["base_link"] = c.robot.urdf->base_link;
    r["tip_link"] = c.robot.urdf->tip_link;
  } else if (c.robot.opw) {
    const OpwDescription& p = *c.robot.opw;
    OJson pj = OJson::object();
    pj["a1"] = out_length(p.a1, o);
    pj["a2"] = out_length(p.a2, o);
    pj["b"] = out_length(p.b, o);
    pj["c1"] = out_length(p.c1, o);
    pj["c2"] = out_length(p.c2, o);
    pj["c3"] = out_length(p.c3, o);
    pj["c4"] = out_length(p.c4, o);
    pj["offsets_deg"] = out_angles(std::vector<double>(p.offsets.begin(), p.offsets.end()), o);
    pj["signs"] = OJson(std::vector<double>(p.signs.begin(), p.signs.end()));
    r["parameters"] = std::move(pj);
  } else {
    r["model"] = c.robot.model;
  }
  r["base"] = pose_json(c.robot.base, o);
  if (c.robot.limits)
    r["joint_limits"] = limits_json(*c.robot.limits, std::vector<bool>(6, true), o, "lower_deg", "upper_deg",
                                    "speed_deg_s", "acceleration_deg_s2");
  if (c.robot.collision) r["collision"] = robot_collision_json(*c.robot.collision, o);
  j["robot"] = std::move(r);

  OJson s = OJson::object();
  const ScannerDescription& sc = c.scanner;
  s["kind"] = sc.kind;
  s["mount"] = pose_json(sc.mount, o);
  s["mirror_spacing"] = out_length(sc.mirror_spacing, o);
  s["working_distance"] = out_length(sc.working_distance, o);
  const auto& l = sc.limits;
  if (l.lower.size() != 3 || l.upper.size() != 3 || l.max_velocity.size() != 3 ||
      !(l.max_acceleration.empty() || l.max_acceleration.size() == 3))
    throw Error("format_cell: the scanner limits need 3 joints (φ1, φ2, δ)");
  auto first2 = [](const std::vector<double>& v) { return std::vector<double>(v.begin(), v.begin() + 2); };
  JointLimitsDescription ml{first2(l.lower), first2(l.upper), first2(l.max_velocity),
                            l.max_acceleration.empty() ? std::vector<double>{} : first2(l.max_acceleration)};
  s["mirrors"] = limits_json(ml, {true, true}, o, "lower_deg", "upper_deg", "speed_deg_s", "acceleration_deg_s2");
  OJson f = OJson::object();
  f["lower"] = out_length(l.lower[2], o);
  f["upper"] = out_length(l.upper[2], o);
  f["speed"] = out_length(l.max_velocity[2], o);
  if (!l.max_acceleration.empty()) f["acceleration"] = out_length(l.max_acceleration[2], o);
  s["focus"] = std::move(f);
  if (sc.housing) {
    OJson h = OJson::object();
    h["size"] = {out_length(sc.housing->x(), o), out_length(sc.housing->y(), o), out_length(sc.housing->z(), o)};
    s["housing"] = std::move(h);
  }
  j["scanner"] = std::move(s);

  OJson w = OJson::object();
  w["pose"] = pose_json(c.workpiece.pose, o);
  if (!c.workpiece.contours.empty()) w["contours"] = c.workpiece.contours;
  if (!c.workpiece.collision.empty()) w["collision"] = objects_json(c.workpiece.collision, o);
  j["workpiece"] = std::move(w);
  if (!c.obstacles.empty()) j["obstacles"] = objects_json(c.obstacles, o);
  if (c.home) {
    OJson h = OJson::object();
    h["robot_deg"] = out_angles(std::vector<double>(c.home->robot.begin(), c.home->robot.end()), o);
    h["mirrors_deg"] = out_angles({c.home->scanner[0], c.home->scanner[1]}, o);
    h["focus"] = out_length(c.home->scanner[2], o);
    j["home"] = std::move(h);
  }
  return j;
}

void validate_cell(const CellDescription& c, const std::string& where) {
  // Everything read_cell checks, by reading back what would be written (exactly, in metres).
  const OJson j = cell_json(c, WriteOptions{LengthUnit::kMetre, -1});
  const Json plain = Json::parse(j.dump());
  Context ctx{where, nullptr, 1.0};
  (void)read_cell_node(Node(plain, "", ctx));
}

}  // namespace detail

CellDescription parse_cell(std::string_view text, std::string_view source, Warnings* warnings,
                           const std::filesystem::path& folder) {
  CellDescription c = detail::guard_json(source, [&] {
    Context ctx{std::string(source), warnings, 1.0};
    const Json doc = detail::parse_document(text, ctx);
    return detail::read_cell_node(Node(doc, "", ctx));
  });
  if (c.robot.urdf)
    resolve_urdf(c, folder.empty() ? std::filesystem::current_path() : folder, std::string(source), warnings);
  return c;
}

CellDescription read_cell(const std::filesystem::path& file, Warnings* warnings, const ReadLimits& limits) {
  return parse_cell(detail::read_text_file(file, limits.cell, "cell"), file.string(), warnings,
                    std::filesystem::absolute(file).parent_path());
}

std::string format_cell(const CellDescription& cell, const WriteOptions& options) {
  detail::validate_cell(cell, "format_cell");
  return detail::pretty(detail::cell_json(cell, options));
}

void write_cell(const std::filesystem::path& file, const CellDescription& cell, const WriteOptions& options) {
  detail::write_text_file(file, format_cell(cell, options));
}

}  // namespace laserseq::io
