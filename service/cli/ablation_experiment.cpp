#include "service/cli/ablation_experiment.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "core/control/navigation_cycle.hpp"
#include "core/control/tool_pose_predictor.hpp"
#include "drivers/sim/mock_robot.hpp"
#include "service/cli/circle_trajectory.hpp"
#include "service/runtime/perfect_state_source.hpp"

namespace plumbline::experiments {
namespace {

using drivers::sim::AblationSwitches;
using drivers::sim::BodyState;
using drivers::sim::MockRobot;
using drivers::sim::Scenario;

// The paper's Table (design validation): MAE, STD, P90 [mm] of the end-effector (xy) and base (xyz).
struct PaperRow {
  double ee[3];
  double base[3];
};
constexpr PaperRow kPaper[kAblationConfigs] = {
    {{22.6, 13.0, 43.5}, {21.6, 9.0, 33.8}},
    {{14.5, 7.9, 25.0}, {13.2, 5.8, 20.8}},
    {{33.1, 15.3, 54.5}, {15.4, 6.2, 23.6}},
    {{1.3, 0.8, 2.4}, {7.7, 1.5, 9.8}},
    {{1.0, 0.5, 1.7}, {12.2, 3.4, 15.6}},
};

struct RunErrors {
  std::vector<double> ee, base;
  double sim_time = 0.0;
  double normal_force_sum = 0.0;  // [N] summed over the error samples
};

constexpr TimeNs kToolStale = 100 * kNsPerMillisecond;   // as the mission runtime (RuntimeParams)
constexpr TimeNs kDepthStale = 150 * kNsPerMillisecond;
constexpr double kContactCompression = 0.003;  // [m] the sequencer's contact threshold (SequencerParams)
constexpr double kContactDistance = 0.005;     // [m] depth distance at contact (rigid rods never compress)

RunErrors run_once(const AblationOptions& o, AblationConfig config, std::uint64_t seed) {
  Scenario s = o.scenario;
  s.seed = seed;
  s.ablation = ablation_switches(config);
  const bool contact = s.ablation.contact;
  const bool actuated = s.ablation.actuation;
  control::NavigationParams nav_params = o.navigation;
  if (contact && !s.ablation.compliance) nav_params.base.max_vertical_lead = o.rigid_vertical_lead;
  const rmp::PolicyParams& policies = nav_params.policies;

  // The circle is centered 1 m from the start so the robot starts under its first point.
  const Eigen::Vector2d center = s.start.home.head<2>() + Eigen::Vector2d(1.0, 1.0);
  const CircleTrajectory trajectory(center, o.radius, o.max_speed, o.max_accel, o.revolutions);
  MockRobot robot(s);
  // The pen tip in I with unloaded springs, and the base heights of the path.
  const geometry::RobotExtrinsics& extrinsics = robot.true_extrinsics();  // perfect state, see the header
  const Eigen::Vector3d p_IT_rest =
      extrinsics.X_IS * Eigen::Vector3d(0.0, 0.0, policies.spring_loading.unloaded_height);
  const double contact_z = s.ceiling.height - p_IT_rest.z();
  const double path_z = !contact ? contact_z - o.free_flight_gap
                        : s.ablation.compliance ? contact_z + policies.spring_loading.set_point
                                                : contact_z;
  const auto base_path_B = [&](const CircleSample& c) {
    return Eigen::Vector3d(c.p.x() - p_IT_rest.x(), c.p.y() - p_IT_rest.y(), path_z);
  };

  BodyState start;
  start.p_BI = base_path_B(trajectory.at(0.0)) - Eigen::Vector3d(0.0, 0.0, contact ? o.approach_gap : 0.0);
  robot.set_base_state(start);
  runtime::PerfectStateSource state(robot);
  control::NavigationCycle navigation(nav_params, extrinsics);
  control::ToolPosePredictor tool_pose;

  const TimeNs control_period = nav_params.nominal_period_ns;
  const TimeNs sample_period = from_seconds(1.0 / o.sample_rate);
  const TimeNs t_tare_end = from_seconds(o.tare_time);
  const TimeNs t_motion = from_seconds(o.settle_time);
  const TimeNs t_end = t_motion + from_seconds(trajectory.duration());
  TimeNs next_control = 0, next_sample = t_motion;
  RunErrors errors;
  drivers::SensorBatch batch;
  geometry::RigidTransform X_ST;
  TimeNs tool_t = -1, depth_t = -1;
  double depth = 0.0, tare = 0.0;
  int tare_samples = 0;
  bool in_contact = false;
  control::NavigationInputs in;
  in.p_B_station = s.station;
  while (robot.now() < t_end) {
    if (robot.now() >= next_control) {
      next_control += control_period;
      const TimeNs now = robot.now();
      robot.take_samples(batch);  // every stream runs as always; the state is the truth (motion capture)
      for (const ToolPoseSample& sample : batch.tool) {
        if (sample.t_ns >= tool_t) tool_t = sample.t_ns, X_ST = sample.X_ST;
      }
      for (const DepthSample& sample : batch.depth) {
        if (sample.t_ns >= depth_t) depth_t = sample.t_ns, depth = sample.distance;
      }
      const bool tool_fresh = tool_t >= 0 && now - tool_t <= kToolStale;
      const bool depth_fresh = depth_t >= 0 && now - depth_t <= kDepthStale;
      const double raw_compression = policies.spring_loading.unloaded_height - X_ST.translation().z();
      if (now < t_tare_end && tool_fresh) {
        ++tare_samples;
        tare += (raw_compression - tare) / tare_samples;
      }
      const runtime::StateEstimate est = state.estimate(now, X_ST);
      // Held by the ceiling, the tool moves only with its wheels (control::ToolPosePredictor).
      tool_pose.add_base_pose(now, est.X_OI * extrinsics.X_IS);
      const geometry::RigidTransform X_ST_now = tool_pose.predict(now, tool_t, X_ST, est.X_BO.rotation(),
                                                                  navigation.last().telemetry.ee_velocity_B,
                                                                  in_contact && tool_fresh);
      if (contact && now >= t_tare_end && !in_contact) {
        const bool compressed = tool_fresh && raw_compression - tare >= kContactCompression;
        const bool touching =
            depth_fresh && depth - policies.depth_servoing.platform_offset <= kContactDistance;
        in_contact = compressed || touching;
      }

      const CircleSample c = trajectory.at(to_seconds(now - t_motion));
      const Eigen::Matrix3d R_OB = est.X_BO.rotation().transpose();
      in.t_ns = now;
      in.X_OI = est.X_OI;
      in.v_OI_O = est.v_OI_O;
      in.w_OI_I = est.w_OI_I;
      in.X_BO = est.X_BO;
      in.X_ST = X_ST_now;
      in.has_tool_pose = tool_fresh;
      in.depth = depth;
      in.has_depth = depth_fresh;
      in.spring_tare = tare;
      in.enabled = rmp::kAllPoliciesOff;
      in.has_base_goal = false;
      in.v_OI_goal.setZero();
      in.a_OI_goal.setZero();
      const auto follow_path = [&](bool with_z) {
        in.has_base_goal = true;
        in.base_goal_z = with_z;
        in.p_OI_goal = est.X_BO.inverse() * base_path_B(c);
        in.v_OI_goal = R_OB * Eigen::Vector3d(c.v.x(), c.v.y(), 0.0);
        in.a_OI_goal = R_OB * Eigen::Vector3d(c.a.x(), c.a.y(), 0.0);
      };
      if (now < t_tare_end) {
        in.has_base_goal = true;  // hover at the start while the springs' sag is measured
        in.base_goal_z = true;
        in.p_OI_goal = est.X_BO.inverse() * start.p_BI;
      } else if (!contact) {
        follow_path(true);
      } else if (!actuated || !in_contact) {
        in.enabled[rmp::index_of(rmp::PolicyId::kSpringLoading)] = true;
        follow_path(false);
      } else {
        in.enabled[rmp::index_of(rmp::PolicyId::kSpringLoading)] = true;
        in.enabled[rmp::index_of(rmp::PolicyId::kEeNavigation)] = true;
        in.enabled[rmp::index_of(rmp::PolicyId::kEeFollowing)] = true;
        in.p_BT_target = Eigen::Vector3d(c.p.x(), c.p.y(), s.ceiling.height);
        in.v_BT_target = c.v;
        in.a_BT_target = c.a;
      }
      const control::NavigationOutput& out = navigation.step(in);
      robot.apply(out.base);
      robot.apply(out.wheels);
    }
    robot.step();
    if (robot.now() >= next_sample) {
      const CircleSample c = trajectory.at(to_seconds(robot.now() - t_motion));
      errors.ee.push_back((robot.X_BT().translation().head<2>() - c.p).norm());
      errors.base.push_back((robot.X_BI().translation() - base_path_B(c)).norm());
      errors.normal_force_sum += robot.end_effector().total_normal_force();
      next_sample += sample_period;
    }
  }
  errors.sim_time = to_seconds(robot.now());
  return errors;
}

}  // namespace

const char* ablation_key(AblationConfig config) {
  switch (config) {
    case AblationConfig::kFreeFlight:
      return "free_flight";
    case AblationConfig::kFrictionless:
      return "frictionless";
    case AblationConfig::kSpringDampers:
      return "spring_dampers";
    case AblationConfig::kActuation:
      return "actuation";
    case AblationConfig::kFull:
      return "full";
  }
  return "?";
}

AblationSwitches ablation_switches(AblationConfig config) {
  AblationSwitches a;
  a.perfect_state = true;
  a.wheels = true;
  a.contact = config != AblationConfig::kFreeFlight;
  a.compliance = config == AblationConfig::kSpringDampers || config == AblationConfig::kFull;
  a.actuation = config == AblationConfig::kActuation || config == AblationConfig::kFull;
  return a;
}

ErrorStatistics error_statistics(std::vector<double> e) {
  ErrorStatistics s;
  s.samples = static_cast<long>(e.size());
  if (e.empty()) return s;
  double sum = 0.0;
  for (double x : e) sum += x;
  const double mean = sum / e.size();
  double var = 0.0;
  for (double x : e) var += (x - mean) * (x - mean);
  const std::size_t k = static_cast<std::size_t>(std::ceil(0.9 * e.size())) - 1;
  std::nth_element(e.begin(), e.begin() + k, e.end());
  s.mae_mm = mean * 1e3;
  s.std_mm = std::sqrt(var / std::max<std::size_t>(1, e.size() - 1)) * 1e3;
  s.p90_mm = e[k] * 1e3;
  return s;
}

AblationResult run_ablation(const AblationOptions& o) {
  AblationResult result;
  const auto wall_start = std::chrono::steady_clock::now();
  for (int c = 0; c < kAblationConfigs; ++c) {
    const auto config = static_cast<AblationConfig>(c);
    std::vector<double> ee, base;
    double force_sum = 0.0;
    long force_samples = 0;
    for (int k = 0; k < o.seeds; ++k) {
      RunErrors r = run_once(o, config, o.first_seed + k);
      force_sum += r.normal_force_sum;
      force_samples += static_cast<long>(r.ee.size());
      ee.insert(ee.end(), r.ee.begin(), r.ee.end());
      base.insert(base.end(), r.base.begin(), r.base.end());
      result.sim_time_s += r.sim_time;
      if (o.progress) {
        const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
        o.progress(std::string("E1 ") + ablation_key(config) + " seed " + std::to_string(o.first_seed + k) + " (" +
                   std::to_string(c * o.seeds + k + 1) + "/" + std::to_string(kAblationConfigs * o.seeds) +
                   "), real-time factor " + std::to_string(static_cast<int>(result.sim_time_s / wall)));
      }
    }
    result.normal_force_n[c] = force_samples > 0 ? force_sum / force_samples : 0.0;
    result.ee[c] = error_statistics(std::move(ee));
    result.base[c] = error_statistics(std::move(base));
  }
  result.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return result;
}

nlohmann::json ablation_to_json(const AblationResult& r, const AblationOptions& o) {
  nlohmann::json metrics, paper;
  const char* names[3] = {"mae_mm", "std_mm", "p90_mm"};
  for (int i = 0; i < 3; ++i) {
    const std::string n = names[i];
    for (int c = 0; c < kAblationConfigs; ++c) {
      const char* key = ablation_key(static_cast<AblationConfig>(c));
      const ErrorStatistics& ee = r.ee[c];
      const ErrorStatistics& base = r.base[c];
      metrics["ee_" + n][key] = i == 0 ? ee.mae_mm : i == 1 ? ee.std_mm : ee.p90_mm;
      metrics["base_" + n][key] = i == 0 ? base.mae_mm : i == 1 ? base.std_mm : base.p90_mm;
      paper["ee_" + n][key] = kPaper[c].ee[i];
      paper["base_" + n][key] = kPaper[c].base[i];
    }
  }
  for (int c = 0; c < kAblationConfigs; ++c) {
    metrics["normal_force_n"][ablation_key(static_cast<AblationConfig>(c))] = r.normal_force_n[c];
  }
  nlohmann::json config = {
      {"scenario", o.scenario_file},
      {"controller",
       "core/control NavigationCycle: spring_loading in contact; ee_navigation on the moving circle and ee_following "
       "with actuation; the base goal on the base path in free flight and without actuation"},
      {"policies", "deploy/config/policies.json defaults (core/rmp/policy_params.hpp, core/control/control_params.hpp)"},
      {"radius_m", o.radius},
      {"max_speed_m_s", o.max_speed},
      {"max_accel_m_s2", o.max_accel},
      {"revolutions", o.revolutions},
      {"settle_time_s", o.settle_time},
      {"tare_time_s", o.tare_time},
      {"free_flight_gap_m", o.free_flight_gap},
      {"rigid_vertical_lead_m", o.rigid_vertical_lead},
      {"extrinsics", "true (perfect state: the motion capture's body frame, the tool camera calibrated to it)"},
      {"sample_rate_hz", o.sample_rate},
      {"perfect_state", true},
      {"first_seed", o.first_seed},
      {"errors", "ee: |p_BT - circle| in xy; base: |p_BI - base reference| in xyz; pooled over seeds"},
  };
  return {{"experiment", "ablation"},
          {"id", "E1"},
          {"config", config},
          {"seeds", o.seeds},
          {"metrics", metrics},
          {"paper", paper},
          {"sim_time_s", r.sim_time_s},
          {"wall_time_s", r.wall_time_s},
          {"real_time_factor", r.wall_time_s > 0.0 ? r.sim_time_s / r.wall_time_s : 0.0}};
}

}  // namespace plumbline::experiments
