// Robots from URDF files: urdfdom parses, this file walks the chain and checks what it needs.
#include "laserseq/io/urdf.hpp"

#include <console_bridge/console.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <mutex>
#include <sstream>
#include <urdf_parser/urdf_parser.h>

#include <map>
#include <set>
#include <tinyxml.h>  // urdfdom's own XML parser (its public header includes it)

#include "laserseq/core/error.hpp"
#include "laserseq/kinematics/opw_fit.hpp"

namespace laserseq::io {

namespace {

// urdfdom says why it rejects a file only through console_bridge's process-wide output handler (to
// stderr by default). While a file is parsed the handler is one that keeps the messages instead; the
// mutex makes the swap safe when several threads read URDFs (another user of console_bridge logging at
// that moment would lose its lines to this one, which is why the swap is as short as the parse).
class Collect final : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_WARN) lines.push_back(text);
  }
  std::vector<std::string> lines;
};

std::mutex& parse_mutex() {
  static std::mutex m;
  return m;
}

// Joints that form a cycle (a link its own ancestor): urdfdom rejects them, but only after linking the links
// by shared pointers in a ring that it then never frees. Found here first, from the joints' parent and child
// names, with a message that names the ring. A file TinyXML cannot read is left to urdfdom's message.
void refuse_cycles(std::string_view text, const std::string& source) {
  TiXmlDocument doc;
  doc.Parse(std::string(text).c_str());
  if (doc.Error()) return;
  const TiXmlElement* robot = doc.FirstChildElement("robot");
  if (!robot) return;
  std::map<std::string, std::string> parent_of;  // child link → parent link
  for (const TiXmlElement* j = robot->FirstChildElement("joint"); j; j = j->NextSiblingElement("joint")) {
    const TiXmlElement* parent = j->FirstChildElement("parent");
    const TiXmlElement* child = j->FirstChildElement("child");
    const char* p = parent ? parent->Attribute("link") : nullptr;
    const char* c = child ? child->Attribute("link") : nullptr;
    if (p && c) parent_of.emplace(c, p);  // a second parent is urdfdom's to refuse
  }
  for (const auto& [start, unused] : parent_of) {
    std::vector<std::string> path{start};
    std::set<std::string> seen{start};
    for (auto it = parent_of.find(start); it != parent_of.end(); it = parent_of.find(it->second)) {
      path.push_back(it->second);
      if (!seen.insert(it->second).second) {
        std::string ring;
        for (auto k = std::find(path.begin(), path.end(), it->second); k != path.end(); ++k)
          ring += (ring.empty() ? "" : " → ") + *k;
        throw Error(source + ": not a valid URDF: its joints form a cycle (child → parent links: " + ring + ")");
      }
    }
  }
}

urdf::ModelInterfaceSharedPtr parse(std::string_view text, const std::string& source) {
  refuse_cycles(text, source);
  Collect collect;
  urdf::ModelInterfaceSharedPtr model;
  {
    const std::lock_guard lock(parse_mutex());
    console_bridge::OutputHandler* previous = console_bridge::getOutputHandler();
    console_bridge::useOutputHandler(&collect);
    try {
      model = urdf::parseURDF(std::string(text));
    } catch (...) {
      model.reset();
    }
    console_bridge::useOutputHandler(previous);
  }
  if (!model) {
    std::string why;
    for (const auto& l : collect.lines) why += (why.empty() ? "" : "; ") + l;
    throw Error(source + ": not a valid URDF" + (why.empty() ? std::string() : ": " + why));
  }
  return model;
}

