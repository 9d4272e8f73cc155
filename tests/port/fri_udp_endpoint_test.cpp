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

namespace concerto::fri {
namespace {

// A plain socket playing the robot controller (or a stranger) on 127.0.0.1.
class Peer {
 public:
  Peer() {
    fd_ = ::socket(AF_INET, SOCK_DGRAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    EXPECT_EQ(::bind(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a), 0);
    socklen_t n = sizeof a;
    EXPECT_EQ(::getsockname(fd_, reinterpret_cast<sockaddr*>(&a), &n), 0);
    port_ = ntohs(a.sin_port);
    timeval t{1, 0};
    ::setsockopt(fd_, SOL_SOCKET, SO_RCVTIMEO, &t, sizeof t);
  }
  ~Peer() { ::close(fd_); }
  Peer(const Peer&) = delete;
  Peer& operator=(const Peer&) = delete;
  [[nodiscard]] std::uint16_t port() const { return port_; }
  void send_to(std::uint16_t port, const std::vector<std::uint8_t>& bytes) const {
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    a.sin_port = htons(port);
    ASSERT_EQ(::sendto(fd_, bytes.data(), bytes.size(), 0, reinterpret_cast<sockaddr*>(&a), sizeof a),
              static_cast<ssize_t>(bytes.size()));
  }
  [[nodiscard]] std::vector<std::uint8_t> receive() const {
    std::vector<std::uint8_t> b(2048);
    const ssize_t n = ::recv(fd_, b.data(), b.size(), 0);
    b.resize(n > 0 ? static_cast<std::size_t>(n) : 0);
    return b;
  }

 private:
  int fd_ = -1;
  std::uint16_t port_ = 0;
};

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
