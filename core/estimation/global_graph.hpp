#pragma once
// The global graph (SPEC 3.2): the drifting pose X_BO of the odometry frame in the building frame, from
// prism measurements matched by time stamp with the local estimate.
//
// Nodes X_BO(k): one at initialization, then a new one with every n-th measurement (15, about 1 Hz).
// Factors: a reference-frame factor per measurement on the newest node (global_factors.hpp, Cauchy loss
// against reflections), an identity between factor between consecutive nodes (sigma = drift rate *
// sqrt(dt)), and a linear prior carrying the nodes that left the 20 s window (marginalization.hpp).
//
// Initialization (beyond the paper): O and B are both gravity aligned, so X_BO is a yaw and a
// translation to first order; with matched pairs (p_OP_i, p_BP_i) and centroids c_O, c_B, the least-squares
// yaw is closed form,
//   yaw = atan2( sum (o_x b_y - o_y b_x), sum (o_x b_x + o_y b_y) ),  o = p_OP - c_O, b = p_BP - c_B,
//   p_BO = c_B - Rz(yaw) c_O,
// taken once the pairs span init_min_extent horizontally; the graph then refines all six degrees of
// freedom. Without it, a guess (set_initial_guess) starts the graph at the first measurement.
//
// Robustness: the reference-frame factors share one Cauchy loss of reference_cauchy_sigmas; while the RMS
// whitened residual of the last solve exceeds 3 (not converged, e.g. a guess 30 deg off) the scale is
// widened to 100 sigma, a graduated non-convexity in two stages, so the start does not freeze.
// Covariance: the marginal covariance of the newest node from ceres::Covariance with DENSE_SVD and
// null_space_rank = -1, i.e. a pseudo-inverse, so a rank-deficient problem (yaw unobservable while the
// robot stands still) reports a large sigma instead of failing.

#include <deque>
#include <memory>
#include <optional>
#include <vector>

#include <Eigen/Core>
#include <ceres/loss_function.h>
#include <ceres/problem.h>

#include "core/common/time.hpp"
#include "core/estimation/estimator_params.hpp"
#include "core/estimation/local_smoother.hpp"
#include "core/geometry/ceres_manifolds.hpp"
#include "core/geometry/rigid_transform.hpp"

namespace plumbline::estimation {

using Matrix6 = Eigen::Matrix<double, 6, 6>;

/// The closed-form yaw-and-translation alignment of the header; nullopt for fewer than 2 pairs or a
/// degenerate (single-point) spread.
std::optional<geometry::RigidTransform> align_yaw_translation(const std::vector<Eigen::Vector3d>& p_O,
                                                             const std::vector<Eigen::Vector3d>& p_B);

class GlobalGraph {
 public:
  explicit GlobalGraph(const GlobalGraphParams& params, bool closed_form_init = true);
  ~GlobalGraph();
  GlobalGraph(const GlobalGraph&) = delete;
  GlobalGraph& operator=(const GlobalGraph&) = delete;

  /// The guess used instead of the closed form (when closed_form_init is false).
  void set_initial_guess(const geometry::RigidTransform& X_BO) { guess_ = X_BO; }
  /// A prism measurement p_BP at t and the local estimate of the prism p_OP at the same stamp.
  void add(TimeNs t, const Eigen::Vector3d& p_BP, const Eigen::Vector3d& p_OP);
  /// One optimization at 5 Hz: solve, marginalize what left the window, refresh the covariance.
  SolveReport update();

  bool initialized() const { return !nodes_.empty(); }
  /// The newest X_BO (requires initialized()).
  geometry::RigidTransform X_BO() const;
  /// Marginal covariance of the newest node in its tangent [dphi, dp] (rotation on the right).
  const Matrix6& covariance() const { return covariance_; }
  /// 1-sigma of the yaw of R_BO about B's z axis [rad].
  double sigma_yaw() const;
  /// 1-sigma [m] of a point p_O of O mapped to B, along its worst horizontal direction.
  double sigma_horizontal(const Eigen::Vector3d& p_O) const;
  int num_nodes() const { return static_cast<int>(nodes_.size()); }
  bool covariance_ok() const { return covariance_ok_; }
  ceres::Problem& problem() { return *problem_; }

 private:
  struct Node;
  struct Measurement {
    TimeNs t;
    Eigen::Vector3d p_BP;
    Eigen::Vector3d p_OP;
  };
  void initialize(const geometry::RigidTransform& X_BO, TimeNs t);
  void add_node(TimeNs t);
  void add_factor(const Measurement& m);
  void marginalize_old();
  void compute_covariance();

  GlobalGraphParams params_;
  bool closed_form_init_;
  std::optional<geometry::RigidTransform> guess_;
  geometry::PoseManifold pose_manifold_;
  std::unique_ptr<ceres::Problem> problem_;
  std::deque<std::unique_ptr<Node>> nodes_;
  std::vector<Measurement> init_buffer_;
  int since_node_ = 0;
  ceres::ResidualBlockId prior_id_ = nullptr;
  // One loss shared by every reference-frame factor, widened while the graph has not converged (a bad
  // initial yaw makes every residual look like an outlier to a tight Cauchy loss, which would freeze it).
  ceres::LossFunctionWrapper loss_;
  double rms_whitened_ = 0.0;
  Matrix6 covariance_ = Matrix6::Identity();
  bool covariance_ok_ = false;
};

}  // namespace plumbline::estimation
