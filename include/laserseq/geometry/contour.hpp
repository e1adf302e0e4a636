#pragma once
/// @file
/// A contour: the ordered points of a processing path, each with its kerf frame (docs/design.md, Conventions:
/// z = surface normal out of the material, x = cutting direction, y = z × x), closed or open, with the
/// normalised arc-length parameter σ ∈ [0, 1].

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <numbers>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "laserseq/core/error.hpp"
#include "laserseq/core/types.hpp"
#include "laserseq/geometry/process.hpp"

namespace laserseq::geometry {

/// Whether a contour is closed: detected from its points or forced.
enum class Closure {
  kDetect,  ///< closed when the last point repeats the first (within the tolerance)
  kClosed,  ///< closed; a repeated last point is dropped, otherwise the last point joins the first
  kOpen,    ///< open, even if it ends where it starts
};

/// The direction in which a contour is processed, relative to the order of its points.
enum class Direction {
  kForward,  ///< first point to last
  kReverse,  ///< last point to first
};

/// Bad contour geometry: a laserseq::Error that also says which point (and whether its normal) is at fault,
/// so that a file reader can name the JSON path.
class ContourError : public Error {
 public:
  /// `point` is the index in the points as given (npos when the error is not about one point).
  ContourError(const std::string& message, std::string reason, std::size_t point, bool normal)
      : Error(message), reason_(std::move(reason)), point_(point), normal_(normal) {}
  /// The message without the contour and point prefix.
  [[nodiscard]] const std::string& reason() const noexcept { return reason_; }
  /// The index of the offending point as given, or npos.
  [[nodiscard]] std::size_t point() const noexcept { return point_; }
  /// True when the point's normal is at fault rather than its position.
  [[nodiscard]] bool about_normal() const noexcept { return normal_; }
  /// "No point" for point().
  static constexpr std::size_t npos = static_cast<std::size_t>(-1);

 private:
  std::string reason_;
  std::size_t point_;
  bool normal_;
};

/// One contour with its kerf frames and process data.
///
/// A closed contour stores each point once (no repeated closing point); its closing segment runs from the
/// last point back to the first, and σ ∈ [0, 1) with σ = 1 the start again. An open contour has σ = 0 at
/// its first point and σ = 1 at its last. The cutting direction at a point is the bisector of the incoming
/// and outgoing segments (the one segment at the ends of an open contour), made perpendicular to the normal.
///
/// Immutable value type: the operations return new contours. Safe to share between threads.
///
/// Example:
/// @code
/// using namespace laserseq;
/// geometry::Contour c("hole", {Vec3(0, 0, 0), Vec3(0.1, 0, 0), Vec3(0.1, 0.05, 0)}, {Vec3::UnitZ()},
///                     geometry::Closure::kClosed);
/// geometry::Contour fine = c.resampled(0.001).rotated_start(0.25);
/// Pose kerf = fine.frame(0);   // origin at the new start, x along the cut, z the normal
/// @endcode
class Contour {
 public:
  /// Distances at or below which two points are the same point, m.
  static constexpr double kDefaultTolerance = 1e-6;
  /// Turning angle above which a point is a corner that resampling keeps, rad.
  static constexpr double kDefaultCornerAngle = 15.0 * std::numbers::pi / 180.0;

  /// A contour from its points and normals (one per point, or a single one for a planar contour; normals
  /// need not be unit length). Throws laserseq::Error naming the contour id and the point index for fewer
  /// than 2 points (3 distinct ones when closed), repeated consecutive points, NaN or infinite coordinates,
  /// a normal of zero length or parallel to the cutting direction, or invalid process data.
  Contour(std::string id, std::vector<Vec3> points, std::vector<Vec3> normals, Closure closure = Closure::kDetect,
          ProcessData process = {}, double tolerance = kDefaultTolerance)
      : id_(std::move(id)), process_(process), tolerance_(tolerance) {
    init(std::move(points), std::move(normals), closure, true);
  }

