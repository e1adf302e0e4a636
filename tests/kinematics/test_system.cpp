// The 9-DOF remote laser system: inverse → forward round trips, incidence angles, scanner vs robot speed.

#include <gtest/gtest.h>

#include <cmath>
#include <laserseq/core/random.hpp>
#include <laserseq/kinematics.hpp>
#include <numbers>

namespace {

namespace lk = laserseq::kinematics;
using laserseq::Pose;
using laserseq::Rng;
using laserseq::Vec3;
using System = lk::RemoteLaserSystem<lk::OpwModel, lk::TwoMirrorScanner>;
constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180;

double angle_between(const Pose& a, const Pose& b) {
  return Eigen::AngleAxisd(a.linear().transpose() * b.linear()).angle();
}

System make_system() {
  Pose base = Pose::Identity();
  base.translation() = Vec3(-1.0, 0.5, 0.2);
  base.linear() = Eigen::AngleAxisd(0.3, Vec3::UnitZ()).toRotationMatrix();
  return System(lk::kuka_kr120r2500pro(), lk::TwoMirrorScanner{}, base);
}

TEST(RemoteLaserSystem, ComposesNineJoints) {
  const auto sys = make_system();
  static_assert(System::kDof == 9);
  Eigen::Matrix<double, 6, 1> q;
  q << 1, 2, 3, 4, 5, 6;
  const auto q9 = System::compose(q, Eigen::Vector3d(7, 8, 9));
  EXPECT_EQ(System::robot_joints(q9), q);
  EXPECT_EQ(System::scanner_joints(q9), Eigen::Vector3d(7, 8, 9));
  EXPECT_DOUBLE_EQ(sys.limits().upper[8], 0.05);
  EXPECT_DOUBLE_EQ(sys.limits().upper[3], 350 * kDeg);
}

TEST(RemoteLaserSystem, InverseForwardRoundTrip) {
  const auto sys = make_system();
  Rng rng(9);
  System::RobotSolutions sols;
  for (int i = 0; i < 10000; ++i) {
    System::Config q9;
    for (int j = 0; j < 9; ++j) q9[j] = rng.uniform(sys.limits().lower[j], sys.limits().upper[j]);
    const Pose spot = sys.forward(q9);
    const Eigen::Vector3d u = System::scanner_joints(q9);
    sols.clear();
    ASSERT_GT(sys.inverse(spot, u, sols), 0);
    bool found = false;
    for (const auto& s : sols) {
      const Pose back = sys.forward(System::compose(s, u));
      ASSERT_LT((back.translation() - spot.translation()).norm(), 1e-9);
      ASSERT_LT(angle_between(back, spot), 1e-9);
      found |= (s - System::robot_joints(q9)).lpNorm<Eigen::Infinity>() < 1e-8;
    }
    // At the wrist singularity only a4 + a6 is defined: the original is not recoverable there.
    if (std::abs(std::sin(q9[4])) > 1e-4) {
      ASSERT_TRUE(found) << q9.transpose();
    }
  }
}

TEST(RemoteLaserSystem, SpotOnAKerfPointWithGivenIncidence) {
  const auto sys = make_system();
  // A kerf point on a sheet tilted by 20° about x, cutting along the tilted x.
  Pose kerf = Pose::Identity();
  kerf.linear() = Eigen::AngleAxisd(20 * kDeg, Vec3::UnitX()).toRotationMatrix();
  kerf.translation() = sys.base() * Vec3(1.8, 0.2, 0.2);
  Rng rng(10);
  int solved = 0;
  System::RobotSolutions sols;
  for (int i = 0; i < 2000; ++i) {
    const lk::Incidence a{rng.uniform(-6, 6) * kDeg, rng.uniform(-6, 6) * kDeg, rng.uniform(-kPi, kPi)};
    Eigen::Vector3d u;
    for (int j = 0; j < 3; ++j) u[j] = rng.uniform(sys.scanner().limits().lower[j], sys.scanner().limits().upper[j]);
    const Pose spot = lk::beam_frame(kerf, a);
    sols.clear();
    sys.inverse(spot, u, sols);
    solved += sols.empty() ? 0 : 1;
    for (const auto& s : sols) {
      const auto q9 = System::compose(s, u);
      const Pose f = sys.forward(q9);
      ASSERT_LT((f.translation() - kerf.translation()).norm(), 1e-9);
      const auto b = sys.incidence(q9, kerf);
      ASSERT_NEAR(b.travel, a.travel, 1e-9);
      ASSERT_NEAR(b.work, a.work, 1e-9);
      ASSERT_NEAR(std::remainder(b.rotation - a.rotation, 2 * kPi), 0.0, 1e-9);
    }
  }
  EXPECT_GT(solved, 1000);
}

TEST(Incidence, AnglesRoundTripAndConventions) {
  Rng rng(12);
  for (int i = 0; i < 10000; ++i) {
    Pose kerf = Pose::Identity();
    kerf.linear() = Eigen::Quaterniond(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1))
                        .normalized()
                        .toRotationMatrix();
    const lk::Incidence a{rng.uniform(-1.5, 1.5), rng.uniform(-1.5, 1.5), rng.uniform(-3, 3)};
    const auto b = lk::incidence_angles(kerf, lk::beam_frame(kerf, a));
    ASSERT_NEAR(b.travel, a.travel, 1e-12);
    ASSERT_NEAR(b.work, a.work, 1e-12);
    ASSERT_NEAR(b.rotation, a.rotation, 1e-12);
  }
  const Pose k = Pose::Identity();
  // Zero angles: the beam goes into the material along −normal, its x along the cutting direction.
  const Pose b0 = lk::beam_frame(k, {});
  EXPECT_LT((b0.linear().col(2) + Vec3::UnitZ()).norm(), 1e-15);
  EXPECT_LT((b0.linear().col(0) - Vec3::UnitX()).norm(), 1e-15);
  EXPECT_NEAR(lk::incidence_angle(k, b0), 0.0, 1e-15);
  // Travel angle tilts within the plane of normal and cutting direction; work angle out of it.
  const Vec3 dt = lk::beam_frame(k, {0.1, 0, 0}).linear().col(2);
  EXPECT_NEAR(dt.y(), 0.0, 1e-15);
  EXPECT_NEAR(dt.x(), -std::sin(0.1), 1e-15);
  const Vec3 dw = lk::beam_frame(k, {0, 0.1, 0}).linear().col(2);
  EXPECT_NEAR(dw.x(), 0.0, 1e-15);
  EXPECT_NEAR(dw.y(), std::sin(0.1), 1e-15);
  EXPECT_NEAR(lk::incidence_angle(k, lk::beam_frame(k, {0.1, 0, 0.7})), 0.1, 1e-14);
}

TEST(RemoteLaserSystem, ScannerJumpsAreTwoOrdersFasterThanRobotMoves) {
  const auto sys = make_system();
  System::Config q9 = System::Config::Zero();
  q9[1] = -kPi / 2;  // home pose
  q9[2] = kPi / 2;
  const double h = 1e-7;
  auto spot_speed = [&](int j) {
    System::Config a = q9, b = q9;
    a[j] += h;
    b[j] -= h;
    return (sys.forward(a).translation() - sys.forward(b).translation()).norm() / (2 * h) *
           sys.limits().max_velocity[j];
  };
  double robot = 0;
  for (int j = 0; j < 6; ++j) robot = std::max(robot, spot_speed(j));
  for (int j = 6; j < 9; ++j) EXPECT_GT(spot_speed(j), 100 * robot) << "scanner joint " << j - 5;
}

TEST(RemoteLaserSystem, InvalidBasePoseIsRejected) {
  Pose base = Pose::Identity();
  base.translation().x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(System(lk::kuka_kr120r2500pro(), lk::TwoMirrorScanner{}, base), laserseq::Error);
}

}  // namespace
