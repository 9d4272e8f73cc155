// The frame-transport interface the CANopen master and the simulated drives talk through:
// non-blocking batches of classic CAN frames out and in, with counters of what was lost.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

#include "socketcan/can_frame.hpp"

namespace concerto::socketcan {

enum class TransportStatus : std::uint8_t {
  kOk,
  kNotOpen,          // open() failed or was not called
  kBadConfig,        // empty or too long interface name, too many filters
  kNoCanSupport,     // socket(PF_CAN) failed: the kernel has no CAN (EAFNOSUPPORT, EPROTONOSUPPORT)
  kNoSuchInterface,  // the named interface does not exist (ENODEV from SIOCGIFINDEX)
  kTxQueueFull,      // ENOBUFS or EAGAIN on send: the frames not sent were dropped and counted
  kNetworkDown,      // ENETDOWN: the link is down; frames dropped and counted; usable again once it is up
  kBadFrame,         // send() was handed a frame with more than 8 data bytes: dropped and counted
  kSocketError,      // any other failure of a system call (the transport keeps errno)
};

[[nodiscard]] const char* to_string(TransportStatus status) noexcept;

// Monotonic counters since open(); a transport never resets them on its own.
struct TransportCounters {
  std::uint64_t frames_sent = 0;
  std::uint64_t frames_received = 0;
  // Frames handed to send() that never went out (queue full, link down). They are dropped,
  // not kept for the next cycle: process data one cycle old is stale.
  std::uint64_t tx_dropped = 0;
  std::uint64_t tx_queue_full = 0;   // send() calls that met ENOBUFS / EAGAIN
  std::uint64_t network_down = 0;    // send() or receive() calls that met ENETDOWN
  std::uint64_t rx_overflow = 0;     // frames the receive queue lost (SO_RXQ_OVFL, or the test bus's full queue)
  std::uint64_t rx_malformed = 0;    // received messages that were not a classic CAN frame (size, length > 8)
};

// Implementations: SocketCanTransport (CAN_RAW, or a socketpair in tests) and
// InProcessBus::Port. Not thread-safe: one cycle thread owns a transport.
class FrameTransport {
 public:
  FrameTransport() = default;
  FrameTransport(const FrameTransport&) = delete;
  FrameTransport& operator=(const FrameTransport&) = delete;
  virtual ~FrameTransport() = default;

  // Queues frames for transmission without blocking; `sent` is how many were accepted. On
  // kTxQueueFull or kNetworkDown the rest are dropped and counted in tx_dropped.
  [[nodiscard]] virtual TransportStatus send(std::span<const CanFrame> frames, std::size_t& sent) noexcept = 0;
  // Drains up to frames.size() received frames without blocking into frames[0..received).
  // Nothing waiting is kOk with received == 0.
  [[nodiscard]] virtual TransportStatus receive(std::span<CanFrame> frames, std::size_t& received) noexcept = 0;
  [[nodiscard]] virtual const TransportCounters& counters() const noexcept = 0;

 protected:
  FrameTransport(FrameTransport&&) = default;
  FrameTransport& operator=(FrameTransport&&) = default;
};

}  // namespace concerto::socketcan
