// A constant of any kind: a value fixed when the expression is built, with no Jacobian.
#pragma once

#include <Eigen/Core>

#include "concerto/expr/expression.hpp"

namespace concerto::expr {

template <class K>
struct Constant {
  static constexpr bool kIsExpression = true;
  using Operands = expr::Operands<>;
  using Kind = K;
  using Cols = NoColumns;
  typename K::Value value;

  template <class Context>
  [[nodiscard]] Result<Kind, Cols> eval(const Context&) const noexcept {
    return {value, {}};
  }
};

[[nodiscard]] inline Constant<Scalar> constant(double v) noexcept { return {v}; }
template <int kN>
[[nodiscard]] Constant<Vector<kN>> constant(const Eigen::Matrix<double, kN, 1>& v) noexcept {
  return {v};
}
// A constant rotation matrix (orthonormal, determinant +1; not checked here).
[[nodiscard]] inline Constant<Rotation> constant_rotation(const Eigen::Matrix3d& r) noexcept { return {r}; }
[[nodiscard]] inline Constant<FrameKind> constant(const Frame& f) noexcept { return {f}; }

// Lifts plain numbers and Eigen vectors into expressions, so `2.0 * e` and `e + v` work.
template <class T>
[[nodiscard]] constexpr decltype(auto) as_expression(T&& t) noexcept {
  if constexpr (Expression<T>) {
    return std::forward<T>(t);
  } else if constexpr (std::is_arithmetic_v<std::remove_cvref_t<T>>) {
    return Constant<Scalar>{static_cast<double>(t)};
  } else {
    return constant(t);
  }
}
template <class T>
using ExpressionType = std::remove_cvref_t<decltype(as_expression(std::declval<T>()))>;

}  // namespace concerto::expr
