#include "missions/report/rigid_alignment.hpp"

#include <algorithm>

#include <Eigen/Geometry>

namespace plumbline::missions {

std::optional<RigidAlignment2d> align_rigid_2d(const std::vector<Eigen::Vector2d>& measured,
                                               const std::vector<Eigen::Vector2d>& design) {
  const std::size_t n = measured.size();
  if (n < 2 || design.size() != n) return std::nullopt;
  // Dynamic sizes: GCC 12 reports a false -Wstringop-overread in Eigen's fixed 2x2 kernels of umeyama.
  Eigen::MatrixXd src(2, n), dst(2, n);
  for (std::size_t i = 0; i < n; ++i) {
    src.col(static_cast<Eigen::Index>(i)) = measured[i];
    dst.col(static_cast<Eigen::Index>(i)) = design[i];
  }
  // Coincident points leave the rotation undefined.
  const Eigen::VectorXd centroid = src.rowwise().mean();
  if ((src.colwise() - centroid).norm() < 1e-12) return std::nullopt;
  const Eigen::MatrixXd T = Eigen::umeyama(src, dst, /*with_scaling=*/false);
  RigidAlignment2d a;
  a.R = T.topLeftCorner<2, 2>();
  a.t = T.topRightCorner<2, 1>();
  for (std::size_t i = 0; i < n; ++i) {
    a.residuals.push_back((a.R * measured[i] + a.t - design[i]).norm());
  }
  double sum = 0.0;
  for (const double r : a.residuals) sum += r;
  a.mean_residual = sum / static_cast<double>(n);
  a.max_residual = *std::max_element(a.residuals.begin(), a.residuals.end());
  return a;
}

}  // namespace plumbline::missions
