// CANopen CiA 301 communication-object identifiers (COB-IDs) of the predefined connection
// set: function code in the top 4 of the 11 bits, node id (1..127) in the low 7.
#pragma once

#include <cstdint>

namespace concerto::socketcan {

inline constexpr std::uint32_t kNmtId = 0x000;
inline constexpr std::uint32_t kSyncId = 0x080;
inline constexpr std::uint32_t kNodeIdMask = 0x07F;
inline constexpr std::uint32_t kFunctionMask = 0x780;
inline constexpr std::uint8_t kMinNodeId = 1;
inline constexpr std::uint8_t kMaxNodeId = 127;

// Function codes (the COB-ID with the node id bits clear).
enum class FunctionCode : std::uint16_t {
  kNmtOrSync = 0x000,  // node 0 only: NMT is 0x000, SYNC 0x080 shares EMCY's code with node 0
  kEmergency = 0x080,
  kTpdo1 = 0x180,  // drive -> master
  kRpdo1 = 0x200,  // master -> drive
  kTpdo2 = 0x280,
  kRpdo2 = 0x300,
  kTpdo3 = 0x380,
  kRpdo3 = 0x400,
  kTpdo4 = 0x480,
  kRpdo4 = 0x500,
  kSdoResponse = 0x580,  // server (drive) -> client (master)
  kSdoRequest = 0x600,   // client -> server
  kHeartbeat = 0x700,
};

[[nodiscard]] constexpr bool is_node_id(unsigned node) noexcept { return node >= kMinNodeId && node <= kMaxNodeId; }
[[nodiscard]] constexpr std::uint32_t cob_id(FunctionCode f, std::uint8_t node) noexcept {
  return static_cast<std::uint32_t>(f) + node;
}
// PDO number 1..4 to its COB-ID: TPDOn at 0x180 + 0x100 (n - 1), RPDOn at 0x200 + 0x100 (n - 1).
[[nodiscard]] constexpr std::uint32_t tpdo_id(unsigned pdo, std::uint8_t node) noexcept {
  return 0x180u + 0x100u * (pdo - 1) + node;
}
[[nodiscard]] constexpr std::uint32_t rpdo_id(unsigned pdo, std::uint8_t node) noexcept {
  return 0x200u + 0x100u * (pdo - 1) + node;
}
[[nodiscard]] constexpr std::uint8_t node_of(std::uint32_t id) noexcept { return static_cast<std::uint8_t>(id & kNodeIdMask); }
[[nodiscard]] constexpr std::uint32_t function_of(std::uint32_t id) noexcept { return id & kFunctionMask; }

}  // namespace concerto::socketcan
