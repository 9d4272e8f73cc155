// Vector expressions: dot and cross products, norms, normalization, one coordinate of a
// vector, and stacking scalars and vectors into a longer vector.
#pragma once

#include <cmath>

#include "concerto/expr/constant.hpp"
#include "concerto/expr/expression.hpp"
#include "concerto/core/so3.hpp"

namespace concerto::expr {

template <class A>
concept VectorExpression = Expression<A> && is_vector_kind<KindOf<A>>;
template <class A>
concept Vector3Expression = ExpressionOf<A, Vector3>;
template <class A>
concept ScalarExpression = ExpressionOf<A, Scalar>;

template <class A, class B>
struct Dot {
  static_assert(std::is_same_v<KindOf<A>, KindOf<B>> && is_vector_kind<KindOf<A>>,
                "concerto: dot takes two vectors of the same size");
  static constexpr bool kIsExpression = true;
  using Operands = expr::Operands<A, B>;
  using Kind = Scalar;
  using Cols = Union<ColsOf<A>, ColsOf<B>>;
  A a;
  B b;

  template <class Context>
  [[nodiscard]] Result<Kind, Cols> eval(const Context& ctx) const noexcept {
    const auto ra = a.eval(ctx);
    const auto rb = b.eval(ctx);
    Result<Kind, Cols> r;
    r.value = ra.value.dot(rb.value);
    r.jacobian.setZero();
    accumulate<Cols, ColsOf<A>>(r.jacobian, rb.value.transpose(), ra.jacobian);
    accumulate<Cols, ColsOf<B>>(r.jacobian, ra.value.transpose(), rb.jacobian);
    return r;
  }
};

template <class A, class B>
struct Cross {
  static_assert(std::is_same_v<KindOf<A>, Vector3> && std::is_same_v<KindOf<B>, Vector3>,
                "concerto: cross takes two 3-vectors");
  static constexpr bool kIsExpression = true;
  using Operands = expr::Operands<A, B>;
  using Kind = Vector3;
  using Cols = Union<ColsOf<A>, ColsOf<B>>;
  A a;
  B b;

  template <class Context>
  [[nodiscard]] Result<Kind, Cols> eval(const Context& ctx) const noexcept {
    const auto ra = a.eval(ctx);
    const auto rb = b.eval(ctx);
    Result<Kind, Cols> r;
    r.value = ra.value.cross(rb.value);
    r.jacobian.setZero();  // d(a x b) = -[b]x da + [a]x db
    accumulate<Cols, ColsOf<A>>(r.jacobian, (-so3::skew(rb.value)).eval(), ra.jacobian);
    accumulate<Cols, ColsOf<B>>(r.jacobian, so3::skew(ra.value), rb.jacobian);
    return r;
  }
};

// |a| (derivative undefined at a = 0, taken as 0 there) and |a|^2.
template <class A, bool kSquared>
struct Norm {
  static_assert(is_vector_kind<KindOf<A>>, "concerto: norm takes a vector");
  static constexpr bool kIsExpression = true;
  using Operands = expr::Operands<A>;
  using Kind = Scalar;
  using Cols = ColsOf<A>;
  A a;

  template <class Context>
  [[nodiscard]] Result<Kind, Cols> eval(const Context& ctx) const noexcept {
    const auto ra = a.eval(ctx);
    Result<Kind, Cols> r;
    if constexpr (kSquared) {
      r.value = ra.value.squaredNorm();
      r.jacobian.noalias() = 2.0 * ra.value.transpose() * ra.jacobian;
    } else {
      r.value = ra.value.norm();
      const double inv = r.value > 0.0 ? 1.0 / r.value : 0.0;
      r.jacobian.noalias() = inv * ra.value.transpose() * ra.jacobian;
    }
    return r;
  }
};

// a / |a|; derivative (I - u u') / |a|, undefined at a = 0.
template <class A>
struct Normalized {
  static_assert(is_vector_kind<KindOf<A>>, "concerto: normalized takes a vector");
  static constexpr bool kIsExpression = true;
  using Operands = expr::Operands<A>;
  using Kind = KindOf<A>;
  using Cols = ColsOf<A>;
  A a;

