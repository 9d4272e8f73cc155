#include "fri/sim/simulated_sunrise.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <iterator>

#include "fri/iiwa_codec.hpp"

namespace concerto::fri {
namespace {

constexpr SessionState kWalk[] = {SessionState::kMonitoringWait, SessionState::kMonitoringReady,
                                  SessionState::kCommandingWait, SessionState::kCommandingActive,
                                  SessionState::kIdle};

bool is_commanding(SessionState s) noexcept {
  return s == SessionState::kCommandingWait || s == SessionState::kCommandingActive;
}

bool all_finite(const JointValues& v) noexcept {
  for (double x : v) {
    if (!std::isfinite(x)) return false;
  }
  return true;
}

// The offset (rad) of the measured from the commanded position: a stand-in for the
// tracking error, so that a client mirroring the wrong field shows.
constexpr double kTrackingOffset = 1e-4;

// A stranger's message: far ahead in its counter and far off in position, so a client that
// took it would both reflect an unknown counter and jump.
constexpr std::uint32_t kStrangerSequenceOffset = 100000;
constexpr double kStrangerPositionOffset = 0.5;  // rad

}  // namespace

namespace {

void set_name(BoundedName& name, const char* text) noexcept {
  name.length = std::min(std::strlen(text), name.chars.size());
  std::memcpy(name.chars.data(), text, name.length);
}

bool same_name(const char* text, const BoundedName& name) noexcept {
  return std::strlen(text) == name.length && std::memcmp(text, name.chars.data(), name.length) == 0;
}

}  // namespace

void SimulatedSunrise::add_io(MessageMonitorData& data) const noexcept {
  data.read_io_request_count = 0;
  const auto add = [&](const char* name, IODirection direction, bool value) {
    if (name == nullptr || data.read_io_request_count >= data.read_io_request.size()) return;
    FriIOValue& io = data.read_io_request[data.read_io_request_count++];
    set_name(io.name, name);
    io.type = IOType::kBoolean;
    io.direction = direction;
    io.has_digital_value = true;
    io.digital_value = value ? 1 : 0;
  };
  for (std::size_t i = 0; i < config_.boolean_inputs.size(); ++i)
    add(config_.boolean_inputs[i], IODirection::kInput, ((arm_sample_.inputs >> i) & 1u) != 0);
  for (std::size_t i = 0; i < config_.boolean_outputs.size(); ++i)
    add(config_.boolean_outputs[i], IODirection::kOutput, ((outputs_ >> i) & 1u) != 0);
}

SimulatedSunrise::IoWrites SimulatedSunrise::apply_io(const MessageCommandData& command, SessionState state) noexcept {
  if (command.write_io_request_count == 0) return IoWrites::kApplied;
  std::uint16_t outputs = outputs_;
  for (std::size_t k = 0; k < command.write_io_request_count && k < command.write_io_request.size(); ++k) {
    const FriIOValue& io = command.write_io_request[k];
    std::size_t i = 0;
    while (i < config_.boolean_outputs.size() &&
           (config_.boolean_outputs[i] == nullptr || !same_name(config_.boolean_outputs[i], io.name)))
      ++i;
    if (i == config_.boolean_outputs.size() || io.type != IOType::kBoolean || io.direction != IODirection::kOutput ||
        !io.has_digital_value || io.digital_value > 1)
      return IoWrites::kRefused;
    outputs = static_cast<std::uint16_t>(io.digital_value ? outputs | (1u << i) : outputs & ~(1u << i));
  }
  outputs_ = outputs;
  return state == SessionState::kCommandingActive ? IoWrites::kApplied : IoWrites::kAppliedOutsideActive;
}

bool SimulatedSunrise::due(const Sent& record) const noexcept {
  if (!record.valid || record.state == SessionState::kIdle || origin_index_ < 0 || record.index < origin_index_)
    return false;
  const auto n = static_cast<std::int64_t>(config_.receive_multiplier);
  return (record.index - origin_index_) % n == n - 1;
}

std::int64_t SimulatedSunrise::window_of(const Sent& record) const noexcept {
  if (origin_index_ < 0 || record.index < origin_index_) return -1;
  return (record.index - origin_index_) / static_cast<std::int64_t>(config_.receive_multiplier);
}

bool SimulatedSunrise::window_answered(std::int64_t window) const noexcept {
  return window >= 0 && answered_windows_[static_cast<std::size_t>(window) % kHistory] == window + 1;
}

void SimulatedSunrise::settle(Sent& record) noexcept {
  if (due(record) && !window_answered(window_of(record))) ++report_.missing_replies;
  record.valid = false;
}

UdpStatus SimulatedSunrise::open(const SimulatedSunriseConfig& config) noexcept {
  config_ = config;
  return link_.open(config.client_address, config.client_port, kMaxDatagramSize);
}

void SimulatedSunrise::violation(std::uint32_t& counter, const char* what, std::uint32_t sequence) noexcept {
  record_violation(counter, report_.first_violation, "monitoring message", sequence, what);
}

void SimulatedSunrise::observation(std::uint32_t& counter, const char* what, std::uint32_t sequence) noexcept {
  record_violation(counter, report_.first_observation, "monitoring message", sequence, what);
}

void SimulatedSunrise::build(std::uint32_t sequence, SessionState state) noexcept {
  message_ = MonitoringMessage{};
  message_.header = {kMonitoringMessageId, sequence, last_client_sequence_};
  message_.has_robot_info = true;
  RobotInfo& robot = message_.robot_info;
  robot.has_number_of_joints = true;
  robot.number_of_joints = static_cast<std::int32_t>(kIiwaJointCount);
  robot.has_safety_state = true;
  robot.drive_state.fill(DriveState::kActive);
  robot.drive_state_count = kIiwaJointCount;
  robot.has_operation_mode = true;
  robot.has_control_mode = true;
  message_.has_monitor_data = true;
  MessageMonitorData& data = message_.monitor_data;
  data.has_measured_joint_position = data.has_measured_torque = data.has_commanded_joint_position = true;
  data.has_commanded_torque = data.has_external_torque = data.has_timestamp = true;
  for (std::size_t k = 0; k < kIiwaJointCount; ++k) {
    data.measured_joint_position[k] = config_.arm ? arm_sample_.measured_position[k] : commanded_[k] + kTrackingOffset;
    data.commanded_joint_position[k] = commanded_[k];
    data.external_torque[k] = config_.arm ? arm_sample_.external_torque[k] : 0.0;
  }
  add_io(data);
  const std::int64_t now = FaultyLink::now_ns();
  data.timestamp = {static_cast<std::uint32_t>(now / 1'000'000'000), static_cast<std::uint32_t>(now % 1'000'000'000)};
  message_.has_connection_info = true;
  ConnectionInfo& info = message_.connection_info;
  info.session_state = state;
  // A late or missing reply lowers the quality: one due message in a row not answered
  // within two periods GOOD, two FAIR, three or more POOR (the simulation's model of the
  // controller's supervision).
  info.quality = consecutive_unanswered_ == 0   ? ConnectionQuality::kExcellent
                 : consecutive_unanswered_ == 1 ? ConnectionQuality::kGood
                 : consecutive_unanswered_ == 2 ? ConnectionQuality::kFair
                                                : ConnectionQuality::kPoor;
  info.has_send_period = info.has_receive_multiplier = true;
  info.send_period = config_.send_period_ms;
  info.receive_multiplier = config_.receive_multiplier;
  if (is_commanding(state)) {
    message_.has_ipo_data = true;
    MessageIpoData& ipo = message_.ipo_data;
    ipo.has_joint_position = ipo.has_client_command_mode = ipo.has_overlay_type = ipo.has_tracking_performance = true;
    ipo.joint_position = ipo_;
    ipo.client_command_mode = config_.command_mode;
    ipo.overlay_type = OverlayType::kJoint;
    ipo.tracking_performance = 1.0;
  }
}

// Encodes message_ for `record` and sends it through the link's faults; garbled, it is
// changed until it no longer decodes.
void SimulatedSunrise::send_message(Sent& record) noexcept {
  const EncodeResult encoded = encode_monitoring(message_, bytes_.data(), bytes_.size());
  if (!encoded.ok()) return;
  std::size_t size = encoded.size;
  record.delivered = !link_.corrupts();
  if (!record.delivered) {
    // Garbled until it no longer decodes: Sunrise FRI carries no checksum (UDP's catches
    // damage on a real link), so a change that still decodes would be another valid
    // message, not corruption a client can see.
    for (int attempt = 0; attempt < 8; ++attempt) {
      const auto at = static_cast<std::size_t>(link_.uniform() * static_cast<double>(size));
      bytes_[at] = static_cast<std::uint8_t>(bytes_[at] ^ (1u + static_cast<unsigned>(link_.uniform() * 255.0)));
      if (decode_monitoring(bytes_.data(), size, message_) != DecodeStatus::kOk) break;
      if (attempt == 7) size = 1;  // a lone tag: truncated
    }
  }
  link_.send(bytes_.data(), size);
}

void SimulatedSunrise::drain_replies(std::int64_t until_ns) noexcept {
  link_.drain(until_ns, [this](const std::uint8_t* data, std::size_t size, std::int64_t now_ns) {
    check_reply(data, size, now_ns);
  });
}

void SimulatedSunrise::check_reply(const std::uint8_t* data, std::size_t size, std::int64_t now_ns) noexcept {
  ++report_.replies;
  if (data == nullptr) return violation(report_.undecodable_replies, "larger than a datagram", 0);
  if (decode_command(data, size, reply_) != DecodeStatus::kOk) {
    return violation(report_.undecodable_replies, "not a command message", 0);
  }
  const std::uint32_t reflected = reply_.header.reflected_sequence_counter;
  const std::uint32_t expected_counter = has_reply_ ? last_client_sequence_ + 1 : 0;
  if (reply_.header.sequence_counter != expected_counter) {
    violation(report_.counter_violations, "sequenceCounter is not the last reply's + 1 (from 0)", reflected);
  }
  last_client_sequence_ = reply_.header.sequence_counter;
  has_reply_ = true;

  Sent& record = history_[reflected % kHistory];
  if (!record.valid || record.sequence != reflected) {
    return violation(report_.reflect_violations, "reflects no message sent", reflected);
  }
  if (has_reflected_ && static_cast<std::int32_t>(reflected - last_reflected_) <= 0) {
    observation(report_.stale_replies, "reflects a message older than or equal to the last reflected", reflected);
  } else {
    last_reflected_ = reflected;
    has_reflected_ = true;
  }
  if (!record.delivered) {
    observation(report_.garbled_answers, "answers a message that only arrived garbled", reflected);
  }
  record.replied = true;
  if (const std::int64_t window = window_of(record); window >= 0) {
    answered_windows_[static_cast<std::size_t>(window) % kHistory] = window + 1;
    if (config_.receive_multiplier > 1 && !due(record)) {
      observation(report_.off_phase_replies, "not the last message of its receiveMultiplier window", reflected);
    }
  }
  if (now_ns > record.sent_ns + static_cast<std::int64_t>(config_.send_period_ms) * 1'000'000) {
    ++report_.late_replies;
  }
  if (record.state == SessionState::kIdle) return violation(report_.idle_replies, "a reply in IDLE", reflected);

  const MessageCommandData& command = reply_.command_data;
  if (!reply_.has_command_data || !command.has_joint_position || !all_finite(command.joint_position)) {
    return violation(report_.field_violations, "no finite jointPosition", reflected);
  }
  if (is_commanding(record.state)) {
    if (config_.command_mode == ClientCommandMode::kTorque &&
        (!command.has_joint_torque || !all_finite(command.joint_torque))) {
      return violation(report_.field_violations, "TORQUE mode without a finite jointTorque", reflected);
    }
    if (config_.command_mode == ClientCommandMode::kWrench &&
        (!command.has_cartesian_wrench_feed_forward ||
         command.cartesian_wrench_feed_forward.element_count != kCartesianVectorCapacity)) {
      return violation(report_.field_violations, "WRENCH mode without a six-element wrench", reflected);
    }
  }
  switch (apply_io(command, record.state)) {
    case IoWrites::kApplied: break;
    case IoWrites::kAppliedOutsideActive:
      observation(report_.io_writes_outside_active, "writes IO outside COMMANDING_ACTIVE", reflected);
      break;
    case IoWrites::kRefused:
      return violation(report_.field_violations, "writes IO to no configured boolean output, or a non-boolean value",
                       reflected);
  }
  // The largest axis distance of the reply's position from `to`, rad.
  const auto distance = [&command](const std::array<double, kIiwaJointCount>& to) {
    double delta = 0.0;
    for (std::size_t k = 0; k < kIiwaJointCount; ++k) delta = std::fmax(delta, std::abs(command.joint_position[k] - to[k]));
    return delta;
  };
  switch (record.state) {
    case SessionState::kMonitoringWait:
    case SessionState::kMonitoringReady:
      if (command.joint_position != record.mirror) {
        observation(report_.inexact_positions, "monitoring: not the mirrored commandedJointPosition", reflected);
      }
      break;
    case SessionState::kCommandingWait:
      if (distance(record.ipo) > config_.max_axis_delta) {
        violation(report_.position_violations, "COMMANDING_WAIT: further than max_axis_delta from ipoData.jointPosition",
                  reflected);
      } else if (command.joint_position != record.ipo) {
        observation(report_.inexact_positions, "COMMANDING_WAIT: not exactly ipoData.jointPosition", reflected);
      }
      break;
    case SessionState::kCommandingActive: {
      // The controller's jump check ("illegal axis delta") against its commanded position:
      // a command that fails it is not applied.
      const double delta = distance(commanded_);
      report_.max_active_delta = std::fmax(report_.max_active_delta, delta);
      if (delta > config_.max_axis_delta) {
        violation(report_.jump_violations, "COMMANDING_ACTIVE: an axis moved more than max_axis_delta", reflected);
      } else {
        commanded_ = command.joint_position;
        ++report_.active_replies;
      }
      break;
    }
    case SessionState::kIdle: break;
  }
}

SimulatedSunriseReport SimulatedSunrise::run() noexcept {
  report_ = SimulatedSunriseReport{};
  history_ = {};
  commanded_ = config_.start_position;
  ipo_ = config_.start_position;
  answered_windows_ = {};
  origin_index_ = -1;
  has_reply_ = false;
  last_client_sequence_ = 0;
  last_reflected_ = 0;
  has_reflected_ = false;
  consecutive_unanswered_ = 0;
  outputs_ = 0;

  const std::int64_t period_ns = static_cast<std::int64_t>(config_.send_period_ms) * 1'000'000;
  const std::int64_t start_ns = FaultyLink::now_ns();
  link_.reset(config_.faults, start_ns);
  std::uint32_t sequence = config_.first_sequence;
  std::int64_t index = 0;
  SessionState previous_state = kWalk[0];
  for (std::size_t phase = 0; phase < std::size(kWalk); ++phase) {
    const SessionState state = kWalk[phase];
    for (int n = 0; n < config_.messages_per_state[phase]; ++n, ++index, ++sequence) {
      if (state != SessionState::kIdle && stop_.load(std::memory_order_relaxed)) break;
      drain_replies(start_ns + index * period_ns);
      // Leaving commanding, the robot holds where it was commanded: that is the
      // interpolator's position from now on.
      if (previous_state == SessionState::kCommandingActive && state != SessionState::kCommandingActive) {
        ipo_ = commanded_;
      }
      previous_state = state;
      // The quality: the message before the last was due a reply two periods ago.
      if (index >= 2) {
        const Sent& before = history_[(sequence - 2) % kHistory];
        if (before.valid && before.sequence == sequence - 2 && due(before)) {
          consecutive_unanswered_ = window_answered(window_of(before)) ? 0 : consecutive_unanswered_ + 1;
        }
      }
      ++report_.messages;
      if (config_.arm)
        config_.arm->step(commanded_, outputs_, static_cast<double>(config_.send_period_ms) * 1e-3, arm_sample_);
      build(sequence, state);
      Sent& record = history_[sequence % kHistory];
      settle(record);
      record = Sent{};
      record.sequence = sequence;
      record.index = index;
      record.valid = true;
      record.state = state;
      record.mirror = message_.monitor_data.commanded_joint_position;
      record.ipo = ipo_;
      record.sent_ns = FaultyLink::now_ns();

      if (!link_.lose(index)) {
        send_message(record);
        link_.mark_sent(record.sent_ns);
        if (origin_index_ < 0 && record.delivered) origin_index_ = index;
      }
      if (link_.chance(config_.faults.foreign)) {
        build(sequence + kStrangerSequenceOffset, SessionState::kCommandingWait);
        for (double& q : message_.ipo_data.joint_position) q += kStrangerPositionOffset;
        const EncodeResult encoded = encode_monitoring(message_, bytes_.data(), bytes_.size());
        if (encoded.ok()) link_.send_foreign(bytes_.data(), encoded.size);
      }
    }
  }
  link_.flush();
  drain_replies(start_ns + (index + 1) * period_ns);
  for (Sent& record : history_) settle(record);
  static_cast<NetworkCounters&>(report_) = link_.counters();
  report_.final_position = commanded_;
  return report_;
}

}  // namespace concerto::fri
