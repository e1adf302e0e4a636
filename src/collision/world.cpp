// The collision world on FCL. Objects are split into the moving ones (robot links, head), placed per query
// in the workspace, and the fixed ones (environment), placed once. Every checked pair goes through a
// bounding-sphere and an OBB test before FCL sees it.
#include "laserseq/collision/world.hpp"

#include <algorithm>
#include <cmath>
#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/math/bv/OBBRSS.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/distance.h>
#include <limits>
#include <map>
#include <numeric>
#include <sstream>
#include <utility>

#include "laserseq/core/error.hpp"
#include "laserseq/core/random.hpp"

namespace laserseq::collision {

namespace {

using Bvh = fcl::BVHModel<fcl::OBBRSSd>;

enum class Kind : std::uint8_t { kMesh, kBox, kSphere, kCylinder, kCapsule };

// An oriented box in the world: centre, axes (columns), half sides, and the radius of its bounding sphere.
struct Obb {
  Vec3 c = Vec3::Zero();
  Eigen::Matrix3d r = Eigen::Matrix3d::Identity();
  Vec3 h = Vec3::Zero();
  double radius = 0;
};

struct Object {
  std::string name;
  int body = -1;                 // a body (links, then the head), or -1 for the environment
  Pose local = Pose::Identity();  // body_T_object, or world_T_object for the environment
  Kind kind = Kind::kBox;
  std::shared_ptr<fcl::CollisionGeometryd> geom;  // the FCL geometry (a BVH for a mesh)
  std::shared_ptr<Bvh> surface;                   // a box's 12-triangle surface, for box–mesh pairs
  const Bvh* bvh = nullptr;                       // a mesh's BVH (= geom)
  Vec3 size = Vec3::Zero();                       // box sides
  double radius = 0, length = 0;                  // sphere, cylinder, capsule
  Vec3 centre = Vec3::Zero(), half = Vec3::Zero();  // bounding box in the object frame
  std::vector<Vec3> probes;                       // a mesh: one vertex per connected component

  // True when p (object frame) lies in the solid primitive.
  [[nodiscard]] bool contains(const Vec3& p) const noexcept {
    switch (kind) {
      case Kind::kBox:
        return (p.cwiseAbs() - 0.5 * size).maxCoeff() <= 0;
      case Kind::kSphere:
        return p.squaredNorm() <= radius * radius;
      case Kind::kCylinder:
        return std::abs(p.z()) <= 0.5 * length && p.x() * p.x() + p.y() * p.y() <= radius * radius;
      case Kind::kCapsule: {
        const double z = std::clamp(p.z(), -0.5 * length, 0.5 * length);
        return (p - Vec3(0, 0, z)).squaredNorm() <= radius * radius;
      }
      case Kind::kMesh:
        return false;
    }
    return false;
  }
};

Obb place(const Object& o, const Pose& p) noexcept {
  Obb b;
  b.c = p * o.centre;
  b.r = p.linear();
  b.h = o.half;
  b.radius = o.half.norm();
  return b;
}

// Separating-axis test of two oriented boxes (the 15 axes of Gottschalk et al.), after a sphere test.
bool overlap(const Obb& a, const Obb& b) noexcept {
  const Vec3 d = b.c - a.c;
  const double rs = a.radius + b.radius;
  if (d.squaredNorm() > rs * rs) return false;
  const Eigen::Matrix3d r = a.r.transpose() * b.r;
  const Vec3 t = a.r.transpose() * d;
  Eigen::Matrix3d ar = r.cwiseAbs();
  ar.array() += 1e-12;
  for (int i = 0; i < 3; ++i)
    if (std::abs(t[i]) > a.h[i] + b.h.dot(ar.row(i))) return false;
  for (int j = 0; j < 3; ++j)
    if (std::abs(t.dot(r.col(j))) > a.h.dot(ar.col(j)) + b.h[j]) return false;
  for (int i = 0; i < 3; ++i) {
    const int i1 = (i + 1) % 3, i2 = (i + 2) % 3;
    for (int j = 0; j < 3; ++j) {
      const int j1 = (j + 1) % 3, j2 = (j + 2) % 3;
      const double ra = a.h[i1] * ar(i2, j) + a.h[i2] * ar(i1, j);
      const double rb = b.h[j1] * ar(i, j2) + b.h[j2] * ar(i, j1);
      if (std::abs(t[i2] * r(i1, j) - t[i1] * r(i2, j)) > ra + rb) return false;
    }
  }
  return true;
}

// Does the segment a + s·(b − a), s ∈ [0, 1], meet the box |x_i| ≤ h_i (box frame)?
bool segment_hits_box(const Vec3& a, const Vec3& b, const Vec3& h) noexcept {
  const Vec3 d = b - a;
  double t0 = 0, t1 = 1;
  for (int i = 0; i < 3; ++i) {
    if (std::abs(d[i]) < 1e-300) {
      if (std::abs(a[i]) > h[i]) return false;
      continue;
    }
    const double inv = 1.0 / d[i];
    double lo = (-h[i] - a[i]) * inv, hi = (h[i] - a[i]) * inv;
    if (lo > hi) std::swap(lo, hi);
    t0 = std::max(t0, lo);
    t1 = std::min(t1, hi);
    if (t0 > t1) return false;
  }
  return true;
}

// An axis-aligned box in the world.
struct Aabb {
  Vec3 lo = Vec3::Zero(), hi = Vec3::Zero();
};

Aabb bounds(const Obb& b) noexcept {
  const Vec3 e = b.r.cwiseAbs() * b.h;
  return {b.c - e, b.c + e};
}

bool meet(const Aabb& a, const Aabb& b) noexcept {
  return (a.lo.array() <= b.hi.array()).all() && (b.lo.array() <= a.hi.array()).all();
}

// The box grown by far more than the rounding of any slab test against it (1 nm, plus 1e-12 of its
// coordinates): a segment's broad phase against it never drops what an exact test would keep, so that the
// answers are those of the per-object tests alone.
Aabb padded(const Aabb& b) noexcept {
  const double pad = 1e-9 + 1e-12 * std::max(b.lo.cwiseAbs().maxCoeff(), b.hi.cwiseAbs().maxCoeff());
  return {(b.lo.array() - pad).matrix(), (b.hi.array() + pad).matrix()};
}

// A segment from → to, prepared once for slab tests against many axis-aligned boxes: the reciprocal of
// its direction instead of a division per box and axis, and no branch. A direction component below 1e-300
// in magnitude (where segment_hits_box takes the segment as parallel to the slab) gets the reciprocal +∞:
// the slab then bounds nothing when the start lies strictly inside it (−∞ … +∞) and rejects when it lies
// outside (both +∞ or both −∞); a start exactly on a face gives 0 · ∞ = NaN and may go either way, which
// is harmless because the boxes tested are padded: their faces lie outside the objects.
class SegmentQuery {
 public:
  SegmentQuery(const Vec3& from, const Vec3& to) noexcept : a_(from) {
    const Vec3 d = to - from;
    for (int i = 0; i < 3; ++i)
      inv_[i] = std::abs(d[i]) < 1e-300 ? std::numeric_limits<double>::infinity() : 1.0 / d[i];
  }
  // Does the segment meet the box? (std::min/max return their first argument when the other is NaN.)
  [[nodiscard]] bool hits(const Aabb& b) const noexcept {
    double t0 = 0, t1 = 1;
    for (int i = 0; i < 3; ++i) {
      const double lo = (b.lo[i] - a_[i]) * inv_[i], hi = (b.hi[i] - a_[i]) * inv_[i];
      t0 = std::max(t0, std::min(lo, hi));
      t1 = std::min(t1, std::max(lo, hi));
    }
    return t0 <= t1;
  }

