// The dual active-set iteration on the least-distance form: the violation scan, the steps
// toward lambda*, entering and dependent rows, refinement and the cycling guard.
#pragma once

#include <algorithm>
#include <cmath>

#include "concerto/qp/detail/dual_active_set_workspace.hpp"
#include "concerto/qp/detail/least_distance_form.hpp"
#include "concerto/qp/detail/working_set_factors.hpp"
#include "concerto/qp/qp_settings.hpp"
#include "concerto/qp/qp_status.hpp"
#include "concerto/qp/small_vector_kernels.hpp"

// Free functions over detail::DualActiveSetWorkspace (dual_active_set_workspace.hpp), passed
// as ws, and the solve's QpResult (its counters), passed as result.
namespace concerto::qp::detail {

struct Violation {
  int row = -1;  // -1: none beyond its tolerance
  Side side = Side::kInactive;
  double value = 0.0;  // m_i'(u - v)
};

// No row is held to less than the rounding of its value: m_i'u and the bound offset
// m_i'v carry errors of about eps (|u| + |v|), and when f is large u and v are large and
// nearly cancel (x = R^-1 (u - v)); below that floor the iteration chases rounding. Kept
// in ws.floor for verify(), which checks in the problem's units what the floor let pass.
template <class Ws>
double rounding_floor(Ws& ws) noexcept {
  double w_norm = ws.w.norm();
  if (!(w_norm < kInfinity)) w_norm = norm_beyond_overflow(ws.w);
  ws.w_norm = w_norm;
  ws.floor = Ws::kRoundingFloor * (w_norm + 2.0 * ws.v_norm);  // |u| <= |w| + |v|
  return ws.floor;
}

template <bool kRecordBeyond, class Ws>
Violation scan(Ws& ws, double floor) noexcept {
  Violation worst;
  const auto& w = ws.w;
  double worst_violation = ws.strict ? 0.0 : floor;
  const double smallest_accepted = ws.primal_tolerance * ws.min_inverse_norm;
  bool exceeded = false;  // an or, not a max: each row waits one cycle on the one before, not four
  const auto consider = [&](int i, double value) {
    const double below = ws.lo[i] - value;
    const double above = value - ws.hi[i];
    const double violation = std::max(below, above);
    if constexpr (kRecordBeyond) exceeded |= violation > smallest_accepted;
    if (violation > worst_violation && violation > accepted_violation(ws, i)) {
      worst_violation = violation;
      worst.row = i;
      worst.value = value;
      worst.side = ws.lo[i] == ws.hi[i] ? Side::kEquality : (below > above ? Side::kLower : Side::kUpper);
    }
  };
  const auto wanted = [&](int i) {
    return ws.side[i] == Side::kInactive && !(ws.lo[i] == -kInfinity && ws.hi[i] == kInfinity);
  };
  const int c = ws.n + ws.m;
  for (int j = 0; j < ws.n; ++j)
    if (wanted(j)) consider(j, row_value(ws, j, w));
  // General rows four at a time over their common span when all four are wanted.
  int i = ws.n;
  for (; i + 4 <= c; i += 4) {
    if (wanted(i) && wanted(i + 1) && wanted(i + 2) && wanted(i + 3)) {
      const int b = std::min({ws.span_begin[i], ws.span_begin[i + 1], ws.span_begin[i + 2], ws.span_begin[i + 3]});
      const int e = std::max({ws.span_end[i], ws.span_end[i + 1], ws.span_end[i + 2], ws.span_end[i + 3]});
      double values[4];
      kernels::dot_four(address(ws.normals, i, b), address(ws.normals, i + 1, b), address(ws.normals, i + 2, b),
                        address(ws.normals, i + 3, b), w.data() + b, std::max(e - b, 0), values);
      for (int k = 0; k < 4; ++k) consider(i + k, values[k]);
    } else {
      for (int k = i; k < i + 4; ++k)
        if (wanted(k)) consider(k, row_value(ws, k, w));
    }
  }
  for (; i < c; ++i)
    if (wanted(i)) consider(i, row_value(ws, i, w));
  if constexpr (kRecordBeyond) ws.beyond_smallest = exceeded;
  return worst;
}

// The row outside the working set farthest from its bounds in the least-distance space
// (the normalized violation), among those violated beyond their tolerance. Rows in the
// working set and free rows are not evaluated; an unbounded side gives -inf.
// Where the floor exceeds the smallest accepted violation of any row (tol min_i 1 / |m_i|),
// it may hide a row violated beyond its tolerance: that scan records in ws.beyond_smallest
// whether a scanned row was violated by more than that smallest accepted violation, and
// when no row is picked and none was, the floor hid none (verify() checks otherwise). The
// other scans record nothing, and cost what they did.
template <class Ws>
Violation most_violated(Ws& ws) noexcept {
  const double floor = rounding_floor(ws);
  return floor <= ws.primal_tolerance * ws.min_inverse_norm ? scan<false>(ws, floor) : scan<true>(ws, floor);
}

// |u|^2 over the soft rows' own coordinates: lambda_k^2 times each row's share.
template <class Ws>
double slack_coordinates_squared(const Ws& ws) noexcept {
  if (ws.dimension == ws.n) return 0.0;  // no soft rows
  double sum = 0.0;
  for (int k = 0; k < ws.active_count; ++k) sum += ws.lambda[k] * ws.lambda[k] * ws.soft_share[ws.active[k]];
  return sum;
}

template <class Ws>
double smallest_pivot(const Ws& ws) noexcept {
  double d = 1.0;
  for (int k = 0; k < ws.active_count; ++k) d = std::min(d, ws.d[k]);
  return d;
}

// lambda += (M_W M_W')^-1 (M_W u - b_W), then u = -M_W' lambda again; kept only when every
// multiplier keeps its sign (the iteration stays dual feasible).
template <class Ws>
void refine_lambda(Ws& ws, const QpSettings& settings) noexcept {
  const int r = ws.active_count;
  const auto& w = ws.w;
  for (int k = 0; k < r; ++k) {
    const int c = ws.active[k];
    ws.work[k] = row_value(ws, c, w) - ws.lambda[k] * ws.soft_share[c] - (ws.side[c] == Side::kLower ? ws.lo[c] : ws.hi[c]);
  }
  for (int k = 0; k < r; ++k) ws.work[k] -= kernels::dot(address(ws.l, k, 0), ws.work.data(), k);
  for (int k = 0; k < r; ++k) ws.work[k] /= ws.d[k];
  back_substitute(ws, ws.work.data(), r);
  for (int k = 0; k < r; ++k) {
    const Side s = ws.side[ws.active[k]];
    const double refined = ws.lambda[k] + ws.work[k];
    if ((s == Side::kUpper && refined < -settings.dual_tolerance) ||
        (s == Side::kLower && refined > settings.dual_tolerance))
      return;
  }
  for (int k = 0; k < r; ++k) ws.lambda[k] += ws.work[k];
  compute_u(ws);
}

// Removes working-set entry k (remove_active()), counted in result.working_set_changes.
template <class Ws, class Result>
void remove_counted(Ws& ws, Result& result, int k) noexcept {
  ++result.working_set_changes;
  remove_active(ws, k);
}

// Adds row i, held at ws.entering_side, to the working set with multiplier 0. A row dependent
// on the working set (or beyond a full one) enters too, as its last entry with its pivot
// below tolerance:
// null_step() then moves the multipliers along the null direction its L row gives and
// removes the first to reach zero, and the removal's rank-one update turns that L row and
// pivot into the ones of the remaining set, so the row's products are never computed twice.
template <class Ws, class Result>
void enter(Ws& ws, Result& result, int i) noexcept {
  ++result.working_set_changes;
  const int r = ws.active_count;
  if (!append_active(ws, i)) {
    for (int k = 0; k < r; ++k) ws.l(r, k) = ws.new_row[k];
    ws.l(r, r) = 1.0;
    ws.d[r] = r < ws.dimension ? std::max(ws.new_pivot, 0.0) : 0.0;  // beyond a full set: exactly dependent
    ws.active[r] = i;
    ws.active_count = r + 1;
    ws.dependent_entry = true;
  }
  ws.side[i] = ws.entering_side;
  ws.lambda[r] = 0.0;
}

// One step along the null direction of the dependent last entry: p_W = -sign L^-T l, with l
// its L row, until the first multiplier reaches zero; that entry leaves. False when none
// blocks: the dual is unbounded, the QP infeasible.
template <class Ws, class Result>
bool null_step(Ws& ws, Result& result, const QpSettings& settings) noexcept {
  const int r = ws.active_count - 1;  // the dependent entry
  for (int k = 0; k < r; ++k) ws.direction[k] = ws.l(r, k);
  back_substitute(ws, ws.direction.data(), r);
  int blocking = -1;
  double step = kInfinity;
  for (int k = 0; k < r; ++k) {
    const double p = -ws.entering_sign * ws.direction[k];
    ws.direction[k] = p;
    const Side s = ws.side[ws.active[k]];
    if ((s == Side::kUpper && p < -settings.dual_tolerance) || (s == Side::kLower && p > settings.dual_tolerance)) {
      const double t = -ws.lambda[k] / p;
      if (t < step) {
        step = t;
        blocking = k;
      }
    }
  }
  if (blocking < 0) return false;
  for (int k = 0; k < r; ++k) ws.lambda[k] += step * ws.direction[k];
  ws.lambda[r] += step * ws.entering_sign;
  remove_counted(ws, result, blocking);
  ws.dependent_entry = !(ws.d[ws.active_count - 1] >= ws.pivot_tolerance);
  return true;
}

// A solve that ends with a dependent entry (infeasible, or out of iterations) leaves it out
// of the working set it keeps.
template <class Ws, class Result>
void drop_dependent_entry(Ws& ws, Result& result) noexcept {
  if (!ws.dependent_entry) return;
  ws.dependent_entry = false;
  remove_counted(ws, result, ws.active_count - 1);
}

// The dual iteration on the current row bounds, from the current working set with
// multipliers ws.lambda (dual feasible).
template <class Ws, class Result>
QpStatus iterate(Ws& ws, Result& result, const QpSettings& settings, int budget) noexcept {
  int refined_at = -1;  // result.working_set_changes when lambda was last refined
  double best_distance = -1.0;  // the largest 0.5 |u|^2 (the dual objective) at a full step
  int stalled = 0;              // full steps since it last rose
  for (;;) {
    if (budget-- <= 0) {
      drop_dependent_entry(ws, result);
      compute_u(ws);
      return QpStatus::kIterationLimit;
    }
    ++result.iterations;
    if (ws.dependent_entry) {
      if (!null_step(ws, result, settings)) {
        drop_dependent_entry(ws, result);
        return QpStatus::kInfeasible;
      }
      continue;
    }
    solve_lambda_star(ws);
    // Dual feasibility of lambda*: the first multiplier to reach zero on the way there.
    int blocking = -1;
    double step = 1.0;
    for (int k = 0; k < ws.active_count; ++k) {
      const Side s = ws.side[ws.active[k]];
      const double target = ws.lambda_star[k];
      const bool wrong = (s == Side::kUpper && target < -settings.dual_tolerance) ||
                         (s == Side::kLower && target > settings.dual_tolerance);
      if (!wrong) continue;
      const double t = ws.lambda[k] / (ws.lambda[k] - target);
      if (t < step) {
        step = t;
        blocking = k;
      }
    }
    if (blocking >= 0) {
      for (int k = 0; k < ws.active_count; ++k) ws.lambda[k] += step * (ws.lambda_star[k] - ws.lambda[k]);
      remove_counted(ws, result, blocking);
      continue;
    }
    for (int k = 0; k < ws.active_count; ++k) ws.lambda[k] = ws.lambda_star[k];
    compute_u(ws);
    // Cycling guard. Each full step raises the dual objective 0.5 |u|^2, unless nearly
    // dependent working-set rows (pivots just above the tolerance) make lambda* wrong by
    // rounding and the iteration circles. After kStallLimit full steps without raising the
    // best value, rows count as dependent from a pivot 1000 times larger (up to
    // kMaxPivotTolerance) and the working set is factorized again from its rows, dropping
    // those that now depend on the rows before them: they enter again only through the
    // null-space step meant for dependent rows.
    const double now = 0.5 * ((ws.w + ws.v).squaredNorm() + slack_coordinates_squared(ws));  // |u|^2 and the slacks'
    stalled = now > best_distance + Ws::kProgressTolerance * std::max(1.0, now) ? 0 : stalled + 1;
    best_distance = std::max(best_distance, now);
    if (stalled >= Ws::kStallLimit && ws.pivot_tolerance < Ws::kMaxPivotTolerance) {
      ws.pivot_tolerance = std::min(Ws::kMaxPivotTolerance, 1e3 * ws.pivot_tolerance);
      refactorize_working_set(ws);
      stalled = 0;
      continue;
    }
    Violation worst = most_violated(ws);
    // Nearly dependent working-set rows (a pivot below kRefinementPivot) hold their bounds
    // only to rounding amplified by 1 / D, and so does the scan's view of the others: one
    // step of iterative refinement of lambda per working set, before its scan is trusted to
    // pick the next row or to end the solve. (Refined only before ending, a working set of
    // the problem's own equalities restored first, soft_rows_test seed 9101402, took a bound
    // violated by rounding as entering, found it dependent, and certified a feasible QP
    // infeasible.)
    if (refined_at != result.working_set_changes && ws.active_count > 0 && smallest_pivot(ws) < Ws::kRefinementPivot) {
      refine_lambda(ws, settings);
      refined_at = result.working_set_changes;
      worst = most_violated(ws);
    }
    if (worst.row < 0) return QpStatus::kOptimal;
    const int i = worst.row;
    if (ws.lo[i] == kInfinity || ws.hi[i] == -kInfinity) return QpStatus::kInfeasible;  // zero row
    ws.entering_side = worst.side;
    if (worst.side == Side::kEquality) ws.entering_sign = worst.value > ws.hi[i] ? 1.0 : -1.0;
    else ws.entering_sign = worst.side == Side::kUpper ? 1.0 : -1.0;
    enter(ws, result, i);
  }
}

}  // namespace concerto::qp::detail
