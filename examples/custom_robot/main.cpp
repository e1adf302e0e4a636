// Plugs an integrator's own robot model (a gantry, not an OPW arm) into the 9-DOF remote laser system:
// for one kerf point and a few redundancy samples (travel angle, work angle, rotation about the beam,
// mirrors, focus) it solves the system's inverse and checks every solution with the forward kinematics.

#include <cstdio>
#include <laserseq/kinematics.hpp>
#include <numbers>

#include "gantry_robot.hpp"

int main() {
  using namespace laserseq::kinematics;
  const double deg = std::numbers::pi / 180;

  // The gantry's base frame is 2 m above the floor; the head is the generic remote cutting head.
  const laserseq::Pose world_T_base(Eigen::Translation3d(0.0, 0.0, 2.0));
  const RemoteLaserSystem system(example::GantryRobot(0.25), TwoMirrorScanner{}, world_T_base);

  // A kerf point on a horizontal sheet at floor level + 0.3 m, cutting along +x.
  laserseq::Pose kerf = laserseq::Pose::Identity();
  kerf.translation() = Eigen::Vector3d(1.5, 0.2, 0.3);

  std::printf("%8s %8s %8s %8s %8s %8s | %9s %14s\n", "travel", "work", "Z_R", "phi1", "phi2", "delta", "solutions",
              "max error (m)");
  struct Sample {
    Incidence angles;
    Eigen::Vector3d u;
  };
  const Sample samples[] = {
      {{0.0, 0.0, 0.0}, {0.0, 0.0, 0.0}},
      {{5 * deg, 0.0, 30 * deg}, {4 * deg, -2 * deg, 0.01}},
      {{-3 * deg, 6 * deg, -90 * deg}, {-8 * deg, 7 * deg, -0.03}},
      {{0.0, -6 * deg, 170 * deg}, {9 * deg, 9 * deg, 0.045}},
  };
  example::GantryRobot::Solutions sols;
  for (const auto& s : samples) {
    sols.clear();
    const laserseq::Pose spot = beam_frame(kerf, s.angles);
    const int n = system.inverse(spot, s.u, sols);
    double worst = 0;
    for (const auto& q : sols) {
      const auto q9 = system.compose(q, s.u);
      worst = std::max(worst, (system.forward(q9).translation() - spot.translation()).norm());
    }
    std::printf("%8.2f %8.2f %8.2f %8.2f %8.2f %8.4f | %9d %14.2e\n", s.angles.travel / deg, s.angles.work / deg,
                s.angles.rotation / deg, s.u[0] / deg, s.u[1] / deg, s.u[2], n, worst);
  }
  return 0;
}