  /// The contour's name, unique within a workpiece.
  [[nodiscard]] const std::string& id() const noexcept { return id_; }
  /// True for a closed contour.
  [[nodiscard]] bool closed() const noexcept { return closed_; }
  /// The number of distinct points.
  [[nodiscard]] std::size_t size() const noexcept { return points_.size(); }
  /// The number of segments (size() for a closed contour, size() − 1 for an open one).
  [[nodiscard]] std::size_t segment_count() const noexcept { return closed_ ? points_.size() : points_.size() - 1; }
  /// The points, m.
  [[nodiscard]] const std::vector<Vec3>& points() const noexcept { return points_; }
  /// The unit surface normals, one per point.
  [[nodiscard]] const std::vector<Vec3>& normals() const noexcept { return normals_; }
  /// Point i.
  [[nodiscard]] const Vec3& point(std::size_t i) const { return points_.at(i); }
  /// Unit normal at point i (kerf z).
  [[nodiscard]] const Vec3& normal(std::size_t i) const { return normals_.at(i); }
  /// Unit cutting direction at point i (kerf x).
  [[nodiscard]] const Vec3& direction(std::size_t i) const { return directions_.at(i); }
  /// The kerf frame at point i.
  [[nodiscard]] Pose frame(std::size_t i) const { return make_frame(points_.at(i), directions_[i], normals_[i]); }
  /// σ of point i.
  [[nodiscard]] double sigma(std::size_t i) const { return arc_.at(i) / length_; }
  /// Arc length from the first point to point i, m.
  [[nodiscard]] double arc_length(std::size_t i) const { return arc_.at(i); }
  /// Length of the path, the closing segment included, m.
  [[nodiscard]] double length() const noexcept { return length_; }
  /// The process data.
  [[nodiscard]] const ProcessData& process() const noexcept { return process_; }
  /// The tolerance for equal points, m.
  [[nodiscard]] double tolerance() const noexcept { return tolerance_; }

  /// The same contour with other process data (validated).
  [[nodiscard]] Contour with_process(const ProcessData& p) const {
    Contour c = *this;
    p.validate("contour \"" + id_ + "\": process");
    c.process_ = p;
    return c;
  }
  /// The same contour under another id.
  [[nodiscard]] Contour with_id(std::string id) const {
    Contour c = *this;
    c.id_ = std::move(id);
    return c;
  }

  /// The position at σ (wrapped into [0, 1) for a closed contour, clamped for an open one).
  [[nodiscard]] Vec3 point_at(double sigma) const {
    const Location l = locate(sigma);
    return (1 - l.t) * points_[l.segment] + l.t * points_[next(l.segment)];
  }
  /// The kerf frame at σ: a point's own frame at a point, the segment's direction between points.
  [[nodiscard]] Pose frame_at(double sigma) const {
    const Location l = locate(sigma);
    const std::size_t j = next(l.segment);
    if (l.t <= 1e-12) return frame(l.segment);
    if (l.t >= 1 - 1e-12) return frame(j);
    const Vec3 n = ((1 - l.t) * normals_[l.segment] + l.t * normals_[j]).normalized();
    return segment_frame((1 - l.t) * points_[l.segment] + l.t * points_[j], l.segment, n);
  }
  /// The kerf frame at point i as the path on one side of it sees it — the limit of frame_at approaching i
  /// along the segment leaving it (`ahead`) or along the one arriving at it: i's normal, that segment's
  /// direction. At a corner frame(i) has the bisector instead. At an open contour's first (last) point the
  /// segment leaving (arriving at) it is used either way.
  [[nodiscard]] Pose side_frame(std::size_t i, bool ahead) const {
    const std::size_t n = points_.size();
    std::size_t seg = ahead ? i : (i == 0 ? n - 1 : i - 1);
    if (!closed_) seg = ahead ? std::min(i, n - 2) : (i == 0 ? 0 : i - 1);
    return segment_frame(points_.at(i), seg, normals_[i]);
  }

