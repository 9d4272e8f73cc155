// Strict priorities: solves a HierarchicalProblem level by level with the dual active-set
// solver, each level's achievement frozen into hard rows for the levels below it.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

#include <Eigen/Core>

#include "concerto/qp/dual_active_set_solver.hpp"
#include "concerto/qp/hierarchical_problem.hpp"
#include "concerto/qp/qp_settings.hpp"
#include "concerto/qp/qp_status.hpp"

namespace concerto::qp {

// The work one priority level took in a solve.
struct LevelReport {
  bool solved_without_qp = false;  // its rows already held at the levels above's point
  int iterations = 0;              // the level solve's counters (qp_result.hpp), 0 without one
  int working_set_changes = 0;
  int factorizations = 0;
  int proximal_iterations = 0;
};

// Method. Level l is one QP in x: its equality rows (lo_i = hi_i = r_i) folded into the
// objective, H += 2 w_i J_i'J_i, f -= 2 w_i r_i J_i (exactly w_i (J_i x - r_i)^2, no row),
// its inequality rows soft (DualActiveSetSolver's soft rows, weight rho_i = 2 w_i: the slack
// of each row is a coordinate of its own in the least-distance space, never a variable):
//   minimize sum_i w_i dist(J_i x, [lo_i, hi_i])^2 (+ regularization |x|^2 at the last level)
//   subject to level 0 and every row of a level above held to what that level achieved:
//   J_j x in [min(lo_j, v_j), max(hi_j, v_j)] widened by the primal tolerance, v_j = J_j x
//   at that level's optimum.
// The interval is exact, not a relaxation: a level's weighted objective is strictly convex
// in the values J x of its rows, so every optimizer of the level gives the same values,
// and a row held within them can neither lose its own achievement nor let another row of
// its level lose one. So a level is never traded for a lower one beyond that tolerance.
// Folding the equalities matters for robustness, not only speed: as soft rows beside a
// small regularization their slack coordinates are tiny, so with active bounds they are
// nearly dependent and rounding could fake a certificate of infeasibility.
// Cost per level: none where every row of the level already holds at the point the levels
// above reached (0 clipped to the bounds before the first; holds_at(), O((m + t) n)): that
// point minimizes it, as the collision rows of arms apart are most cycles. Otherwise one QP
// with n variables and m + t rows (t task rows in all, the level's inequalities soft, its
// equalities none: t_l^eq n^2 flops to fold), warm started from the same level's working
// set of the previous solve (rows keyed by identity, so a cycle whose data moved starts
// where the last one ended); the levels above the last have curvature in x only from their
// equalities and take the proximal iterations of the solver where that leaves H singular;
// the last one is strictly convex. Storage: one solver per level. Measured against the
// former formulation with one slack variable per row and cold levels: bench/hierarchy_bench.
template <int kMaxVariables, int kMaxHardRows, int kMaxTaskRows, int kMaxLevels>
class HierarchicalSolver {
 public:
  static_assert(kMaxLevels > 0, "at least one priority level");
  using Problem = HierarchicalProblem<kMaxVariables, kMaxHardRows, kMaxTaskRows>;
  using LevelQp = QpProblem<kMaxVariables, kMaxHardRows + kMaxTaskRows>;
  using VariableVector = typename Problem::HardRows::VariableVector;

