#include "core/geometry/ceres_manifolds.hpp"

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "core/geometry/so3.hpp"

namespace plumbline::geometry {
namespace {

using RowMajor4x3 = Eigen::Matrix<double, 4, 3, Eigen::RowMajor>;
using RowMajor3x4 = Eigen::Matrix<double, 3, 4, Eigen::RowMajor>;

}  // namespace

bool SO3Manifold::Plus(const double* x, const double* delta, double* x_plus_delta) const {
  const Eigen::Map<const Eigen::Quaterniond> q(x);
  const Eigen::Map<const Eigen::Vector3d> d(delta);
  Eigen::Map<Eigen::Quaterniond> out(x_plus_delta);
  out = (q * exp_quaternion(d)).normalized();
  return true;
}

bool SO3Manifold::PlusJacobian(const double* x, double* jacobian) const {
  // d/dd of q * [d/2, 1] at d = 0, in [x, y, z, w] storage: 1/2 [w I + hat(v); -v^T].
  const Eigen::Map<const Eigen::Quaterniond> q(x);
  Eigen::Map<RowMajor4x3> J(jacobian);
  J.topRows<3>() = 0.5 * (q.w() * Eigen::Matrix3d::Identity() + hat(q.vec()));
  J.row(3) = -0.5 * q.vec().transpose();
  return true;
}

bool SO3Manifold::Minus(const double* y, const double* x, double* y_minus_x) const {
  const Eigen::Map<const Eigen::Quaterniond> qy(y);
  const Eigen::Map<const Eigen::Quaterniond> qx(x);
  Eigen::Map<Eigen::Vector3d> out(y_minus_x);
  out = log_quaternion(qx.conjugate() * qy);
  return true;
}

bool SO3Manifold::MinusJacobian(const double* x, double* jacobian) const {
  // d/dy of Log(x^-1 y) at y = x: 2 d vec(x^-1 y)/dy = 2 [w I - hat(v), -v].
  const Eigen::Map<const Eigen::Quaterniond> q(x);
  Eigen::Map<RowMajor3x4> J(jacobian);
  J.leftCols<3>() = 2.0 * (q.w() * Eigen::Matrix3d::Identity() - hat(q.vec()));
  J.col(3) = -2.0 * q.vec();
  return true;
}

bool PoseManifold::Plus(const double* x, const double* delta, double* x_plus_delta) const {
  rotation_.Plus(x, delta, x_plus_delta);
  for (int i = 0; i < 3; ++i) x_plus_delta[4 + i] = x[4 + i] + delta[3 + i];
  return true;
}

bool PoseManifold::PlusJacobian(const double* x, double* jacobian) const {
  Eigen::Map<Eigen::Matrix<double, 7, 6, Eigen::RowMajor>> J(jacobian);
  J.setZero();
  RowMajor4x3 Jq;
  rotation_.PlusJacobian(x, Jq.data());
  J.topLeftCorner<4, 3>() = Jq;
  J.bottomRightCorner<3, 3>().setIdentity();
  return true;
}

bool PoseManifold::Minus(const double* y, const double* x, double* y_minus_x) const {
  rotation_.Minus(y, x, y_minus_x);
  for (int i = 0; i < 3; ++i) y_minus_x[3 + i] = y[4 + i] - x[4 + i];
  return true;
}

bool PoseManifold::MinusJacobian(const double* x, double* jacobian) const {
  Eigen::Map<Eigen::Matrix<double, 6, 7, Eigen::RowMajor>> J(jacobian);
  J.setZero();
  RowMajor3x4 Jq;
  rotation_.MinusJacobian(x, Jq.data());
  J.topLeftCorner<3, 4>() = Jq;
  J.bottomRightCorner<3, 3>().setIdentity();
  return true;
}

}  // namespace plumbline::geometry
