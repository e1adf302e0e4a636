// Link frames (LinkFrameModel): the OPW model's are its equivalent chain's, bit for bit, for every parameter
// set; its flange is the last link frame times the tip; for the KR 120 they and the link names are the
// URDF's. The models that ought to satisfy the concepts do, and the concept's example compiles.

#include <gtest/gtest.h>

#include <array>
#include <laserseq/core/error.hpp>
#include <laserseq/core/random.hpp>
#include <laserseq/kinematics/concepts.hpp>
#include <laserseq/kinematics/opw.hpp>
#include <laserseq/kinematics/opw_chain.hpp>
#include <laserseq/kinematics/robots.hpp>
#include <laserseq/kinematics/serial_chain.hpp>
#include <string>
#include <tuple>
#include <vector>

#include "random_joints.hpp"
#include "urdf_chain.hpp"

namespace {

namespace lk = laserseq::kinematics;
using laserseq::Pose;
using laserseq::Rng;
using laserseq::kinematics::testing::Q6;
using laserseq::kinematics::testing::random_q6;

static_assert(lk::LinkFrameModel<lk::OpwModel>);
static_assert(lk::NamedLinkFrameModel<lk::OpwModel>);
static_assert(lk::OpwModel::kLinks == 7);
static_assert(lk::LinkFrameModel<lk::SerialChain<6>>);
static_assert(lk::LinkFrameModel<lk::SerialChain<7>>);
static_assert(lk::SerialChain<7>::kLinks == 8);
static_assert(!lk::NamedLinkFrameModel<lk::SerialChain<6>>);

// The concept's example.
struct TrackAndTurntable {
  static constexpr int kDof = 2, kLinks = 3;
  using Joints = Eigen::Matrix<double, 2, 1>;
  laserseq::kinematics::JointLimits<2> lim;
  const laserseq::kinematics::JointLimits<2>& limits() const noexcept { return lim; }
  std::array<laserseq::Pose, 3> link_frames(const Joints& q) const noexcept {
    std::array<laserseq::Pose, 3> f;
    f[0] = laserseq::Pose::Identity();                                // the rail
    f[1] = laserseq::Pose(Eigen::Translation3d(q[0], 0, 0.5));        // the carriage
    f[2] = f[1] * Eigen::AngleAxisd(q[1], Eigen::Vector3d::UnitZ());  // the table
    return f;
  }
  laserseq::Pose tip() const noexcept { return laserseq::Pose(Eigen::Translation3d(0, 0, 0.1)); }
  laserseq::Pose forward(const Joints& q) const noexcept { return link_frames(q).back() * tip(); }
};
static_assert(laserseq::kinematics::LinkFrameModel<TrackAndTurntable>);

double max_diff(const Pose& a, const Pose& b) { return (a.matrix() - b.matrix()).cwiseAbs().maxCoeff(); }

TEST(OpwLinkFrames, AreTheEquivalentChainsForEveryParameterSet) {
  Rng rng(7);
  const auto limits = lk::JointLimits<6>::symmetric(4.0, 1.0);
  for (const auto& set : lk::opw_parameter_sets()) {
    const lk::OpwModel model(set.parameters, limits);
    const lk::SerialChain<6> chain = lk::opw_chain(set.parameters, limits);
    EXPECT_EQ(max_diff(model.tip(), chain.tip()), 0.0) << set.name;
    for (int k = 0; k < 300; ++k) {
      const Q6 q = random_q6(rng, 4.0);
      const auto a = model.link_frames(q), b = chain.link_frames(q);
      static_assert(std::tuple_size_v<decltype(a)> == 7);
      for (std::size_t i = 0; i < a.size(); ++i) ASSERT_EQ(a[i].matrix(), b[i].matrix()) << set.name << " " << k;
      // forward (the closed form) is the last link frame times the tip.
      ASSERT_LE(max_diff(model.forward(q), a.back() * model.tip()), 1e-9) << set.name << " " << k;
      EXPECT_EQ(a[0].matrix(), Pose::Identity().matrix());
    }
  }
}

TEST(OpwLinkFrames, Kr120FramesAndNamesAreTheUrdfs) {
  const std::string urdf_file = std::string(LASERSEQ_SHARED_DATA_DIR) + "/robots/kuka_kr120r2500pro/kr120r2500pro.urdf";
  const auto urdf = laserseq::test::urdf_chain<6>(urdf_file, "base_link", "tool0", lk::kr120r2500pro_limits());
  const lk::OpwModel robot = lk::kuka_kr120r2500pro();
  Rng rng(8);
  for (int k = 0; k < 300; ++k) {
    const Q6 q = random_q6(rng);
    const auto a = robot.link_frames(q), b = urdf.link_frames(q);
    for (std::size_t i = 0; i < a.size(); ++i) ASSERT_LE(max_diff(a[i], b[i]), 1e-12) << k << " " << i;
    // The URDF writes tool0's rotation as π/2 to 12 digits: 1e-11 is the file's precision.
    ASSERT_LE(max_diff(a.back() * robot.tip(), urdf.forward(q)), 1e-11) << k;
  }
  // The moving joints' child links, after the root: the URDF's names.
  std::vector<std::string> names{"base_link"};
  for (const auto& j : laserseq::test::read_urdf_joints(urdf_file))
    if (j.type != "fixed") names.push_back(j.child);
  const auto given = lk::OpwModel::link_names();
  ASSERT_EQ(names.size(), given.size());
  for (std::size_t i = 0; i < names.size(); ++i) EXPECT_EQ(given[i], names[i]);
}

TEST(OpwLinkFrames, ConstructionErrorsAreUnchanged) {
  lk::OpwParameters p = lk::kr120r2500pro_parameters();
  p.c2 = -1;
  try {
    (void)lk::OpwModel(p, lk::kr120r2500pro_limits());
    ADD_FAILURE();
  } catch (const laserseq::Error& e) {
    EXPECT_NE(std::string(e.what()).find("OpwParameters: c2"), std::string::npos) << e.what();
  }
  auto limits = lk::kr120r2500pro_limits();
  limits.max_velocity[2] = 0;
  try {
    (void)lk::OpwModel(lk::kr120r2500pro_parameters(), limits);
    ADD_FAILURE();
  } catch (const laserseq::Error& e) {
    EXPECT_NE(std::string(e.what()).find("OpwModel limits"), std::string::npos) << e.what();
  }
  try {
    (void)lk::opw_chain(lk::kr120r2500pro_parameters(), limits);
    ADD_FAILURE();
  } catch (const laserseq::Error& e) {
    EXPECT_NE(std::string(e.what()).find("SerialChain limits"), std::string::npos) << e.what();
  }
}

TEST(SerialChainLinkFrames, TipIsTheLastFrameTimesTheTip) {
  // A prismatic track under the KR 120's chain: forward is link_frames.back() * tip(), bit for bit.
  const auto arm = lk::kr120r2500pro_chain();
  std::array<lk::ChainJoint, 7> j;
  j[0].type = lk::JointType::kPrismatic;
  j[0].axis = Eigen::Vector3d::UnitX();
  for (std::size_t i = 0; i < 6; ++i) j[i + 1] = arm.joints()[i];
  const lk::SerialChain<7> track(j, arm.tip(), lk::JointLimits<7>::symmetric(3.0, 1.0));
  Rng rng(9);
  for (int k = 0; k < 300; ++k) {
    Eigen::Matrix<double, 7, 1> q;
    for (int i = 0; i < 7; ++i) q[i] = rng.uniform(-3, 3);
    const auto f = track.link_frames(q);
    ASSERT_EQ((f.back() * track.tip()).matrix(), track.forward(q).matrix()) << k;
    // The track only translates the arm.
    const auto g = arm.link_frames(q.tail<6>());
    const Pose carriage(Eigen::Translation3d(q[0], 0, 0));
    for (std::size_t i = 1; i < f.size(); ++i) ASSERT_LE(max_diff(f[i], carriage * g[i - 1]), 1e-12) << k << " " << i;
  }
}

}  // namespace
