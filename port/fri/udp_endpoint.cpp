#include "fri/udp_endpoint.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <ctime>

namespace concerto::fri {
namespace {

std::int64_t monotonic_ms() noexcept {
  timespec t{};
  clock_gettime(CLOCK_MONOTONIC, &t);
  return static_cast<std::int64_t>(t.tv_sec) * 1000 + t.tv_nsec / 1000000;
}

}  // namespace

const char* to_string(UdpStatus status) noexcept {
  switch (status) {
    case UdpStatus::kOk: return "ok";
    case UdpStatus::kTimeout: return "no datagram from the controller within the timeout";
    case UdpStatus::kTruncated: return "datagram larger than the buffer, dropped";
    case UdpStatus::kNotOpen: return "socket not open";
    case UdpStatus::kBadAddress: return "not a dotted IPv4 address";
    case UdpStatus::kSocketError: return "socket error";
    case UdpStatus::kNoPeer: return "no datagram accepted yet to reply to";
  }
  return "unknown";
}

UdpEndpoint::~UdpEndpoint() { close(); }

void UdpEndpoint::close() noexcept {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  has_peer_ = false;
  pinned_ = false;
}

void UdpEndpoint::pin_to_last_sender() noexcept {
  if (!has_peer_) return;
  pinned_port_ = ntohs(peer_.sin_port);
  pinned_ = true;
  ++pins_;
}

UdpStatus UdpEndpoint::open(const UdpConfig& config) noexcept {
  close();
  sockaddr_in local{};
  local.sin_family = AF_INET;
  local.sin_port = htons(config.bind_port);
  if (inet_pton(AF_INET, config.bind_address, &local.sin_addr) != 1 ||
      inet_pton(AF_INET, config.controller_address, &controller_) != 1)
    return UdpStatus::kBadAddress;
  controller_port_ = config.controller_port;
  fd_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd_ < 0 || ::bind(fd_, reinterpret_cast<const sockaddr*>(&local), sizeof local) != 0) {
    errno_ = errno;
    close();
    return UdpStatus::kSocketError;
  }
  socklen_t length = sizeof local;
  if (::getsockname(fd_, reinterpret_cast<sockaddr*>(&local), &length) == 0) bound_port_ = ntohs(local.sin_port);
  return UdpStatus::kOk;
}

UdpStatus UdpEndpoint::receive(std::uint8_t* buffer, std::size_t capacity, std::size_t& size, int timeout_ms) noexcept {
  size = 0;
  if (fd_ < 0) return UdpStatus::kNotOpen;
  const std::int64_t deadline = monotonic_ms() + timeout_ms;
  int foreign_past_deadline = 0;
  for (;;) {
    sockaddr_in from{};
    socklen_t from_length = sizeof from;
    // MSG_TRUNC: the datagram's real length, so an oversized one is seen and dropped.
    const ssize_t n = ::recvfrom(fd_, buffer, capacity, MSG_TRUNC, reinterpret_cast<sockaddr*>(&from), &from_length);
    if (n >= 0) {
      const std::uint16_t from_port = ntohs(from.sin_port);
      const bool from_controller =
          from.sin_addr.s_addr == controller_.s_addr &&
          (pinned_ ? from_port == pinned_port_ : controller_port_ == 0 || from_port == controller_port_);
      if (!from_controller) {
        ++foreign_;
        // A flood cannot hold the loop: past the deadline (at once for a zero timeout) at most
        // kForeignBurst more are dropped in this call, so a controller's datagram queued behind
        // a few strangers' is still taken now.
        if (monotonic_ms() >= deadline && ++foreign_past_deadline > kForeignBurst) return UdpStatus::kTimeout;
        continue;
      }
      if (static_cast<std::size_t>(n) > capacity) {
        ++truncated_;
        return UdpStatus::kTruncated;
      }
      size = static_cast<std::size_t>(n);
      peer_ = from;
      has_peer_ = true;
      return UdpStatus::kOk;
    }
    if (errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR) {
      errno_ = errno;
      return UdpStatus::kSocketError;
    }
    const std::int64_t left = deadline - monotonic_ms();
    if (left <= 0) return UdpStatus::kTimeout;
    pollfd p{fd_, POLLIN, 0};
    const int ready = ::poll(&p, 1, static_cast<int>(left));
    if (ready == 0) return UdpStatus::kTimeout;
    if (ready < 0 && errno != EINTR) {
      errno_ = errno;
      return UdpStatus::kSocketError;
    }
  }
}

UdpStatus UdpEndpoint::wait_readable(std::int64_t timeout_ns) noexcept {
  if (fd_ < 0) return UdpStatus::kNotOpen;
  if (timeout_ns < 0) timeout_ns = 0;
  pollfd p{fd_, POLLIN, 0};
  const timespec timeout{static_cast<time_t>(timeout_ns / 1'000'000'000), static_cast<long>(timeout_ns % 1'000'000'000)};
  const int ready = ::ppoll(&p, 1, &timeout, nullptr);
  if (ready > 0) return UdpStatus::kOk;
  if (ready == 0 || errno == EINTR) return UdpStatus::kTimeout;
  errno_ = errno;
  return UdpStatus::kSocketError;
}

UdpStatus UdpEndpoint::reply(const std::uint8_t* data, std::size_t size) noexcept {
  if (fd_ < 0) return UdpStatus::kNotOpen;
  if (!has_peer_) return UdpStatus::kNoPeer;
  const ssize_t n = ::sendto(fd_, data, size, 0, reinterpret_cast<const sockaddr*>(&peer_), sizeof peer_);
  if (n != static_cast<ssize_t>(size)) {
    errno_ = errno;
    return UdpStatus::kSocketError;
  }
  return UdpStatus::kOk;
}

UdpStatus UdpEndpoint::send_to_controller(const std::uint8_t* data, std::size_t size) noexcept {
  if (fd_ < 0) return UdpStatus::kNotOpen;
  if (controller_port_ == 0) return UdpStatus::kNoPeer;
  sockaddr_in to{};
  to.sin_family = AF_INET;
  to.sin_addr = controller_;
  to.sin_port = htons(controller_port_);
  const ssize_t n = ::sendto(fd_, data, size, 0, reinterpret_cast<const sockaddr*>(&to), sizeof to);
  if (n != static_cast<ssize_t>(size)) {
    errno_ = errno;
    return UdpStatus::kSocketError;
  }
  return UdpStatus::kOk;
}

}  // namespace concerto::fri
