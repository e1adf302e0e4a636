#include "json_util.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>
#include <numbers>
#include <sstream>

#include "laserseq/core/error.hpp"
#include "laserseq/core/input_file.hpp"

namespace laserseq::io::detail {

namespace {
constexpr double kDeg = std::numbers::pi / 180.0;

std::string child_path(const std::string& parent, std::string_view key) {
  return parent.empty() ? std::string(key) : parent + "." + std::string(key);
}

const char* type_name(const Json& j) {
  if (j.is_null()) return "null";
  if (j.is_boolean()) return "a boolean";
  if (j.is_number()) return "a number";
  if (j.is_string()) return "a string";
  if (j.is_array()) return "an array";
  return "an object";
}
}  // namespace

std::string describe(const Json& j) {
  std::string s = j.is_structured() ? std::string(type_name(j)) : j.dump();
  if (s.size() > 40) s = s.substr(0, 37) + "...";
  return s;
}

void Node::fail(const std::string& what) const {
  throw Error(ctx_->source + ": " + (path_.empty() ? std::string() : path_ + ": ") + what);
}

void Node::expect_object() const {
  if (!j_->is_object()) fail(std::string("expected an object, got ") + describe(*j_));
}
void Node::expect_array() const {
  if (!j_->is_array()) fail(std::string("expected an array, got ") + describe(*j_));
}

Node Node::at(std::string_view key) const {
  expect_object();
  const auto it = j_->find(key);
  if (it == j_->end()) throw Error(ctx_->source + ": " + child_path(path_, key) + ": missing required field");
  return Node(*it, child_path(path_, key), *ctx_);
}

std::optional<Node> Node::find(std::string_view key) const {
  expect_object();
  const auto it = j_->find(key);
  if (it == j_->end()) return std::nullopt;
  return Node(*it, child_path(path_, key), *ctx_);
}

bool Node::has(std::string_view key) const {
  expect_object();
  return j_->contains(key);
}

void Node::expect_fields(std::initializer_list<std::string_view> known) const {
  expect_object();
  for (auto it = j_->begin(); it != j_->end(); ++it) {
    if (std::find(known.begin(), known.end(), it.key()) != known.end()) continue;
    std::string list;
    for (auto k : known) {
      if (!list.empty()) list += ", ";
      list += k;
    }
    const std::string msg =
        ctx_->source + ": " + child_path(path_, it.key()) + ": unknown field (known here: " + list + ")";
    if (ctx_->warnings == nullptr) throw Error(msg);
    ctx_->warnings->push_back(msg + ", ignored");
  }
}

std::size_t Node::size() const {
  expect_array();
  return j_->size();
}

Node Node::operator[](std::size_t i) const {
  expect_array();
  return Node((*j_)[i], path_ + "[" + std::to_string(i) + "]", *ctx_);
}

void Node::expect_size(std::size_t n) const {
  if (size() != n) fail("expected " + std::to_string(n) + " values, got " + std::to_string(size()));
}

double Node::number() const {
  if (!j_->is_number()) fail(std::string("expected a number, got ") + describe(*j_));
  const double v = j_->get<double>();
  if (!std::isfinite(v)) fail("expected a finite number, got " + describe(*j_));
  return v;
}

double Node::angle() const { return number() * kDeg; }

std::string Node::string() const {
  if (!j_->is_string()) fail(std::string("expected a string, got ") + describe(*j_));
  return j_->get<std::string>();
}

bool Node::boolean() const {
  if (!j_->is_boolean()) fail(std::string("expected true or false, got ") + describe(*j_));
  return j_->get<bool>();
}

std::int64_t Node::integer() const {
  if (j_->is_number_integer()) return j_->get<std::int64_t>();
  if (j_->is_number_float()) {
    const double v = j_->get<double>();
    if (std::isfinite(v) && v == std::floor(v) && std::abs(v) < 9e15) return static_cast<std::int64_t>(v);
  }
  fail(std::string("expected an integer, got ") + describe(*j_));
}

std::vector<double> Node::numbers(std::size_t n, double scale) const {
  expect_array();
  if (n != 0) expect_size(n);
  std::vector<double> v(size());
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = (*this)[i].number() * scale;
  return v;
}

double Node::within(double lo, double hi, const std::string& what) const {
  const double v = number();
  if (!(v >= lo && v <= hi)) fail(what + " (value " + describe(*j_) + ")");
  return v;
}

namespace {
std::string length_range(const Context& ctx) {
  std::ostringstream s;
  s << "must lie within ±" << kMaxLength / ctx.metres_per_unit << " "
    << (ctx.metres_per_unit == 1.0 ? "m" : "mm") << " (" << kMaxLength << " m, larger than any cell)";
  return s.str();
}
}  // namespace

double Node::bounded_length() const {
  const double v = length();
  if (!(std::abs(v) <= kMaxLength)) fail(length_range(*ctx_) + ", got " + describe(*j_));
  return v;
}

Vec3 Node::position() const {
  expect_size(3);
  return Vec3((*this)[0].bounded_length(), (*this)[1].bounded_length(), (*this)[2].bounded_length());
}

Vec3 Node::direction() const {
  Vec3 v = vec3(1.0);
  // Scaled by the largest component first, so that [1e308, 1e308, 1e308] or [1e-320, 0, 0] keep their
  // direction instead of overflowing or underflowing to a zero vector.
  // (A zero vector is returned as it is, for the geometry's own message.)
  const double m = v.cwiseAbs().maxCoeff();
  return m > 0 && (m > 1e100 || m < 1e-100) ? Vec3(v / m) : v;
}

Vec3 Node::vec3(double scale) const {
  const auto v = numbers(3, scale);
  return Vec3(v[0], v[1], v[2]);
}

Json parse_document(std::string_view text, const Context& ctx) {
  try {
    return Json::parse(text.begin(), text.end());
  } catch (const Json::parse_error& e) {
    // Turn the byte offset into a line and column a user can jump to.
    const std::size_t at = std::min<std::size_t>(e.byte == 0 ? 0 : e.byte - 1, text.size());
    std::size_t line = 1, col = 1;
    for (std::size_t i = 0; i < at; ++i) {
      if (text[i] == '\n') {
        ++line;
        col = 1;
      } else {
        ++col;
      }
    }
    std::string what = e.what();
    const auto colon = what.find("syntax error");
    if (colon != std::string::npos) what = what.substr(colon);
    throw Error(ctx.source + ":" + std::to_string(line) + ":" + std::to_string(col) + ": invalid JSON: " + what);
  } catch (const Json::exception& e) {  // e.g. a number too large for a double
    std::string what = e.what();
    const auto bracket = what.find("] ");
    if (bracket != std::string::npos) what = what.substr(bracket + 2);
    throw Error(ctx.source + ": invalid JSON: " + what);
  }
}

std::int64_t check_header(const Node& root, std::string_view format, std::int64_t newest) {
  if (!root.json().is_object()) root.fail("expected a JSON object at the top level, got " + describe(root.json()));
  const Node f = root.at("format");
  if (f.string() != format) f.fail("expected \"" + std::string(format) + "\", got " + describe(f.json()));
  const Node v = root.at("version");
  const std::int64_t version = v.integer();
  if (version > newest)
    v.fail("version " + std::to_string(version) + " is newer than this laserseq reads (" + std::to_string(newest) +
           "): update laserseq");
  if (version < 1) v.fail("expected 1" + (newest > 1 ? " … " + std::to_string(newest) : std::string()) + ", got " +
                          std::to_string(version));
  return version;
}

LengthUnit read_unit(const Node& root) {
  const Node u = root.at("unit");
  const std::string s = u.string();
  LengthUnit unit;
  if (s == "m") {
    unit = LengthUnit::kMetre;
  } else if (s == "mm") {
    unit = LengthUnit::kMillimetre;
  } else {
    u.fail("expected \"m\" or \"mm\", got " + describe(u.json()));
  }
  root.context().metres_per_unit = metres_per(unit);
  return unit;
}

Pose read_pose(const Node& n) {
  n.expect_fields({"position", "rpy_deg", "quaternion_wxyz"});
  Pose p = Pose::Identity();
  p.translation() = n.at("position").position();
  const auto rpy = n.find("rpy_deg");
  const auto quat = n.find("quaternion_wxyz");
  if (rpy && quat) quat->fail("give either rpy_deg or quaternion_wxyz, not both");
  if (rpy) {
    const auto a = rpy->numbers(3, kDeg);
    p.linear() = (Eigen::AngleAxisd(a[2], Vec3::UnitZ()) * Eigen::AngleAxisd(a[1], Vec3::UnitY()) *
                  Eigen::AngleAxisd(a[0], Vec3::UnitX()))
                     .toRotationMatrix();
  } else if (quat) {
    const auto q = quat->numbers(4);
    Eigen::Quaterniond e(q[0], q[1], q[2], q[3]);
    if (std::abs(e.norm() - 1.0) > 1e-6) {
      std::ostringstream s;
      s << "quaternion must have unit length (norm " << e.norm() << ")";
      quat->fail(s.str());
    }
    p.linear() = e.normalized().toRotationMatrix();
  }
  return p;
}

double out_number(double v, int decimals) {
  if (decimals >= 0) {
    const double k = std::pow(10.0, decimals);
    v = std::round(v * k) / k;
  }
  return v == 0 ? 0.0 : v;  // no "-0.0" in files
}

double out_length(double v, const WriteOptions& o) { return out_number(v / metres_per(o.unit), o.decimals); }

double out_angle(double rad, const WriteOptions& o) {
  return out_number(rad / kDeg, o.decimals < 0 ? -1 : o.decimals + 3);
}

OJson out_lengths(const std::vector<double>& v, const WriteOptions& o) {
  OJson a = OJson::array();
  for (double x : v) a.push_back(out_length(x, o));
  return a;
}

OJson out_angles(const std::vector<double>& v, const WriteOptions& o) {
  OJson a = OJson::array();
  for (double x : v) a.push_back(out_angle(x, o));
  return a;
}

OJson pose_json(const Pose& p, const WriteOptions& o) {
  OJson j = OJson::object();
  const Vec3 t = p.translation();
  j["position"] = {out_length(t.x(), o), out_length(t.y(), o), out_length(t.z(), o)};
  const Eigen::Matrix3d r = p.linear();
  const double cp = std::hypot(r(0, 0), r(1, 0));
  if (r.isIdentity(0)) return j;
  if (cp > 1e-3) {
    // R = Rz(yaw)·Ry(pitch)·Rx(roll): readable, and well conditioned away from pitch = ±90°.
    const double roll = std::atan2(r(2, 1), r(2, 2)), pitch = std::atan2(-r(2, 0), cp),
                 yaw = std::atan2(r(1, 0), r(0, 0));
    j["rpy_deg"] = {out_angle(roll, o), out_angle(pitch, o), out_angle(yaw, o)};
  } else {
    const Eigen::Quaterniond q(r);
    const int d = o.decimals < 0 ? -1 : o.decimals + 6;
    j["quaternion_wxyz"] = {out_number(q.w(), d), out_number(q.x(), d), out_number(q.y(), d), out_number(q.z(), d)};
  }
  return j;
}

namespace {
bool is_scalar_array(const OJson& j) {
  return j.is_array() && std::all_of(j.begin(), j.end(), [](const OJson& e) { return !e.is_structured(); });
}

void print(const OJson& j, int indent, std::string& out) {
  const std::string pad(static_cast<std::size_t>(indent + 2), ' ');
  const std::string close_pad(static_cast<std::size_t>(indent), ' ');
  if (j.is_object()) {
    if (j.empty()) {
      out += "{}";
      return;
    }
    out += "{\n";
    bool first = true;
    for (auto it = j.begin(); it != j.end(); ++it) {
      if (!first) out += ",\n";
      first = false;
      out += pad + OJson(it.key()).dump() + ": ";
      print(it.value(), indent + 2, out);
    }
    out += "\n" + close_pad + "}";
  } else if (j.is_array()) {
    if (is_scalar_array(j)) {
      out += "[";
      for (std::size_t i = 0; i < j.size(); ++i) {
        if (i) out += ", ";
        out += j[i].dump();
      }
      out += "]";
      return;
    }
    out += "[\n";
    for (std::size_t i = 0; i < j.size(); ++i) {
      out += pad;
      print(j[i], indent + 2, out);
      out += i + 1 < j.size() ? ",\n" : "\n";
    }
    out += close_pad + "]";
  } else {
    out += j.dump();
  }
}
}  // namespace

std::string pretty(const OJson& j) {
  std::string out;
  print(j, 0, out);
  out += "\n";
  return out;
}

std::string read_text_file(const std::filesystem::path& file, std::uint64_t max_bytes, std::string_view kind) {
  return read_input_file(file, max_bytes, kind);
}

void write_text_file(const std::filesystem::path& file, const std::string& text) {
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  if (!out) throw Error(file.string() + ": cannot open the file for writing");
  out << text;
  out.flush();
  if (!out) throw Error(file.string() + ": write error");
}

}  // namespace laserseq::io::detail