  [[nodiscard]] QpStatus solve(const Problem& problem, const QpSettings& settings) noexcept {
    const int n = problem.variables();
    const int t = problem.task_rows();
    const int levels = problem.level_count();
    iterations_ = 0;
    levels_solved_ = 0;
    most_level_iterations_ = 0;
    // Before any level: x zero with the problem's n, whatever fails below.
    x_.setZero(n);
    achieved_.fill(0.0);
    reports_.fill(LevelReport{});
    // Each level's solver checks the settings too; checked here first because the freezing
    // below reads primal_tolerance itself.
    if (settings.check() != QpSettingsCheck::kOk) return status_ = QpStatus::kInvalidSettings;
    if (levels < 1 || levels > kMaxLevels || problem.J.rows() != t || problem.J.cols() != n ||
        problem.hi.size() != t || problem.weight.size() != t || !(problem.regularization >= 0.0) ||
        !((problem.J.array() * 0.0).sum() == 0.0))  // every entry finite: x * 0 is NaN for inf and NaN only
      return status_ = QpStatus::kInvalidInput;
    for (int i = 0; i < t; ++i) {
      const int l = problem.level[static_cast<std::size_t>(i)];
      if (l < 1 || !(problem.weight[i] > 0.0) || !std::isfinite(problem.weight[i]) || std::isnan(problem.lo[i]) ||
          std::isnan(problem.hi[i]) || problem.lo[i] > problem.hi[i])
        return status_ = QpStatus::kInvalidInput;
      frozen_lo_[static_cast<std::size_t>(i)] = problem.lo[i];
      frozen_hi_[static_cast<std::size_t>(i)] = problem.hi[i];
    }
    for (int l = 1; l <= levels; ++l) {
      int level_rows = 0;
      for (int i = 0; i < t; ++i) level_rows += problem.level[static_cast<std::size_t>(i)] == l ? 1 : 0;
      if (level_rows == 0) continue;
      LevelReport& report = reports_[static_cast<std::size_t>(l - 1)];
      report = LevelReport{};
      // Where every row of the level already holds at the point the levels above reached
      // (before the first level: 0 clipped to the bounds), that point is one of its optima:
      // the level's objective is a sum of squared distances, zero there. No QP to solve; its
      // solver keeps its working set for the next cycle that needs it.
      const bool last = l == levels;
      if (levels_solved_ == 0) x_ = x_.cwiseMax(problem.hard.lb).cwiseMin(problem.hard.ub);
      if (!(last && problem.regularization > 0.0) && holds_at(problem, l, x_, settings)) {
        report.solved_without_qp = true;
      } else {
        build_level(problem, l, last);
        LevelSolver& solver = solvers_[static_cast<std::size_t>(l - 1)];
        status_ = solver.solve(level_qp_, settings);
        const auto& r = solver.result();
        report.iterations = r.iterations;
        report.working_set_changes = r.working_set_changes;
        report.factorizations = r.factorizations;
        report.proximal_iterations = r.proximal_iterations;
        iterations_ += solver.iterations();
        most_level_iterations_ = std::max(most_level_iterations_, solver.iterations());
        if (status_ != QpStatus::kOptimal) {
          solver.reset();  // the next solve of this level starts cold
          if (levels_solved_ == 0) x_.setZero(n);
          return status_;
        }
        // The level's solution within the hard bounds exactly (the solver holds them to its
        // tolerance): the point the frozen rows below are measured at then satisfies the
        // bounds too, so the levels below always have it as a feasible point.
        x_ = solver.x().cwiseMax(problem.hard.lb).cwiseMin(problem.hard.ub);
      }
      // Freeze what this level achieved, for the levels below it.
      double achieved = 0.0;
      for (int i = 0; i < t; ++i) {
        if (problem.level[static_cast<std::size_t>(i)] != l) continue;
        const double v = problem.J.row(i).dot(x_);
        const double slack = settings.primal_tolerance * std::max(1.0, std::abs(v));
        frozen_lo_[static_cast<std::size_t>(i)] = std::min(problem.lo[i], v) - slack;
        frozen_hi_[static_cast<std::size_t>(i)] = std::max(problem.hi[i], v) + slack;
        const double violation = std::max({problem.lo[i] - v, v - problem.hi[i], 0.0});
        achieved += problem.weight[i] * violation * violation;
      }
      achieved_[static_cast<std::size_t>(l - 1)] = achieved;
      levels_solved_ = l;
    }
    return status_;
  }

  // Forgets every level's working set and factorizations: the next solve starts cold.
  void reset() noexcept {
    for (LevelSolver& s : solvers_) s.reset();
  }