 private:
  Vec3 a_, inv_;
};

// A static bounding-volume tree over the environment's objects (their world AABBs): the broad phase of
// every query, so that a query costs O(log n + objects nearby) rather than O(n) OBB tests (a workpiece
// of 380 plateaus is 381 objects). Built once; queries allocate nothing. Segments are tested against
// padded copies of the boxes (see padded), down to each object's own box.
class FixedTree {
 public:
  void build(const std::vector<Aabb>& boxes) {
    boxes_ = boxes;
    padded_.clear();
    for (const Aabb& b : boxes) padded_.push_back(padded(b));
    items_.resize(boxes.size());
    std::iota(items_.begin(), items_.end(), 0u);
    nodes_.clear();
    if (!boxes.empty()) make(0, static_cast<std::uint32_t>(boxes.size()));
  }

  // Calls f(object) for every object in a leaf whose box meets `q`, until f returns true; true when one
  // did.
  template <class F>
  bool visit_box(const Aabb& q, F&& f) const noexcept {
    return visit([&q](const Node& n) { return meet(n.box, q); }, [](std::uint32_t) { return true; }, f);
  }
  // Calls f(object) for every object whose (padded) box the segment meets, until f returns true.
  template <class F>
  bool visit_segment(const SegmentQuery& s, F&& f) const noexcept {
    return visit([&s](const Node& n) { return s.hits(n.padded); },
                 [&s, this](std::uint32_t item) { return s.hits(padded_[item]); }, f);
  }

 private:
  struct Node {
    Aabb box, padded;
    std::uint32_t first = 0, count = 0;  // a leaf's objects: items_[first .. first + count)
    std::uint32_t right = 0;             // an inner node: its right child (the left one follows it)
  };
  static constexpr std::uint32_t kLeaf = 4;
  static constexpr int kMaxDepth = 33;  // levels of a tree over 2^32 objects split at medians

  std::uint32_t make(std::uint32_t first, std::uint32_t count) {
    const auto id = static_cast<std::uint32_t>(nodes_.size());
    nodes_.emplace_back();
    Aabb box = boxes_[items_[first]];
    Vec3 clo = centre(items_[first]), chi = clo;
    for (std::uint32_t k = first; k < first + count; ++k) {
      const Aabb& b = boxes_[items_[k]];
      box.lo = box.lo.cwiseMin(b.lo);
      box.hi = box.hi.cwiseMax(b.hi);
      clo = clo.cwiseMin(centre(items_[k]));
      chi = chi.cwiseMax(centre(items_[k]));
    }
    nodes_[id].box = box;
    nodes_[id].padded = padded(box);
    if (count <= kLeaf || (chi - clo).maxCoeff() <= 0) {  // median splits: at most 32 levels
      nodes_[id].first = first;
      nodes_[id].count = count;
      return id;
    }
    int axis = 0;
    (chi - clo).maxCoeff(&axis);
    const std::uint32_t half = count / 2;
    auto by_axis = [&](std::uint32_t x, std::uint32_t y) {
      const double cx = centre(x)[axis], cy = centre(y)[axis];
      return cx < cy || (cx == cy && x < y);
    };
    std::nth_element(items_.begin() + first, items_.begin() + first + half, items_.begin() + first + count, by_axis);
    make(first, half);
    const std::uint32_t right = make(first + half, count - half);
    nodes_[id].right = right;
    return id;
  }
  Vec3 centre(std::uint32_t i) const { return 0.5 * (boxes_[i].lo + boxes_[i].hi); }

