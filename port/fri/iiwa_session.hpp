// The client side of one Sunrise FRI connection (LBR iiwa): turns each monitoring message
// into the controller's joint state and answers it with the command message the client
// contract of ../shared/fri/WIRE.md section 1 asks for. No I/O here (the transport sends the
// bytes), no allocation, noexcept; the transport clocks it with the robot's packets.
//
// Contract, per monitoring message (a reply is due only on every receiveMultiplier-th one,
// counted by the controller's sequenceCounter from the first message the session accepted,
// so the phase stays the controller's whatever is lost, duplicated or queued; KUKA's SDK
// answers the receiveMultiplier-th datagram it receives, the same phase without faults):
//  - IDLE: nothing is sent;
//  - MONITORING_WAIT, MONITORING_READY: commandedJointPosition mirrored as jointPosition;
//  - COMMANDING_WAIT: exactly ipoData.jointPosition (plus a zero jointTorque or a zero
//    Cartesian wrench when the client command mode is TORQUE or WRENCH);
//  - COMMANDING_ACTIVE: the controller's position, starting from ipoData.jointPosition and
//    moving at most max_step per reply, inside the joint limits; its torque in TORQUE mode;
//    the configured boolean outputs that the message answered lists as boolean outputs in
//    its readIORequest (KUKA's SDK refuses to write any other: the controller has none).
// Header: id 0x34001, own sequenceCounter from 0 and +1 per reply, reflectedSequenceCounter
// = the monitoring message's sequenceCounter. No NaN or infinity is ever written.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "concerto/port/joint_command.hpp"
#include "concerto/port/joint_state.hpp"
#include "fri/iiwa_codec.hpp"
#include "fri/iiwa_messages.hpp"

namespace concerto::fri::iiwa {

inline constexpr int kJoints = static_cast<int>(kIiwaJointCount);
inline constexpr std::uint16_t kDefaultPort = 30200;

using JointArray = std::array<double, kIiwaJointCount>;
inline constexpr std::size_t kMaxBooleanIos = 4;  // each of outputs and inputs

struct SessionConfig {
  JointArray lower_limit{};  // rad, the joint-limit guard of the controller's command
  JointArray upper_limit{};  // rad
  // rad per reply (the robot interpolates between replies, sendPeriod * receiveMultiplier
  // apart); a larger step is clamped to it and counted as a fault.
  double max_step = 0.002;
  // Nm, |jointTorque| sent in TORQUE mode; a larger torque is clamped and counted.
  JointArray max_torque{};
  // ns without an accepted monitoring message that make a lost connection: a time, whatever
  // the controller's sendPeriod (3 ms: three periods of the paper's 1 ms cell; set it for a
  // slower controller: DualArmLink refuses one shorter than the cell's period, at which
  // every gap between two messages would be a loss).
  std::int64_t lost_after_ns = 3'000'000;
  // Boolean IOs of the Sunrise project's FRI IO configuration the client exchanges, by
  // name (nullptr: none): outputs are written in every COMMANDING_ACTIVE reply (the only
  // state in which the controller takes IO writes) whose message lists them as boolean
  // outputs, inputs read from every monitoring message's readIORequest.
  std::array<const char*, kMaxBooleanIos> boolean_outputs{};
  std::array<const char*, kMaxBooleanIos> boolean_inputs{};
};

enum class ConfigStatus : std::uint8_t {
  kOk,
  kBadLimits,  // a limit not finite, or lower_limit > upper_limit
  kBadStep,    // max_step not finite or not > 0
  kBadTorque,  // max_torque not finite or negative
  kBadLossTime,     // lost_after_ns not positive
  kBadIoName,       // an IO name empty, longer than kMaxNameLength, or the same name twice
};

// Checked once at configuration; the session assumes a valid configuration.
[[nodiscard]] ConfigStatus validate(const SessionConfig& config) noexcept;
[[nodiscard]] const char* to_string(ConfigStatus status) noexcept;

// What a received monitoring message led to.
enum class MessageNote : std::uint8_t {
  kReplyDue,    // make_reply() now, and send what it writes
  kNoReplyDue,  // IDLE, or not the receiveMultiplier-th message since the last reply
  kStale,       // sequenceCounter not newer than the last accepted one (a duplicate or a
                // reordered datagram): ignored, nothing of it is used, counted
  kIncomplete,  // no connectionInfo, or a field the session state needs (commandedJoint-
                // Position in monitoring, ipoData.jointPosition in commanding) absent or not
                // finite: no reply (the controller sees a missing reply and lowers the
                // quality; a made-up reply would break the contract), counted
  kMalformed,   // on_datagram() only: the bytes did not decode (see last_decode_status())
};

[[nodiscard]] const char* to_string(MessageNote note) noexcept;

// What the last reply had to do with the controller's command. The faults, from
// kStepClamped on, are ordered by severity: a reply reports the worst it met.
enum class ReplyNote : std::uint8_t {
  kAsCommanded,   // COMMANDING_ACTIVE: the controller's command passed every guard unchanged
  kMirrored,      // monitoring: the controller's own commandedJointPosition sent back
  kIpoPosition,   // COMMANDING_WAIT: ipoData.jointPosition sent exactly
  kHeld,          // COMMANDING_ACTIVE without a position command (CommandMode kNone or
                  // kVelocity): the last position sent, held; torque zero
  kStepClamped,   // a joint moved more than max_step: clamped, a fault
  kLimitClamped,  // a joint beyond its limit: clamped to it (never further out), a fault
  kTorqueClamped, // |torque| above max_torque in TORQUE mode: clamped, a fault
  kNotFinite,     // a NaN or infinity in the command: last position held, torque zero, a fault
  kNotDue,        // no reply was due: nothing written, nothing to send, no counter moved
};

[[nodiscard]] const char* to_string(ReplyNote note) noexcept;

// Whether a boolean output the caller sets reaches the controller: the controller's last
// accepted monitoring message decides (its readIORequest lists the IOs of the FRI IO
// configuration, each with its type and direction).
enum class IoStatus : std::uint8_t {
  kOk,             // listed as a boolean output: written in COMMANDING_ACTIVE replies
  kNotConfigured,  // no boolean_outputs name at this index: ignored
  kNotListed,      // the controller lists no IO of that name (or no message yet): refused
  kNotAnOutput,    // listed as an input: refused
  kNotBoolean,     // listed with another type (digital, analog) or without a digital value: refused
};

[[nodiscard]] const char* to_string(IoStatus status) noexcept;

class Session {
 public:
  explicit Session(const SessionConfig& config) noexcept : config_(config) {
    output_status_.fill(IoStatus::kNotListed);  // no message yet
  }

