// A consumer of the installed collision module: an STL round trip and a world with a box in the robot's way.
#include <cstdio>
#include <laserseq/collision.hpp>
#include <laserseq/io/cell_system.hpp>

int main() {
  using namespace laserseq;
  const collision::TriangleMesh box = collision::box_mesh(Vec3(0.1, 0.1, 0.1));
  const collision::TriangleMesh back = collision::parse_stl(collision::format_stl(box), "box.stl");
  io::CellDescription cell = io::default_cell();
  io::CollisionObject pillar;
  pillar.name = "pillar";
  pillar.size = Vec3(0.1, 0.1, 0.1);
  pillar.pose = Pose(Eigen::Translation3d(1.7, 0, 1.784));  // where the head is at the home pose
  cell.obstacles.push_back(pillar);
  const collision::World world = collision::make_world(cell, ".");
  io::CellSystem::Config home = io::CellSystem::Config::Zero();
  home[1] = -1.5707963267948966;
  home[2] = 1.5707963267948966;
  collision::Workspace ws;
  const auto c = world.first_contact(home, ws);
  std::printf("consumer_collision: %zu triangles, contact %s / %s\n", back.size(), c ? c->first.data() : "-",
              c ? c->second.data() : "-");
  return back.size() == 12 && c && c->second == "pillar" ? 0 : 1;
}
