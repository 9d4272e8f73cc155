// The application's side of one gripper, whatever moves its fingers (the simulated gripper,
// or the robot controller's digital I/O through GripperSignals): the command a state's entry
// action sets and what the gripper reports back.
#pragma once

#include <cstdint>

namespace concerto::board {

enum class GripperCommand : std::uint8_t { kNone, kClose, kOpen };

// What the application asks for and what the gripper reports.
struct GripperPort {
  GripperCommand command = GripperCommand::kNone;  // set by a state's entry action
  bool done = false;                               // the last command completed
  bool closed = false;                             // the fingers are closed
};

}  // namespace concerto::board
