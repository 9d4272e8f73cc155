// The distance from a point to a segment, both given by 3-vector expressions (e.g. a
// sphere's centre and a capsule's axis), as a scalar expression with its Jacobian.
#pragma once

#include <type_traits>

#include <Eigen/Core>

#include "concerto/expr/constant.hpp"
#include "concerto/expr/expression.hpp"
#include "concerto/geometry/segment_closest_points.hpp"
#include "concerto/geometry/separation_direction.hpp"

namespace concerto::geometry {

// |c - q(t)| minimized over t in [0, 1], q(t) = q0 + t (q1 - q0) (m, base coordinates).
// Jacobian at the minimizing t, held fixed (envelope theorem):
//   d distance = n' ((1 - t) dq0 + t dq1 - dc),
// n the unit vector from c to its nearest point on the segment. Where c lies on the
// segment (distance 0) n is separation_direction's fallback: a fixed unit vector
// perpendicular to the segment (base z if the segment is a point too); never NaN.
// The nearest point is unique for every c, so there is no other special place.
template <class C, class Q0, class Q1>
struct PointSegmentDistance {
  static_assert(std::is_same_v<expr::KindOf<C>, expr::Vector3> && std::is_same_v<expr::KindOf<Q0>, expr::Vector3> &&
                    std::is_same_v<expr::KindOf<Q1>, expr::Vector3>,
                "concerto: point_segment_distance takes three 3-vector expressions");
  static constexpr bool kIsExpression = true;
  using Operands = expr::Operands<C, Q0, Q1>;
  using Kind = expr::Scalar;
  using Cols = typename expr::UnionOfAll<expr::ColsOf<C>, expr::ColsOf<Q0>, expr::ColsOf<Q1>>::type;
  C c;
  Q0 q0;
  Q1 q1;

  template <class Context>
  [[nodiscard]] expr::Result<Kind, Cols> eval(const Context& ctx) const noexcept {
    const auto rc = c.eval(ctx);
    const auto rq0 = q0.eval(ctx);
    const auto rq1 = q1.eval(ctx);
    const SegmentClosestPoints cp = segment_closest_points(rc.value, rc.value, rq0.value, rq1.value);
    const Eigen::RowVector3d n =
        separation_direction(cp.point_q - cp.point_p, cp.distance, Eigen::Vector3d::Zero(), rq1.value - rq0.value)
            .transpose();
    expr::Result<Kind, Cols> r;
    r.value = cp.distance;
    r.jacobian.setZero();
    expr::accumulate<Cols, expr::ColsOf<C>>(r.jacobian, Eigen::RowVector3d(-n), rc.jacobian);
    expr::accumulate<Cols, expr::ColsOf<Q0>>(r.jacobian, Eigen::RowVector3d((1.0 - cp.t) * n), rq0.jacobian);
    expr::accumulate<Cols, expr::ColsOf<Q1>>(r.jacobian, Eigen::RowVector3d(cp.t * n), rq1.jacobian);
    return r;
  }
};

// The distance from point c to segment [q0, q1]; 3-vector expressions or Eigen vectors.
template <class C, class Q0, class Q1>
[[nodiscard]] auto point_segment_distance(const C& c, const Q0& q0, const Q1& q1) noexcept {
  return PointSegmentDistance<expr::ExpressionType<C>, expr::ExpressionType<Q0>, expr::ExpressionType<Q1>>{
      expr::as_expression(c), expr::as_expression(q0), expr::as_expression(q1)};
}

}  // namespace concerto::geometry
