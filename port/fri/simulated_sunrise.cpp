#include "fri/simulated_sunrise.hpp"

#include <cmath>
#include <cstdio>
#include <ctime>
#include <iterator>

#include "fri/iiwa_codec.hpp"

namespace concerto::fri {
namespace {

std::int64_t monotonic_ns() noexcept {
  timespec t{};
  clock_gettime(CLOCK_MONOTONIC, &t);
  return static_cast<std::int64_t>(t.tv_sec) * 1'000'000'000 + t.tv_nsec;
}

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

UdpStatus SimulatedSunrise::open(const SimulatedSunriseConfig& config) noexcept {
  config_ = config;
  UdpConfig udp;
  udp.bind_address = "127.0.0.1";
  udp.bind_port = 0;
  udp.controller_address = config.client_address;  // replies are accepted from the client only
  udp.controller_port = config.client_port;
  if (const UdpStatus status = endpoint_.open(udp); status != UdpStatus::kOk) return status;
  return stranger_.open(udp);
}

double SimulatedSunrise::uniform() noexcept {
  // splitmix64: small, seedable, the same sequence on every platform.
  std::uint64_t z = (rng_state_ += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  z ^= z >> 31;
  return static_cast<double>(z >> 11) * 0x1.0p-53;
}

void SimulatedSunrise::violation(std::uint32_t& counter, const char* what, std::uint32_t sequence) noexcept {
  ++counter;
  if (report_.first_violation[0] == '\0') {
    std::snprintf(report_.first_violation.data(), report_.first_violation.size(),
                  "reply to monitoring message %u: %s", sequence, what);
  }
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
    data.measured_joint_position[k] = commanded_[k] + kTrackingOffset;
    data.commanded_joint_position[k] = commanded_[k];
  }
  const std::int64_t now = monotonic_ns();
  data.timestamp = {static_cast<std::uint32_t>(now / 1'000'000'000), static_cast<std::uint32_t>(now % 1'000'000'000)};
  message_.has_connection_info = true;
  ConnectionInfo& info = message_.connection_info;
  info.session_state = state;
  // A late or missing reply lowers the quality: one missed reply in a row GOOD, two FAIR,
  // three or more POOR (the simulation's model of the controller's supervision).
  info.quality = consecutive_missing_ == 0   ? ConnectionQuality::kExcellent
                 : consecutive_missing_ == 1 ? ConnectionQuality::kGood
                 : consecutive_missing_ == 2 ? ConnectionQuality::kFair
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

void SimulatedSunrise::send_datagram(const std::uint8_t* data, std::size_t size) noexcept {
  if (endpoint_.send_to_controller(data, size) == UdpStatus::kOk) ++report_.sent;
}

// Encodes message_ for `record`, then applies the faults that change or multiply it.
void SimulatedSunrise::send_message(Sent& record) noexcept {
  const EncodeResult encoded = encode_monitoring(message_, bytes_.data(), bytes_.size());
  if (!encoded.ok()) return;
  std::size_t size = encoded.size;
  record.delivered = true;
  if (uniform() < config_.faults.corrupt) {
    // Garbled until it no longer decodes: Sunrise FRI carries no checksum (UDP's catches
    // damage on a real link), so a change that still decodes would be another valid
    // message, not corruption a client can see.
    ++report_.corrupted;
    record.delivered = false;
    for (int attempt = 0; attempt < 8; ++attempt) {
      const auto at = static_cast<std::size_t>(uniform() * static_cast<double>(size));
      bytes_[at] = static_cast<std::uint8_t>(bytes_[at] ^ (1u + static_cast<unsigned>(uniform() * 255.0)));
      if (decode_monitoring(bytes_.data(), size, message_) != DecodeStatus::kOk) break;
      if (attempt == 7) size = 1;  // a lone tag: truncated
    }
  }
  const bool had_held = held_size_ > 0;
  if (!had_held && uniform() < config_.faults.reorder) {
    ++report_.reordered;
    held_ = bytes_;
    held_size_ = size;
  } else {
    send_datagram(bytes_.data(), size);
    if (uniform() < config_.faults.duplicate) {
      ++report_.duplicated;
      send_datagram(bytes_.data(), size);
    }
  }
  if (had_held) {
    send_datagram(held_.data(), held_size_);
    held_size_ = 0;
  }
}

void SimulatedSunrise::drain_replies(std::int64_t until_ns) noexcept {
  for (;;) {
    const std::int64_t now = monotonic_ns();
    if (now >= until_ns) return;
    const auto timeout_ms = static_cast<int>((until_ns - now + 999'999) / 1'000'000);
    std::size_t size = 0;
    const UdpStatus status = endpoint_.receive(received_.data(), received_.size(), size, timeout_ms);
    if (status == UdpStatus::kOk) {
      check_reply(received_.data(), size, monotonic_ns());
    } else if (status == UdpStatus::kTruncated) {
      ++report_.replies;
      violation(report_.undecodable_replies, "larger than a datagram", 0);
    } else if (status != UdpStatus::kTimeout) {
      return;
    }
  }
}

void SimulatedSunrise::check_reply(const std::uint8_t* data, std::size_t size, std::int64_t now_ns) noexcept {
  ++report_.replies;
  if (decode_command(data, size, reply_) != DecodeStatus::kOk) {
    return violation(report_.undecodable_replies, "not a command message", 0);
  }
  const std::uint32_t reflected = reply_.header.reflected_sequence_counter;
  const std::uint32_t expected_counter = has_reply_ ? last_client_sequence_ + 1 : 0;
  if (reply_.header.sequence_counter != expected_counter) {
    violation(report_.counter_violations, "sequenceCounter is not the last reply's + 1 (from 0)", reflected);
  }
  last_client_sequence_ = reply_.header.sequence_counter;
  const bool first = !has_reply_;
  has_reply_ = true;

  Sent& record = history_[reflected % kHistory];
  if (!record.valid || record.sequence != reflected) {
    return violation(report_.reflect_violations, "reflects no message sent", reflected);
  }
  if (!first && static_cast<std::int32_t>(reflected - last_reflected_) <= 0) {
    return violation(report_.reflect_violations, "reflects a message older than or equal to the last reflected",
                     reflected);
  }
  last_reflected_ = reflected;
  if (!record.delivered) {
    return violation(report_.reflect_violations, "answers a message that only arrived garbled", reflected);
  }
  record.replied = true;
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
  switch (record.state) {
    case SessionState::kMonitoringWait:
    case SessionState::kMonitoringReady:
      if (command.joint_position != record.mirror) {
        violation(report_.position_violations, "monitoring: not the mirrored commandedJointPosition", reflected);
      }
      break;
    case SessionState::kCommandingWait:
      if (command.joint_position != record.ipo) {
        violation(report_.position_violations, "COMMANDING_WAIT: not exactly ipoData.jointPosition", reflected);
      }
      break;
    case SessionState::kCommandingActive: {
      // The controller's jump check ("illegal axis delta") against its commanded position:
      // a command that fails it is not applied.
      double delta = 0.0;
      for (std::size_t k = 0; k < kIiwaJointCount; ++k) {
        delta = std::fmax(delta, std::abs(command.joint_position[k] - commanded_[k]));
      }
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
  rng_state_ = config_.faults.seed;
  commanded_ = config_.start_position;
  ipo_ = config_.start_position;
  has_reply_ = false;
  last_client_sequence_ = 0;
  last_reflected_ = 0;
  consecutive_missing_ = 0;
  held_size_ = 0;

  const std::int64_t period_ns = static_cast<std::int64_t>(config_.send_period_ms) * 1'000'000;
  const std::int64_t start_ns = monotonic_ns();
  std::uint32_t sequence = config_.first_sequence;
  int burst_left = 0;
  bool burst_end_pending = false;
  std::int64_t last_sent_ns = start_ns;
  std::int64_t index = 0;
  SessionState previous_state = kWalk[0];
  for (std::size_t phase = 0; phase < std::size(kWalk); ++phase) {
    const SessionState state = kWalk[phase];
    for (int n = 0; n < config_.messages_per_state[phase]; ++n, ++index, ++sequence) {
      drain_replies(start_ns + index * period_ns);
      // Leaving commanding, the robot holds where it was commanded: that is the
      // interpolator's position from now on.
      if (previous_state == SessionState::kCommandingActive && state != SessionState::kCommandingActive) {
        ipo_ = commanded_;
      }
      previous_state = state;
      // Missing replies, one period late (so a late reply is not counted missing), when
      // every message is due one (receiveMultiplier 1).
      if (config_.receive_multiplier == 1 && index >= 2) {
        const Sent& before = history_[(sequence - 2) % kHistory];
        if (before.valid && before.sequence == sequence - 2 && before.state != SessionState::kIdle) {
          if (before.replied) {
            consecutive_missing_ = 0;
          } else {
            ++report_.missing_replies;
            ++consecutive_missing_;
          }
        }
      }
      ++report_.messages;
      build(sequence, state);
      Sent& record = history_[sequence % kHistory];
      record = Sent{};
      record.sequence = sequence;
      record.valid = true;
      record.state = state;
      record.mirror = message_.monitor_data.commanded_joint_position;
      record.ipo = ipo_;
      record.sent_ns = monotonic_ns();

      const SimulatedFaults& faults = config_.faults;
      if (faults.burst_every > 0 && index > 0 && index % faults.burst_every == 0 && faults.burst_length > 0) {
        burst_left = faults.burst_length;
        if (report_.bursts < SimulatedSunriseReport::kMaxBursts) report_.burst_begin_ns[report_.bursts] = last_sent_ns;
        ++report_.bursts;
        burst_end_pending = true;
      }
      if (burst_left > 0 || uniform() < faults.loss) {
        if (burst_left > 0) --burst_left;
        ++report_.lost;
      } else {
        send_message(record);
        last_sent_ns = record.sent_ns;
        if (burst_end_pending && burst_left == 0) {
          if (report_.bursts <= SimulatedSunriseReport::kMaxBursts) {
            report_.burst_end_ns[report_.bursts - 1] = last_sent_ns;
          }
          burst_end_pending = false;
        }
      }
      if (uniform() < faults.foreign) {
        build(sequence + kStrangerSequenceOffset, SessionState::kCommandingWait);
        for (double& q : message_.ipo_data.joint_position) q += kStrangerPositionOffset;
        const EncodeResult encoded = encode_monitoring(message_, bytes_.data(), bytes_.size());
        if (encoded.ok() && stranger_.send_to_controller(bytes_.data(), encoded.size) == UdpStatus::kOk) {
          ++report_.foreign;
        }
      }
    }
  }
  if (held_size_ > 0) {
    send_datagram(held_.data(), held_size_);
    held_size_ = 0;
  }
  drain_replies(start_ns + (index + 1) * period_ns);
  report_.final_position = commanded_;
  return report_;
}

}  // namespace concerto::fri
