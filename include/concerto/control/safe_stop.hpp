// The safe command when a cycle cannot follow its skills: joint velocities ramped to zero
// within the acceleration limits (and kept inside the hard bounds where they are known).
#pragma once

#include <algorithm>
#include <cmath>

#include <Eigen/Core>

namespace concerto::control {

// qdot_j moves toward 0 by at most a_max_j dt (rad/s), then stays 0: with q_cmd += qdot dt
// the commanded positions come to rest without a jump. Needs only the controller's own
// last command (always finite), never the measurement that may have caused the stop.
template <class V, class A>
void ramp_to_standstill(Eigen::MatrixBase<V>& qdot, const Eigen::MatrixBase<A>& acceleration_max, double dt) noexcept {
  for (int j = 0; j < qdot.size(); ++j) {
    const double step = acceleration_max[j] * dt;
    const double v = qdot[j];
    qdot[j] = std::abs(v) <= step ? 0.0 : v - std::copysign(step, v);
  }
}

// The fallback of a failed solve (DESIGN.md section 3): the previous qdot decelerated as
// above, then clipped into this cycle's hard bounds [lower, upper] (the joint-limit and
// acceleration bounds, consistent by construction, so the result keeps within both).
template <class V, class A, class B>
void decelerate_within(Eigen::MatrixBase<V>& qdot, const Eigen::MatrixBase<A>& acceleration_max,
                       const Eigen::MatrixBase<B>& lower, const Eigen::MatrixBase<B>& upper, double dt) noexcept {
  ramp_to_standstill(qdot, acceleration_max, dt);
  for (int j = 0; j < qdot.size(); ++j) qdot[j] = std::clamp(qdot[j], lower[j], upper[j]);
}

}  // namespace concerto::control
