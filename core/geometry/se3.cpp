#include "core/geometry/se3.hpp"

#include <cmath>

#include "core/geometry/so3.hpp"

namespace plumbline::geometry {
namespace {

constexpr double kSmallAngle = 1e-4;

// Barfoot 2017, Eq. 7.86: the coupling block Q(rho, phi) of the left Jacobian of SE(3).
Matrix3 coupling_q(const Vector3& rho, const Vector3& phi) {
  const double t = phi.norm();
  const Matrix3 P = hat(phi);
  const Matrix3 Rh = hat(rho);
  const Matrix3 PR = P * Rh;
  const Matrix3 RP = Rh * P;
  const Matrix3 PRP = PR * P;
  double c1;  // (t - sin t) / t^3
  double c2;  // (t^2 + 2 cos t - 2) / (2 t^4)
  double c3;  // (2 t - 3 sin t + t cos t) / (2 t^5)
  if (t < kSmallAngle) {
    const double t2 = t * t;
    c1 = 1.0 / 6.0 - t2 / 120.0;
    c2 = 1.0 / 24.0 - t2 / 720.0;
    c3 = 1.0 / 120.0 - t2 / 2520.0;
  } else {
    const double t2 = t * t;
    const double s = std::sin(t);
    const double c = std::cos(t);
    c1 = (t - s) / (t2 * t);
    c2 = (t2 + 2.0 * c - 2.0) / (2.0 * t2 * t2);
    c3 = (2.0 * t - 3.0 * s + t * c) / (2.0 * t2 * t2 * t);
  }
  return 0.5 * Rh + c1 * (PR + RP + PRP) + c2 * (P * PR + RP * P - 3.0 * PRP) +
         c3 * (PRP * P + P * PRP);
}

}  // namespace

Eigen::Matrix4d hat_se3(const Vector6& xi) {
  Eigen::Matrix4d m = Eigen::Matrix4d::Zero();
  m.topLeftCorner<3, 3>() = hat(xi.head<3>());
  m.topRightCorner<3, 1>() = xi.tail<3>();
  return m;
}

Vector6 vee_se3(const Eigen::Matrix4d& m) {
  Vector6 xi;
  xi << vee(m.topLeftCorner<3, 3>()), m.topRightCorner<3, 1>();
  return xi;
}

RigidTransform exp_se3(const Vector6& xi) {
  const Vector3 phi = xi.head<3>();
  return RigidTransform(exp_so3(phi), left_jacobian_so3(phi) * xi.tail<3>());
}

Vector6 log_se3(const RigidTransform& X) {
  const Vector3 phi = log_so3(X.rotation());
  Vector6 xi;
  xi << phi, left_jacobian_inverse_so3(phi) * X.translation();
  return xi;
}

Matrix6 adjoint_se3(const RigidTransform& X) {
  Matrix6 A = Matrix6::Zero();
  A.topLeftCorner<3, 3>() = X.rotation();
  A.bottomRightCorner<3, 3>() = X.rotation();
  A.bottomLeftCorner<3, 3>() = hat(X.translation()) * X.rotation();
  return A;
}

Matrix6 left_jacobian_se3(const Vector6& xi) {
  const Vector3 phi = xi.head<3>();
  const Matrix3 J = left_jacobian_so3(phi);
  Matrix6 A = Matrix6::Zero();
  A.topLeftCorner<3, 3>() = J;
  A.bottomRightCorner<3, 3>() = J;
  A.bottomLeftCorner<3, 3>() = coupling_q(xi.tail<3>(), phi);
  return A;
}

Matrix6 left_jacobian_inverse_se3(const Vector6& xi) {
  const Vector3 phi = xi.head<3>();
  const Matrix3 Ji = left_jacobian_inverse_so3(phi);
  Matrix6 A = Matrix6::Zero();
  A.topLeftCorner<3, 3>() = Ji;
  A.bottomRightCorner<3, 3>() = Ji;
  A.bottomLeftCorner<3, 3>() = -Ji * coupling_q(xi.tail<3>(), phi) * Ji;
  return A;
}

Matrix6 right_jacobian_se3(const Vector6& xi) { return left_jacobian_se3(-xi); }

Matrix6 right_jacobian_inverse_se3(const Vector6& xi) { return left_jacobian_inverse_se3(-xi); }

RigidTransform box_plus(const RigidTransform& X, const Vector6& xi) { return X * exp_se3(xi); }

Vector6 box_minus(const RigidTransform& X1, const RigidTransform& X0) { return log_se3(X0.inverse() * X1); }

}  // namespace plumbline::geometry
