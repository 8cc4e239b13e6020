// Real Cyclone DDS traffic on loopback (deploy/cyclonedds.xml): two participants in one process.
#include "drivers/dds/dds_endpoints.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <thread>
#include <unistd.h>

#include "drivers/dds/message_codec.hpp"

namespace plumbline::drivers::dds {
namespace {

// A domain per test process, so parallel test runs do not hear each other.
dds_domainid_t test_domain() { return static_cast<dds_domainid_t>(100 + getpid() % 100); }

template <typename F>
bool eventually(F&& condition, int timeout_ms = 5000) {
  for (int waited = 0; waited < timeout_ms; waited += 10) {
    if (condition()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return condition();
}

TEST(DdsEndpoints, SensorSamplesAndCommandsCrossBetweenParticipants) {
  const DdsDomain robot(test_domain(), "deploy/cyclonedds.xml");
  const DdsDomain service(test_domain(), "deploy/cyclonedds.xml");
  Writer<plumbline_msg_Imu> imu_out(robot.participant(), &plumbline_msg_Imu_desc, "plumbline/imu", QosKind::kSensor, 32);
  Reader<plumbline_msg_Imu> imu_in(service.participant(), &plumbline_msg_Imu_desc, "plumbline/imu", QosKind::kSensor);
  Writer<plumbline_msg_Pen> pen_out(service.participant(), &plumbline_msg_Pen_desc, "plumbline/cmd/pen", QosKind::kCommand);
  Reader<plumbline_msg_Pen> pen_in(robot.participant(), &plumbline_msg_Pen_desc, "plumbline/cmd/pen", QosKind::kCommand);

  // Discovery over loopback takes a moment: publish until the first sample arrives.
  std::vector<ImuSample> received;
  ASSERT_TRUE(eventually([&] {
    imu_out.write(to_msg(ImuSample{1, {0, 0, 9.81}, {0, 0, 0}}));
    imu_in.take([&](const plumbline_msg_Imu& m) { received.push_back(from_msg(m)); });
    return !received.empty();
  }));
  received.clear();
  for (int i = 0; i < 10; ++i) imu_out.write(to_msg(ImuSample{1000 + i, {0.0, 0.0, 9.81}, {0.0, 0.0, 0.1 * i}}));
  ASSERT_TRUE(eventually([&] {
    imu_in.take([&](const plumbline_msg_Imu& m) { received.push_back(from_msg(m)); });
    return received.size() >= 10;
  }));
  for (int i = 0; i < 10; ++i) EXPECT_EQ(received[static_cast<std::size_t>(i)].t_ns, 1000 + i);

  bool extend = false;
  ASSERT_TRUE(eventually([&] {
    pen_out.write(to_msg(PenCommand{5, true}));
    pen_in.take([&](const plumbline_msg_Pen& m) { extend = from_msg(m).extend; });
    return extend;
  }));
}

TEST(DdsEndpoints, LivelinessTellsWhenTheOtherSideIsGone) {
  const DdsDomain service(test_domain(), "deploy/cyclonedds.xml");
  Reader<plumbline_msg_Heartbeat, 4> heartbeats(service.participant(), &plumbline_msg_Heartbeat_desc,
                                                "plumbline/heartbeat/robot", QosKind::kHeartbeat);
  {
    const DdsDomain robot(test_domain(), "deploy/cyclonedds.xml");
    Writer<plumbline_msg_Heartbeat> beat(robot.participant(), &plumbline_msg_Heartbeat_desc,
                                         "plumbline/heartbeat/robot", QosKind::kHeartbeat);
    plumbline_msg_Heartbeat msg{};
    msg.t_ns = 1;
    ASSERT_TRUE(eventually([&] {
      beat.write(msg);
      return heartbeats.alive_writers() == 1;
    }));
  }
  // The robot's participant is deleted: its writer is no longer alive.
  EXPECT_TRUE(eventually([&] { return heartbeats.alive_writers() == 0; }));
}

}  // namespace
}  // namespace plumbline::drivers::dds
