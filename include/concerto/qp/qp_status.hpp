// The outcome of one QP solve: a status every caller must look at, since only kOptimal
// comes with a solution that may become a command.
#pragma once

#include <cstdint>

namespace concerto::qp {

enum class QpStatus : std::uint8_t {
  kOptimal,           // x satisfies the KKT conditions within the settings' tolerances
  kInfeasible,        // the constraints have no common point (a certificate was found)
  kIterationLimit,    // the iteration cap was reached; the iterate is not primal feasible
  kNumericalFailure,  // a factorization broke down (H not positive definite, tiny pivots)
  kInvalidInput,      // NaN or infinity in H, f or A, a lower bound above its upper bound,
                      // sizes over the capacity
};

[[nodiscard]] constexpr const char* to_string(QpStatus s) noexcept {
  switch (s) {
    case QpStatus::kOptimal: return "optimal";
    case QpStatus::kInfeasible: return "infeasible";
    case QpStatus::kIterationLimit: return "iteration limit";
    case QpStatus::kNumericalFailure: return "numerical failure";
    case QpStatus::kInvalidInput: return "invalid input";
  }
  return "unknown";
}

}  // namespace concerto::qp
