#include "socketcan/frame_transport.hpp"

namespace concerto::socketcan {

const char* to_string(TransportStatus status) noexcept {
  switch (status) {
    case TransportStatus::kOk: return "ok";
    case TransportStatus::kNotOpen: return "transport not open";
    case TransportStatus::kBadConfig: return "bad transport configuration (interface name empty or too long, node id out of 1..127, too many filters)";
    case TransportStatus::kNoCanSupport: return "the kernel has no CAN support (socket(PF_CAN) failed; load can and can-raw)";
    case TransportStatus::kNoSuchInterface: return "no such CAN interface";
    case TransportStatus::kTxQueueFull: return "transmit queue full (ENOBUFS/EAGAIN): frames dropped";
    case TransportStatus::kNetworkDown: return "CAN interface down (ENETDOWN): frames dropped";
    case TransportStatus::kBadFrame: return "frame with more than 8 data bytes: dropped";
    case TransportStatus::kSocketError: return "socket error";
  }
  return "unknown";
}

}  // namespace concerto::socketcan
