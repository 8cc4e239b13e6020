// ContactAnchor: in contact the tip moves only with the wheels, so every prism sample of the contact pins
// it, whatever the odometry frame's drift does to the estimate; a reflection is dropped, a skid starts the
// anchor over, and out of contact (or lightly pressed, or disabled) nothing changes.
#include "service/runtime/contact_anchor.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <random>

#include "core/geometry/so3.hpp"

namespace plumbline::runtime {
namespace {

using geometry::RigidTransform;

constexpr TimeNs kCycle = 5 * kNsPerMillisecond;
constexpr TimeNs kPrismPeriod = kNsPerSecond / 15;
constexpr TimeNs kPrismLatency = 30 * kNsPerMillisecond;
constexpr TimeNs kWheelPeriod = 20 * kNsPerMillisecond;

/// A tool pressed on the ceiling at 6 m from the station (3.9 mm per prism sample, as the mock), rolled
/// by its wheels, under an estimate whose X_BO random-walks by 1 mm/sqrt(s) horizontally (the VIO's yaw
/// drift seen at the robot).
struct Contact {
  ContactAnchorParams params;
  control::OmniWheelGeometry wheels;
  control::OmniWheelKinematics kinematics{wheels};
  RigidTransform X_BO_true{geometry::rotation_z(0.4), Eigen::Vector3d(2.0, 2.0, 0.0)};
  Eigen::Matrix3d R_BT = geometry::rotation_z(1.1);
  Eigen::Vector3d p_B_station{1.0, 1.0, 1.6};
  Eigen::Vector3d tip0{6.0, 4.0, 3.0};
  Eigen::Vector3d lever_B{0.12, 0.07, 0.30};  // tip minus prism
  Eigen::Vector2d twist_T = Eigen::Vector2d::Zero();  // rolling velocity in T [m/s]
  std::mt19937 random{7};
  std::normal_distribution<double> normal{0.0, 1.0};
  double prism_sigma = 1.5e-3 + 4e-4 * 6.0;

  Eigen::Vector3d rolled = Eigen::Vector3d::Zero();  // true displacement of the tip in B
  Eigen::Vector2d drift = Eigen::Vector2d::Zero();   // the estimate's X_BO error
  std::vector<std::pair<TimeNs, Eigen::Vector3d>> pending_prism;  // (arrival, sample at stamp)
  std::vector<PrismSample> prism_batch;
  std::vector<drivers::WheelStateSample> wheel_batch;
  std::optional<Eigen::Vector3d> outlier;  // added to the next prism sample
  TimeNs t = 0;

  Eigen::Vector3d tip() const { return tip0 + rolled; }