  // Depth-first, left child first: `node_meets` prunes subtrees, `item_meets` filters a leaf's objects.
  template <class NodeMeets, class ItemMeets, class F>
  bool visit(const NodeMeets& node_meets, const ItemMeets& item_meets, F& f) const noexcept {
    if (nodes_.empty()) return false;
    std::uint32_t stack[kMaxDepth + 2];
    int top = 0;
    stack[top++] = 0;
    while (top > 0) {
      const Node& n = nodes_[stack[--top]];
      if (!node_meets(n)) continue;
      if (n.count > 0) {
        for (std::uint32_t k = n.first; k < n.first + n.count; ++k)
          if (item_meets(items_[k]) && f(items_[k])) return true;
        continue;
      }
      const auto self = static_cast<std::uint32_t>(&n - nodes_.data());
      stack[top++] = n.right;
      stack[top++] = self + 1;  // the left child, visited first
    }
    return false;
  }

  std::vector<Aabb> boxes_, padded_;
  std::vector<std::uint32_t> items_;
  std::vector<Node> nodes_;
};

// Squared distance between the segments [p1, q1] and [p2, q2] (Ericson, Real-Time Collision Detection 5.1.9).
double segment_segment_sq(const Vec3& p1, const Vec3& q1, const Vec3& p2, const Vec3& q2) noexcept {
  const Vec3 d1 = q1 - p1, d2 = q2 - p2, r = p1 - p2;
  const double a = d1.squaredNorm(), e = d2.squaredNorm(), f = d2.dot(r);
  constexpr double eps = 1e-300;
  double s = 0, t = 0;
  if (a <= eps && e <= eps) return r.squaredNorm();
  if (a <= eps) {
    t = std::clamp(f / e, 0.0, 1.0);
  } else {
    const double c = d1.dot(r);
    if (e <= eps) {
      s = std::clamp(-c / a, 0.0, 1.0);
    } else {
      const double b = d1.dot(d2), denom = a * e - b * b;
      s = denom > 0 ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.0;
      t = (b * s + f) / e;
      if (t < 0) {
        t = 0;
        s = std::clamp(-c / a, 0.0, 1.0);
      } else if (t > 1) {
        t = 1;
        s = std::clamp((b - c) / a, 0.0, 1.0);
      }
    }
  }
  return (p1 + s * d1 - (p2 + t * d2)).squaredNorm();
}

// Squared distance from the segment [a, b] to the solid box |x_i| ≤ h_i (box frame). The squared distance
// of a + t·(b − a) is a convex piecewise quadratic in t whose pieces change where a coordinate crosses a
// face plane: minimise each piece exactly.
double segment_box_sq(const Vec3& a, const Vec3& b, const Vec3& h) noexcept {
  const Vec3 d = b - a;
  double ts[8];
  int n = 0;
  ts[n++] = 0;
  ts[n++] = 1;
  for (int i = 0; i < 3; ++i) {
    if (d[i] == 0) continue;
    for (const double face : {-h[i], h[i]}) {
      const double t = (face - a[i]) / d[i];
      if (t > 0 && t < 1) ts[n++] = t;
    }
  }
  for (int i = 1; i < n; ++i)  // insertion sort of at most 8 values
    for (int j = i; j > 0 && ts[j] < ts[j - 1]; --j) std::swap(ts[j], ts[j - 1]);
  auto at = [&](double t) {
    double s = 0;
    for (int i = 0; i < 3; ++i) {
      const double e = std::abs(a[i] + t * d[i]) - h[i];
      if (e > 0) s += e * e;
    }
    return s;
  };
  double best = at(0);
  for (int k = 0; k + 1 < n; ++k) {
    const double t0 = ts[k], t1 = ts[k + 1];
    if (!(t1 > t0)) continue;
    const double tm = 0.5 * (t0 + t1);
    double qa = 0, qb = 0;  // the piece on (t0, t1): Σ (a_i − f_i + t·d_i)² over the coordinates outside
    for (int i = 0; i < 3; ++i) {
      const double x = a[i] + tm * d[i];
      if (x > h[i] || x < -h[i]) {
        const double c = a[i] - (x > 0 ? h[i] : -h[i]);
        qa += d[i] * d[i];
        qb += 2 * c * d[i];
      }
    }
    const double t = qa > 0 ? std::clamp(-qb / (2 * qa), t0, t1) : t1;
    best = std::min({best, at(t), at(t1)});
  }
  return best;
}

// Segment [a, b] against a solid cylinder of radius r along z, |z| ≤ l/2 (cylinder frame): clip to the
// slab, then minimise the squared distance to the axis, a quadratic, over what is left.
bool segment_hits_cylinder(const Vec3& a, const Vec3& b, double r, double l) noexcept {
  const Vec3 d = b - a;
  double t0 = 0, t1 = 1;
  if (std::abs(d.z()) < 1e-300) {
    if (std::abs(a.z()) > 0.5 * l) return false;
  } else {
    double lo = (-0.5 * l - a.z()) / d.z(), hi = (0.5 * l - a.z()) / d.z();
    if (lo > hi) std::swap(lo, hi);
    t0 = std::max(t0, lo);
    t1 = std::min(t1, hi);
    if (t0 > t1) return false;
  }
  const double qa = d.x() * d.x() + d.y() * d.y(), qb = a.x() * d.x() + a.y() * d.y();
  const double t = qa > 0 ? std::clamp(-qb / qa, t0, t1) : t0;
  const Vec3 p = a + t * d;
  return p.x() * p.x() + p.y() * p.y() <= r * r;
}

// Möller–Trumbore: does the segment o + t·d, t ∈ [0, 1], cross the triangle (v0, v1, v2)?
bool segment_hits_triangle(const Vec3& o, const Vec3& d, const Vec3& v0, const Vec3& v1, const Vec3& v2) noexcept {
  const Vec3 e1 = v1 - v0, e2 = v2 - v0;
  const Vec3 p = d.cross(e2);
  const double det = e1.dot(p);
  if (std::abs(det) < 1e-300) return false;  // parallel to the plane
  const double inv = 1.0 / det;
  const Vec3 s = o - v0;
  const double u = s.dot(p) * inv;
  if (u < 0 || u > 1) return false;
  const Vec3 q = s.cross(e1);
  const double v = d.dot(q) * inv;
  if (v < 0 || u + v > 1) return false;
  const double t = e2.dot(q) * inv;
  return t >= 0 && t <= 1;
}

// The segment [a, b] (mesh frame) against the BVH node `id` and its subtree.
bool segment_hits_bvh(const Bvh& m, int id, const Vec3& a, const Vec3& b) noexcept {
  const auto& node = m.getBV(id);
  const auto& obb = node.bv.obb;
  const Eigen::Matrix3d rt = obb.axis.transpose();
  if (!segment_hits_box(rt * (a - obb.To), rt * (b - obb.To), obb.extent)) return false;
  if (node.isLeaf()) {
    const auto& tri = m.tri_indices[node.primitiveId()];
    return segment_hits_triangle(a, b - a, m.vertices[tri[0]], m.vertices[tri[1]], m.vertices[tri[2]]);
  }
  return segment_hits_bvh(m, node.leftChild(), a, b) || segment_hits_bvh(m, node.rightChild(), a, b);
}

void check_rigid(const Pose& p, const std::string& what) {
  const Eigen::Matrix3d r = p.linear();
  if (!p.matrix().allFinite() || !(r.transpose() * r - Eigen::Matrix3d::Identity()).isZero(1e-9) ||
      !(r.determinant() > 0))
    throw Error("collision::World: the pose of " + what + " is not a finite rigid transform");
}

void check_positive(double v, const std::string& what, const std::string& field) {
  if (!(v > 0) || !std::isfinite(v)) {
    std::ostringstream s;
    s << "collision::World: " << what << ": " << field << " must be positive and finite (value " << v << ")";
    throw Error(s.str());
  }
}

std::shared_ptr<Bvh> make_bvh(const TriangleMesh& mesh) {
  std::vector<fcl::Vector3d> pts(mesh.vertices.begin(), mesh.vertices.end());
  std::vector<fcl::Triangle> tris;
  tris.reserve(mesh.size());
  for (const auto& t : mesh.triangles) tris.emplace_back(t[0], t[1], t[2]);
  auto bvh = std::make_shared<Bvh>();
  bvh->beginModel(static_cast<int>(tris.size()), static_cast<int>(pts.size()));
  bvh->addSubModel(pts, tris);
  bvh->endModel();
  bvh->computeLocalAABB();
  return bvh;
}

// One vertex of each connected component of the mesh (union–find over the triangles' vertices).
std::vector<Vec3> component_probes(const TriangleMesh& mesh) {
  std::vector<std::uint32_t> parent(mesh.vertices.size());
  std::iota(parent.begin(), parent.end(), 0u);
  auto find = [&](std::uint32_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  for (const auto& t : mesh.triangles) {
    for (int k = 1; k < 3; ++k) {
      const auto a = find(t[0]), b = find(t[static_cast<std::size_t>(k)]);
      if (a != b) parent[std::max(a, b)] = std::min(a, b);
    }
  }
  std::vector<Vec3> probes;
  std::vector<bool> used(mesh.vertices.size(), false);
  for (const auto& t : mesh.triangles) {
    const auto root = find(t[0]);
    if (!used[root]) {
      used[root] = true;
      probes.push_back(mesh.vertices[t[0]]);
    }
  }
  return probes;
}

}  // namespace

struct Workspace::Impl {
  std::vector<Pose> body;  // moving bodies (links, head), world frame
  std::vector<Pose> pose;  // moving objects, world frame
  std::vector<Obb> obb;
  fcl::CollisionRequestd request;
  fcl::CollisionResultd result;
  fcl::DistanceRequestd distance_request;
  Impl() {
    request.num_max_contacts = 1;
    request.enable_contact = false;
    request.gjk_solver_type = fcl::GST_INDEP;
    distance_request.gjk_solver_type = fcl::GST_INDEP;
    distance_request.enable_nearest_points = false;
  }
  void prepare(std::size_t bodies, std::size_t objects) {
    if (body.size() < bodies) body.resize(bodies);
    if (pose.size() < objects) {
      pose.resize(objects);
      obb.resize(objects);
    }
  }
};

Workspace::Workspace() : impl_(std::make_unique<Impl>()) {}
Workspace::~Workspace() = default;
Workspace::Workspace(Workspace&&) noexcept = default;
Workspace& Workspace::operator=(Workspace&&) noexcept = default;

void WorldOptions::validate() const {
  if (allowed_samples < 1)
    throw Error("collision::WorldOptions: allowed_samples must be at least 1 (value " +
                std::to_string(allowed_samples) + ")");
  if (!(always_fraction > 0 && always_fraction <= 1)) {
    std::ostringstream s;
    s << "collision::WorldOptions: always_fraction must lie in (0, 1] (value " << always_fraction << ")";
    throw Error(s.str());
  }
  if (!(beam_margin >= 0) || !std::isfinite(beam_margin)) {
    std::ostringstream s;
    s << "collision::WorldOptions: beam_margin must be >= 0 (value " << beam_margin << ")";
    throw Error(s.str());
  }
  for (const auto& p : allowed_pairs)
    if (!(0 <= p.a && p.a < p.b))
      throw Error("collision::WorldOptions: allowed pair (" + std::to_string(p.a) + ", " + std::to_string(p.b) +
                  ") is not two bodies 0 <= a < b");
}

struct World::Impl {
  RobotLinks robot;
  ScannerFrames scanner;
  Pose base;
  WorldOptions options;
  int links = 0, bodies = 0, dof = 0;
  bool base_is_identity = false;  // exactly
  std::vector<std::string> body_names;  // the links', then "head"
  std::vector<Object> moving;  // robot links and head
  std::vector<Object> fixed;   // environment
  std::vector<Pose> fixed_pose, fixed_inv;  // world_T_object and its inverse
  std::vector<Obb> fixed_obb;
  std::vector<Eigen::Matrix3d> fixed_rt;  // the transposed axes of fixed_obb, for segment tests
  FixedTree fixed_tree;                // broad phase over the fixed objects
  std::vector<std::uint32_t> env_order;  // moving objects in the order they are checked against the environment
  std::vector<std::pair<std::uint32_t, std::uint32_t>> self_pairs;  // (moving, moving)
  std::vector<BodyPair> allowed, checked;

