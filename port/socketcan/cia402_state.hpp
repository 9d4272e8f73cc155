// The CiA 402 drive state machine's states, decoded from the statusword (0x6041), and the
// controlword (0x6040) commands that move between them (CANOPEN.md).
#pragma once

#include <cstdint>

namespace concerto::socketcan {

enum class Cia402State : std::uint8_t {
  kNotReadyToSwitchOn,
  kSwitchOnDisabled,
  kReadyToSwitchOn,
  kSwitchedOn,
  kOperationEnabled,
  kQuickStopActive,
  kFaultReactionActive,
  kFault,
  kUnknown,  // a statusword that matches no state: an error
};

[[nodiscard]] constexpr const char* to_string(Cia402State s) noexcept {
  switch (s) {
    case Cia402State::kNotReadyToSwitchOn: return "not ready to switch on";
    case Cia402State::kSwitchOnDisabled: return "switch on disabled";
    case Cia402State::kReadyToSwitchOn: return "ready to switch on";
    case Cia402State::kSwitchedOn: return "switched on";
    case Cia402State::kOperationEnabled: return "operation enabled";
    case Cia402State::kQuickStopActive: return "quick stop active";
    case Cia402State::kFaultReactionActive: return "fault reaction active";
    case Cia402State::kFault: return "fault";
    case Cia402State::kUnknown: return "unknown statusword";
  }
  return "unknown";
}

// Statusword (mask, value) pairs; the masks cover bits 0-3, 5 (quick stop) and 6 (switch on disabled).
[[nodiscard]] constexpr Cia402State decode_statusword(std::uint16_t sw) noexcept {
  if ((sw & 0x4F) == 0x00) return Cia402State::kNotReadyToSwitchOn;
  if ((sw & 0x4F) == 0x40) return Cia402State::kSwitchOnDisabled;
  if ((sw & 0x6F) == 0x21) return Cia402State::kReadyToSwitchOn;
  if ((sw & 0x6F) == 0x23) return Cia402State::kSwitchedOn;
  if ((sw & 0x6F) == 0x27) return Cia402State::kOperationEnabled;
  if ((sw & 0x6F) == 0x07) return Cia402State::kQuickStopActive;
  if ((sw & 0x4F) == 0x0F) return Cia402State::kFaultReactionActive;
  if ((sw & 0x4F) == 0x08) return Cia402State::kFault;
  return Cia402State::kUnknown;
}

// The statusword state bits a drive reports in each state (the values of the pairs above).
[[nodiscard]] constexpr std::uint16_t statusword_bits(Cia402State s) noexcept {
  switch (s) {
    case Cia402State::kNotReadyToSwitchOn: return 0x00;
    case Cia402State::kSwitchOnDisabled: return 0x40;
    case Cia402State::kReadyToSwitchOn: return 0x21;
    case Cia402State::kSwitchedOn: return 0x23;
    case Cia402State::kOperationEnabled: return 0x27;
    case Cia402State::kQuickStopActive: return 0x07;
    case Cia402State::kFaultReactionActive: return 0x0F;
    case Cia402State::kFault: return 0x08;
    case Cia402State::kUnknown: return 0x4F;
  }
  return 0x4F;
}

// Controlword commands (bits 0 switch on, 1 enable voltage, 2 quick stop (active low),
// 3 enable operation, 7 fault reset on its rising edge).
inline constexpr std::uint16_t kCwShutdown = 0x06;
inline constexpr std::uint16_t kCwSwitchOn = 0x07;
inline constexpr std::uint16_t kCwEnableOperation = 0x0F;
inline constexpr std::uint16_t kCwDisableVoltage = 0x00;
inline constexpr std::uint16_t kCwQuickStop = 0x02;
inline constexpr std::uint16_t kCwDisableOperation = 0x07;
inline constexpr std::uint16_t kCwFaultReset = 0x80;

// The commands as a drive recognizes them (masks over bits 0-3 and 7).
[[nodiscard]] constexpr bool is_shutdown(std::uint16_t cw) noexcept { return (cw & 0x87) == 0x06; }
[[nodiscard]] constexpr bool is_switch_on(std::uint16_t cw) noexcept { return (cw & 0x8F) == 0x07; }  // also disable operation
[[nodiscard]] constexpr bool is_enable_operation(std::uint16_t cw) noexcept { return (cw & 0x8F) == 0x0F; }
[[nodiscard]] constexpr bool is_disable_voltage(std::uint16_t cw) noexcept { return (cw & 0x82) == 0x00; }
[[nodiscard]] constexpr bool is_quick_stop(std::uint16_t cw) noexcept { return (cw & 0x86) == 0x02; }

// Modes of operation (0x6060 / 0x6061).
enum class OperationMode : std::int8_t {
  kCyclicPosition = 8,
  kCyclicVelocity = 9,
  kCyclicTorque = 10,
};

}  // namespace concerto::socketcan
