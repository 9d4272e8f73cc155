// One classic CAN frame as the protocol layer sees it, independent of the transport that
// carried it (a SocketCAN socket, a socketpair, the in-process test bus).
#pragma once

#include <array>
#include <cstdint>

namespace concerto::socketcan {

// Flag bits of CanFrame::id, with the values SocketCAN gives them in can_id (linux/can.h),
// so a frame converts to and from struct can_frame without translation.
inline constexpr std::uint32_t kExtendedFlag = 0x80000000u;  // 29-bit identifier
inline constexpr std::uint32_t kRemoteFlag = 0x40000000u;    // remote transmission request
inline constexpr std::uint32_t kErrorFlag = 0x20000000u;     // error frame from the controller
inline constexpr std::uint32_t kStandardIdMask = 0x000007FFu;
inline constexpr std::uint32_t kExtendedIdMask = 0x1FFFFFFFu;
inline constexpr std::uint8_t kMaxDataLength = 8;  // classic CAN: 0..8 data bytes

struct CanFrame {
  std::uint32_t id = 0;  // identifier in the low bits, flags above (kExtendedFlag, ...)
  std::uint8_t len = 0;  // data length in bytes, 0..8
  std::array<std::uint8_t, kMaxDataLength> data{};
  // Receive time in ns: the kernel's timestamp (CLOCK_REALTIME) when the transport was
  // asked for it, else the transport's own clock; 0 when nothing stamped it.
  std::int64_t stamp_ns = 0;
};

[[nodiscard]] constexpr bool is_error_frame(const CanFrame& f) noexcept { return (f.id & kErrorFlag) != 0; }
[[nodiscard]] constexpr bool is_extended(const CanFrame& f) noexcept { return (f.id & kExtendedFlag) != 0; }
[[nodiscard]] constexpr bool is_remote(const CanFrame& f) noexcept { return (f.id & kRemoteFlag) != 0; }
// A standard (11-bit) data frame: the only kind CANopen process and service data use. An
// identifier with bits above the 11 but no kExtendedFlag is not one (vcan delivers such a
// can_id as written; a controller would send only its low 11 bits), so it is not taken for
// the CANopen object its low bits name.
[[nodiscard]] constexpr bool is_standard_data(const CanFrame& f) noexcept {
  return (f.id & ~kStandardIdMask) == 0 && f.len <= kMaxDataLength;
}

}  // namespace concerto::socketcan
