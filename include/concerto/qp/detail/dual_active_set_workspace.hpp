// The storage of DualActiveSetSolver: its sizes, matrix and vector types and every value one
// solve keeps (factors, normals, row bounds, working set, iterates), fixed by its capacity.
#pragma once

#include <array>
#include <cstdint>

#include <Eigen/Core>

#include "concerto/qp/qp_problem.hpp"

namespace concerto::qp::detail {

// The side a row of the working set is held at.
enum class Side : std::uint8_t { kInactive, kLower, kUpper, kEquality };

struct SavedEntry {  // a working-set entry kept across solves of changed H and A
  bool is_bound = false;
  std::uint32_t key = 0;  // variable index for a bound, row id for a row
  Side side = Side::kInactive;
};

// Plain data, no behaviour: the solver and the functions over it read and write the members.
template <int kMaxVariables, int kMaxRows, int kMaxSoftRows>
struct DualActiveSetWorkspace {
  using VariableVector = typename QpProblem<kMaxVariables, kMaxRows>::VariableVector;
  static constexpr int kMaxConstraints = kMaxVariables + kMaxRows;
  static constexpr int kMaxWorkingSet = kMaxVariables + kMaxSoftRows;

  using NormalMatrix =
      Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor, kMaxConstraints, kMaxVariables>;
  using SquareMatrix =
      Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor, kMaxVariables, kMaxVariables>;
  using ConstraintVector = Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, kMaxConstraints, 1>;
  // The working set's unit lower triangular L (row-major) and vectors over its entries, at
  // full capacity; only the leading |W| entries are used.
  // One entry more than a full working set: a dependent row entering it.
  static constexpr int kMaxEntries = kMaxWorkingSet + 1;
  using WorkingMatrix = Eigen::Matrix<double, kMaxEntries, kMaxEntries, Eigen::RowMajor>;
  using WorkingVector = Eigen::Matrix<double, kMaxEntries, 1>;

  static constexpr int kStallLimit = 10;              // full steps without progress before refactorizing
  static constexpr double kProgressTolerance = 1e-14;  // of 0.5 |u|^2, relative
  static constexpr double kRefinementPivot = 1e-6;     // refine lambda below this D of a unit row
  static constexpr double kMaxPivotTolerance = 1e-6;   // the cycling guard raises the pivot tolerance up to this
  static constexpr int kVerifyRefinements = 3;         // refine_primal() steps of verify()'s last tier
  static constexpr double kRoundingFloor = 1e-14;      // accepted violation per unit of |u| + |v|, about 45 eps
  static constexpr double kMinProximalWeight = 1e-10;  // the smallest eps, relative to the scale of H
  static constexpr double kStationarityFloor = 1e-12;  // proximal stop: residual per unit of the gradient, ~4500 eps

  // Problem sizes and mode.
  int n = 0;
  int m = 0;
  int dimension = 0;  // of the least-distance space: n plus one slack coordinate per soft row
  bool proximal = false;
  double proximal_eps = 0.0;    // eps of H + eps I in proximal mode
  double proximal_scale = 1.0;  // the scale of H eps is relative to
  bool factored = false;
  bool diagonal = false;  // H had no off-diagonal entry at the last factorization (R, R^-1 diagonal)
  double pivot_tolerance = 1e-12;  // settings.pivot_tolerance, raised by the cycling guard within a solve

  // Factorizations of H and the least-distance rows.
  SquareMatrix r;          // H (+ eps I) = R'R
  SquareMatrix r_inverse;
  std::array<int, kMaxVariables> r_row_end{};  // one past the last nonzero of each row of R
  std::array<int, kMaxVariables> r_inverse_row_end{};  // one past the last possible nonzero of each row of R^-1
  NormalMatrix normals;
  ConstraintVector norms;          // |m_i| before normalization
  ConstraintVector inverse_norms;  // 1 / |m_i|, 0 for a zero row
  std::array<double, kMaxConstraints> soft_share{};  // a soft row's own coordinate squared over |m_i|^2; 0 when hard
  std::array<int, kMaxConstraints> span_begin{};  // nonzero columns [begin, end) of each normal
  std::array<int, kMaxConstraints> span_end{};
  ConstraintVector lo;  // lA_i / |m_i| (lb_j for a bound), +-inf for a zero row
  ConstraintVector hi;
  double primal_tolerance = 1e-9;  // settings.primal_tolerance of the solve
  VariableVector v;
  double v_norm = 0.0;
  double floor = 0.0;                // rounding_floor() of the last scan
  double w_norm = 0.0;               // |w| of the last scan
  double lambda_sum = 0.0;           // sum_k |lambda_k| at recover_multipliers()
  bool strict = false;               // the scan ignores the floor (verify()'s last tier)
  bool beyond_smallest = false;      // scan<true>: a row outside the working set violated by more than tol min_i 1 / |m_i|
  double min_inverse_norm = 1.0;     // 1 / max_i |m_i|, at most 1 / |m_i| of every row (bounds included)

  // Working set: entries, their multipliers and the LDL' factors of M_W M_W'.
  std::array<int, kMaxEntries> active{};
  int active_count = 0;
  std::array<Side, kMaxConstraints> side{};
  Side entering_side = Side::kInactive;
  double entering_sign = 1.0;  // the direction the entering row's multiplier moves in
  bool dependent_entry = false;  // the last entry depends on the others (pivot below tolerance)
  WorkingMatrix l = WorkingMatrix::Zero();
  std::array<double, kMaxEntries> d{};
  std::array<double, kMaxEntries> lambda{};
  WorkingVector forward = WorkingVector::Zero();  // L^-1 (-b_W), valid for the first forward_count
  int forward_count = 0;
  WorkingVector lambda_star = WorkingVector::Zero();
  WorkingVector new_row = WorkingVector::Zero();
  double new_pivot = 0.0;  // the pivot D the row of new_row has, or would have
  WorkingVector direction = WorkingVector::Zero();
  WorkingVector work = WorkingVector::Zero();

  // Warm start across changed H and A.
  std::array<SavedEntry, kMaxWorkingSet> saved{};
  int saved_count = 0;
  std::array<std::uint32_t, (kMaxRows > 0 ? kMaxRows : 1)> previous_row_id{};

  // Iterates.
  VariableVector w;  // u - v
  VariableVector x_prox;
  VariableVector step;  // refine_primal()'s step in the least-distance space
};

}  // namespace concerto::qp::detail
