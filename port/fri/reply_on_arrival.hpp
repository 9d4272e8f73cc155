// The reply to a robot answered the moment its message arrives, not on the cycle's clock
// (the LWR4 under the iiwa's packets, both robots under a local timer; DualArmLink): the
// controller's last command carried forward to that moment, and the check that holds the
// robot when its message is so late that the next reply could step past the session's
// guard. Header-only, no allocation.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "concerto/port/joint_command.hpp"

namespace concerto::fri {

// A position command carried forward to now_ns along its velocity feed-forward, by at most
// horizon_ns (and not backward when now_ns precedes its stamp): q + qdot min(now - stamp,
// horizon). Any other mode unchanged.
template <int kJoints>
[[nodiscard]] JointCommand<kJoints> carried_forward(const JointCommand<kJoints>& c, std::int64_t now_ns,
                                                    std::int64_t horizon_ns) noexcept {
  JointCommand<kJoints> out = c;
  if (c.mode != CommandMode::kPosition) return out;
  const double ahead = 1e-9 * static_cast<double>(std::clamp<std::int64_t>(now_ns - c.stamp_ns, 0, horizon_ns));
  for (std::size_t k = 0; k < out.position.size(); ++k) out.position[k] += c.velocity[k] * ahead;
  return out;
}

// Whether one more cycle of the position command c could take the robot's next reply
// further than allowed_step (rad) from last_sent, the position of its last reply: the
// command advances one period (ns) in this cycle and its reply may be carried forward
// another, so |q + 2 qdot T - q_sent| > allowed_step for some joint (or not finite). Never
// for a command that is not a position command.
template <int kJoints, std::size_t kSent>
[[nodiscard]] bool reply_could_outrun(const JointCommand<kJoints>& c, const std::array<double, kSent>& last_sent,
                                      double allowed_step, std::int64_t period_ns) noexcept {
  static_assert(kSent == static_cast<std::size_t>(kJoints), "one sent position per joint");
  if (c.mode != CommandMode::kPosition) return false;
  const double ahead = 2e-9 * static_cast<double>(period_ns);
  for (std::size_t k = 0; k < last_sent.size(); ++k) {
    if (!(std::abs(c.position[k] + c.velocity[k] * ahead - last_sent[k]) <= allowed_step)) return true;
  }
  return false;
}

}  // namespace concerto::fri
