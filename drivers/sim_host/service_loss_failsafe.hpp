#pragma once
// ServiceLossFailsafe: the robot's own reaction when the service stops talking to it (its heartbeat
// writer gone or silent for the link timeout, DdsRobotHost::service_alive() false). A robot in the air
// cannot wait for a service that may never come back: the pen retracts at once, then, as configured,
// the base holds its last reference (kHold) or descends at `descent_speed` in O until it stands on the
// floor and the motors go off (kLand, the default: PX4's data-link-loss land mode).
//
// It sits between the DDS host and the mock robot as a RobotInterface: while engaged, the service's
// commands are ignored and the failsafe's own references go to the robot. A landing, once begun, runs
// to the end (a service that comes back mid-descent would otherwise take over a robot half way down);
// after it, or in kHold as soon as the service is back, commands pass through again. Only engaged after
// the service was seen once, so a robot waiting for its first service stays as it is.

#include <cstdint>
#include <string_view>

#include "drivers/robot_interface.hpp"
#include "drivers/sim/mock_robot.hpp"

namespace plumbline::drivers::sim_host {

enum class ServiceLossAction { kHold, kLand };
std::string_view service_loss_action_name(ServiceLossAction action);

struct FailsafeParams {
  ServiceLossAction action = ServiceLossAction::kLand;
  double descent_speed = 0.3;  ///< [m/s] downwards in O (default: a gentle landing, a tenth of PX4's 3 m/s limit)
  /// Landed: I within this of its height on its legs, and slower than landed_speed [m], [m/s].
  double landed_margin = 0.03;
  double landed_speed = 0.05;
};

class ServiceLossFailsafe final : public RobotInterface {
 public:
  enum class State { kPassThrough, kHolding, kLanding, kLanded };

  ServiceLossFailsafe(FailsafeParams params, sim::MockRobot& robot) : params_(params), robot_(robot) {}

  /// Once per robot step with the host's view of the service.
  void update(bool service_alive);

  void apply(const BaseReference& reference) override;
  void apply(const WheelSpeedCommand& command) override;
  void apply(const PenCommand& command) override;
  void step() override { robot_.step(); }
  TimeNs now() const override { return robot_.now(); }
  TimeNs period() const override { return robot_.period(); }
  void take_samples(SensorBatch& batch) override { robot_.take_samples(batch); }

  State state() const { return state_; }
  /// How many times the failsafe engaged (for the process's log).
  std::uint32_t engagements() const { return engagements_; }

 private:
  bool engaged() const { return state_ != State::kPassThrough; }
  void engage();
  void descend();

  FailsafeParams params_;
  sim::MockRobot& robot_;
  State state_ = State::kPassThrough;
  bool service_seen_ = false;
  std::uint32_t engagements_ = 0;
  BaseReference descent_start_;
};

}  // namespace plumbline::drivers::sim_host
