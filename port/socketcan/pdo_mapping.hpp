// PDO mapping (CiA 301) of the CiA 402 process objects a joint drive exchanges each cycle:
// which objects, in which order, make up one RPDO (master -> drive) or TPDO (drive ->
// master), and the encoding of their values into the at most 8 bytes of the frame.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "socketcan/can_frame.hpp"

namespace concerto::socketcan {

struct PdoEntry {
  std::uint16_t index = 0;
  std::uint8_t sub = 0;
  std::uint8_t bits = 0;  // object length in bits
  // The value written to a mapping object's sub-index (0x1600.. / 0x1A00..).
  [[nodiscard]] constexpr std::uint32_t mapping_value() const noexcept {
    return (static_cast<std::uint32_t>(index) << 16) | (static_cast<std::uint32_t>(sub) << 8) | bits;
  }
  [[nodiscard]] static constexpr PdoEntry from_mapping_value(std::uint32_t v) noexcept {
    return {static_cast<std::uint16_t>(v >> 16), static_cast<std::uint8_t>((v >> 8) & 0xFF),
            static_cast<std::uint8_t>(v & 0xFF)};
  }
  friend constexpr bool operator==(const PdoEntry&, const PdoEntry&) = default;
};

// The CiA 402 objects this master maps (CANOPEN.md), with their sizes.
inline constexpr PdoEntry kControlword{0x6040, 0, 16};
inline constexpr PdoEntry kStatusword{0x6041, 0, 16};
inline constexpr PdoEntry kModesOfOperation{0x6060, 0, 8};
inline constexpr PdoEntry kModesOfOperationDisplay{0x6061, 0, 8};
inline constexpr PdoEntry kPositionActual{0x6064, 0, 32};  // i32, drive position counts
inline constexpr PdoEntry kVelocityActual{0x606C, 0, 32};  // i32, drive velocity units
inline constexpr PdoEntry kTorqueActual{0x6077, 0, 16};    // i16, per mille of rated torque
inline constexpr PdoEntry kTargetPosition{0x607A, 0, 32};
inline constexpr PdoEntry kTargetVelocity{0x60FF, 0, 32};
inline constexpr PdoEntry kTargetTorque{0x6071, 0, 16};

// The values behind those objects for one drive, in drive units.
struct DriveObjects {
  std::uint16_t controlword = 0;
  std::uint16_t statusword = 0;
  std::int8_t modes_of_operation = 0;
  std::int8_t modes_of_operation_display = 0;
  std::int32_t position_actual = 0;
  std::int32_t velocity_actual = 0;
  std::int16_t torque_actual = 0;
  std::int32_t target_position = 0;
  std::int32_t target_velocity = 0;
  std::int16_t target_torque = 0;
};

enum class PdoDirection : std::uint8_t { kReceive /* RPDO: master -> drive */, kTransmit /* TPDO */ };

// Whether this master (and the simulated drive) can place `e` in a PDO of that direction.
[[nodiscard]] constexpr bool is_mappable(const PdoEntry& e, PdoDirection d) noexcept {
  if (d == PdoDirection::kReceive)
    return e == kControlword || e == kModesOfOperation || e == kTargetPosition || e == kTargetVelocity ||
           e == kTargetTorque;
  return e == kStatusword || e == kModesOfOperationDisplay || e == kPositionActual || e == kVelocityActual ||
         e == kTorqueActual;
}

struct PdoMapping {
  static constexpr std::size_t kMaxEntries = 8;  // sub-indices 1..8 of a mapping object
  std::array<PdoEntry, kMaxEntries> entries{};
  std::uint8_t count = 0;

