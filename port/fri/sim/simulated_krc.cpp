#include "fri/sim/simulated_krc.hpp"

#include <algorithm>
#include <cmath>

#include "fri/lwr4_codec.hpp"

namespace concerto::fri::lwr4 {
namespace {

// The offset (rad) of the measured from the commanded position: a stand-in for the
// tracking error, so that a remote side mirroring msrJntPos instead of the command shows.
constexpr double kTrackingOffset = 1e-4;

// A stranger's measurement: far off in its counter and in position, so a remote side that
// took it would both reflect an unknown counter and jump.
constexpr std::uint16_t kStrangerSequenceOffset = 20000;
constexpr float kStrangerPositionOffset = 0.5F;  // rad

constexpr std::uint16_t kAllDrives = (1u << kJoints) - 1u;

bool all_finite(const std::array<float, kJoints>& v) noexcept {
  return std::all_of(v.begin(), v.end(), [](float x) { return std::isfinite(x); });
}

// Serial-number order of two 16-bit counters: a is newer than b.
bool newer(std::uint16_t a, std::uint16_t b) noexcept { return static_cast<std::int16_t>(a - b) > 0; }

}  // namespace

Quality SimulatedKrc::quality_of(int score, const QualityModel& model) noexcept {
  const int level = std::clamp(score / std::max(1, model.ramp_step), 0, 3);
  return static_cast<Quality>(level);
}

UdpStatus SimulatedKrc::open(const SimulatedKrcConfig& config) noexcept {
  config_ = config;
  return link_.open(config.client_address, config.client_port, FaultyLink::kCapacity);
}

void SimulatedKrc::violation(std::uint32_t& counter, const char* what, std::uint16_t sequence) noexcept {
  record_violation(counter, report_.first_violation, "measurement", sequence, what);
}

void SimulatedKrc::observation(std::uint32_t& counter, const char* what, std::uint16_t sequence) noexcept {
  record_violation(counter, report_.first_observation, "measurement", sequence, what);
}

void SimulatedKrc::settle(Sent& record) noexcept {
  if (record.valid && !record.replied) ++report_.missing_replies;
  record.valid = false;
}

void SimulatedKrc::build(std::uint16_t sequence, State state, std::int64_t now_ns) noexcept {
  message_ = Measurement{};
  message_.header.send_sequence = sequence;
  message_.header.reflected_sequence = last_client_sequence_;
  message_.header.packet_size = static_cast<std::uint16_t>(kMeasurementSize);
  message_.header.datagram_id = kMeasurementId;
  message_.krl.integer[0] = static_cast<std::int32_t>(report_.messages);  // a KRL counter, for the eye
  // The KRL program hands the arm's inputs to the remote side ($FRI_TO_BOOL).
  message_.krl.boolean = config_.arm ? arm_sample_.inputs : 0;
  message_.timestamp = static_cast<float>(static_cast<double>(now_ns % 1'000'000'000'000) * 1e-9);
  message_.state = state;
  message_.quality = quality_of(score_, config_.quality);
  const float period_s = static_cast<float>(config_.send_period_ms) * 1e-3F;
  message_.desired_measurement_period = period_s;
  message_.desired_command_period = period_s;
  message_.safety_limits = 1.0F;
  const std::uint32_t due = report_.messages > 2 ? report_.messages - 2 : 0;
  message_.statistics.answer_rate =
      due > 0 ? 1.0F - static_cast<float>(unanswered_in_time_) / static_cast<float>(due) : 1.0F;
  message_.statistics.miss_rate = 1.0F - message_.statistics.answer_rate;
  message_.statistics.miss_counter = unanswered_in_time_;
  message_.power = kAllDrives;
  message_.control = ControlStrategy::kPosition;
  message_.temperature.fill(30.0F);
  const bool arm = config_.arm != nullptr;
  for (std::size_t k = 0; k < static_cast<std::size_t>(kJoints); ++k) {
    message_.measured_joint_position[k] =
        static_cast<float>(arm ? arm_sample_.measured_position[k] : commanded_[k] + kTrackingOffset);
    message_.commanded_joint_position[k] = static_cast<float>(krl_position_[k]);
    message_.commanded_joint_position_offset[k] = static_cast<float>(commanded_[k] - krl_position_[k]);
    message_.measured_joint_torque[k] = static_cast<float>(k);
    message_.estimated_external_joint_torque[k] =
        arm ? static_cast<float>(arm_sample_.external_torque[k]) : 0.1F * static_cast<float>(k);
    message_.gravity[k] = -static_cast<float>(k);
    message_.mass_matrix[k * kJoints + k] = 1.0F;
  }
  // An upright flange 0.8 m above the base, rows [R p]; an external wrench in the wire's
  // order Fx Fy Fz Tz Ty Tx (N, N m): the arm's, or a fixed one.
  message_.measured_cartesian_pose = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0.8F};
  message_.commanded_cartesian_pose = message_.measured_cartesian_pose;
  message_.estimated_external_tcp_wrench =
      arm ? tcp_wrench_to_wire_order(Eigen::Map<const Eigen::Matrix<double, 6, 1>>(arm_sample_.tcp_wrench.data()))
          : std::array<float, 6>{1.0F, 2.0F, 3.0F, 0.3F, 0.2F, 0.1F};
}