  /// The σ values of n evenly spaced samples: k/n on a closed contour, k/(n−1) on an open one (n >= 1).
  [[nodiscard]] std::vector<double> sample_sigmas(std::size_t n) const {
    if (n == 0) throw Error("contour \"" + id_ + "\": sample count must be at least 1");
    std::vector<double> s(n, 0.0);
    const double d = closed_ ? static_cast<double>(n) : static_cast<double>(n > 1 ? n - 1 : 1);
    for (std::size_t k = 0; k < n; ++k) s[k] = static_cast<double>(k) / d;
    return s;
  }
  /// The kerf frames of n evenly spaced samples (see sample_sigmas).
  [[nodiscard]] std::vector<Pose> sample(std::size_t n) const {
    std::vector<Pose> out;
    out.reserve(n);
    for (double s : sample_sigmas(n)) out.push_back(frame_at(s));
    return out;
  }

  /// The contour resampled so that consecutive points are at most `spacing` apart along the path, evenly
  /// between corners. Corners (points turning by more than `corner_angle`), the ends of an open contour and
  /// the start of a closed one are kept exactly; normals are interpolated.
  [[nodiscard]] Contour resampled(double spacing = 1e-3, double corner_angle = kDefaultCornerAngle) const {
    if (!(spacing > 0) || !std::isfinite(spacing))
      throw Error("contour \"" + id_ + "\": resampling spacing must be positive and finite");
    const std::size_t n = points_.size();
    std::vector<std::size_t> keep{0};
    for (std::size_t i = 1; i < n; ++i) {
      if (closed_ || i + 1 < n) {
        if (turning_angle(i) > corner_angle) keep.push_back(i);
      }
    }
    if (!closed_ && keep.back() != n - 1) keep.push_back(n - 1);
    if (closed_) keep.push_back(n);  // back to the start, index n meaning point 0 at arc length `length_`
    std::vector<Vec3> p, nn;
    for (std::size_t k = 0; k + 1 < keep.size(); ++k) {
      const double a0 = arc_[keep[k]];
      const double a1 = keep[k + 1] == n ? length_ : arc_[keep[k + 1]];
      const auto m = static_cast<std::size_t>(std::max(1.0, std::ceil((a1 - a0) / spacing - 1e-9)));
      std::size_t seg = keep[k];
      for (std::size_t q = 0; q < m; ++q) {
        if (q == 0) {
          p.push_back(points_[seg]);
          nn.push_back(normals_[seg]);
          continue;
        }
        const double a = a0 + (a1 - a0) * static_cast<double>(q) / static_cast<double>(m);
        while (seg_end_arc(seg) < a) ++seg;
        const double t = (a - arc_[seg]) / (seg_end_arc(seg) - arc_[seg]);
        const std::size_t j = next(seg);
        p.push_back((1 - t) * points_[seg] + t * points_[j]);
        nn.push_back(((1 - t) * normals_[seg] + t * normals_[j]).normalized());
      }
    }
    if (!closed_) {
      p.push_back(points_.back());
      nn.push_back(normals_.back());
    }
    return rebuilt(std::move(p), std::move(nn));
  }

  /// The contour processed the other way: an open one from its last point, a closed one from the same
  /// start point in the opposite sense. reversed().reversed() gives back the same contour.
  [[nodiscard]] Contour reversed() const {
    std::vector<Vec3> p(points_.rbegin(), points_.rend()), nn(normals_.rbegin(), normals_.rend());
    if (closed_) {  // keep the start: [p0, p_{n-1}, ..., p1]
      std::rotate(p.rbegin(), p.rbegin() + 1, p.rend());
      std::rotate(nn.rbegin(), nn.rbegin() + 1, nn.rend());
    }
    return rebuilt(std::move(p), std::move(nn));
  }

