// plumbline-load: the load figures of issue 7 against a running service and mock robot (a tool, not a
// test: it measures, it asserts nothing). N clients subscribe to telemetry at R Hz and read everything,
// M more subscribe to every stream and never read; an operator pauses and resumes the flying mission
// every few seconds. It reports, as JSON:
//   - telemetry latency: from the IMU sample's arrival on this machine (a DDS reader of the robot's IMU
//     topic, stamped on receipt) to the telemetry message carrying that sensor time at a client, p50/p99;
//   - pause to PAUSED: from sending mission.pause to the first status saying PAUSED, p50/p99;
//   - the control loop's own period jitter p99 and cycle time p99 (its status "loop" field);
//   - the service's resident memory before and after (with --service-pid).
//
//   plumbline-load --port P --domain N [--clients 50] [--rate 20] [--idle 5] [--duration 20]
//                  [--plan-id ID] [--service-pid PID] [--out FILE]
#include <CLI/CLI.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <mutex>
#include <thread>
#include <unordered_map>
#include <vector>

#include <nlohmann/json.hpp>

#include "drivers/dds/dds_domain.hpp"
#include "drivers/dds/dds_endpoints.hpp"
#include "drivers/dds/topics.hpp"
#include "plumbline_robot.h"
#include "tests/service/test_client.hpp"

namespace {

using Clock = std::chrono::steady_clock;
using plumbline::service::testing::WsClient;

double ms_since(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double, std::milli>(b - a).count(); }

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  const auto k = static_cast<std::ptrdiff_t>(q * static_cast<double>(v.size() - 1));
  std::nth_element(v.begin(), v.begin() + k, v.end());
  return v[static_cast<std::size_t>(k)];
}

long rss_kib(int pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/status");
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("VmRSS:", 0) == 0) return std::stol(line.substr(6));
  }
  return -1;
}

/// When each IMU sample (by sensor time) arrived here.
class ImuArrivals {
 public:
  void add(std::int64_t t_ns, Clock::time_point at) {
    std::lock_guard lock(mutex_);
    arrivals_[t_ns] = at;
    order_.push_back(t_ns);
    if (order_.size() > 100000) {
      arrivals_.erase(order_.front());
      order_.erase(order_.begin(), order_.begin() + 1);
    }
  }
  std::optional<Clock::time_point> at(std::int64_t t_ns) const {
    std::lock_guard lock(mutex_);
    const auto it = arrivals_.find(t_ns);
    if (it == arrivals_.end()) return std::nullopt;
    return it->second;
  }

 private:
  mutable std::mutex mutex_;
  std::unordered_map<std::int64_t, Clock::time_point> arrivals_;
  std::vector<std::int64_t> order_;
};

nlohmann::json request(WsClient& ws, nlohmann::json m, int id) {
  m["id"] = id;
  return ws.request(m, std::chrono::seconds(10));
}

}  // namespace

