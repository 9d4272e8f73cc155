// The knobs of one solve: the iteration cap that bounds its time, and the tolerances
// (all on rows normalized to unit length in the solver's scaled space), with their check.
#pragma once

#include <cstdint>

namespace concerto::qp {

// The result of QpSettings::check(): kOk, or the first setting outside its range (in the
// order of the members), named by to_string().
enum class QpSettingsCheck : std::uint8_t {
  kOk,
  kMaxIterations,          // negative
  kPrimalTolerance,        // not in [kSmallestTolerance, kLargestTolerance] (NaN included)
  kDualTolerance,          // not in [0, kLargestTolerance]
  kPivotTolerance,         // not in [kSmallestTolerance, kLargestPivotTolerance]
  kProximalWeight,         // not in [kSmallestProximalWeight, 1]
  kMaxProximalIterations,  // negative
  kProximalTolerance,      // not in [kSmallestTolerance, kLargestTolerance]
};

[[nodiscard]] constexpr const char* to_string(QpSettingsCheck c) noexcept {
  switch (c) {
    case QpSettingsCheck::kOk: return "ok";
    case QpSettingsCheck::kMaxIterations: return "max_iterations is negative";
    case QpSettingsCheck::kPrimalTolerance: return "primal_tolerance is not in [1e-15, 1e-3]";
    case QpSettingsCheck::kDualTolerance: return "dual_tolerance is not in [0, 1e-3]";
    case QpSettingsCheck::kPivotTolerance: return "pivot_tolerance is not in [1e-15, 1e-6]";
    case QpSettingsCheck::kProximalWeight: return "proximal_weight is not in [1e-10, 1]";
    case QpSettingsCheck::kMaxProximalIterations: return "max_proximal_iterations is negative";
    case QpSettingsCheck::kProximalTolerance: return "proximal_tolerance is not in [1e-15, 1e-3]";
  }
  return "unknown";
}

struct QpSettings {
  // The ranges check() accepts. A relative tolerance below about 5 eps cannot be met in
  // double precision; above 1e-3 it no longer describes a solution. The cycling guard raises
  // the pivot tolerance up to kLargestPivotTolerance, so a larger one would start beyond it.
  // kSmallestProximalWeight is the floor the solver itself lowers eps to when the proximal
  // iterations crawl (relative to H's scale); a setting starts no lower.
  static constexpr double kSmallestTolerance = 1e-15;
  static constexpr double kLargestTolerance = 1e-3;
  static constexpr double kLargestPivotTolerance = 1e-6;
  static constexpr double kSmallestProximalWeight = 1e-10;

  int max_iterations = 1000;          // working-set changes; the cap bounds the solve time (0: stop at once)
  double primal_tolerance = 1e-9;     // accepted violation of a row or bound, relative to
                                      // max(1, |its finite bounds|), in the problem's units
  double dual_tolerance = 1e-12;      // multiplier of the wrong sign still accepted as zero
  double pivot_tolerance = 1e-12;     // a working-set pivot below this (relative) is singular
  double proximal_weight = 1e-6;      // eps of the proximal iterations used when H is only
                                      // positive semidefinite, relative to max(1, max |H_jj|):
                                      // H + eps I, x pulled to the last x
  int max_proximal_iterations = 200;  // outer iterations of the proximal method
  // Stop when |x_k+1 - x_k|_inf <= this * max(1, |x|_inf). Not tighter: along the null
  // space of H the least-distance scaling amplifies rounding by 1/sqrt(eps), and the
  // iterates then alternate at about 1e-9 (seen on HS52).
  double proximal_tolerance = 1e-7;

  // Every setting in its range (each comparison written so that NaN fails it). The solvers
  // call it first and answer QpStatus::kInvalidSettings otherwise; a configuration calls it
  // to learn which setting is wrong. O(1), no allocation.
  [[nodiscard]] constexpr QpSettingsCheck check() const noexcept {
    if (max_iterations < 0) return QpSettingsCheck::kMaxIterations;
    if (!in_range(primal_tolerance, kSmallestTolerance, kLargestTolerance)) return QpSettingsCheck::kPrimalTolerance;
    if (!in_range(dual_tolerance, 0.0, kLargestTolerance)) return QpSettingsCheck::kDualTolerance;
    if (!in_range(pivot_tolerance, kSmallestTolerance, kLargestPivotTolerance)) return QpSettingsCheck::kPivotTolerance;
    if (!in_range(proximal_weight, kSmallestProximalWeight, 1.0)) return QpSettingsCheck::kProximalWeight;
    if (max_proximal_iterations < 0) return QpSettingsCheck::kMaxProximalIterations;
    if (!in_range(proximal_tolerance, kSmallestTolerance, kLargestTolerance)) return QpSettingsCheck::kProximalTolerance;
    return QpSettingsCheck::kOk;
  }

 private:
  static constexpr bool in_range(double value, double lowest, double highest) noexcept {
    return value >= lowest && value <= highest;  // false for NaN
  }
};

}  // namespace concerto::qp
