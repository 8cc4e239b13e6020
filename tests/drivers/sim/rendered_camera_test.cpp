// The rendered tool camera (synthetic ChArUco image + cv::aruco detection and pose estimation) against
// the analytic noise model: over the same true poses its pose errors are within 2x of the analytic
// model's (the paper's 0.8 mm and 0.2 deg yaw mean errors), and it finds the board in nearly every frame.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "core/geometry/so3.hpp"
#include "drivers/sim/charuco_renderer.hpp"
#include "drivers/sim/sensor_models.hpp"
#include "tests/support/random_samples.hpp"

namespace plumbline::drivers::sim {
namespace {

struct ErrorStats {
  double position = 0.0;  // mean |p error| [m]
  double yaw = 0.0;       // mean |yaw error| [rad]
  int frames = 0;
};

void accumulate(ErrorStats& s, const geometry::RigidTransform& truth, const geometry::RigidTransform& measured) {
  s.position += (measured.translation() - truth.translation()).norm();
  s.yaw += std::abs(geometry::log_so3(truth.rotation().transpose() * measured.rotation()).z());
  ++s.frames;
}

TEST(RenderedToolCamera, PoseErrorsAreWithinTwiceTheAnalyticModel) {
  ToolCameraParams p;
  CharucoRenderer rendered(p, Random(11, RandomStream::kRenderer));
  ToolCameraAnalytic analytic(p, Random(11, RandomStream::kTool));
  plumbline::testing::Sampler sampler(5);
  ErrorStats r, a;
  const int n = 60;
  for (int i = 0; i < n; ++i) {
    // Anywhere in the platform's travel: 20 mm sideways, compression 0-25 mm, yaw +-15 deg, tilt 2 deg.
    const Eigen::Vector3d p_ST(sampler.uniform(-0.012, 0.012), sampler.uniform(-0.012, 0.012),
                               0.120 - sampler.uniform(0.0, 0.025));
    const Eigen::Vector3d rot(sampler.uniform(-0.035, 0.035), sampler.uniform(-0.035, 0.035),
                              sampler.uniform(-0.26, 0.26));
    const geometry::RigidTransform X_ST(geometry::exp_so3(rot), p_ST);
    if (const auto m = rendered.sample(i, X_ST)) accumulate(r, X_ST, m->X_ST);
    accumulate(a, X_ST, analytic.sample(i, X_ST).X_ST);
  }
  ASSERT_GE(r.frames, n * 95 / 100);  // the board is found in (nearly) every frame
  r.position /= r.frames, r.yaw /= r.frames, a.position /= a.frames, a.yaw /= a.frames;
  RecordProperty("rendered_position_mm", std::to_string(r.position * 1e3));
  RecordProperty("rendered_yaw_deg", std::to_string(r.yaw * 180.0 / M_PI));
  std::printf("rendered: %.3f mm %.3f deg; analytic: %.3f mm %.3f deg\n", r.position * 1e3, r.yaw * 180 / M_PI,
              a.position * 1e3, a.yaw * 180 / M_PI);
  EXPECT_LT(r.position, 2.0 * a.position);
  EXPECT_GT(r.position, 0.5 * a.position);
  EXPECT_LT(r.yaw, 2.0 * a.yaw);
  EXPECT_GT(r.yaw, 0.5 * a.yaw);
}

TEST(RenderedToolCamera, TheBoardFrameIsRecoveredNotMirrored) {
  ToolCameraParams p;
  p.pixel_noise = 0.0;
  p.focal_calibration_error = 0.0;
  p.center_calibration_error_px = 0.0;
  CharucoRenderer rendered(p, Random(12, RandomStream::kRenderer));
  const geometry::RigidTransform X_ST(geometry::exp_so3(Eigen::Vector3d(0.0, 0.0, 0.2)),
                                      Eigen::Vector3d(0.004, -0.006, 0.108));
  const auto m = rendered.sample(0, X_ST);
  ASSERT_TRUE(m.has_value());
  EXPECT_GE(rendered.last_corner_count(), 12);
  EXPECT_LT((m->X_ST.translation() - X_ST.translation()).norm(), 2e-3);
  EXPECT_LT(geometry::log_so3(X_ST.rotation().transpose() * m->X_ST.rotation()).norm(), 0.01);
}

}  // namespace
}  // namespace plumbline::drivers::sim
