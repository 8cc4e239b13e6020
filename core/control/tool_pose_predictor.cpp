#include "core/control/tool_pose_predictor.hpp"

#include <Eigen/Geometry>

#include "core/geometry/so3.hpp"

namespace plumbline::control {

void ToolPosePredictor::add_base_pose(TimeNs t_ns, const geometry::RigidTransform& X_OS) {
  if (!history_.empty() && t_ns <= history_.back().first) history_.clear();  // time went back: start over
  history_.emplace_back(t_ns, X_OS);
  while (history_.size() > 2 && t_ns - history_[1].first >= history_ns_) history_.pop_front();
}

bool ToolPosePredictor::base_pose_at(TimeNs t_ns, geometry::RigidTransform& X_OS) const {
  if (history_.empty() || t_ns < history_.front().first || t_ns > history_.back().first) return false;
  std::size_t i = 1;
  while (i < history_.size() && history_[i].first < t_ns) ++i;
  if (i == history_.size() || history_[i].first == t_ns) {
    X_OS = history_[i == history_.size() ? i - 1 : i].second;
    return true;
  }
  const auto& [t0, X0] = history_[i - 1];
  const auto& [t1, X1] = history_[i];
  const double s = static_cast<double>(t_ns - t0) / static_cast<double>(t1 - t0);
  const Eigen::Quaterniond q0(X0.rotation()), q1(X1.rotation());
  X_OS = geometry::RigidTransform(q0.slerp(s, q1).normalized(),
                                  (1.0 - s) * X0.translation() + s * X1.translation());
  return true;
}

geometry::RigidTransform ToolPosePredictor::predict(TimeNs t_ns, TimeNs t_sample_ns,
                                                    const geometry::RigidTransform& X_ST,
                                                    const Eigen::Vector3d& v_OT_O, double w_z, bool held) const {
  geometry::RigidTransform X_OS_sample, X_OS_now;
  if (!held || t_sample_ns > t_ns || !base_pose_at(t_sample_ns, X_OS_sample) || !base_pose_at(t_ns, X_OS_now)) {
    return X_ST;
  }
  const double age = to_seconds(t_ns - t_sample_ns);
  const geometry::RigidTransform X_OT_sample = X_OS_sample * X_ST;
  const geometry::RigidTransform X_OT(geometry::rotation_z(w_z * age) * X_OT_sample.rotation(),
                                      X_OT_sample.translation() + age * Eigen::Vector3d(v_OT_O.x(), v_OT_O.y(), 0.0));
  return X_OS_now.inverse() * X_OT;
}

}  // namespace plumbline::control
