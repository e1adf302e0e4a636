// The kernels the ladder's motion check runs at every check point, against what they stand for:
// fast_sincos2 and OpwModel::forward2 against fast_sincos and forward (to the bit, always); forward, the
// written-out pose products and TwoMirrorScanner::head_beam_direction against the Eigen expressions they
// replace (to the bit where the compiler does not fuse multiply-adds, as on x86-64 without -mfma; within
// rounding otherwise); TwoMirrorScanner::quick_solve and quick_joints against solve.

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <laserseq/core/random.hpp>
#include <laserseq/kinematics.hpp>
#include <laserseq/kinematics/detail/fast_math.hpp>
#include <laserseq/kinematics/detail/pose_math.hpp>
#include <limits>
#include <numbers>

namespace {

namespace lk = laserseq::kinematics;
namespace kd = laserseq::kinematics::detail;
using laserseq::Pose;
using laserseq::Vec3;
using Joints6 = Eigen::Matrix<double, 6, 1>;

#if defined(__FMA__) || defined(__FP_FAST_FMA)
constexpr bool kBitExact = false;  // contractions may round differently from Eigen's kernels
#else
constexpr bool kBitExact = true;
#endif

bool same(const double* a, const double* b, std::size_t n) { return std::memcmp(a, b, n * sizeof(double)) == 0; }
double max_diff(const double* a, const double* b, std::size_t n) {
  double d = 0;
  for (std::size_t i = 0; i < n; ++i) d = std::max(d, std::abs(a[i] - b[i]));
  return d;
}
// Equal to the bit where kBitExact, else within tol.
void expect_match(const double* a, const double* b, std::size_t n, double tol, const char* what) {
  if (kBitExact)
    EXPECT_TRUE(same(a, b, n)) << what << ": differs by " << max_diff(a, b, n);
  else
    EXPECT_LE(max_diff(a, b, n), tol) << what;
}

Pose random_pose(laserseq::Rng& rng) {
  Pose p = Pose::Identity();
  p.linear() = Eigen::Quaterniond(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1))
                   .normalized()
                   .toRotationMatrix();
  p.translation() = Vec3(rng.uniform(-3, 3), rng.uniform(-3, 3), rng.uniform(-3, 3));
  return p;
}

TEST(FastPaths, SincosOfTwoAnglesIsTwoSincos) {
  laserseq::Rng rng(1);
  const double inf = std::numeric_limits<double>::infinity(), nan = std::numeric_limits<double>::quiet_NaN();
  const double special[] = {0.0, -0.0, 1e-300, -1e-300, std::numbers::pi, -std::numbers::pi / 2, 99999.0, 1e5,
                            -1e5, 1e6, 1e300, inf, -inf, nan};
  auto check = [](double x0, double x1) {
    double s0, c0, s1, c1, a0, b0, a1, b1;
    kd::fast_sincos2(x0, x1, s0, c0, s1, c1);
    kd::fast_sincos(x0, a0, b0);
    kd::fast_sincos(x1, a1, b1);
    const double got[4] = {s0, c0, s1, c1}, want[4] = {a0, b0, a1, b1};
    EXPECT_TRUE(same(got, want, 4)) << x0 << ", " << x1;
  };
  for (double x : special)
    for (double y : special) check(x, y);
  for (int i = 0; i < 200000; ++i) {
    const double scale = std::exp(rng.uniform(-20, 12));
    check(rng.uniform(-1, 1) * scale, rng.uniform(-4, 4));
  }
}

TEST(FastPaths, ForwardOfTwoJointVectorsIsTwoForwards) {
  const auto robot = lk::kuka_kr120r2500pro();
  laserseq::Rng rng(2);
  for (int i = 0; i < 100000; ++i) {
    Joints6 a, b;
    for (int j = 0; j < 6; ++j) {
      a[j] = rng.uniform(-3.5, 3.5);
      b[j] = rng.uniform(-7, 7);
    }
    if (i % 50 == 0) b[i % 6] = 3e5;  // the large-angle fall-back
    if (i % 70 == 0) a[4] = 0.0;      // the wrist singularity
    Pose pa, pb;
    robot.forward2(a, b, pa, pb);
    const Pose ra = robot.forward(a), rb = robot.forward(b);
    ASSERT_TRUE(same(pa.matrix().data(), ra.matrix().data(), 16)) << i;
    ASSERT_TRUE(same(pb.matrix().data(), rb.matrix().data(), 16)) << i;
  }
}

