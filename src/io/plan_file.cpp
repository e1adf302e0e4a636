// Plan files. Configurations are written with revolute joints in degrees and prismatic ones in the file's
// unit (for the reference cell a1…a6, φ1, φ2 in degrees and δ in the unit), like every other angle and
// length in laserseq's files; trajectories are rows [t, q…].
#include "laserseq/io/plan_file.hpp"
#include "laserseq/io/urdf.hpp"

#include "laserseq/core/digest.hpp"

#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <utility>

#include "cell_json.hpp"
#include "json_util.hpp"
#include "laserseq/core/error.hpp"

namespace laserseq::io {

using detail::Context;
using detail::Json;
using detail::Node;
using detail::OJson;

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// How to read and write one joint's value: a factor from the file's numbers to SI.
struct JointScale {
  std::vector<bool> prismatic;  // per joint
  double metres_per_unit = 1.0;
  [[nodiscard]] std::size_t size() const noexcept { return prismatic.size(); }
};

JointScale scale_of(const std::vector<kinematics::JointInfo>& joints, double metres_per_unit) {
  JointScale s;
  for (const auto& j : joints) s.prismatic.push_back(j.type == kinematics::JointType::kPrismatic);
  s.metres_per_unit = metres_per_unit;
  return s;
}

// q from numbers of `n` starting at `first`.
PlanConfig read_q(const Node& n, std::size_t first, const JointScale& js) {
  PlanConfig q(static_cast<Eigen::Index>(js.size()));
  for (std::size_t j = 0; j < js.size(); ++j) {
    const double v = n[first + j].number();
    q[static_cast<Eigen::Index>(j)] = js.prismatic[j] ? v * js.metres_per_unit : v * kDeg;
  }
  return q;
}

PlanConfig read_config(const Node& n, const JointScale& js) {
  n.expect_size(js.size());
  return read_q(n, 0, js);
}

std::vector<TrajectoryPoint> read_trajectory(const Node& n, const JointScale& js) {
  std::vector<TrajectoryPoint> v(n.size());
  for (std::size_t i = 0; i < v.size(); ++i) {
    const Node row = n[i];
    if (row.size() != js.size() + 1)
      row.fail("expected a row [t, q1, …, q" + std::to_string(js.size()) + "] of " + std::to_string(js.size() + 1) +
               " numbers, got " + std::to_string(row.size()));
    v[i].t = row[0].number();
    if (v[i].t < 0) row[0].fail("time must be >= 0 (value " + detail::describe(row[0].json()) + ")");
    if (i > 0 && v[i].t < v[i - 1].t) row[0].fail("times must not decrease (previous row has a later time)");
    v[i].q = read_q(row, 1, js);
  }
  return v;
}

std::vector<kinematics::JointInfo> read_joints(const Node& n) {
  std::vector<kinematics::JointInfo> joints;
  if (n.size() == 0) n.fail("must name at least one joint");
  for (std::size_t i = 0; i < n.size(); ++i) {
    const Node j = n[i];
    j.expect_fields({"name", "type"});
    kinematics::JointInfo info;
    info.name = j.at("name").string();
    if (info.name.empty()) j.at("name").fail("must not be empty");
    for (const auto& other : joints)
      if (other.name == info.name) j.at("name").fail("two joints are named \"" + info.name + "\"");
    const Node t = j.at("type");
    const std::string type = t.string();
    if (type == "revolute") {
      info.type = kinematics::JointType::kRevolute;
    } else if (type == "prismatic") {
      info.type = kinematics::JointType::kPrismatic;
    } else {
      t.fail("expected \"revolute\" or \"prismatic\", got " + detail::describe(t.json()));
    }
    joints.push_back(std::move(info));
  }
  return joints;
}

double nonnegative(const Node& n) {
  const double v = n.number();
  if (v < 0) n.fail("must be >= 0 (value " + detail::describe(n.json()) + ")");
  return v;
}

void read_file_ref(const Node& n, std::string& path, std::string& digest) {
  n.expect_fields({"path", "digest"});
  const Node p = n.at("path");
  path = p.string();
  if (path.empty()) p.fail("must not be empty");
  if (const auto d = n.find("digest")) digest = d->string();
}

PlanDescription read_plan_node(const Node& root) {
  const std::int64_t version = detail::check_header(root, "laserseq/plan", 2);
  if (version == 1)
    root.expect_fields({"format", "version", "unit", "cell", "cell_file", "contours_file", "sequence", "skipped",
                        "intertask", "metrics", "solver"});
  else
    root.expect_fields({"format", "version", "unit", "joints", "complete", "incomplete_reason", "cell", "cell_file",
                        "contours_file", "sequence", "skipped", "intertask", "metrics", "solver"});
  detail::read_unit(root);
  PlanDescription p;
  if (version >= 2) {
    p.joints = read_joints(root.at("joints"));
    if (const auto c = root.find("complete")) {
      if (!c->json().is_boolean()) c->fail("expected true or false, got " + detail::describe(c->json()));
      p.complete = c->json().get<bool>();
    }
    if (const auto r = root.find("incomplete_reason")) p.incomplete_reason = r->string();
  }
  const JointScale js = scale_of(plan_joints(p), root.context().metres_per_unit);
  const auto cell = root.find("cell");
  const auto cell_file = root.find("cell_file");
  if (cell && cell_file) cell_file->fail("give either \"cell\" (embedded) or \"cell_file\", not both");
  if (!cell && !cell_file) root.fail("missing required field: \"cell\" (embedded) or \"cell_file\" (path and digest)");
  if (cell) {
    Context inner = root.context();  // the embedded cell declares its own unit
    p.cell.cell = detail::read_cell_node(Node(cell->json(), cell->path(), inner));
  } else {
    read_file_ref(*cell_file, p.cell.path, p.cell.digest);
  }
  if (const auto cf = root.find("contours_file")) read_file_ref(*cf, p.contours_path, p.contours_digest);

  const Node seq = root.at("sequence");
  for (std::size_t i = 0; i < seq.size(); ++i) {
    const Node t = seq[i];
    t.expect_fields({"contour", "direction", "entry_sigma", "entry", "exit", "trajectory"});
    PlanTask task;
    task.contour = t.at("contour").string();
    if (task.contour.empty()) t.at("contour").fail("must not be empty");
    const Node dir = t.at("direction");
    const std::string d = dir.string();
    if (d == "forward") {
      task.direction = geometry::Direction::kForward;
    } else if (d == "reverse") {
      task.direction = geometry::Direction::kReverse;
    } else {
      dir.fail("expected \"forward\" or \"reverse\", got " + detail::describe(dir.json()));
    }
    const Node s = t.at("entry_sigma");
    task.entry_sigma = s.number();
    if (!(task.entry_sigma >= 0 && task.entry_sigma <= 1))
      s.fail("must lie in [0, 1] (value " + detail::describe(s.json()) + ")");
    task.entry = read_config(t.at("entry"), js);
    task.exit = read_config(t.at("exit"), js);
    if (const auto tr = t.find("trajectory")) task.trajectory = read_trajectory(*tr, js);
    p.sequence.push_back(std::move(task));
  }

  if (const auto sk = root.find("skipped")) {
    for (std::size_t i = 0; i < sk->size(); ++i) {
      const Node e = (*sk)[i];
      e.expect_fields({"contour", "reason"});
      SkippedContour c;
      c.contour = e.at("contour").string();
      if (c.contour.empty()) e.at("contour").fail("must not be empty");
      if (const auto r = e.find("reason")) c.reason = r->string();
      p.skipped.push_back(std::move(c));
    }
  }

  if (const auto moves = root.find("intertask")) {
    if (moves->size() != 0 && moves->size() + 1 != p.sequence.size())
      moves->fail("expected " + std::to_string(p.sequence.empty() ? 0 : p.sequence.size() - 1) +
                  " moves (one between each two consecutive tasks), got " + std::to_string(moves->size()));
    for (std::size_t i = 0; i < moves->size(); ++i) {
      const Node m = (*moves)[i];
      m.expect_fields({"from", "to", "time", "trajectory"});
      IntertaskMove mv;
      mv.from = m.at("from").string();
      mv.to = m.at("to").string();
      if (mv.from != p.sequence[i].contour)
        m.at("from").fail("expected \"" + p.sequence[i].contour + "\", the contour of sequence[" + std::to_string(i) +
                          "]");
      if (mv.to != p.sequence[i + 1].contour)
        m.at("to").fail("expected \"" + p.sequence[i + 1].contour + "\", the contour of sequence[" +
                        std::to_string(i + 1) + "]");
      mv.time = nonnegative(m.at("time"));
      if (const auto tr = m.find("trajectory")) mv.trajectory = read_trajectory(*tr, js);
      p.intertask.push_back(std::move(mv));
    }
  }

  if (const auto m = root.find("metrics")) {
    m->expect_fields({"objective", "process_time", "intertask_time", "reconfiguration_time", "intertask_share",
                      "flange_travel", "intertask_flange_travel", "cycle_time", "extra"});
    if (const auto o = m->find("objective")) {
      o->expect_fields({"metric", "value", "lower_bound"});
      p.metrics.objective_metric = o->at("metric").string();
      p.metrics.objective = nonnegative(o->at("value"));
      if (const auto lb = o->find("lower_bound")) {
        p.metrics.objective_lower_bound = nonnegative(*lb);
        // Written rounded to the file's digits like the value: a bound equal to the value may read a hair above.
        if (p.metrics.objective_lower_bound > p.metrics.objective * (1 + 1e-9) + 1e-12)
          lb->fail("the lower bound " + std::to_string(p.metrics.objective_lower_bound) + " exceeds the objective's value " +
                   std::to_string(p.metrics.objective));
      }
    }
    auto metric = [&](const char* key, bool length) {
      const auto v = m->find(key);
      if (!v) return kNaN;
      return nonnegative(*v) * (length ? root.context().metres_per_unit : 1.0);
    };
    p.metrics.process_time = metric("process_time", false);
    p.metrics.intertask_time = metric("intertask_time", false);
    p.metrics.reconfiguration_time = metric("reconfiguration_time", false);
    p.metrics.intertask_share = metric("intertask_share", false);
    p.metrics.flange_travel = metric("flange_travel", true);
    p.metrics.intertask_flange_travel = metric("intertask_flange_travel", true);
    p.metrics.cycle_time = metric("cycle_time", false);
    if (const auto ex = m->find("extra")) {
      if (!ex->json().is_object()) ex->fail("expected an object of named numbers, got " + detail::describe(ex->json()));
      for (auto it = ex->json().begin(); it != ex->json().end(); ++it)
        p.metrics.extra[it.key()] = Node(it.value(), ex->path() + "." + it.key(), root.context()).number();
    }
  }
  if (const auto s = root.find("solver")) {
    s->expect_fields({"name", "seed", "stats"});
    if (const auto n = s->find("name")) p.solver.name = n->string();
    if (const auto sd = s->find("seed")) {
      if (!sd->json().is_number_unsigned()) sd->fail("expected an integer >= 0, got " + detail::describe(sd->json()));
      p.solver.seed = sd->json().get<std::uint64_t>();
    }
    if (const auto st = s->find("stats")) {
      if (!st->json().is_object()) st->fail("expected an object of named numbers, got " + detail::describe(st->json()));
      for (auto it = st->json().begin(); it != st->json().end(); ++it)
        p.solver.stats[it.key()] = Node(it.value(), st->path() + "." + it.key(), root.context()).number();
    }
  }
  return p;
}

OJson q_json(const PlanConfig& q, const JointScale& js, const WriteOptions& o, const std::string& where) {
  if (static_cast<std::size_t>(q.size()) != js.size())
    throw Error("format_plan: " + where + " has " + std::to_string(q.size()) + " joint values, the plan has " +
                std::to_string(js.size()) + " joints");
  OJson a = OJson::array();
  for (Eigen::Index j = 0; j < q.size(); ++j)
    a.push_back(js.prismatic[static_cast<std::size_t>(j)] ? detail::out_length(q[j], o) : detail::out_angle(q[j], o));
  return a;
}

OJson trajectory_json(const std::vector<TrajectoryPoint>& v, const JointScale& js, const WriteOptions& o,
                      const std::string& where) {
  OJson a = OJson::array();
  for (std::size_t i = 0; i < v.size(); ++i) {
    const auto& p = v[i];
    OJson row = q_json(p.q, js, o, where + " sample " + std::to_string(i));
    row.insert(row.begin(), detail::out_number(p.t, o.decimals < 0 ? -1 : o.decimals + 3));
    a.push_back(std::move(row));
  }
  return a;
}

PlanDescription parse_plan_text(std::string_view text, std::string_view source, Warnings* warnings) {
  Context ctx{std::string(source), warnings, 1.0};
  const Json doc = detail::parse_document(text, ctx);
  return read_plan_node(Node(doc, "", ctx));
}

}  // namespace

