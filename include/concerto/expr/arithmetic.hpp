// The arithmetic operators on expressions: + and - of scalars and same-size vectors,
// negation, scaling by a scalar, division by a scalar, and * as composition or
// application for rotations and frames. A pairing outside these rules does not compile
// and the message names the rule.
#pragma once

#include "concerto/expr/constant.hpp"
#include "concerto/expr/expression.hpp"
#include "concerto/expr/frame_ops.hpp"
#include "concerto/expr/rotation_ops.hpp"

namespace concerto::expr {

template <class...>
inline constexpr bool kAlwaysFalse = false;

template <class K>
inline constexpr bool is_linear_kind = is_scalar_kind<K> || is_vector_kind<K>;

// a + b or a - b (kSubtract) for two scalars or two vectors of one size.
template <class A, class B, bool kSubtract>
struct Sum {
  static constexpr bool kIsExpression = true;
  using Operands = expr::Operands<A, B>;
  using Kind = KindOf<A>;
  using Cols = Union<ColsOf<A>, ColsOf<B>>;
  A a;
  B b;

  template <class Context>
  [[nodiscard]] Result<Kind, Cols> eval(const Context& ctx) const noexcept {
    const auto ra = a.eval(ctx);
    const auto rb = b.eval(ctx);
    Result<Kind, Cols> r;
    if constexpr (kSubtract) {
      r.value = ra.value - rb.value;
    } else {
      r.value = ra.value + rb.value;
    }
    spread<Cols, ColsOf<A>>(r.jacobian, ra.jacobian);
    accumulate<Cols, ColsOf<B>>(r.jacobian, kSubtract ? -1.0 : 1.0, rb.jacobian);
    return r;
  }
};

template <class A>
struct Negate {
  static constexpr bool kIsExpression = true;
  using Operands = expr::Operands<A>;
  using Kind = KindOf<A>;
  using Cols = ColsOf<A>;
  A a;

  template <class Context>
  [[nodiscard]] Result<Kind, Cols> eval(const Context& ctx) const noexcept {
    const auto ra = a.eval(ctx);
    return {-ra.value, -ra.jacobian};
  }
};

// s * x for a scalar s and a scalar or vector x: d = x ds + s dx.
template <class S, class X>
struct Scale {
  static constexpr bool kIsExpression = true;
  using Operands = expr::Operands<S, X>;
  using Kind = KindOf<X>;
  using Cols = Union<ColsOf<S>, ColsOf<X>>;
  S s;
  X x;

  template <class Context>
  [[nodiscard]] Result<Kind, Cols> eval(const Context& ctx) const noexcept {
    const auto rs = s.eval(ctx);
    const auto rx = x.eval(ctx);
    Result<Kind, Cols> r;
    r.value = rs.value * rx.value;
    r.jacobian.setZero();
    accumulate<Cols, ColsOf<S>>(r.jacobian, rx.value, rs.jacobian);  // x (rows x 1) * ds (1 x cols)
    accumulate<Cols, ColsOf<X>>(r.jacobian, rs.value, rx.jacobian);
    return r;
  }
};

// x / s for a scalar or vector x and a scalar s: d = dx / s - x ds / s^2.
template <class X, class S>
struct Quotient {
  static constexpr bool kIsExpression = true;
  using Operands = expr::Operands<X, S>;
  using Kind = KindOf<X>;
  using Cols = Union<ColsOf<X>, ColsOf<S>>;
  X x;
  S s;

