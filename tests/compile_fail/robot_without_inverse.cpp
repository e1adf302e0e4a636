// Must not compile: a robot model without an inverse, carried as the scanner's robot. The error must name the
// RobotModel requirement in its first lines.
#include <Eigen/Geometry>
#include <laserseq/kinematics/scanner.hpp>
#include <laserseq/kinematics/system.hpp>

struct ForwardOnly {
  static constexpr int kDof = 6;
  using Joints = Eigen::Matrix<double, 6, 1>;
  using Solutions = laserseq::kinematics::SolutionSet<6, 8>;
  laserseq::kinematics::JointLimits<6> lim;
  const laserseq::kinematics::JointLimits<6>& limits() const noexcept { return lim; }
  laserseq::Pose forward(const Joints&) const noexcept { return laserseq::Pose::Identity(); }
};

int main() {
  laserseq::kinematics::RemoteLaserSystem<ForwardOnly, laserseq::kinematics::TwoMirrorScanner> sys(
      ForwardOnly{}, laserseq::kinematics::TwoMirrorScanner{});
  return sys.kDof == 9 ? 0 : 1;
}
