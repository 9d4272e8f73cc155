// The saturation of a proportional controller: the largest rate it may ask for, linear
// (m/s, or the unit of a scalar or vector per s) and angular (rad/s).
#pragma once

#include <cmath>
#include <limits>

#include "concerto/expr/kinds.hpp"
#include "concerto/task/kind_difference.hpp"

namespace concerto::task {

struct RateLimit {
  double linear = std::numeric_limits<double>::infinity();   // |K e| of a scalar or vector, a frame's origin part
  double angular = std::numeric_limits<double>::infinity();  // |K e| of a rotation, a frame's rotation part

  [[nodiscard]] bool valid() const noexcept { return linear > 0.0 && angular > 0.0; }  // false for NaN
};

// Scales a rate down to the limit keeping its direction: a vector by its norm, a frame's
// translational and rotational parts each by its own.
template <class K>
[[nodiscard]] KindRows<K> saturate(const KindRows<K>& rate, const RateLimit& limit) noexcept {
  const auto clip = [](auto part, double max) {
    const double n = part.norm();
    if (n > max) part *= max / n;
  };
  KindRows<K> r = rate;
  if constexpr (expr::is_frame_kind<K>) {
    clip(r.template head<3>(), limit.linear);
    clip(r.template tail<3>(), limit.angular);
  } else if constexpr (expr::is_rotation_kind<K>) {
    clip(r.template head<3>(), limit.angular);
  } else {
    clip(r.template head<K::kRows>(), limit.linear);
  }
  return r;
}

}  // namespace concerto::task
