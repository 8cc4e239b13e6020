#include "drivers/sim/mock_robot.hpp"

#include <cmath>

#include "core/geometry/so3.hpp"
#include "drivers/sim/charuco_renderer.hpp"

namespace plumbline::drivers::sim {
namespace {

constexpr double kGravity = 9.81;
constexpr double kFloorStiffness = 2.0e4;   // per landing foot [N/m] (stable at 1 kHz on 4.6 kg)
constexpr double kFloorDamping = 300.0;     // per foot [N s/m]
constexpr double kFloorFriction = 200.0;    // viscous grip per foot [N s/m], bounded by kFloorMu N
constexpr double kFloorMu = 0.8;
constexpr int kDriftDivider = 10;           // the VIO frame drifts in 10 ms increments

Eigen::Vector3d normal3(Random& r, double sigma) {
  const double x = r.normal(sigma);
  const double y = r.normal(sigma);
  const double z = r.normal(sigma);
  return Eigen::Vector3d(x, y, z);
}

// The truth differs from CAD: the IMU origin's offset moves every sensor, each mount adds its own.
geometry::RobotExtrinsics draw_true_extrinsics(const geometry::RobotExtrinsics& cad, const ExtrinsicsTolerance& tol,
                                               std::uint64_t seed) {
  Random r(seed, RandomStream::kExtrinsics);
  const Eigen::Vector3d imu_offset = normal3(r, tol.imu_origin);
  geometry::RobotExtrinsics e = cad;
  e.p_IP = cad.p_IP - imu_offset + normal3(r, tol.prism_mount);
  e.X_IV = geometry::RigidTransform(cad.X_IV.rotation() * geometry::exp_so3(normal3(r, tol.vio_rotation)),
                                    cad.X_IV.translation() - imu_offset + normal3(r, tol.vio_mount));
  e.X_IS = geometry::RigidTransform(cad.X_IS.rotation() * geometry::exp_so3(normal3(r, tol.tool_camera_rotation)),
                                    cad.X_IS.translation() - imu_offset + normal3(r, tol.tool_camera));
  return e;
}

double body_mass(const Scenario& s) {
  return s.ablation.compliance ? s.base.mass : s.base.mass + s.end_effector.moving_mass;
}

Eigen::Vector3d body_inertia(const Scenario& s) {
  if (s.ablation.compliance) return s.base.inertia_diag;
  // Rigid rods: the platform rides on the base, h above I.
  const double h = s.cad_extrinsics.X_IS.translation().z() + s.end_effector.rest_height;
  const double m = s.end_effector.moving_mass;
  return s.base.inertia_diag + Eigen::Vector3d(m * h * h, m * h * h, 0.0);
}

BodyState start_state(const Scenario& s) {
  BodyState b;
  b.R_BI = Eigen::AngleAxisd(s.start.yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const double landed = s.base.landing_leg_length - body_mass(s) * kGravity / (3.0 * kFloorStiffness);
  b.p_BI = s.start.home + Eigen::Vector3d(0.0, 0.0, std::max(s.start.height, landed));
  return b;
}

}  // namespace

MockRobot::MockRobot(const Scenario& scenario)
    : scenario_(scenario),
      period_(from_seconds(scenario.integrator.step)),
      dt_(to_seconds(period_)),
      controller_divider_(std::max(1, static_cast<int>(std::lround(1.0 / (scenario.impedance.rate_hz * dt_))))),
      true_extrinsics_(draw_true_extrinsics(scenario.cad_extrinsics, scenario.sensors.extrinsics, scenario.seed)),
      ceiling_(scenario.ceiling),
      base_(body_mass(scenario), body_inertia(scenario)),
      controller_(scenario.impedance, scenario.base.mass + scenario.end_effector.moving_mass, body_inertia(scenario)),
      ee_(scenario.end_effector, scenario.wheels, scenario.ablation, ceiling_, true_extrinsics_.X_IS,
          Eigen::Vector3d(0.0, 0.0, -kGravity), body_inertia(scenario).x()),
      pen_(scenario.pen, Random(scenario.seed, RandomStream::kPen)),
      disturbance_random_(scenario.seed, RandomStream::kDisturbance),
      force_disturbance_(scenario.disturbance.force_sigma, scenario.disturbance.force_sigma,
                         scenario.disturbance.vertical_force_sigma, scenario.disturbance.force_tau, dt_,
                         disturbance_random_),
      torque_disturbance_(scenario.disturbance.torque_sigma, scenario.disturbance.torque_tau, dt_,
                          disturbance_random_),
      imu_(scenario.sensors.imu, Random(scenario.seed, RandomStream::kImu)),
      vio_(scenario.sensors.vio, scenario.ablation.perfect_state, Random(scenario.seed, RandomStream::kVio),
           geometry::RigidTransform(start_state(scenario).R_BI, start_state(scenario).p_BI) * true_extrinsics_.X_IV),
      prism_(scenario.sensors.prism, scenario.station, Random(scenario.seed, RandomStream::kPrism)),
      tool_analytic_(scenario.sensors.tool, Random(scenario.seed, RandomStream::kTool)),
      depth_(scenario.sensors.depth, Random(scenario.seed, RandomStream::kDepth)),
      imu_clock_(scenario.sensors.imu.timing, scenario.seed, 0),
      vio_clock_(scenario.sensors.vio.timing, scenario.seed, 1),
      prism_clock_(scenario.sensors.prism.timing, scenario.seed, 2),
      tool_clock_(scenario.sensors.tool.timing, scenario.seed, 3),
      depth_clock_(scenario.sensors.depth.timing, scenario.seed, 4),
      wheel_clock_(scenario.sensors.servos.wheel_timing, scenario.seed, 5),
      pen_clock_(scenario.sensors.servos.pen_timing, scenario.seed, 6) {
  if (scenario.sensors.tool.rendered) {
    tool_rendered_ = std::make_unique<CharucoRenderer>(scenario.sensors.tool, Random(scenario.seed, RandomStream::kRenderer));
  }
  set_base_state(start_state(scenario));
}

MockRobot::~MockRobot() = default;

void MockRobot::set_base_state(const BodyState& state) {
  base_.state() = state;
  ee_.reset(state);
  truth_history_.fill(TruthInO{});  // a placed base has no past
  feedback_error_X_ = geometry::RigidTransform();
  feedback_error_v_.setZero();
  v_at_last_imu_ = state.v_BI_B;
  t_last_imu_ = t_;
  p_BV_at_last_drift_ = (X_BI() * true_extrinsics_.X_IV).translation();
  t_last_drift_ = t_;
}

void MockRobot::apply(const BaseReference& reference) {
  if (reference.motors_on) {
    controller_.set_reference(reference);
  } else {
    controller_.disarm();
  }
  if (reference.motors_on && reference.feedback.valid) {
    const TruthInO truth = truth_at(reference.t_ns);
    feedback_error_X_ = reference.feedback.X_OI * truth.X_OI.inverse();
    feedback_error_v_ = reference.feedback.v_OI_O - truth.v_OI_O;
  } else {
    feedback_error_X_ = geometry::RigidTransform();
    feedback_error_v_.setZero();
  }
}

MockRobot::TruthInO MockRobot::truth_in_O() const { return {t_, X_OI(), v_OI_O()}; }

MockRobot::TruthInO MockRobot::truth_at(TimeNs t_ns) const {
  if (t_ns >= t_) return truth_in_O();
  // Newest first: the kept steps are in time order behind truth_next_.
  const TruthInO* oldest = nullptr;
  for (std::size_t k = 1; k <= kTruthHistory; ++k) {
    const TruthInO& e = truth_history_[(truth_next_ + kTruthHistory - k) % kTruthHistory];
    if (e.t_ns < 0) break;
    if (e.t_ns <= t_ns) return e;
    oldest = &e;
  }
  return oldest != nullptr ? *oldest : truth_in_O();
}

void MockRobot::apply(const WheelSpeedCommand& command) { ee_.set_wheel_command(command.omega); }

void MockRobot::apply(const PenCommand& command) { pen_.command(command.extend, t_); }

geometry::RigidTransform MockRobot::X_ST() const { return (X_BI() * true_extrinsics_.X_IS).inverse() * ee_.X_BT(); }

Eigen::Vector3d MockRobot::disturbance_force() const {
  if (!controller_.armed()) return Eigen::Vector3d::Zero();
  const double* f = force_disturbance_.value();
  return Eigen::Vector3d(f[0], f[1], f[2]);
}

void MockRobot::add_floor_forces() {
  const BodyState& s = base_.state();
  const double floor_z = scenario_.start.home.z();
  const double r = scenario_.base.landing_leg_radius;
  for (int i = 0; i < 3; ++i) {
    const double a = i * 2.0 * M_PI / 3.0;
    const Eigen::Vector3d foot =
        s.p_BI + s.R_BI * Eigen::Vector3d(r * std::cos(a), r * std::sin(a), -scenario_.base.landing_leg_length);
    const double penetration = floor_z - foot.z();
    if (penetration <= 0.0) continue;
    const Eigen::Vector3d v = base_.point_velocity(foot);
    const double normal = std::max(0.0, kFloorStiffness * penetration - kFloorDamping * v.z());
    Eigen::Vector2d grip = -kFloorFriction * v.head<2>();
    if (grip.norm() > kFloorMu * normal) grip *= kFloorMu * normal / grip.norm();
    base_.add_force_at(Eigen::Vector3d(grip.x(), grip.y(), normal), foot);
  }
}

void MockRobot::step() {
  BodyState& s = base_.state();
  const TruthInO truth = truth_in_O();
  truth_history_[truth_next_] = truth;
  truth_next_ = (truth_next_ + 1) % kTruthHistory;
  if (step_index_ % controller_divider_ == 0) {
    // What the controller believes: the true state with the latest feedback's error.
    const geometry::RigidTransform X_OI = feedback_error_X_ * truth.X_OI;
    const Eigen::Vector3d v_OI_O = truth.v_OI_O + feedback_error_v_;
    const Wrench w = controller_.compute(X_OI, v_OI_O, s.w_BI_I, controller_divider_ * dt_);
    // The wrench is in the controller's O; the believed attitude turns it into the body, the true
    // attitude into B.
    const Eigen::Matrix3d R_BO_controller = X_BI().rotation() * X_OI.rotation().transpose();
    command_.force = R_BO_controller * w.force;
    command_.torque = w.torque;
  }

  base_.clear_forces();
  base_.add_force(Eigen::Vector3d(0.0, 0.0, -base_.mass() * kGravity));
  Eigen::Vector3d thrust = command_.force;
  if (scenario_.ceiling_effect.enabled) {
    const Eigen::Vector3d up = s.R_BI.col(2);
    const double h = std::max(scenario_.ceiling_effect.min_distance, ceiling_.height(s.p_BI.x(), s.p_BI.y()) - s.p_BI.z());
    const double R = scenario_.ceiling_effect.rotor_radius;
    const double factor = 0.5 + 0.5 * std::sqrt(1.0 + R * R / (8.0 * h * h));
    thrust += (factor - 1.0) * std::max(0.0, thrust.dot(up)) * up;
  }
  base_.add_force(thrust);
  base_.add_torque_body(command_.torque);
  // The disturbance is the flight's (turbulence, the rotors' own wash): it acts while the motors run. Both
  // processes step regardless, so a seed's disturbance in flight does not depend on the time on the ground.
  const double* f = force_disturbance_.step(disturbance_random_);
  const double* tau = torque_disturbance_.step(disturbance_random_);
  if (controller_.armed()) {
    base_.add_force(Eigen::Vector3d(f[0], f[1], f[2]));
    base_.add_torque_body(Eigen::Vector3d(tau[0], tau[1], tau[2]));
  }
  add_floor_forces();
  ee_.add_forces(base_);

  base_.update_velocity(dt_);
  ee_.update_velocity(dt_);
  ee_.solve_friction(base_, dt_);
  base_.update_position(dt_);
  ee_.update_position(base_, dt_);
  if (step_index_ % 1000 == 999) base_.normalize();

  ++step_index_;
  t_ += period_;

  const geometry::RigidTransform X_BT = ee_.X_BT();
  pen_.update(t_, X_BT.translation(), ceiling_.height(X_BT.translation().x(), X_BT.translation().y()));
  if (step_index_ % kDriftDivider == 0) {
    const Eigen::Vector3d p_BV = (X_BI() * true_extrinsics_.X_IV).translation();
    vio_.advance(to_seconds(t_ - t_last_drift_), (p_BV - p_BV_at_last_drift_).norm());
    p_BV_at_last_drift_ = p_BV;
    t_last_drift_ = t_;
  }
  sample_sensors();
}

void MockRobot::sample_sensors() {
  const BodyState& s = base_.state();
  const geometry::RigidTransform X_BI = this->X_BI();
  const Eigen::Vector3d p_BP = X_BI * true_extrinsics_.p_IP;
  prism_.update_lock(t_, p_BP, s.p_BI);

  if (imu_clock_.slot(t_)) {
    // The specific force is the mean acceleration over the interval since the last slot (the
    // ADIS16448's internal averaging), which also filters the contact's 1 kHz ripple.
    const double dt = to_seconds(t_ - t_last_imu_);
    const Eigen::Vector3d a_B = (s.v_BI_B - v_at_last_imu_) / dt;
    v_at_last_imu_ = s.v_BI_B;
    t_last_imu_ = t_;
    const ImuSample sample = imu_.sample(t_, s.R_BI, a_B, s.w_BI_I, dt);
    if (!imu_clock_.in_dropout(t_)) imu_line_.push(t_ + imu_clock_.latency(), sample);
  }
  if (vio_clock_.due(t_)) {
    vio_line_.push(t_ + vio_clock_.latency(), vio_.sample(t_, X_BI * true_extrinsics_.X_IV));
  }
  if (prism_clock_.due(t_)) {
    if (auto sample = prism_.sample(t_, p_BP)) prism_line_.push(t_ + prism_clock_.latency(), *sample);
  }
  if (tool_clock_.due(t_)) {
    if (tool_rendered_) {
      if (auto sample = tool_rendered_->sample(t_, X_ST())) tool_line_.push(t_ + tool_clock_.latency(), *sample);
    } else {
      tool_line_.push(t_ + tool_clock_.latency(), tool_analytic_.sample(t_, X_ST()));
    }
  }
  if (depth_clock_.due(t_)) {
    if (auto sample = depth_.sample(t_, X_BI, ceiling_)) depth_line_.push(t_ + depth_clock_.latency(), *sample);
  }
  if (wheel_clock_.due(t_)) {
    WheelStateSample w;
    w.t_ns = t_;
    w.omega = ee_.measured_wheel_speeds();
    wheel_line_.push(t_ + wheel_clock_.latency(), w);
  }
  if (pen_clock_.due(t_)) {
    PenStateSample p;
    p.t_ns = t_;
    p.extended = pen_.extended();
    pen_line_.push(t_ + pen_clock_.latency(), p);
  }
}

void MockRobot::take_samples(SensorBatch& batch) {
  batch.clear();
  imu_line_.pop_ready(t_, batch.imu);
  vio_line_.pop_ready(t_, batch.vio);
  prism_line_.pop_ready(t_, batch.prism);
  tool_line_.pop_ready(t_, batch.tool);
  depth_line_.pop_ready(t_, batch.depth);
  pen_line_.pop_ready(t_, batch.pen);
  wheel_line_.pop_ready(t_, batch.wheels);
}

}  // namespace plumbline::drivers::sim
