// What one controller cycle did (its status) and why it faulted (fault bits), with names
// for reports: the one vocabulary of the cycle report, the trace and the state machines.
#pragma once

#include <cstdint>

namespace concerto::control {

enum class CycleStatus : std::uint8_t {
  kOk,          // solved; the command follows the active skills
  kNotStarted,  // no valid joint state yet, or an invalid configuration: nothing is commanded (CommandMode::kNone)
  kFallback,    // this cycle's solve failed: the previous joint velocities, decelerating within the hard bounds
  kSafeStop,    // a latched fault: decelerating to standstill within the acceleration limits, then holding
};

// Bits of CycleReport::faults. Any bit is a Fault event for the state machines; the ones
// marked "latched" also stop the robots until reset_fault() (they make the cycle's inputs
// or its own timing untrustworthy).
enum FaultBit : std::uint32_t {
  kJointStateInvalid = 1u << 0,  // latched: flagged invalid, a NaN or infinity, stale or missing
  kWrenchInvalid = 1u << 1,      // latched: likewise for a wrench a robot's skills read
  kWrenchLimit = 1u << 2,        // latched: a force or torque above its configured maximum (a spike or a collision)
  kBeyondHardLimit = 1u << 3,    // latched: a joint measured beyond its limit plus the hard margin
  kSolveFailed = 1u << 4,        // this cycle: any QP status but optimal (infeasible, iteration cap, numerical
                                 // failure, invalid input or settings, an inaccurate answer): the fallback
  kFallbackLimit = 1u << 5,      // latched: too many failed solves in a row
  kOverrunLimit = 1u << 6,       // latched: too many cycles in a row over the compute budget
  kCapacity = 1u << 7,           // latched: the rows did not fit the QP (a configuration error)
  kMeasurementJump = 1u << 8,    // latched: a joint's reading moved further than the joint can between two samples
  kConfigurationInvalid = 1u << 9,  // not started: the parameters, the QP settings or a robot's joint limits fail their
                                    // check, or a skill's control point is not its robot's wrench reference
                                    // (Controller::check_configuration() says which)
};
inline constexpr std::uint32_t kLatchedFaults = kJointStateInvalid | kWrenchInvalid | kWrenchLimit | kBeyondHardLimit |
                                                kFallbackLimit | kOverrunLimit | kCapacity | kMeasurementJump;

[[nodiscard]] constexpr const char* to_string(CycleStatus s) noexcept {
  switch (s) {
    case CycleStatus::kOk: return "ok";
    case CycleStatus::kNotStarted: return "not started";
    case CycleStatus::kFallback: return "fallback";
    case CycleStatus::kSafeStop: return "safe stop";
  }
  return "unknown";
}

// The name of the lowest fault bit set in `faults` ("" for none).
[[nodiscard]] constexpr const char* fault_name(std::uint32_t faults) noexcept {
  if (faults & kJointStateInvalid) return "joint state invalid";
  if (faults & kWrenchInvalid) return "wrench invalid";
  if (faults & kWrenchLimit) return "wrench above limit";
  if (faults & kBeyondHardLimit) return "joint beyond hard limit";
  if (faults & kSolveFailed) return "solve failed";
  if (faults & kFallbackLimit) return "too many failed solves";
  if (faults & kOverrunLimit) return "too many overruns";
  if (faults & kCapacity) return "QP capacity exceeded";
  if (faults & kMeasurementJump) return "joint reading jumped";
  if (faults & kConfigurationInvalid) return "configuration invalid";
  return "";
}

}  // namespace concerto::control
