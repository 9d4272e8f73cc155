// The signed distance between two spheres (e.g. around a tool and a link) as a scalar
// expression: the distance of the centres minus both radii, with its Jacobian.
#pragma once

#include "concerto/expr/arithmetic.hpp"
#include "concerto/expr/constant.hpp"
#include "concerto/geometry/point_distance.hpp"

namespace concerto::geometry {

// point_distance(c1, c2) - (r1 + r2) (m): positive the gap, negative the overlap
// (exact penetration depth for spheres). Jacobian n' (dc2 - dc1), n from c1 to c2;
// concentric spheres take n = base z (see PointDistance).
template <class C1, class C2>
using SphereDistance = expr::Sum<PointDistance<C1, C2>, expr::Constant<expr::Scalar>, true>;

// Sphere (c1, r1) against sphere (c2, r2): centres are 3-vector expressions or Eigen
// vectors, radii in m, non-negative (checked where the skill is configured).
template <class C1, class C2>
[[nodiscard]] auto sphere_distance(const C1& c1, double r1, const C2& c2, double r2) noexcept {
  return SphereDistance<expr::ExpressionType<C1>, expr::ExpressionType<C2>>{point_distance(c1, c2),
                                                                            expr::constant(r1 + r2)};
}

}  // namespace concerto::geometry
