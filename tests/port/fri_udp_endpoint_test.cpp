// UdpEndpoint on loopback: datagrams from the configured controller only, replies to its
// sender, a timeout when it is silent, oversized datagrams dropped, bad configuration
// reported.

#include <arpa/inet.h>
#include <sys/socket.h>
#include <unistd.h>

#include <array>
#include <cstdint>
#include <vector>

#include <gtest/gtest.h>

#include "fri/udp_endpoint.hpp"
#include "port/fri_test_peer.hpp"

namespace concerto::fri {
namespace {

using Peer = test::FriPeer;

UdpConfig loopback_config(const Peer& controller) {
  UdpConfig c;
  c.bind_address = "127.0.0.1";
  c.bind_port = 0;  // ephemeral
  c.controller_address = "127.0.0.1";
  c.controller_port = controller.port();
  return c;
}

TEST(FriUdpEndpoint, AcceptsTheControllerAndRepliesToIt) {
  Peer controller;
  UdpEndpoint endpoint;
  ASSERT_EQ(endpoint.open(loopback_config(controller)), UdpStatus::kOk);
  ASSERT_NE(endpoint.bound_port(), 0);
  const std::vector<std::uint8_t> datagram = {1, 2, 3, 4, 5};
  controller.send_to(endpoint.bound_port(), datagram);
  std::array<std::uint8_t, 1500> buffer{};
  std::size_t size = 0;
  ASSERT_EQ(endpoint.receive(buffer.data(), buffer.size(), size, 1000), UdpStatus::kOk);
  ASSERT_EQ(size, datagram.size());
  EXPECT_TRUE(std::equal(datagram.begin(), datagram.end(), buffer.begin()));
  const std::array<std::uint8_t, 3> answer = {9, 8, 7};
  ASSERT_EQ(endpoint.reply(answer.data(), answer.size()), UdpStatus::kOk);
  EXPECT_EQ(controller.receive(), std::vector<std::uint8_t>(answer.begin(), answer.end()));
}

TEST(FriUdpEndpoint, SpeaksFirstToTheConfiguredController) {
  Peer client;
  UdpEndpoint controller_side;  // a simulated controller: its "controller" is the client
  ASSERT_EQ(controller_side.open(loopback_config(client)), UdpStatus::kOk);
  const std::array<std::uint8_t, 4> hello = {4, 3, 2, 1};
  ASSERT_EQ(controller_side.send_to_controller(hello.data(), hello.size()), UdpStatus::kOk);
  EXPECT_EQ(client.receive(), std::vector<std::uint8_t>(hello.begin(), hello.end()));
  UdpConfig any_port = loopback_config(client);
  any_port.controller_port = 0;  // no port to send to
  UdpEndpoint unaddressed;
  ASSERT_EQ(unaddressed.open(any_port), UdpStatus::kOk);
  EXPECT_EQ(unaddressed.send_to_controller(hello.data(), hello.size()), UdpStatus::kNoPeer);
  UdpEndpoint closed;
  EXPECT_EQ(closed.send_to_controller(hello.data(), hello.size()), UdpStatus::kNotOpen);
  // Given the port later, it sends there and accepts only that port.
  unaddressed.set_controller_port(client.port());
  ASSERT_EQ(unaddressed.send_to_controller(hello.data(), hello.size()), UdpStatus::kOk);
  EXPECT_EQ(client.receive(), std::vector<std::uint8_t>(hello.begin(), hello.end()));
  Peer stranger;
  stranger.send_to(unaddressed.bound_port(), {1});
  client.send_to(unaddressed.bound_port(), {2});
  std::array<std::uint8_t, 16> buffer{};
  std::size_t size = 0;
  ASSERT_EQ(unaddressed.receive(buffer.data(), buffer.size(), size, 1000), UdpStatus::kOk);
  EXPECT_EQ(size, 1u);
  EXPECT_EQ(buffer[0], 2);
  EXPECT_EQ(unaddressed.foreign_datagrams(), 1u);
}

TEST(FriUdpEndpoint, DropsAndCountsForeignSendersThenTimesOut) {
  Peer controller;
  Peer stranger;
  UdpEndpoint endpoint;
  ASSERT_EQ(endpoint.open(loopback_config(controller)), UdpStatus::kOk);
  for (int i = 0; i < 3; ++i) stranger.send_to(endpoint.bound_port(), {0xde, 0xad});
  std::array<std::uint8_t, 1500> buffer{};
  std::size_t size = 0;
  EXPECT_EQ(endpoint.receive(buffer.data(), buffer.size(), size, 50), UdpStatus::kTimeout);
  EXPECT_EQ(endpoint.foreign_datagrams(), 3u);
  EXPECT_EQ(size, 0u);
  // The controller's datagram behind a stranger's still arrives.
  stranger.send_to(endpoint.bound_port(), {0xde, 0xad});
  controller.send_to(endpoint.bound_port(), {0x42});
  ASSERT_EQ(endpoint.receive(buffer.data(), buffer.size(), size, 1000), UdpStatus::kOk);
  EXPECT_EQ(size, 1u);
  EXPECT_EQ(buffer[0], 0x42);
  EXPECT_EQ(endpoint.foreign_datagrams(), 4u);
}

// "Take what is waiting" (a zero timeout, as DualArmLink drains): the controller's datagram
// queued behind a few strangers' is taken in the same call, not left for the next one.
TEST(FriUdpEndpoint, AZeroTimeoutReceiveTakesTheControllerBehindStrangers) {
  Peer controller;
  Peer stranger;
  UdpEndpoint endpoint;
  ASSERT_EQ(endpoint.open(loopback_config(controller)), UdpStatus::kOk);
  for (int i = 0; i < 5; ++i) stranger.send_to(endpoint.bound_port(), {0xde, 0xad});
  controller.send_to(endpoint.bound_port(), {0x42});
  std::array<std::uint8_t, 1500> buffer{};
  std::size_t size = 0;
  ASSERT_EQ(endpoint.wait_readable(1'000'000'000), UdpStatus::kOk);
  ::usleep(2000);  // all six delivered
  ASSERT_EQ(endpoint.receive(buffer.data(), buffer.size(), size, 0), UdpStatus::kOk);
  EXPECT_EQ(buffer[0], 0x42);
  EXPECT_EQ(endpoint.foreign_datagrams(), 5u);
  // A flood is cut off: at most kForeignBurst dropped past the deadline per call.
  for (int i = 0; i < 3 * UdpEndpoint::kForeignBurst; ++i) stranger.send_to(endpoint.bound_port(), {0xde});
  ::usleep(5000);
  EXPECT_EQ(endpoint.receive(buffer.data(), buffer.size(), size, 0), UdpStatus::kTimeout);
  EXPECT_EQ(endpoint.foreign_datagrams(), 5u + UdpEndpoint::kForeignBurst + 1);
}

// Any port of the controller's address until the caller pins the sender of a valid
// message: then that port only (the others foreign), replies to it, until released.
TEST(FriUdpEndpoint, PinsTheControllersPortUntilReleased) {
  Peer first;
  Peer second;
  UdpConfig any_port = loopback_config(first);
  any_port.controller_port = 0;
  UdpEndpoint endpoint;
  ASSERT_EQ(endpoint.open(any_port), UdpStatus::kOk);
  std::array<std::uint8_t, 16> buffer{};
  std::size_t size = 0;
  endpoint.pin_to_last_sender();  // nothing received yet: no pin
  EXPECT_FALSE(endpoint.pinned());
  first.send_to(endpoint.bound_port(), {1});
  ASSERT_EQ(endpoint.receive(buffer.data(), buffer.size(), size, 1000), UdpStatus::kOk);
  endpoint.pin_to_last_sender();
  EXPECT_TRUE(endpoint.pinned());
  EXPECT_EQ(endpoint.pinned_port(), first.port());
  second.send_to(endpoint.bound_port(), {2});
  first.send_to(endpoint.bound_port(), {3});
  ASSERT_EQ(endpoint.receive(buffer.data(), buffer.size(), size, 1000), UdpStatus::kOk);
  EXPECT_EQ(buffer[0], 3);
  EXPECT_EQ(endpoint.foreign_datagrams(), 1u);
  const std::array<std::uint8_t, 1> answer = {9};
  ASSERT_EQ(endpoint.reply(answer.data(), answer.size()), UdpStatus::kOk);
  EXPECT_EQ(first.receive(), std::vector<std::uint8_t>{9});
  endpoint.release_pin();
  EXPECT_FALSE(endpoint.pinned());
  second.send_to(endpoint.bound_port(), {4});
  ASSERT_EQ(endpoint.receive(buffer.data(), buffer.size(), size, 1000), UdpStatus::kOk);
  EXPECT_EQ(buffer[0], 4);
  ASSERT_EQ(endpoint.reply(answer.data(), answer.size()), UdpStatus::kOk);
  EXPECT_EQ(second.receive(), std::vector<std::uint8_t>{9});
  EXPECT_EQ(endpoint.pins(), 1u);
}

TEST(FriUdpEndpoint, OversizedDatagramsAreDroppedAndCounted) {
  Peer controller;
  UdpEndpoint endpoint;
  ASSERT_EQ(endpoint.open(loopback_config(controller)), UdpStatus::kOk);
  controller.send_to(endpoint.bound_port(), std::vector<std::uint8_t>(1600, 0x11));
  std::array<std::uint8_t, 1500> buffer{};
  std::size_t size = 0;
  EXPECT_EQ(endpoint.receive(buffer.data(), buffer.size(), size, 1000), UdpStatus::kTruncated);
  EXPECT_EQ(endpoint.truncated_datagrams(), 1u);
  EXPECT_EQ(size, 0u);
}

TEST(FriUdpEndpoint, BadConfigurationAndMisuseGiveAStatus) {
  UdpEndpoint endpoint;
  std::array<std::uint8_t, 16> buffer{};
  std::size_t size = 0;
  EXPECT_EQ(endpoint.receive(buffer.data(), buffer.size(), size, 1), UdpStatus::kNotOpen);
  UdpConfig bad;
  bad.controller_address = "robot";
  EXPECT_EQ(endpoint.open(bad), UdpStatus::kBadAddress);
  Peer controller;
  ASSERT_EQ(endpoint.open(loopback_config(controller)), UdpStatus::kOk);
  EXPECT_EQ(endpoint.reply(buffer.data(), buffer.size()), UdpStatus::kNoPeer);
  // A port taken by another socket cannot be bound.
  UdpEndpoint second;
  UdpConfig same = loopback_config(controller);
  same.bind_port = endpoint.bound_port();
  EXPECT_EQ(second.open(same), UdpStatus::kSocketError);
  EXPECT_NE(second.last_errno(), 0);
}

}  // namespace
}  // namespace concerto::fri
