// libFuzzer target for the Sunrise FRI client session (iiwa::Session): any run of datagrams
// and controller commands (fri_session_fuzz_input.hpp) under ASan+UBSan. Whatever arrives,
// every reply it makes is due, encodes, reflects the message it answers, counts on by one,
// holds no NaN or infinity, sends exactly the IPO position in COMMANDING_WAIT and the mirror
// in monitoring, and in COMMANDING_ACTIVE moves at most max_step from the last position
// sent (or from the IPO position on its first reply) and writes the boolean outputs the
// answered message lists (only there). A violation is __builtin_trap().
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstring>

#include "fri/iiwa_codec.hpp"
#include "fri/iiwa_session.hpp"
#include "fri_session_fuzz_input.hpp"

namespace {

using namespace concerto;
using namespace concerto::fri;

constexpr double kMaxStep = 0.01;  // rad per reply

iiwa::SessionConfig fuzz_config() {
  iiwa::SessionConfig c;
  c.lower_limit.fill(-2.9);
  c.upper_limit.fill(2.9);
  c.max_step = kMaxStep;
  c.max_torque.fill(100.0);
  c.boolean_outputs = {"Gripper_Close", "Lamp", nullptr, nullptr};
  c.boolean_inputs = {"Gripper_Closed", "Gripper_Opened", nullptr, nullptr};
  return c;
}

bool named(const FriIOValue& io, const char* name) {
  return io.name.length == std::strlen(name) && std::memcmp(io.name.chars.data(), name, io.name.length) == 0;
}

// Names the broken invariant before the trap, so a crash report says which one.
#define CONCERTO_CHECK(condition)                                                    \
  do {                                                                               \
    if (!(condition)) {                                                              \
      std::fprintf(stderr, "invariant broken: %s (line %d)\n", #condition, __LINE__); \
      __builtin_trap();                                                              \
    }                                                                                \
  } while (false)

JointCommand<iiwa::kJoints> command_for(std::uint8_t command, std::uint8_t value, const iiwa::JointArray& from) {
  JointCommand<iiwa::kJoints> c;
  c.mode = static_cast<CommandMode>(command & 3u);
  for (std::size_t k = 0; k < kIiwaJointCount; ++k) {
    c.position[k] = from[k] + (static_cast<double>(value) - 128.0) * 1e-3 * static_cast<double>(k + 1);
    c.torque[k] = static_cast<double>(value) - 128.0;
  }
  if ((command & 0x40u) != 0) c.position[3] = INFINITY;
  if ((command & 0x80u) != 0) c.position[5] = NAN;
  return c;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  // static: the messages are a few kB each, the fuzzer's stack is small.
  static MonitoringMessage monitoring;
  static CommandMessage reply;
  static CommandMessage wire;
  static std::array<std::uint8_t, kMaxDatagramSize> out;
  static iiwa::Session s(fuzz_config());
  s = iiwa::Session(fuzz_config());  // every input starts a new session

  std::uint32_t replies = 0;
  std::size_t at = 0;
  while (size - at >= concerto::fuzz::kSessionRecordHeader) {
    const std::size_t length = data[at] | (static_cast<std::size_t>(data[at + 1]) << 8);
    const std::uint8_t command = data[at + 2];
    const std::uint8_t value = data[at + 3];
    at += concerto::fuzz::kSessionRecordHeader;
    if (length > size - at) break;
    const std::uint8_t* datagram = data + at;
    at += length;

    const iiwa::MessageNote note = s.on_datagram(datagram, length, static_cast<std::int64_t>(at));
    const bool was_commanding = s.commanding();
    const iiwa::JointArray before = was_commanding ? s.last_sent_position() : s.ipo_position();
    const bool close = (value & 1u) != 0;
    const bool lamp = (value & 2u) != 0;
    // Each reaches the wire only while the message answered lists it (status kOk).
    const bool close_listed = s.set_boolean_output(0, close) == iiwa::IoStatus::kOk;
    const bool lamp_listed = s.set_boolean_output(1, lamp) == iiwa::IoStatus::kOk;
    const iiwa::ReplyNote reply_note = s.make_reply(command_for(command, value, s.last_sent_position()), reply);
    if (note != iiwa::MessageNote::kReplyDue && note != iiwa::MessageNote::kMalformed) {
      CONCERTO_CHECK(reply_note == iiwa::ReplyNote::kNotDue);
    }
    if (reply_note == iiwa::ReplyNote::kNotDue) continue;

    // The reply answers the last message that decoded (a malformed one leaves it due).
    const EncodeResult encoded = encode_command(reply, out.data(), out.size());
    CONCERTO_CHECK(encoded.ok());
    CONCERTO_CHECK(decode_command(out.data(), encoded.size, wire) == DecodeStatus::kOk);
    CONCERTO_CHECK(wire.header.message_identifier == kCommandMessageId);
    CONCERTO_CHECK(wire.header.sequence_counter == replies++);
    CONCERTO_CHECK(wire.has_command_data && wire.command_data.has_joint_position);
    for (std::size_t k = 0; k < kIiwaJointCount; ++k) {
      CONCERTO_CHECK(std::isfinite(wire.command_data.joint_position[k]));
      if (wire.command_data.has_joint_torque) CONCERTO_CHECK(std::isfinite(wire.command_data.joint_torque[k]));
    }
    const SessionState state = s.session_state();
    CONCERTO_CHECK(state != SessionState::kIdle);
    // IO writes: in COMMANDING_ACTIVE the configured outputs the answered message lists, in
    // order, at their values; none otherwise.
    const auto& io = wire.command_data.write_io_request;
    if (state == SessionState::kCommandingActive) {
      const std::size_t expected = (close_listed ? 1u : 0u) + (lamp_listed ? 1u : 0u);
      CONCERTO_CHECK(wire.command_data.write_io_request_count == expected);
      std::size_t k = 0;
      if (close_listed) {
        CONCERTO_CHECK(named(io[k], "Gripper_Close") && io[k].digital_value == (close ? 1u : 0u));
        CONCERTO_CHECK(io[k].type == IOType::kBoolean && io[k].direction == IODirection::kOutput);
        ++k;
      }
      if (lamp_listed) CONCERTO_CHECK(named(io[k], "Lamp") && io[k].digital_value == (lamp ? 1u : 0u));
    } else {
      CONCERTO_CHECK(wire.command_data.write_io_request_count == 0);
    }
    if (state == SessionState::kCommandingWait) CONCERTO_CHECK(wire.command_data.joint_position == s.ipo_position());
    if (state == SessionState::kCommandingActive) {
      for (std::size_t k = 0; k < kIiwaJointCount; ++k) {
        CONCERTO_CHECK(std::abs(wire.command_data.joint_position[k] - before[k]) <= kMaxStep);
      }
    }
    // The mirror and the reflected counter, from the message itself when it was this one.
    if (note == iiwa::MessageNote::kReplyDue &&
        decode_monitoring(datagram, length, monitoring) == DecodeStatus::kOk) {
      CONCERTO_CHECK(wire.header.reflected_sequence_counter == monitoring.header.sequence_counter);
      if (state == SessionState::kMonitoringWait || state == SessionState::kMonitoringReady) {
        CONCERTO_CHECK(wire.command_data.joint_position == monitoring.monitor_data.commanded_joint_position);
      }
    }
  }
  CONCERTO_CHECK(s.replies() == replies);
  return 0;
}
