// The QP solver of the control cycle: a dual active-set method on the least-distance form
// (Goldfarb-Idnani; Arnstrom, Bemporad, Axehill 2022) with recursive LDL' updates of the
// working set, warm started, in storage fixed by its capacity. No heap, no exceptions.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>

#include <Eigen/Core>

#include "concerto/qp/detail/answer_check.hpp"
#include "concerto/qp/detail/dual_active_set_workspace.hpp"
#include "concerto/qp/detail/dual_iteration.hpp"
#include "concerto/qp/detail/least_distance_form.hpp"
#include "concerto/qp/detail/proximal_path.hpp"
#include "concerto/qp/detail/working_set_factors.hpp"
#include "concerto/qp/qp_problem.hpp"
#include "concerto/qp/qp_result.hpp"
#include "concerto/qp/qp_settings.hpp"
#include "concerto/qp/qp_status.hpp"
#include "concerto/qp/small_vector_kernels.hpp"

namespace concerto::qp {

// Method. With H = R'R (Cholesky) and u = R x + R^-T f the QP becomes the least-distance
// problem  min 0.5 |u|^2  s.t.  lo_i <= m_i' u <= hi_i, one row per variable bound
// (m = R^-T e_j, a row of R^-1) and per general row (m = R^-T a_i), each normalized to
// unit length. The dual active-set iteration keeps a working set W of rows held at one
// of their bounds and dual-feasible multipliers lambda (>= 0 at an upper bound, <= 0 at a
// lower one, free for an equality; the equality rows and fixed bounds are in it from the
// start when they are linearly independent), with u = -M_W' lambda:
//   1. solve (M_W M_W') lambda* = -b_W with the LDL' factors of M_W M_W' (the forward
//      substitution kept across iterations: O(|W|) after an append);
//   2. if lambda* has the right signs, take it; stop when no row is violated by more than
//      its tolerance, else add the row with the largest normalized violation to W (one
//      LDL' row, O(|W| n)); a row dependent on W moves lambda along the null direction
//      until a multiplier reaches zero and leaves (none reaching zero certifies
//      infeasibility);
//   3. otherwise step from lambda toward lambda* until the first multiplier reaches zero
//      and remove it (a rank-one LDL' update, O(|W|^2)).
// At the end, nearly dependent working sets (a pivot below 1e-6) get one step of iterative
// refinement of lambda; a dual objective that stops rising for 10 full steps (cycling by
// rounding) raises the pivot tolerance and refactorizes the working set. Soft rows carry
// their slack as a coordinate of their own normal, so they cost no variable.
// Per iteration O((n + m) n) for the violation scan (each row over its nonzero span). A
// solve with changed H and A costs the Cholesky and R^-1 (n^3 / 3) and the normals
// (m n^2 / 2); solve_changed_vectors() (same H and A, changed f and bounds) keeps both and
// the factors of the working set: O((n + m) n).
// H only positive semidefinite: proximal iterations on H + eps I with f - eps x_k.
// kOptimal only for an answer that meets every hard bound and row within its tolerance in
// the problem's own units and has a finite objective (verify(): O(1) where the rounding of
// the least-distance form is below every tolerance; otherwise the rows it may hide are
// checked, held bounds set exactly and held rows refined; kInaccurate when that fails).
// The settings are checked first (QpSettings::check(), kInvalidSettings).
// kMaxSoftRows bounds how many rows of a problem may be soft (each soft row in the working
// set adds one to its capacity, its slack coordinate a dimension of its own).
// Layout: this class validates, warm starts and sequences a solve; the storage is
// detail/dual_active_set_workspace.hpp, the pieces detail/least_distance_form.hpp (R, R^-1,
// normals), detail/working_set_factors.hpp (LDL' of M_W M_W'), detail/dual_iteration.hpp,
// detail/proximal_path.hpp and detail/answer_check.hpp; the values qp_result.hpp.
template <int kMaxVariables, int kMaxRows, int kMaxSoftRows = 0>
class DualActiveSetSolver {
 public:
  static_assert(kMaxSoftRows >= 0 && kMaxSoftRows <= kMaxRows, "soft rows are some of the general rows");
  using Problem = QpProblem<kMaxVariables, kMaxRows>;
  using VariableVector = typename Problem::VariableVector;
  using RowVector = typename Problem::RowVector;
  using Result = QpResult<kMaxVariables, kMaxRows>;
  static constexpr int kMaxConstraints = kMaxVariables + kMaxRows;
  static constexpr int kMaxWorkingSet = kMaxVariables + kMaxSoftRows;

