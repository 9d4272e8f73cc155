// Frame expressions: a frame from a rotation and an origin, composition, inverse,
// applying a frame to a point, the origin, rotation and unit axes of a frame, and the
// 6-vector pose difference. Derivative rows are the twist [v; w] of the frame's origin,
// both in base coordinates.
#pragma once

#include "concerto/expr/constant.hpp"
#include "concerto/expr/expression.hpp"
#include "concerto/expr/rotation_ops.hpp"
#include "concerto/expr/vector_ops.hpp"
#include "concerto/core/so3.hpp"

namespace concerto::expr {

template <class A>
concept FrameExpression = ExpressionOf<A, FrameKind>;

// Frame with rotation R and origin p: twist [dp; wR].
template <class R, class P>
struct MakeFrame {
  static_assert(std::is_same_v<KindOf<R>, Rotation> && std::is_same_v<KindOf<P>, Vector3>,
                "concerto: a frame is made of a rotation and a 3-vector origin");
  static constexpr bool kIsExpression = true;
  using Operands = expr::Operands<R, P>;
  using Kind = FrameKind;
  using Cols = Union<ColsOf<R>, ColsOf<P>>;
  R rotation;
  P origin;

  template <class Context>
  [[nodiscard]] Result<Kind, Cols> eval(const Context& ctx) const noexcept {
    const auto rr = rotation.eval(ctx);
    const auto rp = origin.eval(ctx);
    Result<Kind, Cols> r;
    r.value = Frame{rr.value, rp.value};
    spread<Cols, ColsOf<P>>(row_block<0, 3>(r.jacobian), rp.jacobian);
    spread<Cols, ColsOf<R>>(row_block<3, 3>(r.jacobian), rr.jacobian);
    return r;
  }
};

// Ta * Tb: v = va + wa x (Ra pb) + Ra vb, w = wa + Ra wb.
template <class A, class B>
struct FrameCompose {
  static constexpr bool kIsExpression = true;
  using Operands = expr::Operands<A, B>;
  using Kind = FrameKind;
  using Cols = Union<ColsOf<A>, ColsOf<B>>;
  A a;
  B b;

  template <class Context>
  [[nodiscard]] Result<Kind, Cols> eval(const Context& ctx) const noexcept {
    const auto ra = a.eval(ctx);
    const auto rb = b.eval(ctx);
    Result<Kind, Cols> r;
    const Eigen::Vector3d arm = ra.value.rotation * rb.value.origin;
    r.value = Frame{ra.value.rotation * rb.value.rotation, ra.value.origin + arm};
    r.jacobian.setZero();
    auto v = row_block<0, 3>(r.jacobian);
    auto w = row_block<3, 3>(r.jacobian);
    accumulate<Cols, ColsOf<A>>(v, 1.0, row_block<0, 3>(ra.jacobian));
    accumulate<Cols, ColsOf<A>>(v, (-so3::skew(arm)).eval(), row_block<3, 3>(ra.jacobian));
    accumulate<Cols, ColsOf<A>>(w, 1.0, row_block<3, 3>(ra.jacobian));
    accumulate<Cols, ColsOf<B>>(v, ra.value.rotation, row_block<0, 3>(rb.jacobian));
    accumulate<Cols, ColsOf<B>>(w, ra.value.rotation, row_block<3, 3>(rb.jacobian));
    return r;
  }
};

// T^-1 = (R', -R' p): w = -R' wT, v = (R' w) x (R' p) - R' v.
template <class A>
struct FrameInverse {
  static constexpr bool kIsExpression = true;
  using Operands = expr::Operands<A>;
  using Kind = FrameKind;
  using Cols = ColsOf<A>;
  A a;

  template <class Context>
  [[nodiscard]] Result<Kind, Cols> eval(const Context& ctx) const noexcept {
    const auto ra = a.eval(ctx);
    Result<Kind, Cols> r;
    r.value = ra.value.inverse();
    const Eigen::Matrix3d& rt = r.value.rotation;
    // v = -R' va + [-R'p]x R' wa (the origin of the inverse is -R'p), w = -R' wa.
    row_block<0, 3>(r.jacobian).noalias() = -rt * row_block<0, 3>(ra.jacobian);
    row_block<0, 3>(r.jacobian).noalias() += (so3::skew(r.value.origin) * rt) * row_block<3, 3>(ra.jacobian);
    row_block<3, 3>(r.jacobian).noalias() = -rt * row_block<3, 3>(ra.jacobian);
    return r;
  }
};

// T x for a point x in T's child coordinates: d = v + w x (R x) + R dx.
template <class A, class V>
struct FrameApply {
  static_assert(std::is_same_v<KindOf<V>, Vector3>, "concerto: a frame applies to a 3-vector point");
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
    const Eigen::Vector3d arm = ra.value.rotation * rv.value;
    r.value = ra.value.origin + arm;
    r.jacobian.setZero();
    accumulate<Cols, ColsOf<A>>(r.jacobian, 1.0, row_block<0, 3>(ra.jacobian));
    accumulate<Cols, ColsOf<A>>(r.jacobian, (-so3::skew(arm)).eval(), row_block<3, 3>(ra.jacobian));
    accumulate<Cols, ColsOf<V>>(r.jacobian, ra.value.rotation, rv.jacobian);
    return r;
  }
};

