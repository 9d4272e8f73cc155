// The data of one dense QP, in storage fixed at compile time:
//   minimize 0.5 x'Hx + f'x  subject to  lb <= x <= ub,  lA <= A x <= uA.
#pragma once

#include <array>
#include <cstdint>
#include <limits>

#include <Eigen/Core>

namespace concerto::qp {

inline constexpr double kInfinity = std::numeric_limits<double>::infinity();

// At most kMaxVariables variables and kMaxRows general rows; the actual sizes (set by
// resize) may change between solves without reallocation. A row with lA == uA is an
// equality; infinite bounds are allowed (-inf lower, +inf upper). H is symmetric positive
// definite (positive semidefinite is handled by the solver's proximal iterations).
// A row with soft_weight rho > 0 is soft: it may be violated, at the cost
// 0.5 rho dist(A_i x, [lA_i, uA_i])^2 added to the objective; rho = 0 (the default) is hard.
template <int kMaxVariables, int kMaxRows>
struct QpProblem {
  static_assert(kMaxVariables > 0, "a QP has at least one variable");
  static_assert(kMaxRows >= 0, "the row capacity is not negative");
  static constexpr int kVariableCapacity = kMaxVariables;
  static constexpr int kRowCapacity = kMaxRows;

  using HessianMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, kMaxVariables, kMaxVariables>;
  // Row-major: the solver reads A row by row.
  using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor, (kMaxRows > 0 ? kMaxRows : 1),
                                  kMaxVariables>;
  using VariableVector = Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, kMaxVariables, 1>;
  using RowVector = Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, (kMaxRows > 0 ? kMaxRows : 1), 1>;

  HessianMatrix H;
  VariableVector f;
  VariableVector lb;
  VariableVector ub;
  RowMatrix A;
  RowVector lA;
  RowVector uA;
  RowVector soft_weight;  // rho_i >= 0 of each row, 0 for a hard row
  // The caller's identity of each general row, so a warm start finds the rows of the
  // previous working set again after rows were added or dropped. Defaults to the index.
  std::array<std::uint32_t, (kMaxRows > 0 ? kMaxRows : 1)> row_id{};

  // Sets the sizes (n <= kMaxVariables, m <= kMaxRows; returns false otherwise) and the
  // data to H = 0, f = 0, free variables, rows unbounded and hard, row_id[i] = i. No
// allocation.
  [[nodiscard]] bool resize(int n, int m) noexcept {
    if (n < 1 || n > kMaxVariables || m < 0 || m > kMaxRows) return false;
    H.setZero(n, n);
    f.setZero(n);
    lb.setConstant(n, -kInfinity);
    ub.setConstant(n, kInfinity);
    A.setZero(m, n);
    lA.setConstant(m, -kInfinity);
    uA.setConstant(m, kInfinity);
    soft_weight.setZero(m);
    for (int i = 0; i < m; ++i) row_id[static_cast<std::size_t>(i)] = static_cast<std::uint32_t>(i);
    return true;
  }
  [[nodiscard]] int variables() const noexcept { return static_cast<int>(f.size()); }
  [[nodiscard]] int rows() const noexcept { return static_cast<int>(lA.size()); }
};

}  // namespace concerto::qp
