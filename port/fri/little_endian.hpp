// Explicit little-endian loads and stores of the FRI datagrams' fields: assembled from
// bytes, so the code is right on any host byte order and never puns a struct onto a
// buffer (no alignment or aliasing assumptions). The caller checks the bounds.
#pragma once

#include <bit>
#include <cstdint>

namespace concerto::fri {

[[nodiscard]] constexpr std::uint16_t load_u16(const std::uint8_t* p) noexcept {
  return static_cast<std::uint16_t>(p[0] | (p[1] << 8));
}
[[nodiscard]] constexpr std::uint32_t load_u32(const std::uint8_t* p) noexcept {
  return static_cast<std::uint32_t>(p[0]) | (static_cast<std::uint32_t>(p[1]) << 8) |
         (static_cast<std::uint32_t>(p[2]) << 16) | (static_cast<std::uint32_t>(p[3]) << 24);
}
[[nodiscard]] constexpr std::int32_t load_i32(const std::uint8_t* p) noexcept {
  return std::bit_cast<std::int32_t>(load_u32(p));
}
[[nodiscard]] constexpr float load_f32(const std::uint8_t* p) noexcept { return std::bit_cast<float>(load_u32(p)); }

constexpr void store_u16(std::uint8_t* p, std::uint16_t v) noexcept {
  p[0] = static_cast<std::uint8_t>(v & 0xffu);
  p[1] = static_cast<std::uint8_t>(v >> 8);
}
constexpr void store_u32(std::uint8_t* p, std::uint32_t v) noexcept {
  for (int i = 0; i < 4; ++i) p[i] = static_cast<std::uint8_t>((v >> (8 * i)) & 0xffu);
}
constexpr void store_i32(std::uint8_t* p, std::int32_t v) noexcept { store_u32(p, std::bit_cast<std::uint32_t>(v)); }
constexpr void store_f32(std::uint8_t* p, float v) noexcept { store_u32(p, std::bit_cast<std::uint32_t>(v)); }

}  // namespace concerto::fri
