// The remote side of one FRI 1.0 connection (KRC, LWR4): turns each measurement into the
// controller's joint state and answers it with the command the client contract of
// ../shared/fri/WIRE.md section 2 asks for. No I/O here (the transport sends the bytes),
// no allocation, noexcept.
#pragma once

#include <array>
#include <cstdint>

#include "concerto/port/joint_command.hpp"
#include "concerto/port/joint_state.hpp"
#include "fri/lwr4_messages.hpp"

namespace concerto::fri::lwr4 {

struct SessionConfig {
  std::array<double, kJoints> lower_limit{};  // rad, the joint-limit guard
  std::array<double, kJoints> upper_limit{};  // rad
  double max_step = 0.002;                    // rad per reply; a larger step is clamped and counted
  // ns without an accepted measurement that make a lost connection: a time, whatever the
  // KRC's desiredMsrSampleTime (3 ms: three periods of the paper's 1 ms cell; set it for a
  // slower KRC: DualArmLink refuses one shorter than the cell's period).
  std::int64_t lost_after_ns = 3'000'000;
};

enum class ConfigStatus : std::uint8_t {
  kOk,
  kBadLimits,    // a limit not finite, or lower_limit > upper_limit
  kBadStep,      // max_step not finite or not > 0
  kBadLossTime,  // lost_after_ns not positive
};

// Checked once at configuration; the session assumes a valid configuration.
[[nodiscard]] ConfigStatus validate(const SessionConfig& config) noexcept;
[[nodiscard]] const char* to_string(ConfigStatus status) noexcept;

// What the last reply had to change in the controller's command.
enum class ReplyNote : std::uint8_t {
  kAsCommanded,
  kMirrored,      // not commanding (monitor mode, drives off or no position command): the KRC's own position
  kStepClamped,   // a joint moved more than max_step: clamped, a fault for the controller
  kLimitClamped,  // a joint beyond its limit: clamped to it, a fault
  kNotFinite,     // a NaN or infinity in the command or in the measured mirror: the last position sent held, a fault
};

class Session {
 public:
  explicit Session(const SessionConfig& config) noexcept : config_(config) {}

  // A decoded measurement received at now_ns (monotonic clock). One whose sendSeqCount is
  // not newer than the last accepted one (16-bit serial arithmetic) by at most
  // kReorderWindow behind is a duplicate or a reordered datagram: it is ignored (nothing of
  // it is used, no reply is due) and counted; further behind, or after the
  // connection-loss silence behind at all, is a KRC that restarted its counter, and the
  // session follows it.
  void on_measurement(const Measurement& m, std::int64_t now_ns) noexcept;

  // The last measurement was accepted and not yet answered: make_reply() and send it. A
  // reply to a stale measurement would reflect a counter already answered.
  [[nodiscard]] bool reply_due() const noexcept { return reply_due_; }
  [[nodiscard]] std::uint32_t stale_measurements() const noexcept { return stale_; }
  static constexpr std::uint16_t kReorderWindow = 64;

  // The reply to the last measurement. In command mode with every drive powered, the
  // controller's position command, limited in step and range, starting from the position
  // the KRC holds when command mode begins; otherwise the mirror cmdJntPos + offset.
  [[nodiscard]] ReplyNote make_reply(const JointCommand<kJoints>& desired, Command& out) noexcept;

  // The KRL program's boolean flags: what the last accepted measurement carried
  // ($FRI_TO_BOOL, one bit per flag), and what every reply carries from now on
  // ($FRI_FRM_BOOL), in monitor and command mode alike.
  [[nodiscard]] std::uint16_t krl_booleans() const noexcept { return krl_in_; }
  void set_krl_booleans(std::uint16_t flags) noexcept { krl_out_ = flags; }

  [[nodiscard]] const JointState<kJoints>& joint_state() const noexcept { return joint_state_; }
  // The joint position of the last reply (rad): the controller's command as sent, or the mirror.
  [[nodiscard]] const std::array<double, kJoints>& last_sent_position() const noexcept { return commanded_; }
  [[nodiscard]] State state() const noexcept { return state_; }
  // The KRC executes position commands now: command mode with every drive powered.
  [[nodiscard]] bool accepts_commands() const noexcept { return state_ == State::kCommand && power_ == kAllDrivesPowered; }
  [[nodiscard]] Quality quality() const noexcept { return quality_; }
  [[nodiscard]] bool received() const noexcept { return received_; }
  // No accepted measurement for more than lost_after_ns (or none yet).
  [[nodiscard]] bool connection_lost(std::int64_t now_ns) const noexcept;
  // The KRC's periods as its last measurement told them (ns; desiredMsrSampleTime, at which
  // it sends and is answered, and desiredCmdSampleTime, at which it takes commands), 0
  // until a measurement carried one within 1 ms .. 1 s.
  [[nodiscard]] std::int64_t measurement_period_ns() const noexcept { return told_measurement_period_ns_; }
  [[nodiscard]] std::int64_t command_period_ns() const noexcept { return told_command_period_ns_; }
  // Replies that clamped or held the controller's command (ReplyNote kStepClamped and up).
  [[nodiscard]] std::uint32_t faults() const noexcept { return faults_; }

 private:
  static constexpr std::uint16_t kAllDrivesPowered = (1u << kJoints) - 1u;

  SessionConfig config_;
  JointState<kJoints> joint_state_;
  std::array<double, kJoints> mirror_{};     // cmdJntPos + cmdJntPosFriOffset of the last measurement
  std::array<double, kJoints> commanded_{};  // the last position sent
  bool commanding_ = false;                  // the last reply carried the controller's command
  bool received_ = false;
  bool reply_due_ = false;
  std::uint32_t stale_ = 0;
  State state_ = State::kOff;
  Quality quality_ = Quality::kUnacceptable;
  std::uint16_t power_ = 0;
  std::uint16_t own_sequence_ = 0;
  std::uint16_t reflected_sequence_ = 0;
  std::uint32_t faults_ = 0;
  std::uint16_t krl_in_ = 0;
  std::uint16_t krl_out_ = 0;
  std::int64_t told_measurement_period_ns_ = 0;
  std::int64_t told_command_period_ns_ = 0;
};

}  // namespace concerto::fri::lwr4
