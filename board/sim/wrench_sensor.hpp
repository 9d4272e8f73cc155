// A simulated flange force/torque sensor: the true wrench plus a constant bias and white
// Gaussian noise, and the tare that removes the bias from a resting start.
#pragma once

#include <cstdint>
#include <random>

#include <Eigen/Core>

#include "concerto/core/samples_covering.hpp"

namespace concerto::board {

using Vector6 = Eigen::Matrix<double, 6, 1>;

// Reading = truth + bias + noise, [F (N); tau (N m)], flange coordinates.
class WrenchSensor {
 public:
  WrenchSensor(std::uint64_t seed, const Vector6& bias, double force_sigma, double torque_sigma) noexcept
      : rng_(seed), bias_(bias), force_noise_(0.0, force_sigma), torque_noise_(0.0, torque_sigma) {}

  [[nodiscard]] Vector6 read(const Vector6& truth) noexcept {
    Vector6 w = truth + bias_;
    for (int i = 0; i < 3; ++i) w[i] += force_noise_(rng_);
    for (int i = 3; i < 6; ++i) w[i] += torque_noise_(rng_);
    return w;
  }

 private:
  std::mt19937_64 rng_;
  Vector6 bias_;
  std::normal_distribution<double> force_noise_;
  std::normal_distribution<double> torque_noise_;
};

// The bias estimate: the mean of the readings of the first tare_time_s (the fewest samples
// at sample_period_s that cover it: a time, whatever the period; robot at rest, nothing
// touching it), subtracted from every reading after. Until then the reading is reported
// as not yet usable. Both in s, finite, tare_time_s >= sample_period_s > 0.
class WrenchTare {
 public:
  WrenchTare(double tare_time_s, double sample_period_s) noexcept
      : samples_(static_cast<int>(samples_covering(tare_time_s, sample_period_s))) {}

  // The tared reading; `ready` false while the bias is still being estimated.
  [[nodiscard]] Vector6 apply(const Vector6& reading, bool& ready) noexcept {
    if (count_ < samples_) {
      sum_ += reading;
      ++count_;
      ready = false;
      return Vector6::Zero();
    }
    ready = true;
    return reading - sum_ / samples_;
  }

 private:
  int samples_;
  int count_ = 0;
  Vector6 sum_ = Vector6::Zero();
};

}  // namespace concerto::board
