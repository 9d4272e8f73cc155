// The cell's grippers as a robot controller's digital I/O sees them: one output whose level
// closes the fingers (high) or opens them (low), and two end switches, "closed" and
// "opened" (both low while the fingers move). On the iiwa these are boolean IOs of the
// Sunrise project's FRI IO configuration, named below; on the LWR4 the KRL program maps
// them to its FRI flags ($FRI_FRM_BOOL[1] to the output, the switches to $FRI_TO_BOOL[1]
// and [2]). GripperSignals turns them into the GripperPort the state machine uses.
#pragma once

#include <cstdint>

#include "cell/gripper_port.hpp"

namespace concerto::board::cell {

inline constexpr const char* kGripperCloseOutput = "Gripper_Close";
inline constexpr const char* kGripperClosedInput = "Gripper_Closed";
inline constexpr const char* kGripperOpenedInput = "Gripper_Opened";
// Bit positions, in the LWR4's KRL flags and in the order of the iiwa's IO lists.
inline constexpr unsigned kGripperCloseBit = 0;
inline constexpr unsigned kGripperClosedBit = 0;
inline constexpr unsigned kGripperOpenedBit = 1;

class GripperSignals {
 public:
  // Before the controller's cycle: the switches into the port. A command is done when
  // the switch of its end is on (not before the first command).
  void read(bool closed_switch, bool opened_switch, GripperPort& port) const noexcept {
    port.closed = closed_switch;
    port.done = commanded_ && (close_ ? closed_switch : opened_switch);
  }
  // After it: a command from a state's entry action sets the output's level.
  void write(GripperPort& port) noexcept {
    if (port.command == GripperCommand::kNone) return;
    close_ = port.command == GripperCommand::kClose;
    commanded_ = true;
    port.command = GripperCommand::kNone;
    port.done = false;
  }
  [[nodiscard]] bool close_output() const noexcept { return close_; }

 private:
  bool close_ = false;
  bool commanded_ = false;
};

}  // namespace concerto::board::cell
