// How far a point misses a QP's constraints in the problem's own units, against the tolerance
// an optimal answer promises (QpSettings::primal_tolerance), evaluated in long double.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <ostream>

#include <Eigen/Core>

#include "concerto/qp/qp_problem.hpp"

namespace concerto::test {

// For each constraint c (a bound on x_j, or a row a_i'x) with value v_c:
//   violation_c = max(0, lo_c - v_c, v_c - hi_c), v_c = a_i'x summed in long double, so this
//                 check adds almost no rounding of its own;
//   allowed_c   = primal_tolerance * max(1, finite |lo_c|, |hi_c|) + 2 n eps sum_j |a_ij x_j|
//                 (0 for a bound): the tolerance QpSettings states, plus the rounding that
//                 evaluating a'x in double carries, which no x of doubles can beat where the
//                 terms of a'x are far larger than its bounds.
// `worst` is the largest violation_c / allowed_c: above 1, x misses constraint `constraint`
// (bounds 0..n-1, then rows n..n+m-1) beyond its tolerance.
struct ToleranceExcess {
  double worst = 0.0;
  int constraint = -1;
  double violation = 0.0;  // of that constraint
  double allowed = 0.0;
};

inline std::ostream& operator<<(std::ostream& os, const ToleranceExcess& e) {
  return os << "violation / allowed " << e.worst << " at constraint " << e.constraint << " (violation " << e.violation
            << ", allowed " << e.allowed << ")";
}

template <int kN, int kM, typename X>
ToleranceExcess tolerance_excess(const qp::QpProblem<kN, kM>& p, const Eigen::MatrixBase<X>& x, double primal_tolerance) {
  const int n = p.variables();
  const int m = p.rows();
  ToleranceExcess e;
  if (x.size() != n || !x.allFinite()) {
    e.worst = qp::kInfinity;
    return e;
  }
  const auto finite_abs = [](double b) -> long double { return std::isfinite(b) ? std::abs(b) : 0.0; };
  // In long double throughout: terms of 1e300 each must not overflow the allowance to inf.
  const auto consider = [&](int c, long double v, double lo, double hi, long double rounding) {
    const long double violation = std::max({0.0L, lo - v, v - hi});
    const long double allowed = primal_tolerance * std::max({1.0L, finite_abs(lo), finite_abs(hi)}) + rounding;
    const long double ratio = violation / allowed;
    if (ratio > e.worst)
      e = ToleranceExcess{static_cast<double>(ratio), c, static_cast<double>(violation), static_cast<double>(allowed)};
  };
  for (int j = 0; j < n; ++j) consider(j, x[j], p.lb[j], p.ub[j], 0.0L);
  const double eps = std::numeric_limits<double>::epsilon();
  for (int i = 0; i < m; ++i) {
    long double v = 0.0L;
    long double terms = 0.0L;
    for (int j = 0; j < n; ++j) {
      const long double t = static_cast<long double>(p.A(i, j)) * x[j];
      v += t;
      terms += std::abs(t);
    }
    consider(n + i, v, p.lA[i], p.uA[i], 2.0L * n * eps * terms);
  }
  return e;
}

}  // namespace concerto::test
