#pragma once
/// @file
/// A finite-difference Jacobian for tests of any robot model (no GoogleTest dependency).

#include <Eigen/Geometry>

#include "laserseq/core/types.hpp"

namespace laserseq::testing {

/// Central-difference geometric Jacobian (linear rows, then angular) of any model's forward
/// kinematics, the oracle for an analytic Jacobian and the singularity test of the suite below.
template <class Model>
Eigen::Matrix<double, 6, Model::kDof> finite_difference_jacobian(const Model& model, const typename Model::Joints& q,
                                                                 double h = 1e-6) {
  Eigen::Matrix<double, 6, Model::kDof> jac;
  for (int j = 0; j < Model::kDof; ++j) {
    typename Model::Joints a = q, b = q;
    a[j] += h;
    b[j] -= h;
    const Pose pa = model.forward(a), pb = model.forward(b);
    jac.template block<3, 1>(0, j) = (pa.translation() - pb.translation()) / (2 * h);
    const Eigen::AngleAxisd aa(pa.linear() * pb.linear().transpose());
    jac.template block<3, 1>(3, j) = aa.angle() * aa.axis() / (2 * h);
  }
  return jac;
}

}  // namespace laserseq::testing