  template <class Context>
  [[nodiscard]] Result<Kind, Cols> eval(const Context& ctx) const noexcept {
    const auto rx = x.eval(ctx);
    const auto rs = s.eval(ctx);
    Result<Kind, Cols> r;
    const double inv = 1.0 / rs.value;
    r.value = rx.value * inv;
    r.jacobian.setZero();
    accumulate<Cols, ColsOf<X>>(r.jacobian, inv, rx.jacobian);
    if constexpr (is_scalar_kind<Kind>) {
      accumulate<Cols, ColsOf<S>>(r.jacobian, -r.value * inv, rs.jacobian);
    } else {
      accumulate<Cols, ColsOf<S>>(r.jacobian, (-r.value * inv).eval(), rs.jacobian);
    }
    return r;
  }
};

template <class A, class B>
  requires(Expression<A> || Expression<B>)
[[nodiscard]] auto operator+(const A& a, const B& b) noexcept {
  using EA = ExpressionType<A>;
  using EB = ExpressionType<B>;
  static_assert(std::is_same_v<KindOf<EA>, KindOf<EB>> && is_linear_kind<KindOf<EA>>,
                "concerto: operator+ adds two scalars or two vectors of one size; rotations and frames do not "
                "add (compose them with *)");
  return Sum<EA, EB, false>{as_expression(a), as_expression(b)};
}

template <class A, class B>
  requires(Expression<A> || Expression<B>)
[[nodiscard]] auto operator-(const A& a, const B& b) noexcept {
  using EA = ExpressionType<A>;
  using EB = ExpressionType<B>;
  static_assert(std::is_same_v<KindOf<EA>, KindOf<EB>> && is_linear_kind<KindOf<EA>>,
                "concerto: operator- subtracts two scalars or two vectors of one size; for rotations and frames "
                "use orientation_difference or pose_difference");
  return Sum<EA, EB, true>{as_expression(a), as_expression(b)};
}

template <Expression A>
[[nodiscard]] auto operator-(const A& a) noexcept {
  static_assert(is_linear_kind<KindOf<A>>, "concerto: unary - negates a scalar or a vector; invert rotations and "
                                           "frames with inverse()");
  return Negate<A>{a};
}

template <class A, class B>
  requires(Expression<A> || Expression<B>)
[[nodiscard]] auto operator*(const A& a, const B& b) noexcept {
  using EA = ExpressionType<A>;
  using EB = ExpressionType<B>;
  using KA = KindOf<EA>;
  using KB = KindOf<EB>;
  if constexpr (is_scalar_kind<KA> && is_linear_kind<KB>) {
    return Scale<EA, EB>{as_expression(a), as_expression(b)};
  } else if constexpr (is_vector_kind<KA> && is_scalar_kind<KB>) {
    return Scale<EB, EA>{as_expression(b), as_expression(a)};
  } else if constexpr (is_rotation_kind<KA> && is_rotation_kind<KB>) {
    return RotationCompose<EA, EB>{as_expression(a), as_expression(b)};
  } else if constexpr (is_rotation_kind<KA> && std::is_same_v<KB, Vector3>) {
    return RotationApply<EA, EB>{as_expression(a), as_expression(b)};
  } else if constexpr (is_frame_kind<KA> && is_frame_kind<KB>) {
    return FrameCompose<EA, EB>{as_expression(a), as_expression(b)};
  } else if constexpr (is_frame_kind<KA> && std::is_same_v<KB, Vector3>) {
    return FrameApply<EA, EB>{as_expression(a), as_expression(b)};
  } else {
    static_assert(kAlwaysFalse<A, B>,
                  "concerto: operator* takes a scalar and a scalar or vector, rotation * rotation, "
                  "rotation * 3-vector, frame * frame or frame * 3-vector point");
    return 0;
  }
}

template <class A, class B>
  requires(Expression<A> || Expression<B>)
[[nodiscard]] auto operator/(const A& a, const B& b) noexcept {
  using EA = ExpressionType<A>;
  using EB = ExpressionType<B>;
  static_assert(is_linear_kind<KindOf<EA>> && is_scalar_kind<KindOf<EB>>,
                "concerto: operator/ divides a scalar or a vector by a scalar");
  return Quotient<EA, EB>{as_expression(a), as_expression(b)};
}

}  // namespace concerto::expr