  // A decoded monitoring message received at now_ns (monotonic clock, ns). One whose
  // sequenceCounter is not newer than the last accepted one, by at most kReorderWindow, is
  // stale (kStale); further behind, or behind at all after the connection-loss silence,
  // starts the count anew (a restarted controller).
  [[nodiscard]] MessageNote on_monitoring(const MonitoringMessage& m, std::int64_t now_ns) noexcept;

  // The same from the datagram's bytes, decoded into the session's own message buffer.
  [[nodiscard]] MessageNote on_datagram(const std::uint8_t* data, std::size_t size,
                                            std::int64_t now_ns) noexcept;

  // The reply due to the last accepted monitoring message (see the contract above). When
  // no reply is due it returns kNotDue and leaves `out` as it was.
  [[nodiscard]] ReplyNote make_reply(const JointCommand<kJoints>& desired, CommandMessage& out) noexcept;

  // Measured positions (rad), measured and external torques (Nm) of the last accepted
  // message, stamped with its arrival time; invalid until one carried measured positions.
  [[nodiscard]] const JointState<kJoints>& joint_state() const noexcept { return joint_state_; }
  [[nodiscard]] SessionState session_state() const noexcept { return session_state_; }
  [[nodiscard]] ConnectionQuality quality() const noexcept { return quality_; }
  [[nodiscard]] ClientCommandMode client_command_mode() const noexcept { return client_command_mode_; }
  [[nodiscard]] std::uint32_t send_period_ms() const noexcept { return send_period_ms_; }
  [[nodiscard]] std::uint32_t receive_multiplier() const noexcept { return receive_multiplier_; }
  // A message told the controller's sendPeriod: until then send_period_ms() is the 1 ms guess.
  [[nodiscard]] bool has_send_period() const noexcept { return has_send_period_; }
  // ns between the replies the controller expects (sendPeriod x receiveMultiplier): the
  // period of its interpolation, the clock of a cycle its packets drive.
  [[nodiscard]] std::int64_t reply_period_ns() const noexcept {
    return static_cast<std::int64_t>(send_period_ms_) * receive_multiplier_ * 1'000'000;
  }
  // The controller's clock of the last accepted message (monitorData.timestamp), if any.
  [[nodiscard]] bool has_controller_time() const noexcept { return has_controller_time_; }
  [[nodiscard]] TimeStamp controller_time() const noexcept { return controller_time_; }
  // ipoData.jointPosition of the last accepted message (rad): where the controller's own
  // command starts when commanding begins (DESIGN.md section 4).
  [[nodiscard]] bool has_ipo_position() const noexcept { return has_ipo_position_; }
  [[nodiscard]] const JointArray& ipo_position() const noexcept { return ipo_position_; }
  // The joint position of the last reply (rad).
  [[nodiscard]] const JointArray& last_sent_position() const noexcept { return sent_position_; }
  // The value of boolean_outputs[index] from now on (false until set). Kept whatever the
  // status; written only while the message a reply answers lists the output (kOk now). A
  // refusal is counted (refused_io_writes()).
  [[nodiscard]] IoStatus set_boolean_output(std::size_t index, bool value) noexcept;
  // boolean_inputs[index] in the last accepted monitoring message: false when that message
  // did not carry it as a boolean or digital IO (value then unchanged).
  [[nodiscard]] bool boolean_input(std::size_t index, bool& value) const noexcept;
  // The last reply carried the controller's command (COMMANDING_ACTIVE).
  [[nodiscard]] bool commanding() const noexcept { return commanding_; }
  // The robot executes position commands now: the last accepted message was in
  // COMMANDING_ACTIVE and its RobotInfo says safety NORMAL and every one of the 7 drives
  // ACTIVE (WIRE.md section 1). A message without RobotInfo, without a safety state or with
  // fewer drive states cannot say so: false. The caller holds its robot while this is false
  // (the board's RobotChannel::accepts_commands); the replies themselves follow the
  // contract above whatever it says.
  [[nodiscard]] bool accepts_commands() const noexcept {
    return session_state_ == SessionState::kCommandingActive && robot_ready_;
  }

