// The Sunrise FRI (LBR iiwa) codec against the datagrams KUKA's client SDK 1.15 exchanged
// (../shared/fri/golden_position_mode.txt): every monitoring message decodes to its values,
// every command reply re-encodes byte for byte, and malformed input is rejected with its
// reason. Hand-built messages come from a small protobuf writer local to this test, so the
// codec is not checked against itself.
#include <algorithm>
#include <bit>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "fri/iiwa_codec.hpp"
#include "fri/protobuf_wire.hpp"
#include "port/fri_golden.hpp"
#include "support/shared_data.hpp"

namespace concerto::fri {
namespace {

using test::Bytes;
using test::golden_of_kind;
using test::GoldenDatagram;
using test::read_golden;

constexpr const char* kGoldenFile = test::kFriGoldenFile;

// The joint positions of every golden message, as their IEEE bit patterns read off the
// hex: 0, 0.1, 0.2, 0.1 * 3, 0.4, 0.5, 0.6 + 1 ulp (the SDK example computes 0.1 * i).
constexpr std::uint64_t kGoldenJointBits[kIiwaJointCount] = {
    0x0000000000000000, 0x3fb999999999999a, 0x3fc999999999999a, 0x3fd3333333333334,
    0x3fd999999999999a, 0x3fe0000000000000, 0x3fe3333333333334,
};

SessionState session_state_named(const std::string& name) {
  if (name == "IDLE") return SessionState::kIdle;
  if (name == "MONITORING_WAIT") return SessionState::kMonitoringWait;
  if (name == "MONITORING_READY") return SessionState::kMonitoringReady;
  if (name == "COMMANDING_WAIT") return SessionState::kCommandingWait;
  if (name == "COMMANDING_ACTIVE") return SessionState::kCommandingActive;
  ADD_FAILURE() << "unknown session state in a golden label: " << name;
  return SessionState::kIdle;
}

void expect_golden_joints(const JointValues& values, const std::string& what) {
  for (std::size_t j = 0; j < kIiwaJointCount; ++j) {
    EXPECT_EQ(std::bit_cast<std::uint64_t>(values[j]), kGoldenJointBits[j]) << what << " joint " << j;
  }
}

void expect_all_zero(const JointValues& values, const std::string& what) {
  for (std::size_t j = 0; j < kIiwaJointCount; ++j) EXPECT_EQ(values[j], 0.0) << what << " joint " << j;
}

// ---- A protobuf writer for building test input, independent of the codec -------------

void put_varint(Bytes& out, std::uint64_t value) {
  while (value >= 0x80) {
    out.push_back(static_cast<std::uint8_t>(value | 0x80));
    value >>= 7;
  }
  out.push_back(static_cast<std::uint8_t>(value));
}

Bytes varint_field(std::uint32_t field, std::uint64_t value) {
  Bytes out;
  put_varint(out, field << 3);
  put_varint(out, value);
  return out;
}

void put_le(Bytes& out, std::uint64_t value, int bytes) {
  for (int i = 0; i < bytes; ++i) out.push_back(static_cast<std::uint8_t>(value >> (8 * i)));
}

Bytes fixed64_field(std::uint32_t field, std::uint64_t bits) {
  Bytes out;
  put_varint(out, (field << 3) | 1);
  put_le(out, bits, 8);
  return out;
}

Bytes fixed32_field(std::uint32_t field, std::uint32_t bits) {
  Bytes out;
  put_varint(out, (field << 3) | 5);
  put_le(out, bits, 4);
  return out;
}

Bytes len_field(std::uint32_t field, const Bytes& contents) {
  Bytes out;
  put_varint(out, (field << 3) | 2);
  put_varint(out, contents.size());
  out.insert(out.end(), contents.begin(), contents.end());
  return out;
}

Bytes cat(std::initializer_list<Bytes> parts) {
  Bytes out;
  for (const Bytes& p : parts) out.insert(out.end(), p.begin(), p.end());
  return out;
}

Bytes header(std::uint32_t id, std::uint32_t sequence, std::uint32_t reflected) {
  return len_field(1, cat({varint_field(1, id), varint_field(2, sequence), varint_field(3, reflected)}));
}

Bytes unpacked_joints(std::size_t count) {
  Bytes out;
  for (std::size_t j = 0; j < count; ++j) out = cat({out, fixed64_field(1, kGoldenJointBits[j % kIiwaJointCount])});
  return out;
}

Bytes packed_joints(std::size_t count) {
  Bytes run;
  for (std::size_t j = 0; j < count; ++j) put_le(run, kGoldenJointBits[j % kIiwaJointCount], 8);
  return len_field(1, run);
}

// A command carrying `joint_values` (a JointValues message's contents) as its jointPosition.
Bytes command_with_joints(const Bytes& joint_values) {
  return cat({header(kCommandMessageId, 0, 1000), len_field(2, len_field(1, joint_values))});
}

// The first golden command reply, rebuilt: 78 bytes.
Bytes golden_command() { return command_with_joints(unpacked_joints(kIiwaJointCount)); }

Bytes encoded(const CommandMessage& message) {
  Bytes out(kMaxDatagramSize);
  const EncodeResult result = encode_command(message, out.data(), out.size());
  EXPECT_TRUE(result.ok()) << to_string(result.status);
  out.resize(result.size);
  return out;
}

Bytes encoded(const MonitoringMessage& message) {
  Bytes out(kMaxDatagramSize);
  const EncodeResult result = encode_monitoring(message, out.data(), out.size());
  EXPECT_TRUE(result.ok()) << to_string(result.status);
  out.resize(result.size);
  return out;
}

DecodeStatus decode_as_command(const Bytes& bytes) {
  CommandMessage message;
  return decode_command(bytes.data(), bytes.size(), message);
}

DecodeStatus decode_as_monitoring(const Bytes& bytes) {
  MonitoringMessage message;
  return decode_monitoring(bytes.data(), bytes.size(), message);
}

// ---- Golden datagrams ------------------------------------------------------------------

TEST(IiwaGolden, FileHoldsMonitoringMessagesAndCommandReplies) {
  CONCERTO_REQUIRE_SHARED_FILE(path, kGoldenFile);
  const std::vector<GoldenDatagram> all = read_golden(path);
  EXPECT_GE(golden_of_kind(all, true).size(), 2u);
  EXPECT_GE(golden_of_kind(all, false).size(), 3u);
}

TEST(IiwaGolden, MonitoringMessagesDecodeToTheirValues) {
  CONCERTO_REQUIRE_SHARED_FILE(path, kGoldenFile);
  for (const GoldenDatagram& golden : golden_of_kind(read_golden(path), true)) {
    SCOPED_TRACE(golden.label);
    EXPECT_GE(golden.bytes.size(), 387u);  // WIRE.md: monitoring 387-459 bytes
    EXPECT_LE(golden.bytes.size(), 459u);
    MonitoringMessage m;
    ASSERT_EQ(decode_monitoring(golden.bytes.data(), golden.bytes.size(), m), DecodeStatus::kOk);
    EXPECT_EQ(m.header.message_identifier, kMonitoringMessageId);
    EXPECT_EQ(m.header.reflected_sequence_counter, 0u);

    ASSERT_TRUE(m.has_connection_info);
    EXPECT_EQ(m.connection_info.session_state, session_state_named(golden.session_state_name()));
    ASSERT_TRUE(m.connection_info.has_send_period);
    EXPECT_EQ(m.connection_info.send_period, 1u);
    ASSERT_TRUE(m.connection_info.has_receive_multiplier);
    EXPECT_EQ(m.connection_info.receive_multiplier, 1u);

    ASSERT_TRUE(m.has_robot_info);
    ASSERT_TRUE(m.robot_info.has_number_of_joints);
    EXPECT_EQ(m.robot_info.number_of_joints, 7);
    EXPECT_TRUE(m.robot_info.has_safety_state);
    EXPECT_EQ(m.robot_info.safety_state, SafetyState::kNormal);
    ASSERT_EQ(m.robot_info.drive_state_count, kIiwaJointCount);
    for (const DriveState drive : m.robot_info.drive_state) EXPECT_EQ(drive, DriveState::kActive);
    EXPECT_TRUE(m.robot_info.has_operation_mode);
    EXPECT_EQ(m.robot_info.operation_mode, OperationMode::kTest1);
    EXPECT_TRUE(m.robot_info.has_control_mode);
    EXPECT_EQ(m.robot_info.control_mode, ControlMode::kPosition);

    ASSERT_TRUE(m.has_monitor_data);
    const MessageMonitorData& data = m.monitor_data;
    ASSERT_TRUE(data.has_measured_joint_position);
    expect_golden_joints(data.measured_joint_position, "measuredJointPosition");
    ASSERT_TRUE(data.has_commanded_joint_position);
    expect_golden_joints(data.commanded_joint_position, "commandedJointPosition");
    ASSERT_TRUE(data.has_measured_torque && data.has_commanded_torque && data.has_external_torque);
    expect_all_zero(data.measured_torque, "measuredTorque");
    expect_all_zero(data.commanded_torque, "commandedTorque");
    expect_all_zero(data.external_torque, "externalTorque");
    EXPECT_EQ(data.read_io_request_count, 0u);
    ASSERT_TRUE(data.has_timestamp);
    EXPECT_EQ(data.timestamp.sec, 1797272426u);
    EXPECT_LT(data.timestamp.nanosec, 1'000'000'000u);

    EXPECT_EQ(m.requested_transformations_count, 0u);
    EXPECT_FALSE(m.has_end_of_message_data);

    if (m.connection_info.session_state == SessionState::kMonitoringWait) {
      EXPECT_EQ(m.header.sequence_counter, 1000u);
      EXPECT_EQ(m.connection_info.quality, ConnectionQuality::kPoor);
      EXPECT_FALSE(m.has_ipo_data);
    } else if (m.connection_info.session_state == SessionState::kCommandingActive) {
      EXPECT_EQ(m.header.sequence_counter, 1025u);
      EXPECT_EQ(m.connection_info.quality, ConnectionQuality::kExcellent);
      ASSERT_TRUE(m.has_ipo_data);
      ASSERT_TRUE(m.ipo_data.has_joint_position);
      expect_golden_joints(m.ipo_data.joint_position, "ipoData.jointPosition");
      ASSERT_TRUE(m.ipo_data.has_client_command_mode);
      EXPECT_EQ(m.ipo_data.client_command_mode, ClientCommandMode::kPosition);  // the file's comment line
      ASSERT_TRUE(m.ipo_data.has_overlay_type);
      EXPECT_EQ(m.ipo_data.overlay_type, OverlayType::kJoint);
      EXPECT_FALSE(m.ipo_data.has_tracking_performance);
    }
  }
}

TEST(IiwaGolden, MonitoringMessagesReencodeByteForByte) {
  CONCERTO_REQUIRE_SHARED_FILE(path, kGoldenFile);
  for (const GoldenDatagram& golden : golden_of_kind(read_golden(path), true)) {
    SCOPED_TRACE(golden.label);
    MonitoringMessage m;
    ASSERT_EQ(decode_monitoring(golden.bytes.data(), golden.bytes.size(), m), DecodeStatus::kOk);
    EXPECT_EQ(encoded(m), golden.bytes);
  }
}

TEST(IiwaGolden, CommandRepliesDecodeAndReencodeByteForByte) {
  CONCERTO_REQUIRE_SHARED_FILE(path, kGoldenFile);
  const std::vector<GoldenDatagram> replies = golden_of_kind(read_golden(path), false);
  ASSERT_FALSE(replies.empty());
  for (const GoldenDatagram& golden : replies) {
    SCOPED_TRACE(golden.label);
    EXPECT_EQ(golden.bytes.size(), 78u);  // WIRE.md: a position command is 78 bytes
    CommandMessage c;
    ASSERT_EQ(decode_command(golden.bytes.data(), golden.bytes.size(), c), DecodeStatus::kOk);
    EXPECT_EQ(c.header.message_identifier, kCommandMessageId);
    ASSERT_TRUE(c.has_command_data);
    EXPECT_TRUE(c.command_data.has_joint_position);
    EXPECT_FALSE(c.command_data.has_joint_torque);
    EXPECT_FALSE(c.command_data.has_cartesian_wrench_feed_forward);
    EXPECT_FALSE(c.has_end_of_message_data);
    EXPECT_EQ(encoded(c), golden.bytes);
  }
  // The first reply answers the first monitoring message (sequence 1000), as the SDK's first.
  CommandMessage first;
  ASSERT_EQ(decode_command(replies[0].bytes.data(), replies[0].bytes.size(), first), DecodeStatus::kOk);
  EXPECT_EQ(first.header.sequence_counter, 0u);
  EXPECT_EQ(first.header.reflected_sequence_counter, 1000u);
  expect_golden_joints(first.command_data.joint_position, "jointPosition");
  EXPECT_EQ(replies[0].bytes, golden_command());  // the test's own writer agrees with the SDK
}

// ---- Decoding: what any encoder may send -----------------------------------------------

TEST(IiwaDecode, AcceptsPackedJointValuesAndReencodesThemUnpacked) {
  const Bytes packed = command_with_joints(packed_joints(kIiwaJointCount));
  CommandMessage c;
  ASSERT_EQ(decode_command(packed.data(), packed.size(), c), DecodeStatus::kOk);
  ASSERT_TRUE(c.command_data.has_joint_position);
  expect_golden_joints(c.command_data.joint_position, "packed jointPosition");
  EXPECT_EQ(encoded(c), golden_command());
}

TEST(IiwaDecode, SkipsUnknownFieldsOfEveryWireType) {
  Bytes group;  // field 10 as a group, holding a nested group 11 and a varint
  put_varint(group, (10 << 3) | 3);
  put_varint(group, (11 << 3) | 3);
  group = cat({group, varint_field(1, 5)});
  put_varint(group, (11 << 3) | 4);
  put_varint(group, (10 << 3) | 4);
  const Bytes unknown = cat({varint_field(7, 300), fixed64_field(8, 0x0123456789abcdef), len_field(9, {1, 2, 3}),
                             group, fixed32_field(12, 0xdeadbeef)});
  const Bytes input = cat({header(kCommandMessageId, 0, 1000), unknown,
                           len_field(2, cat({unknown, len_field(1, cat({unpacked_joints(7), unknown}))}))});
  CommandMessage c;
  ASSERT_EQ(decode_command(input.data(), input.size(), c), DecodeStatus::kOk);
  expect_golden_joints(c.command_data.joint_position, "jointPosition");
  EXPECT_EQ(encoded(c), golden_command());
}

TEST(IiwaDecode, ResetsTheMessageForEveryDatagram) {
  const Bytes position_and_torque = cat({len_field(1, unpacked_joints(7)), len_field(3, unpacked_joints(7))});
  const Bytes with_torque = cat({header(kCommandMessageId, 1, 2), len_field(2, position_and_torque)});
  CommandMessage c;
  ASSERT_EQ(decode_command(with_torque.data(), with_torque.size(), c), DecodeStatus::kOk);
  EXPECT_TRUE(c.command_data.has_joint_torque);
  const Bytes header_only = header(kCommandMessageId, 3, 4);
  ASSERT_EQ(decode_command(header_only.data(), header_only.size(), c), DecodeStatus::kOk);
  EXPECT_FALSE(c.has_command_data);
  EXPECT_FALSE(c.command_data.has_joint_position);
  EXPECT_FALSE(c.command_data.has_joint_torque);
  EXPECT_EQ(c.header.sequence_counter, 3u);
}

// ---- Decoding: rejections with their reasons --------------------------------------------

// The offsets where a top-level field begins, and the end: read with the test's own
// varint reader (every top-level field of these messages is length-delimited).
std::vector<std::size_t> top_level_boundaries(const Bytes& bytes) {
  std::vector<std::size_t> boundaries{0};
  std::size_t i = 0;
  auto varint = [&] {
    std::uint64_t value = 0;
    for (int shift = 0;; shift += 7) {
      const std::uint8_t byte = bytes.at(i++);
      value |= std::uint64_t{byte & 0x7Fu} << shift;
      if ((byte & 0x80) == 0) return value;
    }
  };
  while (i < bytes.size()) {
    EXPECT_EQ(varint() & 7, 2u);
    i += varint();
    boundaries.push_back(i);
  }
  return boundaries;
}

TEST(IiwaDecode, EveryPrefixIsAShorterMessageOrRejected) {
  CONCERTO_REQUIRE_SHARED_FILE(path, kGoldenFile);
  for (const GoldenDatagram& golden : read_golden(path)) {
    SCOPED_TRACE(golden.label);
    const std::vector<std::size_t> boundaries = top_level_boundaries(golden.bytes);
    ASSERT_EQ(boundaries.back(), golden.bytes.size());
    for (std::size_t length = 0; length < golden.bytes.size(); ++length) {
      // An exact-size copy, so a read past the prefix is a read past the allocation
      // (caught by the sanitizer build).
      const Bytes prefix(golden.bytes.begin(), golden.bytes.begin() + static_cast<std::ptrdiff_t>(length));
      const DecodeStatus status = golden.is_monitoring() ? decode_as_monitoring(prefix) : decode_as_command(prefix);
      const bool at_boundary = std::find(boundaries.begin(), boundaries.end(), length) != boundaries.end();
      if (length == 0) {
        EXPECT_EQ(status, DecodeStatus::kMissingRequiredField);
      } else if (at_boundary) {
        EXPECT_EQ(status, DecodeStatus::kOk) << "a complete shorter message of " << length << " bytes";
      } else {
        EXPECT_TRUE(status == DecodeStatus::kTruncated || status == DecodeStatus::kOverlongLength ||
                    status == DecodeStatus::kMalformedVarint)
            << "prefix of " << length << " bytes: " << to_string(status);
      }
    }
  }
}

TEST(IiwaDecode, RejectsDatagramsOverFifteenHundredBytes) {
  // Padding in an unknown length-delimited field (tag 1 byte, length 2 bytes).
  const Bytes base = golden_command();
  const Bytes at_limit = cat({base, len_field(9, Bytes(kMaxDatagramSize - base.size() - 3, 0))});
  ASSERT_EQ(at_limit.size(), kMaxDatagramSize);
  EXPECT_EQ(decode_as_command(at_limit), DecodeStatus::kOk);
  const Bytes over = cat({base, len_field(9, Bytes(kMaxDatagramSize - base.size() - 2, 0))});
  ASSERT_EQ(over.size(), kMaxDatagramSize + 1);
  EXPECT_EQ(decode_as_command(over), DecodeStatus::kOversized);
}

TEST(IiwaDecode, RejectsTheWrongMessageId) {
  const Bytes command = golden_command();
  EXPECT_EQ(decode_as_monitoring(command), DecodeStatus::kWrongMessageId);
  const Bytes other_id = cat({header(kCommandMessageId + 1, 0, 1000), len_field(2, len_field(1, unpacked_joints(7)))});
  EXPECT_EQ(decode_as_command(other_id), DecodeStatus::kWrongMessageId);
  EXPECT_EQ(decode_as_command(header(kMonitoringMessageId, 0, 0)), DecodeStatus::kWrongMessageId);
  EXPECT_EQ(decode_as_monitoring(header(kMonitoringMessageId, 0, 0)), DecodeStatus::kOk);
  const Bytes monitoring = cat({header(kMonitoringMessageId, 0, 0), len_field(2, varint_field(1, 7))});
  EXPECT_EQ(decode_as_command(monitoring), DecodeStatus::kWrongMessageId);
}

TEST(IiwaDecode, RejectsSixOrEightJoints) {
  for (const std::size_t count : {std::size_t{0}, std::size_t{6}, std::size_t{8}}) {
    SCOPED_TRACE(count);
    EXPECT_EQ(decode_as_command(command_with_joints(unpacked_joints(count))), DecodeStatus::kWrongJointCount);
    EXPECT_EQ(decode_as_command(command_with_joints(packed_joints(count))), DecodeStatus::kWrongJointCount);
  }
  // A monitoring message whose measuredJointPosition holds 6 values, or whose robot
  // reports 6 joints.
  const Bytes six_measured = cat({header(kMonitoringMessageId, 0, 0), len_field(3, len_field(1, unpacked_joints(6)))});
  EXPECT_EQ(decode_as_monitoring(six_measured), DecodeStatus::kWrongJointCount);
  const Bytes six_joint_robot = cat({header(kMonitoringMessageId, 0, 0), len_field(2, varint_field(1, 6))});
  EXPECT_EQ(decode_as_monitoring(six_joint_robot), DecodeStatus::kWrongJointCount);
}

TEST(IiwaDecode, RejectsAVarintOfElevenBytesOrPastSixtyFourBits) {
  Bytes eleven{0x08};  // messageIdentifier, varint
  for (int i = 0; i < 10; ++i) eleven.push_back(0xff);
  eleven.push_back(0x01);
  EXPECT_EQ(decode_as_command(len_field(1, eleven)), DecodeStatus::kMalformedVarint);
  Bytes past_64_bits{0x08};
  for (int i = 0; i < 9; ++i) past_64_bits.push_back(0xff);
  past_64_bits.push_back(0x02);  // the 10th byte may carry bit 63 only
  EXPECT_EQ(decode_as_command(len_field(1, past_64_bits)), DecodeStatus::kMalformedVarint);
  EXPECT_EQ(decode_as_command(Bytes{0x0a, 0xff}), DecodeStatus::kTruncated);  // a length cut inside
}

TEST(IiwaDecode, RejectsALengthPastTheEnd) {
  Bytes outer = golden_command();
  ASSERT_EQ(outer[11], 0x12);  // commandData tag, then its length 0x41
  ASSERT_EQ(outer[12], 0x41);
  outer[12] = 0x42;
  EXPECT_EQ(decode_as_command(outer), DecodeStatus::kOverlongLength);
  Bytes inner = golden_command();
  ASSERT_EQ(inner[14], 0x3f);  // jointPosition's length: now past the end of commandData
  inner[14] = 0x40;
  EXPECT_EQ(decode_as_command(inner), DecodeStatus::kOverlongLength);
}

TEST(IiwaDecode, RejectsMissingRequiredFields) {
  EXPECT_EQ(decode_as_command(Bytes{}), DecodeStatus::kMissingRequiredField);
  const Bytes no_reflected = len_field(1, cat({varint_field(1, kCommandMessageId), varint_field(2, 0)}));
  EXPECT_EQ(decode_as_command(no_reflected), DecodeStatus::kMissingRequiredField);
  const Bytes no_quality = cat({header(kMonitoringMessageId, 0, 0), len_field(4, varint_field(1, 2))});
  EXPECT_EQ(decode_as_monitoring(no_quality), DecodeStatus::kMissingRequiredField);
  const Bytes nameless_transformation = cat({header(kMonitoringMessageId, 0, 0), len_field(6, Bytes{})});
  EXPECT_EQ(decode_as_monitoring(nameless_transformation), DecodeStatus::kMissingRequiredField);
}

TEST(IiwaDecode, RejectsAKnownFieldWithTheWrongWireType) {
  const Bytes fixed32_id =
      len_field(1, cat({fixed32_field(1, kCommandMessageId), varint_field(2, 0), varint_field(3, 0)}));
  EXPECT_EQ(decode_as_command(fixed32_id), DecodeStatus::kBadWireType);
  EXPECT_EQ(decode_as_command(cat({golden_command(), Bytes{0x0e}})), DecodeStatus::kBadWireType);  // wire type 6
  EXPECT_EQ(decode_as_command(cat({golden_command(), Bytes{0x0c}})), DecodeStatus::kBadWireType);  // stray end-group
  EXPECT_EQ(decode_as_command(cat({golden_command(), Bytes{0x00, 0x00}})), DecodeStatus::kBadWireType);  // field 0
}

TEST(IiwaDecode, RejectsMoreElementsThanTheStructsHold) {
  Bytes seven_elements;
  for (int i = 0; i < 7; ++i) put_le(seven_elements, 0, 8);
  const Bytes wrench = cat({header(kCommandMessageId, 0, 0), len_field(2, len_field(2, len_field(1, seven_elements)))});
  EXPECT_EQ(decode_as_command(wrench), DecodeStatus::kTooManyElements);
  const Bytes long_name = cat({header(kMonitoringMessageId, 0, 0),
                               len_field(6, len_field(1, Bytes(kMaxNameLength + 1, 'a')))});
  EXPECT_EQ(decode_as_monitoring(long_name), DecodeStatus::kTooManyElements);
  Bytes six_transformations = header(kMonitoringMessageId, 0, 0);
  for (std::size_t i = 0; i <= kMaxTransformations; ++i) {
    six_transformations = cat({six_transformations, len_field(6, len_field(1, Bytes{'t'}))});
  }
  EXPECT_EQ(decode_as_monitoring(six_transformations), DecodeStatus::kTooManyElements);
}

// ---- Encoding ----------------------------------------------------------------------------

CommandMessage golden_command_message() {
  CommandMessage c;
  c.header = {kCommandMessageId, 0, 1000};
  c.has_command_data = true;
  c.command_data.has_joint_position = true;
  for (std::size_t j = 0; j < kIiwaJointCount; ++j) {
    c.command_data.joint_position[j] = std::bit_cast<double>(kGoldenJointBits[j]);
  }
  return c;
}

TEST(IiwaEncode, WritesWhatTheSdkWrites) { EXPECT_EQ(encoded(golden_command_message()), golden_command()); }

TEST(IiwaEncode, ReportsABufferTooSmallWithoutWritingPastIt) {
  constexpr std::uint8_t kCanary = 0xA5;
  const std::size_t needed = golden_command().size();
  for (std::size_t capacity = 0; capacity < needed; ++capacity) {
    Bytes buffer(needed + 8, kCanary);
    const EncodeResult result = encode_command(golden_command_message(), buffer.data(), capacity);
    EXPECT_EQ(result.status, EncodeStatus::kBufferTooSmall) << "capacity " << capacity;
    for (std::size_t i = capacity; i < buffer.size(); ++i) ASSERT_EQ(buffer[i], kCanary) << "capacity " << capacity;
  }
  Bytes exact(needed);
  EXPECT_EQ(encode_command(golden_command_message(), exact.data(), exact.size()).size, needed);
}

TEST(IiwaEncode, RefusesCountsPastCapacity) {
  CommandMessage c = golden_command_message();
  c.command_data.has_cartesian_wrench_feed_forward = true;
  c.command_data.cartesian_wrench_feed_forward.element_count = kCartesianVectorCapacity + 1;
  Bytes out(kMaxDatagramSize);
  EXPECT_EQ(encode_command(c, out.data(), out.size()).status, EncodeStatus::kTooManyElements);
  c = golden_command_message();
  c.command_data.commanded_transformations_count = 1;
  c.command_data.commanded_transformations[0].name.length = kMaxNameLength + 1;
  EXPECT_EQ(encode_command(c, out.data(), out.size()).status, EncodeStatus::kTooManyElements);
}

BoundedName name_of(const std::string& text) {
  BoundedName name;
  for (const char ch : text) name.chars[name.length++] = ch;
  return name;
}

// Every field set, so every writer and reader runs: the decoded message re-encodes to the
// same bytes, and spot values survive (a negative int32, names, the packed runs).
TEST(IiwaEncode, RoundTripsACommandWithEveryField) {
  CommandMessage c = golden_command_message();
  MessageCommandData& data = c.command_data;
  data.has_cartesian_wrench_feed_forward = true;
  data.cartesian_wrench_feed_forward.element = {1.5, -2.0, 3.0, 0.0, 0.25, -0.5};
  data.cartesian_wrench_feed_forward.element_count = 6;
  data.has_joint_torque = true;
  data.joint_torque = {0.0, -1.0, 2.0, -3.0, 4.0, -5.0, 6.0};
  data.commanded_transformations_count = 2;
  data.commanded_transformations[0].name = name_of("tool");
  data.commanded_transformations[0].matrix_count = 12;
  data.commanded_transformations[0].matrix[11] = 0.125;
  data.commanded_transformations[0].has_timestamp = true;
  data.commanded_transformations[0].timestamp = {12, 345};
  data.commanded_transformations[1].name = name_of("");
  data.write_io_request_count = 2;
  data.write_io_request[0] = {name_of("Gripper.Close"), IOType::kDigital, IODirection::kOutput, true, 1ull << 40,
                              false, 0.0};
  data.write_io_request[1] = {name_of("Valve"), IOType::kAnalog, IODirection::kOutput, false, 0, true, 0.75};
  c.has_end_of_message_data = true;
  c.end_of_message_data.has_message_length = true;
  c.end_of_message_data.message_length = 0;  // set and 0: still written
  c.end_of_message_data.has_message_checksum = true;
  c.end_of_message_data.message_checksum = {true, -17};

  const Bytes bytes = encoded(c);
  CommandMessage back;
  ASSERT_EQ(decode_command(bytes.data(), bytes.size(), back), DecodeStatus::kOk);
  EXPECT_EQ(encoded(back), bytes);
  EXPECT_EQ(back.end_of_message_data.message_checksum.crc32, -17);
  EXPECT_TRUE(back.end_of_message_data.has_message_length);
  EXPECT_EQ(back.command_data.cartesian_wrench_feed_forward.element_count, 6u);
  EXPECT_EQ(back.command_data.cartesian_wrench_feed_forward.element[5], -0.5);
  EXPECT_EQ(back.command_data.joint_torque[6], 6.0);
  EXPECT_EQ(back.command_data.commanded_transformations_count, 2u);
  EXPECT_EQ(back.command_data.commanded_transformations[0].name.view(), "tool");
  EXPECT_EQ(back.command_data.commanded_transformations[0].matrix[11], 0.125);
  EXPECT_EQ(back.command_data.commanded_transformations[0].timestamp.nanosec, 345u);
  EXPECT_EQ(back.command_data.commanded_transformations[1].name.view(), "");
  EXPECT_EQ(back.command_data.write_io_request[0].digital_value, 1ull << 40);
  EXPECT_EQ(back.command_data.write_io_request[1].analog_value, 0.75);
  EXPECT_EQ(back.command_data.write_io_request[1].type, IOType::kAnalog);
}

MonitoringMessage monitoring_with_every_field(std::size_t io_count, std::size_t transformation_count,
                                              const std::string& name) {
  MonitoringMessage m;
  m.header = {kMonitoringMessageId, 7, 0};
  m.has_robot_info = true;
  m.robot_info = {true, 7, true, SafetyState::kStop1, {}, 7, true, OperationMode::kAutomatic, true,
                  ControlMode::kJointImpedance};
  m.has_monitor_data = true;
  m.monitor_data.has_measured_joint_position = true;
  m.monitor_data.measured_joint_position = {0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7};
  m.monitor_data.has_external_torque = true;
  m.monitor_data.read_io_request_count = io_count;
  for (std::size_t i = 0; i < io_count; ++i) {
    m.monitor_data.read_io_request[i] = {name_of(name), IOType::kBoolean, IODirection::kInput, true, 1, true, 2.0};
  }
  m.monitor_data.has_timestamp = true;
  m.monitor_data.timestamp = {1, 2};
  m.has_connection_info = true;
  m.connection_info = {SessionState::kCommandingWait, ConnectionQuality::kGood, true, 5, true, 2};
  m.has_ipo_data = true;
  m.ipo_data.has_joint_position = true;
  m.ipo_data.has_client_command_mode = true;
  m.ipo_data.client_command_mode = ClientCommandMode::kTorque;
  m.ipo_data.has_tracking_performance = true;
  m.ipo_data.tracking_performance = 0.9;
  m.requested_transformations_count = transformation_count;
  for (std::size_t i = 0; i < transformation_count; ++i) {
    m.requested_transformations[i].name = name_of(name);
    m.requested_transformations[i].matrix_count = 12;
  }
  return m;
}

TEST(IiwaEncode, RoundTripsAMonitoringMessageWithEveryField) {
  const Bytes bytes = encoded(monitoring_with_every_field(2, 1, "frame"));
  MonitoringMessage back;
  ASSERT_EQ(decode_monitoring(bytes.data(), bytes.size(), back), DecodeStatus::kOk);
  EXPECT_EQ(encoded(back), bytes);
  EXPECT_EQ(back.robot_info.safety_state, SafetyState::kStop1);
  EXPECT_EQ(back.connection_info.session_state, SessionState::kCommandingWait);
  EXPECT_EQ(back.connection_info.send_period, 5u);
  EXPECT_EQ(back.ipo_data.client_command_mode, ClientCommandMode::kTorque);
  EXPECT_EQ(back.ipo_data.tracking_performance, 0.9);
  EXPECT_EQ(back.monitor_data.read_io_request_count, 2u);
  EXPECT_EQ(back.requested_transformations[0].name.view(), "frame");
}

TEST(IiwaEncode, RefusesAMessageNoDatagramCanCarry) {
  const MonitoringMessage m = monitoring_with_every_field(kMaxIOValues, kMaxTransformations,
                                                          std::string(kMaxNameLength, 'n'));
  Bytes out(4 * kMaxDatagramSize);
  EXPECT_EQ(encode_monitoring(m, out.data(), out.size()).status, EncodeStatus::kOversized);
  EXPECT_EQ(encode_monitoring(m, out.data(), 100).status, EncodeStatus::kOversized);
}

// ---- The wire layer ----------------------------------------------------------------------

TEST(ProtobufWire, VarintsRoundTripAtTheirByteBoundaries) {
  for (const std::uint64_t value : {std::uint64_t{0}, std::uint64_t{127}, std::uint64_t{128}, std::uint64_t{16383},
                                    std::uint64_t{16384}, std::uint64_t{0xFFFFFFFF}, ~std::uint64_t{0}}) {
    std::uint8_t buffer[10];
    WireWriter writer(buffer, sizeof buffer);
    ASSERT_TRUE(writer.write_varint(value));
    WireReader reader(buffer, writer.size());
    std::uint64_t read = 1;
    EXPECT_EQ(reader.read_varint(read), WireStatus::kOk);
    EXPECT_EQ(read, value);
    EXPECT_TRUE(reader.at_end());
  }
  std::uint8_t buffer[10];
  WireWriter writer(buffer, sizeof buffer);
  writer.write_signed_varint(-1);  // sign-extended: 10 bytes, as protobuf writes an int32
  EXPECT_EQ(writer.size(), 10u);
}

TEST(ProtobufWire, FixedWidthValuesAreLittleEndian) {
  const std::uint8_t bytes[] = {0x01, 0x02, 0x03, 0x04, 0x9a, 0x99, 0x99, 0x99, 0x99, 0x99, 0xb9, 0x3f};
  WireReader reader(bytes, sizeof bytes);
  std::uint32_t word = 0;
  EXPECT_EQ(reader.read_fixed32(word), WireStatus::kOk);
  EXPECT_EQ(word, 0x04030201u);
  double value = 0.0;
  EXPECT_EQ(reader.read_double(value), WireStatus::kOk);
  EXPECT_EQ(value, 0.1);
  EXPECT_EQ(reader.read_fixed32(word), WireStatus::kTruncated);
  WireReader short_reader(bytes, 7);
  std::uint64_t wide = 0;
  EXPECT_EQ(short_reader.read_fixed64(wide), WireStatus::kTruncated);
}

TEST(ProtobufWire, SkipsNestedGroupsAndRejectsAMismatchedEnd) {
  const std::uint8_t nested[] = {0x1b, 0x23, 0x08, 0x01, 0x24, 0x1c};  // group 3 { group 4 { 1: 1 } }
  WireReader reader(nested, sizeof nested);
  WireTag tag;
  ASSERT_EQ(reader.read_tag(tag), WireStatus::kOk);
  EXPECT_EQ(reader.skip_value(tag), WireStatus::kOk);
  EXPECT_TRUE(reader.at_end());
  const std::uint8_t mismatched[] = {0x1b, 0x24};  // group 3 closed as 4
  WireReader bad(mismatched, sizeof mismatched);
  ASSERT_EQ(bad.read_tag(tag), WireStatus::kOk);
  EXPECT_EQ(bad.skip_value(tag), WireStatus::kBadWireType);
  const std::uint8_t unclosed[] = {0x1b, 0x08, 0x01};
  WireReader open(unclosed, sizeof unclosed);
  ASSERT_EQ(open.read_tag(tag), WireStatus::kOk);
  EXPECT_EQ(open.skip_value(tag), WireStatus::kTruncated);
}

TEST(ProtobufWire, WriterRefusesToOverflowAndStaysRefused) {
  std::uint8_t buffer[4] = {0, 0, 0, 0};
  WireWriter writer(buffer, 2);
  EXPECT_FALSE(writer.write_fixed32(0xAABBCCDD));
  EXPECT_TRUE(writer.overflowed());
  EXPECT_FALSE(writer.write_byte(1));
  EXPECT_EQ(buffer[2], 0);
  EXPECT_EQ(buffer[3], 0);
}

}  // namespace
}  // namespace concerto::fri
