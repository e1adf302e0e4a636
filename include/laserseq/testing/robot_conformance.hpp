#pragma once
/// @file
/// Typed GoogleTest suites that check a `RobotModel` against the concept's contract. Header-only; the
/// including test links GTest. `RobotConformance` applies to every model (joints count as revolute, for
/// the ±2π-copy check, unless the model says otherwise through `bool revolute(int j) const`);
/// `CompleteInverseConformance` adds the check of a complete inverse (the original configuration is
/// among the solutions) for non-redundant models that promise one.
///
/// The type parameter is a *factory*: a struct with `static Model make()`, and optionally
/// - `static constexpr int kSamples` (random configurations per test, default 1000),
/// - `static constexpr bool kCompleteInverse` (a pose made by forward() must get a solution, default
///   true; set false for a numeric IK that cannot promise completeness, and do not instantiate
///   `CompleteInverseConformance` for it),
/// - `static constexpr double kPositionTolerance` (m, default 1e-9), `kAngleTolerance` (rad, default 1e-9),
/// - `static constexpr std::uint64_t kSeed` (default 1).
///
/// Example (in an integrator's test file):
/// @code
/// struct MyRobotFactory {
///   static MyRobot make() { return MyRobot(load_parameters()); }
///   static constexpr int kSamples = 500;
/// };
/// // GoogleTest pastes the suite's name into hidden names: instantiate it inside its namespace.
/// namespace laserseq::testing {
/// INSTANTIATE_TYPED_TEST_SUITE_P(MyRobot, RobotConformance, ::testing::Types<MyRobotFactory>);
/// INSTANTIATE_TYPED_TEST_SUITE_P(MyRobot, CompleteInverseConformance, ::testing::Types<MyRobotFactory>);
/// }
/// @endcode

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>

#include "laserseq/core/random.hpp"
#include "laserseq/kinematics/concepts.hpp"
#include "laserseq/testing/jacobian.hpp"

namespace laserseq::testing {

/// The fixture of the robot conformance suite; `Factory` as described in the file comment.
template <class Factory>
class RobotConformance : public ::testing::Test {
 protected:
  using Model = decltype(Factory::make());
  static_assert(kinematics::RobotModel<Model>, "the factory must make a laserseq::kinematics::RobotModel");
  static constexpr int N = Model::kDof;
  using Joints = typename Model::Joints;
  using Solutions = typename Model::Solutions;

  static constexpr int samples() {
    if constexpr (requires { Factory::kSamples; }) return Factory::kSamples;
    return 1000;
  }
  static constexpr bool complete() {
    if constexpr (requires { Factory::kCompleteInverse; }) return Factory::kCompleteInverse;
    return true;
  }
  static constexpr double pos_tol() {
    if constexpr (requires { Factory::kPositionTolerance; }) return Factory::kPositionTolerance;
    return 1e-9;
  }
  static constexpr double ang_tol() {
    if constexpr (requires { Factory::kAngleTolerance; }) return Factory::kAngleTolerance;
    return 1e-9;
  }
  static constexpr std::uint64_t seed() {
    if constexpr (requires { Factory::kSeed; }) return Factory::kSeed;
    return 1;
  }

  RobotConformance() : model_(Factory::make()), rng_(seed()) {}

  Joints random_q() {
    Joints q;
    const auto& l = model_.limits();
    for (int j = 0; j < N; ++j) q[j] = rng_.uniform(l.lower[j], l.upper[j]);
    return q;
  }
  static double angle_between(const Pose& a, const Pose& b) {
    return Eigen::AngleAxisd(a.linear().transpose() * b.linear()).angle();
  }
  Eigen::Matrix<double, 6, N> numeric_jacobian(const Joints& q) const { return finite_difference_jacobian(model_, q); }
  static bool revolute(const Model& m, int j) {
    if constexpr (requires { m.revolute(j); }) return m.revolute(j);
    return true;
  }

