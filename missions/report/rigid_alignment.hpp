#pragma once
// Rigid 2-D least-squares alignment (rotation and translation, no scale) of measured points onto their
// design, as the paper evaluates relative precision (E4: "non-deformable least-squares aligned to the
// nominal corner coordinates"). Solved in closed form by Eigen's Umeyama (1991) without scaling.

#include <optional>
#include <vector>

#include <Eigen/Core>

namespace plumbline::missions {

struct RigidAlignment2d {
  Eigen::Matrix2d R = Eigen::Matrix2d::Identity();  ///< rotation taking measured onto design
  Eigen::Vector2d t = Eigen::Vector2d::Zero();
  std::vector<double> residuals;                      ///< |R m_i + t - d_i| per point [m]
  double mean_residual = 0.0;
  double max_residual = 0.0;
};

/// Aligns `measured` onto `design` (same order, at least two points); nullopt for fewer points or
/// coincident ones.
std::optional<RigidAlignment2d> align_rigid_2d(const std::vector<Eigen::Vector2d>& measured,
                                               const std::vector<Eigen::Vector2d>& design);

}  // namespace plumbline::missions
