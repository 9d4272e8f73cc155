#include "socketcan/socketcan_transport.hpp"

#include <fcntl.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <sys/ioctl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <ctime>

#include "socketcan/error_frame.hpp"

namespace concerto::socketcan {

// The frame and error layouts this port assumes are the kernel's (CANOPEN.md, can/error.h).
static_assert(sizeof(can_frame) == 16 && offsetof(can_frame, can_id) == 0 && offsetof(can_frame, data) == 8);
static_assert(kExtendedFlag == CAN_EFF_FLAG && kRemoteFlag == CAN_RTR_FLAG && kErrorFlag == CAN_ERR_FLAG);
static_assert(kErrTxTimeout == CAN_ERR_TX_TIMEOUT && kErrLostArbitration == CAN_ERR_LOSTARB &&
              kErrController == CAN_ERR_CRTL && kErrProtocol == CAN_ERR_PROT && kErrTransceiver == CAN_ERR_TRX &&
              kErrNoAck == CAN_ERR_ACK && kErrBusOff == CAN_ERR_BUSOFF && kErrBusError == CAN_ERR_BUSERROR &&
              kErrRestarted == CAN_ERR_RESTARTED && kErrCounters == CAN_ERR_CNT);
static_assert(kCtrlRxOverflow == CAN_ERR_CRTL_RX_OVERFLOW && kCtrlTxOverflow == CAN_ERR_CRTL_TX_OVERFLOW &&
              kCtrlRxWarning == CAN_ERR_CRTL_RX_WARNING && kCtrlTxWarning == CAN_ERR_CRTL_TX_WARNING &&
              kCtrlRxPassive == CAN_ERR_CRTL_RX_PASSIVE && kCtrlTxPassive == CAN_ERR_CRTL_TX_PASSIVE &&
              kCtrlActive == CAN_ERR_CRTL_ACTIVE && kErrorFrameLength == CAN_ERR_DLC);

SocketCanTransport::~SocketCanTransport() { close(); }

void SocketCanTransport::close() noexcept {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  have_overflow_count_ = false;
}

TransportStatus SocketCanTransport::fail(int error) noexcept {
  errno_ = error;
  close();
  if (error == EAFNOSUPPORT || error == EPROTONOSUPPORT || error == ESOCKTNOSUPPORT) return TransportStatus::kNoCanSupport;
  if (error == ENODEV) return TransportStatus::kNoSuchInterface;
  return TransportStatus::kSocketError;
}

TransportStatus SocketCanTransport::open(const SocketCanConfig& config) noexcept {
  close();
  counters_ = {};
  // Checked before any system call, so a bad configuration reads the same on every kernel.
  if (config.interface == nullptr) return TransportStatus::kBadConfig;
  const std::size_t name_length = ::strnlen(config.interface, IFNAMSIZ);
  if (name_length == 0 || name_length >= IFNAMSIZ) return TransportStatus::kBadConfig;
  if (config.node_ids.size() > kMaxNodeFilters) return TransportStatus::kBadConfig;
  for (std::uint8_t node : config.node_ids)
    if (node < 1 || node > 127) return TransportStatus::kBadConfig;

  fd_ = ::socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);
  if (fd_ < 0) return fail(errno);
  ifreq request{};
  std::memcpy(request.ifr_name, config.interface, name_length);
  if (::ioctl(fd_, SIOCGIFINDEX, &request) != 0) return fail(errno);

