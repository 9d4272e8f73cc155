// The signed distance between two capsules (segments swept by spheres, e.g. robot links)
// as a scalar expression: the distance of their axes minus both radii, with its Jacobian.
#pragma once

#include "concerto/expr/arithmetic.hpp"
#include "concerto/expr/constant.hpp"
#include "concerto/geometry/segment_distance.hpp"

namespace concerto::geometry {

// segment_distance(axis P, axis Q) - (radius_p + radius_q) (m). Positive: the gap
// between the surfaces; negative: they overlap by that much while the axes are apart,
// saturating at -(radius_p + radius_q) once the axes touch. Jacobian: the axes' (see
// SegmentDistance, including the choices at distance 0 and for parallel axes).
template <class P0, class P1, class Q0, class Q1>
using CapsuleDistance = expr::Sum<SegmentDistance<P0, P1, Q0, Q1>, expr::Constant<expr::Scalar>, true>;

// Capsule P with axis [p0, p1] and radius radius_p against capsule Q with axis [q0, q1]
// and radius radius_q; endpoints are 3-vector expressions (e.g. apply(link frame,
// constant point)) or Eigen vectors, radii in m, non-negative (checked where the skill
// is configured, not here).
template <class P0, class P1, class Q0, class Q1>
[[nodiscard]] auto capsule_distance(const P0& p0, const P1& p1, double radius_p, const Q0& q0, const Q1& q1,
                                    double radius_q) noexcept {
  return CapsuleDistance<expr::ExpressionType<P0>, expr::ExpressionType<P1>, expr::ExpressionType<Q0>,
                         expr::ExpressionType<Q1>>{segment_distance(p0, p1, q0, q1),
                                                   expr::constant(radius_p + radius_q)};
}

}  // namespace concerto::geometry
