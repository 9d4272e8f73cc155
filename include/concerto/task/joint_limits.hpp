// A robot's joint position, velocity and acceleration limits turned into the hard bounds
// on its joint velocities for one cycle (DESIGN.md section 3), and the recovery of a joint
// that starts just outside its position range.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include <Eigen/Core>

namespace concerto::task {

enum class JointLimitStatus : std::uint8_t {
  kOk,
  kBeyondHardLimit,  // a joint beyond its position limit by more than the hard margin: a fault
  kInvalidInput,     // NaN or infinity in a position or velocity, dt not positive
};

enum class JointLimitsCheck : std::uint8_t { kOk, kInvalid };

template <int kDof>
struct JointLimits {
  using Vector = Eigen::Matrix<double, kDof, 1>;
  // rad (m for a prismatic joint); -inf / +inf for a side without a limit (a continuous
  // joint, as a chain table and the URDF import give it): then only velocity and acceleration
  // bound the joint there.
  Vector position_min = Vector::Constant(-1.0);
  Vector position_max = Vector::Constant(1.0);
  Vector velocity_max = Vector::Constant(1.0);      // rad/s, > 0
  Vector acceleration_max = Vector::Constant(5.0);  // rad/s^2, > 0
  double position_gain = 10.0;  // 1/s: a joint approaches a limit at most this times its distance to it
  double recovery_gain = 1.0;   // 1/s: a joint outside returns at this times its distance (never a slam)
  double hard_margin = 0.05;    // rad beyond a limit: a fault, no command

  [[nodiscard]] JointLimitsCheck check() const noexcept {
    const bool ordered = (position_min.array() < position_max.array()).all();
    // A position limit may be infinite only on its own side (NaN fails both comparisons).
    const bool positions = (position_min.array() < std::numeric_limits<double>::infinity()).all() &&
                           (position_max.array() > -std::numeric_limits<double>::infinity()).all();
    const bool finite = positions && velocity_max.allFinite() && acceleration_max.allFinite();
    const bool positive = (velocity_max.array() > 0.0).all() && (acceleration_max.array() > 0.0).all() &&
                          position_gain > 0.0 && recovery_gain > 0.0 && hard_margin >= 0.0 &&
                          std::isfinite(position_gain) && std::isfinite(recovery_gain) && std::isfinite(hard_margin);
    return ordered && finite && positive ? JointLimitsCheck::kOk : JointLimitsCheck::kInvalid;
  }
};

// The bounds lower <= qdot <= upper of one cycle and, for each joint outside its position
// range, the velocity of its recovery task (0 for a joint inside).
template <int kDof>
struct JointVelocityBounds {
  using Vector = Eigen::Matrix<double, kDof, 1>;
  Vector lower = Vector::Zero();
  Vector upper = Vector::Zero();
  Vector recovery_velocity = Vector::Zero();  // rad/s, toward the range; 0 inside it
  int outside_count = 0;                      // joints with a recovery task
  [[nodiscard]] bool outside(int j) const noexcept { return recovery_velocity[j] != 0.0; }
};

// For joint j with position q, last commanded velocity qdot_prev and cycle dt (s):
//   position window  [K (q_min - q), K (q_max - q)], of a joint outside only its inward part
//                    (no further outward motion: 0 on the violated side),
//   velocity window  [-v_max, v_max],
//   acceleration     [qdot_prev - a dt, qdot_prev + a dt],
// intersected. When the acceleration window misses the others (a joint moving toward a
// limit faster than it can stop there), it wins: the bound becomes its nearest end, the
// hardest braking the drive can do, so the QP stays feasible and nothing asks for more
// than the acceleration limit. A joint outside also gets a recovery velocity
// recovery_gain * (limit - q), toward its range. Beyond hard_margin: kBeyondHardLimit
// (the bounds are still filled in, for the controller's safe stop).
template <int kDof, class Positions, class Velocities>
[[nodiscard]] JointLimitStatus joint_velocity_bounds(const JointLimits<kDof>& limits, const Positions& q,
                                                     const Velocities& qdot_prev, double dt,
                                                     JointVelocityBounds<kDof>& out) noexcept {
  if (!(dt > 0.0) || !std::isfinite(dt)) return JointLimitStatus::kInvalidInput;
  JointLimitStatus status = JointLimitStatus::kOk;
  out.outside_count = 0;
  for (int j = 0; j < kDof; ++j) {
    const double qj = q[j];
    const double vj = qdot_prev[j];
    if (!std::isfinite(qj) || !std::isfinite(vj)) return JointLimitStatus::kInvalidInput;
    const double q_min = limits.position_min[j];
    const double q_max = limits.position_max[j];
    if (qj < q_min - limits.hard_margin || qj > q_max + limits.hard_margin) status = JointLimitStatus::kBeyondHardLimit;
    const double k = limits.position_gain;
    const double position_lo = std::min(k * (q_min - qj), 0.0);  // outside below: no further down
    const double position_hi = std::max(k * (q_max - qj), 0.0);  // outside above: no further up
    const double v_max = limits.velocity_max[j];
    const double lo = std::max(position_lo, -v_max);
    const double hi = std::min(position_hi, v_max);
    const double step = limits.acceleration_max[j] * dt;
    const double accel_lo = vj - step;
    const double accel_hi = vj + step;
    if (accel_lo > hi) {  // too fast upward to stay below hi: brake as hard as allowed
      out.lower[j] = accel_lo;
      out.upper[j] = accel_lo;
    } else if (accel_hi < lo) {
      out.lower[j] = accel_hi;
      out.upper[j] = accel_hi;
    } else {
      out.lower[j] = std::max(lo, accel_lo);
      out.upper[j] = std::min(hi, accel_hi);
    }
    // The recovery task asks for the inward velocity; the bounds above decide how fast the
    // drive may get there (first braking any outward motion within the acceleration limit).
    double recovery = 0.0;
    if (qj > q_max) recovery = limits.recovery_gain * (q_max - qj);
    if (qj < q_min) recovery = limits.recovery_gain * (q_min - qj);
    out.recovery_velocity[j] = recovery;
    out.outside_count += recovery != 0.0 ? 1 : 0;
  }
  return status;
}

}  // namespace concerto::task