int main(int argc, char** argv) {
  int port = 8080, domain = 0, clients = 50, idle = 5, service_pid = 0;
  double rate = 20.0, duration = 20.0;
  std::int64_t plan_id = 0;
  std::string viewer = "demo-viewer-token-0001", operator_token = "demo-operator-token-0001", out_file;
  CLI::App app{"plumbline-load: telemetry fan-out, pause latency and control-loop jitter of a running service"};
  app.add_option("--port", port, "service port")->required();
  app.add_option("--domain", domain, "DDS domain of the robot (for the IMU arrival times)")->required();
  app.add_option("--clients", clients, "telemetry clients that read")->capture_default_str();
  app.add_option("--rate", rate, "their telemetry rate [Hz]")->capture_default_str();
  app.add_option("--idle", idle, "clients that subscribe to everything and never read")->capture_default_str();
  app.add_option("--duration", duration, "measuring time [s]")->capture_default_str();
  app.add_option("--plan-id", plan_id, "start a mission of this stored plan first (0: one must be flying)");
  app.add_option("--service-pid", service_pid, "the service's pid, for its memory");
  app.add_option("--viewer-token", viewer, "token of the reading clients")->capture_default_str();
  app.add_option("--operator-token", operator_token, "token of the operator client")->capture_default_str();
  app.add_option("--out", out_file, "write the JSON result here too");
  CLI11_PARSE(app, argc, argv);
  const auto uport = static_cast<unsigned short>(port);

  namespace dds = plumbline::drivers::dds;
  dds::DdsDomain participant(static_cast<dds_domainid_t>(domain), "deploy/cyclonedds.xml");
  dds::Reader<plumbline_msg_Imu, 256> imu(participant.participant(), &plumbline_msg_Imu_desc, dds::topics::kImu,
                                          dds::QosKind::kSensor);
  ImuArrivals arrivals;
  std::atomic<bool> run{true};
  std::thread imu_thread([&] {
    while (run) {
      imu.take([&](const plumbline_msg_Imu& m) { arrivals.add(m.t_ns, Clock::now()); });
      std::this_thread::sleep_for(std::chrono::microseconds(200));
    }
  });

  const long rss_before = service_pid ? rss_kib(service_pid) : -1;
  WsClient op(uport);
  op.read();
  request(op, {{"op", "auth"}, {"token", operator_token}}, 1);
  request(op, {{"op", "subscribe"}, {"streams", {"status"}}, {"rate_hz", 50}}, 2);
  int next_id = 3;
  if (plan_id > 0) {
    const auto r = request(op, {{"op", "mission.start"}, {"plan_id", plan_id}}, next_id++);
    std::fprintf(stderr, "mission.start: %s\n", r.dump().c_str());
  }

  std::vector<std::unique_ptr<WsClient>> idle_clients;
  for (int i = 0; i < idle; ++i) {
    auto c = std::make_unique<WsClient>(uport);
    c->read();
    request(*c, {{"op", "auth"}, {"token", viewer}}, 1);
    request(*c, {{"op", "subscribe"}, {"streams", {"status", "telemetry", "events"}}, {"rate_hz", 50}}, 2);
    idle_clients.push_back(std::move(c));  // and never read again
  }

  std::mutex latency_mutex;
  std::vector<double> telemetry_latency_ms;
  std::atomic<long> telemetry_messages{0}, unmatched{0}, client_errors{0};
  std::vector<std::thread> readers;
  const auto end = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(duration));
  for (int i = 0; i < clients; ++i) {
    readers.emplace_back([&, i] {
      try {
        WsClient c(uport);
        c.read();
        request(c, {{"op", "auth"}, {"token", viewer}}, 1);
        request(c, {{"op", "subscribe"}, {"streams", {"telemetry"}}, {"rate_hz", rate}}, 2);
        std::vector<double> mine;
        while (Clock::now() < end) {
          const nlohmann::json m = c.read(std::chrono::seconds(5));
          const auto now = Clock::now();
          if (m.value("op", "") != "telemetry") continue;
          ++telemetry_messages;
          const auto sent = arrivals.at(m["t"].get<std::int64_t>());
          if (sent) {
            mine.push_back(ms_since(*sent, now));
          } else {
            ++unmatched;
          }
        }
        std::lock_guard lock(latency_mutex);
        telemetry_latency_ms.insert(telemetry_latency_ms.end(), mine.begin(), mine.end());
      } catch (const std::exception& e) {
        ++client_errors;
        std::fprintf(stderr, "client %d: %s\n", i, e.what());
      }
    });
  }

  // The operator: pause and resume every 2 s while the mission flies.
  std::vector<double> pause_ms;
  nlohmann::json last_status;
  auto next_pause = Clock::now() + std::chrono::seconds(1);
  while (Clock::now() < end) {
    const nlohmann::json m = op.read(std::chrono::seconds(5));
    if (m.value("op", "") == "status") last_status = m;
    if (Clock::now() < next_pause || !last_status.contains("phase")) continue;
    const std::string phase = last_status["phase"];
    if (phase == "IDLE" || phase == "DONE" || phase == "PREFLIGHT" || phase == "PAUSED" || phase == "LAND") continue;
    nlohmann::json pause = {{"op", "mission.pause"}, {"id", next_id++}};
    const auto sent = Clock::now();
    op.send(pause);
    bool replied = false, paused = false;
    while (!(replied && paused) && Clock::now() - sent < std::chrono::seconds(3)) {
      const nlohmann::json r = op.read(std::chrono::seconds(3));
      if (r.value("op", "") == "result" && r["id"] == pause["id"]) {
        replied = true;
        if (r["ok"] != true) break;
      }
      if (r.value("op", "") == "status") {
        last_status = r;
        if (!paused && r["phase"] == "PAUSED") {
          paused = true;
          pause_ms.push_back(ms_since(sent, Clock::now()));
        }
      }
    }
    if (paused) request(op, {{"op", "mission.resume"}}, next_id++);
    next_pause = Clock::now() + std::chrono::seconds(2);
  }
  for (auto& t : readers) t.join();
  run = false;
  imu_thread.join();
  const long rss_after = service_pid ? rss_kib(service_pid) : -1;

  const nlohmann::json loop = last_status.value("loop", nlohmann::json::object());
  const nlohmann::json result = {
      {"clients", clients},
      {"rate_hz", rate},
      {"idle_clients", idle},
      {"duration_s", duration},
      {"telemetry", {{"messages", telemetry_messages.load()},
                     {"matched", telemetry_latency_ms.size()},
                     {"unmatched", unmatched.load()},
                     {"latency_p50_ms", percentile(telemetry_latency_ms, 0.5)},
                     {"latency_p99_ms", percentile(telemetry_latency_ms, 0.99)},
                     {"per_client_hz", static_cast<double>(telemetry_messages.load()) / std::max(1, clients) / duration}}},
      {"pause_to_paused", {{"samples", pause_ms.size()},
                           {"p50_ms", percentile(pause_ms, 0.5)},
                           {"p99_ms", percentile(pause_ms, 0.99)}}},
      {"control_loop", loop},
      {"client_errors", client_errors.load()},
      {"service_rss_kib", {{"before", rss_before}, {"after", rss_after}}},
  };
  std::printf("%s\n", result.dump(2).c_str());
  if (!out_file.empty()) std::ofstream(out_file) << result.dump(2) << "\n";
  return 0;
}
