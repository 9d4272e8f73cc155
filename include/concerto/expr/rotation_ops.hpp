// Rotation expressions: rotations about x, y, z or any axis by an angle expression, the
// exponential map, composition, inverse, applying a rotation to a vector, its unit axes
// and the orientation difference log(Ra' Rb). Derivative rows are the angular velocity in
// base coordinates.
#pragma once

#include <cmath>

#include "concerto/expr/constant.hpp"
#include "concerto/expr/expression.hpp"
#include "concerto/expr/vector_ops.hpp"
#include "concerto/core/so3.hpp"

namespace concerto::expr {

template <class A>
concept RotationExpression = ExpressionOf<A, Rotation>;

// Rotation about base axis kAxis (0 = x, 1 = y, 2 = z) by a scalar angle (rad):
// w = e_axis * dangle.
template <class A, int kAxis>
struct PrincipalRotation {
  static_assert(is_scalar_kind<KindOf<A>>, "concerto: the angle of a rotation is a scalar");
  static constexpr bool kIsExpression = true;
  using Operands = expr::Operands<A>;
  using Kind = Rotation;
  using Cols = ColsOf<A>;
  A angle;

  template <class Context>
  [[nodiscard]] Result<Kind, Cols> eval(const Context& ctx) const noexcept {
    const auto ra = angle.eval(ctx);
    Result<Kind, Cols> r;
    r.value = so3::rotation_about(Eigen::Vector3d::Unit(kAxis), ra.value);
    r.jacobian.setZero();
    row_block<kAxis, 1>(r.jacobian) = ra.jacobian;
    return r;
  }
};

// exp([phi]x) of a rotation vector phi: w = J_l(phi) dphi.
template <class A>
struct ExpMap {
  static_assert(std::is_same_v<KindOf<A>, Vector3>, "concerto: the exponential map takes a 3-vector");
  static constexpr bool kIsExpression = true;
  using Operands = expr::Operands<A>;
  using Kind = Rotation;
  using Cols = ColsOf<A>;
  A phi;

  template <class Context>
  [[nodiscard]] Result<Kind, Cols> eval(const Context& ctx) const noexcept {
    const auto ra = phi.eval(ctx);
    Result<Kind, Cols> r;
    r.value = so3::exp(ra.value);
    r.jacobian.noalias() = so3::left_jacobian(ra.value) * ra.jacobian;
    return r;
  }
};

// Ra * Rb: w = wa + Ra wb.
template <class A, class B>
struct RotationCompose {
  static constexpr bool kIsExpression = true;
  using Operands = expr::Operands<A, B>;
  using Kind = Rotation;
  using Cols = Union<ColsOf<A>, ColsOf<B>>;
  A a;
  B b;

  template <class Context>
  [[nodiscard]] Result<Kind, Cols> eval(const Context& ctx) const noexcept {
    const auto ra = a.eval(ctx);
    const auto rb = b.eval(ctx);
    Result<Kind, Cols> r;
    r.value.noalias() = ra.value * rb.value;
    spread<Cols, ColsOf<A>>(r.jacobian, ra.jacobian);
    accumulate<Cols, ColsOf<B>>(r.jacobian, ra.value, rb.jacobian);
    return r;
  }
};

// R': w = -R' wR.
template <class A>
struct RotationInverse {
  static constexpr bool kIsExpression = true;
  using Operands = expr::Operands<A>;
  using Kind = Rotation;
  using Cols = ColsOf<A>;
  A a;

  template <class Context>
  [[nodiscard]] Result<Kind, Cols> eval(const Context& ctx) const noexcept {
    const auto ra = a.eval(ctx);
    Result<Kind, Cols> r;
    r.value = ra.value.transpose();
    r.jacobian.noalias() = -r.value * ra.jacobian;
    return r;
  }
};

// R v: d = wR x (R v) + R dv.
template <class A, class V>
struct RotationApply {
  static_assert(std::is_same_v<KindOf<V>, Vector3>, "concerto: a rotation applies to a 3-vector");
  static constexpr bool kIsExpression = true;
  using Operands = expr::Operands<A, V>;
  using Kind = Vector3;
  using Cols = Union<ColsOf<A>, ColsOf<V>>;
  A a;
  V v;

