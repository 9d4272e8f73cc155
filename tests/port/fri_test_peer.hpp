// A plain UDP socket on 127.0.0.1 for the FRI transport tests: it plays a robot controller
// (or a stranger on another port of the controller's address) and reads what the client
// under test sends it. Not RT.
#pragma once

#include <arpa/inet.h>
#include <sys/socket.h>
#include <sys/time.h>
#include <unistd.h>

#include <cstdint>
#include <vector>

#include <gtest/gtest.h>

namespace concerto::test {

class FriPeer {
 public:
  FriPeer() {
    fd_ = ::socket(AF_INET, SOCK_DGRAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    EXPECT_EQ(::bind(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a), 0);
    socklen_t n = sizeof a;
    EXPECT_EQ(::getsockname(fd_, reinterpret_cast<sockaddr*>(&a), &n), 0);
    port_ = ntohs(a.sin_port);
  }
  ~FriPeer() { ::close(fd_); }
  FriPeer(const FriPeer&) = delete;
  FriPeer& operator=(const FriPeer&) = delete;

  [[nodiscard]] std::uint16_t port() const { return port_; }

  void send_to(std::uint16_t port, const std::vector<std::uint8_t>& bytes) const {
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    a.sin_port = htons(port);
    ASSERT_EQ(::sendto(fd_, bytes.data(), bytes.size(), 0, reinterpret_cast<sockaddr*>(&a), sizeof a),
              static_cast<ssize_t>(bytes.size()));
  }

  // The next datagram, empty after timeout_ms without one.
  [[nodiscard]] std::vector<std::uint8_t> receive(int timeout_ms = 1000) const {
    set_timeout(timeout_ms);
    std::vector<std::uint8_t> b(2048);
    const ssize_t n = ::recv(fd_, b.data(), b.size(), 0);
    b.resize(n > 0 ? static_cast<std::size_t>(n) : 0);
    return b;
  }

  // Every datagram that arrives within timeout_ms of the last one.
  [[nodiscard]] std::vector<std::vector<std::uint8_t>> receive_all(int timeout_ms = 30) const {
    std::vector<std::vector<std::uint8_t>> all;
    for (;;) {
      std::vector<std::uint8_t> b = receive(timeout_ms);
      if (b.empty()) return all;
      all.push_back(std::move(b));
    }
  }

 private:
  void set_timeout(int timeout_ms) const {
    timeval t{timeout_ms / 1000, (timeout_ms % 1000) * 1000};
    ::setsockopt(fd_, SOL_SOCKET, SO_RCVTIMEO, &t, sizeof t);
  }

  int fd_ = -1;
  std::uint16_t port_ = 0;
};

}  // namespace concerto::test