  /// A closed contour whose start is moved to σ (wrapped into [0, 1)); a point is inserted there unless one
  /// is already within the tolerance. The old point of parameter s gets parameter (s − σ) mod 1.
  /// Throws laserseq::Error for an open contour (it can only be processed from either end: see reversed).
  [[nodiscard]] Contour rotated_start(double sigma) const {
    if (!closed_) throw Error("contour \"" + id_ + "\": only a closed contour can start anywhere");
    const Location l = locate(sigma);
    const std::size_t n = points_.size();
    std::vector<Vec3> p, nn;
    p.reserve(n + 1);
    nn.reserve(n + 1);
    std::size_t first = 0;
    const Vec3 at = (1 - l.t) * points_[l.segment] + l.t * points_[next(l.segment)];
    if ((at - points_[l.segment]).norm() <= tolerance_) {
      first = l.segment;
    } else if ((at - points_[next(l.segment)]).norm() <= tolerance_) {
      first = next(l.segment);
    } else {
      p.push_back(at);
      nn.push_back(((1 - l.t) * normals_[l.segment] + l.t * normals_[next(l.segment)]).normalized());
      first = next(l.segment);
    }
    for (std::size_t k = 0; k < n; ++k) {
      p.push_back(points_[(first + k) % n]);
      nn.push_back(normals_[(first + k) % n]);
    }
    return rebuilt(std::move(p), std::move(nn));
  }

  /// The open contour along this closed one from σ = `from` to σ = `to` in its sense (both wrapped into
  /// [0, 1); the piece may pass σ = 0), a point inserted at each end unless one is already within the
  /// tolerance (then the piece ends there, as rotated_start starts there); the same id and process. The pieces between consecutive points of a list, the last back to
  /// the first, make up the whole contour. Throws laserseq::Error for an open contour, for a σ that is not
  /// finite, and when the piece would be shorter than the tolerance or the whole contour less than it.
  [[nodiscard]] Contour piece(double from, double to) const {
    if (!closed_) throw Error("contour \"" + id_ + "\": only a closed contour has pieces between two points");
    if (!std::isfinite(from) || !std::isfinite(to)) throw Error("contour \"" + id_ + "\": σ is not finite");
    // Where rotated_start(from) really starts: a point within the tolerance of σ = from is taken for it.
    double start = from;
    {
      const Location l = locate(from);
      const std::size_t j = next(l.segment);
      const Vec3 at = (1 - l.t) * points_[l.segment] + l.t * points_[j];
      if ((at - points_[l.segment]).norm() <= tolerance_)
        start = arc_[l.segment] / length_;
      else if ((at - points_[j]).norm() <= tolerance_)
        start = seg_end_arc(l.segment) / length_;
    }
    double rel = (to - start) - std::floor(to - start);
    if (rel >= 1.0) rel = 0.0;
    const Contour r = rotated_start(from);
    const double a = rel * r.length_;
    if (a <= tolerance_ || r.length_ - a <= tolerance_)
      throw Error("contour \"" + id_ + "\": a piece from σ " + std::to_string(from) + " to σ " + std::to_string(to) +
                  " would be shorter than the tolerance, or all of the contour but that");
    std::vector<Vec3> p, nn;
    std::size_t i = 0;
    for (; i < r.points_.size() && r.arc_[i] < a - tolerance_; ++i) {
      p.push_back(r.points_[i]);
      nn.push_back(r.normals_[i]);
    }
    if (i < r.points_.size() && std::abs(r.arc_[i] - a) <= tolerance_) {
      p.push_back(r.points_[i]);
      nn.push_back(r.normals_[i]);
    } else {
      const Location l = r.locate(rel);
      const std::size_t j = r.next(l.segment);
      p.push_back((1 - l.t) * r.points_[l.segment] + l.t * r.points_[j]);
      nn.push_back(((1 - l.t) * r.normals_[l.segment] + l.t * r.normals_[j]).normalized());
    }
    return Contour(Trusted{}, id_, std::move(p), std::move(nn), Closure::kOpen, process_, tolerance_);
  }

  /// The contour moved along its normals by `standoff` (m; > 0 away from the material), e.g. where the
  /// scanner head would be for perpendicular incidence.
  [[nodiscard]] Contour projected(double standoff) const {
    std::vector<Vec3> p(points_);
    for (std::size_t i = 0; i < p.size(); ++i) p[i] += standoff * normals_[i];
    return rebuilt(std::move(p), std::vector<Vec3>(normals_));
  }

