// The outcome of evaluating an expression once: its value and its Jacobian over the
// expression's own columns (the time column, when present, is the partial time derivative).
#pragma once

#include <Eigen/Core>

#include "concerto/expr/columns.hpp"
#include "concerto/expr/kinds.hpp"

namespace concerto::expr {

template <class Kind, class Cols>
struct Result {
  using KindType = Kind;
  using ColumnsType = Cols;
  // kRows x (columns of every block the expression reads, time last).
  using Jacobian = Eigen::Matrix<double, Kind::kRows, Cols::kSize>;
  using Rows = Eigen::Matrix<double, Kind::kRows, 1>;

  typename Kind::Value value;
  Jacobian jacobian;

  // Columns of one variable group (zero columns when the expression does not read it).
  template <class Group>
  [[nodiscard]] auto jacobian_of() const noexcept {
    constexpr int offset = Cols::offset_of(Group::id);
    if constexpr (offset < 0) {
      return Eigen::Matrix<double, Kind::kRows, Group::size>::Zero().eval();
    } else {
      return jacobian.template middleCols<Group::size>(offset).eval();
    }
  }
  // Partial derivative with respect to time, in the kind's derivative coordinates.
  [[nodiscard]] Rows time_derivative() const noexcept {
    if constexpr (Cols::has_time) {
      return jacobian.col(Cols::kSize - 1);
    } else {
      return Rows::Zero();
    }
  }
};

}  // namespace concerto::expr
