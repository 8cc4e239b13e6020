#include "service/runtime/contact_anchor.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace plumbline::runtime {
namespace {

// A gap in the wheel servos' reports longer than this is not integrated across (the last speed is unknown).
constexpr TimeNs kMaxWheelGapNs = 100 * kNsPerMillisecond;

}  // namespace

ContactAnchor::ContactAnchor(ContactAnchorParams params, const control::OmniWheelGeometry& wheels)
    : params_(params), kinematics_(wheels) {}

double ContactAnchor::sigma() const {
  return active_ ? std::sqrt(P_) : std::numeric_limits<double>::infinity();
}

void ContactAnchor::reset() {
  active_ = false;
  contact_since_ = -1;
  D_.setZero();
  omega_.setZero();
  wheel_t_ = -1;
  rolled_variance_ = 0.0;
  creep_t_ = -1;
  history_.clear();
}

void ContactAnchor::roll(const std::vector<drivers::WheelStateSample>& wheels, const Eigen::Matrix3d& R_BT) {
  for (const drivers::WheelStateSample& s : wheels) {
    if (s.t_ns <= wheel_t_) continue;
    const Eigen::Vector3d omega(s.omega[0], s.omega[1], s.omega[2]);
    if (wheel_t_ >= 0 && s.t_ns - wheel_t_ <= kMaxWheelGapNs) {
      // Trapezoidal: the servo reports a speed at its stamp; in between it changed smoothly.
      const Eigen::Vector3d twist_T = kinematics_.forward(0.5 * (omega_ + omega));
      const Eigen::Vector2d v_B = (R_BT * Eigen::Vector3d(twist_T.x(), twist_T.y(), 0.0)).head<2>();
      const Eigen::Vector2d step = v_B * to_seconds(s.t_ns - wheel_t_);
      D_ += step;
      const double e = params_.odometry_error_per_meter * step.norm();
      rolled_variance_ += e * e;
    }
    omega_ = omega;
    wheel_t_ = s.t_ns;
  }
}

void ContactAnchor::measure(const PrismSample& s, const Eigen::Vector3d& p_B_station) {
  if (history_.empty() || s.t_ns < history_.front().t_ns) return;  // older than the contact's history
  auto it = std::lower_bound(history_.begin(), history_.end(), s.t_ns,
                             [](const Entry& e, TimeNs t) { return e.t_ns < t; });
  if (it == history_.end() || (it != history_.begin() && s.t_ns - std::prev(it)->t_ns < it->t_ns - s.t_ns)) {
    it = std::prev(it);
  }
  const Eigen::Vector2d z = s.p_BP.head<2>() + it->tip_lever - it->D;
  const double sigma = params_.prism_sigma + params_.prism_sigma_per_range * (s.p_BP - p_B_station).norm();
  const double R = sigma * sigma;
  const Eigen::Vector2d innovation = z - c_;
  const double S = P_ + R;
  if (innovation.cwiseAbs().maxCoeff() > params_.gate_sigmas * std::sqrt(S)) {
    ++rejected_;
    if (++rejected_in_a_row_ >= params_.max_rejected_in_a_row) {
      // A skid: the tip is no longer where the wheels say. Start over from the estimate.
      active_ = false;
      contact_since_ = -1;
      ++restarts_;
    }
    return;
  }
  rejected_in_a_row_ = 0;
  const double K = P_ / S;
  c_ += K * innovation;
  P_ *= 1.0 - K;
  ++used_;
}

geometry::RigidTransform ContactAnchor::apply(const Inputs& in) {
  correction_.setZero();
  if (!params_.enabled || !in.in_contact || in.compression < params_.min_compression) {
    reset();
    return in.X_BO;
  }
  if (contact_since_ < 0) contact_since_ = in.t_ns;
  if (in.wheels != nullptr) roll(*in.wheels, in.R_BT);
  if (creep_t_ >= 0) rolled_variance_ += params_.creep_sigma * params_.creep_sigma * to_seconds(in.t_ns - creep_t_);
  creep_t_ = in.t_ns;

  const Eigen::Vector2d tip_lever = (in.X_BO.rotation() * (in.p_OT - in.p_OP)).head<2>();
  history_.push_back({in.t_ns, D_, tip_lever});
  const TimeNs keep = static_cast<TimeNs>(params_.history * 1e9);
  while (history_.size() > 1 && history_.front().t_ns < in.t_ns - keep) history_.pop_front();

  const Eigen::Vector2d p_BT = (in.X_BO * in.p_OT).head<2>();
  if (!active_) {
    if (to_seconds(in.t_ns - contact_since_) < params_.settle_time) return in.X_BO;
    // Starts from the estimate's tip, as uncertain as the estimate says.
    active_ = true;
      c_ = p_BT - D_;
    const double sigma0 = std::clamp(std::isfinite(in.sigma_p_BT) ? in.sigma_p_BT : 1.0, 1e-4, 1.0);
    P_ = sigma0 * sigma0;
    rolled_variance_ = 0.0;
    used_ = 0;
    rejected_ = 0;
    rejected_in_a_row_ = 0;
  }
  P_ += rolled_variance_;
  rolled_variance_ = 0.0;
  if (in.prism != nullptr) {
    for (const PrismSample& s : *in.prism) {
      if (active_) measure(s, in.p_B_station);
    }
  }
  if (!active_) return in.X_BO;  // a skid this cycle
  correction_ = c_ + D_ - p_BT;
  return geometry::RigidTransform(in.X_BO.rotation(),
                                  in.X_BO.translation() + Eigen::Vector3d(correction_.x(), correction_.y(), 0.0));
}

}  // namespace plumbline::runtime