  [[nodiscard]] constexpr unsigned bits() const noexcept {
    unsigned b = 0;
    for (std::size_t i = 0; i < count && i < kMaxEntries; ++i) b += entries[i].bits;
    return b;
  }
  [[nodiscard]] constexpr unsigned bytes() const noexcept { return (bits() + 7) / 8; }
  [[nodiscard]] constexpr bool contains(const PdoEntry& e) const noexcept {
    for (std::size_t i = 0; i < count && i < kMaxEntries; ++i)
      if (entries[i] == e) return true;
    return false;
  }
  // Appends an entry; false when the mapping already has kMaxEntries.
  constexpr bool add(const PdoEntry& e) noexcept {
    if (count >= kMaxEntries) return false;
    entries[count++] = e;
    return true;
  }
  // Fits one frame: at most 8 entries, at most 64 bits, every entry whole bytes (this
  // master packs byte-aligned objects only) and mappable in the given direction.
  [[nodiscard]] constexpr bool is_valid(PdoDirection d) const noexcept {
    if (count > kMaxEntries || bits() > 64) return false;
    for (std::size_t i = 0; i < count; ++i)
      if (entries[i].bits % 8 != 0 || !is_mappable(entries[i], d)) return false;
    return true;
  }
};

namespace pdo_detail {
constexpr void put(CanFrame& f, unsigned& at, std::uint32_t v, unsigned bytes) noexcept {
  for (unsigned i = 0; i < bytes; ++i) f.data[at + i] = static_cast<std::uint8_t>(v >> (8 * i));
  at += bytes;
}
constexpr std::uint32_t get(const CanFrame& f, unsigned& at, unsigned bytes) noexcept {
  std::uint32_t v = 0;
  for (unsigned i = 0; i < bytes; ++i) v |= static_cast<std::uint32_t>(f.data[at + i]) << (8 * i);
  at += bytes;
  return v;
}
}  // namespace pdo_detail

// Encodes the mapped objects of `values` in order, little endian, into f (id left as is).
// The mapping must be valid (checked at configuration).
constexpr void encode_pdo(const PdoMapping& m, const DriveObjects& values, CanFrame& f) noexcept {
  unsigned at = 0;
  f.data = {};
  for (std::size_t i = 0; i < m.count; ++i) {
    const PdoEntry& e = m.entries[i];
    std::uint32_t v = 0;
    if (e == kControlword) v = values.controlword;
    else if (e == kStatusword) v = values.statusword;
    else if (e == kModesOfOperation) v = static_cast<std::uint8_t>(values.modes_of_operation);
    else if (e == kModesOfOperationDisplay) v = static_cast<std::uint8_t>(values.modes_of_operation_display);
    else if (e == kPositionActual) v = static_cast<std::uint32_t>(values.position_actual);
    else if (e == kVelocityActual) v = static_cast<std::uint32_t>(values.velocity_actual);
    else if (e == kTorqueActual) v = static_cast<std::uint16_t>(values.torque_actual);
    else if (e == kTargetPosition) v = static_cast<std::uint32_t>(values.target_position);
    else if (e == kTargetVelocity) v = static_cast<std::uint32_t>(values.target_velocity);
    else if (e == kTargetTorque) v = static_cast<std::uint16_t>(values.target_torque);
    pdo_detail::put(f, at, v, e.bits / 8u);
  }
  f.len = static_cast<std::uint8_t>(at);
}

// Decodes a PDO into the mapped fields of `values` (others untouched). False, and nothing
// changed, when the frame's length is not the mapping's: a PDO of the wrong DLC is ignored.
constexpr bool decode_pdo(const PdoMapping& m, const CanFrame& f, DriveObjects& values) noexcept {
  if (f.len != m.bytes()) return false;
  unsigned at = 0;
  for (std::size_t i = 0; i < m.count; ++i) {
    const PdoEntry& e = m.entries[i];
    const std::uint32_t v = pdo_detail::get(f, at, e.bits / 8u);
    if (e == kControlword) values.controlword = static_cast<std::uint16_t>(v);
    else if (e == kStatusword) values.statusword = static_cast<std::uint16_t>(v);
    else if (e == kModesOfOperation) values.modes_of_operation = static_cast<std::int8_t>(v);
    else if (e == kModesOfOperationDisplay) values.modes_of_operation_display = static_cast<std::int8_t>(v);
    else if (e == kPositionActual) values.position_actual = static_cast<std::int32_t>(v);
    else if (e == kVelocityActual) values.velocity_actual = static_cast<std::int32_t>(v);
    else if (e == kTorqueActual) values.torque_actual = static_cast<std::int16_t>(v);
    else if (e == kTargetPosition) values.target_position = static_cast<std::int32_t>(v);
    else if (e == kTargetVelocity) values.target_velocity = static_cast<std::int32_t>(v);
    else if (e == kTargetTorque) values.target_torque = static_cast<std::int16_t>(v);
  }
  return true;
}

}  // namespace concerto::socketcan
