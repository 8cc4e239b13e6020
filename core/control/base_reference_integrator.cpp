#include "core/control/base_reference_integrator.hpp"

#include <algorithm>
#include <cmath>

#include "core/geometry/so3.hpp"

namespace plumbline::control {
namespace {

Eigen::Vector3d clip_norm(const Eigen::Vector3d& v, double limit) {
  const double n = v.norm();
  return n > limit ? Eigen::Vector3d(v * (limit / n)) : v;
}

// The rotation by `yaw` about z (geometry::rotation_z, with one sincos).
Eigen::Matrix3d rotation_about_z(double yaw) {
  const double c = std::cos(yaw);
  const double s = std::sin(yaw);
  Eigen::Matrix3d R;
  R << c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0;
  return R;
}

// The rotation about O's z with the heading of R.
Eigen::Matrix3d heading_only(const Eigen::Matrix3d& R) { return rotation_about_z(geometry::yaw_of(R)); }

// cos and sin of a small angle: for |x| < 0.1 the Maclaurin series to x^10 and x^11 (the next terms,
// below 2e-21 and 2e-22, are under double rounding), cheaper than sincos; std::cos, std::sin beyond.
void cos_sin(double x, double& c, double& s) {
  if (!(std::abs(x) < 0.1)) {
    c = std::cos(x);
    s = std::sin(x);
    return;
  }
  const double x2 = x * x;
  c = 1.0 + x2 * (-1.0 / 2.0 + x2 * (1.0 / 24.0 + x2 * (-1.0 / 720.0 + x2 * (1.0 / 40320.0 + x2 * (-1.0 / 3628800.0)))));
  s = x * (1.0 + x2 * (-1.0 / 6.0 + x2 * (1.0 / 120.0 + x2 * (-1.0 / 5040.0 + x2 * (1.0 / 362880.0 + x2 * (-1.0 / 39916800.0))))));
}

// rotation_about_z(yaw_of(R) + turn) without atan2 and with the turn's sine and cosine from cos_sin:
// (cos, sin) of R's heading is its first column's horizontal part normalized, and the sum of the angles
// is the product of the rotations (equal to rounding).
Eigen::Matrix3d heading_turned(const Eigen::Matrix3d& R, double turn) {
  double c0 = 1.0, s0 = 0.0;  // atan2(0, 0) = 0: R's x axis vertical
  const double r = std::sqrt(R(0, 0) * R(0, 0) + R(1, 0) * R(1, 0));
  if (r > 0.0) {
    c0 = R(0, 0) / r;
    s0 = R(1, 0) / r;
  }
  double ct = 1.0, st = 0.0;
  cos_sin(turn, ct, st);
  const double c = c0 * ct - s0 * st;
  const double s = s0 * ct + c0 * st;
  Eigen::Matrix3d T;
  T << c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0;
  return T;
}

// The acceleration that brings velocity v to rest in one step, within the limit.
Eigen::Vector3d braking(const Eigen::Vector3d& v, double dt, double limit) { return clip_norm(-v / dt, limit); }

}  // namespace

void BaseReferenceIntegrator::reset(const geometry::RigidTransform& X_OI, const Eigen::Vector3d& v_OI_O,
                                    const Eigen::Vector3d& w_OI_I) {
  reference_.X_OI = X_OI;
  reference_.v_OI_O = clip_norm(v_OI_O, limits_.max_linear_velocity);
  w_O_ = clip_norm(X_OI.rotation() * w_OI_I, limits_.max_angular_velocity);
  if (limits_.level_attitude) {
    reference_.X_OI.set_rotation(heading_only(X_OI.rotation()));
    w_O_.head<2>().setZero();
  }
  reference_.w_OI_I = X_OI.rotation().transpose() * w_O_;
  reference_.a_OI_O.setZero();
  reference_.alpha_OI_I.setZero();
  initialized_ = true;
}

const BaseReference& BaseReferenceIntegrator::step(TimeNs t_ns, const Eigen::Matrix<double, 6, 1>& accel_O,
                                                   bool linear_degenerate, bool angular_degenerate, const geometry::RigidTransform& X_OI,
                                                   const Eigen::Vector3d& v_OI_O, const Eigen::Vector3d& w_OI_I,
                                                   double dt) {
  if (!initialized_) {
    reset(X_OI, v_OI_O, w_OI_I);
  }
  reference_.t_ns = t_ns;
  if (!(dt > 0.0)) {
    return reference_;
  }
  const Eigen::Vector3d a = linear_degenerate ? braking(reference_.v_OI_O, dt, limits_.max_linear_accel)
                                               : clip_norm(accel_O.head<3>(), limits_.max_linear_accel);
  const Eigen::Vector3d alpha = angular_degenerate ? braking(w_O_, dt, limits_.max_angular_accel)
                                                   : clip_norm(accel_O.tail<3>(), limits_.max_angular_accel);
  reference_.v_OI_O = clip_norm(reference_.v_OI_O + a * dt, limits_.max_linear_velocity);
  w_O_ = clip_norm(w_O_ + alpha * dt, limits_.max_angular_velocity);
  if (limits_.level_attitude) w_O_.head<2>().setZero();
  reference_.X_OI.set_translation(reference_.X_OI.translation() + reference_.v_OI_O * dt);
  if (limits_.level_attitude) {
    // w_O = (0, 0, w_z): Exp(w_O dt) R turns R's heading by w_z dt, so the level rotation with the new
    // heading is rotation_z(yaw_of(R) + w_z dt), without the exponential and the product.
    reference_.X_OI.set_rotation(heading_turned(reference_.X_OI.rotation(), w_O_.z() * dt));
  } else {
    reference_.X_OI.set_rotation(geometry::exp_so3(w_O_ * dt) * reference_.X_OI.rotation());
  }
  hold_within_lead(X_OI, v_OI_O, X_OI.rotation() * w_OI_I);
  const Eigen::Matrix3d R_IO = reference_.X_OI.rotation().transpose();
  reference_.w_OI_I = R_IO * w_O_;
  reference_.a_OI_O = a;
  reference_.alpha_OI_I = R_IO * alpha;
  return reference_;
}

void BaseReferenceIntegrator::hold_within_lead(const geometry::RigidTransform& X_OI, const Eigen::Vector3d& v_OI_O,
                                               const Eigen::Vector3d& w_OI_O) {
  Eigen::Vector3d lead = reference_.X_OI.translation() - X_OI.translation();
  Eigen::Vector3d& v = reference_.v_OI_O;
  const double horizontal = lead.head<2>().norm();
  if (horizontal > limits_.max_horizontal_lead) {
    const Eigen::Vector2d out = lead.head<2>() / horizontal;
    lead.head<2>() = out * limits_.max_horizontal_lead;
    const double outward = (v.head<2>() - v_OI_O.head<2>()).dot(out);
    if (outward > 0.0) v.head<2>() -= outward * out;
  }
  if (std::abs(lead.z()) > limits_.max_vertical_lead) {
    const double out = lead.z() > 0.0 ? 1.0 : -1.0;
    lead.z() = out * limits_.max_vertical_lead;
    const double outward = (v.z() - v_OI_O.z()) * out;
    if (outward > 0.0) v.z() -= outward * out;
  }
  reference_.X_OI.set_translation(X_OI.translation() + lead);

  const Eigen::Matrix3d& R_ref = reference_.X_OI.rotation();
  const Eigen::Matrix3d& R_est = X_OI.rotation();
  if (limits_.level_attitude) {
    // Level, only the heading leads: the reference stays level however the base tilts. Held within the
    // lead of the tilted pose (below), a reference dragged along by a base a torque had tilted beyond the
    // lead no longer pulled it back level nor damped its tilting (its angular velocity was the base's): a
    // soft attitude loop under the mock's torque disturbance flipped over in transit (E3 seed 3).
    // cos(lead) from the two headings' unit vectors (R's x axis projected on the horizontal).
    const double r_est = std::sqrt(R_est(0, 0) * R_est(0, 0) + R_est(1, 0) * R_est(1, 0));
    if (!(r_est > 0.0)) return;  // the base's x axis vertical: no heading to lead
    const double c = (R_ref(0, 0) * R_est(0, 0) + R_ref(1, 0) * R_est(1, 0)) / r_est;
    if (c >= cos_max_angle_lead_) return;
    const double out = R_est(0, 0) * R_ref(1, 0) - R_est(1, 0) * R_ref(0, 0) >= 0.0 ? 1.0 : -1.0;  // sin(lead)
    reference_.X_OI.set_rotation(heading_turned(R_est, out * limits_.max_angle_lead));
    const double outward = (w_O_.z() - w_OI_O.z()) * out;
    if (outward > 0.0) w_O_.z() -= outward * out;
    return;
  }
  // Rotation lead, measured in O: R_ref = Exp(phi) R_est. The trace gives cos |phi| cheaply
  // (trace(R_ref R_est^T) is the elementwise product's sum, without the matrix product); the axis is only
  // needed beyond the limit.
  if (0.5 * (R_ref.cwiseProduct(R_est).sum() - 1.0) >= cos_max_angle_lead_) {
    return;
  }
  // |phi| > max_angle_lead: vee of R's skew part is sin|phi| times the axis, which fixes the axis unless
  // |phi| is near pi (sin small: then the logarithm). Held on the boundary: Exp(axis max_angle_lead) R_est
  // by Rodrigues, cos I + sin hat(axis) + (1 - cos) axis axis^T, with the limit's sine and cosine
  // precomputed.
  const Eigen::Matrix3d R_lead = R_ref * R_est.transpose();
  const Eigen::Vector3d s_axis(0.5 * (R_lead(2, 1) - R_lead(1, 2)), 0.5 * (R_lead(0, 2) - R_lead(2, 0)),
                               0.5 * (R_lead(1, 0) - R_lead(0, 1)));
  const double s_norm = s_axis.norm();
  const Eigen::Vector3d axis = s_norm > 1e-3 ? Eigen::Vector3d(s_axis / s_norm) : geometry::log_so3(R_lead).normalized();
  Eigen::Matrix3d R_limit = (1.0 - cos_max_angle_lead_) * (axis * axis.transpose());
  R_limit.diagonal().array() += cos_max_angle_lead_;
  const Eigen::Vector3d s = sin_max_angle_lead_ * axis;
  R_limit(1, 0) += s.z();
  R_limit(0, 1) -= s.z();
  R_limit(0, 2) += s.y();
  R_limit(2, 0) -= s.y();
  R_limit(2, 1) += s.x();
  R_limit(1, 2) -= s.x();
  reference_.X_OI.set_rotation(R_limit * R_est);
  const double outward = (w_O_ - w_OI_O).dot(axis);
  if (outward > 0.0) w_O_ -= outward * axis;
}

}  // namespace plumbline::control
