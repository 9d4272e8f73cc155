// The weight of a constraint, changed at run time without a jump: the weight used in the QP
// follows the set point through a first-order lag, so a changed weight fades in.
#pragma once

#include <cmath>

namespace concerto::task {

class ConstraintWeight {
 public:
  // time_constant in s (0: the weight follows its set point at once).
  constexpr explicit ConstraintWeight(double weight = 1.0, double time_constant = 0.05) noexcept
      : target_(weight), value_(weight), time_constant_(time_constant) {}

  // Moves the set point, reached with the lag; a negative, NaN or infinite weight is refused
  // (false) and the weight keeps its set point.
  [[nodiscard]] bool set(double weight) noexcept {
    if (!(weight >= 0.0) || !std::isfinite(weight)) return false;
    target_ = weight;
    return true;
  }
  // Jumps to the weight, set point and value (configuration, or a skill's activation).
  [[nodiscard]] bool reset(double weight) noexcept {
    if (!set(weight)) return false;
    value_ = weight;
    return true;
  }
  // One cycle of dt s: value += (target - value) (1 - exp(-dt / time_constant)).
  void step(double dt) noexcept {
    if (!(time_constant_ > 0.0)) {
      value_ = target_;
      return;
    }
    value_ += (target_ - value_) * (1.0 - std::exp(-dt / time_constant_));
  }

  [[nodiscard]] double value() const noexcept { return value_; }
  [[nodiscard]] double target() const noexcept { return target_; }
  [[nodiscard]] double time_constant() const noexcept { return time_constant_; }

 private:
  double target_;
  double value_;
  double time_constant_;
};

}  // namespace concerto::task
