// A fixed collision workload for instruction counts (valgrind --tool=callgrind) and for comparing two builds'
// answers: the same queries every run, no calibration loop. Each workload prints its query count, a hash of
// every answer (the obstruction's or contact's names, or none) and the wall time per query.
//
// Usage: collision_driver [WORKLOAD…] [--passes N]
//   WORKLOAD: beam_known (the beam from the flange pose and spot, as the connectivity step asks, at
//   configurations sampled at every second point of every contour of the reference workpiece), beam_near
//   (the same flange poses with the spot moved up to 0.15 m: often blocked), beam_q (the beam from q),
//   collision_capsules, collision_meshes (a collision query per configuration), collision_random (capsules
//   and meshes at configurations drawn within the joint limits), segments (random segments through 300
//   boxes, a mesh, a sphere and a cylinder); none: all of them.
// For instruction counts of the queries alone:
//   valgrind --tool=callgrind --toggle-collect='*run_queries*' collision_driver beam_known --passes 3
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <laserseq/collision.hpp>
#include <laserseq/core/digest.hpp>
#include <laserseq/core/random.hpp>
#include <laserseq/io.hpp>
#include <laserseq/kinematics/robots.hpp>
#include <laserseq/sampling.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace {

namespace lc = laserseq::collision;
namespace lio = laserseq::io;
namespace ls = laserseq::sampling;
using laserseq::Pose;
using laserseq::Vec3;
using Sys = lio::CellSystem;
using Config = Sys::Config;

constexpr const char* kCellFolder = LASERSEQ_SOURCE_DIR "/examples/plateaus38";

// FNV-1a over the answers, so that two builds can be compared by one number per workload.
struct Hash {
  laserseq::Fnv1a64 f;
  void add(std::string_view s) { f.text(s).value(static_cast<unsigned char>(0xff)); }  // 0xff ends a name
  void add(const std::optional<std::string_view>& s) { add(s ? *s : std::string_view("-")); }
  void add(const std::optional<lc::Contact>& c) {
    if (!c) {
      add(std::string_view("-"));
      return;
    }
    add(c->first);
    add(c->second);
  }
};

struct Reference {
  lio::CellDescription cell = lio::read_cell(std::string(kCellFolder) + "/cell.json");
  Sys sys = lio::make_system(cell);
  std::vector<Config> qs;  // sampled at every second point of every contour, joint limits only
  std::vector<Pose> flanges;
  std::vector<Vec3> spots;
  Reference() {
    const auto contours = lio::contours_in_world(cell, lio::read_contours(std::string(kCellFolder) + "/contours.json"));
    ls::SamplingWorkspace<Sys> ws;
    ls::UniformSampler policy(3);
    for (const auto& c : contours) {
      const ls::ConfigurationSampler cs(sys, ls::RedundancyLimits::from(c.process(), sys.scanner().limits()));
      for (std::size_t i = 0; i < c.size(); i += 2) (void)cs.collect(c.frame(i), 20, 2000, policy, ws, qs);
    }
    for (const Config& q : qs) {
      flanges.push_back(sys.flange(q));
      spots.push_back(sys.forward(q).translation());
    }
  }
};

lc::World make(const lio::CellDescription& cell, bool meshes) {
  lc::CellWorldOptions o;
  o.robot = meshes ? lc::RobotShapes::kMeshes : lc::RobotShapes::kCapsules;
  o.mesh_folder = LASERSEQ_SHARED_DATA_DIR "/robots/kuka_kr120r2500pro/collision";
  return lc::make_world(cell, kCellFolder, o);
}

// The timed part: `passes` times `query(i)` for every i < n.
template <class Query>
[[gnu::noinline]] void run_queries(std::size_t n, int passes, Hash& hash, Query&& query) {
  for (int p = 0; p < passes; ++p)
    for (std::size_t i = 0; i < n; ++i) query(i, p == 0 ? &hash : nullptr);
}

