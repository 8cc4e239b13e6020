// The service stack as separate processes over DDS on loopback (issue 7): the mission requests reach the
// control loop and come back as phases, target statuses and a stake-out report; a graceful stop and a
// kill -9 in the middle of a mission both leave it resumable, and resuming never visits a finished point
// again nor marks one twice; the CPUs are kept awake only while a robot is connected.
#include <gtest/gtest.h>

#include <functional>
#include <map>
#include <ostream>
#include <string>
#include <thread>

#include "drivers/realtime/realtime_priority.hpp"
#include "tests/integration/service_stack.hpp"

namespace plumbline::integration {
namespace {

// The robot runs at twice real time to keep the tests short (PLUMBLINE_TEST_SPEED overrides).
double speed() {
  const char* s = std::getenv("PLUMBLINE_TEST_SPEED");
  return s ? std::atof(s) : 2.0;
}

// PNEZD: id, northing (y), easting (x), elevation, description; near the home (2, 2) of the default scenario.
const char* kPlanCsv =
    "P1,2.200,2.400,3.000,first\n"
    "P2,2.200,2.600,3.000,second\n";

const auto kMinute = std::chrono::seconds(60);

std::int64_t upload(unsigned short port) {
  const auto r = service::testing::http_request(port, "POST", "/api/v1/plans?format=csv&name=two", kPlanCsv,
                                                {{"Authorization", std::string("Bearer ") + kSurveyorToken}});
  EXPECT_EQ(r.status, 201) << r.body;
  return r.json().value("plan_id", std::int64_t{0});
}

std::unique_ptr<ScriptedClient> operator_client(unsigned short port) {
  auto op = std::make_unique<ScriptedClient>(port, kOperatorToken);
  EXPECT_EQ(op->request({{"op", "subscribe"}, {"streams", {"status", "events"}}, {"rate_hz", 50}})["ok"], true);
  return op;
}

bool status_where(const nlohmann::json& m, const std::function<bool(const nlohmann::json&)>& pred) {
  return m.value("op", "") == "status" && pred(m);
}

std::map<std::string, std::string> statuses_of(unsigned short port, std::int64_t mission_id) {
  const auto r = service::testing::http_request(port, "GET", "/api/v1/missions/" + std::to_string(mission_id), "",
                                                {{"Authorization", std::string("Bearer ") + kSurveyorToken}});
  const nlohmann::json mission = r.json();
  std::map<std::string, std::string> out;
  for (const auto& t : mission["targets"]) out[t["id"]] = t["status"];
  return out;
}

TEST(ServiceStack, CommandsFlowThroughTheControlLoopAndAGracefulStopKeepsTheMissionResumable) {
  ServiceStack stack(speed());
  stack.start_robot();
  const unsigned short port = stack.start_service();
  ASSERT_NE(port, 0);
  const std::int64_t plan_id = upload(port);
  auto op = operator_client(port);
  std::int64_t mission_id = 0;
  try {
    op->wait_for([](const auto& m) { return status_where(m, [](const auto& s) { return s["estimator"]["healthy"] == true; }); }, kMinute);
    const auto started = op->request({{"op", "mission.start"}, {"plan_id", plan_id}});
    ASSERT_EQ(started["ok"], true) << started.dump();
    mission_id = started["mission_id"];
    EXPECT_EQ(op->request({{"op", "mission.start"}, {"plan_id", plan_id}})["error"]["code"], "invalid_state");

    op->wait_for([](const auto& m) { return is_phase(m, "TRANSIT"); }, kMinute);
    ASSERT_EQ(op->request({{"op", "mission.pause"}})["ok"], true);
    op->wait_for([](const auto& m) { return is_phase(m, "PAUSED"); }, std::chrono::seconds(2));
    ASSERT_EQ(op->request({{"op", "mission.resume"}})["ok"], true);
    op->wait_for([](const auto& m) { return is_phase(m, "TRANSIT"); }, std::chrono::seconds(5));
    const auto skipped = op->request({{"op", "mission.skip"}});
    ASSERT_EQ(skipped["ok"], true) << skipped.dump();
    op->wait_for([](const auto& m) { return status_where(m, [](const auto& s) { return s["target"].is_object() && s["target"]["id"] == "P2"; }); }, std::chrono::seconds(10));
    EXPECT_EQ(op->request({{"op", "policy.set"}, {"policy", "prism_tracking"}, {"enabled", true}})["ok"], true);
  } catch (const std::exception& e) {
    FAIL() << e.what() << "\n" << stack.logs();
  }

  // SIGTERM in flight: the service pauses the mission, closes the sessions, flushes and exits 0.
  EXPECT_EQ(stack.stop_service(), 0) << stack.logs();
  EXPECT_NE(stack.service().log().find("mission paused"), std::string::npos) << stack.service().log();

  // Started again: the mission is interrupted, P1 stays skipped, P2 is still to do.
  const unsigned short port2 = stack.start_service();
  ASSERT_NE(port2, 0);
  const auto missions = service::testing::http_request(port2, "GET", "/api/v1/missions", "", {{"Authorization", std::string("Bearer ") + kSurveyorToken}}).json();
  ASSERT_EQ(missions["missions"].size(), 1u);
  EXPECT_EQ(missions["missions"][0]["state"], "interrupted");
  EXPECT_EQ(missions["missions"][0]["resumable"], true);
  auto statuses = statuses_of(port2, mission_id);
  EXPECT_EQ(statuses["P1"], "SKIPPED");
  EXPECT_NE(statuses["P2"], "SKIPPED");

  auto op2 = operator_client(port2);
  try {
    // A new service's estimator starts again (healthy) before the resumed flight.
    op2->wait_for([](const auto& m) { return status_where(m, [](const auto& s) { return s["estimator"]["healthy"] == true; }); }, kMinute);
    const auto resumed = op2->request({{"op", "mission.resume"}, {"mission_id", mission_id}});
    ASSERT_EQ(resumed["ok"], true) << resumed.dump() << stack.logs();
    // The resumed flight heads for P2 (or ends by itself, when the runtime lands it on a fault); then
    // it is ended at once (abort's return and landing belong to the sequencer's tests).
    const auto m = op2->wait_for([](const auto& m) {
      return status_where(m, [](const auto& s) { return s["target"].is_object() && s["target"]["id"] == "P2"; }) ||
             (m.value("op", "") == "event" && m.value("kind", "") == "mission" && m.value("state", "") != "resumed");
    }, kMinute);
    if (m.value("op", "") == "status") {
      ASSERT_EQ(op2->request({{"op", "mission.kill"}, {"confirm", true}})["ok"], true);
      op2->wait_for([](const auto& m) { return m.value("op", "") == "event" && m.value("kind", "") == "mission" && m.value("state", "") != "resumed"; }, kMinute);
      EXPECT_EQ(op2->events().back()["state"], "killed") << op2->events().back().dump();
    }
  } catch (const std::exception& e) {
    FAIL() << e.what() << "\n" << stack.logs();
  }
  for (const auto& e : op2->events()) {
    EXPECT_FALSE(e.value("kind", "") == "target" && e["target_id"] == "P1") << "the resumed flight visited P1: " << e.dump();
  }
  statuses = statuses_of(port2, mission_id);
  EXPECT_EQ(statuses["P1"], "SKIPPED") << "a finished point is never visited again";

  const auto report = service::testing::http_request(port2, "GET", "/api/v1/missions/" + std::to_string(mission_id) + "/report.csv", "", {{"Authorization", std::string("Bearer ") + kSurveyorToken}});
  ASSERT_EQ(report.status, 200);
  EXPECT_NE(report.body.find("P1,first,"), std::string::npos) << report.body;
  EXPECT_NE(report.body.find("SKIPPED"), std::string::npos) << report.body;

  EXPECT_EQ(stack.stop_service(), 0) << stack.logs();
  EXPECT_EQ(stack.stop_robot(), 0) << stack.logs();
}

/// The service's threads named idle-poll/N (drivers/realtime/idle_poller.hpp).
int idle_pollers_of(int pid) {
  std::error_code error;
  const int n = static_cast<int>(drivers::threads_named("idle-poll/", error, pid).size());
  EXPECT_FALSE(error) << error.message();
  return n;
}

bool eventually(const std::function<bool()>& condition, std::chrono::milliseconds timeout) {
  const auto deadline = Clock::now() + timeout;
  while (Clock::now() < deadline) {
    if (condition()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return condition();
}

// demo.json keeps the CPUs awake (runtime.idle_poll) while a robot is connected only: no pollers while
// the service waits for one, one per CPU once it is there, none once its link is lost.
TEST(ServiceStack, IdlePollingRunsWhileTheRobotIsConnected) {
  ServiceStack stack(speed());
  const unsigned short port = stack.start_service();
  ASSERT_NE(port, 0);
  const int pid = stack.service().pid();
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  EXPECT_EQ(idle_pollers_of(pid), 0) << "polling without a robot";

  stack.start_robot();
  const int cpus = static_cast<int>(std::thread::hardware_concurrency());
  EXPECT_TRUE(eventually([&] { return idle_pollers_of(pid) > 0; }, std::chrono::seconds(20))) << stack.logs();
  EXPECT_GE(idle_pollers_of(pid), 1);
  EXPECT_LE(idle_pollers_of(pid), cpus);
  EXPECT_NE(stack.service().log().find("idle polling on CPU"), std::string::npos) << stack.service().log();

  EXPECT_EQ(stack.stop_robot(), 0) << stack.logs();
  EXPECT_TRUE(eventually([&] { return idle_pollers_of(pid) == 0; }, std::chrono::seconds(10)))
      << stack.logs();
  EXPECT_NE(stack.service().log().find("idle polling stopped until the robot is back"), std::string::npos)
      << stack.service().log();
  EXPECT_EQ(stack.stop_service(), 0) << stack.logs();
}

// Where in the mission the service is killed: the stream message after which kill -9 comes.
struct KillPoint {
  const char* name;
  std::function<bool(const nlohmann::json&)> after;
};

std::ostream& operator<<(std::ostream& os, const KillPoint& k) { return os << k.name; }

bool is_event(const nlohmann::json& m, const char* kind) {
  return m.value("op", "") == "event" && m.value("kind", "") == kind;
}

class KillNine : public ::testing::TestWithParam<KillPoint> {};

// kill -9 of the service at a kill point, a restart on the same data directory, mission.resume: the
// mission is interrupted and resumable, every mark the pen made before the kill is stored, a point
// stored MARKED (or FAILED) is never visited again, and no point is ever marked twice.
TEST_P(KillNine, ThenResumeNeverLosesNorRepeatsAMark) {
  ServiceStack stack(speed());
  stack.start_robot();
  const unsigned short port = stack.start_service();
  ASSERT_NE(port, 0);
  const std::int64_t plan_id = upload(port);
  std::int64_t mission_id = 0;
  {
    auto op = operator_client(port);
    try {
      op->wait_for([](const auto& m) { return status_where(m, [](const auto& s) { return s["estimator"]["healthy"] == true; }); }, kMinute);
      const auto started = op->request({{"op", "mission.start"}, {"plan_id", plan_id}});
      ASSERT_EQ(started["ok"], true) << started.dump();
      mission_id = started["mission_id"];
      op->wait_for(GetParam().after, std::chrono::seconds(90));
    } catch (const std::exception& e) {
      FAIL() << e.what() << "\n" << stack.logs();
    }
  }
  stack.kill_service();
  const std::size_t true_marks_at_kill = stack.true_marks().size();

  const unsigned short port2 = stack.start_service();
  ASSERT_NE(port2, 0);
  const auto statuses = statuses_of(port2, mission_id);
  const auto mission = service::testing::http_request(port2, "GET", "/api/v1/missions/" + std::to_string(mission_id), "", {{"Authorization", std::string("Bearer ") + kSurveyorToken}}).json();
  EXPECT_EQ(mission["state"], "interrupted");
  EXPECT_EQ(mission["marks"].size(), true_marks_at_kill) << "every mark the pen made is on disk";
  std::vector<std::string> finished;  // stored as done with before the resume
  for (const auto& [id, status] : statuses) {
    if (status == "MARKED" || status == "FAILED") finished.push_back(id);
  }

  auto op2 = operator_client(port2);
  try {
    // The robot landed on its own failsafe; the new estimator starts (healthy) before the resumed flight.
    op2->wait_for([](const auto& m) { return status_where(m, [](const auto& s) { return s["estimator"]["healthy"] == true; }); }, kMinute);
    const auto resumed = op2->request({{"op", "mission.resume"}});
    ASSERT_EQ(resumed["ok"], true) << resumed.dump();
    // Until the resumed flight takes up P2 or ends by itself; a flight that does neither within the
    // minute (the runtime can hold in FAILSAFE) is ended below all the same: what is checked here is
    // that it never goes back to a finished point.
    try {
      op2->wait_for([](const auto& m) {
        return (is_event(m, "target") && m["target_id"] == "P2" && m["status"] == "ACTIVE") ||
               (is_event(m, "mission") && m.value("state", "") != "resumed");
      }, kMinute);
    } catch (const std::runtime_error& e) {
      std::string flown;
      for (const auto& ev : op2->events()) {
        if (is_event(ev, "phase")) flown += " " + std::string(ev["to"]) + " (" + ev.value("reason", "") + ")";
      }
      std::printf("# the resumed flight neither reached P2 nor ended in a minute: %s; phases:%s\n", e.what(),
                  flown.c_str());
    }
    // A fresh session (a read that timed out closes its socket) ends the flight.
    auto op3 = operator_client(port2);
    const auto kill = op3->request({{"op", "mission.kill"}, {"confirm", true}});
    EXPECT_TRUE(kill["ok"] == true || kill["error"]["code"] == "invalid_state") << kill.dump();
    if (kill["ok"] == true) {
      op3->wait_for([](const auto& m) { return is_event(m, "mission") && m.value("state", "") != "resumed"; }, kMinute);
    }
  } catch (const std::exception& e) {
    FAIL() << e.what() << "\n" << stack.logs();
  }
  for (const auto& e : op2->events()) {
    if (!is_event(e, "target")) continue;
    for (const std::string& id : finished) {
      EXPECT_NE(e["target_id"], id) << "the resumed flight visited the finished " << id << ": " << e.dump();
    }
  }
  const auto after_statuses = statuses_of(port2, mission_id);
  for (const std::string& id : finished) EXPECT_EQ(after_statuses.at(id), statuses.at(id)) << id;
  const auto after = service::testing::http_request(port2, "GET", "/api/v1/missions/" + std::to_string(mission_id), "", {{"Authorization", std::string("Bearer ") + kSurveyorToken}}).json();
  std::map<std::string, int> marks_per_point;
  for (const auto& m : after["marks"]) ++marks_per_point[m["target_id"]];
  for (const auto& [id, n] : marks_per_point) EXPECT_EQ(n, 1) << id << " marked " << n << " times";
  EXPECT_EQ(after["marks"].size(), stack.true_marks().size()) << "stored marks and the pen's marks agree";

  EXPECT_EQ(stack.stop_service(), 0) << stack.logs();
  EXPECT_EQ(stack.stop_robot(), 0) << stack.logs();
}

INSTANTIATE_TEST_SUITE_P(
    ServiceStack, KillNine,
    ::testing::Values(
        // In transit to the first point: nothing marked yet.
        KillPoint{"InTransit", [](const nlohmann::json& m) { return is_event(m, "phase") && m["to"] == "TRANSIT"; }},
        // In contact, converging on P1: the robot's failsafe leaves the ceiling; P1 is flown again.
        KillPoint{"InContact", [](const nlohmann::json& m) { return is_event(m, "phase") && m["to"] == "NAVIGATE"; }},
        // The moment the mark of P1 is reported (stored before it is reported): P1 is never flown again.
        KillPoint{"AtTheMark", [](const nlohmann::json& m) { return is_event(m, "mark") && m["target_id"] == "P1"; }},
        // P1 done with, the robot between points.
        KillPoint{"BetweenPoints", [](const nlohmann::json& m) {
                    return is_event(m, "target") && m["target_id"] == "P1" && m["status"] != "ACTIVE";
                  }}),
    [](const ::testing::TestParamInfo<KillPoint>& info) { return std::string(info.param.name); });

}  // namespace
}  // namespace plumbline::integration
