// The UDP side of an FRI connection: a non-blocking socket bound to a configured address
// and port that accepts datagrams only from the configured controller (others are counted
// and dropped) and replies to it. With any port of the controller's address configured (a
// real controller's source port is not known beforehand), the session above pins the
// controller's port at the first valid message (pin_to_last_sender()): from then on only
// that address and port is heard and answered, until the session releases it (its
// connection-loss silence, IDLE), so a restarted controller on a new port is taken again;
// before the pin replies go to the sender of the last accepted datagram, as KUKA's client
// does. The loop is clocked by the robot's packets: receive() waits for the next one with a
// timeout, so a silent controller gives kTimeout, from which the session reports a lost
// connection.
#pragma once

#include <netinet/in.h>

#include <cstddef>
#include <cstdint>

namespace concerto::fri {

struct UdpConfig {
  const char* bind_address = "0.0.0.0";     // dotted IPv4
  std::uint16_t bind_port = 0;              // FRI: 30200 (iiwa), 49938 (LWR4)
  const char* controller_address = "";      // dotted IPv4 of the robot controller
  std::uint16_t controller_port = 0;        // 0: any source port of that address
};

enum class UdpStatus : std::uint8_t {
  kOk,
  kTimeout,        // no datagram from the controller within the timeout
  kTruncated,      // a datagram larger than the buffer: dropped and counted
  kNotOpen,        // open() failed or was not called
  kBadAddress,     // an address in the configuration is not a dotted IPv4 address
  kSocketError,    // socket, bind, poll, recvfrom or sendto failed (errno kept)
  kNoPeer,         // a reply before any accepted datagram
};

[[nodiscard]] const char* to_string(UdpStatus status) noexcept;

class UdpEndpoint {
 public:
  UdpEndpoint() = default;
  UdpEndpoint(const UdpEndpoint&) = delete;
  UdpEndpoint& operator=(const UdpEndpoint&) = delete;
  ~UdpEndpoint();

  // Creates and binds the socket (not in the control cycle: system calls that may block).
  [[nodiscard]] UdpStatus open(const UdpConfig& config) noexcept;
  void close() noexcept;

  // Accepts (and sends to) this controller port from now on, 0 for any: for two endpoints
  // on ephemeral ports, each of which must know the other's port (not in the cycle). Drops
  // a pin.
  void set_controller_port(std::uint16_t port) noexcept {
    controller_port_ = port;
    pinned_ = false;
  }

  // Pins the controller at the source of the last accepted datagram (the caller found it a
  // valid message): only that address and port is accepted and replied to from now on;
  // datagrams from other ports of the address count as foreign. No-op before any datagram.
  void pin_to_last_sender() noexcept;
  // Back to the configured controller port (0: any port of the address).
  void release_pin() noexcept { pinned_ = false; }
  [[nodiscard]] bool pinned() const noexcept { return pinned_; }
  [[nodiscard]] std::uint16_t pinned_port() const noexcept { return pinned_ ? pinned_port_ : 0; }
  // Times a pin was set (a controller taken).
  [[nodiscard]] std::uint32_t pins() const noexcept { return pins_; }

  // Waits up to timeout_ms for a datagram from the controller and copies it into buffer.
  // Datagrams from anyone else (another address, or while pinned another port) are dropped
  // and counted; the wait goes on until the timeout.
  [[nodiscard]] UdpStatus receive(std::uint8_t* buffer, std::size_t capacity, std::size_t& size,
                                  int timeout_ms) noexcept;
  // Waits up to timeout_ns (ns precision, unlike receive()'s milliseconds) until a datagram
  // from anyone is waiting: kOk, kTimeout, or kSocketError; receive() with a zero timeout
  // then takes it.
  [[nodiscard]] UdpStatus wait_readable(std::int64_t timeout_ns) noexcept;
  // Sends to the pinned controller, or unpinned to the sender of the last accepted datagram.
  [[nodiscard]] UdpStatus reply(const std::uint8_t* data, std::size_t size) noexcept;
  // Sends to the configured controller address and port (kNoPeer when the port is 0): for
  // the side that speaks first, a simulated robot controller whose "controller" is the client.
  [[nodiscard]] UdpStatus send_to_controller(const std::uint8_t* data, std::size_t size) noexcept;

  [[nodiscard]] std::uint32_t foreign_datagrams() const noexcept { return foreign_; }
  // Foreign datagrams one receive() drops past its timeout before it gives up.
  static constexpr int kForeignBurst = 64;
  [[nodiscard]] std::uint32_t truncated_datagrams() const noexcept { return truncated_; }
  [[nodiscard]] int last_errno() const noexcept { return errno_; }
  [[nodiscard]] std::uint16_t bound_port() const noexcept { return bound_port_; }
  // The socket, for a caller that waits on several endpoints at once (poll, then
  // receive() with a zero timeout); -1 when not open.
  [[nodiscard]] int native_handle() const noexcept { return fd_; }

 private:
  int fd_ = -1;
  in_addr controller_{};
  std::uint16_t controller_port_ = 0;  // host order, 0 = any
  bool pinned_ = false;
  std::uint16_t pinned_port_ = 0;      // host order
  std::uint32_t pins_ = 0;
  sockaddr_in peer_{};
  bool has_peer_ = false;
  std::uint16_t bound_port_ = 0;
  std::uint32_t foreign_ = 0;
  std::uint32_t truncated_ = 0;
  int errno_ = 0;
};

}  // namespace concerto::fri