// Encodes message_ for `record` and sends it through the link's faults; garbled, it breaks
// what the decoder checks.
void SimulatedKrc::send_message(Sent& record) noexcept {
  if (encode_measurement(message_, bytes_.data(), bytes_.size()) != CodecStatus::kOk) return;
  std::size_t size = kMeasurementSize;
  record.delivered = !link_.corrupts();
  if (!record.delivered) {
    // FRI 1.0 carries no checksum (UDP's catches damage on a real link): a garbled payload
    // that still decodes would be another valid measurement, not damage a remote side can
    // see. So each garbling breaks what the decoder checks, and a few payload bytes too:
    // truncated, oversized, or its packetSize / datagramId hit.
    for (int i = 0; i < 3; ++i) {
      const auto at = 8 + static_cast<std::size_t>(link_.uniform() * static_cast<double>(kMeasurementSize - 8));
      bytes_[at] = static_cast<std::uint8_t>(bytes_[at] ^ 0x5Au);
    }
    const double how = link_.uniform();
    if (how < 1.0 / 3.0) {
      size = 1 + static_cast<std::size_t>(link_.uniform() * static_cast<double>(kMeasurementSize - 1));  // 1..915
    } else if (how < 2.0 / 3.0) {
      const std::size_t extra = 1 + static_cast<std::size_t>(link_.uniform() * 15.0);  // 1..15
      for (std::size_t i = 0; i < extra; ++i) bytes_[kMeasurementSize + i] = static_cast<std::uint8_t>(0xA5u + i);
      size = kMeasurementSize + extra;
    } else {
      const auto at = 4 + static_cast<std::size_t>(link_.uniform() * 4.0);  // 4..7
      bytes_[at] = static_cast<std::uint8_t>(bytes_[at] ^ (1u + static_cast<unsigned>(link_.uniform() * 254.0)));
    }
  }
  link_.send(bytes_.data(), size);
}

void SimulatedKrc::drain_replies(std::int64_t until_ns) noexcept {
  link_.drain(until_ns, [this](const std::uint8_t* data, std::size_t size, std::int64_t now_ns) {
    check_reply(data, size, now_ns);
  });
}

