// The answer in the problem's units: verify()'s tiers (the iteration's test, the rows its
// rounding may hide, exact held bounds and refinement), the objective and the multipliers.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>

#include "concerto/qp/detail/dual_active_set_workspace.hpp"
#include "concerto/qp/detail/dual_iteration.hpp"
#include "concerto/qp/detail/least_distance_form.hpp"
#include "concerto/qp/detail/working_set_factors.hpp"
#include "concerto/qp/qp_settings.hpp"
#include "concerto/qp/qp_status.hpp"
#include "concerto/qp/small_vector_kernels.hpp"

// Free functions over detail::DualActiveSetWorkspace (dual_active_set_workspace.hpp), passed
// as ws, and the solve's QpResult, passed as result.
namespace concerto::qp::detail {

// kOptimal when x meets every hard bound and row within its tolerance in the problem's
// units, primal_tolerance * max(1, |its finite bounds|) plus the rounding of its value
// (within_tolerance()), and the objective is finite; kInaccurate otherwise.
// The iteration tests the rows in the least-distance space, where a row's violation is
// its violation in the problem's units over |m_i| and accepted_violation(i) its tolerance
// over |m_i|: the same test, except that the scan passes over violations below its
// rounding floor (ws.floor, 45 eps (|u| + |v|)), and that a held row is only as exact as
// the rounding of w (held_rounding(), about |W| eps sum_k |lambda_k| where a nearly
// dependent working set makes the terms lambda_k m_k of u cancel). Tiers, so that the
// common case costs O(|W|):
//   1. the objective is finite; the floor is below tol min_i 1 / |m_i| (the smallest
//      accepted violation of any row), or no row outside the working set was violated by
//      more than that in the last scan (most_violated() records it where the floor is
//      above it); and the held rows' rounding is below their accepted violations
//      (held_rows_guarded(), O(1) or O(|W|)): the iteration's test stands;
//   2. otherwise each row whose accepted violation the floor (outside the working set)
//      or the held rounding (in it) exceeds, as with data far apart in magnitude (a large
//      f or bound beside a small H, rows of very different norms) or a nearly dependent
//      working set, is evaluated in the problem's units: O(n + m), plus O(n) per such row;
//   3. when one misses: the held bounds are set to their values exactly (x = R^-1 w
//      carries an absolute error of about eps |w| |R^-1|, which a bound far smaller than
//      x cannot absorb), the held rows refined in the problem's units (refine_primal(),
//      up to kVerifyRefinements steps) and every row checked (O(m n) a step); if one
//      still misses, the iteration goes on from its working set with the floor suspended
//      (rows beyond their tolerance enter, within what is left of the iteration cap),
//      then bounds, refinement and check again; the objective is then evaluated from H
//      and f.
// x changes only in tier 3, so an answer that met its tolerances is the one it was.
template <class Ws, class Result, class Problem>
QpStatus verify(Ws& ws, Result& result, const Problem& p, const QpSettings& settings) noexcept {
  const double smallest_accepted = ws.primal_tolerance * ws.min_inverse_norm;
  if (std::abs(result.objective) < kInfinity && (ws.floor <= smallest_accepted || !ws.beyond_smallest) &&
      held_rows_guarded(ws))
    return QpStatus::kOptimal;
  return verify_in_units(ws, result, p, settings);
}

// Tiers 2 and 3 of verify(). Out of line: called once, the compiler would inline it into
// run(), and its size slowed the common case by a few percent (bench/qp_protocol_bench).
template <class Ws, class Result, class Problem>
[[gnu::cold, gnu::noinline]] QpStatus verify_in_units(Ws& ws, Result& result, const Problem& p, const QpSettings& settings) noexcept {
  // |x'Hx| = |w|^2 and |f'x| may overflow where their sum does not: evaluated again as
  // x'(Hx / 2 + f) before the answer is refused.
  if (!(std::abs(result.objective) < kInfinity)) result.objective = objective_from_data(ws, result, p);
  if (!(std::abs(result.objective) < kInfinity)) return QpStatus::kInaccurate;
  // The scan's floor for a row outside the working set, the held rows' rounding for one in it.
  const double rounding = std::max(ws.floor, held_rounding(ws));
  bool met = true;
  for (int c = 0; c < ws.n + ws.m && met; ++c)
    if (checked_row(ws, p, c) && !(rounding <= accepted_violation(ws, c))) met = within_tolerance(ws, result, p, c);
  if (met) return QpStatus::kOptimal;
  if (!refined_within_tolerance(ws, result, p)) {
    ws.strict = true;
    const QpStatus strict = iterate(ws, result, settings, settings.max_iterations - result.iterations);
    ws.strict = false;
    if (strict != QpStatus::kOptimal) return QpStatus::kInaccurate;
    recover_primal(ws, result.x);
    if (!result.x.allFinite() || !refined_within_tolerance(ws, result, p)) return QpStatus::kInaccurate;
  }
  recover_multipliers(ws, result);
  result.objective = objective_from_data(ws, result, p);
  return std::abs(result.objective) < kInfinity ? QpStatus::kOptimal : QpStatus::kInaccurate;
}

// 0.5 x'Hx + f'x (plus the soft rows' penalties) from H and f, as sum_j x_j ((Hx)_j / 2 +
// f_j): each term stays finite where x'Hx alone would overflow. O(n^2); only the
// symmetric part of H counts in x'Hx.
template <class Ws, class Result, class Problem>
[[gnu::cold]] double objective_from_data(Ws& ws, Result& result, const Problem& p) noexcept {
  double sum = 0.0;
  for (int j = 0; j < ws.n; ++j) sum += result.x[j] * (0.5 * p.H.row(j).dot(result.x) + p.f[j]);
  return sum + 0.5 * slack_coordinates_squared(ws);
}

// How far rounding may move a held row's value m_c'w off its bound in the least-distance
// space: w = -v - sum_k lambda_k m_k sums |W| + 1 terms, so its error is at most
// (|W| + 1) u (|v| + sum_k |lambda_k|) (u = eps / 2, the unit roundoff; the lambda_k solve
// the working set's equations to the same order), and the product with the unit normal
// adds n u |w|. The terms lambda_k m_k exceed |u| far where a nearly dependent working set
// makes them cancel. O(1): sum_k |lambda_k| is recover_multipliers()'s.
template <class Ws>
double held_rounding(const Ws& ws) noexcept {
  const double unit_roundoff = 0.5 * std::numeric_limits<double>::epsilon();
  return unit_roundoff * ((ws.active_count + 1) * (ws.v_norm + ws.lambda_sum) + ws.n * ws.w_norm);
}

// Every row of the working set is held to within its accepted violation: its rounding
// (held_rounding()) is below it. O(1) when the rounding is below tol min_i 1 / |m_i|, else
// a second pass over the working set.
template <class Ws>
bool held_rows_guarded(const Ws& ws) noexcept {
  const double rounding = held_rounding(ws);
  if (rounding <= ws.primal_tolerance * ws.min_inverse_norm) return true;
  bool guarded = true;
  for (int k = 0; k < ws.active_count; ++k) guarded &= rounding <= accepted_violation(ws, ws.active[k]);
  return guarded;
}

// Sets the held bounds; if a row still misses, up to kVerifyRefinements steps of
// refine_primal() (each followed by setting the bounds again). True once every checked
// row meets its tolerance.
template <class Ws, class Result, class Problem>
[[gnu::cold]] bool refined_within_tolerance(Ws& ws, Result& result, const Problem& p) noexcept {
  set_held_bounds(ws, result, p);
  for (int step = 0; step < Ws::kVerifyRefinements; ++step) {
    if (all_within_tolerance(ws, result, p)) return true;
    refine_primal(ws, result, p);
    set_held_bounds(ws, result, p);
  }
  return all_within_tolerance(ws, result, p);
}

// One step of iterative refinement of the held rows in the problem's units: with r_k the
// residual of working-set row k (its value at x minus its bound, over |m_k|; for a soft row
// its value in the least-distance space, as refine_lambda() has it), the least-distance
// step that zeroes them, dw = -M_W' (M_W M_W')^-1 r, by the working set's LDL' factors.
// x moves by R^-1 dw and lambda by (M_W M_W')^-1 r, each as an update: x is not formed
// again from w, whose rounding (eps |v| and more, amplified by R^-1) is what is refined
// away. O(|W| n + n^2).
template <class Ws, class Result, class Problem>
[[gnu::cold]] void refine_primal(Ws& ws, Result& result, const Problem& p) noexcept {
  const int r = ws.active_count;
  for (int k = 0; k < r; ++k) {
    const int c = ws.active[k];
    const bool lower = ws.side[c] != Side::kUpper;  // kLower and kEquality: the lower bound
    if (c >= ws.n && p.soft_weight[c - ws.n] > 0.0) {
      ws.work[k] = row_value(ws, c, ws.w) - ws.lambda[k] * ws.soft_share[c] - (lower ? ws.lo[c] : ws.hi[c]);
    } else if (c < ws.n) {
      ws.work[k] = (result.x[c] - (lower ? p.lb[c] : p.ub[c])) * ws.inverse_norms[c];
    } else {
      const int i = c - ws.n;
      ws.work[k] = (p.A.row(i).dot(result.x) - (lower ? p.lA[i] : p.uA[i])) * ws.inverse_norms[c];
    }
  }
  for (int k = 0; k < r; ++k) ws.work[k] -= kernels::dot(address(ws.l, k, 0), ws.work.data(), k);
  for (int k = 0; k < r; ++k) ws.work[k] /= ws.d[k];
  back_substitute(ws, ws.work.data(), r);
  ws.step.setZero(ws.n);
  for (int k = 0; k < r; ++k) {
    const int c = ws.active[k];
    const int b = ws.span_begin[c];
    ws.lambda[k] += ws.work[k];
    kernels::axpy(-ws.work[k], address(ws.normals, c, b), ws.step.data() + b, ws.span_end[c] - b);
  }
  ws.w += ws.step;
  for (int i = 0; i < ws.n; ++i) result.x[i] += kernels::dot(address(ws.r_inverse, i, i), ws.step.data() + i, ws.span_end[i] - i);
}

// x_j := its bound for every bound in the working set.
template <class Ws, class Result, class Problem>
[[gnu::cold]] void set_held_bounds(Ws& ws, Result& result, const Problem& p) noexcept {
  for (int k = 0; k < ws.active_count; ++k) {
    const int c = ws.active[k];
    if (c < ws.n) result.x[c] = ws.side[c] == Side::kUpper ? p.ub[c] : p.lb[c];  // kLower and kEquality: lb
  }
}

template <class Ws, class Result, class Problem>
[[gnu::cold]] bool all_within_tolerance(Ws& ws, Result& result, const Problem& p) noexcept {
  for (int c = 0; c < ws.n + ws.m; ++c)
    if (checked_row(ws, p, c) && !within_tolerance(ws, result, p, c)) return false;
  return true;
}

// A row verify() checks: a bound or a hard row with a finite side (a soft row may be
// violated by design, a free row cannot be).
// The problem's bounds, not ws.lo and ws.hi: those are scaled by 1 / |m_i| and may overflow.
template <class Ws, class Problem>
bool checked_row(const Ws& ws, const Problem& p, int c) noexcept {
  if (c >= ws.n && p.soft_weight[c - ws.n] > 0.0) return false;
  const double lo = c < ws.n ? p.lb[c] : p.lA[c - ws.n];
  const double hi = c < ws.n ? p.ub[c] : p.uA[c - ws.n];
  return lo > -kInfinity || hi < kInfinity;
}

// Constraint c at x in the problem's units: its violation at most ws.primal_tolerance
// max(1, |finite lo|, |finite hi|), plus n eps sum_j |a_ij x_j| for a row (the rounding
// of a'x in double, which no x of doubles beats where its terms dwarf its bounds). A row
// of the working set is held at its bound: its distance from that bound counts, on both
// sides (a multiplier on a row that is not at its bound breaks complementarity).
// False for a NaN.
template <class Ws, class Result, class Problem>
[[gnu::cold]] bool within_tolerance(Ws& ws, Result& result, const Problem& p, int c) noexcept {
  double value = 0.0;
  double lo = 0.0;
  double hi = 0.0;
  double rounding = 0.0;
  if (c < ws.n) {
    value = result.x[c];
    lo = p.lb[c];
    hi = p.ub[c];
  } else {
    const int i = c - ws.n;
    double terms = 0.0;
    for (int j = 0; j < ws.n; ++j) {
      const double t = p.A(i, j) * result.x[j];
      value += t;
      terms += std::abs(t);
    }
    lo = p.lA[i];
    hi = p.uA[i];
    rounding = ws.n * std::numeric_limits<double>::epsilon() * terms;
  }
  const auto finite_size = [](double bound) { return std::abs(bound) < kInfinity ? std::abs(bound) : 0.0; };
  const Side side = ws.side[c];
  const double miss = side == Side::kInactive ? std::max({lo - value, value - hi, 0.0})
                                              : std::abs(value - (side == Side::kUpper ? hi : lo));
  return miss <= ws.primal_tolerance * std::max({1.0, finite_size(lo), finite_size(hi)}) + rounding;
}

// z_j = lambda / |m_j| for bounds, y_i likewise for rows.
// Also keeps sum_k |lambda_k| in ws.lambda_sum for held_rounding(), in the same pass.
template <class Ws, class Result>
void recover_multipliers(Ws& ws, Result& result) noexcept {
  result.bound_multipliers.setZero(ws.n);
  result.row_multipliers.setZero(ws.m);
  double sum = 0.0;
  for (int k = 0; k < ws.active_count; ++k) {
    const int c = ws.active[k];
    sum += std::abs(ws.lambda[k]);
    const double value = ws.lambda[k] * ws.inverse_norms[c];
    if (c < ws.n) result.bound_multipliers[c] = value;
    else result.row_multipliers[c - ws.n] = value;
  }
  ws.lambda_sum = sum;
}

}  // namespace concerto::qp::detail