  if (!config.node_ids.empty()) {
    // One filter per node on the node-id bits of the 11-bit id; extended and remote frames
    // never match (their flag bits are in the mask and clear in the id).
    std::array<can_filter, kMaxNodeFilters> filters{};
    for (std::size_t i = 0; i < config.node_ids.size(); ++i) {
      filters[i].can_id = config.node_ids[i];
      filters[i].can_mask = 0x7Fu | CAN_EFF_FLAG | CAN_RTR_FLAG;
    }
    if (::setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_FILTER, filters.data(),
                     static_cast<socklen_t>(config.node_ids.size() * sizeof(can_filter))) != 0)
      return fail(errno);
  }
  can_err_mask_t error_mask = 0;
  if (config.error_frames)
    error_mask = CAN_ERR_TX_TIMEOUT | CAN_ERR_CRTL | CAN_ERR_TRX | CAN_ERR_BUSOFF | CAN_ERR_RESTARTED;
  if (::setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &error_mask, sizeof error_mask) != 0) return fail(errno);
  const int on = 1;
  if (::setsockopt(fd_, SOL_SOCKET, SO_RXQ_OVFL, &on, sizeof on) != 0) return fail(errno);
  if (config.kernel_timestamps && ::setsockopt(fd_, SOL_SOCKET, SO_TIMESTAMPNS, &on, sizeof on) != 0)
    return fail(errno);
  timestamps_ = config.kernel_timestamps;

  sockaddr_can address{};
  address.can_family = AF_CAN;
  address.can_ifindex = request.ifr_ifindex;
  if (::bind(fd_, reinterpret_cast<const sockaddr*>(&address), sizeof address) != 0) return fail(errno);
  return TransportStatus::kOk;
}

TransportStatus SocketCanTransport::adopt(int fd, bool kernel_timestamps) noexcept {
  close();
  counters_ = {};
  if (fd < 0) return TransportStatus::kBadConfig;
  fd_ = fd;
  const int flags = ::fcntl(fd_, F_GETFL);
  if (flags < 0 || ::fcntl(fd_, F_SETFL, flags | O_NONBLOCK) != 0) return fail(errno);
  const int on = 1;
  if (kernel_timestamps && ::setsockopt(fd_, SOL_SOCKET, SO_TIMESTAMPNS, &on, sizeof on) != 0) return fail(errno);
  timestamps_ = kernel_timestamps;
  return TransportStatus::kOk;
}

TransportStatus SocketCanTransport::send(std::span<const CanFrame> frames, std::size_t& sent) noexcept {
  sent = 0;
  if (fd_ < 0) {
    counters_.tx_dropped += frames.size();
    return TransportStatus::kNotOpen;
  }
  TransportStatus status = TransportStatus::kOk;
  std::size_t next = 0;  // the first frame of frames not yet converted
  while (next < frames.size()) {
    // Convert the next batch; frames longer than 8 bytes are dropped, not truncated.
    std::size_t batch = 0;
    for (; next < frames.size() && batch < kBatch; ++next) {
      const CanFrame& f = frames[next];
      if (f.len > kMaxDataLength) {
        ++counters_.tx_dropped;
        status = TransportStatus::kBadFrame;
        continue;
      }
      can_frame& k = tx_frames_[batch];
      k = can_frame{};
      k.can_id = f.id;
      k.can_dlc = f.len;
      std::memcpy(k.data, f.data.data(), kMaxDataLength);
      tx_iov_[batch] = {&k, sizeof k};
      tx_headers_[batch] = mmsghdr{};
      tx_headers_[batch].msg_hdr.msg_iov = &tx_iov_[batch];
      tx_headers_[batch].msg_hdr.msg_iovlen = 1;
      ++batch;
    }
    std::size_t done = 0;
    while (done < batch) {
      const int n = ::sendmmsg(fd_, tx_headers_.data() + done, static_cast<unsigned>(batch - done), MSG_DONTWAIT);
      if (n > 0) {
        done += static_cast<std::size_t>(n);
        continue;
      }
      const int error = n < 0 ? errno : EAGAIN;
      if (error == EINTR) continue;
      // Whatever did not go out now is dropped: a retry next cycle would send stale data.
      const std::size_t dropped = (batch - done) + (frames.size() - next);
      counters_.tx_dropped += dropped;
      sent += done;
      counters_.frames_sent += done;
      errno_ = error;
      if (error == ENOBUFS || error == EAGAIN || error == EWOULDBLOCK) {
        ++counters_.tx_queue_full;
        return TransportStatus::kTxQueueFull;
      }
      if (error == ENETDOWN) {
        ++counters_.network_down;
        return TransportStatus::kNetworkDown;
      }
      return TransportStatus::kSocketError;
    }
    sent += done;
    counters_.frames_sent += done;
  }
  return status;
}

