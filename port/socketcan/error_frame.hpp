// Error frames that the CAN controller's driver reports through SocketCAN (linux/can/error.h),
// decoded into what the CANopen master acts on: bus-off, error passive, controller problems.
#pragma once

#include <cstdint>

#include "socketcan/can_frame.hpp"

namespace concerto::socketcan {

// Error classes in the identifier of an error frame (with kErrorFlag set); the values of
// CAN_ERR_* in linux/can/error.h (the SocketCAN transport checks them with static_assert).
inline constexpr std::uint32_t kErrTxTimeout = 0x001u;
inline constexpr std::uint32_t kErrLostArbitration = 0x002u;
inline constexpr std::uint32_t kErrController = 0x004u;  // details in data[1]
inline constexpr std::uint32_t kErrProtocol = 0x008u;    // details in data[2..3]
inline constexpr std::uint32_t kErrTransceiver = 0x010u;
inline constexpr std::uint32_t kErrNoAck = 0x020u;
inline constexpr std::uint32_t kErrBusOff = 0x040u;
inline constexpr std::uint32_t kErrBusError = 0x080u;
inline constexpr std::uint32_t kErrRestarted = 0x100u;
inline constexpr std::uint32_t kErrCounters = 0x200u;  // tx / rx error counters in data[6] / data[7]
inline constexpr std::uint32_t kErrClassMask = 0x3FFu;

// Controller status bits in data[1] of a kErrController frame (CAN_ERR_CRTL_*).
inline constexpr std::uint8_t kCtrlRxOverflow = 0x01;
inline constexpr std::uint8_t kCtrlTxOverflow = 0x02;
inline constexpr std::uint8_t kCtrlRxWarning = 0x04;
inline constexpr std::uint8_t kCtrlTxWarning = 0x08;
inline constexpr std::uint8_t kCtrlRxPassive = 0x10;
inline constexpr std::uint8_t kCtrlTxPassive = 0x20;
inline constexpr std::uint8_t kCtrlActive = 0x40;  // back to error active

inline constexpr std::uint8_t kErrorFrameLength = 8;  // CAN_ERR_DLC

// The controller's fault confinement state, worst first is the larger value.
enum class BusState : std::uint8_t {
  kErrorActive,   // normal: error counters below 96
  kErrorWarning,  // a counter reached 96
  kErrorPassive,  // a counter reached 128: the node may no longer signal errors actively
  kBusOff,        // tx counter reached 256: the controller left the bus until restarted
};

[[nodiscard]] const char* to_string(BusState state) noexcept;

struct ErrorFrame {
  std::uint32_t classes = 0;  // kErr* bits
  bool bus_off = false;
  bool restarted = false;      // the controller came back from bus-off (restart-ms or netlink)
  bool error_passive = false;  // rx or tx passive
  bool error_warning = false;  // rx or tx warning
  bool back_to_active = false;
  bool rx_overflow = false;  // the controller's receive buffer overflowed: frames were lost
  bool tx_overflow = false;
  bool no_ack = false;  // nobody acknowledged our frame: no other node on the bus, or wiring
  bool tx_timeout = false;
  bool protocol_violation = false;
  std::uint8_t protocol_type = 0;      // data[2] (CAN_ERR_PROT_*), when protocol_violation
  std::uint8_t protocol_location = 0;  // data[3] (CAN_ERR_PROT_LOC_*)
  bool has_counters = false;
  std::uint8_t tx_error_count = 0;  // data[6], when has_counters
  std::uint8_t rx_error_count = 0;  // data[7]

  // The state this frame reports the controller in, given the state it was in before:
  // bus-off dominates; a restart or "back to active" clears it; otherwise the worse of the
  // old state and the reported level.
  [[nodiscard]] BusState next_state(BusState before) const noexcept;
};

enum class ErrorFrameStatus : std::uint8_t {
  kOk,
  kNotAnErrorFrame,  // kErrorFlag clear
  kBadLength,        // an error frame always carries 8 bytes
  kUnknownClass,     // class bits beyond those linux/can/error.h defines
};

// Decodes an error frame. Pure and allocation-free; on anything but kOk `out` is untouched.
[[nodiscard]] ErrorFrameStatus decode_error_frame(const CanFrame& frame, ErrorFrame& out) noexcept;

}  // namespace concerto::socketcan
