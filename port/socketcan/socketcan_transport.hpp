// The SocketCAN backend of FrameTransport: a non-blocking CAN_RAW socket bound to a named
// interface, filtered to the configured CANopen nodes, with error frames, receive-overflow
// counts and optional kernel timestamps; one recvmmsg drain and one sendmmsg per cycle.
#pragma once

#include <linux/can.h>
#include <sys/socket.h>
#include <sys/uio.h>

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "socketcan/frame_transport.hpp"

namespace concerto::socketcan {

struct SocketCanConfig {
  const char* interface = "can0";
  // Frames from these CANopen nodes (1..127) pass the kernel filter, whatever their function
  // code (one filter per node on the 7 node-id bits: 127 nodes fit the kernel's 512); the
  // master ignores and counts what it does not consume. Empty: no identifier filter.
  std::span<const std::uint8_t> node_ids{};
  // Ask for error frames: bus-off, restarts, controller problems (warning, passive,
  // overflow), transceiver and tx timeouts. Bus errors, lost arbitration and missing ACKs
  // are not asked for: they arrive once per retransmitted frame and would flood the drain.
  bool error_frames = true;
  bool kernel_timestamps = false;  // SO_TIMESTAMPNS: CanFrame::stamp_ns from the kernel (CLOCK_REALTIME)
};

class SocketCanTransport final : public FrameTransport {
 public:
  static constexpr std::size_t kBatch = 32;         // frames per recvmmsg / sendmmsg call
  static constexpr std::size_t kMaxNodeFilters = 127;

  SocketCanTransport() noexcept = default;
  ~SocketCanTransport() override;

  // Creates, configures and binds the socket. Not RT (system calls that may sleep).
  [[nodiscard]] TransportStatus open(const SocketCanConfig& config) noexcept;
  // Takes ownership of a connected descriptor carrying one 16-byte struct can_frame per
  // message (socketpair(AF_UNIX, SOCK_SEQPACKET) in tests) and makes it non-blocking, so the
  // batching, drop and malformed-message paths run without a CAN kernel. Not RT.
  [[nodiscard]] TransportStatus adopt(int fd, bool kernel_timestamps) noexcept;
  void close() noexcept;

  [[nodiscard]] TransportStatus send(std::span<const CanFrame> frames, std::size_t& sent) noexcept override;
  [[nodiscard]] TransportStatus receive(std::span<CanFrame> frames, std::size_t& received) noexcept override;
  [[nodiscard]] const TransportCounters& counters() const noexcept override { return counters_; }

  [[nodiscard]] bool is_open() const noexcept { return fd_ >= 0; }
  [[nodiscard]] int last_errno() const noexcept { return errno_; }
  [[nodiscard]] bool kernel_timestamps() const noexcept { return timestamps_; }

 private:
  // Room for an SCM_TIMESTAMPNS (struct timespec) and an SO_RXQ_OVFL (u32) message.
  static constexpr std::size_t kControlBytes = 64;
  struct alignas(cmsghdr) Control {
    std::array<unsigned char, kControlBytes> bytes;
  };

  [[nodiscard]] TransportStatus fail(int error) noexcept;
  void read_control(const msghdr& header, CanFrame& frame) noexcept;

  int fd_ = -1;
  int errno_ = 0;
  bool timestamps_ = false;
  bool have_overflow_count_ = false;
  std::uint32_t last_overflow_count_ = 0;  // SO_RXQ_OVFL is the socket's running total
  TransportCounters counters_{};

  std::array<mmsghdr, kBatch> rx_headers_{};
  std::array<iovec, kBatch> rx_iov_{};
  std::array<can_frame, kBatch> rx_frames_{};
  std::array<Control, kBatch> rx_control_{};
  std::array<mmsghdr, kBatch> tx_headers_{};
  std::array<iovec, kBatch> tx_iov_{};
  std::array<can_frame, kBatch> tx_frames_{};
};

}  // namespace concerto::socketcan
