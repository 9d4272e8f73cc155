// CANopen emergency messages (EMCY, COB-ID 0x080 + node): a drive's report of an error it
// entered (or, with error code 0x0000, left), decoded for the master's EMCY consumer.
#pragma once

#include <array>
#include <cstdint>

#include "socketcan/can_frame.hpp"
#include "socketcan/cob_id.hpp"

namespace concerto::socketcan {

struct Emergency {
  std::uint16_t error_code = 0;     // CiA 301 / 402 error code; 0x0000: error reset, no error
  std::uint8_t error_register = 0;  // object 0x1001 at the time of the error
  std::array<std::uint8_t, 5> manufacturer{};
  std::int64_t stamp_ns = 0;
};

// 8 bytes: u16 error code (little endian), u8 error register, 5 manufacturer bytes.
[[nodiscard]] constexpr bool decode_emergency(const CanFrame& f, Emergency& out) noexcept {
  if (f.len != 8) return false;
  out.error_code = static_cast<std::uint16_t>(f.data[0] | (f.data[1] << 8));
  out.error_register = f.data[2];
  for (int i = 0; i < 5; ++i) out.manufacturer[static_cast<std::size_t>(i)] = f.data[static_cast<std::size_t>(3 + i)];
  out.stamp_ns = f.stamp_ns;
  return true;
}

[[nodiscard]] constexpr CanFrame emergency_frame(std::uint8_t node, std::uint16_t code, std::uint8_t error_register) noexcept {
  CanFrame f;
  f.id = cob_id(FunctionCode::kEmergency, node);
  f.len = 8;
  f.data[0] = static_cast<std::uint8_t>(code & 0xFF);
  f.data[1] = static_cast<std::uint8_t>(code >> 8);
  f.data[2] = error_register;
  return f;
}

}  // namespace concerto::socketcan
