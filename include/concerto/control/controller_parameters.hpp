// The controller's tunable parameters: limits, tolerances and fault policies, set at
// configuration and changed at run time only through the lock-free hand-off.
#pragma once

#include <cmath>
#include <cstdint>

namespace concerto::control {

// The first parameter out of its range (check() tests them in declaration order), or kOk.
enum class ParametersCheck : std::uint8_t {
  kOk,
  kCycleTime,
  kFlangeSpeedLimit,
  kMaxTrackingError,
  kMaxSampleAge,
  kMaxSampleDelay,
  kReadingMargin,
  kMaxForce,
  kMaxTorque,
  kComputeBudget,
  kMaxOverrunTime,
  kMaxFallbackTime,
  kFeatureRateLimit,
};

[[nodiscard]] constexpr const char* to_string(ParametersCheck c) noexcept {
  switch (c) {
    case ParametersCheck::kOk: return "ok";
    case ParametersCheck::kCycleTime: return "cycle_time outside [1e-5, 0.1] s";
    case ParametersCheck::kFlangeSpeedLimit: return "flange_speed_limit not finite and positive";
    case ParametersCheck::kMaxTrackingError: return "max_tracking_error outside (0, 0.5] rad";
    case ParametersCheck::kMaxSampleAge: return "max_sample_age_ns outside [cycle_time, 1 s] (a sample is up to a period old)";
    case ParametersCheck::kMaxSampleDelay: return "max_sample_delay_ns outside [0, 1 s]";
    case ParametersCheck::kReadingMargin: return "reading_margin outside [0, 0.1] rad";
    case ParametersCheck::kMaxForce: return "max_force not positive (infinity switches the check off)";
    case ParametersCheck::kMaxTorque: return "max_torque not positive (infinity switches the check off)";
    case ParametersCheck::kComputeBudget: return "compute_budget_ns not finite and positive";
    case ParametersCheck::kMaxOverrunTime: return "max_overrun_time_ns not positive";
    case ParametersCheck::kMaxFallbackTime: return "max_fallback_time_ns not positive";
    case ParametersCheck::kFeatureRateLimit: return "feature_rate_limit not finite and positive";
  }
  return "unknown";
}

struct ControllerParameters {
  // s, dt of integration (the driving clock's period). The cycle's model (a constant joint
  // velocity over a cycle, acceleration limits as qdot_prev +- a_max dt) is one of servo
  // rates: 10 us to 100 ms.
  double cycle_time = 0.001;
  double flange_speed_limit = 0.25;     // m/s, each flange's linear speed (0.25: the T1 limit)
  // rad, |q_cmd - q_measured| per joint: no wind-up under a push. At most 0.5 rad: beyond
  // that it bounds nothing a joint's range would notice.
  double max_tracking_error = 0.02;
  // A joint state or wrench older than this is stale: at least one cycle_time (a port's
  // latest sample may be a period old when the cycle runs; below it every cycle would be a
  // fault), at most 1 s. The default suits periods up to 3 ms: set it for a slower clock.
  std::int64_t max_sample_age_ns = 3'000'000;
  // How long after it was measured a sample may arrive (its stamp is its arrival): a KUKA
  // FRI sample can legitimately come 30 ms late. With reading_margin it bounds how far a
  // joint's reading may move between two samples: v_max (stamp difference + this) + margin;
  // further is a measurement fault (a glitch, a corrupt reading), never a command.
  std::int64_t max_sample_delay_ns = 30'000'000;
  double reading_margin = 0.001;        // rad (m), quantization and noise of one reading
  double max_force = 150.0;             // N, a measured force above it is a fault (a spike, a collision)
  double max_torque = 40.0;             // N m, likewise for the measured torque about the flange
  double compute_budget_ns = 500'000.0; // one cycle's compute time above it is an overrun
  // ns: overruns (failed solves) in a row latch a fault once their cycles' periods add up to
  // this: a time, whatever the period (3 and 20 cycles at 1 kHz; one cycle suffices when it
  // is below the period).
  std::int64_t max_overrun_time_ns = 3'000'000;
  std::int64_t max_fallback_time_ns = 20'000'000;
  double feature_rate_limit = 100.0;    // 1/s (feature units/s), hard bound on every feature variable's rate
  std::uint32_t fault_reset = 0;        // a changed value clears the latched faults (an operator's reset)

  // The cycle's period in ns (cycle_time rounded to the ns): what the time limits count.
  [[nodiscard]] std::int64_t cycle_period_ns() const noexcept { return std::llround(cycle_time * 1e9); }

  [[nodiscard]] ParametersCheck check() const noexcept {
    constexpr std::int64_t kSecond = 1'000'000'000;
    if (!(cycle_time >= 1e-5 && cycle_time <= 0.1)) return ParametersCheck::kCycleTime;
    if (!(flange_speed_limit > 0.0 && std::isfinite(flange_speed_limit))) return ParametersCheck::kFlangeSpeedLimit;
    if (!(max_tracking_error > 0.0 && max_tracking_error <= 0.5)) return ParametersCheck::kMaxTrackingError;
    if (!(max_sample_age_ns >= cycle_period_ns() && max_sample_age_ns <= kSecond)) return ParametersCheck::kMaxSampleAge;
    if (!(max_sample_delay_ns >= 0 && max_sample_delay_ns <= kSecond)) return ParametersCheck::kMaxSampleDelay;
    if (!(reading_margin >= 0.0 && reading_margin <= 0.1)) return ParametersCheck::kReadingMargin;
    if (!(max_force > 0.0)) return ParametersCheck::kMaxForce;  // NaN fails every comparison
    if (!(max_torque > 0.0)) return ParametersCheck::kMaxTorque;
    if (!(compute_budget_ns > 0.0 && std::isfinite(compute_budget_ns))) return ParametersCheck::kComputeBudget;
    if (max_overrun_time_ns <= 0) return ParametersCheck::kMaxOverrunTime;
    if (max_fallback_time_ns <= 0) return ParametersCheck::kMaxFallbackTime;
    if (!(feature_rate_limit > 0.0 && std::isfinite(feature_rate_limit))) return ParametersCheck::kFeatureRateLimit;
    return ParametersCheck::kOk;
  }
};

}  // namespace concerto::control