  /// The contour in another frame: points and normals mapped by `a_T_this` (a rigid transform).
  [[nodiscard]] Contour transformed(const Pose& a_T_this) const {
    std::vector<Vec3> p(points_), nn(normals_);
    for (std::size_t i = 0; i < p.size(); ++i) {
      p[i] = a_T_this * points_[i];
      nn[i] = a_T_this.linear() * normals_[i];
    }
    return rebuilt(std::move(p), std::move(nn));
  }

  /// The axis-aligned bounding box of the points.
  [[nodiscard]] Eigen::AlignedBox3d bounding_box() const {
    Eigen::AlignedBox3d b;
    for (const auto& p : points_) b.extend(p);
    return b;
  }

 private:
  struct Trusted {};
  // A contour from the unit normals of an operation on this one.
  Contour(Trusted, std::string id, std::vector<Vec3> points, std::vector<Vec3> normals, Closure closure,
          ProcessData process, double tolerance)
      : id_(std::move(id)), process_(process), tolerance_(tolerance) {
    init(std::move(points), std::move(normals), closure, false);
  }

  void init(std::vector<Vec3> points, std::vector<Vec3> normals, Closure closure, bool normalize) {
    if (!(tolerance_ >= 0) || !std::isfinite(tolerance_)) fail("tolerance must be finite and >= 0");
    const std::size_t n = points.size();
    if (n < 2) fail("needs at least 2 points, has " + std::to_string(n));
    if (normals.size() != 1 && normals.size() != n)
      fail("needs one normal per point or a single one, has " + std::to_string(normals.size()) + " for " +
           std::to_string(n) + " points");
    for (std::size_t i = 0; i < n; ++i) {
      if (!points[i].allFinite()) fail_point(i, "coordinates are not finite", points[i]);
      if (normals.size() == n || i == 0) {
        const Vec3& nv = normals[i];
        if (!nv.allFinite()) fail_point(i, "normal is not finite", nv, true);
        if (!(nv.norm() > 1e-12)) fail_point(i, "normal has zero length", nv, true);
      }
      if (i > 0 && (points[i] - points[i - 1]).norm() <= tolerance_)
        fail_point(i, "repeats point " + std::to_string(i - 1), points[i]);
    }
    const bool ends_meet = (points.front() - points.back()).norm() <= tolerance_;
    closed_ = closure == Closure::kClosed || (closure == Closure::kDetect && ends_meet && n >= 3);
    if (closed_ && ends_meet) {
      points.pop_back();
      if (normals.size() == n) normals.pop_back();
    }
    if (closed_ && points.size() < 3) fail("a closed contour needs at least 3 distinct points");
    if (normals.size() == 1) normals.assign(points.size(), normals.front());
    points_ = std::move(points);
    normals_ = std::move(normals);
    // Normals derived from a contour's own are unit already: normalising again would move them by an ulp,
    // and reversed().reversed() would not give back the same contour.
    if (normalize)
      for (auto& nv : normals_) nv.normalize();
    process_.validate("contour \"" + id_ + "\": process");
    build();
  }

  struct Location {
    std::size_t segment;  // the segment's first point
    double t;             // position along it, [0, 1]
  };

  [[noreturn]] void fail(const std::string& what) const {
    throw ContourError("contour \"" + id_ + "\": " + what, what, ContourError::npos, false);
  }
  [[noreturn]] void fail_point(std::size_t i, const std::string& what, const Vec3& v, bool normal = false) const {
    std::ostringstream r;
    r << what << " (" << v.x() << ", " << v.y() << ", " << v.z() << ")";
    std::ostringstream s;
    s << "contour \"" << id_ << "\": point " << i << ": " << r.str();
    throw ContourError(s.str(), r.str(), i, normal);
  }

