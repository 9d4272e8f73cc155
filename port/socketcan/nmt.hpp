// CANopen network management (CiA 301): the master's NMT commands and the NMT states a node
// reports in its heartbeat (and boot-up) message.
#pragma once

#include <cstdint>

#include "socketcan/can_frame.hpp"
#include "socketcan/cob_id.hpp"

namespace concerto::socketcan {

enum class NmtCommand : std::uint8_t {
  kStart = 0x01,
  kStop = 0x02,
  kEnterPreOperational = 0x80,
  kResetNode = 0x81,           // application and communication objects back to defaults
  kResetCommunication = 0x82,  // communication objects (0x1000..0x1FFF) back to defaults
};

// The state byte of a heartbeat (COB-ID 0x700 + node, 1 byte).
enum class NmtState : std::uint8_t {
  kBootUp = 0x00,  // the one boot-up message after a reset
  kStopped = 0x04,
  kOperational = 0x05,
  kPreOperational = 0x7F,
};

[[nodiscard]] const char* to_string(NmtState state) noexcept;

[[nodiscard]] constexpr bool is_nmt_command(std::uint8_t c) noexcept {
  return c == 0x01 || c == 0x02 || c == 0x80 || c == 0x81 || c == 0x82;
}
[[nodiscard]] constexpr bool is_nmt_state(std::uint8_t s) noexcept {
  return s == 0x00 || s == 0x04 || s == 0x05 || s == 0x7F;
}

// NMT command frame: [command, node]; node 0 addresses every node.
[[nodiscard]] constexpr CanFrame nmt_frame(NmtCommand command, std::uint8_t node) noexcept {
  CanFrame f;
  f.id = kNmtId;
  f.len = 2;
  f.data[0] = static_cast<std::uint8_t>(command);
  f.data[1] = node;
  return f;
}

[[nodiscard]] constexpr CanFrame heartbeat_frame(std::uint8_t node, NmtState state) noexcept {
  CanFrame f;
  f.id = cob_id(FunctionCode::kHeartbeat, node);
  f.len = 1;
  f.data[0] = static_cast<std::uint8_t>(state);
  return f;
}

// SYNC without the optional counter byte.
[[nodiscard]] constexpr CanFrame sync_frame() noexcept {
  CanFrame f;
  f.id = kSyncId;
  f.len = 0;
  return f;
}

}  // namespace concerto::socketcan
