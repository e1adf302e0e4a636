#include "laserseq/io/example_cell.hpp"

#include <numbers>
#include <string>

#include "laserseq/io/cell_system.hpp"

namespace laserseq::io {

namespace {

Pose translation(double x, double y, double z) {
  Pose p = Pose::Identity();
  p.translation() = Vec3(x, y, z);
  return p;
}

CollisionObject box(const std::string& name, const Pose& pose, const Vec3& size) {
  CollisionObject o;
  o.name = name;
  o.shape = CollisionObject::Shape::kBox;
  o.pose = pose;
  o.size = size;
  return o;
}

}  // namespace

CellDescription example_cell(const geometry::Workpiece& w) {
  CellDescription c = default_cell();
  c.name = w.name + ": " + c.name;
  constexpr double kNear = 1.0, kTable = 0.3;
  c.workpiece.pose = translation(kNear + w.footprint_y, -w.footprint_x / 2, kTable);
  c.workpiece.pose.linear() = Eigen::AngleAxisd(std::numbers::pi / 2, Vec3::UnitZ()).toRotationMatrix();
  c.workpiece.contours = "contours.json";
  for (const auto& p : w.plateaus) {
    // A 20 mm plate under each face; a flat sheet is 2 mm thick.
    const double t = w.plateaus.size() == 1 ? 0.002 : 0.02;
    c.workpiece.collision.push_back(box(p.name, p.frame * translation(0, 0, -t / 2), Vec3(p.size_x, p.size_y, t)));
  }
  if (w.plateaus.size() > 1) {
    c.workpiece.collision.push_back(box("base", translation(w.footprint_x / 2, w.footprint_y / 2, 0.025),
                                        Vec3(w.footprint_x, w.footprint_y, 0.05)));
  }
  const Pose centre = c.workpiece.pose * translation(w.footprint_x / 2, w.footprint_y / 2, 0);
  c.obstacles.push_back(box("table", translation(centre.translation().x(), centre.translation().y(), kTable / 2),
                            Vec3(w.footprint_y + 0.1, w.footprint_x + 0.1, kTable)));
  return c;
}

}  // namespace laserseq::io
