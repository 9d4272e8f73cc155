#include "socketcan/error_frame.hpp"

namespace concerto::socketcan {

const char* to_string(BusState state) noexcept {
  switch (state) {
    case BusState::kErrorActive: return "error active";
    case BusState::kErrorWarning: return "error warning";
    case BusState::kErrorPassive: return "error passive";
    case BusState::kBusOff: return "bus-off";
  }
  return "unknown";
}

BusState ErrorFrame::next_state(BusState before) const noexcept {
  if (bus_off) return BusState::kBusOff;
  if (restarted || back_to_active) return error_passive ? BusState::kErrorPassive
                                          : error_warning ? BusState::kErrorWarning
                                                          : BusState::kErrorActive;
  BusState reported = BusState::kErrorActive;
  if (error_warning) reported = BusState::kErrorWarning;
  if (error_passive) reported = BusState::kErrorPassive;
  return reported > before ? reported : before;
}

ErrorFrameStatus decode_error_frame(const CanFrame& frame, ErrorFrame& out) noexcept {
  if (!is_error_frame(frame)) return ErrorFrameStatus::kNotAnErrorFrame;
  if (frame.len != kErrorFrameLength) return ErrorFrameStatus::kBadLength;
  const std::uint32_t classes = frame.id & ~(kErrorFlag | kExtendedFlag | kRemoteFlag);
  if ((classes & ~kErrClassMask) != 0) return ErrorFrameStatus::kUnknownClass;
  ErrorFrame e;
  e.classes = classes;
  e.bus_off = (classes & kErrBusOff) != 0;
  e.restarted = (classes & kErrRestarted) != 0;
  e.no_ack = (classes & kErrNoAck) != 0;
  e.tx_timeout = (classes & kErrTxTimeout) != 0;
  if ((classes & kErrController) != 0) {
    const std::uint8_t c = frame.data[1];
    e.rx_overflow = (c & kCtrlRxOverflow) != 0;
    e.tx_overflow = (c & kCtrlTxOverflow) != 0;
    e.error_warning = (c & (kCtrlRxWarning | kCtrlTxWarning)) != 0;
    e.error_passive = (c & (kCtrlRxPassive | kCtrlTxPassive)) != 0;
    e.back_to_active = (c & kCtrlActive) != 0;
  }
  if ((classes & kErrProtocol) != 0) {
    e.protocol_violation = true;
    e.protocol_type = frame.data[2];
    e.protocol_location = frame.data[3];
  }
  if ((classes & kErrCounters) != 0) {
    e.has_counters = true;
    e.tx_error_count = frame.data[6];
    e.rx_error_count = frame.data[7];
  }
  out = e;
  return ErrorFrameStatus::kOk;
}

}  // namespace concerto::socketcan
