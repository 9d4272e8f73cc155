// The in-process bus: a frame reaches every port but its sender, queues are fixed and drop
// (and count) when full, injected failures drop a whole batch and count it.

#include <array>

#include <gtest/gtest.h>

#include "socketcan/sim/in_process_bus.hpp"

namespace concerto::socketcan {
namespace {

CanFrame data_frame(std::uint32_t id, std::uint8_t len, std::uint8_t first) {
  CanFrame f;
  f.id = id;
  f.len = len;
  for (std::uint8_t i = 0; i < len; ++i) f.data[i] = static_cast<std::uint8_t>(first + i);
  return f;
}

TEST(CanInProcessBus, BroadcastsToEveryOtherPortWithTheBusTime) {
  InProcessBus<3, 8> bus;
  bus.set_time(12345);
  const std::array<CanFrame, 2> out = {data_frame(0x181, 8, 1), data_frame(0x080, 0, 0)};
  std::size_t sent = 0;
  ASSERT_EQ(bus.port(0).send(out, sent), TransportStatus::kOk);
  EXPECT_EQ(sent, 2u);
  EXPECT_EQ(bus.port(0).queued(), 0u);  // no echo to the sender
  for (std::size_t p : {1u, 2u}) {
    std::array<CanFrame, 4> in{};
    std::size_t received = 0;
    ASSERT_EQ(bus.port(p).receive(in, received), TransportStatus::kOk);
    ASSERT_EQ(received, 2u);
    EXPECT_EQ(in[0].id, 0x181u);
    EXPECT_EQ(in[0].len, 8);
    EXPECT_EQ(in[0].data[7], 8);
    EXPECT_EQ(in[0].stamp_ns, 12345);
    EXPECT_EQ(in[1].id, 0x080u);
    EXPECT_EQ(bus.port(p).counters().frames_received, 2u);
  }
  EXPECT_EQ(bus.port(0).counters().frames_sent, 2u);
  EXPECT_EQ(bus.frames_on_bus(), 2u);
}

TEST(CanInProcessBus, AFullQueueDropsTheNewestAndCounts) {
  InProcessBus<2, 3> bus;
  std::size_t sent = 0;
  for (std::uint8_t i = 0; i < 5; ++i) {
    const std::array<CanFrame, 1> f = {data_frame(0x200 + i, 1, i)};
    ASSERT_EQ(bus.port(0).send(f, sent), TransportStatus::kOk);
  }
  EXPECT_EQ(bus.port(1).counters().rx_overflow, 2u);
  std::array<CanFrame, 8> in{};
  std::size_t received = 0;
  ASSERT_EQ(bus.port(1).receive(in, received), TransportStatus::kOk);
  ASSERT_EQ(received, 3u);
  EXPECT_EQ(in[0].id, 0x200u);
  EXPECT_EQ(in[2].id, 0x202u);
}

TEST(CanInProcessBus, ReceiveStopsAtTheCallersCapacity) {
  InProcessBus<2, 8> bus;
  const std::array<CanFrame, 3> out = {data_frame(1, 0, 0), data_frame(2, 0, 0), data_frame(3, 0, 0)};
  std::size_t sent = 0;
  ASSERT_EQ(bus.port(0).send(out, sent), TransportStatus::kOk);
  std::array<CanFrame, 2> in{};
  std::size_t received = 0;
  ASSERT_EQ(bus.port(1).receive(in, received), TransportStatus::kOk);
  EXPECT_EQ(received, 2u);
  EXPECT_EQ(bus.port(1).queued(), 1u);
  ASSERT_EQ(bus.port(1).receive(in, received), TransportStatus::kOk);
  ASSERT_EQ(received, 1u);
  EXPECT_EQ(in[0].id, 3u);
}

TEST(CanInProcessBus, InjectedSendFailureDropsTheBatchAndCounts) {
  InProcessBus<2, 8> bus;
  const std::array<CanFrame, 3> out = {data_frame(0x201, 6, 0), data_frame(0x202, 6, 0), data_frame(0x080, 0, 0)};
  bus.port(0).fail_sends(1, TransportStatus::kTxQueueFull);
  std::size_t sent = 99;
  EXPECT_EQ(bus.port(0).send(out, sent), TransportStatus::kTxQueueFull);
  EXPECT_EQ(sent, 0u);
  EXPECT_EQ(bus.port(0).counters().tx_dropped, 3u);
  EXPECT_EQ(bus.port(0).counters().tx_queue_full, 1u);
  EXPECT_EQ(bus.port(1).queued(), 0u);
  // Only the one call fails; the next goes through.
  EXPECT_EQ(bus.port(0).send(out, sent), TransportStatus::kOk);
  EXPECT_EQ(sent, 3u);
  EXPECT_EQ(bus.port(1).queued(), 3u);

  bus.port(0).fail_sends(2, TransportStatus::kNetworkDown);
  EXPECT_EQ(bus.port(0).send(out, sent), TransportStatus::kNetworkDown);
  EXPECT_EQ(bus.port(0).send(out, sent), TransportStatus::kNetworkDown);
  EXPECT_EQ(bus.port(0).counters().network_down, 2u);
  EXPECT_EQ(bus.port(0).counters().tx_dropped, 9u);
}

TEST(CanInProcessBus, OverlongFramesAreDroppedNotSent) {
  InProcessBus<2, 8> bus;
  CanFrame bad = data_frame(0x201, 8, 0);
  bad.len = 9;
  const std::array<CanFrame, 2> out = {bad, data_frame(0x202, 2, 0)};
  std::size_t sent = 0;
  EXPECT_EQ(bus.port(0).send(out, sent), TransportStatus::kBadFrame);
  EXPECT_EQ(sent, 1u);
  EXPECT_EQ(bus.port(0).counters().tx_dropped, 1u);
  EXPECT_EQ(bus.port(1).queued(), 1u);
}

TEST(CanInProcessBus, InjectedFramesReachOnlyTheirPort) {
  InProcessBus<3, 8> bus;
  bus.port(1).inject_bus_off();
  CanFrame odd = data_frame(0x7FF, 3, 0);
  bus.port(1).inject(odd);
  EXPECT_EQ(bus.port(0).queued(), 0u);
  EXPECT_EQ(bus.port(2).queued(), 0u);
  std::array<CanFrame, 4> in{};
  std::size_t received = 0;
  ASSERT_EQ(bus.port(1).receive(in, received), TransportStatus::kOk);
  ASSERT_EQ(received, 2u);
  ErrorFrame e;
  ASSERT_EQ(decode_error_frame(in[0], e), ErrorFrameStatus::kOk);
  EXPECT_TRUE(e.bus_off);
  EXPECT_EQ(in[1].id, 0x7FFu);
}

}  // namespace
}  // namespace concerto::socketcan
