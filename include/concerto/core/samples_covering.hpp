// The fewest samples at a period that cover a time: how a limit set as a time (a tare's
// averaging window) stays that time whatever the sampling period.
#pragma once

#include <cmath>

namespace concerto {

// The smallest n with n period_s >= time_s (both in s, finite and > 0; time_s >= period_s
// gives n >= 1), with a relative 1e-9 for the quotient's rounding: 0.1 / 0.001 is
// 100.00000000000001 in double, 100 samples and not 101. A double: the caller checks that it
// fits its counter. O(1), noexcept.
[[nodiscard]] inline double samples_covering(double time_s, double period_s) noexcept {
  return std::ceil(time_s / period_s * (1.0 - 1e-9));
}

}  // namespace concerto
