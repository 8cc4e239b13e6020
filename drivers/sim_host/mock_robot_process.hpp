#pragma once
// The mock robot as its own process (plumbline-mock-robot, SPEC 9): the scenario's MockRobot behind
// the service-loss failsafe, served on the robot link's DDS topics by DdsRobotHost, stepped at its
// physics rate and paced to the wall clock times `speed`. The loop:
//   robot.step(); failsafe.update(host.service_alive()); host.pump(); pacer.wait_until(robot.now())
// so commands apply at the next step and every sample is published as soon as it is available.
// Runs until `stop` becomes true (the signal handler of main.cpp), then deletes its DDS entities, so the
// service sees the robot's writers go at once.

#include <atomic>
#include <cstdint>
#include <optional>
#include <string>

#include "drivers/sim_host/service_loss_failsafe.hpp"

namespace plumbline::drivers::sim_host {

struct MockRobotProcessOptions {
  std::string scenario_file = "missions/scenarios/default.json";
  int domain_id = 0;
  std::optional<std::uint64_t> seed;  ///< replaces the scenario's seed
  double speed = 1.0;                 ///< sensor time per wall time
  std::string dds_config = "deploy/cyclonedds.xml";
  FailsafeParams failsafe;
  /// When set, every true mark of the pen is appended here as a JSON line {"t_ns", "x", "y", "z"} [m, B]
  /// the moment it is made (the ground truth the integration tests count marks with).
  std::string marks_file;
  /// Stop after this much sensor time [s] (0: run until stopped).
  double max_time = 0.0;
  /// SCHED_FIFO priority of the paced loop, as a robot's own sensor and actuator loop would run (0:
  /// normal scheduling; refused, it runs on normally).
  int realtime_priority = 20;
};

struct MockRobotProcessStats {
  TimeNs sim_time_ns = 0;
  std::uint64_t commands_received = 0;
  std::uint64_t lag_events = 0;
  std::uint32_t failsafe_engagements = 0;
  std::size_t marks = 0;
};

/// Runs the loop; throws on a bad scenario, a DDS failure or an unwritable marks file.
MockRobotProcessStats run_mock_robot_process(const MockRobotProcessOptions& options, const std::atomic<bool>& stop);

}  // namespace plumbline::drivers::sim_host
