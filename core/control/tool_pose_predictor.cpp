#include "core/control/tool_pose_predictor.hpp"

#include <Eigen/Geometry>

#include "core/geometry/so3.hpp"

namespace plumbline::control {

void ToolPosePredictor::add_base_pose(TimeNs t_ns, const geometry::RigidTransform& X_OS) {
  if (size_ > 0 && t_ns <= at(size_ - 1).t_ns) size_ = 0;  // time went back: start over
  if (size_ == kCapacity) first_ = (first_ + 1) % kCapacity, --size_;
  ring_[(first_ + size_) % kCapacity] = {t_ns, X_OS};
  ++size_;
  // Keep the newest pose at or before t - history (it brackets a sample that old) and all after it.
  while (size_ > 2 && t_ns - at(1).t_ns >= history_ns_) first_ = (first_ + 1) % kCapacity, --size_;
}

bool ToolPosePredictor::base_pose_at(TimeNs t_ns, geometry::RigidTransform& X_OS) const {
  if (size_ == 0 || t_ns < at(0).t_ns || t_ns > at(size_ - 1).t_ns) return false;
  std::size_t i = size_ - 1;  // samples are recent: search from the newest
  while (i > 0 && at(i - 1).t_ns >= t_ns) --i;
  const Entry& e1 = at(i);
  if (i == 0 || e1.t_ns == t_ns) {
    X_OS = e1.X_OS;
    return true;
  }
  const Entry& e0 = at(i - 1);
  const double s = static_cast<double>(t_ns - e0.t_ns) / static_cast<double>(e1.t_ns - e0.t_ns);
  const Eigen::Quaterniond q0(e0.X_OS.rotation()), q1(e1.X_OS.rotation());
  X_OS = geometry::RigidTransform(q0.slerp(s, q1).normalized(),
                                  (1.0 - s) * e0.X_OS.translation() + s * e1.X_OS.translation());
  return true;
}

geometry::RigidTransform ToolPosePredictor::predict(TimeNs t_ns, TimeNs t_sample_ns,
                                                    const geometry::RigidTransform& X_ST,
                                                    const Eigen::Matrix3d& R_BO,
                                                    const Eigen::Vector3d& ee_velocity_B, bool held) const {
  geometry::RigidTransform X_OS_sample, X_OS_now;
  if (!held || t_sample_ns > t_ns || !base_pose_at(t_sample_ns, X_OS_sample) || !base_pose_at(t_ns, X_OS_now)) {
    return X_ST;
  }
  const double age = to_seconds(t_ns - t_sample_ns);
  const Eigen::Vector3d v_OT_O = R_BO.transpose() * Eigen::Vector3d(ee_velocity_B.x(), ee_velocity_B.y(), 0.0);
  const geometry::RigidTransform X_OT_sample = X_OS_sample * X_ST;
  const geometry::RigidTransform X_OT(geometry::rotation_z(ee_velocity_B.z() * age) * X_OT_sample.rotation(),
                                      X_OT_sample.translation() + age * v_OT_O);
  return X_OS_now.inverse() * X_OT;
}

}  // namespace plumbline::control