  // H and A (or the sizes) may have changed: factorizes again and warm starts from the
  // previous working set, matched by variable index and row id.
  [[nodiscard]] QpStatus solve(const Problem& problem, const QpSettings& settings) noexcept {
    reset_counters();
    if (settings.check() != QpSettingsCheck::kOk) {
      ws_.factored = false;  // H and A may have changed: the next solve_changed_vectors() factorizes
      return fail(QpStatus::kInvalidSettings, problem);
    }
    ws_.pivot_tolerance = settings.pivot_tolerance;
    if (!valid(problem)) {
      ws_.factored = false;
      return fail(QpStatus::kInvalidInput, problem);
    }
    save_working_set();
    ws_.factored = false;
    ws_.n = problem.variables();
    ws_.m = problem.rows();
    ws_.proximal = false;
    // A zero on H's diagonal (a variable without curvature of its own, such as a level's
    // velocities where only its rows' slacks are weighted) makes H singular: straight to the
    // proximal path, without a Cholesky that must fail.
    if (!(problem.H.diagonal().array() > 0.0).all() || !factorize(problem.H, 0.0)) {
      ws_.proximal = true;  // positive semidefinite (or indefinite: then the proximal solve fails)
      ws_.proximal_scale = detail::proximal_scale(problem);
      ws_.proximal_eps = settings.proximal_weight * ws_.proximal_scale;
      if (!factorize(problem.H, ws_.proximal_eps)) return fail(QpStatus::kNumericalFailure, problem);
    }
    detail::compute_normals(ws_, problem);
    ws_.factored = true;
    restore_working_set(problem);
    return run(problem, settings);
  }

  // Only f, lb, ub, lA and uA changed since the last solve (same H, A, sizes and row ids):
  // keeps the factorizations and the working set's factors. H and A are not checked (the
  // factors of the last solve() stand for them); f and the bounds are checked. A is read
  // only where the answer is checked in the problem's units (see verify()): it must be
  // the A of the last solve(), as the factors are.
  [[nodiscard]] QpStatus solve_changed_vectors(const Problem& problem, const QpSettings& settings) noexcept {
    if (!ws_.factored || problem.variables() != ws_.n || problem.rows() != ws_.m) return solve(problem, settings);
    reset_counters();
    if (settings.check() != QpSettingsCheck::kOk) return fail(QpStatus::kInvalidSettings, problem);
    ws_.pivot_tolerance = settings.pivot_tolerance;
    if (!valid_sizes_and_vectors(problem)) return fail(QpStatus::kInvalidInput, problem);
    // A working-set row whose active bound became infinite or changed side leaves.
    for (int k = ws_.active_count - 1; k >= 0; --k) {
      const int c = ws_.active[k];
      const Side wanted = side_for(c, problem, ws_.side[c]);
      if (wanted != ws_.side[c]) remove_active(k);
    }
    activate_equalities(problem);  // rows whose bounds became equal
    return run(problem, settings);
  }

  // Empty the working set but keep the factorizations of H and A: the next
  // solve_changed_vectors() starts from no active row (a cold start on unchanged matrices).
  void clear_working_set() noexcept {
    ws_.active_count = 0;
    ws_.saved_count = 0;
    ws_.forward_count = 0;
    ws_.dependent_entry = false;
    ws_.side.fill(Side::kInactive);
  }

  // Forget the working set and the factorizations: the next solve starts cold.
  void reset() noexcept {
    ws_.active_count = 0;
    ws_.saved_count = 0;
    ws_.factored = false;
    ws_.dependent_entry = false;
    ws_.side.fill(Side::kInactive);
  }

  [[nodiscard]] QpStatus status() const noexcept { return result_.status; }
  // n entries (the problem's f.size()) after every solve: the solution after kOptimal, the
  // last iterate after kInfeasible, kIterationLimit or kInaccurate (not a command), zero
  // when the solve stopped before iterating (invalid input or settings, a failed
  // factorization).
  [[nodiscard]] const VariableVector& x() const noexcept { return result_.x; }
  // 0.5 x'Hx + f'x of the problem as given (without any proximal term).
  [[nodiscard]] double objective() const noexcept { return result_.objective; }
  // Passes of the dual iteration in the last solve, summed over proximal iterations (the
  // unit of QpSettings::max_iterations; result() has the working-set changes).
  [[nodiscard]] int iterations() const noexcept { return result_.iterations; }
  // The last solve's other counts of its work (qp_result.hpp).
  [[nodiscard]] int working_set_changes() const noexcept { return result_.working_set_changes; }
  [[nodiscard]] int factorizations() const noexcept { return result_.factorizations; }
  [[nodiscard]] int proximal_iterations() const noexcept { return result_.proximal_iterations; }
  // Multipliers with H x + f + A' y + z = 0: z_j > 0 where x_j is held at its upper bound,
  // < 0 at its lower bound, 0 where it is free; y likewise for the rows.
  [[nodiscard]] const VariableVector& bound_multipliers() const noexcept { return result_.bound_multipliers; }
  [[nodiscard]] const RowVector& row_multipliers() const noexcept { return result_.row_multipliers; }
  [[nodiscard]] int working_set_size() const noexcept { return ws_.active_count; }
  // All of the last solve's values, with its counters (qp_result.hpp).
  [[nodiscard]] const Result& result() const noexcept { return result_; }

