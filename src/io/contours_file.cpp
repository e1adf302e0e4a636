// Contour files: reading with JSON paths in every message, writing in a compact, diff-friendly layout.
#include "laserseq/io/contours_file.hpp"

#include <cmath>
#include <map>
#include <sstream>
#include <utility>

#include "json_util.hpp"
#include "laserseq/core/error.hpp"
#include "process_json.hpp"

namespace laserseq::io {

using detail::Context;
using detail::Json;
using detail::Node;
using detail::OJson;

namespace {

geometry::Contour read_contour(const Node& n, const geometry::ProcessData& defaults) {
  n.expect_fields({"id", "closed", "points", "normals", "normal", "process"});
  const Node id_node = n.at("id");
  const std::string id = id_node.string();
  if (id.empty()) id_node.fail("must not be empty");
  geometry::Closure closure = geometry::Closure::kDetect;
  if (const auto c = n.find("closed")) closure = c->boolean() ? geometry::Closure::kClosed : geometry::Closure::kOpen;
  const Node pts = n.at("points");
  std::vector<Vec3> points(pts.size());
  for (std::size_t i = 0; i < points.size(); ++i) points[i] = pts[i].position();
  const auto normals_node = n.find("normals");
  const auto normal_node = n.find("normal");
  if (normals_node && normal_node) normal_node->fail("give either \"normal\" or \"normals\", not both");
  if (!normals_node && !normal_node)
    n.fail("missing required field: \"normal\" (one for a planar contour) or \"normals\" (one per point)");
  std::vector<Vec3> normals;
  if (normal_node) {
    normals.push_back(normal_node->direction());
  } else {
    if (normals_node->size() != points.size())
      normals_node->fail("expected one normal per point (" + std::to_string(points.size()) + "), got " +
                         std::to_string(normals_node->size()));
    normals.resize(points.size());
    for (std::size_t i = 0; i < normals.size(); ++i) normals[i] = (*normals_node)[i].direction();
  }
  geometry::ProcessData process = defaults;
  if (const auto p = n.find("process")) process = detail::read_process(*p, defaults);
  try {
    return geometry::Contour(id, std::move(points), std::move(normals), closure, process);
  } catch (const geometry::ContourError& e) {
    if (e.point() == geometry::ContourError::npos) pts.fail("contour \"" + id + "\": " + e.reason());
    const Node at = e.about_normal() ? (normal_node ? *normal_node : (*normals_node)[e.point()]) : pts[e.point()];
    at.fail("contour \"" + id + "\": point " + std::to_string(e.point()) + ": " + e.reason());
  }
}

std::vector<geometry::Contour> parse_contours_text(std::string_view text, std::string_view source,
                                                   Warnings* warnings) {
  Context ctx{std::string(source), warnings, 1.0};
  const Json doc = detail::parse_document(text, ctx);
  const Node root(doc, "", ctx);
  detail::check_header(root, "laserseq/contours");
  root.expect_fields({"format", "version", "unit", "name", "process", "contours"});
  detail::read_unit(root);
  if (const auto name = root.find("name")) (void)name->string();
  geometry::ProcessData defaults;
  if (const auto p = root.find("process")) defaults = detail::read_process(*p, defaults);
  const Node list = root.at("contours");
  std::vector<geometry::Contour> out;
  out.reserve(list.size());
  std::map<std::string, std::size_t> seen;
  for (std::size_t i = 0; i < list.size(); ++i) {
    out.push_back(read_contour(list[i], defaults));
    const auto [it, fresh] = seen.emplace(out.back().id(), i);
    if (!fresh)
      list[i].at("id").fail("\"" + out.back().id() + "\" is already the id of contours[" + std::to_string(it->second) +
                            "]");
  }
  return out;
}
}  // namespace

std::vector<geometry::Contour> parse_contours(std::string_view text, std::string_view source, Warnings* warnings) {
  return detail::guard_json(source, [&] { return parse_contours_text(text, source, warnings); });
}

std::vector<geometry::Contour> read_contours(const std::filesystem::path& file, Warnings* warnings,
                                             const ReadLimits& limits) {
  return parse_contours(detail::read_text_file(file, limits.contours, "contour"), file.string(), warnings);
}

std::string format_contours(const std::vector<geometry::Contour>& contours, const WriteOptions& o) {
  std::map<std::string, std::size_t> seen;
  for (std::size_t i = 0; i < contours.size(); ++i) {
    const auto [it, fresh] = seen.emplace(contours[i].id(), i);
    if (!fresh)
      throw Error("format_contours: contours " + std::to_string(it->second) + " and " + std::to_string(i) +
                  " have the same id \"" + contours[i].id() + "\"");
  }
  OJson j = OJson::object();
  j["format"] = "laserseq/contours";
  j["version"] = 1;
  j["unit"] = unit_name(o.unit);
  // Shared process data once at the top, so that a file of one process reads as such.
  bool shared = !contours.empty();
  for (const auto& c : contours) shared = shared && detail::same_process(c.process(), contours.front().process());
  const geometry::ProcessData defaults = shared ? contours.front().process() : geometry::ProcessData{};
  if (shared) j["process"] = detail::process_json(defaults, o);
  OJson list = OJson::array();
  for (const auto& c : contours) {
    OJson e = OJson::object();
    e["id"] = c.id();
    e["closed"] = c.closed();
    OJson pts = OJson::array();
    for (const auto& p : c.points())
      pts.push_back({detail::out_length(p.x(), o), detail::out_length(p.y(), o), detail::out_length(p.z(), o)});
    e["points"] = std::move(pts);
    const int nd = o.decimals < 0 ? -1 : o.decimals + 6;  // normals are unitless
    auto normal_json = [&](const Vec3& v) {
      return OJson{detail::out_number(v.x(), nd), detail::out_number(v.y(), nd), detail::out_number(v.z(), nd)};
    };
    bool planar = true;
    for (const auto& nv : c.normals()) planar = planar && nv == c.normals().front();
    if (planar) {
      e["normal"] = normal_json(c.normals().front());
    } else {
      OJson ns = OJson::array();
      for (const auto& nv : c.normals()) ns.push_back(normal_json(nv));
      e["normals"] = std::move(ns);
    }
    if (!shared) e["process"] = detail::process_json(c.process(), o);
    list.push_back(std::move(e));
  }
  j["contours"] = std::move(list);
  return detail::pretty(j);
}

void write_contours(const std::filesystem::path& file, const std::vector<geometry::Contour>& contours,
                    const WriteOptions& options) {
  detail::write_text_file(file, format_contours(contours, options));
}

void check_point_spacing(const std::vector<geometry::Contour>& contours, double resolution, const std::string& source,
                         std::string_view option) {
  constexpr double kFactor = 100.0;
  for (const auto& c : contours) {
    if (c.segment_count() < 100) continue;
    const double spacing = c.length() / static_cast<double>(c.segment_count());
    if (spacing < resolution / kFactor)
      throw Error(source + ": contour \"" + c.id() + "\": its " + std::to_string(c.size()) + " points are " +
                  std::to_string(spacing * 1e6) + " µm apart on average, more than " +
                  std::to_string(static_cast<int>(kFactor)) + "× closer than the trajectory resolution (" +
                  std::to_string(resolution * 1e3) + " mm" + (option.empty() ? "" : ", " + std::string(option)) +
                  "): resample it to fewer points");
  }
}

}  // namespace laserseq::io