// The origin (rows v) or the rotation (rows w) of a frame.
template <class A, bool kRotation>
struct FramePart {
  static constexpr bool kIsExpression = true;
  using Operands = expr::Operands<A>;
  using Kind = std::conditional_t<kRotation, Rotation, Vector3>;
  using Cols = ColsOf<A>;
  A a;

  template <class Context>
  [[nodiscard]] Result<Kind, Cols> eval(const Context& ctx) const noexcept {
    const auto ra = a.eval(ctx);
    if constexpr (kRotation) {
      return {ra.value.rotation, row_block<3, 3>(ra.jacobian)};
    } else {
      return {ra.value.origin, row_block<0, 3>(ra.jacobian)};
    }
  }
};

template <class R, class P>
[[nodiscard]] auto make_frame(const R& rotation, const P& origin) noexcept {
  return MakeFrame<ExpressionType<R>, ExpressionType<P>>{as_expression(rotation), as_expression(origin)};
}
template <FrameExpression A, FrameExpression B>
[[nodiscard]] auto compose(const A& a, const B& b) noexcept {
  return FrameCompose<A, B>{a, b};
}
template <FrameExpression A>
[[nodiscard]] auto inverse(const A& a) noexcept {
  return FrameInverse<A>{a};
}
template <FrameExpression A, class V>
[[nodiscard]] auto apply(const A& a, const V& point) noexcept {
  return FrameApply<A, ExpressionType<V>>{a, as_expression(point)};
}
template <FrameExpression A>
[[nodiscard]] auto origin(const A& a) noexcept {
  return FramePart<A, false>{a};
}
template <FrameExpression A>
[[nodiscard]] auto rotation(const A& a) noexcept {
  return FramePart<A, true>{a};
}

// Unit axes of a rotation or of a frame's rotation, in base coordinates.
template <int kAxis, class A>
[[nodiscard]] auto unit_axis(const A& a) noexcept {
  static_assert(kAxis >= 0 && kAxis < 3, "concerto: unit axes are 0 (x), 1 (y), 2 (z)");
  if constexpr (FrameExpression<A>) {
    return UnitAxis<FramePart<A, true>, kAxis>{rotation(a)};
  } else {
    static_assert(RotationExpression<A>, "concerto: unit axes belong to a rotation or a frame");
    return UnitAxis<A, kAxis>{a};
  }
}
template <class A>
[[nodiscard]] auto unit_x(const A& a) noexcept {
  return unit_axis<0>(a);
}
template <class A>
[[nodiscard]] auto unit_y(const A& a) noexcept {
  return unit_axis<1>(a);
}
template <class A>
[[nodiscard]] auto unit_z(const A& a) noexcept {
  return unit_axis<2>(a);
}

// The pose error from frame a to frame b as one 6-vector in base coordinates:
// [pb - pa; psi] with psi = Ra log(Ra' Rb) = log(Rb Ra'), the rotation vector of the
// relative rotation in base coordinates. With J = J_l^-1(psi):
// d = [vb - va; J wb - (J + [psi]x) wa]; near zero it is the relative twist.
template <class A, class B>
struct PoseDifference {
  static constexpr bool kIsExpression = true;
  using Operands = expr::Operands<A, B>;
  using Kind = Vector6;
  using Cols = Union<ColsOf<A>, ColsOf<B>>;
  A a;
  B b;

  template <class Context>
  [[nodiscard]] Result<Kind, Cols> eval(const Context& ctx) const noexcept {
    const auto ra = a.eval(ctx);
    const auto rb = b.eval(ctx);
    Result<Kind, Cols> r;
    const Eigen::Vector3d psi = so3::log(rb.value.rotation * ra.value.rotation.transpose());
    r.value << rb.value.origin - ra.value.origin, psi;
    const Eigen::Matrix3d jinv = so3::left_jacobian_inverse(psi);
    r.jacobian.setZero();
    auto v = row_block<0, 3>(r.jacobian);
    auto w = row_block<3, 3>(r.jacobian);
    accumulate<Cols, ColsOf<B>>(v, 1.0, row_block<0, 3>(rb.jacobian));
    accumulate<Cols, ColsOf<A>>(v, -1.0, row_block<0, 3>(ra.jacobian));
    accumulate<Cols, ColsOf<B>>(w, jinv, row_block<3, 3>(rb.jacobian));
    accumulate<Cols, ColsOf<A>>(w, (-(jinv + so3::skew(psi))).eval(), row_block<3, 3>(ra.jacobian));
    return r;
  }
};
template <FrameExpression A, FrameExpression B>
[[nodiscard]] auto pose_difference(const A& a, const B& b) noexcept {
  return PoseDifference<A, B>{a, b};
}

}  // namespace concerto::expr
