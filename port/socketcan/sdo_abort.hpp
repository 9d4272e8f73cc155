// SDO abort codes (CiA 301): the u32 a server (or the client, on a timeout) sends in bytes
// 4-7 of an abort frame, with a description for the master's configuration errors.
#pragma once

#include <cstdint>

namespace concerto::socketcan {

inline constexpr std::uint32_t kAbortToggleBit = 0x05030000;
inline constexpr std::uint32_t kAbortTimeout = 0x05040000;
inline constexpr std::uint32_t kAbortCommandSpecifier = 0x05040001;
inline constexpr std::uint32_t kAbortUnsupportedAccess = 0x06010000;
inline constexpr std::uint32_t kAbortWriteOnly = 0x06010001;
inline constexpr std::uint32_t kAbortReadOnly = 0x06010002;
inline constexpr std::uint32_t kAbortNoObject = 0x06020000;
inline constexpr std::uint32_t kAbortNotMappable = 0x06040041;
inline constexpr std::uint32_t kAbortPdoTooLong = 0x06040042;
inline constexpr std::uint32_t kAbortLengthMismatch = 0x06070010;
inline constexpr std::uint32_t kAbortNoSubIndex = 0x06090011;
inline constexpr std::uint32_t kAbortValueRange = 0x06090030;
inline constexpr std::uint32_t kAbortGeneral = 0x08000000;
inline constexpr std::uint32_t kAbortDeviceState = 0x08000022;

[[nodiscard]] constexpr const char* describe_sdo_abort(std::uint32_t code) noexcept {
  switch (code) {
    case kAbortToggleBit: return "toggle bit not alternated";
    case kAbortTimeout: return "SDO protocol timed out";
    case kAbortCommandSpecifier: return "command specifier not valid or unknown";
    case kAbortUnsupportedAccess: return "unsupported access to an object";
    case kAbortWriteOnly: return "attempt to read a write-only object";
    case kAbortReadOnly: return "attempt to write a read-only object";
    case kAbortNoObject: return "object does not exist in the object dictionary";
    case kAbortNotMappable: return "object cannot be mapped to the PDO";
    case kAbortPdoTooLong: return "the number and length of the mapped objects exceed the PDO length";
    case kAbortLengthMismatch: return "data type does not match, length of service parameter does not match";
    case kAbortNoSubIndex: return "sub-index does not exist";
    case kAbortValueRange: return "invalid value for parameter";
    case kAbortGeneral: return "general error";
    case kAbortDeviceState: return "data cannot be transferred or stored because of the present device state";
    default: return "unknown abort code";
  }
}

}  // namespace concerto::socketcan
