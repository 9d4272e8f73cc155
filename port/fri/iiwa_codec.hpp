// The Sunrise FRI (LBR iiwa) codec: protobuf by hand over protobuf_wire.hpp, no code
// generator, no heap, no exceptions. The encoder writes what KUKA's client SDK writes
// (fields in number order, JointValues unpacked, CartesianVector.element and
// Transformation.matrix packed, set optional fields even when 0), so a decoded golden
// message re-encodes byte for byte. The decoder takes what any protobuf encoder may send
// (packed or unpacked repeated numbers, unknown fields of every wire type, fields in any
// order) and rejects, with a reason, anything that does not fit the structs.
#pragma once

#include <cstddef>
#include <cstdint>

#include "fri/iiwa_messages.hpp"

namespace concerto::fri {

enum class DecodeStatus : std::uint8_t {
  kOk,
  kTruncated,             // the datagram or a sub-message ends inside a value
  kOversized,             // more than kMaxDatagramSize bytes
  kWrongMessageId,        // header.messageIdentifier is not the expected message's id
  kWrongJointCount,       // a JointValues or numberOfJoints that is not kIiwaJointCount
  kMalformedVarint,       // a varint longer than 10 bytes or wider than 64 bits
  kOverlongLength,        // a length prefix running past the end of its enclosing range
  kMissingRequiredField,  // a proto2 required field absent (header, sessionState, name...)
  kTooManyElements,       // a repeated field or a string past its capacity in the structs
  kBadWireType,           // a known field with the wrong wire type, or an invalid tag
};

[[nodiscard]] const char* to_string(DecodeStatus status) noexcept;

enum class EncodeStatus : std::uint8_t {
  kOk,
  kBufferTooSmall,   // the caller's buffer ran out; nothing was written past its end
  kOversized,        // the message would exceed kMaxDatagramSize bytes
  kTooManyElements,  // a count or a name length in the struct past its capacity
};

[[nodiscard]] const char* to_string(EncodeStatus status) noexcept;

struct EncodeResult {
  EncodeStatus status = EncodeStatus::kOk;
  std::size_t size = 0;  // bytes written; meaningful only when status is kOk

  [[nodiscard]] constexpr bool ok() const noexcept { return status == EncodeStatus::kOk; }
};

// Each decoder resets `message` first, so nothing of an earlier datagram survives. On a
// failure the contents of `message` are unspecified.
[[nodiscard]] DecodeStatus decode_monitoring(const std::uint8_t* data, std::size_t size,
                                             MonitoringMessage& message) noexcept;
[[nodiscard]] DecodeStatus decode_command(const std::uint8_t* data, std::size_t size,
                                          CommandMessage& message) noexcept;

// Writes the header's message_identifier as given: callers set kCommandMessageId or
// kMonitoringMessageId. On a failure the buffer holds a partial message.
[[nodiscard]] EncodeResult encode_command(const CommandMessage& message, std::uint8_t* out,
                                          std::size_t capacity) noexcept;
[[nodiscard]] EncodeResult encode_monitoring(const MonitoringMessage& message, std::uint8_t* out,
                                             std::size_t capacity) noexcept;

}  // namespace concerto::fri
