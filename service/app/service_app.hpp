#pragma once
// The onboard service as a process (plumbline-service): loads the configuration, opens the store,
// joins the robot link on DDS, builds the state source and the control loop, serves the API, and on
// `stop` (SIGTERM, SIGINT) shuts down in order: bring a flying mission to rest as configured (pause and
// hold, or land), stop accepting and close every WebSocket with going_away, stop the control loop after
// its publisher has handed everything to the store, flush and close the database.

#include <atomic>
#include <optional>
#include <string>

namespace plumbline::service {

struct ServiceOptions {
  std::string config_file;
  std::optional<int> port;              ///< replaces listen.port
  std::optional<std::string> data_dir;  ///< replaces data_dir
  std::optional<int> domain;            ///< replaces robot_link.domain
};

/// Runs until `stop` is true; returns the process's exit status. Configuration errors throw (their
/// message names the file and the field; never a token).
int run_service(const ServiceOptions& options, const std::atomic<bool>& stop);

}  // namespace plumbline::service
