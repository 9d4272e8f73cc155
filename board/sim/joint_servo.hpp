// A simulated joint position servo: the measured position follows the commanded one with a
// first-order lag and the joints' velocity limits, as a position-controlled arm does.
#pragma once

#include <algorithm>
#include <cmath>

#include <Eigen/Core>

namespace concerto::board {

// Per cycle of dt: q += (1 - exp(-dt / tau)) (q_cmd - q) (the exact step of a first-order
// lag with time constant tau), the step clipped to v_max dt per joint.
template <int kDof>
class JointServo {
 public:
  using Vector = Eigen::Matrix<double, kDof, 1>;

  JointServo(const Vector& q0, const Vector& velocity_max, double time_constant) noexcept
      : q_(q0), velocity_max_(velocity_max), time_constant_(time_constant) {}

  void step(const Vector& q_cmd, double dt) noexcept {
    const double gain = 1.0 - std::exp(-dt / time_constant_);
    for (int j = 0; j < kDof; ++j) {
      const double limit = velocity_max_[j] * dt;
      const double dq = std::clamp(gain * (q_cmd[j] - q_[j]), -limit, limit);
      q_[j] += dq;
      velocity_[j] = dq / dt;
    }
  }
  [[nodiscard]] const Vector& position() const noexcept { return q_; }   // rad
  [[nodiscard]] const Vector& velocity() const noexcept { return velocity_; }  // rad/s over the last step

 private:
  Vector q_;
  Vector velocity_ = Vector::Zero();
  Vector velocity_max_;
  double time_constant_;  // s
};

}  // namespace concerto::board
