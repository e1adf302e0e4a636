#include <gtest/gtest.h>

#include <laserseq/geometry/process.hpp>
#include <limits>
#include <numbers>
#include <string>

namespace {

using laserseq::geometry::deg_to_rad;
using laserseq::geometry::IncidenceLimits;
using laserseq::geometry::ProcessData;

TEST(Process, DefaultsAreRemoteFusionCutting) {
  const ProcessData p;
  EXPECT_DOUBLE_EQ(p.speed, 0.1);
  EXPECT_EQ(p.incidence.shape, IncidenceLimits::Shape::kTravelWork);
  EXPECT_DOUBLE_EQ(p.incidence.travel_max, deg_to_rad(6));
  EXPECT_DOUBLE_EQ(p.incidence.work_min, -deg_to_rad(6));
  EXPECT_TRUE(p.full_rotation());
  EXPECT_NO_THROW(p.validate("test"));
}

TEST(Process, AdmitsInsideTheBoxOrCone) {
  const IncidenceLimits box = IncidenceLimits::symmetric(deg_to_rad(6), deg_to_rad(3));
  EXPECT_TRUE(box.admits(deg_to_rad(5.9), deg_to_rad(-2.9)));
  EXPECT_FALSE(box.admits(deg_to_rad(6.1), 0));
  EXPECT_FALSE(box.admits(0, deg_to_rad(3.1)));
  const IncidenceLimits cone = IncidenceLimits::cone_of(deg_to_rad(6));
  EXPECT_TRUE(cone.admits(deg_to_rad(4), deg_to_rad(4)));   // total ≈ 5.66°
  EXPECT_FALSE(cone.admits(deg_to_rad(5), deg_to_rad(5)));  // total ≈ 7.07°
  EXPECT_TRUE(cone.admits(deg_to_rad(-5.9), 0));
}

void expect_invalid(const ProcessData& p, const std::string& fragment) {
  try {
    p.validate("contour \"x\": process");
    ADD_FAILURE() << "no error for " << fragment;
  } catch (const laserseq::Error& e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("contour \"x\""), std::string::npos) << e.what();
  }
}

TEST(Process, RejectsOutOfRangeValues) {
  ProcessData p;
  p.speed = -0.1;
  expect_invalid(p, "speed");
  p.speed = std::numeric_limits<double>::infinity();
  expect_invalid(p, "speed");
  p = ProcessData{};
  p.incidence.travel_min = deg_to_rad(8);
  p.incidence.travel_max = deg_to_rad(2);
  expect_invalid(p, "travel angle lower limit exceeds upper limit");
  p = ProcessData{};
  p.incidence.work_max = deg_to_rad(95);
  expect_invalid(p, "±90°");
  p = ProcessData{};
  p.incidence = IncidenceLimits::cone_of(deg_to_rad(90));
  expect_invalid(p, "cone");
  p = ProcessData{};
  p.rotation_min = 1;
  p.rotation_max = 0;
  expect_invalid(p, "Z_R");
  p.rotation_min = -4;
  p.rotation_max = 4;
  expect_invalid(p, "Z_R");
}

}  // namespace
