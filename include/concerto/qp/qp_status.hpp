// The outcome of one QP solve: a status every caller must look at, since only kOptimal
// comes with a solution that may become a command.
#pragma once

#include <cstdint>

namespace concerto::qp {

enum class QpStatus : std::uint8_t {
  kOptimal,           // x satisfies the KKT conditions within the settings' tolerances, and
                      // every hard constraint within primal_tolerance in the problem's units
  kInfeasible,        // the constraints have no common point (a certificate was found)
  kIterationLimit,    // the iteration cap was reached; the iterate is not primal feasible
  kNumericalFailure,  // a factorization broke down (H not positive definite, tiny pivots)
  kInvalidInput,      // NaN or infinity in H, f or A, a lower bound above its upper bound,
                      // sizes over the capacity
  kInvalidSettings,   // QpSettings::check() failed: it names the setting
  kInaccurate,        // the iteration ended, but x misses a hard constraint by more than its
                      // tolerance in the problem's units, or the objective overflows: the
                      // data's magnitudes (or conditioning) are beyond what the solve
                      // resolves in double precision. x is not a solution.
};

[[nodiscard]] constexpr const char* to_string(QpStatus s) noexcept {
  switch (s) {
    case QpStatus::kOptimal: return "optimal";
    case QpStatus::kInfeasible: return "infeasible";
    case QpStatus::kIterationLimit: return "iteration limit";
    case QpStatus::kNumericalFailure: return "numerical failure";
    case QpStatus::kInvalidInput: return "invalid input";
    case QpStatus::kInvalidSettings: return "invalid settings";
    case QpStatus::kInaccurate: return "inaccurate";
  }
  return "unknown";
}

}  // namespace concerto::qp