  Impl(RobotLinks r, ScannerFrames s, const Pose& b, const WorldOptions& o)
      : robot(std::move(r)), scanner(std::move(s)), base(b), options(o) {
    links = robot.links();
    bodies = links + 1;
    dof = robot.dof() + scanner.dof();
    body_names = robot.link_names();
    body_names.emplace_back("head");
    base_is_identity = base.matrix() == Eigen::Matrix4d::Identity();
  }

  // The body poses (world frame) for the dof joints at q: the links, then the head. A robot standing at
  // the world's origin (the reference cell's) skips the base's product.
  void poses(const double* q, Pose* out) const noexcept {
    if (base_is_identity)
      robot.frames(q, out);
    else
      robot.frames(q, base, out);
    out[links] = out[links - 1] * robot.tip() * scanner.mount();
  }

  // The flange in the world frame.
  [[nodiscard]] Pose flange(const double* q) const noexcept {
    return base_is_identity ? robot.flange(q) : base * robot.flange(q);
  }

  void place_moving(const Pose* poses, Workspace::Impl& w) const noexcept {
    for (std::size_t i = 0; i < moving.size(); ++i) {
      w.pose[i] = poses[static_cast<std::size_t>(moving[i].body)] * moving[i].local;
      w.obb[i] = place(moving[i], w.pose[i]);
    }
  }