  [[nodiscard]] QpStatus status() const noexcept { return status_; }
  // n entries: the solution after kOptimal; zero after invalid input or settings; after a
  // level fails, the solution of the last level solved (zero when none was), not a command.
  [[nodiscard]] const VariableVector& x() const noexcept { return x_; }
  // sum_i w_i dist(J_i x, [lo_i, hi_i])^2 over the rows of level l (1-based) at the end.
  [[nodiscard]] double achieved(int level) const noexcept { return achieved_[static_cast<std::size_t>(level - 1)]; }
  [[nodiscard]] int iterations() const noexcept { return iterations_; }
  [[nodiscard]] int levels_solved() const noexcept { return levels_solved_; }
  // The counts of level_report() summed over the levels of the last solve.
  [[nodiscard]] int working_set_changes() const noexcept { return sum_of(&LevelReport::working_set_changes); }
  [[nodiscard]] int factorizations() const noexcept { return sum_of(&LevelReport::factorizations); }
  [[nodiscard]] int proximal_iterations() const noexcept { return sum_of(&LevelReport::proximal_iterations); }
  // The most iterations one level took in the last solve (QpSettings::max_iterations caps
  // each level's).
  [[nodiscard]] int most_level_iterations() const noexcept { return most_level_iterations_; }
  // What level l (1-based) of the last solve took: its solve's counters, or none when its
  // rows already held at the point the levels above reached (solved_without_qp).
  [[nodiscard]] const LevelReport& level_report(int level) const noexcept { return reports_[static_cast<std::size_t>(level - 1)]; }
  // The QP of level l (1-based) as the last solve() built it: the hard rows, the rows of
  // the levels above held to what they achieved, level l's inequality rows soft (weight
  // 2 w_i) and its equalities folded into H and f. For diagnostics (a dump of one cycle);
  // valid for l <= levels_solved() + 1 of the last solve of `problem`.
  void level_problem(const Problem& problem, int l, LevelQp& out) const noexcept {
    build_level_into(problem, l, l == problem.level_count(), out);
  }

 private:
  // The QP of level l: the hard rows, the rows of the levels above at their frozen
  // intervals, and the rows of level l, soft with rho_i = 2 w_i. Row ids: a hard row its
  // index, a task row kTaskRowId + its row_id (its index unless the writer gave it an identity).
  void build_level(const Problem& p, int l, bool last) noexcept { build_level_into(p, l, last, level_qp_); }
  void build_level_into(const Problem& p, int l, bool last, LevelQp& out) const noexcept {
    const int n = p.variables();
    const int m = p.hard.rows();
    const int t = p.task_rows();
    int rows = m;
    for (int i = 0; i < t; ++i) {
      const int level = p.level[static_cast<std::size_t>(i)];
      rows += level < l || (level == l && !folded(p, i)) ? 1 : 0;
    }
    // Every entry of A, lA, uA and of the task rows' ids is written below: only H, f and the
    // soft weights start at zero (QpProblem::resize() would also zero A, rows x n entries).
    out.H.setZero(n, n);
    out.H.diagonal().setConstant(last ? 2.0 * p.regularization : 0.0);
    out.f.setZero(n);
    out.lb = p.hard.lb;
    out.ub = p.hard.ub;
    out.A.resize(rows, n);
    out.lA.resize(rows);
    out.uA.resize(rows);
    out.soft_weight.setZero(rows);
    if (m > 0) {
      out.A.topRows(m) = p.hard.A;
      out.lA.head(m) = p.hard.lA;
      out.uA.head(m) = p.hard.uA;
    }
    for (int i = 0; i < m; ++i) out.row_id[static_cast<std::size_t>(i)] = static_cast<std::uint32_t>(i);
    int row = m;
    for (int i = 0; i < t; ++i) {
      const int level = p.level[static_cast<std::size_t>(i)];
      if (level > l) continue;
      if (level == l && folded(p, i)) {
        fold_into(p, i, out);
        continue;
      }
      out.A.row(row) = p.J.row(i);
      out.row_id[static_cast<std::size_t>(row)] = kTaskRowId + p.row_id[static_cast<std::size_t>(i)];
      if (level < l) {
        out.lA[row] = frozen_lo_[static_cast<std::size_t>(i)];
        out.uA[row] = frozen_hi_[static_cast<std::size_t>(i)];
      } else {
        out.lA[row] = p.lo[i];
        out.uA[row] = p.hi[i];
        out.soft_weight[row] = 2.0 * p.weight[i];
      }
      ++row;
    }
    // fold_into() wrote the lower triangle: H is symmetric.
    for (int j = 0; j < n; ++j)
      for (int k = j + 1; k < n; ++k) out.H(j, k) = out.H(k, j);
  }

