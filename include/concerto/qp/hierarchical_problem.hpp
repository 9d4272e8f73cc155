// The data of a prioritized least-squares problem: hard bounds and rows (level 0) and task
// rows on strict priority levels 1..k, each a weighted equality or inequality on J x.
#pragma once

#include <array>
#include <cstdint>

#include <Eigen/Core>

#include "concerto/qp/qp_problem.hpp"

namespace concerto::qp {

// Level 0: lb <= x <= ub and lA <= A x <= uA, never violated.
// Levels 1..k: task row i is lo_i <= J_i x <= hi_i on level level_i (an equality task
// when lo_i == hi_i, the target r_i), with weight w_i > 0. Level l minimizes the weighted
// squared violation sum w_i dist(J_i x, [lo_i, hi_i])^2 of its rows without changing what
// the levels above achieved; within a level the weights trade off. The last level adds
// regularization * |x|^2.
template <int kMaxVariables, int kMaxHardRows, int kMaxTaskRows>
struct HierarchicalProblem {
  static_assert(kMaxTaskRows > 0, "a prioritized problem has at least one task row");
  using HardRows = QpProblem<kMaxVariables, kMaxHardRows>;
  using TaskMatrix =
      Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor, kMaxTaskRows, kMaxVariables>;
  using TaskVector = Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, kMaxTaskRows, 1>;

  HardRows hard;  // its H and f are unused: the objective comes from the task rows
  TaskMatrix J;
  TaskVector lo;
  TaskVector hi;
  TaskVector weight;
  std::array<int, kMaxTaskRows> level{};  // 1..level_count()
  // Identity of each task row across cycles, for the warm start: a row keeps the working-set
  // share it had when its id is the same (resize() numbers them 0, 1, ...; a writer that
  // places a state's rows by identity gives them ids that change only with that state).
  std::array<std::uint32_t, kMaxTaskRows> row_id{};
  double regularization = 1e-6;           // on |x|^2 at the last level

  // n variables, m hard rows, t task rows, all on level 1 with weight 1 and unbounded.
  [[nodiscard]] bool resize(int n, int m, int t) noexcept {
    if (t < 1 || t > kMaxTaskRows || !hard.resize(n, m)) return false;
    J.setZero(t, n);
    lo.setConstant(t, -kInfinity);
    hi.setConstant(t, kInfinity);
    weight.setOnes(t);
    level.fill(1);
    for (int i = 0; i < t; ++i) row_id[static_cast<std::size_t>(i)] = static_cast<std::uint32_t>(i);
    return true;
  }
  // Keeps the first t task rows (1 <= t <= task_rows()): a writer that claimed fewer rows
  // than resize() made room for drops the unused tail. No allocation (fixed capacity).
  [[nodiscard]] bool shrink_task_rows(int t) noexcept {
    if (t < 1 || t > task_rows()) return false;
    J.conservativeResize(t, Eigen::NoChange);
    lo.conservativeResize(t);
    hi.conservativeResize(t);
    weight.conservativeResize(t);
    return true;
  }
  [[nodiscard]] int variables() const noexcept { return hard.variables(); }
  [[nodiscard]] int task_rows() const noexcept { return static_cast<int>(lo.size()); }
  [[nodiscard]] int level_count() const noexcept {
    int k = 0;
    for (int i = 0; i < task_rows(); ++i) k = level[static_cast<std::size_t>(i)] > k ? level[static_cast<std::size_t>(i)] : k;
    return k;
  }
};

}  // namespace concerto::qp
