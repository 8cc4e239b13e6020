#pragma once
// Where the mission runtime gets the robot's state from: the estimator (core/estimation) fed with the
// robot's sensor samples, or, for the paper's design-validation experiment and the controller's own
// tests, the mock robot's ground truth (the paper's motion capture, "perfect state").

#include <Eigen/Core>

#include "core/common/time.hpp"
#include "core/geometry/rigid_transform.hpp"
#include "drivers/robot_interface.hpp"

namespace plumbline::runtime {

/// The state one control cycle works with.
struct StateEstimate {
  geometry::RigidTransform X_OI;                     ///< base in the odometry frame
  Eigen::Vector3d v_OI_O = Eigen::Vector3d::Zero();  ///< [m/s], in O
  Eigen::Vector3d w_OI_I = Eigen::Vector3d::Zero();  ///< [rad/s], in I
  geometry::RigidTransform X_BO;                     ///< odometry frame in the building frame
  double sigma_p_BT_xy = 0.0;                        ///< horizontal 1-sigma of the pen tip [m]
  double sigma_yaw_BO = 0.0;                         ///< 1-sigma of the global yaw [rad]
  Eigen::Matrix2d cov_p_BT_xy = Eigen::Matrix2d::Zero();
  bool healthy = true;       ///< converged and not diverged
  /// Why not healthy, for the operator (a static string; null when healthy).
  const char* problem = nullptr;
  /// Unhealthy only because the newest solve is old (carried by the IMU since): the sequencer holds
  /// instead of landing.
  bool stale = false;
  bool initialized = true;   ///< a global alignment exists (X_BO meaningful)
};

class StateSource {
 public:
  virtual ~StateSource() = default;
  /// The samples that arrived this cycle (time-stamp ordered per stream).
  virtual void add(const drivers::SensorBatch& batch) = 0;
  /// The state at sensor time `t_ns` (propagated to it); `X_ST` is the latest tool pose, for the pen
  /// tip's uncertainty.
  virtual StateEstimate estimate(TimeNs t_ns, const geometry::RigidTransform& X_ST) = 0;
  /// Starts the estimate over (a diverged or failed estimator, on the ground), `yaw_BI` the heading guess
  /// until it is aligned again. Sources that cannot diverge (ground truth) ignore it.
  virtual void restart(double /*yaw_BI*/) {}
};

}  // namespace plumbline::runtime