  template <class Context>
  [[nodiscard]] Result<Kind, Cols> eval(const Context& ctx) const noexcept {
    const auto ra = a.eval(ctx);
    constexpr int n = Kind::kRows;
    Result<Kind, Cols> r;
    const double norm = ra.value.norm();
    r.value = ra.value / norm;
    const Eigen::Matrix<double, n, n> m =
        (Eigen::Matrix<double, n, n>::Identity() - r.value * r.value.transpose()) / norm;
    r.jacobian.noalias() = m * ra.jacobian;
    return r;
  }
};

// Entry i of a vector (for a 3-vector: 0 = x, 1 = y, 2 = z).
template <class A>
struct Coordinate {
  static_assert(is_vector_kind<KindOf<A>>, "concerto: coordinate takes a vector");
  static constexpr bool kIsExpression = true;
  using Operands = expr::Operands<A>;
  using Kind = Scalar;
  using Cols = ColsOf<A>;
  A a;
  int index = 0;

  template <class Context>
  [[nodiscard]] Result<Kind, Cols> eval(const Context& ctx) const noexcept {
    const auto ra = a.eval(ctx);
    if constexpr (Cols::kSize == 0) {
      return {ra.value[index], {}};
    } else {
      return {ra.value[index], ra.jacobian.row(index)};
    }
  }
};

// [a; b] for scalars or vectors a and b.
template <class A, class B>
struct Stack {
  static_assert((is_scalar_kind<KindOf<A>> || is_vector_kind<KindOf<A>>) &&
                    (is_scalar_kind<KindOf<B>> || is_vector_kind<KindOf<B>>),
                "concerto: stack takes scalars or vectors");
  static constexpr bool kIsExpression = true;
  using Operands = expr::Operands<A, B>;
  static constexpr int kTop = KindOf<A>::kRows;
  static constexpr int kBottom = KindOf<B>::kRows;
  using Kind = Vector<kTop + kBottom>;
  using Cols = Union<ColsOf<A>, ColsOf<B>>;
  A a;
  B b;

  template <class Context>
  [[nodiscard]] Result<Kind, Cols> eval(const Context& ctx) const noexcept {
    const auto ra = a.eval(ctx);
    const auto rb = b.eval(ctx);
    Result<Kind, Cols> r;
    r.value.template head<kTop>() = Eigen::Matrix<double, kTop, 1>(ra.value);
    r.value.template tail<kBottom>() = Eigen::Matrix<double, kBottom, 1>(rb.value);
    spread<Cols, ColsOf<A>>(row_block<0, kTop>(r.jacobian), ra.jacobian);
    spread<Cols, ColsOf<B>>(row_block<kTop, kBottom>(r.jacobian), rb.jacobian);
    return r;
  }
};

template <class A, class B>
  requires(Expression<A> || Expression<B>)
[[nodiscard]] auto dot(const A& a, const B& b) noexcept {
  return Dot<ExpressionType<A>, ExpressionType<B>>{as_expression(a), as_expression(b)};
}
template <class A, class B>
  requires(Expression<A> || Expression<B>)
[[nodiscard]] auto cross(const A& a, const B& b) noexcept {
  return Cross<ExpressionType<A>, ExpressionType<B>>{as_expression(a), as_expression(b)};
}
template <Expression A>
[[nodiscard]] auto norm(const A& a) noexcept {
  return Norm<A, false>{a};
}
template <Expression A>
[[nodiscard]] auto squared_norm(const A& a) noexcept {
  return Norm<A, true>{a};
}
template <Expression A>
[[nodiscard]] auto normalized(const A& a) noexcept {
  return Normalized<A>{a};
}
template <Expression A>
[[nodiscard]] auto coordinate(const A& a, int index) noexcept {
  return Coordinate<A>{a, index};
}
template <Expression A>
[[nodiscard]] auto x_of(const A& a) noexcept {
  return coordinate(a, 0);
}
template <Expression A>
[[nodiscard]] auto y_of(const A& a) noexcept {
  return coordinate(a, 1);
}
template <Expression A>
[[nodiscard]] auto z_of(const A& a) noexcept {
  return coordinate(a, 2);
}
template <class A, class B>
  requires(Expression<A> || Expression<B>)
[[nodiscard]] auto stack(const A& a, const B& b) noexcept {
  return Stack<ExpressionType<A>, ExpressionType<B>>{as_expression(a), as_expression(b)};
}
// The 3-vector (x, y, z) from three scalars.
template <class X, class Y, class Z>
[[nodiscard]] auto make_vector(const X& x, const Y& y, const Z& z) noexcept {
  return Stack<Stack<ExpressionType<X>, ExpressionType<Y>>, ExpressionType<Z>>{
      {as_expression(x), as_expression(y)}, as_expression(z)};
}

}  // namespace concerto::expr
