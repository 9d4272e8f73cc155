// The checks the iiwa and the LWR4 sessions' configurations share: the joint-limit guard,
// the step guard and the connection-loss time, each with its reason worded once.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>

namespace concerto::fri {

// rad: every limit finite and lower <= upper.
template <std::size_t kJointCount>
[[nodiscard]] inline bool valid_joint_limits(const std::array<double, kJointCount>& lower,
                                             const std::array<double, kJointCount>& upper) noexcept {
  for (std::size_t k = 0; k < kJointCount; ++k) {
    if (!std::isfinite(lower[k]) || !std::isfinite(upper[k]) || lower[k] > upper[k]) return false;
  }
  return true;
}

// rad per reply: finite and > 0.
[[nodiscard]] inline bool valid_step(double max_step) noexcept { return std::isfinite(max_step) && max_step > 0.0; }

// ns: a time, > 0 (whether it is at least the cell's period is DualArmLink's check: only it
// knows the period at configuration).
[[nodiscard]] inline bool valid_loss_time(std::int64_t lost_after_ns) noexcept { return lost_after_ns > 0; }

inline constexpr const char* kBadLimitsReason = "joint limits not finite or lower above upper";
inline constexpr const char* kBadStepReason = "max_step not finite or not positive";
inline constexpr const char* kBadLossTimeReason = "lost_after_ns not positive";

}  // namespace concerto::fri
