#include "core/geometry/so3.hpp"

#include <cmath>

#include <Eigen/SVD>

namespace plumbline::geometry {
namespace {

// Below this angle the closed-form coefficients lose digits to cancellation; their Taylor series
// (Barfoot 2017, section 7.1) truncated after the theta^4 term are exact to rounding there.
constexpr double kSmallAngle = 1e-4;

// (1 - cos t) / t^2, (t - sin t) / t^3 and 1/t^2 - (1 + cos t) / (2 t sin t), each stable at t = 0.
struct JacobianCoefficients {
  double a;  // (1 - cos t) / t^2
  double b;  // (t - sin t) / t^3
};

JacobianCoefficients coefficients(double theta) {
  if (theta < kSmallAngle) {
    const double t2 = theta * theta;
    return {0.5 - t2 / 24.0 + t2 * t2 / 720.0, 1.0 / 6.0 - t2 / 120.0 + t2 * t2 / 5040.0};
  }
  const double t2 = theta * theta;
  return {(1.0 - std::cos(theta)) / t2, (theta - std::sin(theta)) / (t2 * theta)};
}

// 1/t^2 - (1 + cos t) / (2 t sin t), written with cot(t/2) = (1 + cos t) / sin t so it stays finite at
// t = pi (where sin t = 0) and only diverges at 2 pi, outside the range of Log.
double inverse_coefficient(double theta) {
  if (theta < kSmallAngle) {
    const double t2 = theta * theta;
    return 1.0 / 12.0 + t2 / 720.0 + t2 * t2 / 30240.0;
  }
  const double half = 0.5 * theta;
  return 1.0 / (theta * theta) - std::cos(half) / (2.0 * theta * std::sin(half));
}

}  // namespace

Matrix3 hat(const Vector3& a) {
  Matrix3 m;
  m << 0.0, -a.z(), a.y(),  //
      a.z(), 0.0, -a.x(),   //
      -a.y(), a.x(), 0.0;
  return m;
}

Vector3 vee(const Matrix3& m) {
  return Vector3(0.5 * (m(2, 1) - m(1, 2)), 0.5 * (m(0, 2) - m(2, 0)), 0.5 * (m(1, 0) - m(0, 1)));
}

Quaternion exp_quaternion(const Vector3& phi) {
  const double theta = phi.norm();
  const double half = 0.5 * theta;
  // sin(theta/2)/theta, by its series near zero: 1/2 - theta^2/48 + theta^4/3840.
  double k;
  if (theta < kSmallAngle) {
    const double t2 = theta * theta;
    k = 0.5 - t2 / 48.0 + t2 * t2 / 3840.0;
  } else {
    k = std::sin(half) / theta;
  }
  return Quaternion(std::cos(half), k * phi.x(), k * phi.y(), k * phi.z());
}

Matrix3 exp_so3(const Vector3& phi) {
  const double theta = phi.norm();
  const Matrix3 W = hat(phi);
  double s;  // sin(t) / t
  if (theta < kSmallAngle) {
    const double t2 = theta * theta;
    s = 1.0 - t2 / 6.0 + t2 * t2 / 120.0;
  } else {
    s = std::sin(theta) / theta;
  }
  return Matrix3::Identity() + s * W + coefficients(theta).a * W * W;
}

Vector3 log_quaternion(const Quaternion& q_in) {
  // Use the representative with non-negative scalar part, so the angle lies in [0, pi].
  const Quaternion q = q_in.w() < 0.0 ? Quaternion(-q_in.coeffs()) : q_in;
  const Vector3 v = q.vec();
  const double n = v.norm();
  const double w = q.w();
  if (n < kSmallAngle * w) {
    // theta = 2 atan(n / w); 2 atan(x)/n = (2/w)(1 - x^2/3 + x^4/5) with x = n / w.
    const double x2 = (n / w) * (n / w);
    return (2.0 / w) * (1.0 - x2 / 3.0 + x2 * x2 / 5.0) * v;
  }
  return (2.0 * std::atan2(n, w) / n) * v;
}

Vector3 log_so3(const Matrix3& R) { return log_quaternion(Quaternion(R)); }

Matrix3 right_jacobian_so3(const Vector3& phi) {
  const JacobianCoefficients c = coefficients(phi.norm());
  const Matrix3 W = hat(phi);
  return Matrix3::Identity() - c.a * W + c.b * W * W;
}

Matrix3 right_jacobian_inverse_so3(const Vector3& phi) {
  const Matrix3 W = hat(phi);
  return Matrix3::Identity() + 0.5 * W + inverse_coefficient(phi.norm()) * W * W;
}

Matrix3 left_jacobian_so3(const Vector3& phi) { return right_jacobian_so3(-phi); }

Matrix3 left_jacobian_inverse_so3(const Vector3& phi) { return right_jacobian_inverse_so3(-phi); }

Matrix3 box_plus(const Matrix3& R, const Vector3& d) { return R * exp_so3(d); }

Vector3 box_minus(const Matrix3& R1, const Matrix3& R0) { return log_so3(R0.transpose() * R1); }

double yaw_of(const Matrix3& R) { return std::atan2(R(1, 0), R(0, 0)); }

Matrix3 rotation_z(double yaw) { return Eigen::AngleAxisd(yaw, Vector3::UnitZ()).toRotationMatrix(); }

Matrix3 normalize_rotation(const Matrix3& M) {
  const Eigen::JacobiSVD<Matrix3> svd(M, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Matrix3 D = Matrix3::Identity();
  D(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0.0 ? -1.0 : 1.0;
  return svd.matrixU() * D * svd.matrixV().transpose();
}

}  // namespace plumbline::geometry