  /// One 200 Hz cycle; returns the anchored tip's horizontal error [m] (the estimate's if not anchored).
  double cycle(ContactAnchor& anchor, bool in_contact = true, double compression = 0.015) {
    t += kCycle;
    const double dt = to_seconds(kCycle);
    const Eigen::Vector3d v_B = R_BT * Eigen::Vector3d(twist_T.x(), twist_T.y(), 0.0);
    rolled += v_B * dt;
    drift += 1e-3 * std::sqrt(dt) * Eigen::Vector2d(normal(random), normal(random));
    prism_batch.clear();
    wheel_batch.clear();
    if (t % kPrismPeriod < kCycle) {
      Eigen::Vector3d p = tip() - lever_B + prism_sigma * Eigen::Vector3d(normal(random), normal(random), normal(random));
      if (outlier) {
        p += *outlier;
        outlier.reset();
      }
      pending_prism.emplace_back(t + kPrismLatency, p);
    }
    for (auto it = pending_prism.begin(); it != pending_prism.end();) {
      if (it->first <= t) {
        prism_batch.push_back(PrismSample{it->first - kPrismLatency, it->second});
        it = pending_prism.erase(it);
      } else {
        ++it;
      }
    }
    if (t % kWheelPeriod < kCycle) {
      const Eigen::Vector3d omega = kinematics.inverse(Eigen::Vector3d(twist_T.x(), twist_T.y(), 0.0));
      wheel_batch.push_back(drivers::WheelStateSample{t, {omega.x(), omega.y(), omega.z()}});
    }
    const RigidTransform X_BO_estimate(X_BO_true.rotation(),
                                       X_BO_true.translation() + Eigen::Vector3d(drift.x(), drift.y(), 0.0));
    ContactAnchor::Inputs in;
    in.t_ns = t;
    in.in_contact = in_contact;
    in.compression = compression;
    in.X_BO = X_BO_estimate;
    in.p_OT = X_BO_true.inverse() * tip();
    in.p_OP = X_BO_true.inverse() * (tip() - lever_B);
    in.R_BT = R_BT;
    in.p_B_station = p_B_station;
    in.sigma_p_BT = 1e-3;
    in.prism = &prism_batch;
    in.wheels = &wheel_batch;
    last_X_BO_in = X_BO_estimate;
    last_X_BO_out = anchor.apply(in);
    return ((last_X_BO_out * in.p_OT) - tip()).head<2>().norm();
  }
  double estimate_error() const { return drift.norm(); }
  RigidTransform last_X_BO_in;
  RigidTransform last_X_BO_out;
};

bool same(const RigidTransform& a, const RigidTransform& b) {
  return a.translation() == b.translation() && a.rotation() == b.rotation();
}

TEST(ContactAnchor, AStillContactAveragesEveryPrismSampleWhileTheEstimateDrifts) {
  Contact c;
  ContactAnchor anchor(c.params, c.wheels);
  double error = 0.0;
  double worst_after_5s = 0.0;
  for (int k = 0; k < 2000; ++k) {  // 10 s
    error = c.cycle(anchor);
    if (k > 1000) worst_after_5s = std::max(worst_after_5s, error);
  }
  std::printf("still, 10 s: anchored tip error %.2f mm (worst after 5 s %.2f mm, sigma %.2f mm, %d samples); "
              "the estimate's %.2f mm\n",
              error * 1e3, worst_after_5s * 1e3, anchor.sigma() * 1e3, anchor.samples_used(), c.estimate_error() * 1e3);
  EXPECT_TRUE(anchor.active());
  EXPECT_GT(anchor.samples_used(), 140);
  EXPECT_LT(error, 0.8e-3);
  EXPECT_LT(worst_after_5s, 1.2e-3);
  EXPECT_LT(anchor.sigma(), 0.5e-3);
}

TEST(ContactAnchor, RollingOnTheWheelsIsFollowed) {
  Contact c;
  ContactAnchor anchor(c.params, c.wheels);
  for (int k = 0; k < 600; ++k) c.cycle(anchor);  // 3 s still
  c.twist_T = Eigen::Vector2d(0.008, -0.006);       // 1 cm/s for 3 s
  double worst = 0.0;
  for (int k = 0; k < 600; ++k) worst = std::max(worst, c.cycle(anchor));
  c.twist_T.setZero();
  double error = 0.0;
  for (int k = 0; k < 400; ++k) error = c.cycle(anchor);
  std::printf("rolled %.1f mm: worst anchored error while rolling %.2f mm, after %.2f mm\n", c.rolled.norm() * 1e3,
              worst * 1e3, error * 1e3);
  EXPECT_GT(c.rolled.norm(), 0.029);
  EXPECT_LT(worst, 1.5e-3);
  EXPECT_LT(error, 1.0e-3);
}

TEST(ContactAnchor, AReflectionIsDroppedAndASkidStartsOver) {
  Contact c;
  ContactAnchor anchor(c.params, c.wheels);
  for (int k = 0; k < 1000; ++k) c.cycle(anchor);
  c.outlier = Eigen::Vector3d(0.05, 0.0, 0.0);
  double error = 0.0;
  for (int k = 0; k < 100; ++k) error = c.cycle(anchor);
  EXPECT_EQ(anchor.samples_rejected(), 1);
  EXPECT_EQ(anchor.restarts(), 0);
  EXPECT_LT(error, 1.0e-3);
  // The tip skids 2 cm without the wheels turning: the samples stop agreeing, the anchor starts over
  // from the estimate and settles again.
  c.tip0 += Eigen::Vector3d(0.02, 0.0, 0.0);
  for (int k = 0; k < 1200; ++k) error = c.cycle(anchor);
  std::printf("after a 2 cm skid: %d restart, anchored error %.2f mm\n", anchor.restarts(), error * 1e3);
  EXPECT_EQ(anchor.restarts(), 1);
  EXPECT_TRUE(anchor.active());
  EXPECT_LT(error, 1.5e-3);
}

TEST(ContactAnchor, OutOfContactLightlyPressedOrDisabledNothingChanges) {
  Contact c;
  ContactAnchor anchor(c.params, c.wheels);
  for (int k = 0; k < 200; ++k) {
    c.cycle(anchor, false);
    EXPECT_TRUE(same(c.last_X_BO_out, c.last_X_BO_in));
  }
  for (int k = 0; k < 200; ++k) {
    c.cycle(anchor, true, 0.005);
    EXPECT_TRUE(same(c.last_X_BO_out, c.last_X_BO_in));
  }
  EXPECT_FALSE(anchor.active());
  ContactAnchorParams off;
  off.enabled = false;
  ContactAnchor disabled(off, c.wheels);
  for (int k = 0; k < 400; ++k) {
    c.cycle(disabled);
    EXPECT_TRUE(same(c.last_X_BO_out, c.last_X_BO_in));
  }
  // Pressed, it starts after the settle time and corrects only horizontally.
  for (int k = 0; k < 100; ++k) c.cycle(anchor);
  EXPECT_TRUE(anchor.active());
  EXPECT_DOUBLE_EQ(c.last_X_BO_out.translation().z(), c.last_X_BO_in.translation().z());
  EXPECT_TRUE(c.last_X_BO_out.rotation() == c.last_X_BO_in.rotation());
}

}  // namespace
}  // namespace plumbline::runtime