 private:
  using Workspace = detail::DualActiveSetWorkspace<kMaxVariables, kMaxRows, kMaxSoftRows>;
  using Side = detail::Side;
  using SavedEntry = detail::SavedEntry;

  // ---- set-up ------------------------------------------------------------------------------

  void reset_counters() noexcept {
    result_.iterations = 0;
    result_.working_set_changes = 0;
    result_.factorizations = 0;
    result_.proximal_iterations = 0;
  }

  // H + eps I = R'R and R^-1 (detail/least_distance_form.hpp), counted.
  bool factorize(const typename Problem::HessianMatrix& h, double eps) noexcept {
    return detail::factorize_counted(ws_, result_, h, eps);
  }

  // Removes working-set entry k (detail/working_set_factors.hpp), counted.
  void remove_active(int k) noexcept {
    ++result_.working_set_changes;
    detail::remove_active(ws_, k);
  }

  // A solve that ends before the iteration: x and the multipliers zero with the problem's
  // sizes (its n = f.size() and m = lA.size(), whatever else is wrong with it).
  QpStatus fail(QpStatus s, const Problem& p) noexcept {
    result_.status = s;
    result_.objective = 0.0;
    result_.x.setZero(p.variables());
    result_.bound_multipliers.setZero(p.variables());
    result_.row_multipliers.setZero(p.rows());
    return s;
  }

  static bool valid(const Problem& p) noexcept {
    return valid_sizes_and_vectors(p) && all_finite(p.H) &&
           (p.rows() == 0 || (all_finite(p.A) && (p.soft_weight.array() >= 0.0 && p.soft_weight.array() < kInfinity).all() &&
                              (p.soft_weight.array() > 0.0).count() <= kMaxSoftRows));
  }
  static bool valid_sizes_and_vectors(const Problem& p) noexcept {
    const int n = p.variables();
    const int m = p.rows();
    if (n < 1 || n > kMaxVariables || m < 0 || m > kMaxRows || p.H.rows() != n || p.H.cols() != n ||
        p.lb.size() != n || p.ub.size() != n || p.A.rows() != m || (m > 0 && p.A.cols() != n) || p.uA.size() != m ||
        p.soft_weight.size() != m)
      return false;
    return all_finite(p.f) && ordered(p.lb, p.ub) && (m == 0 || ordered(p.lA, p.uA));
  }
  // No NaN and no infinity: x * 0 is NaN exactly for those, and one NaN makes the sum NaN
  // (a vectorized sum, about four times faster than a test per entry).
  template <typename Matrix>
  static bool all_finite(const Matrix& m) noexcept {
    return (m.array() * 0.0).sum() == 0.0;
  }
  // lo <= hi (false for a NaN on either side), lo below +inf, hi above -inf.
  template <typename Vector>
  static bool ordered(const Vector& lo, const Vector& hi) noexcept {
    return (lo.array() <= hi.array() && lo.array() < kInfinity && hi.array() > -kInfinity).all();
  }

  // The side a row is held at, given its multiplier sign preference `current`.
  static Side side_for(int c, const Problem& p, Side current) noexcept {
    const int n = p.variables();
    const double lo = c < n ? p.lb[c] : p.lA[c - n];
    const double hi = c < n ? p.ub[c] : p.uA[c - n];
    if (lo == hi) return Side::kEquality;
    if (current == Side::kLower && lo != -kInfinity) return Side::kLower;
    if (current == Side::kUpper && hi != kInfinity) return Side::kUpper;
    return Side::kInactive;
  }

  // ---- warm start across changed H and A ------------------------------------------------------

  void save_working_set() noexcept {
    ws_.saved_count = 0;
    if (!ws_.factored) return;
    for (int k = 0; k < ws_.active_count; ++k) {
      const int c = ws_.active[k];
      SavedEntry& e = ws_.saved[ws_.saved_count++];
      e.is_bound = c < ws_.n;
      e.key = c < ws_.n ? static_cast<std::uint32_t>(c) : ws_.previous_row_id[c - ws_.n];
      e.side = ws_.side[c];
    }
  }

