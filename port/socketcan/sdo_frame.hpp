// The 8-byte CANopen SDO frame (CiA 301) for expedited transfers: command specifier, object
// index and sub-index, up to 4 data bytes (or an abort code), both directions.
#pragma once

#include <cstdint>

#include "socketcan/can_frame.hpp"
#include "socketcan/cob_id.hpp"

namespace concerto::socketcan {

// Command specifiers (byte 0).
inline constexpr std::uint8_t kSdoDownload4 = 0x23;  // expedited write, 4 bytes; 0x27: 3, 0x2B: 2, 0x2F: 1
inline constexpr std::uint8_t kSdoDownloadConfirm = 0x60;
inline constexpr std::uint8_t kSdoUploadRequest = 0x40;
inline constexpr std::uint8_t kSdoUpload4 = 0x43;  // expedited read reply, 4 bytes; 0x47: 3, 0x4B: 2, 0x4F: 1
inline constexpr std::uint8_t kSdoAbort = 0x80;

// Expedited command byte for a transfer of `bytes` (1..4): n = 4 - bytes unused bytes in bits 2-3.
[[nodiscard]] constexpr std::uint8_t sdo_download_command(unsigned bytes) noexcept {
  return static_cast<std::uint8_t>(kSdoDownload4 | ((4u - bytes) << 2));
}
[[nodiscard]] constexpr std::uint8_t sdo_upload_command(unsigned bytes) noexcept {
  return static_cast<std::uint8_t>(kSdoUpload4 | ((4u - bytes) << 2));
}

struct SdoFrame {
  std::uint8_t command = 0;
  std::uint16_t index = 0;
  std::uint8_t sub = 0;
  std::uint32_t data = 0;  // bytes 4-7, little endian: the value, or the abort code

  [[nodiscard]] constexpr CanFrame to_frame(std::uint32_t id) const noexcept {
    CanFrame f;
    f.id = id;
    f.len = 8;
    f.data[0] = command;
    f.data[1] = static_cast<std::uint8_t>(index & 0xFF);
    f.data[2] = static_cast<std::uint8_t>(index >> 8);
    f.data[3] = sub;
    for (unsigned i = 0; i < 4; ++i) f.data[4 + i] = static_cast<std::uint8_t>(data >> (8 * i));
    return f;
  }
};

// Every SDO frame has 8 bytes; a shorter one is malformed.
[[nodiscard]] constexpr bool decode_sdo(const CanFrame& f, SdoFrame& out) noexcept {
  if (f.len != 8) return false;
  out.command = f.data[0];
  out.index = static_cast<std::uint16_t>(f.data[1] | (f.data[2] << 8));
  out.sub = f.data[3];
  out.data = static_cast<std::uint32_t>(f.data[4]) | (static_cast<std::uint32_t>(f.data[5]) << 8) |
             (static_cast<std::uint32_t>(f.data[6]) << 16) | (static_cast<std::uint32_t>(f.data[7]) << 24);
  return true;
}

}  // namespace concerto::socketcan