void SocketCanTransport::read_control(const msghdr& header, CanFrame& frame) noexcept {
  // The cmsghdr walk macros are C casts on glibc's side.
  for (cmsghdr* c = CMSG_FIRSTHDR(&header); c != nullptr; c = CMSG_NXTHDR(const_cast<msghdr*>(&header), c)) {
    if (c->cmsg_level != SOL_SOCKET) continue;
    if (c->cmsg_type == SCM_TIMESTAMPNS && c->cmsg_len >= CMSG_LEN(sizeof(timespec))) {
      timespec t{};
      std::memcpy(&t, CMSG_DATA(c), sizeof t);
      frame.stamp_ns = static_cast<std::int64_t>(t.tv_sec) * 1'000'000'000 + t.tv_nsec;
    } else if (c->cmsg_type == SO_RXQ_OVFL && c->cmsg_len >= CMSG_LEN(sizeof(std::uint32_t))) {
      std::uint32_t total = 0;
      std::memcpy(&total, CMSG_DATA(c), sizeof total);
      // A running total per socket: count the increase since the last message that carried it.
      if (have_overflow_count_) counters_.rx_overflow += static_cast<std::uint32_t>(total - last_overflow_count_);
      else counters_.rx_overflow += total;
      last_overflow_count_ = total;
      have_overflow_count_ = true;
    }
  }
}

TransportStatus SocketCanTransport::receive(std::span<CanFrame> frames, std::size_t& received) noexcept {
  received = 0;
  if (fd_ < 0) return TransportStatus::kNotOpen;
  while (received < frames.size()) {
    const std::size_t want = frames.size() - received < kBatch ? frames.size() - received : kBatch;
    for (std::size_t i = 0; i < want; ++i) {
      rx_iov_[i] = {&rx_frames_[i], sizeof(can_frame)};
      rx_headers_[i] = mmsghdr{};
      rx_headers_[i].msg_hdr.msg_iov = &rx_iov_[i];
      rx_headers_[i].msg_hdr.msg_iovlen = 1;
      rx_headers_[i].msg_hdr.msg_control = rx_control_[i].bytes.data();
      rx_headers_[i].msg_hdr.msg_controllen = kControlBytes;
    }
    const int n = ::recvmmsg(fd_, rx_headers_.data(), static_cast<unsigned>(want), MSG_DONTWAIT, nullptr);
    if (n < 0) {
      const int error = errno;
      if (error == EINTR) continue;
      if (error == EAGAIN || error == EWOULDBLOCK) return TransportStatus::kOk;  // drained
      errno_ = error;
      if (error == ENETDOWN) {
        ++counters_.network_down;
        return TransportStatus::kNetworkDown;
      }
      return TransportStatus::kSocketError;
    }
    for (int i = 0; i < n; ++i) {
      const mmsghdr& m = rx_headers_[static_cast<std::size_t>(i)];
      const can_frame& k = rx_frames_[static_cast<std::size_t>(i)];
      CanFrame f;
      read_control(m.msg_hdr, f);
      if (m.msg_len != sizeof(can_frame) || (m.msg_hdr.msg_flags & MSG_TRUNC) != 0 || k.can_dlc > kMaxDataLength) {
        ++counters_.rx_malformed;
        continue;
      }
      f.id = k.can_id;
      f.len = k.can_dlc;
      std::memcpy(f.data.data(), k.data, kMaxDataLength);
      frames[received++] = f;
      ++counters_.frames_received;
    }
    if (static_cast<std::size_t>(n) < want) break;  // the queue is empty: one drain per cycle
  }
  return TransportStatus::kOk;
}

}  // namespace concerto::socketcan
