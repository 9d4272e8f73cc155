// Scalar functions of one or two scalar expressions (sin, cos, tan, atan2, sqrt, abs,
// tanh, exp, log, min, max, clamp) with their exact derivatives by the chain rule.
#pragma once

#include <cmath>

#include "concerto/expr/constant.hpp"
#include "concerto/expr/expression.hpp"

namespace concerto::expr {

// f(a) with f' given by Op::derivative(a, f(a)).
template <class Op, class A>
struct ScalarFunction {
  static_assert(is_scalar_kind<KindOf<A>>, "concerto: this function takes a scalar expression");
  static constexpr bool kIsExpression = true;
  using Operands = expr::Operands<A>;
  using Kind = Scalar;
  using Cols = ColsOf<A>;
  A a;

  template <class Context>
  [[nodiscard]] Result<Kind, Cols> eval(const Context& ctx) const noexcept {
    const auto ra = a.eval(ctx);
    Result<Kind, Cols> r;
    r.value = Op::value(ra.value);
    r.jacobian = Op::derivative(ra.value, r.value) * ra.jacobian;
    return r;
  }
};

namespace op {
struct Sin {
  static double value(double a) noexcept { return std::sin(a); }
  static double derivative(double a, double) noexcept { return std::cos(a); }
};
struct Cos {
  static double value(double a) noexcept { return std::cos(a); }
  static double derivative(double a, double) noexcept { return -std::sin(a); }
};
struct Tan {
  static double value(double a) noexcept { return std::tan(a); }
  static double derivative(double, double f) noexcept { return 1.0 + f * f; }
};
struct Sqrt {  // derivative infinite at 0
  static double value(double a) noexcept { return std::sqrt(a); }
  static double derivative(double, double f) noexcept { return 0.5 / f; }
};
struct Abs {  // derivative taken as 0 at the kink
  static double value(double a) noexcept { return std::abs(a); }
  static double derivative(double a, double) noexcept { return a > 0.0 ? 1.0 : (a < 0.0 ? -1.0 : 0.0); }
};
struct Tanh {
  static double value(double a) noexcept { return std::tanh(a); }
  static double derivative(double, double f) noexcept { return 1.0 - f * f; }
};
struct Exp {
  static double value(double a) noexcept { return std::exp(a); }
  static double derivative(double, double f) noexcept { return f; }
};
struct Log {
  static double value(double a) noexcept { return std::log(a); }
  static double derivative(double a, double) noexcept { return 1.0 / a; }
};
}  // namespace op

template <Expression A>
[[nodiscard]] auto sin(const A& a) noexcept {
  return ScalarFunction<op::Sin, A>{a};
}
template <Expression A>
[[nodiscard]] auto cos(const A& a) noexcept {
  return ScalarFunction<op::Cos, A>{a};
}
template <Expression A>
[[nodiscard]] auto tan(const A& a) noexcept {
  return ScalarFunction<op::Tan, A>{a};
}
template <Expression A>
[[nodiscard]] auto sqrt(const A& a) noexcept {
  return ScalarFunction<op::Sqrt, A>{a};
}
template <Expression A>
[[nodiscard]] auto abs(const A& a) noexcept {
  return ScalarFunction<op::Abs, A>{a};
}
template <Expression A>
[[nodiscard]] auto tanh(const A& a) noexcept {
  return ScalarFunction<op::Tanh, A>{a};
}
template <Expression A>
[[nodiscard]] auto exp(const A& a) noexcept {
  return ScalarFunction<op::Exp, A>{a};
}
template <Expression A>
[[nodiscard]] auto log(const A& a) noexcept {
  return ScalarFunction<op::Log, A>{a};
}

// atan2(y, x) in (-pi, pi]; derivative (x dy - y dx) / (x^2 + y^2), undefined at the origin.
template <class Y, class X>
struct Atan2 {
  static_assert(is_scalar_kind<KindOf<Y>> && is_scalar_kind<KindOf<X>>, "concerto: atan2 takes two scalars");
  static constexpr bool kIsExpression = true;
  using Operands = expr::Operands<Y, X>;
  using Kind = Scalar;
  using Cols = Union<ColsOf<Y>, ColsOf<X>>;
  Y y;
  X x;

  template <class Context>
  [[nodiscard]] Result<Kind, Cols> eval(const Context& ctx) const noexcept {
    const auto ry = y.eval(ctx);
    const auto rx = x.eval(ctx);
    Result<Kind, Cols> r;
    r.value = std::atan2(ry.value, rx.value);
    const double n = rx.value * rx.value + ry.value * ry.value;
    r.jacobian.setZero();
    accumulate<Cols, ColsOf<Y>>(r.jacobian, rx.value / n, ry.jacobian);
    accumulate<Cols, ColsOf<X>>(r.jacobian, -ry.value / n, rx.jacobian);
    return r;
  }
};
template <class Y, class X>
  requires(Expression<Y> || Expression<X>)
[[nodiscard]] auto atan2(const Y& y, const X& x) noexcept {
  return Atan2<ExpressionType<Y>, ExpressionType<X>>{as_expression(y), as_expression(x)};
}

// min or max of two scalars: value and derivative of the selected operand (the first
// one on a tie).
template <class A, class B, bool kMax>
struct Extremum {
  static_assert(is_scalar_kind<KindOf<A>> && is_scalar_kind<KindOf<B>>, "concerto: min and max take two scalars");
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
    const bool take_a = kMax ? ra.value >= rb.value : ra.value <= rb.value;
    if (take_a) {
      r.value = ra.value;
      spread<Cols, ColsOf<A>>(r.jacobian, ra.jacobian);
    } else {
      r.value = rb.value;
      spread<Cols, ColsOf<B>>(r.jacobian, rb.jacobian);
    }
    return r;
  }
};
template <class A, class B>
  requires(Expression<A> || Expression<B>)
[[nodiscard]] auto min(const A& a, const B& b) noexcept {
  return Extremum<ExpressionType<A>, ExpressionType<B>, false>{as_expression(a), as_expression(b)};
}
template <class A, class B>
  requires(Expression<A> || Expression<B>)
[[nodiscard]] auto max(const A& a, const B& b) noexcept {
  return Extremum<ExpressionType<A>, ExpressionType<B>, true>{as_expression(a), as_expression(b)};
}
// clamp(a, lo, hi) = min(max(a, lo), hi); lo <= hi is the caller's to keep.
template <Expression A, class L, class H>
[[nodiscard]] auto clamp(const A& a, const L& lo, const H& hi) noexcept {
  return min(max(a, lo), hi);
}

}  // namespace concerto::expr