  template <class Context>
  [[nodiscard]] Result<Kind, Cols> eval(const Context& ctx) const noexcept {
    const auto ra = a.eval(ctx);
    const auto rv = v.eval(ctx);
    Result<Kind, Cols> r;
    r.value.noalias() = ra.value * rv.value;
    r.jacobian.setZero();
    accumulate<Cols, ColsOf<A>>(r.jacobian, (-so3::skew(r.value)).eval(), ra.jacobian);
    accumulate<Cols, ColsOf<V>>(r.jacobian, ra.value, rv.jacobian);
    return r;
  }
};

// Column kAxis of R (the rotated frame's unit axis in base coordinates): d = w x axis.
template <class A, int kAxis>
struct UnitAxis {
  static constexpr bool kIsExpression = true;
  using Operands = expr::Operands<A>;
  using Kind = Vector3;
  using Cols = ColsOf<A>;
  A a;

  template <class Context>
  [[nodiscard]] Result<Kind, Cols> eval(const Context& ctx) const noexcept {
    const auto ra = a.eval(ctx);
    Result<Kind, Cols> r;
    r.value = ra.value.col(kAxis);
    r.jacobian.noalias() = -so3::skew(r.value) * ra.jacobian;
    return r;
  }
};

// log(Ra' Rb): the rotation vector taking Ra to Rb, in Ra's coordinates, |value| <= pi.
// d = J_l^-1(phi) Ra' (wb - wa); singular at a half turn, where log has a kink.
template <class A, class B>
struct OrientationDifference {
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
    const Eigen::Matrix3d rel = ra.value.transpose() * rb.value;
    r.value = so3::log(rel);
    const Eigen::Matrix3d m = so3::left_jacobian_inverse(r.value) * ra.value.transpose();
    r.jacobian.setZero();
    accumulate<Cols, ColsOf<B>>(r.jacobian, m, rb.jacobian);
    accumulate<Cols, ColsOf<A>>(r.jacobian, (-m).eval(), ra.jacobian);
    return r;
  }
};

template <Expression A>
[[nodiscard]] auto rot_x(const A& angle) noexcept {
  return PrincipalRotation<A, 0>{angle};
}
template <Expression A>
[[nodiscard]] auto rot_y(const A& angle) noexcept {
  return PrincipalRotation<A, 1>{angle};
}
template <Expression A>
[[nodiscard]] auto rot_z(const A& angle) noexcept {
  return PrincipalRotation<A, 2>{angle};
}
template <Expression A>
[[nodiscard]] auto exp_map(const A& rotation_vector) noexcept {
  return ExpMap<A>{rotation_vector};
}
// Rotation by `angle` (rad) about `axis` (a 3-vector expression or constant of any
// non-zero length; it is normalized).
template <class Axis, class Angle>
[[nodiscard]] auto rotation_about(const Axis& axis, const Angle& angle) noexcept {
  if constexpr (Expression<Axis>) {
    return exp_map(normalized(axis) * as_expression(angle));
  } else {
    return exp_map(constant(Eigen::Vector3d(axis.normalized())) * as_expression(angle));
  }
}
template <RotationExpression A, RotationExpression B>
[[nodiscard]] auto compose(const A& a, const B& b) noexcept {
  return RotationCompose<A, B>{a, b};
}
template <RotationExpression A>
[[nodiscard]] auto inverse(const A& a) noexcept {
  return RotationInverse<A>{a};
}
template <RotationExpression A, class V>
[[nodiscard]] auto apply(const A& a, const V& v) noexcept {
  return RotationApply<A, ExpressionType<V>>{a, as_expression(v)};
}
template <RotationExpression A, RotationExpression B>
[[nodiscard]] auto orientation_difference(const A& a, const B& b) noexcept {
  return OrientationDifference<A, B>{a, b};
}

}  // namespace concerto::expr
