// The library's own models, and the custom robot of examples/custom_robot, through the conformance suites.

#include <cmath>
#include <laserseq/kinematics.hpp>
#include <laserseq/testing/robot_conformance.hpp>
#include <laserseq/testing/scanner_conformance.hpp>
#include <numbers>

#include "../../examples/custom_robot/gantry_robot.hpp"

namespace {

namespace lk = laserseq::kinematics;

struct Kr120Opw {
  static lk::OpwModel make() { return lk::kuka_kr120r2500pro(); }
};

// Another parameter set with test limits, Stäubli TX40 (b ≠ 0).
struct Tx40Opw {
  static lk::OpwModel make() {
    lk::JointLimits<6> l;
    const double w = 350.0 * std::numbers::pi / 180.0;
    l.lower << -3, -2.5, -2.5, -w, -2, -w;
    l.upper << 3, 2.5, 2.5, w, 2, w;
    return lk::OpwModel(lk::opw_parameter_sets()[7].parameters, l);
  }
  static constexpr int kSamples = 500;
};

struct Kr120Numeric {
  static lk::NumericIkRobot<6> make() {
    return lk::NumericIkRobot<6>(lk::kr120r2500pro_chain(), lk::NumericIkOptions{.starts = 6});
  }
  static constexpr int kSamples = 8;
  static constexpr bool kCompleteInverse = false;
};

// The example of the RobotModel concept's comment, verbatim, so that the example stays true.
struct Turntable {
  static constexpr int kDof = 1;
  using Joints = Eigen::Matrix<double, 1, 1>;
  using Solutions = laserseq::kinematics::SolutionSet<1, 2>;
  laserseq::kinematics::JointLimits<1> lim;
  const laserseq::kinematics::JointLimits<1>& limits() const noexcept { return lim; }
  laserseq::Pose forward(const Joints& q) const noexcept {
    return laserseq::Pose(Eigen::AngleAxisd(q[0], Eigen::Vector3d::UnitZ()));
  }
  int inverse(const laserseq::Pose& p, Solutions& out) const noexcept {
    const Eigen::Matrix3d r = p.linear();
    if (!p.translation().isZero(1e-12) || !r.col(2).isApprox(Eigen::Vector3d::UnitZ(), 1e-12)) return 0;
    Joints q{std::atan2(r(1, 0), r(0, 0))};
    return lim.contains(q) && out.push_back(q) ? 1 : 0;
  }
};
static_assert(laserseq::kinematics::RobotModel<Turntable>);

struct TurntableFactory {
  static Turntable make() { return Turntable{}; }
};

struct Gantry {
  static example::GantryRobot make() { return example::GantryRobot(0.25); }
};

using Robots = ::testing::Types<Kr120Opw, Tx40Opw, Kr120Numeric, Gantry, TurntableFactory>;
// The 6-joint models with a closed-form (complete) inverse.
using CompleteRobots = ::testing::Types<Kr120Opw, Tx40Opw, Gantry>;

struct DefaultHead {
  static lk::TwoMirrorScanner make() { return lk::TwoMirrorScanner{}; }
};

struct TiltedWideHead {
  static lk::TwoMirrorScanner make() {
    lk::TwoMirrorScannerParameters p;
    p.mount = laserseq::Pose(Eigen::Translation3d(0.05, -0.02, 0.3) * Eigen::AngleAxisd(0.4, laserseq::Vec3::UnitY()));
    p.mirror_spacing = 0.025;
    p.working_distance = 1.2;
    const double r = 12.5 * std::numbers::pi / 180;
    p.limits.lower = Eigen::Vector3d(-r, -r, -0.1);
    p.limits.upper = Eigen::Vector3d(r, r, 0.1);
    return lk::TwoMirrorScanner(p);
  }
};

using Scanners = ::testing::Types<DefaultHead, TiltedWideHead>;

}  // namespace

// GoogleTest pastes the suite name into hidden identifiers: instantiate inside the suites' namespace.
namespace laserseq::testing {
INSTANTIATE_TYPED_TEST_SUITE_P(Library, RobotConformance, Robots);
INSTANTIATE_TYPED_TEST_SUITE_P(Library, CompleteInverseConformance, CompleteRobots);
INSTANTIATE_TYPED_TEST_SUITE_P(Library, ScannerConformance, Scanners);
}  // namespace laserseq::testing
