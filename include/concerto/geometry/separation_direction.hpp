// The unit vector along which the distance between two closest points grows, and the
// documented choice where the points coincide (touching or intersecting shapes): never NaN.
#pragma once

#include <cmath>

#include <Eigen/Core>
#include <Eigen/Geometry>  // cross

#include "concerto/geometry/segment_closest_points.hpp"

namespace concerto::geometry {

// Closest points closer than this (m) count as coinciding: their difference no longer
// has a reliable direction (its rounding is ~1e-16 m for O(1) m coordinates).
inline constexpr double kCoincidentDistance = 1e-12;

// A unit vector perpendicular to a nonzero v: v x e_k for the base axis e_k least aligned
// with v, normalized (a fixed rule, so the choice is reproducible).
[[nodiscard]] inline Eigen::Vector3d unit_perpendicular(const Eigen::Vector3d& v) noexcept {
  Eigen::Index k = 0;
  v.cwiseAbs().minCoeff(&k);
  return v.cross(Eigen::Vector3d::Unit(k)).normalized();
}

// The unit vector n from the closest point on shape P to the closest point on shape Q
// (base coordinates): the gradient of the distance with respect to the point on Q,
// d distance = n' (dc_q - dc_p). dir_p and dir_q are the segments' direction vectors
// (p1 - p0, q1 - q0; zero for a point).
// Where the points coincide (distance <= kCoincidentDistance) the distance has a kink
// (it behaves like |x|) and no gradient; the rule, first that applies:
//  1. two non-parallel segments (crossing): n = (dir_p x dir_q) / |dir_p x dir_q|, the
//     common normal, which is the limit of the true gradient when the segments separate
//     along it (on the side given by the order of the operands);
//  2. a segment with a point on it, or parallel overlapping segments:
//     unit_perpendicular(direction of the first non-degenerate segment, P before Q);
//  3. two coinciding points (concentric spheres): n = base z (0, 0, 1).
// Any unit vector is a valid one-sided derivative direction there; these keep the row of
// a collision constraint finite and push the shapes apart along a defined axis.
[[nodiscard]] inline Eigen::Vector3d separation_direction(const Eigen::Vector3d& from_p_to_q, double distance,
                                                          const Eigen::Vector3d& dir_p,
                                                          const Eigen::Vector3d& dir_q) noexcept {
  if (distance > kCoincidentDistance) return from_p_to_q / distance;
  const double a = dir_p.squaredNorm();
  const double e = dir_q.squaredNorm();
  const bool p_is_point = a <= kDegenerateSegmentLengthSquared;
  const bool q_is_point = e <= kDegenerateSegmentLengthSquared;
  if (!p_is_point && !q_is_point) {
    const Eigen::Vector3d n = dir_p.cross(dir_q);
    const double n2 = n.squaredNorm();
    if (n2 > kParallelSine * kParallelSine * a * e) return n / std::sqrt(n2);
  }
  if (!p_is_point) return unit_perpendicular(dir_p);
  if (!q_is_point) return unit_perpendicular(dir_q);
  return Eigen::Vector3d::UnitZ();
}

}  // namespace concerto::geometry