// The forward kinematics as committed before it was written out: Eigen's comma initialisers and product.
Pose eigen_forward(const lk::OpwParameters& p, const Joints6& q) {
  double t[6];
  for (int i = 0; i < 6; ++i) t[i] = q[i] * p.signs[i] - p.offsets[i];
  double s1, c1, s2, c2, s23, c23, s4, c4, s5, c5, s6, c6;
  kd::fast_sincos(t[0], s1, c1);
  kd::fast_sincos(t[1], s2, c2);
  kd::fast_sincos(t[1] + t[2], s23, c23);
  kd::fast_sincos(t[3], s4, c4);
  kd::fast_sincos(t[4], s5, c5);
  kd::fast_sincos(t[5], s6, c6);
  const double cx1 = p.c2 * s2 + p.c3 * s23 + p.a2 * c23 + p.a1;
  const double cz1 = p.c2 * c2 + p.c3 * c23 - p.a2 * s23;
  Eigen::Matrix3d r0c;
  r0c << c1 * c23, -s1, c1 * s23, s1 * c23, c1, s1 * s23, -s23, 0.0, c23;
  Eigen::Matrix3d rce;
  rce << c4 * c5 * c6 - s4 * s6, -c4 * c5 * s6 - s4 * c6, c4 * s5, s4 * c5 * c6 + c4 * s6, -s4 * c5 * s6 + c4 * c6,
      s4 * s5, -s5 * c6, s5 * s6, c5;
  const Eigen::Matrix3d r = r0c * rce;
  const Vec3 wc(cx1 * c1 - p.b * s1, cx1 * s1 + p.b * c1, cz1 + p.c1);
  return kd::make_pose(r, wc + p.c4 * r.col(2));
}

TEST(FastPaths, ForwardIsTheEigenFormula) {
  const auto robot = lk::kuka_kr120r2500pro();
  laserseq::Rng rng(3);
  for (int i = 0; i < 100000; ++i) {
    Joints6 q;
    for (int j = 0; j < 6; ++j) q[j] = rng.uniform(-3.5, 3.5);
    if (i % 40 == 0) q[i % 6] = 0.0;
    const Pose a = robot.forward(q), b = eigen_forward(robot.parameters(), q);
    expect_match(a.matrix().data(), b.matrix().data(), 16, 1e-14, "forward");
    if (::testing::Test::HasFailure()) return;
  }
}

TEST(FastPaths, PoseProductsAreTheEigenExpressions) {
  laserseq::Rng rng(4);
  for (int i = 0; i < 100000; ++i) {
    const Pose a = random_pose(rng), b = random_pose(rng);
    const Eigen::Matrix3d m = random_pose(rng).linear(), fr = a.linear();
    const Vec3 v(rng.uniform(-2, 2), rng.uniform(-2, 2), rng.uniform(-2, 2));
    const Pose ab = a * b, c = kd::compose(a, b);
    expect_match(ab.matrix().data(), c.matrix().data(), 16, 1e-14, "compose");
    const Vec3 e1 = m * v, g1 = kd::mul_eigen3(m, v);
    expect_match(e1.data(), g1.data(), 3, 1e-14, "mul_eigen3");
    const Vec3 e2 = fr * v, g2 = kd::rotate_eigen3(a, v);
    expect_match(e2.data(), g2.data(), 3, 1e-14, "rotate_eigen3");
    const Vec3 e3 = m.transpose() * v, g3 = kd::mul_transposed_eigen3(m, v);
    expect_match(e3.data(), g3.data(), 3, 1e-14, "mul_transposed_eigen3");
    const Vec3 e4 = a * v, g4 = kd::transform_eigen3(a, v);
    expect_match(e4.data(), g4.data(), 3, 1e-14, "transform_eigen3");
    const Vec3 e5 = fr.transpose() * (v - a.translation()), g5 = kd::inverse_transform_eigen3(a, v);
    expect_match(e5.data(), g5.data(), 3, 1e-14, "inverse_transform_eigen3");
    if (::testing::Test::HasFailure()) return;
  }
}

TEST(FastPaths, HeadBeamDirectionIsTheBeamAxis) {
  const lk::TwoMirrorScanner head;
  laserseq::Rng rng(5);
  for (int i = 0; i < 100000; ++i) {
    const Eigen::Vector3d u(rng.uniform(-0.2, 0.2), rng.uniform(-0.2, 0.2), rng.uniform(-0.05, 0.05));
    const Vec3 d = head.head_beam_direction(u), e = head.head_beam(u).linear().col(2);
    expect_match(d.data(), e.data(), 3, 1e-15, "head_beam_direction");
    if (::testing::Test::HasFailure()) return;
  }
}