bool finite(const urdf::Vector3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

Pose to_pose(const urdf::Pose& p, const std::string& what) {
  const auto& r = p.rotation;
  if (!finite(p.position) || !std::isfinite(r.x) || !std::isfinite(r.y) || !std::isfinite(r.z) || !std::isfinite(r.w))
    throw Error(what + ": the origin is not finite");
  Pose t = Pose::Identity();
  t.translation() = Vec3(p.position.x, p.position.y, p.position.z);
  // urdfdom writes rpy as a quaternion; a quaternion of unit norm to rounding.
  Eigen::Quaterniond q(r.w, r.x, r.y, r.z);
  if (std::abs(q.norm() - 1.0) > 1e-9) throw Error(what + ": the origin's rotation is not a rotation");
  // The exact identity where the file says rpy="0 0 0" (SerialChain's fast path depends on it).
  if (r.x == 0 && r.y == 0 && r.z == 0) return t;
  t.linear() = q.normalized().toRotationMatrix();
  return t;
}

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

std::filesystem::path resolve_mesh(const std::string& name, const std::filesystem::path& folder,
                                   const UrdfReadOptions& o, const std::string& what) {
  namespace fs = std::filesystem;
  std::vector<fs::path> tried;
  auto found = [&](const fs::path& p) {
    tried.push_back(p);
    std::error_code ec;
    return fs::is_regular_file(p, ec);
  };
  constexpr std::string_view kPackage = "package://", kFile = "file://";
  if (name.rfind(kPackage, 0) == 0) {
    const std::string rest = name.substr(kPackage.size());
    const auto slash = rest.find('/');
    const std::string pkg = rest.substr(0, slash);
    const fs::path tail = slash == std::string::npos ? fs::path() : fs::path(rest.substr(slash + 1));
    if (const auto it = o.packages.find(pkg); it != o.packages.end()) {
      const fs::path p = (it->second / tail).lexically_normal();
      if (found(p)) return p;
    }
    // REST, then each shorter tail of it, relative to the URDF's folder.
    std::vector<fs::path> parts(tail.begin(), tail.end());
    for (std::size_t k = 0; k < parts.size(); ++k) {
      fs::path p = folder;
      for (std::size_t i = k; i < parts.size(); ++i) p /= parts[i];
      p = p.lexically_normal();
      if (found(p)) return p;
    }
  } else {
    const fs::path p = name.rfind(kFile, 0) == 0 ? fs::path(name.substr(kFile.size())) : (folder / name).lexically_normal();
    if (found(p)) return p;
  }
  std::string looked;
  for (const auto& p : tried) looked += (looked.empty() ? "" : ", ") + p.string();
  throw Error(what + ": mesh \"" + name + "\" not found (looked for " + (looked.empty() ? "nothing" : looked) +
              "; keep the URDF beside the folders its package:// names end in, e.g. collision/, or give the "
              "package's folder in UrdfReadOptions::packages)");
}

UrdfShape to_shape(const urdf::Collision& c, const Pose& link_T_this, const std::string& name, const std::string& what,
                   const std::filesystem::path& folder, const UrdfReadOptions& o) {
  UrdfShape s;
  CollisionObject& obj = s.object;
  obj.name = name;
  obj.pose = link_T_this * to_pose(c.origin, what);
  if (!c.geometry) throw Error(what + ": no geometry");
  switch (c.geometry->type) {
    case urdf::Geometry::BOX: {
      const auto& b = static_cast<const urdf::Box&>(*c.geometry);
      if (!finite(b.dim) || !(b.dim.x > 0 && b.dim.y > 0 && b.dim.z > 0)) throw Error(what + ": box size must be positive");
      obj.shape = CollisionObject::Shape::kBox;
      obj.size = Vec3(b.dim.x, b.dim.y, b.dim.z);
      break;
    }
    case urdf::Geometry::SPHERE: {
      const auto& b = static_cast<const urdf::Sphere&>(*c.geometry);
      if (!(b.radius > 0) || !std::isfinite(b.radius)) throw Error(what + ": sphere radius must be positive");
      obj.shape = CollisionObject::Shape::kSphere;
      obj.radius = b.radius;
      break;
    }
    case urdf::Geometry::CYLINDER: {
      const auto& b = static_cast<const urdf::Cylinder&>(*c.geometry);
      if (!(b.radius > 0) || !(b.length > 0) || !std::isfinite(b.radius) || !std::isfinite(b.length))
        throw Error(what + ": cylinder radius and length must be positive");
      obj.shape = CollisionObject::Shape::kCylinder;
      obj.radius = b.radius;
      obj.length = b.length;
      break;
    }
    case urdf::Geometry::MESH: {
      const auto& m = static_cast<const urdf::Mesh&>(*c.geometry);
      const std::string ext = lower(std::filesystem::path(m.filename).extension().string());
      if (ext != ".stl")
        throw Error(what + ": mesh \"" + m.filename + "\" is not an STL file (laserseq reads STL collision meshes only; " +
                    "convert it, or give the cell's robot capsules)");
      if (!finite(m.scale) || !(m.scale.x > 0) || m.scale.x != m.scale.y || m.scale.x != m.scale.z)
        throw Error(what + ": mesh \"" + m.filename + "\" has an uneven or invalid scale (only a uniform one is read)");
      obj.shape = CollisionObject::Shape::kMesh;
      obj.path = resolve_mesh(m.filename, folder, o, what).string();
      s.mesh_scale = m.scale.x;
      break;
    }
  }
  return s;
}

// The collision elements of `link` and of every link fixed to it (depth first), in `link`'s frame.
void gather(const urdf::Link& link, const Pose& frame_T_link, const std::filesystem::path& folder,
            const UrdfReadOptions& o, const std::string& source, const std::string& skip_child, UrdfLink& out) {
  for (std::size_t i = 0; i < link.collision_array.size(); ++i) {
    const auto& c = link.collision_array[i];
    if (!c) continue;
    std::string name = link.name;
    if (link.collision_array.size() > 1) name.append(" collision ").append(std::to_string(i + 1));
    const std::string what = source + ": link \"" + link.name + "\" collision";
    out.shapes.push_back(to_shape(*c, frame_T_link, name, what, folder, o));
  }
  for (const auto& child : link.child_links) {
    if (!child || !child->parent_joint || child->name == skip_child) continue;
    if (child->parent_joint->type != urdf::Joint::FIXED) continue;  // a moving branch off the chain: ignored
    const Pose t = frame_T_link * to_pose(child->parent_joint->parent_to_joint_origin_transform,
                                          source + ": joint \"" + child->parent_joint->name + "\"");
    gather(*child, t, folder, o, source, {}, out);
  }
}

}  // namespace