  // The narrow phase of two placed objects.
  static bool touch(const Object& a, const Pose& pa, const Object& b, const Pose& pb, Workspace::Impl& w) noexcept {
    if (a.kind == Kind::kMesh || b.kind == Kind::kMesh) {
      const bool a_mesh = a.kind == Kind::kMesh;
      const Object& m = a_mesh ? a : b;
      const Object& o = a_mesh ? b : a;
      const Pose& pm = a_mesh ? pa : pb;
      const Pose& po = a_mesh ? pb : pa;
      const fcl::CollisionGeometryd* og = o.kind == Kind::kBox ? o.surface.get() : o.geom.get();
      w.result.clear();
      fcl::collide(m.geom.get(), pm, og, po, w.request, w.result);
      if (w.result.isCollision()) return true;
      if (o.kind == Kind::kMesh) return false;  // two surfaces
      const Pose to_o = po.inverse(Eigen::Isometry) * pm;
      for (const Vec3& p : m.probes)
        if (o.contains(to_o * p)) return true;
      return false;
    }
    auto rounded = [](const Object& o) { return o.kind == Kind::kSphere || o.kind == Kind::kCapsule; };
    if (rounded(a) && rounded(b)) {  // exact and cheap: the distance of two segments against the radii
      const Vec3 ea = (0.5 * a.length) * pa.linear().col(2), eb = (0.5 * b.length) * pb.linear().col(2);
      const Vec3 ca = pa.translation(), cb = pb.translation();
      const double r = a.radius + b.radius;
      return segment_segment_sq(ca - ea, ca + ea, cb - eb, cb + eb) <= r * r;
    }
    if ((rounded(a) && b.kind == Kind::kBox) || (a.kind == Kind::kBox && rounded(b))) {
      const bool a_round = rounded(a);
      const Object& round = a_round ? a : b;
      const Object& box = a_round ? b : a;
      const Pose& pr = a_round ? pa : pb;
      const Pose to_box = (a_round ? pb : pa).inverse(Eigen::Isometry) * pr;
      const Vec3 e = (0.5 * round.length) * to_box.linear().col(2);
      const Vec3 c = to_box.translation();
      return segment_box_sq(c - e, c + e, 0.5 * box.size) <= round.radius * round.radius;
    }
    fcl::DistanceResultd r;
    fcl::distance(a.geom.get(), pa, b.geom.get(), pb, w.distance_request, r);
    return r.min_distance <= 0;
  }

