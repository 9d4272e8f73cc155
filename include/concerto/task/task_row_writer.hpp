// Where evaluated constraints go: consecutive task rows of a HierarchicalProblem, each with
// its level, weight and bounds, its Jacobian placed in the QP's columns by a ColumnLayout.
#pragma once

#include <cstdint>
#include <limits>

#include <Eigen/Core>

#include "concerto/expr/result.hpp"

namespace concerto::task {

// Problem is a qp::HierarchicalProblem resized to its rows for this cycle; Layout an
// expr::ColumnLayout. Real-time: no allocation.
template <class Problem, class Layout>
class TaskRowWriter {
 public:
  TaskRowWriter(Problem& problem, const Layout& layout) noexcept : problem_(problem), layout_(layout) {}

  // Claims the next kRows task rows on `level` (>= 1) with `weight` (the QP weight, > 0) and
  // clears their Jacobian; the first row, or -1 when the problem holds fewer rows (a
  // capacity error the caller reports; nothing is written).
  // A weight of 0 (a constraint faded out, e.g. by weight scaling) makes the rows free:
  // zero Jacobian, unbounded, so they change nothing; what a constraint then writes into
  // them is dropped.
  template <int kRows>
  [[nodiscard]] int claim(int level, double weight) noexcept {
    if (next_ + kRows > problem_.task_rows()) {
      overflow_ = true;
      return -1;
    }
    const int first = next_;
    next_ += kRows;
    free_first_ = first;
    free_end_ = weight > 0.0 ? first : next_;
    problem_.J.template middleRows<kRows>(first).setZero();
    for (int i = first; i < next_; ++i) {
      problem_.row_id[static_cast<std::size_t>(i)] = block_id_ + static_cast<std::uint32_t>(i - block_first_);
      problem_.level[static_cast<std::size_t>(i)] = level;
      problem_.weight[i] = weight > 0.0 ? weight : 1.0;
      problem_.lo[i] = -kUnbounded;
      problem_.hi[i] = kUnbounded;
    }
    return first;
  }

  // Adds sign * the result's Jacobian (time column excluded) into rows first.. of J.
  template <class Kind, class Cols>
  void add_jacobian(int first, const expr::Result<Kind, Cols>& r, double sign) noexcept {
    if (is_free(first)) return;
    auto rows = problem_.J.template middleRows<Kind::kRows>(first);
    if (sign == 1.0) {
      layout_.add_jacobian(r, rows);
    } else {
      expr::Result<Kind, Cols> scaled{r.value, sign * r.jacobian};
      layout_.add_jacobian(scaled, rows);
    }
  }
  void set_bounds(int row, double lo, double hi) noexcept {
    if (is_free(row)) return;
    problem_.lo[row] = lo;
    problem_.hi[row] = hi;
  }

  // Narrows the hard bounds of entry `index` of group G's columns (a skill's limit on its
  // own feature variable's rate) to [lower, upper] intersected with what they were.
  template <class G>
  void bound_variable(int index, double lower, double upper) noexcept {
    const int column = layout_.template offset<G>();
    if (column < 0) return;
    auto& lb = problem_.hard.lb[column + index];
    auto& ub = problem_.hard.ub[column + index];
    lb = lower > lb ? lower : lb;
    ub = upper < ub ? upper : ub;
  }

  // Rows claimed from here on are identified (problem.row_id, the solver's warm-start key)
  // as id_base, id_base + 1, ... whatever their position: a state machine gives each
  // region's active state a base that changes only when the state does, so the working-set
  // share of the other regions' rows survives a state change. Before the first call rows
  // are identified by their index. id_base + rows < 2^31.
  void begin_identity_block(std::uint32_t id_base) noexcept {
    block_first_ = next_;
    block_id_ = id_base;
  }

  [[nodiscard]] int rows_written() const noexcept { return next_; }
  [[nodiscard]] bool overflowed() const noexcept { return overflow_; }

 private:
  static constexpr double kUnbounded = std::numeric_limits<double>::infinity();
  [[nodiscard]] bool is_free(int row) const noexcept { return row >= free_first_ && row < free_end_; }

  Problem& problem_;
  const Layout& layout_;
  int next_ = 0;
  bool overflow_ = false;
  int block_first_ = 0;         // the first row of the current identity block
  std::uint32_t block_id_ = 0;  // its id
  int free_first_ = 0;  // the last claim's rows [free_first_, free_end_) are free (weight 0)
  int free_end_ = 0;
};

}  // namespace concerto::task