  // w (J_i x - r_i)^2 = x' (w J_i'J_i) x - 2 w r_i J_i x + const: into H's lower triangle
  // (contiguous columns) and f, over the run of J_i's nonzeros (a task of one robot touches
  // its joints only: 7^2 / 2 products of the 16^2 of the full outer product).
  static void fold_into(const Problem& p, int i, LevelQp& out) noexcept {
    const int n = p.variables();
    const double* row = p.J.data() + static_cast<std::ptrdiff_t>(i) * p.J.outerStride();
    int begin = 0;
    int end = n;
    while (begin < end && row[begin] == 0.0) ++begin;
    while (end > begin && row[end - 1] == 0.0) --end;
    const double scale = 2.0 * p.weight[i];
    const double linear = scale * p.lo[i];
    for (int j = begin; j < end; ++j) {
      const double scaled = scale * row[j];
      for (int k = j; k < end; ++k) out.H(k, j) += scaled * row[k];
      out.f[j] -= linear * row[j];
    }
  }

  [[nodiscard]] int sum_of(int LevelReport::*count) const noexcept {
    int sum = 0;
    for (const LevelReport& r : reports_) sum += r.*count;
    return sum;
  }

  // x satisfies the hard bounds and rows (each row to the primal tolerance, as a solve
  // holds it), the rows of the levels above l within their frozen intervals, and every row
  // of level l within [lo, hi] exactly (an equality only at x with J x = r exactly). Then
  // x minimizes level l (objective 0, multipliers 0: its KKT conditions hold exactly) and,
  // the achieved values being those of every minimizer of the level, freezing them at x
  // loses nothing. O((m + t) n).
  [[nodiscard]] bool holds_at(const Problem& p, int l, const VariableVector& x, const QpSettings& settings) const noexcept {
    const int m = p.hard.rows();
    if ((x.array() < p.hard.lb.array()).any() || (x.array() > p.hard.ub.array()).any()) return false;
    for (int i = 0; i < m; ++i) {
      const double v = p.hard.A.row(i).dot(x);
      const auto allowed = [&](double bound) { return settings.primal_tolerance * std::max(1.0, std::abs(bound)); };
      if (v < p.hard.lA[i] - allowed(p.hard.lA[i]) || v > p.hard.uA[i] + allowed(p.hard.uA[i])) return false;
    }
    for (int i = 0; i < p.task_rows(); ++i) {
      const int level = p.level[static_cast<std::size_t>(i)];
      if (level > l) continue;
      const double v = p.J.row(i).dot(x);
      const double lo = level < l ? frozen_lo_[static_cast<std::size_t>(i)] : p.lo[i];
      const double hi = level < l ? frozen_hi_[static_cast<std::size_t>(i)] : p.hi[i];
      if (!(v >= lo && v <= hi)) return false;
    }
    return true;
  }

  // An equality task row of the level being solved enters its objective through H and f
  // (no row); an inequality task row is a soft row.
  [[nodiscard]] static bool folded(const Problem& p, int i) noexcept { return p.lo[i] == p.hi[i]; }

  static constexpr std::uint32_t kTaskRowId = 1u << 24;  // above any hard row's index; task row ids stay below 2^31
  using LevelSolver = DualActiveSetSolver<kMaxVariables, kMaxHardRows + kMaxTaskRows, kMaxTaskRows>;

  std::array<LevelSolver, kMaxLevels> solvers_{};
  LevelQp level_qp_;
  std::array<double, kMaxTaskRows> frozen_lo_{};
  std::array<double, kMaxTaskRows> frozen_hi_{};
  std::array<double, kMaxLevels> achieved_{};
  std::array<LevelReport, kMaxLevels> reports_{};
  VariableVector x_;
  QpStatus status_ = QpStatus::kInvalidInput;
  int iterations_ = 0;
  int most_level_iterations_ = 0;
  int levels_solved_ = 0;
};

}  // namespace concerto::qp