  // The first contact for the body poses `poses` (bodies of them), `w` prepared for this world.
  std::optional<Contact> first(const Pose* poses, Workspace::Impl& w) const noexcept {
    place_moving(poses, w);
    for (const std::uint32_t m : env_order) {
      std::uint32_t hit = 0;
      const bool found = fixed_tree.visit_box(bounds(w.obb[m]), [&](std::uint32_t f) {
        if (!overlap(w.obb[m], fixed_obb[f]) || !touch(moving[m], w.pose[m], fixed[f], fixed_pose[f], w)) return false;
        hit = f;
        return true;
      });
      if (found) return Contact{moving[m].name, fixed[hit].name};
    }
    for (const auto& [a, b] : self_pairs) {
      if (overlap(w.obb[a], w.obb[b]) && touch(moving[a], w.pose[a], moving[b], w.pose[b], w))
        return Contact{moving[a].name, moving[b].name};
    }
    return std::nullopt;
  }

  // The beam from its exit towards the focus, ending `beam_margin` before it.
  std::optional<std::string_view> beam(const Vec3& exit, const Vec3& focus_point) const noexcept {
    const Vec3 d = focus_point - exit;
    const double len = d.norm();
    if (!(len > options.beam_margin)) return std::nullopt;  // nothing left of the beam (or NaN)
    return segment(exit, focus_point - (options.beam_margin / len) * d);
  }

  // The first fixed object (in the cell's order) the segment meets, or nothing.
  std::optional<std::string_view> segment(const Vec3& from, const Vec3& to) const noexcept {
    std::size_t first = fixed.size();
    fixed_tree.visit_segment(SegmentQuery(from, to), [&](std::uint32_t i) {
      if (i < first && segment_hits(i, from, to)) first = i;
      return false;
    });
    if (first == fixed.size()) return std::nullopt;
    return std::string_view(fixed[first].name);
  }