template <class Query>
void workload(const char* name, std::size_t n, int passes, Query&& query) {
  Hash hash;
  const auto t0 = std::chrono::steady_clock::now();
  run_queries(n, passes, hash, query);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("%-20s %9zu queries  hash %016llx  %8.1f ns/query\n", name, n, static_cast<unsigned long long>(hash.f.digest()),
              1e9 * s / (static_cast<double>(n) * passes));
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> which;
  int passes = 5;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--passes") == 0 && i + 1 < argc) {
      passes = std::atoi(argv[++i]);
    } else {
      which.emplace_back(argv[i]);
    }
  }
  auto wanted = [&](const char* w) {
    if (which.empty()) return true;
    for (const auto& x : which)
      if (x == w) return true;
    return false;
  };
  const Reference ref;
  const lc::World capsules = make(ref.cell, false);
  if (wanted("beam_known"))
    workload("beam_known", ref.qs.size(), passes, [&](std::size_t i, Hash* h) {
      const auto r = capsules.beam_obstruction(ref.flanges[i], ref.spots[i]);
      if (h) h->add(r);
    });
  if (wanted("beam_near")) {
    // The same flange poses, the spot moved up to 0.15 m away along each axis: the beam often grazes or
    // meets a plateau.
    laserseq::Rng rng(8);
    std::vector<Vec3> near(ref.spots.size());
    for (std::size_t i = 0; i < near.size(); ++i)
      near[i] = ref.spots[i] + Vec3(rng.uniform(-0.15, 0.15), rng.uniform(-0.15, 0.15), rng.uniform(-0.15, 0.15));
    workload("beam_near", ref.qs.size(), passes, [&](std::size_t i, Hash* h) {
      const auto r = capsules.beam_obstruction(ref.flanges[i], near[i]);
      if (h) h->add(r);
    });
  }
  if (wanted("beam_q"))
    workload("beam_q", ref.qs.size(), passes, [&](std::size_t i, Hash* h) {
      const auto r = capsules.beam_obstruction(ref.qs[i]);
      if (h) h->add(r);
    });
  lc::Workspace ws;
  if (wanted("collision_capsules"))
    workload("collision_capsules", ref.qs.size(), passes, [&](std::size_t i, Hash* h) {
      const auto r = capsules.first_contact(ref.qs[i], ws);
      if (h) h->add(r);
    });
  if (wanted("collision_meshes")) {
    const lc::World meshes = make(ref.cell, true);
    workload("collision_meshes", ref.qs.size(), passes, [&](std::size_t i, Hash* h) {
      const auto r = meshes.first_contact(ref.qs[i], ws);
      if (h) h->add(r);
    });
  }
  if (wanted("collision_random")) {
    // Configurations drawn uniformly within the joint limits: many collide, the narrow phase runs often.
    const lc::World meshes = make(ref.cell, true);
    laserseq::Rng rng(5);
    std::vector<Config> qs(4000);
    for (auto& q : qs)
      for (int j = 0; j < 9; ++j) q[j] = rng.uniform(ref.sys.limits().lower[j], ref.sys.limits().upper[j]);
    workload("random_capsules", qs.size(), passes, [&](std::size_t i, Hash* h) {
      const auto r = capsules.first_contact(qs[i], ws);
      if (h) h->add(r);
    });
    workload("random_meshes", qs.size(), passes, [&](std::size_t i, Hash* h) {
      const auto r = meshes.first_contact(qs[i], ws);
      if (h) h->add(r);
    });
  }
  if (wanted("segments")) {
    // 300 small boxes and a box-shaped mesh among them, random segments through the lot.
    laserseq::Rng rng(21);
    std::vector<lc::Shape> env;
    for (int k = 0; k < 300; ++k) {
      Pose p = Pose::Identity();
      p.linear() =
          (Eigen::AngleAxisd(rng.uniform(-3, 3), Vec3::UnitZ()) * Eigen::AngleAxisd(rng.uniform(-3, 3), Vec3::UnitY()) *
           Eigen::AngleAxisd(rng.uniform(-3, 3), Vec3::UnitX()))
              .toRotationMatrix();
      p.translation() = Vec3(rng.uniform(-0.5, 2.5), rng.uniform(-2.0, 2.0), rng.uniform(-0.3, 2.5));
      const Vec3 size(rng.uniform(0.02, 0.2), rng.uniform(0.02, 0.2), rng.uniform(0.02, 0.2));
      env.push_back(lc::make_shape("box" + std::to_string(k), lc::Box{size}, p));
    }
    const auto mesh = std::make_shared<const lc::TriangleMesh>(lc::box_mesh(Vec3(0.4, 0.3, 0.5)));
    env.push_back(lc::make_shape("mesh", lc::Mesh{mesh}, Pose(Eigen::Translation3d(1.0, 0.5, 1.0))));
    env.push_back(lc::make_shape("sphere", lc::Sphere{0.2}, Pose(Eigen::Translation3d(1.5, -0.5, 1.0))));
    env.push_back(lc::make_shape("cylinder", lc::Cylinder{0.1, 0.6}, Pose(Eigen::Translation3d(0.5, 0.8, 1.2))));
    lc::WorldOptions o;
    o.compute_allowed_pairs = false;
    // The robot does not matter for segments (the KR 120 chain as capsules); the environment is the shapes.
    const auto chain = laserseq::kinematics::kr120r2500pro_chain();
    const lc::World w(chain, Pose::Identity(), laserseq::kinematics::TwoMirrorScanner{}, lc::robot_capsules(chain),
                      {lc::HeadHousing{}.shape()}, env, o);
    std::vector<std::pair<Vec3, Vec3>> segs;
    for (int k = 0; k < 20000; ++k) {
      const Vec3 a(rng.uniform(-0.5, 2.5), rng.uniform(-2.0, 2.0), rng.uniform(-0.3, 2.5));
      const Vec3 d(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));
      segs.emplace_back(a, a + rng.uniform(0.05, 1.5) * d.normalized());
    }
    for (int k = 0; k < 2000; ++k) {  // axis-parallel segments too (zero direction components)
      const Vec3 a(rng.uniform(-0.5, 2.5), rng.uniform(-2.0, 2.0), rng.uniform(-0.3, 2.5));
      Vec3 b = a;
      b[k % 3] += rng.uniform(-1.5, 1.5);
      segs.emplace_back(a, b);
    }
    workload("segments", segs.size(), passes, [&](std::size_t i, Hash* h) {
      const auto r = w.segment_obstruction(segs[i].first, segs[i].second);
      if (h) h->add(r);
    });
  }
  return 0;
}
