// plumbline-service: the onboard service (SPEC 8): dashboard, HTTP and WebSocket API on one port, the
// mission runtime on the robot link over Cyclone DDS, SQLite persistence. SIGTERM and SIGINT stop it
// gracefully.
#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include <atomic>
#include <csignal>

#include "service/app/service_app.hpp"

namespace {

std::atomic<bool> g_stop{false};
static_assert(std::atomic<bool>::is_always_lock_free, "the signal handler needs a lock-free flag");

extern "C" void on_signal(int) { g_stop.store(true); }

}  // namespace

int main(int argc, char** argv) {
  plumbline::service::ServiceOptions o;
  int port = 0, domain = 0;
  std::string data_dir;
  CLI::App app{"plumbline-service: the onboard service (dashboard, HTTP/WebSocket API, missions over DDS)"};
  app.add_option("--config", o.config_file, "service configuration (deploy/config/demo.json)")->required()
      ->check(CLI::ExistingFile);
  auto* port_option = app.add_option("--port", port, "listen port (replaces listen.port; 0 picks one)")
                          ->check(CLI::Range(0, 65535));
  auto* data_option = app.add_option("--data-dir", data_dir, "data directory (replaces data_dir)");
  auto* domain_option = app.add_option("--domain", domain, "DDS domain of the robot (replaces robot_link.domain)")
                            ->check(CLI::Range(0, 230));
  CLI11_PARSE(app, argc, argv);
  if (*port_option) o.port = port;
  if (*data_option) o.data_dir = data_dir;
  if (*domain_option) o.domain = domain;

  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  try {
    return plumbline::service::run_service(o, g_stop);
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 1;
  }
}