kinematics::SerialChain<6> UrdfRobot::chain() const {
  if (!limits) throw Error(limits_problem);
  kinematics::JointLimits<6> l;
  for (int j = 0; j < 6; ++j) {
    const auto i = static_cast<std::size_t>(j);
    l.lower[j] = limits->lower[i];
    l.upper[j] = limits->upper[i];
    l.max_velocity[j] = limits->max_velocity[i];
  }
  l.validate(file.string() + " joint limits");
  return chain(l);
}

UrdfRobot parse_urdf(std::string_view text, std::string_view source_name, const std::filesystem::path& folder,
                     const UrdfReadOptions& o) {
  const std::string source(source_name);
  const urdf::ModelInterfaceSharedPtr model = parse(text, source);
  UrdfRobot r;
  r.name = model->getName();
  r.base_link = o.base_link;
  r.tip_link = o.tip_link;
  const urdf::LinkConstSharedPtr base = model->getLink(o.base_link);
  if (!base) throw Error(source + ": no link \"" + o.base_link + "\" (the base link)");
  const urdf::LinkConstSharedPtr tip = model->getLink(o.tip_link);
  if (!tip) throw Error(source + ": no link \"" + o.tip_link + "\" (the tip link)");
  // From the tip up to the base.
  std::vector<urdf::JointConstSharedPtr> path;
  std::vector<urdf::LinkConstSharedPtr> links{tip};
  for (urdf::LinkConstSharedPtr l = tip; l->name != o.base_link;) {
    if (!l->parent_joint)
      throw Error(source + ": link \"" + o.tip_link + "\" does not descend from \"" + o.base_link + "\" (link \"" +
                  l->name + "\" has no parent joint)");
    path.push_back(l->parent_joint);
    l = l->getParent();
    if (!l) throw Error(source + ": joint \"" + path.back()->name + "\" has no parent link");
    links.push_back(l);
    if (links.size() > model->links_.size() + 1) throw Error(source + ": the links above \"" + o.tip_link + "\" form a cycle");
  }
  std::reverse(path.begin(), path.end());
  std::reverse(links.begin(), links.end());  // links[k] is the parent of path[k], links.back() the tip

  int moving = 0;
  for (const auto& j : path) {
    switch (j->type) {
      case urdf::Joint::REVOLUTE:
      case urdf::Joint::CONTINUOUS:
      case urdf::Joint::PRISMATIC:
        ++moving;
        break;
      case urdf::Joint::FIXED:
        break;
      default:
        throw Error(source + ": joint \"" + j->name + "\" is floating, planar or of unknown type (a chain has " +
                    "revolute, continuous, prismatic and fixed joints)");
    }
  }
  if (moving != 6)
    throw Error(source + ": the chain from \"" + o.base_link + "\" to \"" + o.tip_link + "\" has " +
                std::to_string(moving) + " moving joints; a cell's robot has 6");

  JointLimitsDescription limits;
  Pose pending = Pose::Identity();  // fixed joints since the last moving one
  int k = 0;
  std::array<std::size_t, 7> link_index{};  // index into `links` of each chain link frame
  link_index[0] = 0;
  for (std::size_t i = 0; i < path.size(); ++i) {
    const auto& j = *path[i];
    const std::string what = source + ": joint \"" + j.name + "\"";
    const Pose origin = to_pose(j.parent_to_joint_origin_transform, what);
    if (j.type == urdf::Joint::FIXED) {
      pending = pending * origin;
      continue;
    }
    const auto ki = static_cast<std::size_t>(k);
    kinematics::ChainJoint& cj = r.joints[ki];
    cj.origin = pending * origin;
    pending = Pose::Identity();
    if (!finite(j.axis)) throw Error(what + ": the axis is not finite");
    cj.axis = Vec3(j.axis.x, j.axis.y, j.axis.z);
    if (!(cj.axis.norm() > 1e-12)) throw Error(what + ": the axis is zero");
    cj.type = j.type == urdf::Joint::PRISMATIC ? kinematics::JointType::kPrismatic : kinematics::JointType::kRevolute;
    r.joint_names[ki] = j.name;
    if (r.limits_problem.empty()) {
      if (j.type == urdf::Joint::CONTINUOUS) {
        r.limits_problem = what + " is continuous (no position limits): give the cell's robot.joint_limits";
      } else if (!j.limits) {
        r.limits_problem = what + " has no <limit>: give the cell's robot.joint_limits";
      } else if (!std::isfinite(j.limits->lower) || !std::isfinite(j.limits->upper) || !(j.limits->lower < j.limits->upper)) {
        r.limits_problem = what + ": <limit> lower must be below upper, both finite";
      } else if (!(j.limits->velocity > 0) || !std::isfinite(j.limits->velocity)) {
        r.limits_problem = what + ": <limit> velocity must be positive (give the cell's robot.joint_limits)";
      } else {
        limits.lower.push_back(j.limits->lower);
        limits.upper.push_back(j.limits->upper);
        limits.max_velocity.push_back(j.limits->velocity);
      }
    }
    ++k;
    link_index[static_cast<std::size_t>(k)] = i + 1;
  }
  r.tip = pending;
  if (r.limits_problem.empty()) r.limits = std::move(limits);

  // The links: each chain link frame with what is fixed to it, down to (not into) the next moving joint.
  for (std::size_t f = 0; f < 7; ++f) {
    UrdfLink& out = r.links[f];
    const std::size_t first = link_index[f];
    out.name = links[first]->name;
    if (!o.collision) continue;
    // The links of this frame along the chain: links[first] … up to the next moving joint's parent.
    const std::size_t last = f < 6 ? link_index[f + 1] - 1 : links.size() - 1;
    Pose t = Pose::Identity();
    for (std::size_t i = first; i <= last; ++i) {
      const std::string next_on_chain = i < last ? links[i + 1]->name : (f < 6 ? links[last + 1]->name : std::string());
      gather(*links[i], t, folder, o, source, next_on_chain, out);
      // Shapes of off-chain fixed children were gathered above; the chain's next link follows.
      if (i < last) t = t * to_pose(path[i]->parent_to_joint_origin_transform, source + ": joint \"" + path[i]->name + "\"");
    }
  }
  return r;
}