  Model model_;
  Rng rng_;
};

TYPED_TEST_SUITE_P(RobotConformance);

TYPED_TEST_P(RobotConformance, LimitsAreValid) {
  const auto& l = this->model_.limits();
  EXPECT_NO_THROW(l.validate("conformance"));
  for (int j = 0; j < TestFixture::N; ++j) {
    EXPECT_TRUE(std::isfinite(l.lower[j]) && std::isfinite(l.upper[j])) << "joint " << j + 1;
    EXPECT_LE(l.lower[j], l.upper[j]) << "joint " << j + 1;
    EXPECT_GT(l.max_velocity[j], 0.0) << "joint " << j + 1;
  }
}

TYPED_TEST_P(RobotConformance, ForwardIsFiniteRigidAndDeterministic) {
  for (int i = 0; i < this->samples(); ++i) {
    const auto q = this->random_q();
    const Pose p = this->model_.forward(q);
    ASSERT_TRUE(p.matrix().allFinite());
    const Eigen::Matrix3d r = p.linear();
    ASSERT_TRUE((r.transpose() * r - Eigen::Matrix3d::Identity()).isZero(1e-12));
    ASSERT_NEAR(r.determinant(), 1.0, 1e-12);
    ASSERT_TRUE(p.isApprox(this->model_.forward(q), 0.0)) << "forward must be deterministic";
  }
}

TYPED_TEST_P(RobotConformance, EverySolutionIsInLimitsAndReproducesThePose) {
  typename TestFixture::Solutions sols;
  for (int i = 0; i < this->samples(); ++i) {
    const auto q = this->random_q();
    const Pose p = this->model_.forward(q);
    sols.clear();
    const int n = this->model_.inverse(p, sols);
    ASSERT_EQ(static_cast<std::size_t>(n), sols.size());
    ASSERT_FALSE(sols.overflowed());
    if (this->complete()) {
      ASSERT_GT(n, 0) << "no solution for a pose made by forward()";
    }
    for (const auto& s : sols) {
      ASSERT_TRUE(this->model_.limits().contains(s)) << s.transpose();
      const Pose ps = this->model_.forward(s);
      ASSERT_LE((ps.translation() - p.translation()).norm(), this->pos_tol()) << s.transpose();
      ASSERT_LE(this->angle_between(ps, p), this->ang_tol()) << s.transpose();
    }
  }
}

TYPED_TEST_P(RobotConformance, CopiesOfWideJointsArePresent) {
  typename TestFixture::Solutions sols;
  const auto& l = this->model_.limits();
  const double two_pi = 2 * std::numbers::pi;
  for (int i = 0; i < this->samples(); ++i) {
    sols.clear();
    this->model_.inverse(this->model_.forward(this->random_q()), sols);
    for (const auto& s : sols) {
      for (int j = 0; j < TestFixture::N; ++j) {
        if (!this->revolute(this->model_, j)) continue;
        for (const double shift : {-two_pi, two_pi}) {
          auto c = s;
          c[j] += shift;
          if (!l.contains(c, -1e-9)) continue;
          bool found = false;
          for (const auto& t : sols) found |= (t - c).template lpNorm<Eigen::Infinity>() < 1e-9;
          ASSERT_TRUE(found) << "the 2π copy on joint " << j + 1 << " of " << s.transpose() << " is missing";
        }
      }
    }
  }
}

TYPED_TEST_P(RobotConformance, InverseAppendsWithoutClearing) {
  typename TestFixture::Solutions sols;
  typename TestFixture::Joints marker = TestFixture::Joints::Constant(12345.0);
  sols.push_back(marker);
  const auto q = this->random_q();
  const int n = this->model_.inverse(this->model_.forward(q), sols);
  ASSERT_EQ(sols.size(), static_cast<std::size_t>(n) + 1);
  EXPECT_EQ(sols[0], marker);
}

TYPED_TEST_P(RobotConformance, UnreachableAndInvalidPosesGiveNoSolution) {
  typename TestFixture::Solutions sols;
  Pose far = Pose::Identity();
  far.translation() = Vec3(1e4, -1e4, 1e4);
  EXPECT_EQ(this->model_.inverse(far, sols), 0);
  Pose nan = Pose::Identity();
  nan.translation().x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(this->model_.inverse(nan, sols), 0);
  EXPECT_TRUE(sols.empty());
}

REGISTER_TYPED_TEST_SUITE_P(RobotConformance, LimitsAreValid, ForwardIsFiniteRigidAndDeterministic,
                            EverySolutionIsInLimitsAndReproducesThePose, CopiesOfWideJointsArePresent,
                            InverseAppendsWithoutClearing, UnreachableAndInvalidPosesGiveNoSolution);

/// The second suite, for a non-redundant (6-joint) model whose inverse claims to be complete: the
/// original configuration is among the solutions. Instantiate it beside `RobotConformance` for such
/// models only.
template <class Factory>
class CompleteInverseConformance : public RobotConformance<Factory> {
  static_assert(RobotConformance<Factory>::N == 6,
                "CompleteInverseConformance is for non-redundant robots: a redundant one has a continuum of solutions");
  static_assert(RobotConformance<Factory>::complete(),
                "the factory sets kCompleteInverse = false: run only RobotConformance on this model");
};

TYPED_TEST_SUITE_P(CompleteInverseConformance);

TYPED_TEST_P(CompleteInverseConformance, OriginalConfigurationIsAmongTheSolutions) {
  typename TestFixture::Solutions sols;
  int checked = 0;
  for (int i = 0; i < this->samples(); ++i) {
    const auto q = this->random_q();
    // Near a singularity the original is not recoverable to tolerance (the solution set is a continuum).
    const Eigen::JacobiSVD<Eigen::Matrix<double, 6, TestFixture::N>> svd(this->numeric_jacobian(q));
    if (svd.singularValues().minCoeff() < 1e-3) continue;
    ++checked;
    sols.clear();
    this->model_.inverse(this->model_.forward(q), sols);
    double best = std::numeric_limits<double>::infinity();
    for (const auto& s : sols) best = std::min(best, (s - q).template lpNorm<Eigen::Infinity>());
    ASSERT_LE(best, 1e-7) << "q = " << q.transpose() << ", " << sols.size() << " solutions";
  }
  EXPECT_GT(checked, this->samples() / 2);
}

REGISTER_TYPED_TEST_SUITE_P(CompleteInverseConformance, OriginalConfigurationIsAmongTheSolutions);

}  // namespace laserseq::testing
