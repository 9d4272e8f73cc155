// The command the controller hands to a port each cycle: joint positions to reach at the
// next interpolation step, with optional velocity and torque feed-forward.
#pragma once

#include <array>
#include <cstdint>

namespace concerto {

enum class CommandMode : std::uint8_t {
  kNone,      // send nothing that moves the robot (monitoring, or after a fault)
  kPosition,  // position() is the set point; velocity() and torque() are feed-forward
  kVelocity,  // velocity() is the set point (drives in cyclic synchronous velocity)
  kTorque,    // torque() is the set point (drives in cyclic synchronous torque)
};

template <int kDof>
struct JointCommand {
  static_assert(kDof > 0, "a robot has at least one joint");
  static constexpr int kJoints = kDof;

  CommandMode mode = CommandMode::kNone;
  std::array<double, kDof> position{};  // rad or m
  std::array<double, kDof> velocity{};  // rad/s or m/s
  std::array<double, kDof> torque{};    // N m or N
  std::int64_t stamp_ns = 0;            // the cycle that produced it, monotonic clock
};

}  // namespace concerto
