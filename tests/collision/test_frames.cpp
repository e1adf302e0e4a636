// The type-erased robot and scanner of the collision world: their frames are the models' own, bit for bit,
// whatever the model (an OPW robot, a serial chain with a prismatic joint, a model of one's own), and the
// rest offsets that robot_capsules spans are the link frames at q = 0.
#include <gtest/gtest.h>

#include <array>
#include <laserseq/collision/frames.hpp>
#include <laserseq/collision/robot.hpp>
#include <laserseq/core/error.hpp>
#include <laserseq/core/random.hpp>
#include <laserseq/kinematics/opw_chain.hpp>
#include <laserseq/kinematics/robots.hpp>
#include <laserseq/kinematics/scanner.hpp>
#include <string>
#include <variant>
#include <vector>

#include "collision/collision_test_util.hpp"

namespace laserseq::collision {
namespace {

// Bitwise equality of two poses.
bool same(const Pose& a, const Pose& b) { return a.matrix() == b.matrix(); }

template <class R>
typename R::Joints random_joints(const R& robot, Rng& rng) {
  typename R::Joints q;
  for (int j = 0; j < R::kDof; ++j) q[j] = rng.uniform(robot.limits().lower[j], robot.limits().upper[j]);
  return q;
}

// The erased robot's frames and flange are the model's, for every kind of model.
template <class R>
void expect_frames_of(const R& robot, std::uint64_t seed) {
  const RobotLinks links(robot);
  ASSERT_EQ(links.dof(), R::kDof);
  ASSERT_EQ(links.links(), R::kLinks);
  EXPECT_TRUE(same(links.tip(), Pose(robot.tip())));
  EXPECT_EQ(links.lower_limits(), Eigen::VectorXd(robot.limits().lower));
  EXPECT_EQ(links.upper_limits(), Eigen::VectorXd(robot.limits().upper));
  Rng rng(seed);
  std::vector<Pose> got(static_cast<std::size_t>(R::kLinks));
  for (int k = 0; k < 200; ++k) {
    const typename R::Joints q = random_joints(robot, rng);
    const auto expect = robot.link_frames(q);
    links.frames(q.data(), got.data());
    for (std::size_t i = 0; i < got.size(); ++i) ASSERT_TRUE(same(got[i], expect[i])) << k << " " << i;
    ASSERT_TRUE(same(links.flange(q.data()), expect.back() * robot.tip())) << k;
    // The contract: forward is the last link frame times the tip.
    ASSERT_LE((links.flange(q.data()).matrix() - Pose(robot.forward(q)).matrix()).cwiseAbs().maxCoeff(), 1e-9) << k;
  }
}

TEST(RobotLinks, FramesAreTheOpwModels) {
  expect_frames_of(kinematics::kuka_kr120r2500pro(), 1);
  const RobotLinks links(kinematics::kuka_kr120r2500pro());
  EXPECT_EQ(links.link_names(), std::vector<std::string>(kKr120LinkNames.begin(), kKr120LinkNames.end()));
  // Other OPW robots too.
  for (const auto& set : kinematics::opw_parameter_sets())
    expect_frames_of(kinematics::OpwModel(set.parameters, kinematics::JointLimits<6>::symmetric(3.0, 1.0)), 2);
}

TEST(RobotLinks, FramesAreTheChainsWithAPrismaticJoint) {
  const auto track = testing::kr120_on_track();
  expect_frames_of(track, 3);
  const RobotLinks links(track);
  const std::vector<std::string> names{"link_0", "link_1", "link_2", "link_3", "link_4", "link_5", "link_6", "link_7"};
  EXPECT_EQ(links.link_names(), names);
  // For a chain the flange is forward itself, bit for bit.
  Rng rng(4);
  for (int k = 0; k < 100; ++k) {
    const auto q = random_joints(track, rng);
    ASSERT_TRUE(same(links.flange(q.data()), track.forward(q)));
  }
  // Names given with the robot; a wrong count is an error.
  EXPECT_EQ(RobotLinks(track, testing::track_link_names()).link_names()[0], "rail");
  EXPECT_THROW((void)RobotLinks(track, {"a", "b"}), Error);
}

// A model of one's own: a linear axis carrying a turntable (the concept's example), no chain, no names.
struct TrackAndTurntable {
  static constexpr int kDof = 2, kLinks = 3;
  using Joints = Eigen::Matrix<double, 2, 1>;
  kinematics::JointLimits<2> lim = kinematics::JointLimits<2>::symmetric(2.0, 1.0);
  const kinematics::JointLimits<2>& limits() const noexcept { return lim; }
  std::array<Pose, 3> link_frames(const Joints& q) const noexcept {
    std::array<Pose, 3> f;
    f[0] = Pose::Identity();
    f[1] = Pose(Eigen::Translation3d(q[0], 0, 0.5));
    f[2] = f[1] * Eigen::AngleAxisd(q[1], Vec3::UnitZ());
    return f;
  }
  Pose tip() const noexcept { return Pose(Eigen::Translation3d(0.2, 0, 0.1)); }
  Pose forward(const Joints& q) const noexcept { return link_frames(q).back() * tip(); }
};
static_assert(kinematics::LinkFrameModel<TrackAndTurntable>);
static_assert(!kinematics::NamedLinkFrameModel<TrackAndTurntable>);

TEST(RobotLinks, FramesAreAModelOfOnesOwn) {
  expect_frames_of(TrackAndTurntable{}, 5);
  const RobotLinks links(TrackAndTurntable{});
  // Rest offsets: the next link's origin at q = 0 in the link's frame, the flange for the last.
  ASSERT_EQ(links.rest_offsets().size(), 3u);
  EXPECT_TRUE(links.rest_offsets()[0].isApprox(Vec3(0, 0, 0.5), 1e-15));
  EXPECT_TRUE(links.rest_offsets()[1].isZero(1e-15));
  EXPECT_TRUE(links.rest_offsets()[2].isApprox(Vec3(0.2, 0, 0.1), 1e-15));
  // Its capsules: a capsule along the post, a sphere at the table's centre, a capsule to the flange.
  const RobotGeometry g = robot_capsules(TrackAndTurntable{}, std::array{0.1, 0.2, 0.05});
  ASSERT_EQ(g.links.size(), 3u);
  EXPECT_EQ(g.links[0][0].name, "link_0");
  EXPECT_TRUE(std::holds_alternative<Capsule>(g.links[0][0].geometry));
  EXPECT_TRUE(std::holds_alternative<Sphere>(g.links[1][0].geometry));
  EXPECT_NEAR(std::get<Capsule>(g.links[2][0].geometry).length, std::hypot(0.2, 0.1), 1e-15);
}

// A model that hides its chain: its rest offsets come from the link frames at q = 0, which equal (to
// rounding) the joint origins a chain gives directly.
struct OpwWithoutChain {
  kinematics::OpwModel m = kinematics::kuka_kr120r2500pro();
  static constexpr int kDof = 6, kLinks = 7;
  using Joints = kinematics::OpwModel::Joints;
  const kinematics::JointLimits<6>& limits() const noexcept { return m.limits(); }
  std::array<Pose, 7> link_frames(const Joints& q) const noexcept { return m.link_frames(q); }
  const Pose& tip() const noexcept { return m.tip(); }
  Pose forward(const Joints& q) const noexcept { return m.forward(q); }
};

TEST(RobotLinks, RestOffsetsAreTheLinkFramesAtZero) {
  const RobotLinks direct(kinematics::kuka_kr120r2500pro()), from_frames(OpwWithoutChain{});
  const auto chain = kinematics::kuka_kr120r2500pro().chain();
  for (std::size_t i = 0; i < 7; ++i) {
    const Vec3 expect = i < 6 ? Vec3(chain.joints()[i].origin.translation()) : Vec3(chain.tip().translation());
    EXPECT_EQ(direct.rest_offsets()[i], expect) << i;  // the chain's own numbers
    EXPECT_LE((from_frames.rest_offsets()[i] - expect).norm(), 1e-15) << i;
  }
  // The track's rail: to the prismatic joint's origin (where the carriage starts at q = 0).
  const RobotLinks track(testing::kr120_on_track());
  EXPECT_EQ(track.rest_offsets()[0], Vec3(0, 0, testing::kCarriageHeight));
  EXPECT_EQ(track.rest_offsets()[1], Vec3(0, 0, kinematics::kr120r2500pro_parameters().c1));
}

// A scanner of one's own without head_beam: the head frame's beam is mount⁻¹ · beam.
struct TiltedHead {
  static constexpr int kDof = 1;
  using Joints = Eigen::Matrix<double, 1, 1>;
  kinematics::JointLimits<1> lim = kinematics::JointLimits<1>::symmetric(0.3, 1.0);
  const kinematics::JointLimits<1>& limits() const noexcept { return lim; }
  Pose mount() const noexcept { return testing::pose(0.01, 0.02, 0.15, 0.1, -0.2, 0.3); }
  Pose beam(const Joints& u) const noexcept {
    return mount() * Pose(Eigen::AngleAxisd(u[0], Vec3::UnitX())) * Pose(Eigen::Translation3d(0, 0, 0.4));
  }
  kinematics::ScanSolution<1> solve(const Vec3&) const noexcept { return {}; }
};
static_assert(kinematics::ScannerModel<TiltedHead>);

TEST(ScannerFrames, AreTheScannersFrames) {
  const kinematics::TwoMirrorScanner s;
  const ScannerFrames f(s);
  EXPECT_EQ(f.dof(), 3);
  EXPECT_TRUE(same(f.mount(), s.mount()));
  Rng rng(6);
  for (int k = 0; k < 200; ++k) {
    const Eigen::Vector3d u(rng.uniform(-0.17, 0.17), rng.uniform(-0.17, 0.17), rng.uniform(-0.05, 0.05));
    ASSERT_TRUE(same(f.beam(u.data()), s.beam(u)));
    ASSERT_TRUE(same(f.head_beam(u.data()), s.head_beam(u)));
  }
  const TiltedHead t;
  const ScannerFrames tf(t);
  EXPECT_EQ(tf.dof(), 1);
  for (const double a : {-0.3, 0.0, 0.2}) {
    const Eigen::Matrix<double, 1, 1> u(a);
    EXPECT_TRUE(same(tf.beam(u.data()), t.beam(u)));
    EXPECT_LE((tf.head_beam(u.data()).matrix() - (t.mount().inverse(Eigen::Isometry) * t.beam(u)).matrix())
                  .cwiseAbs()
                  .maxCoeff(),
              1e-15);
  }
}

}  // namespace
}  // namespace laserseq::collision