UrdfRobot read_urdf(const std::filesystem::path& file, const UrdfReadOptions& options) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw Error(file.string() + ": cannot open the URDF file");
  std::ostringstream s;
  s << in.rdbuf();
  const std::filesystem::path folder = std::filesystem::absolute(file).parent_path();
  UrdfRobot r = parse_urdf(s.str(), file.string(), folder, options);
  r.file = file;
  return r;
}

void resolve_urdf(CellDescription& cell, const std::filesystem::path& folder, const std::string& source,
                  Warnings* warnings) {
  if (cell.robot.kind != "urdf" || !cell.robot.urdf) return;
  UrdfRobotDescription& u = *cell.robot.urdf;
  const std::filesystem::path file = std::filesystem::absolute(folder / u.file).lexically_normal();
  UrdfReadOptions o;
  o.base_link = u.base_link;
  o.tip_link = u.tip_link;
  UrdfRobot r;
  try {
    r = read_urdf(file, o);
  } catch (const Error& e) {
    throw Error(source + ": robot.urdf: " + e.what());
  }
  // The fit needs limits only to build the chain; the check draws its joints within ±π itself.
  kinematics::JointLimits<6> any;
  for (int j = 0; j < 6; ++j) {
    any.lower[j] = -10;
    any.upper[j] = 10;
    any.max_velocity[j] = 1;
  }
  const kinematics::OpwFit fit = kinematics::fit_opw(r.chain(any));
  if (!fit.parameters)
    throw Error(source + ": robot.urdf: the chain \"" + u.base_link + "\" → \"" + u.tip_link + "\" of " + file.string() +
                " is not ortho-parallel (" + fit.reason + "); a cell file plans OPW robots only: plan another chain "
                "through the library (kinematics::NumericIkRobot with sequencing::CheckedPlanning)");
  OpwDescription d;
  const kinematics::OpwParameters& p = *fit.parameters;
  d.a1 = p.a1;
  d.a2 = p.a2;
  d.b = p.b;
  d.c1 = p.c1;
  d.c2 = p.c2;
  d.c3 = p.c3;
  d.c4 = p.c4;
  d.offsets = p.offsets;
  d.signs = p.signs;
  u.resolved = file.string();
  u.opw = d;
  u.flange_T_tip = fit.flange_T_tip;
  u.limits = r.limits;
  if (warnings && !cell.robot.limits && u.limits)
    warnings->push_back(source + ": robot.joint_limits not given: the URDF's limits and speeds are used (a URDF's "
                        "limits are often another robot's; check them against the robot's datasheet)");
}

}  // namespace laserseq::io
