// The controller's tunable parameters: limits, tolerances and fault policies, set at
// configuration and changed at run time only through the lock-free hand-off.
#pragma once

#include <cmath>
#include <cstdint>

namespace concerto::control {

enum class ParametersCheck : std::uint8_t { kOk, kInvalid };

struct ControllerParameters {
  double cycle_time = 0.001;            // s, dt of integration (the driving clock's period)
  double flange_speed_limit = 0.25;     // m/s, each flange's linear speed (0.25: the T1 limit)
  double max_tracking_error = 0.02;     // rad, |q_cmd - q_measured| per joint: no wind-up under a push
  std::int64_t max_sample_age_ns = 3'000'000;  // a joint state or wrench older than this is stale
  double max_force = 150.0;             // N, a measured force above it is a fault (a spike, a collision)
  double compute_budget_ns = 500'000.0; // one cycle's compute time above it is an overrun
  int max_overruns_in_row = 3;          // that many overruns in a row latch a fault
  int max_fallbacks_in_row = 20;        // that many failed solves in a row latch a fault (20 ms at 1 kHz)
  double feature_rate_limit = 100.0;    // 1/s (feature units/s), hard bound on every feature variable's rate
  std::uint32_t fault_reset = 0;        // a changed value clears the latched faults (an operator's reset)

  [[nodiscard]] ParametersCheck check() const noexcept {
    const bool ok = cycle_time > 0.0 && std::isfinite(cycle_time) && flange_speed_limit > 0.0 &&
                    std::isfinite(flange_speed_limit) && max_tracking_error > 0.0 && std::isfinite(max_tracking_error) &&
                    max_sample_age_ns > 0 && max_force > 0.0 && !std::isnan(max_force) && compute_budget_ns > 0.0 &&
                    max_overruns_in_row > 0 && max_fallbacks_in_row > 0 && feature_rate_limit > 0.0;
    return ok ? ParametersCheck::kOk : ParametersCheck::kInvalid;
  }
};

}  // namespace concerto::control