namespace {
// An embedded cell's URDF robot is read relative to the plan's folder (plans made by the library embed its
// absolute path).
PlanDescription parse_plan_in(std::string_view text, std::string_view source, Warnings* warnings,
                              const std::filesystem::path& folder) {
  PlanDescription p = detail::guard_json(source, [&] { return parse_plan_text(text, source, warnings); });
  if (p.cell.cell && p.cell.cell->robot.urdf) resolve_urdf(*p.cell.cell, folder, std::string(source) + ": cell");
  return p;
}
}  // namespace

PlanDescription parse_plan(std::string_view text, std::string_view source, Warnings* warnings) {
  return parse_plan_in(text, source, warnings, std::filesystem::current_path());
}

PlanDescription read_plan(const std::filesystem::path& file, Warnings* warnings, const ReadLimits& limits) {
  return parse_plan_in(detail::read_text_file(file, limits.plan, "plan"), file.string(), warnings,
                       std::filesystem::absolute(file).parent_path());
}

std::vector<kinematics::JointInfo> plan_joints(const PlanDescription& plan) {
  return plan.joints.empty() ? kinematics::reference_joints() : plan.joints;
}

std::string format_plan(const PlanDescription& p, const WriteOptions& o) {
  OJson j = OJson::object();
  j["format"] = "laserseq/plan";
  j["version"] = 2;
  j["unit"] = unit_name(o.unit);
  const std::vector<kinematics::JointInfo> joints = plan_joints(p);
  const JointScale js = scale_of(joints, 1.0);
  OJson jn = OJson::array();
  for (const auto& info : joints)
    jn.push_back(OJson{{"name", info.name},
                       {"type", info.type == kinematics::JointType::kPrismatic ? "prismatic" : "revolute"}});
  j["joints"] = std::move(jn);
  j["complete"] = p.complete;
  if (!p.incomplete_reason.empty()) j["incomplete_reason"] = p.incomplete_reason;
  if (p.cell.cell) {
    detail::validate_cell(*p.cell.cell, "format_plan: cell");
    j["cell"] = detail::cell_json(*p.cell.cell, o);
  } else if (!p.cell.path.empty()) {
    OJson f = OJson::object();
    f["path"] = p.cell.path;
    if (!p.cell.digest.empty()) f["digest"] = p.cell.digest;
    j["cell_file"] = std::move(f);
  } else {
    throw Error("format_plan: the plan records no cell (embed it or give the cell file's path)");
  }
  if (!p.contours_path.empty()) {
    OJson f = OJson::object();
    f["path"] = p.contours_path;
    if (!p.contours_digest.empty()) f["digest"] = p.contours_digest;
    j["contours_file"] = std::move(f);
  }
  OJson seq = OJson::array();
  for (const auto& t : p.sequence) {
    OJson e = OJson::object();
    const std::string where = "task \"" + t.contour + "\"";
    e["contour"] = t.contour;
    e["direction"] = t.direction == geometry::Direction::kForward ? "forward" : "reverse";
    e["entry_sigma"] = t.entry_sigma;
    e["entry"] = q_json(t.entry, js, o, where + " entry");
    e["exit"] = q_json(t.exit, js, o, where + " exit");
    if (!t.trajectory.empty()) e["trajectory"] = trajectory_json(t.trajectory, js, o, where);
    seq.push_back(std::move(e));
  }
  j["sequence"] = std::move(seq);
  if (!p.skipped.empty()) {
    OJson sk = OJson::array();
    for (const auto& c : p.skipped) sk.push_back(OJson{{"contour", c.contour}, {"reason", c.reason}});
    j["skipped"] = std::move(sk);
  }
  OJson moves = OJson::array();
  for (const auto& m : p.intertask) {
    OJson e = OJson::object();
    e["from"] = m.from;
    e["to"] = m.to;
    e["time"] = m.time;
    if (!m.trajectory.empty())
      e["trajectory"] = trajectory_json(m.trajectory, js, o, "the move from \"" + m.from + "\" to \"" + m.to + "\"");
    moves.push_back(std::move(e));
  }
  j["intertask"] = std::move(moves);
  OJson met = OJson::object();
  auto put = [&](const char* key, double v, bool length) {
    if (std::isfinite(v)) met[key] = length ? detail::out_length(v, o) : v;
  };
  if (!p.metrics.objective_metric.empty() && std::isfinite(p.metrics.objective))
  {
    met["objective"] = OJson{{"metric", p.metrics.objective_metric}, {"value", p.metrics.objective}};
    if (std::isfinite(p.metrics.objective_lower_bound)) met["objective"]["lower_bound"] = p.metrics.objective_lower_bound;
  }
  put("process_time", p.metrics.process_time, false);
  put("intertask_time", p.metrics.intertask_time, false);
  put("reconfiguration_time", p.metrics.reconfiguration_time, false);
  put("intertask_share", p.metrics.intertask_share, false);
  put("flange_travel", p.metrics.flange_travel, true);
  put("intertask_flange_travel", p.metrics.intertask_flange_travel, true);
  put("cycle_time", p.metrics.cycle_time, false);
  if (!p.metrics.extra.empty()) {
    OJson ex = OJson::object();
    for (const auto& [k, v] : p.metrics.extra)
      if (std::isfinite(v)) ex[k] = v;
    met["extra"] = std::move(ex);
  }
  j["metrics"] = std::move(met);
  OJson s = OJson::object();
  if (!p.solver.name.empty()) s["name"] = p.solver.name;
  s["seed"] = p.solver.seed;
  if (!p.solver.stats.empty()) {
    OJson st = OJson::object();
    for (const auto& [k, v] : p.solver.stats)
      if (std::isfinite(v)) st[k] = v;
    s["stats"] = std::move(st);
  }
  j["solver"] = std::move(s);
  const std::string text = detail::pretty(j);
  // Whatever the reader would reject is rejected here too, so that a plan written can be read.
  (void)parse_plan(text, "format_plan");
  return text;
}

void write_plan(const std::filesystem::path& file, const PlanDescription& plan, const WriteOptions& options) {
  detail::write_text_file(file, format_plan(plan, options));
}

std::string file_digest(const std::filesystem::path& file, std::uint64_t max_bytes) {
  return Fnv1a64().text(detail::read_text_file(file, max_bytes, "referenced")).str();
}

}  // namespace laserseq::io
