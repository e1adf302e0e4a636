// Private: process data in files (contour files, and the defaults at their top).
#pragma once

#include <array>
#include <cmath>
#include <numbers>
#include <sstream>
#include <string>

#include "json_util.hpp"
#include "laserseq/geometry/process.hpp"

namespace laserseq::io::detail {

// Reads a "process" object over `base`: fields that are absent keep base's values.
inline geometry::ProcessData read_process(const Node& n, geometry::ProcessData base) {
  n.expect_fields(
      {"speed", "max_travel_deg", "max_work_deg", "travel_deg", "work_deg", "max_incidence_deg", "rotation_deg"});
  auto range = [](const Node& r, double& lo, double& hi) {
    r.expect_size(2);
    const double max_deg = kMaxJointTurns * 360.0;
    const std::string what = "an angle here must lie within ±" + std::to_string(static_cast<int>(max_deg)) + "°";
    const std::array<double, 2> v{r[0].within(-max_deg, max_deg, what) * std::numbers::pi / 180.0,
                                  r[1].within(-max_deg, max_deg, what) * std::numbers::pi / 180.0};
    if (v[0] > v[1]) {
      std::ostringstream s;
      s << "lower limit " << r[0].number() << "° exceeds upper limit " << r[1].number() << "°";
      r.fail(s.str());
    }
    lo = v[0];
    hi = v[1];
  };
  auto symmetric = [](const Node& m, double& lo, double& hi) {
    const double a = m.angle();
    if (a < 0) m.fail("must be >= 0 (value " + describe(m.json()) + ")");
    lo = -a;
    hi = a;
  };
  if (const auto s = n.find("speed")) {
    base.speed = s->length();
    if (!(base.speed > 0)) s->fail("speed must be positive (value " + describe(s->json()) + ")");
    if (!(base.speed <= kMaxLinearSpeed))
      s->fail("speed must be at most " + std::to_string(static_cast<int>(kMaxLinearSpeed)) + " m/s (value " +
              describe(s->json()) + ")");
  }
  const auto cone = n.find("max_incidence_deg");
  const bool box = n.has("max_travel_deg") || n.has("max_work_deg") || n.has("travel_deg") || n.has("work_deg");
  if (cone && box) cone->fail("give either a cone (max_incidence_deg) or travel and work limits, not both");
  if (cone) {
    base.incidence.shape = geometry::IncidenceLimits::Shape::kCone;
    base.incidence.cone = cone->angle();
    if (!(base.incidence.cone >= 0 && base.incidence.cone < std::numbers::pi / 2))
      cone->fail("must lie in [0, 90) degrees (value " + describe(cone->json()) + ")");
  }
  if (box) base.incidence.shape = geometry::IncidenceLimits::Shape::kTravelWork;
  const auto mt = n.find("max_travel_deg"), t = n.find("travel_deg");
  if (mt && t) t->fail("give either max_travel_deg or travel_deg, not both");
  if (mt) symmetric(*mt, base.incidence.travel_min, base.incidence.travel_max);
  if (t) range(*t, base.incidence.travel_min, base.incidence.travel_max);
  const auto mw = n.find("max_work_deg"), w = n.find("work_deg");
  if (mw && w) w->fail("give either max_work_deg or work_deg, not both");
  if (mw) symmetric(*mw, base.incidence.work_min, base.incidence.work_max);
  if (w) range(*w, base.incidence.work_min, base.incidence.work_max);
  if (const auto r = n.find("rotation_deg")) range(*r, base.rotation_min, base.rotation_max);
  base.validate(n.context().source + ": " + n.path());
  return base;
}

inline bool same_process(const geometry::ProcessData& a, const geometry::ProcessData& b) {
  const auto& x = a.incidence;
  const auto& y = b.incidence;
  const bool inc = x.shape == y.shape && (x.shape == geometry::IncidenceLimits::Shape::kCone
                                              ? x.cone == y.cone
                                              : x.travel_min == y.travel_min && x.travel_max == y.travel_max &&
                                                    x.work_min == y.work_min && x.work_max == y.work_max);
  return inc && a.speed == b.speed && a.rotation_min == b.rotation_min && a.rotation_max == b.rotation_max;
}

inline OJson process_json(const geometry::ProcessData& p, const WriteOptions& o) {
  OJson j = OJson::object();
  j["speed"] = out_length(p.speed, o);
  const auto& i = p.incidence;
  if (i.shape == geometry::IncidenceLimits::Shape::kCone) {
    j["max_incidence_deg"] = out_angle(i.cone, o);
  } else {
    if (i.travel_min == -i.travel_max)
      j["max_travel_deg"] = out_angle(i.travel_max, o);
    else
      j["travel_deg"] = {out_angle(i.travel_min, o), out_angle(i.travel_max, o)};
    if (i.work_min == -i.work_max)
      j["max_work_deg"] = out_angle(i.work_max, o);
    else
      j["work_deg"] = {out_angle(i.work_min, o), out_angle(i.work_max, o)};
  }
  if (p.rotation_min != -std::numbers::pi || p.rotation_max != std::numbers::pi)
    j["rotation_deg"] = {out_angle(p.rotation_min, o), out_angle(p.rotation_max, o)};
  return j;
}

}  // namespace laserseq::io::detail
