// The joint state a port hands to the controller each cycle: measured positions,
// velocities, torques and external torques of one robot, the position its own controller
// is commanding, with a timestamp and validity.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>

#include "concerto/port/sample_status.hpp"

namespace concerto {

// Which fields of a JointState the port filled in (a CAN drive may report no external
// torque, a KUKA FRI session reports all of them).
enum JointStateField : std::uint8_t {
  kJointPosition = 1u << 0,
  kJointVelocity = 1u << 1,
  kJointTorque = 1u << 2,
  kJointExternalTorque = 1u << 3,
  kJointCommandedPosition = 1u << 4,
};

template <int kDof>
struct JointState {
  static_assert(kDof > 0, "a robot has at least one joint");
  static constexpr int kJoints = kDof;

  std::array<double, kDof> position{};         // measured, rad (revolute) or m (prismatic)
  std::array<double, kDof> velocity{};         // rad/s or m/s, measured or estimated by the port
  std::array<double, kDof> torque{};           // measured joint torque, N m (or N)
  std::array<double, kDof> external_torque{};  // torque from external forces, estimated by the robot, N m
  // The position the robot's own controller commands its drives to now (KUKA FRI reports
  // it; a CiA 402 drive's position demand): where the controller (re)starts its commands,
  // so that taking over is no step for the robot.
  std::array<double, kDof> commanded_position{};  // rad (or m)
  std::uint8_t fields = 0;                     // JointStateField bits that hold data
  std::int64_t stamp_ns = 0;                   // when it was measured, monotonic clock
  bool valid = false;                          // the port decoded it from a well-formed message

  [[nodiscard]] constexpr bool has(JointStateField f) const noexcept { return (fields & f) != 0; }

  // The controller's check before a sample is used: positions are required; every field
  // the port filled in must be finite.
  [[nodiscard]] SampleStatus check(std::int64_t now_ns, std::int64_t max_age_ns) const noexcept {
    if (!valid || !has(kJointPosition)) return SampleStatus::kInvalid;
    if (!all_finite(position) || (has(kJointVelocity) && !all_finite(velocity)) ||
        (has(kJointTorque) && !all_finite(torque)) || (has(kJointExternalTorque) && !all_finite(external_torque)) ||
        (has(kJointCommandedPosition) && !all_finite(commanded_position)))
      return SampleStatus::kNotFinite;
    if (!is_fresh(stamp_ns, now_ns, max_age_ns)) return SampleStatus::kStale;
    return SampleStatus::kOk;
  }

 private:
  static bool all_finite(const std::array<double, kDof>& v) noexcept {
    for (double x : v)
      if (!std::isfinite(x)) return false;
    return true;
  }
};

}  // namespace concerto