  // No accepted monitoring message for more than lost_after_ns (or none yet).
  [[nodiscard]] bool connection_lost(std::int64_t now_ns) const noexcept;

  [[nodiscard]] bool received() const noexcept { return received_; }
  [[nodiscard]] DecodeStatus last_decode_status() const noexcept { return last_decode_status_; }
  [[nodiscard]] std::uint32_t replies() const noexcept { return replies_; }
  [[nodiscard]] std::uint32_t faults() const noexcept { return faults_; }  // replies noted kStepClamped and up
  [[nodiscard]] std::uint32_t stale_messages() const noexcept { return stale_; }
  [[nodiscard]] std::uint32_t incomplete_messages() const noexcept { return incomplete_; }
  [[nodiscard]] std::uint32_t malformed_datagrams() const noexcept { return malformed_; }
  // Sequence counters that jumped back by more than the reorder window, or at all after the
  // connection-loss silence: the controller restarted its counter, and the session followed it.
  [[nodiscard]] std::uint32_t resynchronizations() const noexcept { return resyncs_; }
  // Replies that were due but never made: the next message was accepted first (a caller
  // that did not answer in time; DualArmLink answers each in order).
  [[nodiscard]] std::uint32_t skipped_replies() const noexcept { return skipped_; }
  // set_boolean_output() calls refused (any status but kOk and kNotConfigured).
  [[nodiscard]] std::uint32_t refused_io_writes() const noexcept { return refused_io_; }

  // A datagram whose sequenceCounter is behind the last accepted one by at most this many
  // is a duplicate or reordered; further behind is a controller that restarted counting.
  static constexpr std::uint32_t kReorderWindow = 64;

 private:
  // COMMANDING_ACTIVE: the guarded command into sent_position_ and torque_.
  ReplyNote command_active(const JointCommand<kJoints>& desired) noexcept;
  void add_mode_fields(MessageCommandData& data) const noexcept;
  void add_outputs(MessageCommandData& data) const noexcept;
  void read_inputs(const MonitoringMessage& m) noexcept;
  void read_outputs(const MonitoringMessage& m) noexcept;
  // Whether the accepted message at `sequence` is the receiveMultiplier-th of its window.
  [[nodiscard]] bool due_in_phase(std::uint32_t sequence) noexcept;

  SessionConfig config_;
  MonitoringMessage message_;  // on_datagram()'s decode buffer (fixed size, a few kB)
  JointState<kJoints> joint_state_;
  SessionState session_state_ = SessionState::kIdle;
  ConnectionQuality quality_ = ConnectionQuality::kPoor;
  ClientCommandMode client_command_mode_ = ClientCommandMode::kNone;
  std::uint32_t send_period_ms_ = 1;
  std::uint32_t receive_multiplier_ = 1;
  bool has_send_period_ = false;
  bool has_controller_time_ = false;
  TimeStamp controller_time_;
  bool has_ipo_position_ = false;
  JointArray ipo_position_{};
  JointArray mirror_position_{};  // commandedJointPosition of the last accepted message
  JointArray sent_position_{};    // jointPosition of the last reply
  JointArray torque_{};           // jointTorque of the reply being made (TORQUE mode)
  std::array<bool, kMaxBooleanIos> outputs_{};
  std::array<IoStatus, kMaxBooleanIos> output_status_{};  // per the last accepted message
  std::array<bool, kMaxBooleanIos> inputs_{};
  std::array<bool, kMaxBooleanIos> input_seen_{};
  bool commanding_ = false;
  bool robot_ready_ = false;  // the last accepted message's RobotInfo: safety NORMAL, all drives ACTIVE
  bool reply_due_ = false;
  bool received_ = false;
  std::int64_t last_receive_ns_ = 0;
  std::uint32_t last_sequence_ = 0;
  std::uint32_t own_sequence_ = 0;    // the next reply's sequenceCounter
  bool has_phase_ = false;            // next_due_ is set (not after IDLE or a resynchronization)
  std::uint32_t next_due_ = 0;        // the controller's sequenceCounter of the next message due a reply
  std::uint32_t phase_multiplier_ = 1;  // the receiveMultiplier next_due_ was counted with
  DecodeStatus last_decode_status_ = DecodeStatus::kOk;
  std::uint32_t replies_ = 0;
  std::uint32_t faults_ = 0;
  std::uint32_t stale_ = 0;
  std::uint32_t incomplete_ = 0;
  std::uint32_t malformed_ = 0;
  std::uint32_t resyncs_ = 0;
  std::uint32_t skipped_ = 0;
  std::uint32_t refused_io_ = 0;
};

}  // namespace concerto::fri::iiwa
