#include "drivers/sim_host/service_loss_failsafe.hpp"

namespace plumbline::drivers::sim_host {

std::string_view service_loss_action_name(ServiceLossAction action) {
  return action == ServiceLossAction::kHold ? "hold" : "land";
}

void ServiceLossFailsafe::apply(const BaseReference& reference) {
  if (!engaged()) robot_.apply(reference);
}
void ServiceLossFailsafe::apply(const WheelSpeedCommand& command) {
  if (!engaged()) robot_.apply(command);
}
void ServiceLossFailsafe::apply(const PenCommand& command) {
  if (!engaged()) robot_.apply(command);
}

void ServiceLossFailsafe::engage() {
  ++engagements_;
  const TimeNs t = robot_.now();
  robot_.apply(PenCommand{t, false});
  robot_.apply(WheelSpeedCommand{t, {0.0, 0.0, 0.0}});
  if (params_.action == ServiceLossAction::kHold) {
    state_ = State::kHolding;  // the controller keeps tracking the service's last reference
    return;
  }
  descent_start_ = BaseReference{};
  descent_start_.t_ns = t;
  descent_start_.X_OI = robot_.X_OI();
  state_ = State::kLanding;
}

void ServiceLossFailsafe::descend() {
  const TimeNs t = robot_.now();
  const double dt = to_seconds(t - descent_start_.t_ns);
  BaseReference r = descent_start_;
  r.t_ns = t;
  r.X_OI = geometry::RigidTransform(descent_start_.X_OI.rotation(),
                                    descent_start_.X_OI.translation() -
                                        Eigen::Vector3d(0.0, 0.0, params_.descent_speed * dt));
  r.v_OI_O = Eigen::Vector3d(0.0, 0.0, -params_.descent_speed);
  robot_.apply(r);

  const sim::BodyState& body = robot_.base_state();
  const double z_on_legs = robot_.scenario().start.home.z() + robot_.scenario().base.landing_leg_length;
  if (body.p_BI.z() < z_on_legs + params_.landed_margin && body.v_BI_B.norm() < params_.landed_speed) {
    robot_.disarm();
    state_ = State::kLanded;
  }
}

void ServiceLossFailsafe::update(bool service_alive) {
  if (service_alive) service_seen_ = true;
  switch (state_) {
    case State::kPassThrough:
      if (service_seen_ && !service_alive) engage();
      break;
    case State::kHolding:
      if (service_alive) state_ = State::kPassThrough;
      break;
    case State::kLanding:
      descend();
      break;
    case State::kLanded:
      if (service_alive) state_ = State::kPassThrough;
      break;
  }
}

}  // namespace plumbline::drivers::sim_host
