#pragma once
/// @file
/// A typed GoogleTest suite that checks a `ScannerModel` against the concept's contract. Header-only.
///
/// The type parameter is a factory: `static Model make()`, optionally `static constexpr int kSamples`
/// (default 2000), `kTolerance` (m and rad, default 1e-9) and `kSeed`.
///
/// Example:
/// @code
/// struct MyHeadFactory { static MyHead make() { return MyHead(); } };
/// namespace laserseq::testing {  // GoogleTest needs the instantiation in the suite's namespace
/// INSTANTIATE_TYPED_TEST_SUITE_P(MyHead, ScannerConformance, ::testing::Types<MyHeadFactory>);
/// }
/// @endcode

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdint>
#include <limits>

#include "laserseq/core/random.hpp"
#include "laserseq/kinematics/concepts.hpp"

namespace laserseq::testing {

/// The fixture of the scanner conformance suite.
template <class Factory>
class ScannerConformance : public ::testing::Test {
 protected:
  using Model = decltype(Factory::make());
  static_assert(kinematics::ScannerModel<Model>, "the factory must make a laserseq::kinematics::ScannerModel");
  static constexpr int N = Model::kDof;
  using Joints = typename Model::Joints;

  static constexpr int samples() {
    if constexpr (requires { Factory::kSamples; }) return Factory::kSamples;
    return 2000;
  }
  static constexpr double tol() {
    if constexpr (requires { Factory::kTolerance; }) return Factory::kTolerance;
    return 1e-9;
  }
  static constexpr std::uint64_t seed() {
    if constexpr (requires { Factory::kSeed; }) return Factory::kSeed;
    return 1;
  }

  ScannerConformance() : model_(Factory::make()), rng_(seed()) {}

  Joints random_u() {
    Joints u;
    const auto& l = model_.limits();
    for (int j = 0; j < N; ++j) u[j] = rng_.uniform(l.lower[j], l.upper[j]);
    return u;
  }
  Vec3 head_point(const Joints& u) const { return model_.mount().inverse() * model_.beam(u).translation(); }

  Model model_;
  Rng rng_;
};

TYPED_TEST_SUITE_P(ScannerConformance);

TYPED_TEST_P(ScannerConformance, LimitsAreValid) {
  EXPECT_NO_THROW(this->model_.limits().validate("conformance"));
  const Eigen::Matrix3d r = this->model_.mount().linear();
  EXPECT_TRUE((r.transpose() * r - Eigen::Matrix3d::Identity()).isZero(1e-12)) << "mount must be rigid";
}

TYPED_TEST_P(ScannerConformance, BeamIsARigidFrame) {
  for (int i = 0; i < this->samples(); ++i) {
    const Pose b = this->model_.beam(this->random_u());
    ASSERT_TRUE(b.matrix().allFinite());
    const Eigen::Matrix3d r = b.linear();
    ASSERT_TRUE((r.transpose() * r - Eigen::Matrix3d::Identity()).isZero(1e-12));
    ASSERT_NEAR(r.determinant(), 1.0, 1e-12);
  }
}

TYPED_TEST_P(ScannerConformance, SolveInvertsBeam) {
  for (int i = 0; i < this->samples(); ++i) {
    const auto u = this->random_u();
    const auto s = this->model_.solve(this->head_point(u));
    ASSERT_TRUE(s.ok()) << "u = " << u.transpose() << ": " << kinematics::to_string(s.status);
    ASSERT_LE((s.u - u).template lpNorm<Eigen::Infinity>(), this->tol()) << u.transpose();
    ASSERT_TRUE(this->model_.limits().contains(s.u));
  }
}

TYPED_TEST_P(ScannerConformance, BeamPointsAwayFromTheHead) {
  // The beam propagates away from the head: the spot, seen from the head origin, lies ahead along z.
  for (int i = 0; i < this->samples(); ++i) {
    const auto u = this->random_u();
    const Pose b = this->model_.mount().inverse() * this->model_.beam(u);
    ASSERT_GT(b.translation().dot(b.linear().col(2)), 0.0) << u.transpose();
  }
}

TYPED_TEST_P(ScannerConformance, OutOfRangePointsAreReported) {
  const Vec3 far_side = this->head_point(TestFixture::Joints::Zero()) + Vec3(1e3, 0, 0);
  EXPECT_FALSE(this->model_.solve(far_side).ok());
  EXPECT_FALSE(this->model_.solve(Vec3(0, 0, -1)).ok()) << "a point behind the head";
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(this->model_.solve(Vec3(nan, 0, 1)).ok());
}

TYPED_TEST_P(ScannerConformance, SolutionsOfArbitraryPointsAreValid) {
  // Points in a box around the field: when solve says ok, the joints are in range and reach the point.
  const Vec3 c = this->head_point(TestFixture::Joints::Zero());
  const double span = 0.5 * c.norm();
  int reached = 0;
  for (int i = 0; i < this->samples(); ++i) {
    const Vec3 p = c + span * Vec3(this->rng_.uniform(-1, 1), this->rng_.uniform(-1, 1), this->rng_.uniform(-1, 1));
    const auto s = this->model_.solve(p);
    if (!s.ok()) continue;
    ++reached;
    ASSERT_TRUE(this->model_.limits().contains(s.u));
    ASSERT_LE((this->head_point(s.u) - p).norm(), this->tol());
  }
  EXPECT_GT(reached, 0);
}

REGISTER_TYPED_TEST_SUITE_P(ScannerConformance, LimitsAreValid, BeamIsARigidFrame, SolveInvertsBeam,
                            BeamPointsAwayFromTheHead, OutOfRangePointsAreReported, SolutionsOfArbitraryPointsAreValid);

}  // namespace laserseq::testing
