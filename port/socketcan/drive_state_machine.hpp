// The master's side of one CiA 402 drive: from the statusword it last received and what the
// application asks for (enable, disable, quick stop, fault reset), the controlword to send
// this cycle, one state-machine transition at a time, each request with a timeout.
#pragma once

#include <cstdint>
#include <limits>

#include "socketcan/cia402_state.hpp"

namespace concerto::socketcan {

enum class DriveStatus : std::uint8_t {
  kDisabled,        // switch on disabled (or not ready): no torque
  kEnabling,        // walking shutdown -> switch on -> enable operation
  kEnabled,         // operation enabled: the drive follows the set point
  kDisabling,       // walking disable operation -> shutdown -> disable voltage
  kQuickStopping,   // quick stop commanded, the drive not yet stopped
  kQuickStopped,    // quick stop active, or voltage disabled after it
  kFault,           // the drive is in fault (or its fault reaction): needs a fault reset
  kResettingFault,  // fault reset edge sent, waiting for switch on disabled
  kTimeout,         // the requested state was not reached in time: voltage disabled
  kBadStatusword,   // the statusword matches no CiA 402 state: voltage disabled
};

[[nodiscard]] constexpr const char* to_string(DriveStatus s) noexcept {
  switch (s) {
    case DriveStatus::kDisabled: return "disabled";
    case DriveStatus::kEnabling: return "enabling";
    case DriveStatus::kEnabled: return "enabled";
    case DriveStatus::kDisabling: return "disabling";
    case DriveStatus::kQuickStopping: return "quick stopping";
    case DriveStatus::kQuickStopped: return "quick stopped";
    case DriveStatus::kFault: return "drive fault";
    case DriveStatus::kResettingFault: return "resetting fault";
    case DriveStatus::kTimeout: return "state not reached within the timeout";
    case DriveStatus::kBadStatusword: return "statusword matches no CiA 402 state";
  }
  return "unknown";
}

class DriveStateMachine {
 public:
  DriveStateMachine() noexcept = default;
  explicit DriveStateMachine(std::int64_t timeout_ns) noexcept : timeout_ns_(timeout_ns) {}
  void set_timeout(std::int64_t timeout_ns) noexcept { timeout_ns_ = timeout_ns; }

  void enable(std::int64_t now_ns) noexcept { request(Goal::kEnabled, now_ns); }
  void disable(std::int64_t now_ns) noexcept { request(Goal::kDisabled, now_ns); }
  // Quick stop: the drive decelerates on its own quick-stop ramp and holds (or drops voltage).
  void quick_stop(std::int64_t now_ns) noexcept {
    if (goal_ != Goal::kQuickStop) request(Goal::kQuickStop, now_ns);
  }
  // Clears a drive fault: bit 7 low for one cycle, then high (the drive acts on the edge)
  // until the drive leaves fault; afterwards the drive is disabled, enable() again to move.
  void fault_reset(std::int64_t now_ns) noexcept {
    resetting_ = true;
    reset_edge_sent_ = false;
    deadline_ns_ = now_ns + timeout_ns_;
    timed_out_ = false;
  }

  // One cycle: the statusword received last, the controlword to send now.
  [[nodiscard]] std::uint16_t update(std::uint16_t statusword, std::int64_t now_ns) noexcept {
    state_ = decode_statusword(statusword);
    if (state_ == Cia402State::kUnknown) return finish(DriveStatus::kBadStatusword, kCwDisableVoltage);
    if (state_ == Cia402State::kFault || state_ == Cia402State::kFaultReactionActive) {
      if (!resetting_ || state_ == Cia402State::kFaultReactionActive) return finish(DriveStatus::kFault, kCwDisableVoltage);
      if (now_ns > deadline_ns_) {
        resetting_ = false;
        return finish(DriveStatus::kTimeout, kCwDisableVoltage);
      }
      const std::uint16_t cw = reset_edge_sent_ ? kCwFaultReset : kCwDisableVoltage;
      reset_edge_sent_ = true;
      status_ = DriveStatus::kResettingFault;
      return cw;
    }
    if (resetting_) {  // the fault is gone: stay disabled until asked to enable
      resetting_ = false;
      goal_ = Goal::kDisabled;
      timed_out_ = false;
    }
    if (timed_out_) return finish(DriveStatus::kTimeout, kCwDisableVoltage);

    std::uint16_t cw = kCwDisableVoltage;
    DriveStatus reached = DriveStatus::kDisabled;
    bool done = false;
    switch (goal_) {
      case Goal::kEnabled:
        switch (state_) {
          case Cia402State::kSwitchOnDisabled: cw = kCwShutdown; break;
          case Cia402State::kReadyToSwitchOn: cw = kCwSwitchOn; break;
          case Cia402State::kSwitchedOn: cw = kCwEnableOperation; break;
          case Cia402State::kOperationEnabled: cw = kCwEnableOperation; done = true; break;
          default: cw = kCwDisableVoltage; break;  // not ready, quick stop active: via switch on disabled
        }
        reached = done ? DriveStatus::kEnabled : DriveStatus::kEnabling;
        break;
      case Goal::kDisabled:
        switch (state_) {
          case Cia402State::kOperationEnabled: cw = kCwDisableOperation; break;
          case Cia402State::kSwitchedOn: cw = kCwShutdown; break;
          case Cia402State::kSwitchOnDisabled:
          case Cia402State::kNotReadyToSwitchOn: done = true; break;
          default: cw = kCwDisableVoltage; break;
        }
        reached = done ? DriveStatus::kDisabled : DriveStatus::kDisabling;
        break;
      case Goal::kQuickStop:
        cw = kCwQuickStop;
        done = state_ == Cia402State::kQuickStopActive || state_ == Cia402State::kSwitchOnDisabled ||
               state_ == Cia402State::kNotReadyToSwitchOn;
        reached = done ? DriveStatus::kQuickStopped : DriveStatus::kQuickStopping;
        break;
    }
    if (!done && now_ns > deadline_ns_) {
      timed_out_ = true;
      return finish(DriveStatus::kTimeout, kCwDisableVoltage);
    }
    return finish(reached, cw);
  }

  [[nodiscard]] DriveStatus status() const noexcept { return status_; }
  [[nodiscard]] Cia402State state() const noexcept { return state_; }
  [[nodiscard]] bool enabled() const noexcept { return status_ == DriveStatus::kEnabled; }

 private:
  enum class Goal : std::uint8_t { kDisabled, kEnabled, kQuickStop };

  void request(Goal goal, std::int64_t now_ns) noexcept {
    goal_ = goal;
    deadline_ns_ = now_ns + timeout_ns_;
    timed_out_ = false;
  }
  std::uint16_t finish(DriveStatus s, std::uint16_t cw) noexcept {
    status_ = s;
    return cw;
  }

  std::int64_t timeout_ns_ = 500'000'000;  // per request
  std::int64_t deadline_ns_ = std::numeric_limits<std::int64_t>::max();  // no request yet: nothing to time out
  Goal goal_ = Goal::kDisabled;
  DriveStatus status_ = DriveStatus::kDisabled;
  Cia402State state_ = Cia402State::kNotReadyToSwitchOn;
  bool resetting_ = false;
  bool reset_edge_sent_ = false;
  bool timed_out_ = false;
};

}  // namespace concerto::socketcan
