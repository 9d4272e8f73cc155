// A simulated parallel gripper: close and open commands, the motion taking a fixed time,
// and a completion flag, on the cell's GripperPort; a rotor under its fingers when it
// closes is grasped.
#pragma once

#include "cell/gripper_port.hpp"

namespace concerto::board {

// A command takes `stroke_time` (s) from the cycle the gripper first sees it; then done.
class Gripper {
 public:
  explicit Gripper(double stroke_time = 0.3) noexcept : stroke_time_(stroke_time) {}

  // One cycle: reads the port's command, moves, reports.
  void step(GripperPort& port, double dt) noexcept {
    if (port.command != GripperCommand::kNone) {
      target_closed_ = port.command == GripperCommand::kClose;
      port.command = GripperCommand::kNone;
      remaining_ = target_closed_ == closed_ ? 0.0 : stroke_time_;
      port.done = false;
      moving_ = true;
    }
    if (moving_) {
      remaining_ -= dt;
      if (remaining_ <= 1e-12) {
        closed_ = target_closed_;
        moving_ = false;
        port.done = true;
      }
    }
    port.closed = closed_;
  }
  [[nodiscard]] bool closed() const noexcept { return closed_; }
  [[nodiscard]] bool moving() const noexcept { return moving_; }

 private:
  double stroke_time_;
  double remaining_ = 0.0;
  bool target_closed_ = false;
  bool closed_ = false;
  bool moving_ = false;
};

}  // namespace concerto::board
