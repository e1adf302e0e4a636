// A random 6-joint vector for the kinematics tests.
#pragma once

#include <Eigen/Core>
#include <laserseq/core/random.hpp>

namespace laserseq::kinematics::testing {

using Q6 = Eigen::Matrix<double, 6, 1>;

// Every joint uniform in [-range, range].
inline Q6 random_q6(Rng& rng, double range = 3.0) {
  Q6 q;
  for (int j = 0; j < 6; ++j) q[j] = rng.uniform(-range, range);
  return q;
}

}  // namespace laserseq::kinematics::testing
