// What an expression node is (a Kind, a column set, an allocation-free eval) and the
// chain rule that moves a child's Jacobian into its parent's columns.
#pragma once

#include <concepts>
#include <type_traits>

#include <Eigen/Core>

#include "concerto/expr/columns.hpp"
#include "concerto/expr/kinds.hpp"
#include "concerto/expr/result.hpp"

namespace concerto::expr {

// A node has a Kind (its value type), a column set Cols, its Operands (the child nodes it
// evaluates, Operands<> for a leaf), and
//   template <class Context> Result<Kind, Cols> eval(const Context&) const noexcept;
// evaluating value and Jacobian in one forward pass, on the stack.
// What a node, a constraint, a monitor or a skill evaluates, declared once as a member
// `using Operands = expr::Operands<...>;` so that compile-time checks can walk the tree from
// a skill down to its leaves (e.g. the input slots it reads, expr/inputs_read.hpp).
template <class... T>
struct Operands {};

template <class E>
concept Expression = requires {
  typename std::remove_cvref_t<E>::Kind;
  typename std::remove_cvref_t<E>::Cols;
  requires std::remove_cvref_t<E>::kIsExpression;
};

template <class E>
using KindOf = typename std::remove_cvref_t<E>::Kind;
template <class E>
using ColsOf = typename std::remove_cvref_t<E>::Cols;
template <class E>
using ResultOf = Result<KindOf<E>, ColsOf<E>>;

template <class E, class K>
concept ExpressionOf = Expression<E> && std::same_as<KindOf<E>, K>;

// Rows [kStart, kStart + kCount) of a Jacobian, as a writable block when the Jacobian
// has columns; a Jacobian without columns (a constant's) has a null data pointer, and a
// block at a row offset from it would be undefined behaviour, so it yields an empty matrix.
template <int kStart, int kCount, class J>
[[nodiscard]] inline auto row_block(J&& jacobian) noexcept {
  if constexpr (std::remove_cvref_t<J>::ColsAtCompileTime == 0) {
    return Eigen::Matrix<double, kCount, 0>();
  } else {
    return jacobian.template middleRows<kCount>(kStart);
  }
}

// Chain rule: dst (rows x U) += m * src, where src has the columns of A, a subset of U,
// and m is a scalar or a matrix mapping the child's derivative rows to dst's.
template <class U, class A, class Dst, class M, class Src>
inline void accumulate(Dst&& dst, const M& m, const Src& src) noexcept {
  if constexpr (A::kSize == 0) {
    return;
  } else if constexpr (std::is_same_v<U, A>) {
    if constexpr (std::is_arithmetic_v<M>) {
      dst += m * src;
    } else {
      dst.noalias() += m * src;
    }
  } else {
    for_each_block<A>([&](auto id, auto size) {
      constexpr int kSize = decltype(size)::value;
      constexpr int kDst = U::offset_of(decltype(id)::value);
      constexpr int kSrc = A::offset_of(decltype(id)::value);
      if constexpr (std::is_arithmetic_v<M>) {
        dst.template middleCols<kSize>(kDst) += m * src.template middleCols<kSize>(kSrc);
      } else {
        dst.template middleCols<kSize>(kDst).noalias() += m * src.template middleCols<kSize>(kSrc);
      }
    });
  }
}

// dst = src spread into the columns U (dst's other columns zero).
template <class U, class A, class Dst, class Src>
inline void spread(Dst&& dst, const Src& src) noexcept {
  if constexpr (std::is_same_v<U, A>) {
    dst = src;
  } else {
    dst.setZero();
    accumulate<U, A>(dst, 1.0, src);
  }
}

}  // namespace concerto::expr
