// A simulated person pushing the flange: a force along a fixed direction during given time
// windows, ramped up and down over a fixed time so it never steps.
#pragma once

#include <algorithm>
#include <array>

#include <Eigen/Core>

namespace concerto::board {

struct PushWindow {
  double start = 0.0;  // s, relative to the push profile's origin
  double end = 0.0;    // s
};

// Force(t) = magnitude * ramp(t) * direction, ramp rising linearly from 0 to 1 over
// `ramp` seconds from each window's start and falling to 0 over `ramp` from its end.
template <int kWindows>
struct PushProfile {
  std::array<PushWindow, kWindows> windows{};
  double magnitude = 25.0;                             // N
  double ramp = 0.2;                                   // s
  Eigen::Vector3d direction = Eigen::Vector3d::UnitX();  // unit, base coordinates

  [[nodiscard]] double level(double t) const noexcept {
    double a = 0.0;
    for (const PushWindow& w : windows) {
      const double up = std::clamp((t - w.start) / ramp, 0.0, 1.0);
      const double down = std::clamp((t - w.end) / ramp, 0.0, 1.0);
      a = std::max(a, up - down);
    }
    return a;
  }
  [[nodiscard]] Eigen::Vector3d force(double t) const noexcept { return magnitude * level(t) * direction; }
};

}  // namespace concerto::board