  [[nodiscard]] std::size_t next(std::size_t i) const noexcept { return i + 1 == points_.size() ? 0 : i + 1; }
  [[nodiscard]] double seg_end_arc(std::size_t seg) const noexcept {
    return seg + 1 == points_.size() ? length_ : arc_[seg + 1];
  }
  [[nodiscard]] Vec3 segment_direction(std::size_t seg) const {
    return (points_[next(seg)] - points_[seg]).normalized();
  }
  // Angle between incoming and outgoing segments at point i (0 at the ends of an open contour).
  [[nodiscard]] double turning_angle(std::size_t i) const {
    const std::size_t n = points_.size();
    if (!closed_ && (i == 0 || i + 1 == n)) return 0.0;
    const Vec3 din = segment_direction(i == 0 ? n - 1 : i - 1), dout = segment_direction(i);
    return std::atan2(din.cross(dout).norm(), din.dot(dout));
  }

  [[nodiscard]] Contour rebuilt(std::vector<Vec3> p, std::vector<Vec3> nn) const {
    return Contour(Trusted{}, id_, std::move(p), std::move(nn), closed_ ? Closure::kClosed : Closure::kOpen, process_,
                   tolerance_);
  }

  // A frame at `origin` with normal n and segment seg's direction made perpendicular to n, so that it is a
  // rotation where the normals of the segment's points differ.
  [[nodiscard]] Pose segment_frame(const Vec3& origin, std::size_t seg, const Vec3& n) const {
    const Vec3 d = segment_direction(seg);
    return make_frame(origin, (d - d.dot(n) * n).normalized(), n);
  }

  static Pose make_frame(const Vec3& origin, const Vec3& x, const Vec3& z) {
    Pose f = Pose::Identity();
    f.linear().col(0) = x;
    f.linear().col(1) = z.cross(x);
    f.linear().col(2) = z;
    f.translation() = origin;
    return f;
  }

  // Locates σ: wrapped for a closed contour, clamped for an open one.
  [[nodiscard]] Location locate(double sigma) const {
    if (!std::isfinite(sigma)) throw Error("contour \"" + id_ + "\": σ is not finite");
    if (closed_) {
      sigma -= std::floor(sigma);
      if (sigma >= 1.0) sigma = 0.0;
    } else {
      sigma = std::clamp(sigma, 0.0, 1.0);
    }
    const double a = sigma * length_;
    // The last segment whose start is at or before a.
    auto it = std::upper_bound(arc_.begin(), arc_.end(), a);
    std::size_t seg = static_cast<std::size_t>(it - arc_.begin()) - 1;
    if (seg >= segment_count()) seg = segment_count() - 1;
    const double len = seg_end_arc(seg) - arc_[seg];
    return {seg, std::clamp((a - arc_[seg]) / len, 0.0, 1.0)};
  }

  void build() {
    const std::size_t n = points_.size();
    arc_.assign(n, 0.0);
    for (std::size_t i = 1; i < n; ++i) arc_[i] = arc_[i - 1] + (points_[i] - points_[i - 1]).norm();
    length_ = arc_[n - 1] + (closed_ ? (points_[0] - points_[n - 1]).norm() : 0.0);
    directions_.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      Vec3 t;
      if (!closed_ && i == 0) {
        t = segment_direction(0);
      } else if (!closed_ && i + 1 == n) {
        t = segment_direction(n - 2);
      } else {
        const Vec3 din = segment_direction(i == 0 ? n - 1 : i - 1), dout = segment_direction(i);
        t = din + dout;
        if (t.norm() < 1e-9) t = dout;  // the path turns back on itself: cut along the outgoing segment
      }
      const Vec3& z = normals_[i];
      Vec3 x = t - t.dot(z) * z;
      if (x.norm() < 1e-6) fail_point(i, "normal is parallel to the cutting direction", z, true);
      directions_[i] = x.normalized();
    }
  }

  std::string id_;
  std::vector<Vec3> points_, normals_, directions_;
  std::vector<double> arc_;
  double length_ = 0;
  bool closed_ = false;
  ProcessData process_;
  double tolerance_ = kDefaultTolerance;
};

/// The σ of each point of a contour, in order.
inline std::vector<double> sigmas(const Contour& c) {
  std::vector<double> s(c.size());
  for (std::size_t i = 0; i < c.size(); ++i) s[i] = c.sigma(i);
  return s;
}

}  // namespace laserseq::geometry
