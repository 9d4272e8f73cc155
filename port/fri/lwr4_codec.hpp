// Encoder and decoder of the FRI 1.0 datagrams (KRC, LWR4): explicit little-endian fields
// at the documented offsets, exact sizes and ids checked. Allocation-free, noexcept.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include <Eigen/Core>

#include "fri/lwr4_messages.hpp"

namespace concerto::fri::lwr4 {

enum class CodecStatus : std::uint8_t {
  kOk,
  kWrongSize,        // not exactly kMeasurementSize / kCommandSize bytes
  kWrongDatagramId,  // the header's id is not the one of this datagram
  kWrongPacketSize,  // the header's packetSize disagrees with the datagram's size
  kBadEnumValue,     // state, quality or control strategy outside its values
  kBufferTooSmall,   // the encoder's output buffer cannot hold the datagram
};

[[nodiscard]] const char* to_string(CodecStatus status) noexcept;

// Decoding fills every field of `out` (nothing of a previous datagram survives) or, on a
// failure, leaves it unspecified. Non-finite numbers are decoded as they are; the session
// checks the values it uses.
[[nodiscard]] CodecStatus decode_measurement(const std::uint8_t* data, std::size_t size, Measurement& out) noexcept;
[[nodiscard]] CodecStatus decode_command(const std::uint8_t* data, std::size_t size, Command& out) noexcept;

// Encoding writes exactly kMeasurementSize / kCommandSize bytes; packetSize and datagramId
// are the datagram's own, whatever the header holds.
[[nodiscard]] CodecStatus encode_measurement(const Measurement& in, std::uint8_t* out, std::size_t capacity) noexcept;
[[nodiscard]] CodecStatus encode_command(const Command& in, std::uint8_t* out, std::size_t capacity) noexcept;

// The KRC's wrench and Jacobian in concerto's order: the wrench as Fx Fy Fz Tx Ty Tz (the
// wire has Fx Fy Fz Tz Ty Tx), the Jacobian rows as X Y Z RX RY RZ (the wire has
// X Y Z RZ RY RX).
[[nodiscard]] Eigen::Matrix<double, 6, 1> tcp_wrench_in_xyz_order(const std::array<float, 6>& wire) noexcept;
[[nodiscard]] std::array<float, 6> tcp_wrench_to_wire_order(const Eigen::Matrix<double, 6, 1>& fx_fy_fz_tx_ty_tz) noexcept;
[[nodiscard]] Eigen::Matrix<double, 6, kJoints> jacobian_in_xyz_order(const std::array<float, 42>& wire) noexcept;

}  // namespace concerto::fri::lwr4
