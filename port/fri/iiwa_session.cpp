#include "fri/iiwa_session.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "fri/session_config_check.hpp"

namespace concerto::fri::iiwa {
namespace {

bool all_finite(const JointArray& values) noexcept {
  return std::all_of(values.begin(), values.end(), [](double x) { return std::isfinite(x); });
}

bool is_monitoring(SessionState s) noexcept {
  return s == SessionState::kMonitoringWait || s == SessionState::kMonitoringReady;
}

bool is_commanding(SessionState s) noexcept {
  return s == SessionState::kCommandingWait || s == SessionState::kCommandingActive;
}

// RobotInfo says the robot can move: safety NORMAL and every drive ACTIVE. Anything it
// does not say (no RobotInfo, no safety state, fewer drive states than joints) is no.
bool robot_ready(const MonitoringMessage& m) noexcept {
  if (!m.has_robot_info) return false;
  const RobotInfo& info = m.robot_info;
  if (!info.has_safety_state || info.safety_state != SafetyState::kNormal) return false;
  if (info.drive_state_count != kIiwaJointCount) return false;
  return std::all_of(info.drive_state.begin(), info.drive_state.end(),
                     [](DriveState d) { return d == DriveState::kActive; });
}

}  // namespace

ConfigStatus validate(const SessionConfig& config) noexcept {
  if (!valid_joint_limits(config.lower_limit, config.upper_limit)) return ConfigStatus::kBadLimits;
  for (std::size_t k = 0; k < kIiwaJointCount; ++k) {
    if (!std::isfinite(config.max_torque[k]) || config.max_torque[k] < 0.0) return ConfigStatus::kBadTorque;
  }
  if (!valid_step(config.max_step)) return ConfigStatus::kBadStep;
  if (!valid_loss_time(config.lost_after_ns)) return ConfigStatus::kBadLossTime;
  const auto bad_names = [](const std::array<const char*, kMaxBooleanIos>& names) {
    for (std::size_t i = 0; i < names.size(); ++i) {
      if (names[i] == nullptr) continue;
      const std::size_t n = std::strlen(names[i]);
      if (n == 0 || n > kMaxNameLength) return true;
      for (std::size_t j = 0; j < i; ++j)
        if (names[j] != nullptr && std::strcmp(names[i], names[j]) == 0) return true;
    }
    return false;
  };
  if (bad_names(config.boolean_outputs) || bad_names(config.boolean_inputs)) return ConfigStatus::kBadIoName;
  return ConfigStatus::kOk;
}

const char* to_string(ConfigStatus status) noexcept {
  switch (status) {
    case ConfigStatus::kOk: return "ok";
    case ConfigStatus::kBadLimits: return kBadLimitsReason;
    case ConfigStatus::kBadStep: return kBadStepReason;
    case ConfigStatus::kBadTorque: return "max_torque not finite or negative";
    case ConfigStatus::kBadLossTime: return kBadLossTimeReason;
    case ConfigStatus::kBadIoName: return "an IO name is empty, longer than 64 bytes, or given twice";
  }
  return "unknown";
}

const char* to_string(MessageNote note) noexcept {
  switch (note) {
    case MessageNote::kReplyDue: return "reply due";
    case MessageNote::kNoReplyDue: return "no reply due";
    case MessageNote::kStale: return "stale (duplicate or reordered)";
    case MessageNote::kIncomplete: return "incomplete (a field the session state needs is absent or not finite)";
    case MessageNote::kMalformed: return "malformed datagram";
  }
  return "unknown";
}

const char* to_string(IoStatus status) noexcept {
  switch (status) {
    case IoStatus::kOk: return "ok";
    case IoStatus::kNotConfigured: return "no boolean output configured at this index";
    case IoStatus::kNotListed: return "the controller lists no IO of this name";
    case IoStatus::kNotAnOutput: return "the controller lists this IO as an input";
    case IoStatus::kNotBoolean: return "the controller lists this IO with another type";
  }
  return "unknown";
}

const char* to_string(ReplyNote note) noexcept {
  switch (note) {
    case ReplyNote::kAsCommanded: return "as commanded";
    case ReplyNote::kMirrored: return "mirrored commandedJointPosition";
    case ReplyNote::kIpoPosition: return "ipoData.jointPosition";
    case ReplyNote::kHeld: return "held (no position command)";
    case ReplyNote::kStepClamped: return "step clamped";
    case ReplyNote::kLimitClamped: return "limit clamped";
    case ReplyNote::kTorqueClamped: return "torque clamped";
    case ReplyNote::kNotFinite: return "not finite, held";
    case ReplyNote::kNotDue: return "no reply due";
  }
  return "unknown";
}

MessageNote Session::on_datagram(const std::uint8_t* data, std::size_t size, std::int64_t now_ns) noexcept {
  last_decode_status_ = decode_monitoring(data, size, message_);
  if (last_decode_status_ != DecodeStatus::kOk) {
    ++malformed_;
    return MessageNote::kMalformed;  // the previous message's reply, if due, stays due
  }
  return on_monitoring(message_, now_ns);
}

MessageNote Session::on_monitoring(const MonitoringMessage& m, std::int64_t now_ns) noexcept {
  if (received_) {
    // Serial-number arithmetic on the 32-bit counter, so the wrap at 2^32 is no jump.
    const auto ahead = static_cast<std::int32_t>(m.header.sequence_counter - last_sequence_);
    if (ahead <= 0) {
      // A little behind is a duplicate or a reordered datagram, unless the controller was
      // silent for the loss limit: then it restarted and counts anew (a restarted controller's
      // counter means nothing against the old one's). A counter ahead goes on as before.
      if (static_cast<std::uint32_t>(-static_cast<std::int64_t>(ahead)) <= kReorderWindow && !connection_lost(now_ns)) {
        ++stale_;
        return MessageNote::kStale;
      }
      ++resyncs_;
      has_phase_ = false;  // a new count: a new phase
    }
  }
  if (reply_due_) ++skipped_;  // the last message's reply was never made
  reply_due_ = false;
  received_ = true;
  last_sequence_ = m.header.sequence_counter;
  last_receive_ns_ = now_ns;

  const MessageMonitorData& data = m.monitor_data;
  joint_state_.fields = 0;
  joint_state_.valid = m.has_monitor_data && data.has_measured_joint_position;
  joint_state_.stamp_ns = now_ns;
  if (joint_state_.valid) {
    joint_state_.position = data.measured_joint_position;
    joint_state_.fields |= kJointPosition;
  }
  if (m.has_monitor_data && data.has_measured_torque) {
    joint_state_.torque = data.measured_torque;
    joint_state_.fields |= kJointTorque;
  }
  if (m.has_monitor_data && data.has_external_torque) {
    joint_state_.external_torque = data.external_torque;
    joint_state_.fields |= kJointExternalTorque;
  }
  has_controller_time_ = m.has_monitor_data && data.has_timestamp;
  if (has_controller_time_) controller_time_ = data.timestamp;
  has_ipo_position_ = m.has_ipo_data && m.ipo_data.has_joint_position;
  if (has_ipo_position_) ipo_position_ = m.ipo_data.joint_position;
  // The robot's own command, where the controller (re)starts without a step: the IPO
  // position COMMANDING_ACTIVE replies continue from, else the commanded joint position.
  if (has_ipo_position_) {
    joint_state_.commanded_position = ipo_position_;
    joint_state_.fields |= kJointCommandedPosition;
  } else if (m.has_monitor_data && data.has_commanded_joint_position) {
    joint_state_.commanded_position = data.commanded_joint_position;
    joint_state_.fields |= kJointCommandedPosition;
  }
  client_command_mode_ =
      m.has_ipo_data && m.ipo_data.has_client_command_mode ? m.ipo_data.client_command_mode : ClientCommandMode::kNone;
  read_inputs(m);
  read_outputs(m);
  robot_ready_ = robot_ready(m);

  if (!m.has_connection_info) {
    ++incomplete_;
    return MessageNote::kIncomplete;
  }
  const ConnectionInfo& info = m.connection_info;
  session_state_ = info.session_state;
  quality_ = info.quality;
  // Absent or 0 keeps the last known value: 0 would mean "never reply" and a zero period.
  if (info.has_send_period && info.send_period > 0) {
    send_period_ms_ = info.send_period;
    has_send_period_ = true;
  }
  if (info.has_receive_multiplier && info.receive_multiplier > 0) receive_multiplier_ = info.receive_multiplier;

  // Leaving COMMANDING_ACTIVE ends the controller's command: the next time it starts from
  // the IPO position again.
  if (session_state_ != SessionState::kCommandingActive) commanding_ = false;
  if (session_state_ == SessionState::kIdle) {
    has_phase_ = false;  // the next session counts from its first message
    return MessageNote::kNoReplyDue;
  }

  // The phase counts every message of the controller's, complete or not.
  const bool due = due_in_phase(m.header.sequence_counter);
  bool source_ok = false;
  if (is_monitoring(session_state_)) {
    source_ok = m.has_monitor_data && data.has_commanded_joint_position && all_finite(data.commanded_joint_position);
    if (source_ok) mirror_position_ = data.commanded_joint_position;
  } else if (is_commanding(session_state_)) {
    source_ok = has_ipo_position_ && all_finite(ipo_position_);
  }  // else: a session state this version does not know: nothing safe to answer
  if (!source_ok) {
    ++incomplete_;
    return MessageNote::kIncomplete;
  }
  if (!due) return MessageNote::kNoReplyDue;
  reply_due_ = true;
  return MessageNote::kReplyDue;
}

// The first message after the start, IDLE, a resynchronization or a new multiplier n opens
// a window of n: its n-th message is due, then every n-th by sequenceCounter. A lost due
// message is not made up for by the next one (that would answer off the controller's
// phase); serial arithmetic, so the wrap at 2^32 is no jump.
bool Session::due_in_phase(std::uint32_t sequence) noexcept {
  const std::uint32_t n = receive_multiplier_;
  if (!has_phase_ || n != phase_multiplier_) {
    next_due_ = sequence + (n - 1);
    phase_multiplier_ = n;
    has_phase_ = true;
  }
  const auto passed = static_cast<std::int32_t>(sequence - next_due_);
  if (passed > 0) next_due_ += (static_cast<std::uint32_t>(passed) + n - 1) / n * n;
  if (sequence != next_due_) return false;
  next_due_ += n;
  return true;
}

namespace {

bool same_name(const char* name, const BoundedName& wire) noexcept {
  return std::strlen(name) == wire.length && std::memcmp(name, wire.chars.data(), wire.length) == 0;
}

}  // namespace

void Session::read_inputs(const MonitoringMessage& m) noexcept {
  input_seen_.fill(false);
  if (!m.has_monitor_data) return;
  const MessageMonitorData& data = m.monitor_data;
  for (std::size_t i = 0; i < kMaxBooleanIos; ++i) {
    const char* name = config_.boolean_inputs[i];
    if (name == nullptr) continue;
    for (std::size_t k = 0; k < data.read_io_request_count && k < data.read_io_request.size(); ++k) {
      const FriIOValue& io = data.read_io_request[k];
      if (!same_name(name, io.name) || !io.has_digital_value) continue;
      if (io.type != IOType::kBoolean && io.type != IOType::kDigital) continue;
      inputs_[i] = io.digital_value != 0;
      input_seen_[i] = true;
      break;
    }
  }
}

// What the message lists for each configured output, as KUKA's SDK looks an IO up before
// it writes one: by name; a boolean with a digital value; an output.
void Session::read_outputs(const MonitoringMessage& m) noexcept {
  for (std::size_t i = 0; i < kMaxBooleanIos; ++i) {
    const char* name = config_.boolean_outputs[i];
    IoStatus status = name == nullptr ? IoStatus::kNotConfigured : IoStatus::kNotListed;
    if (name != nullptr && m.has_monitor_data) {
      const MessageMonitorData& data = m.monitor_data;
      for (std::size_t k = 0; k < data.read_io_request_count && k < data.read_io_request.size(); ++k) {
        const FriIOValue& io = data.read_io_request[k];
        if (!same_name(name, io.name)) continue;
        status = io.type != IOType::kBoolean || !io.has_digital_value ? IoStatus::kNotBoolean
                 : io.direction != IODirection::kOutput              ? IoStatus::kNotAnOutput
                                                                      : IoStatus::kOk;
        break;
      }
    }
    output_status_[i] = status;
  }
}

IoStatus Session::set_boolean_output(std::size_t index, bool value) noexcept {
  if (index >= kMaxBooleanIos || config_.boolean_outputs[index] == nullptr) return IoStatus::kNotConfigured;
  outputs_[index] = value;
  const IoStatus status = output_status_[index];
  if (status != IoStatus::kOk) ++refused_io_;
  return status;
}

bool Session::boolean_input(std::size_t index, bool& value) const noexcept {
  if (index >= kMaxBooleanIos || !input_seen_[index]) return false;
  value = inputs_[index];
  return true;
}

// COMMANDING_ACTIVE: every configured boolean output the message answered lists, at its
// present value; the others never reach the wire.
void Session::add_outputs(MessageCommandData& data) const noexcept {
  for (std::size_t i = 0; i < kMaxBooleanIos && data.write_io_request_count < data.write_io_request.size(); ++i) {
    if (output_status_[i] != IoStatus::kOk) continue;
    const char* name = config_.boolean_outputs[i];
    FriIOValue& io = data.write_io_request[data.write_io_request_count++];
    io.name.length = std::strlen(name);
    std::memcpy(io.name.chars.data(), name, io.name.length);
    io.type = IOType::kBoolean;
    io.direction = IODirection::kOutput;
    io.has_digital_value = true;
    io.digital_value = outputs_[i] ? 1 : 0;
  }
}

ReplyNote Session::make_reply(const JointCommand<kJoints>& desired, CommandMessage& out) noexcept {
  if (!reply_due_) return ReplyNote::kNotDue;
  reply_due_ = false;

  out = CommandMessage{};
  out.header.message_identifier = kCommandMessageId;
  out.header.sequence_counter = own_sequence_++;  // wraps at 2^32, as the controller's
  out.header.reflected_sequence_counter = last_sequence_;
  out.has_command_data = true;
  MessageCommandData& data = out.command_data;

  torque_.fill(0.0);
  ReplyNote note = ReplyNote::kMirrored;
  if (is_monitoring(session_state_)) {
    sent_position_ = mirror_position_;
  } else if (session_state_ == SessionState::kCommandingWait) {
    sent_position_ = ipo_position_;
    note = ReplyNote::kIpoPosition;
  } else {
    note = command_active(desired);
    add_outputs(data);
  }
  data.has_joint_position = true;
  data.joint_position = sent_position_;
  add_mode_fields(data);

  ++replies_;
  if (note >= ReplyNote::kStepClamped) ++faults_;
  return note;
}

ReplyNote Session::command_active(const JointCommand<kJoints>& desired) noexcept {
  if (!commanding_) {
    sent_position_ = ipo_position_;  // start exactly where the interpolator holds the arm
    commanding_ = true;
  }
  const bool torque_mode = client_command_mode_ == ClientCommandMode::kTorque;
  const bool moves = desired.mode == CommandMode::kPosition;
  const bool pushes = torque_mode && (desired.mode == CommandMode::kPosition || desired.mode == CommandMode::kTorque);
  if ((moves && !all_finite(desired.position)) || (pushes && !all_finite(desired.torque))) {
    return ReplyNote::kNotFinite;  // position held, torque zero
  }
  ReplyNote note = moves ? ReplyNote::kAsCommanded : ReplyNote::kHeld;
  if (moves) {
    for (std::size_t k = 0; k < kIiwaJointCount; ++k) {
      const double previous = sent_position_[k];
      // A joint already beyond a limit (the robot's own start position may be) may stay
      // or move back, never further out; clamping it onto the limit would be a jump.
      const double lower = std::min(config_.lower_limit[k], previous);
      const double upper = std::max(config_.upper_limit[k], previous);
      double q = desired.position[k];
      if (q < lower || q > upper) {
        q = std::clamp(q, lower, upper);
        note = std::max(note, ReplyNote::kLimitClamped);
      }
      const double step = q - previous;
      if (std::abs(step) > config_.max_step) {
        q = previous + std::copysign(config_.max_step, step);
        // The sum rounds and may land an ulp beyond the step: back off toward the
        // previous position until the difference, as anyone computes it, is within it.
        while (std::abs(q - previous) > config_.max_step) q = std::nextafter(q, previous);
        note = std::max(note, ReplyNote::kStepClamped);
      }
      sent_position_[k] = q;
    }
  }
  if (pushes) {
    for (std::size_t k = 0; k < kIiwaJointCount; ++k) {
      const double limit = config_.max_torque[k];
      torque_[k] = std::clamp(desired.torque[k], -limit, limit);
      if (torque_[k] != desired.torque[k]) note = std::max(note, ReplyNote::kTorqueClamped);
    }
  }
  return note;
}

// Every commanding message carries every field its client command mode needs: TORQUE a
// jointTorque, WRENCH a six-element Cartesian wrench (zero: JointCommand carries none).
void Session::add_mode_fields(MessageCommandData& data) const noexcept {
  if (!is_commanding(session_state_)) return;
  if (client_command_mode_ == ClientCommandMode::kTorque) {
    data.has_joint_torque = true;
    data.joint_torque = torque_;
  } else if (client_command_mode_ == ClientCommandMode::kWrench) {
    data.has_cartesian_wrench_feed_forward = true;
    data.cartesian_wrench_feed_forward.element.fill(0.0);
    data.cartesian_wrench_feed_forward.element_count = kCartesianVectorCapacity;
  }
}

bool Session::connection_lost(std::int64_t now_ns) const noexcept {
  if (!received_) return true;
  return now_ns - last_receive_ns_ > config_.lost_after_ns;
}

}  // namespace concerto::fri::iiwa
