// The distance between two segments whose endpoints are 3-vector expressions (e.g. the
// axes of two capsules on robot links), as a scalar expression with its Jacobian.
#pragma once

#include <type_traits>

#include <Eigen/Core>

#include "concerto/expr/constant.hpp"
#include "concerto/expr/expression.hpp"
#include "concerto/geometry/segment_closest_points.hpp"
#include "concerto/geometry/separation_direction.hpp"

namespace concerto::geometry {

// |p(s) - q(t)| minimized over s, t in [0, 1], for p(s) = p0 + s (p1 - p0) and
// q(t) = q0 + t (q1 - q0) (m). Endpoints are in base coordinates.
//
// Jacobian (envelope theorem): at the minimizing (s, t), held fixed,
//   d distance = n' (dc_q - dc_p),  dc_p = (1 - s) dp0 + s dp1,  dc_q = (1 - t) dq0 + t dq1,
// with n = separation_direction(...) the unit vector from the closest point on P to the
// one on Q. This is the derivative wherever the closest pair is unique and apart; the
// time column (partial time derivative) follows from the endpoints' in the same way.
// Where it is not (see segment_closest_points and separation_direction):
//  - distance 0 (touching or crossing segments): n is the documented fallback direction,
//    so the row is finite, never NaN; the distance has a kink there;
//  - exactly (|sin| <= kParallelSine) parallel segments with overlapping projections:
//    s, t are those of the middle of the overlap. The derivative along every motion that
//    keeps the segments parallel (translations, rotations about the common direction)
//    is exact, since every pair of the overlap has the same n. Tilting one segment in the
//    plane of the two makes the distance a minimum of two smooth branches (one per end
//    of the overlap) with a concave kink: the value is continuous, and the middle pair
//    gives the mean of the two one-sided derivatives.
// Cost: the endpoints' evaluation, ~150 flops and 4 (1 x 3) (3 x cols) products.
template <class P0, class P1, class Q0, class Q1>
struct SegmentDistance {
  static_assert(std::is_same_v<expr::KindOf<P0>, expr::Vector3> && std::is_same_v<expr::KindOf<P1>, expr::Vector3> &&
                    std::is_same_v<expr::KindOf<Q0>, expr::Vector3> && std::is_same_v<expr::KindOf<Q1>, expr::Vector3>,
                "concerto: segment_distance takes four 3-vector endpoint expressions");
  static constexpr bool kIsExpression = true;
  using Operands = expr::Operands<P0, P1, Q0, Q1>;
  using Kind = expr::Scalar;
  using Cols = typename expr::UnionOfAll<expr::ColsOf<P0>, expr::ColsOf<P1>, expr::ColsOf<Q0>,
                                         expr::ColsOf<Q1>>::type;
  P0 p0;
  P1 p1;
  Q0 q0;
  Q1 q1;

  template <class Context>
  [[nodiscard]] expr::Result<Kind, Cols> eval(const Context& ctx) const noexcept {
    const auto rp0 = p0.eval(ctx);
    const auto rp1 = p1.eval(ctx);
    const auto rq0 = q0.eval(ctx);
    const auto rq1 = q1.eval(ctx);
    const SegmentClosestPoints c = segment_closest_points(rp0.value, rp1.value, rq0.value, rq1.value);
    const Eigen::RowVector3d n =
        separation_direction(c.point_q - c.point_p, c.distance, rp1.value - rp0.value, rq1.value - rq0.value)
            .transpose();
    expr::Result<Kind, Cols> r;
    r.value = c.distance;
    r.jacobian.setZero();
    expr::accumulate<Cols, expr::ColsOf<P0>>(r.jacobian, Eigen::RowVector3d(-(1.0 - c.s) * n), rp0.jacobian);
    expr::accumulate<Cols, expr::ColsOf<P1>>(r.jacobian, Eigen::RowVector3d(-c.s * n), rp1.jacobian);
    expr::accumulate<Cols, expr::ColsOf<Q0>>(r.jacobian, Eigen::RowVector3d((1.0 - c.t) * n), rq0.jacobian);
    expr::accumulate<Cols, expr::ColsOf<Q1>>(r.jacobian, Eigen::RowVector3d(c.t * n), rq1.jacobian);
    return r;
  }
};

// The distance between segments [p0, p1] and [q0, q1]; each endpoint is a 3-vector
// expression or an Eigen::Vector3d (a constant).
template <class P0, class P1, class Q0, class Q1>
[[nodiscard]] auto segment_distance(const P0& p0, const P1& p1, const Q0& q0, const Q1& q1) noexcept {
  return SegmentDistance<expr::ExpressionType<P0>, expr::ExpressionType<P1>, expr::ExpressionType<Q0>,
                         expr::ExpressionType<Q1>>{expr::as_expression(p0), expr::as_expression(p1),
                                                   expr::as_expression(q0), expr::as_expression(q1)};
}

}  // namespace concerto::geometry