  void restore_working_set(const Problem& p) noexcept {
    ws_.side.fill(Side::kInactive);
    ws_.active_count = 0;
    ws_.dependent_entry = false;
    for (int i = 0; i < ws_.m; ++i) ws_.previous_row_id[i] = p.row_id[i];
    activate_equalities(p);
    for (int s = 0; s < ws_.saved_count; ++s) {
      const SavedEntry& e = ws_.saved[s];
      int c = -1;
      if (e.is_bound) {
        if (static_cast<int>(e.key) < ws_.n) c = static_cast<int>(e.key);
      } else {
        for (int i = 0; i < ws_.m; ++i)
          if (p.row_id[i] == e.key) {
            c = ws_.n + i;
            break;
          }
      }
      if (c < 0 || ws_.side[c] != Side::kInactive || ws_.norms[c] == 0.0) continue;
      const Side side = side_for(c, p, e.side);
      if (side == Side::kInactive || ws_.active_count == ws_.dimension) continue;
      if (!detail::append_active(ws_, c)) continue;  // dependent on the rows restored before it
      ws_.side[c] = side;
      ws_.lambda[ws_.active_count - 1] = 0.0;
    }
  }

  // Every equality row and fixed bound (lo == hi) not yet in the working set enters it, in
  // index order, with multiplier 0, before the iteration: each is held at every solution,
  // so the dual iteration would otherwise spend one pass (a lambda* solve and a scan of every
  // row) per equality to find it (DAQP activates its equalities the same way). An equality's
  // multiplier is free, so 0 keeps lambda dual feasible. Only a linearly independent set
  // enters so: where one equality depends on the others (a pivot below the tolerance, or
  // more of them than the working set holds: redundant or contradictory equalities), index
  // order could pick a badly conditioned basis among them, so none enters here and the
  // iteration takes them by violation as for any row (its null step certifies a
  // contradiction). O(e (r s + r^2 / 2)) for e equalities, r entries, spans s.
  void activate_equalities(const Problem& p) noexcept {
    const int before = ws_.active_count;
    for (int c = 0; c < ws_.n + ws_.m; ++c) {
      const bool fixed = c < ws_.n ? p.lb[c] == p.ub[c] : p.lA[c - ws_.n] == p.uA[c - ws_.n];
      if (!fixed || ws_.side[c] != Side::kInactive || ws_.norms[c] == 0.0) continue;
      if (ws_.active_count == ws_.dimension || !detail::append_active(ws_, c)) {
        while (ws_.active_count > before) ws_.side[ws_.active[--ws_.active_count]] = Side::kInactive;
        return;
      }
      ws_.side[c] = Side::kEquality;
      ws_.lambda[ws_.active_count - 1] = 0.0;
    }
  }

  // ---- the iteration ------------------------------------------------------------------------

  QpStatus run(const Problem& p, const QpSettings& settings) noexcept {
    if (!ws_.proximal) {
      detail::compute_row_bounds(ws_, p, p.f, settings);
      result_.status = detail::iterate(ws_, result_, settings, settings.max_iterations);
      detail::recover_primal(ws_, result_.x);
    } else {
      result_.status = detail::run_proximal(ws_, result_, p, settings);
    }
    if (result_.status == QpStatus::kOptimal && !result_.x.allFinite()) result_.status = QpStatus::kNumericalFailure;
    // x'Hx = |R x|^2 - eps |x|^2 = |u - v|^2 - eps |x|^2 from the factors (R'R = H + eps I,
    // eps = 0 without the proximal term): O(n), and H is not read again. The soft rows'
    // penalties sum_i 0.5 rho_i s_i^2 are their slack coordinates' share of |u|^2.
    const double proximal_term = ws_.proximal ? ws_.proximal_eps * result_.x.squaredNorm() : 0.0;
    result_.objective = 0.5 * (ws_.w.squaredNorm() - proximal_term + detail::slack_coordinates_squared(ws_)) + p.f.dot(result_.x);
    detail::recover_multipliers(ws_, result_);
    if (result_.status == QpStatus::kOptimal) result_.status = detail::verify(ws_, result_, p, settings);
    return result_.status;
  }

  // Sizes, factors, working set and iterates (detail/dual_active_set_workspace.hpp).
  Workspace ws_;

  // Results: status, x, objective, multipliers and the solve's counters.
  Result result_;
};

}  // namespace concerto::qp
