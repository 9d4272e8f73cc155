#include "fri/lwr4_session.hpp"

#include "fri/session_config_check.hpp"

#include <algorithm>
#include <cmath>

namespace concerto::fri::lwr4 {

ConfigStatus validate(const SessionConfig& config) noexcept {
  if (!valid_joint_limits(config.lower_limit, config.upper_limit)) return ConfigStatus::kBadLimits;
  if (!valid_step(config.max_step)) return ConfigStatus::kBadStep;
  if (!valid_loss_time(config.lost_after_ns)) return ConfigStatus::kBadLossTime;
  return ConfigStatus::kOk;
}

const char* to_string(ConfigStatus status) noexcept {
  switch (status) {
    case ConfigStatus::kOk: return "ok";
    case ConfigStatus::kBadLimits: return kBadLimitsReason;
    case ConfigStatus::kBadStep: return kBadStepReason;
    case ConfigStatus::kBadLossTime: return kBadLossTimeReason;
  }
  return "unknown";
}

void Session::on_measurement(const Measurement& m, std::int64_t now_ns) noexcept {
  if (received_) {
    // A little behind is a duplicate or a reordered datagram, unless the KRC was silent for
    // the loss limit: then it restarted and counts anew.
    const auto ahead = static_cast<std::int16_t>(m.header.send_sequence - reflected_sequence_);
    if (ahead <= 0 && -static_cast<int>(ahead) <= kReorderWindow && !connection_lost(now_ns)) {
      ++stale_;  // a duplicate or an older datagram arriving late: the joint state must not go back in time
      reply_due_ = false;
      return;
    }
  }
  reply_due_ = true;
  for (int j = 0; j < kJoints; ++j) {
    const auto k = static_cast<std::size_t>(j);
    joint_state_.position[k] = m.measured_joint_position[k];
    joint_state_.torque[k] = m.measured_joint_torque[k];
    joint_state_.external_torque[k] = m.estimated_external_joint_torque[k];
    mirror_[k] = static_cast<double>(m.commanded_joint_position[k]) + m.commanded_joint_position_offset[k];
  }
  joint_state_.commanded_position = mirror_;  // where the KRC holds the arm: commands (re)start there
  joint_state_.fields = kJointPosition | kJointTorque | kJointExternalTorque | kJointCommandedPosition;
  joint_state_.stamp_ns = now_ns;
  joint_state_.valid = true;
  state_ = m.state;
  quality_ = m.quality;
  power_ = m.power;
  reflected_sequence_ = m.header.send_sequence;
  krl_in_ = m.krl.boolean;
  received_ = true;
  // A period the KRC could send at (1 ms .. 1 s); anything else keeps the last one.
  const double period_s = m.desired_measurement_period;
  if (period_s >= 1e-3 && period_s <= 1.0) told_measurement_period_ns_ = std::llround(period_s * 1e9);
  const double command_period_s = m.desired_command_period;
  if (command_period_s >= 1e-3 && command_period_s <= 1.0) told_command_period_ns_ = std::llround(command_period_s * 1e9);
}

bool Session::connection_lost(std::int64_t now_ns) const noexcept {
  if (!received_) return true;
  return now_ns - joint_state_.stamp_ns > config_.lost_after_ns;
}

ReplyNote Session::make_reply(const JointCommand<kJoints>& desired, Command& out) noexcept {
  out = Command{};
  reply_due_ = false;
  own_sequence_ = static_cast<std::uint16_t>(own_sequence_ + 1);  // wraps at 2^16
  out.header.send_sequence = own_sequence_;
  out.header.reflected_sequence = reflected_sequence_;
  out.header.packet_size = static_cast<std::uint16_t>(kCommandSize);
  out.header.datagram_id = kCommandId;
  out.flags = command_flags::kJointPosition;
  out.krl.boolean = krl_out_;

  ReplyNote note = ReplyNote::kAsCommanded;
  const bool may_command = accepts_commands() && desired.mode == CommandMode::kPosition;
  const auto all_finite = [](const std::array<double, kJoints>& q) {
    bool finite = true;
    for (double x : q) finite = finite && std::isfinite(x);
    return finite;
  };
  if (!all_finite(mirror_)) {
    note = ReplyNote::kNotFinite;  // a corrupt measurement: hold the last position sent
    commanding_ = false;
  } else if (!may_command) {
    commanded_ = mirror_;
    commanding_ = false;
    note = ReplyNote::kMirrored;
  } else {
    if (!commanding_) commanded_ = mirror_;  // command mode begins where the KRC holds the arm
    commanding_ = true;
    if (!all_finite(desired.position)) {
      note = ReplyNote::kNotFinite;  // hold: commanded_ unchanged
    } else {
      for (std::size_t k = 0; k < commanded_.size(); ++k) {
        double q = desired.position[k];
        const double step = q - commanded_[k];
        if (std::abs(step) > config_.max_step) {
          q = commanded_[k] + std::copysign(config_.max_step, step);
          note = std::max(note, ReplyNote::kStepClamped);
        }
        if (q < config_.lower_limit[k] || q > config_.upper_limit[k]) {
          q = std::clamp(q, config_.lower_limit[k], config_.upper_limit[k]);
          note = ReplyNote::kLimitClamped;
        }
        commanded_[k] = q;
      }
    }
  }
  if (note >= ReplyNote::kStepClamped) ++faults_;
  for (std::size_t k = 0; k < commanded_.size(); ++k) out.joint_position[k] = static_cast<float>(commanded_[k]);
  return note;
}

}  // namespace concerto::fri::lwr4
