#include "core/rmp/policies.hpp"

#include <algorithm>
#include <cmath>

#include "core/rmp/fast_atan2.hpp"

namespace plumbline::rmp {
namespace {

constexpr int kX = 0;
constexpr int kY = 1;
constexpr int kZ = 2;
constexpr int kYaw = 5;

}  // namespace

Eigen::Matrix<double, 6, 6> base_jacobian(const Eigen::Matrix3d& R_XO) {
  Eigen::Matrix<double, 6, 6> J = Eigen::Matrix<double, 6, 6>::Zero();
  J.topLeftCorner<3, 3>() = R_XO;
  J.bottomRightCorner<3, 3>() = R_XO;
  return J;
}

Eigen::Matrix<double, 6, 3> end_effector_jacobian() {
  static const Eigen::Matrix<double, 6, 3> kJ = [] {
    Eigen::Matrix<double, 6, 3> J = Eigen::Matrix<double, 6, 3>::Zero();
    J(kX, 0) = 1.0;
    J(kY, 1) = 1.0;
    J(kYaw, 2) = 1.0;
    return J;
  }();
  return kJ;
}

// Products with an identity R_IS are skipped: exactly equal (R I = R for finite R).
bool tool_camera_aligned(const geometry::RobotExtrinsics& extrinsics) {
  return extrinsics.X_IS.rotation() == Eigen::Matrix3d::Identity();
}

namespace {

PolicyFrames shared_frames(const PolicyInputs& in, const geometry::RobotExtrinsics& extrinsics, bool aligned) {
  PolicyFrames frames{in.X_BO * in.X_OI, in.X_OI.rotation()};
  if (!aligned) frames.R_OS = in.X_OI.rotation() * extrinsics.X_IS.rotation();
  return frames;
}

// A policy's value reset to "not valid, zero metric, task axes = configuration axes", in place.
void reset(PolicyValue& out) {
  out.task.f.setZero();
  out.task.metric.setZero();
  out.R_XC.setIdentity();
  out.identity_jacobian = true;
  out.valid = false;
}

void ee_navigation_at(const PolicyInputs& in, const PolicyFrames& frames, const geometry::RobotExtrinsics& extrinsics,
                      bool aligned, const EeNavigationParams& p, PolicyValue& out) {
  reset(out);  // task axes: B's; R_XC = I
  if (!in.has_tool_pose) {
    return;
  }
  // p_BT = (X_BO X_OI X_IS X_ST).p = X_BI (X_IS p_ST) (geometry::pen_tip_in_building, translation only).
  const Eigen::Vector3d p_IT = aligned ? Eigen::Vector3d(in.X_ST.translation() + extrinsics.X_IS.translation())
                                       : Eigen::Vector3d(extrinsics.X_IS * in.X_ST.translation());
  const Eigen::Vector3d p_BT = frames.X_BI * p_IT;
  const Eigen::Vector2d error = (in.p_BT_target - p_BT).head<2>();
  out.task.f.head<2>() = attractor_accel<2>(error, in.v_ee_B - in.v_BT_target, p.attractor) + in.a_BT_target;
  out.task.metric(kX) = p.weight;
  out.task.metric(kY) = p.weight;
  out.valid = true;
}

void ee_following_at(const PolicyInputs& in, const PolicyFrames& frames, const EeFollowingParams& p,
                     PolicyValue& out) {
  reset(out);  // task axes: O's (gravity-aligned); R_XC = I
  if (!in.has_tool_pose) {
    return;
  }
  // x = -(horizontal offset of T from S), x_0 = 0, in O. Taken horizontally, not along S's axes: pushing
  // 15 N at 0.18 m above I tilts the base, and h_0 x tilt (12 mm at 0.1 rad) would read as an offset that
  // no base motion removes (the base would chase its own lean). Its rate is the base's velocity relative
  // to the tool's commanded one.
  const Eigen::Vector3d p_ST_O = frames.R_OS * in.X_ST.translation();
  const Eigen::Vector3d v_tool_B(in.v_ee_B.x(), in.v_ee_B.y(), 0.0);
  const Eigen::Vector3d v_rel_O = in.v_OI_O - in.X_BO.rotation().transpose() * v_tool_B;
  out.task.f.head<2>() = attractor_accel<2>(p_ST_O.head<2>(), v_rel_O.head<2>(), p.attractor);
  out.task.metric(kX) = p.weight;
  out.task.metric(kY) = p.weight;
  out.valid = true;
}

// prism_plane_geometry without phi (an atan2), which prism tracking needs only on its fallback branch;
// `cos_phi_lever` is |r_h| cos(phi) = u . r_h.
PrismPlaneGeometry plane_geometry(const geometry::RigidTransform& X_BI, const Eigen::Vector3d& p_IP,
                                  const Eigen::Vector3d& p_B_station, double min_horizontal_distance,
                                  double& cos_phi_lever, double& sin_phi_lever) {
  PrismPlaneGeometry g;
  const Eigen::Matrix3d& R_BI = X_BI.rotation();
  const Eigen::Vector3d r = R_BI * p_IP;
  const Eigen::Vector2d to_station = (p_B_station - X_BI.translation()).head<2>();
  g.lever_horizontal = r.head<2>().norm();
  const double distance = to_station.norm();
  if (!(distance >= min_horizontal_distance && g.lever_horizontal >= min_horizontal_distance)) {
    return g;
  }
  const Eigen::Vector2d u = to_station / distance;
  // n = normalize(e_z x (p_BI - p_B_station)) = -(e_z x u).
  const Eigen::Vector3d n(u.y(), -u.x(), 0.0);
  g.d = n.dot(r);
  // J = n . (R_BI (e_z x p_IP)), e_z x p_IP = (-p_IP.y, p_IP.x, 0).
  g.jacobian = n.dot(R_BI * Eigen::Vector3d(-p_IP.y(), p_IP.x(), 0.0));
  cos_phi_lever = u.x() * r.x() + u.y() * r.y();
  sin_phi_lever = u.x() * r.y() - u.y() * r.x();
  g.valid = true;
  return g;
}

void prism_tracking_at(const PolicyInputs& in, const PolicyFrames& frames, const geometry::RobotExtrinsics& extrinsics,
                       const PrismTrackingParams& p, double cos_plane_max_angle, PolicyValue& out) {
  reset(out);
  out.R_XC = in.X_OI.rotation().transpose();
  out.identity_jacobian = false;
  double cos_phi_lever = 0.0, sin_phi_lever = 0.0;
  const PrismPlaneGeometry g = plane_geometry(frames.X_BI, extrinsics.p_IP, in.p_B_station,
                                              p.min_horizontal_distance, cos_phi_lever, sin_phi_lever);
  if (!g.valid) {
    return;
  }
  const double yaw_rate = in.w_OI_I.z();
  const double j_switch = g.lever_horizontal * cos_plane_max_angle;
  // |phi| <= plane_max_angle (in [0, pi]) is cos(phi) >= cos(plane_max_angle): u . r_h >= j_switch.
  if (cos_phi_lever >= j_switch && std::abs(g.jacobian) >= 0.5 * j_switch) {
    // P-6 in one dimension: (J^2 w)^-1 J w f_d = f_d / J.
    const double f_d = attractor_accel(-g.d, g.jacobian * yaw_rate, p.plane);
    out.task.f(kYaw) = f_d / g.jacobian;
    out.task.metric(kYaw) = p.weight * g.jacobian * g.jacobian;
  } else {
    const double phi = fast_atan2(sin_phi_lever, cos_phi_lever);  // within 1 ulp of std::atan2
    out.task.f(kYaw) = attractor_accel(-phi, yaw_rate, p.fallback);
    out.task.metric(kYaw) = p.weight * j_switch * j_switch;
  }
  out.valid = true;
}

void spring_loading_at(const PolicyInputs& in, const SpringLoadingParams& p, PolicyValue& out) {
  reset(out);
  // Task axes: O's (gravity-aligned), R_XC = I. Raising the base by dz shortens p_ST's z by about dz
  // (exactly along z_S; O's z is within the base's tilt of it), so the compression grows by dz. Pushing
  // along z_S instead would, once the 15 N push tilts the base, drag the base reference sideways at
  // sin(tilt) times the loading speed.
  if (!in.has_tool_pose) {
    return;
  }
  const double compression = p.unloaded_height - in.X_ST.translation().z() - in.spring_tare;
  out.task.f(kZ) = attractor_accel(p.set_point - compression, in.v_OI_O.z(), p.attractor);
  const double excess = compression - p.set_point;
  out.task.metric(kZ) = excess > 0.0 ? p.weight * std::exp(-p.decay * excess) : p.weight;
  out.valid = true;
}

void depth_servoing_at(const PolicyInputs& in, const DepthServoingParams& p, PolicyValue& out) {
  reset(out);
  out.R_XC = in.X_OI.rotation().transpose();
  out.identity_jacobian = false;
  if (!in.has_depth) {
    return;
  }
  // Raising the base along z_I by dz shortens the distance by dz: accelerate up by the excess distance.
  // In flight the platform sits lower than its unloaded height by the springs' sag under its own weight
  // (the tare, measured on the ground): its top is platform_offset - spring_tare above the depth camera.
  const double distance = in.depth - (p.platform_offset - in.spring_tare);
  const double v_z_I = in.X_OI.rotation().col(2).dot(in.v_OI_O);  // (R_IO v).z
  out.task.f(kZ) = attractor_accel(distance - p.contact_distance, v_z_I, p.attractor);
  out.task.metric(kZ) = p.weight;
  out.valid = true;
}

}  // namespace

PolicyValue ee_navigation(const PolicyInputs& in, const geometry::RobotExtrinsics& extrinsics,
                          const EeNavigationParams& p) {
  PolicyValue out;
  const bool aligned = tool_camera_aligned(extrinsics);
  ee_navigation_at(in, shared_frames(in, extrinsics, aligned), extrinsics, aligned, p, out);
  return out;
}

PolicyValue spring_loading(const PolicyInputs& in, const geometry::RobotExtrinsics& extrinsics,
                           const SpringLoadingParams& p) {
  (void)extrinsics;
  PolicyValue out;
  spring_loading_at(in, p, out);
  return out;
}

PolicyValue depth_servoing(const PolicyInputs& in, const DepthServoingParams& p) {
  PolicyValue out;
  depth_servoing_at(in, p, out);
  return out;
}

PolicyValue ee_following(const PolicyInputs& in, const geometry::RobotExtrinsics& extrinsics,
                         const EeFollowingParams& p) {
  PolicyValue out;
  ee_following_at(in, shared_frames(in, extrinsics, tool_camera_aligned(extrinsics)), p, out);
  return out;
}

PrismPlaneGeometry prism_plane_geometry(const geometry::RigidTransform& X_BI, const Eigen::Vector3d& p_IP,
                                        const Eigen::Vector3d& p_B_station, double min_horizontal_distance) {
  double cos_phi_lever = 0.0, sin_phi_lever = 0.0;
  PrismPlaneGeometry g =
      plane_geometry(X_BI, p_IP, p_B_station, min_horizontal_distance, cos_phi_lever, sin_phi_lever);
  if (g.valid) g.phi = std::atan2(sin_phi_lever, cos_phi_lever);
  return g;
}

PolicyValue prism_tracking(const PolicyInputs& in, const geometry::RobotExtrinsics& extrinsics,
                           const PrismTrackingParams& p) {
  PolicyValue out;
  prism_tracking_at(in, shared_frames(in, extrinsics, tool_camera_aligned(extrinsics)), extrinsics, p,
                    std::cos(p.plane_max_angle), out);
  return out;
}

PolicyEvaluator::PolicyEvaluator(const PolicyParams& params, const geometry::RobotExtrinsics& extrinsics)
    : params_(params),
      extrinsics_(extrinsics),
      cos_plane_max_angle_(std::cos(params.prism_tracking.plane_max_angle)),
      tool_camera_aligned_(rmp::tool_camera_aligned(extrinsics)) {}

PolicyFrames PolicyEvaluator::evaluate(const PolicyInputs& in, std::array<PolicyValue, kPolicyCount>& out) const {
  const PolicyFrames frames = shared_frames(in, extrinsics_, tool_camera_aligned_);
  ee_navigation_at(in, frames, extrinsics_, tool_camera_aligned_, params_.ee_navigation,
                   out[index_of(PolicyId::kEeNavigation)]);
  spring_loading_at(in, params_.spring_loading, out[index_of(PolicyId::kSpringLoading)]);
  depth_servoing_at(in, params_.depth_servoing, out[index_of(PolicyId::kDepthServoing)]);
  ee_following_at(in, frames, params_.ee_following, out[index_of(PolicyId::kEeFollowing)]);
  prism_tracking_at(in, frames, extrinsics_, params_.prism_tracking, cos_plane_max_angle_,
                    out[index_of(PolicyId::kPrismTracking)]);
  return frames;
}

}  // namespace plumbline::rmp