void SimulatedKrc::check_reply(const std::uint8_t* data, std::size_t size, std::int64_t now_ns) noexcept {
  ++report_.replies;
  if (data == nullptr) return violation(report_.undecodable_replies, "larger than any datagram", 0);
  if (decode_command(data, size, reply_) != CodecStatus::kOk) {
    return violation(report_.undecodable_replies, "not a 376-byte command datagram with id 0x1005", 0);
  }
  const std::uint16_t reflected = reply_.header.reflected_sequence;
  if (has_reply_ && reply_.header.send_sequence != static_cast<std::uint16_t>(last_client_sequence_ + 1)) {
    violation(report_.counter_violations, "sendSeqCount is not the last reply's + 1", reflected);
  }
  last_client_sequence_ = reply_.header.send_sequence;
  has_reply_ = true;

  Sent& record = history_[reflected % kHistory];
  if (!record.valid || record.sequence != reflected) {
    return violation(report_.reflect_violations, "reflects no measurement sent", reflected);
  }
  if (has_reflected_ && !newer(reflected, last_reflected_)) {
    observation(report_.stale_replies, "reflects a measurement not newer than the last reflected (a second answer)",
                reflected);
  } else {
    last_reflected_ = reflected;
    has_reflected_ = true;
  }
  if (!record.delivered) {
    observation(report_.garbled_answers, "answers a measurement that only arrived garbled", reflected);
  }
  record.replied = true;
  krl_outputs_ = reply_.krl.boolean;  // $FRI_FRM_BOOL: the KRL program sets the arm's outputs from it
  if (now_ns > record.due_ns + static_cast<std::int64_t>(config_.send_period_ms) * 1'000'000) ++report_.late_replies;

  if (!all_finite(reply_.joint_position)) {
    return violation(report_.field_violations, "a non-finite jntPos", reflected);
  }
  if (record.state != State::kCommand) {
    // Monitor mode commands nothing: what the remote side sends is noted, not checked.
    if (reply_.flags != config_.required_flags) {
      observation(report_.monitor_flag_differences, "monitor mode: cmdFlags are not the ones command mode needs",
                  reflected);
    }
    if (reply_.joint_position != record.mirror) {
      observation(report_.inexact_positions, "monitor mode: jntPos is not cmdJntPos + cmdJntPosFriOffset", reflected);
    }
    return;
  }
  // A reply to a command-mode measurement read after the KRC left command mode (it ran
  // late, or dropped out on the quality) moves nothing: the KRC ignores it, neither applies
  // nor checks it; the remote side sees monitor mode in the next measurement and restarts
  // from the mirror.
  if (state_ != State::kCommand) return;
  if (reply_.flags != config_.required_flags) {
    return violation(report_.field_violations, "command mode: cmdFlags are not the ones the control strategy needs",
                     reflected);
  }
  // Command mode: the KRC's limit check against the position it commands; a jump is not
  // applied and ends command mode.
  double delta = 0.0;
  for (std::size_t k = 0; k < static_cast<std::size_t>(kJoints); ++k) {
    delta = std::fmax(delta, std::abs(static_cast<double>(reply_.joint_position[k]) - commanded_[k]));
  }
  report_.max_command_delta = std::fmax(report_.max_command_delta, delta);
  if (delta > config_.max_axis_delta + kWireQuantization) {
    jump_in_command_ = true;
    return violation(report_.jump_violations, "command mode: an axis moved more than max_axis_delta", reflected);
  }
  for (std::size_t k = 0; k < static_cast<std::size_t>(kJoints); ++k) commanded_[k] = reply_.joint_position[k];
  ++report_.command_replies;
}

