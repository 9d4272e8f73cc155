#include "fri/iiwa_codec.hpp"

#include <array>
#include <cstddef>
#include <cstdint>

#include "fri/protobuf_wire.hpp"

namespace concerto::fri {
namespace {

constexpr DecodeStatus from_wire(WireStatus status) noexcept {
  switch (status) {
    case WireStatus::kOk: return DecodeStatus::kOk;
    case WireStatus::kTruncated: return DecodeStatus::kTruncated;
    case WireStatus::kMalformedVarint: return DecodeStatus::kMalformedVarint;
    case WireStatus::kOverlongLength: return DecodeStatus::kOverlongLength;
    case WireStatus::kBadWireType: return DecodeStatus::kBadWireType;
    case WireStatus::kNestingTooDeep: return DecodeStatus::kTooManyElements;
  }
  return DecodeStatus::kBadWireType;
}

// ---- Decoding: one field's value, its wire type checked --------------------------------

constexpr DecodeStatus expect_wire_type(WireTag tag, WireType expected) noexcept {
  return tag.wire_type == expected ? DecodeStatus::kOk : DecodeStatus::kBadWireType;
}

DecodeStatus read_varint_field(WireReader& reader, WireTag tag, std::uint64_t& value) noexcept {
  if (const DecodeStatus status = expect_wire_type(tag, WireType::kVarint); status != DecodeStatus::kOk) return status;
  return from_wire(reader.read_varint(value));
}

// uint32, int32 and enum fields keep the low 32 bits of the varint, as protobuf parsers
// do (a negative int32 arrives sign-extended to 64 bits).
DecodeStatus read_uint32(WireReader& reader, WireTag tag, std::uint32_t& value) noexcept {
  std::uint64_t wide = 0;
  const DecodeStatus status = read_varint_field(reader, tag, wide);
  value = static_cast<std::uint32_t>(wide);
  return status;
}

DecodeStatus read_int32(WireReader& reader, WireTag tag, std::int32_t& value) noexcept {
  std::uint32_t low_bits = 0;
  const DecodeStatus status = read_uint32(reader, tag, low_bits);
  value = static_cast<std::int32_t>(low_bits);
  return status;
}

template <typename Enum>
DecodeStatus read_enum(WireReader& reader, WireTag tag, Enum& value) noexcept {
  std::int32_t raw = 0;
  const DecodeStatus status = read_int32(reader, tag, raw);
  value = static_cast<Enum>(raw);
  return status;
}

DecodeStatus read_double(WireReader& reader, WireTag tag, double& value) noexcept {
  if (const DecodeStatus status = expect_wire_type(tag, WireType::kFixed64); status != DecodeStatus::kOk) return status;
  return from_wire(reader.read_double(value));
}

DecodeStatus read_contents(WireReader& reader, WireTag tag, WireReader& contents) noexcept {
  if (const DecodeStatus status = expect_wire_type(tag, WireType::kLengthDelimited); status != DecodeStatus::kOk) {
    return status;
  }
  return from_wire(reader.read_length_delimited(contents));
}

DecodeStatus read_name(WireReader& reader, WireTag tag, BoundedName& name) noexcept {
  WireReader contents;
  if (const DecodeStatus status = read_contents(reader, tag, contents); status != DecodeStatus::kOk) return status;
  if (contents.remaining() > kMaxNameLength) return DecodeStatus::kTooManyElements;
  name.length = 0;
  std::uint8_t byte = 0;
  while (contents.read_byte(byte) == WireStatus::kOk) name.chars[name.length++] = static_cast<char>(byte);
  return DecodeStatus::kOk;
}

// A repeated double, packed (one length-delimited run of 8-byte values) or unpacked
// (one fixed64 per value): protobuf lets any encoder choose, so both are accepted and
// appended after the `count` values already read.
DecodeStatus read_repeated_double(WireReader& reader, WireTag tag, double* values, std::size_t capacity,
                                  std::size_t& count, DecodeStatus too_many) noexcept {
  if (tag.wire_type == WireType::kFixed64) {
    if (count == capacity) return too_many;
    return from_wire(reader.read_double(values[count++]));
  }
  WireReader packed;
  if (const DecodeStatus status = read_contents(reader, tag, packed); status != DecodeStatus::kOk) return status;
  while (!packed.at_end()) {
    if (count == capacity) return too_many;
    // A run whose length is no multiple of 8 ends inside its last value.
    if (const WireStatus status = packed.read_double(values[count++]); status != WireStatus::kOk) {
      return from_wire(status);
    }
  }
  return DecodeStatus::kOk;
}

// A repeated enum, packed (a run of varints) or unpacked (one varint per value).
template <typename Enum, std::size_t Capacity>
DecodeStatus read_repeated_enum(WireReader& reader, WireTag tag, std::array<Enum, Capacity>& values,
                                std::size_t& count) noexcept {
  if (tag.wire_type == WireType::kVarint) {
    if (count == Capacity) return DecodeStatus::kTooManyElements;
    return read_enum(reader, tag, values[count++]);
  }
  WireReader packed;
  if (const DecodeStatus status = read_contents(reader, tag, packed); status != DecodeStatus::kOk) return status;
  const WireTag element_tag{tag.field_number, WireType::kVarint};
  while (!packed.at_end()) {
    if (count == Capacity) return DecodeStatus::kTooManyElements;
    if (const DecodeStatus status = read_enum(packed, element_tag, values[count++]); status != DecodeStatus::kOk) {
      return status;
    }
  }
  return DecodeStatus::kOk;
}

DecodeStatus skip_field(WireReader& reader, WireTag tag) noexcept { return from_wire(reader.skip_value(tag)); }

// Calls `decode_field(reader, tag)` for every field of a message's contents, in wire order.
template <typename DecodeField>
DecodeStatus for_each_field(WireReader reader, const DecodeField& decode_field) noexcept {
  while (!reader.at_end()) {
    WireTag tag;
    if (const WireStatus status = reader.read_tag(tag); status != WireStatus::kOk) return from_wire(status);
    if (const DecodeStatus status = decode_field(reader, tag); status != DecodeStatus::kOk) return status;
  }
  return DecodeStatus::kOk;
}

// ---- Decoding: the messages -------------------------------------------------------------
// A singular sub-message met twice is merged into the same struct, as protobuf does.
// Required fields are checked per occurrence: the SDK writes each sub-message once.

// Exactly one value per joint, in each occurrence; a later occurrence replaces it.
DecodeStatus decode_contents(WireReader contents, JointValues& values) noexcept {
  std::size_t count = 0;
  const DecodeStatus status = for_each_field(contents, [&](WireReader& reader, WireTag tag) noexcept {
    if (tag.field_number != 1) return skip_field(reader, tag);
    return read_repeated_double(reader, tag, values.data(), values.size(), count, DecodeStatus::kWrongJointCount);
  });
  if (status != DecodeStatus::kOk) return status;
  return count == kIiwaJointCount ? DecodeStatus::kOk : DecodeStatus::kWrongJointCount;
}

DecodeStatus decode_contents(WireReader contents, TimeStamp& stamp) noexcept {
  bool has_sec = false;
  bool has_nanosec = false;
  const DecodeStatus status = for_each_field(contents, [&](WireReader& reader, WireTag tag) noexcept {
    switch (tag.field_number) {
      case 1: has_sec = true; return read_uint32(reader, tag, stamp.sec);
      case 2: has_nanosec = true; return read_uint32(reader, tag, stamp.nanosec);
      default: return skip_field(reader, tag);
    }
  });
  if (status != DecodeStatus::kOk) return status;
  return has_sec && has_nanosec ? DecodeStatus::kOk : DecodeStatus::kMissingRequiredField;
}

DecodeStatus decode_contents(WireReader contents, CartesianVector& vector) noexcept {
  return for_each_field(contents, [&](WireReader& reader, WireTag tag) noexcept {
    if (tag.field_number != 1) return skip_field(reader, tag);
    return read_repeated_double(reader, tag, vector.element.data(), vector.element.size(), vector.element_count,
                                DecodeStatus::kTooManyElements);
  });
}

// Declared up front: read_message below finds them by ordinary lookup, not by ADL.
DecodeStatus decode_contents(WireReader contents, Transformation& transformation) noexcept;
DecodeStatus decode_contents(WireReader contents, FriIOValue& io) noexcept;
DecodeStatus decode_contents(WireReader contents, MessageHeader& header) noexcept;
DecodeStatus decode_contents(WireReader contents, ConnectionInfo& info) noexcept;
DecodeStatus decode_contents(WireReader contents, RobotInfo& info) noexcept;
DecodeStatus decode_contents(WireReader contents, MessageMonitorData& data) noexcept;
DecodeStatus decode_contents(WireReader contents, MessageIpoData& data) noexcept;
DecodeStatus decode_contents(WireReader contents, MessageCommandData& data) noexcept;
DecodeStatus decode_contents(WireReader contents, Checksum& checksum) noexcept;
DecodeStatus decode_contents(WireReader contents, MessageEndOf& end) noexcept;

// A sub-message field: its length-delimited contents decoded into `value`.
template <typename Value>
DecodeStatus read_message(WireReader& reader, WireTag tag, Value& value) noexcept {
  WireReader contents;
  if (const DecodeStatus status = read_contents(reader, tag, contents); status != DecodeStatus::kOk) return status;
  return decode_contents(contents, value);
}

DecodeStatus decode_contents(WireReader contents, Transformation& transformation) noexcept {
  bool has_name = false;
  const DecodeStatus status = for_each_field(contents, [&](WireReader& reader, WireTag tag) noexcept {
    switch (tag.field_number) {
      case 1: has_name = true; return read_name(reader, tag, transformation.name);
      case 2:
        return read_repeated_double(reader, tag, transformation.matrix.data(), transformation.matrix.size(),
                                    transformation.matrix_count, DecodeStatus::kTooManyElements);
      case 3: transformation.has_timestamp = true; return read_message(reader, tag, transformation.timestamp);
      default: return skip_field(reader, tag);
    }
  });
  if (status != DecodeStatus::kOk) return status;
  return has_name ? DecodeStatus::kOk : DecodeStatus::kMissingRequiredField;
}

DecodeStatus decode_contents(WireReader contents, FriIOValue& io) noexcept {
  bool has_name = false;
  bool has_type = false;
  bool has_direction = false;
  const DecodeStatus status = for_each_field(contents, [&](WireReader& reader, WireTag tag) noexcept {
    switch (tag.field_number) {
      case 1: has_name = true; return read_name(reader, tag, io.name);
      case 2: has_type = true; return read_enum(reader, tag, io.type);
      case 3: has_direction = true; return read_enum(reader, tag, io.direction);
      case 4: io.has_digital_value = true; return read_varint_field(reader, tag, io.digital_value);
      case 5: io.has_analog_value = true; return read_double(reader, tag, io.analog_value);
      default: return skip_field(reader, tag);
    }
  });
  if (status != DecodeStatus::kOk) return status;
  return has_name && has_type && has_direction ? DecodeStatus::kOk : DecodeStatus::kMissingRequiredField;
}

// An element of a repeated sub-message field: a fresh struct appended after `count`.
template <typename Value, std::size_t Capacity>
DecodeStatus read_repeated_message(WireReader& reader, WireTag tag, std::array<Value, Capacity>& values,
                                   std::size_t& count) noexcept {
  if (count == Capacity) return DecodeStatus::kTooManyElements;
  values[count] = Value{};
  const DecodeStatus status = read_message(reader, tag, values[count]);
  ++count;
  return status;
}

DecodeStatus decode_contents(WireReader contents, MessageHeader& header) noexcept {
  bool has_identifier = false;
  bool has_sequence = false;
  bool has_reflected = false;
  const DecodeStatus status = for_each_field(contents, [&](WireReader& reader, WireTag tag) noexcept {
    switch (tag.field_number) {
      case 1: has_identifier = true; return read_uint32(reader, tag, header.message_identifier);
      case 2: has_sequence = true; return read_uint32(reader, tag, header.sequence_counter);
      case 3: has_reflected = true; return read_uint32(reader, tag, header.reflected_sequence_counter);
      default: return skip_field(reader, tag);
    }
  });
  if (status != DecodeStatus::kOk) return status;
  return has_identifier && has_sequence && has_reflected ? DecodeStatus::kOk : DecodeStatus::kMissingRequiredField;
}

DecodeStatus decode_contents(WireReader contents, ConnectionInfo& info) noexcept {
  bool has_session_state = false;
  bool has_quality = false;
  const DecodeStatus status = for_each_field(contents, [&](WireReader& reader, WireTag tag) noexcept {
    switch (tag.field_number) {
      case 1: has_session_state = true; return read_enum(reader, tag, info.session_state);
      case 2: has_quality = true; return read_enum(reader, tag, info.quality);
      case 3: info.has_send_period = true; return read_uint32(reader, tag, info.send_period);
      case 4: info.has_receive_multiplier = true; return read_uint32(reader, tag, info.receive_multiplier);
      default: return skip_field(reader, tag);
    }
  });
  if (status != DecodeStatus::kOk) return status;
  return has_session_state && has_quality ? DecodeStatus::kOk : DecodeStatus::kMissingRequiredField;
}

DecodeStatus decode_contents(WireReader contents, RobotInfo& info) noexcept {
  const DecodeStatus status = for_each_field(contents, [&](WireReader& reader, WireTag tag) noexcept {
    switch (tag.field_number) {
      case 1: info.has_number_of_joints = true; return read_int32(reader, tag, info.number_of_joints);
      case 2: info.has_safety_state = true; return read_enum(reader, tag, info.safety_state);
      case 5: return read_repeated_enum(reader, tag, info.drive_state, info.drive_state_count);
      case 6: info.has_operation_mode = true; return read_enum(reader, tag, info.operation_mode);
      case 7: info.has_control_mode = true; return read_enum(reader, tag, info.control_mode);
      default: return skip_field(reader, tag);
    }
  });
  if (status != DecodeStatus::kOk) return status;
  const bool joint_count_fits =
      !info.has_number_of_joints || info.number_of_joints == static_cast<std::int32_t>(kIiwaJointCount);
  return joint_count_fits ? DecodeStatus::kOk : DecodeStatus::kWrongJointCount;
}

DecodeStatus decode_contents(WireReader contents, MessageMonitorData& data) noexcept {
  return for_each_field(contents, [&](WireReader& reader, WireTag tag) noexcept {
    switch (tag.field_number) {
      case 1: data.has_measured_joint_position = true; return read_message(reader, tag, data.measured_joint_position);
      case 2: data.has_measured_torque = true; return read_message(reader, tag, data.measured_torque);
      case 3:
        data.has_commanded_joint_position = true;
        return read_message(reader, tag, data.commanded_joint_position);
      case 4: data.has_commanded_torque = true; return read_message(reader, tag, data.commanded_torque);
      case 5: data.has_external_torque = true; return read_message(reader, tag, data.external_torque);
      case 8: return read_repeated_message(reader, tag, data.read_io_request, data.read_io_request_count);
      case 15: data.has_timestamp = true; return read_message(reader, tag, data.timestamp);
      default: return skip_field(reader, tag);
    }
  });
}

DecodeStatus decode_contents(WireReader contents, MessageIpoData& data) noexcept {
  return for_each_field(contents, [&](WireReader& reader, WireTag tag) noexcept {
    switch (tag.field_number) {
      case 1: data.has_joint_position = true; return read_message(reader, tag, data.joint_position);
      case 10: data.has_client_command_mode = true; return read_enum(reader, tag, data.client_command_mode);
      case 11: data.has_overlay_type = true; return read_enum(reader, tag, data.overlay_type);
      case 12: data.has_tracking_performance = true; return read_double(reader, tag, data.tracking_performance);
      default: return skip_field(reader, tag);
    }
  });
}

DecodeStatus decode_contents(WireReader contents, MessageCommandData& data) noexcept {
  return for_each_field(contents, [&](WireReader& reader, WireTag tag) noexcept {
    switch (tag.field_number) {
      case 1: data.has_joint_position = true; return read_message(reader, tag, data.joint_position);
      case 2:
        data.has_cartesian_wrench_feed_forward = true;
        return read_message(reader, tag, data.cartesian_wrench_feed_forward);
      case 3: data.has_joint_torque = true; return read_message(reader, tag, data.joint_torque);
      case 4:
        return read_repeated_message(reader, tag, data.commanded_transformations,
                                     data.commanded_transformations_count);
      case 5: return read_repeated_message(reader, tag, data.write_io_request, data.write_io_request_count);
      default: return skip_field(reader, tag);
    }
  });
}

DecodeStatus decode_contents(WireReader contents, Checksum& checksum) noexcept {
  return for_each_field(contents, [&](WireReader& reader, WireTag tag) noexcept {
    if (tag.field_number != 1) return skip_field(reader, tag);
    checksum.has_crc32 = true;
    return read_int32(reader, tag, checksum.crc32);
  });
}

DecodeStatus decode_contents(WireReader contents, MessageEndOf& end) noexcept {
  return for_each_field(contents, [&](WireReader& reader, WireTag tag) noexcept {
    switch (tag.field_number) {
      case 1: end.has_message_length = true; return read_int32(reader, tag, end.message_length);
      case 2: end.has_message_checksum = true; return read_message(reader, tag, end.message_checksum);
      default: return skip_field(reader, tag);
    }
  });
}

// The checks every datagram passes, whatever its message: size first, then the fields,
// then the header's presence. The id is checked as soon as the header is read: encoders
// write it first, so a message of the other kind is named as such, not by whichever of
// its fields happens not to fit.
template <typename DecodeTopLevelField>
DecodeStatus decode_datagram(const std::uint8_t* data, std::size_t size, std::uint32_t expected_id,
                             MessageHeader& header, const DecodeTopLevelField& decode_field) noexcept {
  if (size > kMaxDatagramSize) return DecodeStatus::kOversized;
  bool has_header = false;
  const DecodeStatus status = for_each_field(WireReader(data, size), [&](WireReader& reader, WireTag tag) noexcept {
    if (tag.field_number != 1) return decode_field(reader, tag);
    has_header = true;
    if (const DecodeStatus header_status = read_message(reader, tag, header); header_status != DecodeStatus::kOk) {
      return header_status;
    }
    return header.message_identifier == expected_id ? DecodeStatus::kOk : DecodeStatus::kWrongMessageId;
  });
  if (status != DecodeStatus::kOk) return status;
  return has_header ? DecodeStatus::kOk : DecodeStatus::kMissingRequiredField;
}

// ---- Encoding ---------------------------------------------------------------------------
// write_contents(writer, value) writes a message's fields in field-number order. The
// writer's overflow is sticky, so the return values of single writes are not checked.

void write_contents(WireWriter& writer, const MessageHeader& header) noexcept;
void write_contents(WireWriter& writer, const JointValues& values) noexcept;
void write_contents(WireWriter& writer, const TimeStamp& stamp) noexcept;
void write_contents(WireWriter& writer, const CartesianVector& vector) noexcept;
void write_contents(WireWriter& writer, const Transformation& transformation) noexcept;
void write_contents(WireWriter& writer, const FriIOValue& io) noexcept;
void write_contents(WireWriter& writer, const RobotInfo& info) noexcept;
void write_contents(WireWriter& writer, const ConnectionInfo& info) noexcept;
void write_contents(WireWriter& writer, const MessageMonitorData& data) noexcept;
void write_contents(WireWriter& writer, const MessageIpoData& data) noexcept;
void write_contents(WireWriter& writer, const MessageCommandData& data) noexcept;
void write_contents(WireWriter& writer, const Checksum& checksum) noexcept;
void write_contents(WireWriter& writer, const MessageEndOf& end) noexcept;
void write_contents(WireWriter& writer, const MonitoringMessage& message) noexcept;
void write_contents(WireWriter& writer, const CommandMessage& message) noexcept;

template <typename Value>
void write_message(WireWriter& writer, std::uint32_t field_number, const Value& value) noexcept {
  writer.write_message_field(field_number, [&value](WireWriter& inner) noexcept { write_contents(inner, value); });
}

void write_uint32(WireWriter& writer, std::uint32_t field_number, std::uint32_t value) noexcept {
  writer.write_tag(field_number, WireType::kVarint);
  writer.write_varint(value);
}

void write_int32(WireWriter& writer, std::uint32_t field_number, std::int32_t value) noexcept {
  writer.write_tag(field_number, WireType::kVarint);
  writer.write_signed_varint(value);
}

template <typename Enum>
void write_enum(WireWriter& writer, std::uint32_t field_number, Enum value) noexcept {
  write_int32(writer, field_number, static_cast<std::int32_t>(value));
}

void write_double(WireWriter& writer, std::uint32_t field_number, double value) noexcept {
  writer.write_tag(field_number, WireType::kFixed64);
  writer.write_double(value);
}

void write_name(WireWriter& writer, std::uint32_t field_number, const BoundedName& name) noexcept {
  writer.write_bytes_field(field_number, name.chars.data(), name.length);
}

// Packed: one tag, the byte length, the 8-byte values. An empty run is not written at all.
void write_packed_doubles(WireWriter& writer, std::uint32_t field_number, const double* values,
                          std::size_t count) noexcept {
  if (count == 0) return;
  writer.write_tag(field_number, WireType::kLengthDelimited);
  writer.write_varint(8 * count);
  for (std::size_t i = 0; i < count; ++i) writer.write_double(values[i]);
}

void write_contents(WireWriter& writer, const MessageHeader& header) noexcept {
  write_uint32(writer, 1, header.message_identifier);
  write_uint32(writer, 2, header.sequence_counter);
  write_uint32(writer, 3, header.reflected_sequence_counter);
}

// Unpacked, as the SDK writes it: a fixed64 tag before every joint's value.
void write_contents(WireWriter& writer, const JointValues& values) noexcept {
  for (const double value : values) write_double(writer, 1, value);
}

void write_contents(WireWriter& writer, const TimeStamp& stamp) noexcept {
  write_uint32(writer, 1, stamp.sec);
  write_uint32(writer, 2, stamp.nanosec);
}

void write_contents(WireWriter& writer, const CartesianVector& vector) noexcept {
  write_packed_doubles(writer, 1, vector.element.data(), vector.element_count);
}

void write_contents(WireWriter& writer, const Transformation& transformation) noexcept {
  write_name(writer, 1, transformation.name);
  write_packed_doubles(writer, 2, transformation.matrix.data(), transformation.matrix_count);
  if (transformation.has_timestamp) write_message(writer, 3, transformation.timestamp);
}

void write_contents(WireWriter& writer, const FriIOValue& io) noexcept {
  write_name(writer, 1, io.name);
  write_enum(writer, 2, io.type);
  write_enum(writer, 3, io.direction);
  if (io.has_digital_value) {
    writer.write_tag(4, WireType::kVarint);
    writer.write_varint(io.digital_value);
  }
  if (io.has_analog_value) write_double(writer, 5, io.analog_value);
}

// driveState is a repeated enum written unpacked: a varint tag before every drive's state.
void write_contents(WireWriter& writer, const RobotInfo& info) noexcept {
  if (info.has_number_of_joints) write_int32(writer, 1, info.number_of_joints);
  if (info.has_safety_state) write_enum(writer, 2, info.safety_state);
  for (std::size_t i = 0; i < info.drive_state_count; ++i) write_enum(writer, 5, info.drive_state[i]);
  if (info.has_operation_mode) write_enum(writer, 6, info.operation_mode);
  if (info.has_control_mode) write_enum(writer, 7, info.control_mode);
}

void write_contents(WireWriter& writer, const ConnectionInfo& info) noexcept {
  write_enum(writer, 1, info.session_state);
  write_enum(writer, 2, info.quality);
  if (info.has_send_period) write_uint32(writer, 3, info.send_period);
  if (info.has_receive_multiplier) write_uint32(writer, 4, info.receive_multiplier);
}

void write_contents(WireWriter& writer, const MessageMonitorData& data) noexcept {
  if (data.has_measured_joint_position) write_message(writer, 1, data.measured_joint_position);
  if (data.has_measured_torque) write_message(writer, 2, data.measured_torque);
  if (data.has_commanded_joint_position) write_message(writer, 3, data.commanded_joint_position);
  if (data.has_commanded_torque) write_message(writer, 4, data.commanded_torque);
  if (data.has_external_torque) write_message(writer, 5, data.external_torque);
  for (std::size_t i = 0; i < data.read_io_request_count; ++i) write_message(writer, 8, data.read_io_request[i]);
  if (data.has_timestamp) write_message(writer, 15, data.timestamp);
}

void write_contents(WireWriter& writer, const MessageIpoData& data) noexcept {
  if (data.has_joint_position) write_message(writer, 1, data.joint_position);
  if (data.has_client_command_mode) write_enum(writer, 10, data.client_command_mode);
  if (data.has_overlay_type) write_enum(writer, 11, data.overlay_type);
  if (data.has_tracking_performance) write_double(writer, 12, data.tracking_performance);
}

void write_contents(WireWriter& writer, const MessageCommandData& data) noexcept {
  if (data.has_joint_position) write_message(writer, 1, data.joint_position);
  if (data.has_cartesian_wrench_feed_forward) write_message(writer, 2, data.cartesian_wrench_feed_forward);
  if (data.has_joint_torque) write_message(writer, 3, data.joint_torque);
  for (std::size_t i = 0; i < data.commanded_transformations_count; ++i) {
    write_message(writer, 4, data.commanded_transformations[i]);
  }
  for (std::size_t i = 0; i < data.write_io_request_count; ++i) write_message(writer, 5, data.write_io_request[i]);
}

void write_contents(WireWriter& writer, const Checksum& checksum) noexcept {
  if (checksum.has_crc32) write_int32(writer, 1, checksum.crc32);
}

void write_contents(WireWriter& writer, const MessageEndOf& end) noexcept {
  if (end.has_message_length) write_int32(writer, 1, end.message_length);
  if (end.has_message_checksum) write_message(writer, 2, end.message_checksum);
}

void write_contents(WireWriter& writer, const MonitoringMessage& message) noexcept {
  write_message(writer, 1, message.header);
  if (message.has_robot_info) write_message(writer, 2, message.robot_info);
  if (message.has_monitor_data) write_message(writer, 3, message.monitor_data);
  if (message.has_connection_info) write_message(writer, 4, message.connection_info);
  if (message.has_ipo_data) write_message(writer, 5, message.ipo_data);
  for (std::size_t i = 0; i < message.requested_transformations_count; ++i) {
    write_message(writer, 6, message.requested_transformations[i]);
  }
  if (message.has_end_of_message_data) write_message(writer, 15, message.end_of_message_data);
}

void write_contents(WireWriter& writer, const CommandMessage& message) noexcept {
  write_message(writer, 1, message.header);
  if (message.has_command_data) write_message(writer, 2, message.command_data);
  if (message.has_end_of_message_data) write_message(writer, 15, message.end_of_message_data);
}

// ---- Encoding: counts within capacity, checked before anything is written --------------

constexpr bool fits(const BoundedName& name) noexcept { return name.length <= kMaxNameLength; }

constexpr bool fits(const Transformation& transformation) noexcept {
  return fits(transformation.name) && transformation.matrix_count <= kTransformationMatrixCapacity;
}

constexpr bool fits(const FriIOValue& io) noexcept { return fits(io.name); }

template <typename Value, std::size_t Capacity>
constexpr bool all_fit(const std::array<Value, Capacity>& values, std::size_t count) noexcept {
  if (count > Capacity) return false;
  for (std::size_t i = 0; i < count; ++i) {
    if (!fits(values[i])) return false;
  }
  return true;
}

constexpr bool fits(const MonitoringMessage& message) noexcept {
  const bool robot_info_fits = !message.has_robot_info || message.robot_info.drive_state_count <= kIiwaJointCount;
  const bool monitor_data_fits = !message.has_monitor_data || all_fit(message.monitor_data.read_io_request,
                                                                      message.monitor_data.read_io_request_count);
  return robot_info_fits && monitor_data_fits &&
         all_fit(message.requested_transformations, message.requested_transformations_count);
}

constexpr bool fits(const CommandMessage& message) noexcept {
  if (!message.has_command_data) return true;
  const MessageCommandData& data = message.command_data;
  const bool wrench_fits = !data.has_cartesian_wrench_feed_forward ||
                           data.cartesian_wrench_feed_forward.element_count <= kCartesianVectorCapacity;
  return wrench_fits && all_fit(data.commanded_transformations, data.commanded_transformations_count) &&
         all_fit(data.write_io_request, data.write_io_request_count);
}

template <typename Message>
EncodeResult encode(const Message& message, std::uint8_t* out, std::size_t capacity) noexcept {
  if (!fits(message)) return {EncodeStatus::kTooManyElements, 0};
  WireWriter writer(out, capacity);
  write_contents(writer, message);
  if (writer.overflowed()) {
    // Only on failure: count the whole message to tell a short buffer from a message no
    // datagram can carry.
    WireWriter counter = WireWriter::size_only();
    write_contents(counter, message);
    return {counter.size() > kMaxDatagramSize ? EncodeStatus::kOversized : EncodeStatus::kBufferTooSmall, 0};
  }
  if (writer.size() > kMaxDatagramSize) return {EncodeStatus::kOversized, 0};
  return {EncodeStatus::kOk, writer.size()};
}

}  // namespace

const char* to_string(DecodeStatus status) noexcept {
  switch (status) {
    case DecodeStatus::kOk: return "ok";
    case DecodeStatus::kTruncated: return "truncated";
    case DecodeStatus::kOversized: return "oversized (more than 1500 bytes)";
    case DecodeStatus::kWrongMessageId: return "wrong message id";
    case DecodeStatus::kWrongJointCount: return "wrong joint count";
    case DecodeStatus::kMalformedVarint: return "malformed varint";
    case DecodeStatus::kOverlongLength: return "length past the end";
    case DecodeStatus::kMissingRequiredField: return "missing required field";
    case DecodeStatus::kTooManyElements: return "too many elements";
    case DecodeStatus::kBadWireType: return "bad wire type";
  }
  return "unknown decode status";
}

const char* to_string(EncodeStatus status) noexcept {
  switch (status) {
    case EncodeStatus::kOk: return "ok";
    case EncodeStatus::kBufferTooSmall: return "buffer too small";
    case EncodeStatus::kOversized: return "oversized (more than 1500 bytes)";
    case EncodeStatus::kTooManyElements: return "too many elements";
  }
  return "unknown encode status";
}

DecodeStatus decode_monitoring(const std::uint8_t* data, std::size_t size, MonitoringMessage& message) noexcept {
  message = MonitoringMessage{};
  return decode_datagram(data, size, kMonitoringMessageId, message.header,
                         [&message](WireReader& reader, WireTag tag) noexcept {
                           switch (tag.field_number) {
                             case 2:
                               message.has_robot_info = true;
                               return read_message(reader, tag, message.robot_info);
                             case 3:
                               message.has_monitor_data = true;
                               return read_message(reader, tag, message.monitor_data);
                             case 4:
                               message.has_connection_info = true;
                               return read_message(reader, tag, message.connection_info);
                             case 5: message.has_ipo_data = true; return read_message(reader, tag, message.ipo_data);
                             case 6:
                               return read_repeated_message(reader, tag, message.requested_transformations,
                                                            message.requested_transformations_count);
                             case 15:
                               message.has_end_of_message_data = true;
                               return read_message(reader, tag, message.end_of_message_data);
                             default: return skip_field(reader, tag);
                           }
                         });
}

DecodeStatus decode_command(const std::uint8_t* data, std::size_t size, CommandMessage& message) noexcept {
  message = CommandMessage{};
  return decode_datagram(data, size, kCommandMessageId, message.header,
                         [&message](WireReader& reader, WireTag tag) noexcept {
                           switch (tag.field_number) {
                             case 2:
                               message.has_command_data = true;
                               return read_message(reader, tag, message.command_data);
                             case 15:
                               message.has_end_of_message_data = true;
                               return read_message(reader, tag, message.end_of_message_data);
                             default: return skip_field(reader, tag);
                           }
                         });
}

EncodeResult encode_command(const CommandMessage& message, std::uint8_t* out, std::size_t capacity) noexcept {
  return encode(message, out, capacity);
}

EncodeResult encode_monitoring(const MonitoringMessage& message, std::uint8_t* out, std::size_t capacity) noexcept {
  return encode(message, out, capacity);
}

}  // namespace concerto::fri