  bool segment_hits(std::size_t i, const Vec3& from, const Vec3& to) const noexcept {
    const Object& o = fixed[i];
    const Obb& box = fixed_obb[i];
    const Eigen::Matrix3d& rt = fixed_rt[i];
    if (!segment_hits_box(rt * (from - box.c), rt * (to - box.c), box.h)) return false;
    if (o.kind == Kind::kBox) return true;  // the bounding box is the box
    const Pose& inv = fixed_inv[i];
    const Vec3 a = inv * from, b = inv * to;
    switch (o.kind) {
      case Kind::kBox:
        return true;  // (answered above)
      case Kind::kSphere:
        return segment_segment_sq(a, b, Vec3::Zero(), Vec3::Zero()) <= o.radius * o.radius;
      case Kind::kCapsule: {
        const Vec3 e(0, 0, 0.5 * o.length);
        return segment_segment_sq(a, b, -e, e) <= o.radius * o.radius;
      }
      case Kind::kCylinder:
        return segment_hits_cylinder(a, b, o.radius, o.length);
      case Kind::kMesh:
        return segment_hits_bvh(*o.bvh, 0, a, b);
    }
    return false;
  }
};

namespace {

Object make_object(const Shape& s, int body, const Pose& local, std::map<const TriangleMesh*, std::shared_ptr<Bvh>>& cache) {
  Object o;
  o.name = s.name;
  o.body = body;
  o.local = local;
  check_rigid(s.pose, "\"" + s.name + "\"");
  std::visit(
      [&](const auto& g) {
        using G = std::decay_t<decltype(g)>;
        if constexpr (std::is_same_v<G, Box>) {
          for (int k = 0; k < 3; ++k) check_positive(g.size[k], s.name, "box side");
          o.kind = Kind::kBox;
          o.size = g.size;
          o.geom = std::make_shared<fcl::Boxd>(g.size);
          o.surface = make_bvh(box_mesh(g.size));
          o.half = 0.5 * g.size;
        } else if constexpr (std::is_same_v<G, Sphere>) {
          check_positive(g.radius, s.name, "radius");
          o.kind = Kind::kSphere;
          o.radius = g.radius;
          o.geom = std::make_shared<fcl::Sphered>(g.radius);
          o.half = Vec3::Constant(g.radius);
        } else if constexpr (std::is_same_v<G, Cylinder>) {
          check_positive(g.radius, s.name, "radius");
          check_positive(g.length, s.name, "length");
          o.kind = Kind::kCylinder;
          o.radius = g.radius;
          o.length = g.length;
          o.geom = std::make_shared<fcl::Cylinderd>(g.radius, g.length);
          o.half = Vec3(g.radius, g.radius, 0.5 * g.length);
        } else if constexpr (std::is_same_v<G, Capsule>) {
          check_positive(g.radius, s.name, "radius");
          if (!(g.length >= 0) || !std::isfinite(g.length)) check_positive(g.length, s.name, "length");
          o.kind = Kind::kCapsule;
          o.radius = g.radius;
          o.length = g.length;
          o.geom = std::make_shared<fcl::Capsuled>(g.radius, g.length);
          o.half = Vec3(g.radius, g.radius, 0.5 * g.length + g.radius);
        } else {
          if (!g.mesh || g.mesh->empty())
            throw Error("collision::World: the mesh of \"" + s.name + "\" is missing or has no triangle");
          const TriangleMesh& m = *g.mesh;
          for (const auto& t : m.triangles)
            for (const auto i : t)
              if (i >= m.vertices.size())
                throw Error("collision::World: the mesh of \"" + s.name + "\" refers to a vertex it does not have");
          for (const Vec3& v : m.vertices)
            if (!v.allFinite()) throw Error("collision::World: the mesh of \"" + s.name + "\" has a non-finite vertex");
          o.kind = Kind::kMesh;
          auto& bvh = cache[g.mesh.get()];
          if (!bvh) bvh = make_bvh(m);
          o.geom = bvh;
          o.bvh = bvh.get();
          const Eigen::AlignedBox3d box = m.bounds();
          o.centre = box.center();
          o.half = 0.5 * box.sizes();
          o.probes = component_probes(m);
        }
      },
      s.geometry);
  return o;
}

}  // namespace

World::World(RobotLinks robot, const Pose& base, ScannerFrames scanner, const RobotGeometry& geometry,
             const std::vector<Shape>& head, const std::vector<Shape>& environment, const WorldOptions& options) {
  options.validate();
  check_rigid(base, "the robot base");
  auto impl = std::make_shared<Impl>(std::move(robot), std::move(scanner), base, options);
  const int links = impl->links, bodies = impl->bodies, head_body = links;
  for (const auto& p : options.allowed_pairs)
    if (p.b >= bodies)
      throw Error("collision::WorldOptions: allowed pair (" + std::to_string(p.a) + ", " + std::to_string(p.b) +
                  ") is not two bodies 0 <= a < b < " + std::to_string(bodies));
  if (geometry.links.size() != static_cast<std::size_t>(links))
    throw Error("collision::World: the robot geometry has " + std::to_string(geometry.links.size()) +
                " shape lists for a robot of " + std::to_string(links) + " links");
  std::map<const TriangleMesh*, std::shared_ptr<Bvh>> cache;
  for (int l = 0; l < links; ++l)
    for (const Shape& s : geometry.links[static_cast<std::size_t>(l)])
      impl->moving.push_back(make_object(s, l, s.pose, cache));
  for (const Shape& s : head) impl->moving.push_back(make_object(s, head_body, s.pose, cache));
  for (std::size_t i = 0; i < environment.size(); ++i) {
    const Shape& s = environment[i];
    impl->fixed.push_back(make_object(s, -1, s.pose, cache));
    if (impl->fixed.back().name.empty()) impl->fixed.back().name = "environment[" + std::to_string(i) + "]";
  }
  for (auto& o : impl->moving)
    if (o.name.empty()) o.name = impl->body_names[static_cast<std::size_t>(o.body)];
  for (const auto& o : impl->fixed) {
    impl->fixed_pose.push_back(o.local);
    impl->fixed_inv.push_back(o.local.inverse(Eigen::Isometry));
    impl->fixed_obb.push_back(place(o, o.local));
    impl->fixed_rt.push_back(impl->fixed_obb.back().r.transpose());
  }
  {
    std::vector<Aabb> boxes;
    for (const Obb& b : impl->fixed_obb) boxes.push_back(bounds(b));
    impl->fixed_tree.build(boxes);
  }
  // Against the environment: the head and the wrist first (nearest the workpiece), the base last.
  for (int body = head_body; body >= 0; --body)
    for (std::uint32_t m = 0; m < impl->moving.size(); ++m)
      if (impl->moving[m].body == body) impl->env_order.push_back(m);

  // Self-collision: non-adjacent bodies, minus the user's pairs and the always-colliding ones.
  std::vector<BodyPair> candidates;
  for (int a = 0; a < bodies; ++a)
    for (int b = a + 2; b < bodies; ++b) {
      const BodyPair p{a, b};
      if (std::find(options.allowed_pairs.begin(), options.allowed_pairs.end(), p) == options.allowed_pairs.end())
        candidates.push_back(p);
    }
  auto object_pairs = [&](const BodyPair& p) {
    std::vector<std::pair<std::uint32_t, std::uint32_t>> v;
    for (std::uint32_t i = 0; i < impl->moving.size(); ++i)
      for (std::uint32_t j = 0; j < impl->moving.size(); ++j)
        if (impl->moving[i].body == p.a && impl->moving[j].body == p.b) v.emplace_back(i, j);
    return v;
  };
  std::vector<BodyPair> checked;
  std::vector<BodyPair> allowed = options.allowed_pairs;
  if (options.compute_allowed_pairs && !candidates.empty()) {
    Workspace ws;
    auto& w = ws.impl();
    w.prepare(static_cast<std::size_t>(bodies), impl->moving.size());
    std::vector<int> hits(candidates.size(), 0);
    Rng rng(options.allowed_seed);
    const RobotLinks& r = impl->robot;
    Eigen::VectorXd q = Eigen::VectorXd::Zero(impl->dof);  // scanner joints at 0: they do not move a body
    for (int s = 0; s < options.allowed_samples; ++s) {
      for (int j = 0; j < r.dof(); ++j) q[j] = rng.uniform(r.lower_limits()[j], r.upper_limits()[j]);
      impl->poses(q.data(), w.body.data());
      impl->place_moving(w.body.data(), w);
      for (std::size_t c = 0; c < candidates.size(); ++c) {
        for (const auto& [i, j] : object_pairs(candidates[c])) {
          if (overlap(w.obb[i], w.obb[j]) && Impl::touch(impl->moving[i], w.pose[i], impl->moving[j], w.pose[j], w)) {
            ++hits[c];
            break;
          }
        }
      }
    }
    const double need = options.always_fraction * options.allowed_samples;
    for (std::size_t c = 0; c < candidates.size(); ++c)
      (static_cast<double>(hits[c]) >= need - 1e-9 ? allowed : checked).push_back(candidates[c]);
  } else {
    checked = candidates;
  }
  auto by_index = [](const BodyPair& x, const BodyPair& y) { return x.a != y.a ? x.a < y.a : x.b < y.b; };
  std::sort(allowed.begin(), allowed.end(), by_index);
  allowed.erase(std::unique(allowed.begin(), allowed.end()), allowed.end());
  std::sort(checked.begin(), checked.end(), by_index);
  // Checking order: pairs with the head and the wrist first.
  std::vector<BodyPair> order = checked;
  std::stable_sort(order.begin(), order.end(), [](const BodyPair& x, const BodyPair& y) { return x.b > y.b; });
  for (const auto& p : order)
    for (const auto& op : object_pairs(p)) impl->self_pairs.push_back(op);
  impl->allowed = std::move(allowed);
  impl->checked = std::move(checked);
  impl_ = std::move(impl);
}

int World::dof() const noexcept { return impl_->dof; }
int World::bodies() const noexcept { return impl_->bodies; }
int World::head_body() const noexcept { return impl_->links; }

BodyPoses World::body_poses(JointsRef q) const {
  if (q.size() != impl_->dof)
    throw Error("collision::World::body_poses: " + std::to_string(q.size()) + " joints for a world of " +
                std::to_string(impl_->dof) + " joints");
  BodyPoses p(static_cast<std::size_t>(impl_->bodies));
  impl_->poses(q.data(), p.data());
  return p;
}

namespace {
Pose nan_pose() noexcept {
  Pose p;
  p.matrix().setConstant(std::numeric_limits<double>::quiet_NaN());
  return p;
}
}  // namespace

Pose World::flange(JointsRef q) const noexcept {
  if (q.size() != impl_->dof) return nan_pose();
  return impl_->flange(q.data());
}

Pose World::focus(JointsRef q) const noexcept {
  if (q.size() != impl_->dof) return nan_pose();
  return impl_->flange(q.data()) * impl_->scanner.beam(q.data() + impl_->robot.dof());
}

std::optional<Contact> World::first_contact(JointsRef q, Workspace& ws) const noexcept {
  if (q.size() != impl_->dof) return Contact{"configuration", "wrong number of joints"};
  if (!q.allFinite()) return Contact{"configuration", "not finite"};
  auto& w = ws.impl();
  w.prepare(static_cast<std::size_t>(impl_->bodies), impl_->moving.size());
  impl_->poses(q.data(), w.body.data());
  return impl_->first(w.body.data(), w);
}

std::optional<Contact> World::first_contact(std::span<const Pose> poses, Workspace& ws) const noexcept {
  if (poses.size() != static_cast<std::size_t>(impl_->bodies)) return Contact{"body poses", "wrong number of bodies"};
  auto& w = ws.impl();
  w.prepare(0, impl_->moving.size());
  return impl_->first(poses.data(), w);
}

std::vector<Contact> World::contacts(JointsRef q) const {
  if (q.size() != impl_->dof) return {Contact{"configuration", "wrong number of joints"}};
  if (!q.allFinite()) return {Contact{"configuration", "not finite"}};
  Workspace ws;
  auto& w = ws.impl();
  w.prepare(static_cast<std::size_t>(impl_->bodies), impl_->moving.size());
  impl_->poses(q.data(), w.body.data());
  impl_->place_moving(w.body.data(), w);
  std::vector<Contact> out;
  const auto& I = *impl_;
  for (const std::uint32_t m : I.env_order)
    for (std::size_t f = 0; f < I.fixed.size(); ++f)
      if (overlap(w.obb[m], I.fixed_obb[f]) && Impl::touch(I.moving[m], w.pose[m], I.fixed[f], I.fixed_pose[f], w))
        out.push_back(Contact{I.moving[m].name, I.fixed[f].name});
  for (const auto& [a, b] : I.self_pairs)
    if (overlap(w.obb[a], w.obb[b]) && Impl::touch(I.moving[a], w.pose[a], I.moving[b], w.pose[b], w))
      out.push_back(Contact{I.moving[a].name, I.moving[b].name});
  return out;
}

std::optional<std::string_view> World::beam_obstruction(JointsRef q) const noexcept {
  if (q.size() != impl_->dof) return std::string_view("configuration with the wrong number of joints");
  if (!q.allFinite()) return std::string_view("configuration not finite");
  // The head frame is the flange's times the mount: one pass of the robot model, no body poses.
  const Pose head = impl_->flange(q.data()) * impl_->scanner.mount();
  return impl_->beam(head.translation(), head * impl_->scanner.head_beam(q.data() + impl_->robot.dof()).translation());
}

std::optional<std::string_view> World::beam_obstruction(const Pose& flange, const Vec3& spot) const noexcept {
  if (!flange.matrix().allFinite() || !spot.allFinite()) return std::string_view("configuration not finite");
  // Only the head's origin is needed: flange · mount's translation (what (flange · mount).translation() is).
  return impl_->beam(flange * impl_->scanner.mount().translation(), spot);
}

std::optional<std::string_view> World::segment_obstruction(const Vec3& from, const Vec3& to) const noexcept {
  return impl_->segment(from, to);
}

const std::vector<BodyPair>& World::allowed_pairs() const noexcept { return impl_->allowed; }
const std::vector<BodyPair>& World::checked_pairs() const noexcept { return impl_->checked; }

std::string_view World::body_name(int body) const noexcept {
  if (body >= 0 && body < impl_->bodies) return impl_->body_names[static_cast<std::size_t>(body)];
  return {};
}

std::size_t World::environment_size() const noexcept { return impl_->fixed.size(); }
const WorldOptions& World::options() const noexcept { return impl_->options; }
const RobotLinks& World::robot() const noexcept { return impl_->robot; }
const ScannerFrames& World::scanner() const noexcept { return impl_->scanner; }
const Pose& World::base() const noexcept { return impl_->base; }

Workspace& thread_workspace() noexcept {
  thread_local Workspace ws;
  return ws;
}

}  // namespace laserseq::collision