SimulatedKrcReport SimulatedKrc::run() noexcept {
  report_ = SimulatedKrcReport{};
  history_ = {};
  krl_position_ = config_.start_position;
  for (std::size_t k = 0; k < static_cast<std::size_t>(kJoints); ++k) {
    commanded_[k] = config_.start_position[k] + config_.start_fri_offset[k];
  }
  state_ = State::kMonitor;
  score_ = 0;
  krl_outputs_ = 0;
  jump_in_command_ = false;
  has_reply_ = false;
  has_reflected_ = false;
  unanswered_in_time_ = 0;
  last_client_sequence_ = 0;
  last_reflected_ = 0;

  const QualityModel& model = config_.quality;
  const int max_score = 3 * std::max(1, model.ramp_step);
  const std::int64_t period_ns = static_cast<std::int64_t>(config_.send_period_ms) * 1'000'000;
  const std::int64_t start_ns = FaultyLink::now_ns();
  link_.reset(config_.faults.network, start_ns);
  std::uint16_t sequence = config_.first_sequence;
  bool final_phase = false;
  int final_sent = 0;
  int command_sent = 0;
  std::int64_t index = 0;
  for (; index < config_.max_messages; ++index, sequence = static_cast<std::uint16_t>(sequence + 1)) {
    const std::int64_t due_ns = start_ns + index * period_ns;
    drain_replies(due_ns);
    // The reply to the measurement before the last was due a period ago: it counts for the
    // quality now (so a reply that is merely late is not missing).
    if (index >= 2) {
      const auto two_back = static_cast<std::uint16_t>(sequence - 2);
      const Sent& before = history_[two_back % kHistory];
      if (before.valid && before.sequence == two_back) {
        if (before.replied) {
          score_ = std::min(max_score, score_ + 1);
        } else {
          ++unanswered_in_time_;
          score_ = std::max(0, score_ - model.miss_penalty);
        }
      }
    }
    // The mode for this measurement.
    const Quality quality = quality_of(score_, model);
    if (!final_phase) {
      if (state_ == State::kCommand) {
        if (command_sent >= config_.command_messages) {
          state_ = State::kMonitor;
          final_phase = true;
        } else if (jump_in_command_ || quality < model.leave_command_below) {
          state_ = State::kMonitor;
          ++report_.command_drops;
        }
      } else if (quality == Quality::kPerfect) {
        if (report_.command_entries == 0) report_.messages_before_command = report_.messages;
        state_ = State::kCommand;
        ++report_.command_entries;
      }
    }
    jump_in_command_ = false;
    if (!final_phase && stop_.load(std::memory_order_relaxed)) {
      state_ = State::kMonitor;
      final_phase = true;
    }
    if (final_phase) {
      if (final_sent >= config_.final_monitor_messages) break;
      ++final_sent;
    }
    if (state_ == State::kCommand) {
      ++command_sent;
      ++report_.command_messages;
    }

    ++report_.messages;
    if (config_.arm)
      config_.arm->step(commanded_, krl_outputs_, static_cast<double>(config_.send_period_ms) * 1e-3, arm_sample_);
    build(sequence, state_, due_ns);
    Sent& record = history_[sequence % kHistory];
    settle(record);
    record = Sent{};
    record.sequence = sequence;
    record.valid = true;
    record.state = state_;
    for (std::size_t k = 0; k < static_cast<std::size_t>(kJoints); ++k) {
      // What a conforming remote side sends back in monitor mode, rounded as it must be.
      record.mirror[k] = static_cast<float>(static_cast<double>(message_.commanded_joint_position[k]) +
                                            static_cast<double>(message_.commanded_joint_position_offset[k]));
    }
    record.due_ns = due_ns;

    if (!link_.lose(index)) {
      if (link_.chance(config_.faults.delay)) {
        ++report_.delayed;
        drain_replies(FaultyLink::now_ns() + static_cast<std::int64_t>(config_.faults.delay_ms) * 1'000'000);
      }
      send_message(record);
      link_.mark_sent(FaultyLink::now_ns());
    }
    if (link_.chance(config_.faults.network.foreign)) {
      build(static_cast<std::uint16_t>(sequence + kStrangerSequenceOffset), State::kCommand, due_ns);
      for (float& q : message_.commanded_joint_position) q += kStrangerPositionOffset;
      for (float& q : message_.measured_joint_position) q += kStrangerPositionOffset;
      if (encode_measurement(message_, bytes_.data(), bytes_.size()) == CodecStatus::kOk) {
        link_.send_foreign(bytes_.data(), kMeasurementSize);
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

}  // namespace concerto::fri::lwr4
