// The signed distance between a sphere and a capsule (e.g. a tool ball and a robot link)
// as a scalar expression: centre-to-axis distance minus both radii, with its Jacobian.
#pragma once

#include "concerto/expr/arithmetic.hpp"
#include "concerto/expr/constant.hpp"
#include "concerto/geometry/point_segment_distance.hpp"

namespace concerto::geometry {

// point_segment_distance(c, axis) - (radius_sphere + radius_capsule) (m): positive the
// gap, negative the overlap (exact penetration depth while the centre is off the axis,
// saturating at minus the radii's sum on it). Jacobian: see PointSegmentDistance.
template <class C, class Q0, class Q1>
using SphereCapsuleDistance = expr::Sum<PointSegmentDistance<C, Q0, Q1>, expr::Constant<expr::Scalar>, true>;

// Sphere (c, radius_sphere) against the capsule with axis [q0, q1] and radius
// radius_capsule; points are 3-vector expressions or Eigen vectors, radii in m,
// non-negative (checked where the skill is configured).
template <class C, class Q0, class Q1>
[[nodiscard]] auto sphere_capsule_distance(const C& c, double radius_sphere, const Q0& q0, const Q1& q1,
                                           double radius_capsule) noexcept {
  return SphereCapsuleDistance<expr::ExpressionType<C>, expr::ExpressionType<Q0>, expr::ExpressionType<Q1>>{
      point_segment_distance(c, q0, q1), expr::constant(radius_sphere + radius_capsule)};
}

}  // namespace concerto::geometry