// quick_solve says what solve says (or that it cannot tell, near a mirror limit), and its direction is the
// solved beam's within the bound it states; quick_joints are solve's within a few ulp.
void check_quick(const lk::TwoMirrorScanner& head, std::uint64_t seed) {
  using Kind = lk::TwoMirrorScanner::QuickSolution::Kind;
  laserseq::Rng rng(seed);
  const auto& lim = head.limits();
  std::size_t ok = 0, out = 0, unsure = 0, unsure_far = 0;
  double worst = 0, worst_u = 0;
  for (int i = 0; i < 300000; ++i) {
    Vec3 p;
    const bool near_limit = i % 3 == 0;
    if (near_limit) {  // the focus of joints at (or a hair from) a limit
      Eigen::Vector3d u;
      for (int j = 0; j < 3; ++j) {
        const double at = rng.below(2) ? lim.lower[j] : lim.upper[j];
        u[j] = at + rng.uniform(-1, 1) * std::exp(rng.uniform(-60, -2));
      }
      p = head.head_beam(u).translation();
    } else {
      p = Vec3(rng.uniform(-0.3, 0.3), rng.uniform(-0.3, 0.3), rng.uniform(-0.1, 0.8));
    }
    const auto q = head.quick_solve(p);
    const auto s = head.solve(p);
    if (q.kind == Kind::kUnsure) {
      ++unsure;
      unsure_far += near_limit ? 0 : 1;
      continue;
    }
    ASSERT_EQ(q.kind == Kind::kOk, s.ok()) << "point " << p.transpose();
    if (!s.ok()) {
      ++out;
      continue;
    }
    ++ok;
    worst = std::max(worst, (q.direction / q.scale - head.head_beam_direction(s.u)).cwiseAbs().maxCoeff());
    EXPECT_NEAR(q.direction.norm(), q.scale, 1e-12 * q.scale);
    worst_u = std::max(worst_u, (head.quick_joints(p) - s.u).cwiseAbs().maxCoeff());
  }
  std::printf("  %zu in range, %zu out, %zu unsure (%zu away from a limit); direction within %.2g, joints within %.2g\n",
              ok, out, unsure, unsure_far, worst, worst_u);
  EXPECT_LE(worst, lk::TwoMirrorScanner::kQuickDirectionError);
  EXPECT_LE(worst_u, 1e-15);
  EXPECT_GT(ok, 10000u);
  EXPECT_GT(out, 10000u);
  EXPECT_EQ(unsure_far, 0u);
}

TEST(FastPaths, QuickSolveTellsWhatSolveTells) {
  check_quick(lk::TwoMirrorScanner{}, 6);
  lk::TwoMirrorScannerParameters p;
  p.mirror_spacing = 0.07;
  p.working_distance = 0.9;
  p.limits.lower = Eigen::Vector3d(-0.3, -0.1, -0.02);
  p.limits.upper = Eigen::Vector3d(0.05, 0.35, 0.1);
  check_quick(lk::TwoMirrorScanner(p), 7);
}

#if defined(__GNUC__) && !defined(LASERSEQ_NO_VECTOR_EXTENSIONS)
TEST(FastPaths, QuickSolveOfTwoPointsIsTwoQuickSolves) {
  using Kind = lk::TwoMirrorScanner::QuickSolution::Kind;
  using V = kd::Double2;
  const lk::TwoMirrorScanner head;
  const auto& lim = head.limits();
  laserseq::Rng rng(8);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (int i = 0; i < 200000; ++i) {
    Vec3 p[2];
    for (int l = 0; l < 2; ++l) {
      if ((i + l) % 3 == 0) {
        Eigen::Vector3d u;
        for (int j = 0; j < 3; ++j)
          u[j] = (rng.below(2) ? lim.lower[j] : lim.upper[j]) + rng.uniform(-1, 1) * std::exp(rng.uniform(-60, -2));
        p[l] = head.head_beam(u).translation();
      } else {
        p[l] = Vec3(rng.uniform(-0.3, 0.3), rng.uniform(-0.3, 0.3), rng.uniform(-0.1, 0.8));
      }
      if (i % 97 == l) p[l].x() = nan;
    }
    const auto two = head.quick_solve2(V{p[0].x(), p[1].x()}, V{p[0].y(), p[1].y()}, V{p[0].z(), p[1].z()});
    for (int l = 0; l < 2; ++l) {
      const auto one = head.quick_solve(p[l]);
      ASSERT_EQ(one.kind, two.kind[l]) << i;
      if (one.kind != Kind::kOk) continue;
      const double a[4] = {one.direction.x(), one.direction.y(), one.direction.z(), one.scale};
      const double b[4] = {two.dx[l], two.dy[l], two.dz[l], two.scale[l]};
      ASSERT_TRUE(same(a, b, 4)) << i;
    }
  }
}
#endif

TEST(FastPaths, QuickSolveOfPointsNotInFront) {
  using Kind = lk::TwoMirrorScanner::QuickSolution::Kind;
  const lk::TwoMirrorScanner head;
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  for (const Vec3& p : {Vec3(0, 0, 0), Vec3(0, 0, -0.5), Vec3(0.01, 0.02, -1e-9), Vec3(nan, 0, 0.5),
                        Vec3(0, inf, 0.5), Vec3(0, 0, inf)}) {
    EXPECT_EQ(head.quick_solve(p).kind, Kind::kOut) << p.transpose();
    EXPECT_FALSE(head.solve(p).ok());
  }
}

}  // namespace
