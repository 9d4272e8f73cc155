// The closest points of two 3-D segments (plain math, no expressions): the parameters
// s, t in [0, 1] and the points, for any pair, parallel, degenerate or intersecting.
#pragma once

#include <algorithm>

#include <Eigen/Core>
#include <Eigen/Geometry>  // cross

namespace concerto::geometry {

// A segment whose squared length is at most this (m^2, i.e. shorter than 1e-12 m) is a
// point: its parameter is 0. Far below any link dimension, far above rounding of O(1) m.
inline constexpr double kDegenerateSegmentLengthSquared = 1e-24;
// Two segments whose direction vectors satisfy |d_p x d_q| <= kParallelSine |d_p| |d_q|
// are handled as parallel. At that angle, the pair chosen below is off the exact minimum
// distance by at most kParallelSine times the segment length (1e-12 m for 1 m), so the
// distance stays continuous across the switch; the rounding noise of the cross product of
// O(1) vectors is ~1e-16, well below it.
inline constexpr double kParallelSine = 1e-12;

// p(s) = p0 + s (p1 - p0) on segment P and q(t) = q0 + t (q1 - q0) on segment Q minimize
// |p(s) - q(t)| over s, t in [0, 1]; distance = |point_p - point_q| (m, or the unit of
// the inputs).
struct SegmentClosestPoints {
  double s = 0.0;
  double t = 0.0;
  Eigen::Vector3d point_p = Eigen::Vector3d::Zero();
  Eigen::Vector3d point_q = Eigen::Vector3d::Zero();
  double distance = 0.0;
};

namespace detail {

[[nodiscard]] inline double clamp_unit(double x) noexcept { return x < 0.0 ? 0.0 : (x > 1.0 ? 1.0 : x); }

// The parameter of the point of segment (origin, direction) nearest to x: the projection
// clamped to [0, 1]; 0 for a degenerate segment (length2 = |direction|^2).
[[nodiscard]] inline double nearest_parameter(const Eigen::Vector3d& x, const Eigen::Vector3d& origin,
                                              const Eigen::Vector3d& direction, double length2) noexcept {
  if (length2 <= kDegenerateSegmentLengthSquared) return 0.0;
  return clamp_unit((x - origin).dot(direction) / length2);
}

}  // namespace detail

// Method (cf. Ericson, Real-Time Collision Detection, 5.1.9, arranged differently):
// F(s, t) = |p(s) - q(t)|^2 is a convex quadratic on the unit square. Its minimum is
// either the stationary point of the two lines, when that lies inside the square, or on
// one of the square's four edges, where the one-dimensional minimizer is a clamped
// projection; the least of those candidates is the minimum. The stationary point comes
// from the common normal n = d_p x d_q (s = ((q0 - p0) x d_q).n / |n|^2, t likewise)
// and is then refined by one projection each way, which keeps the distance accurate to
// ~eps |q0 - p0| for nearly parallel segments too (where a e - b^2 forms lose all digits).
// Special places:
//  - degenerate segment (a point): its parameter is 0;
//  - parallel segments whose projections overlap: every pair over the overlap is at the
//    same distance; the middle of the overlap is chosen, so the pair moves continuously
//    when one segment slides along the other (no jumping between the overlap's ends);
//  - intersecting segments: distance 0, point_p = point_q (up to rounding).
// Ties between candidates go to the first in the order (s = 0, s = 1, t = 0, t = 1).
// Cost: a fixed sequence of at most ~150 flops; no heap, no exceptions.
[[nodiscard]] inline SegmentClosestPoints segment_closest_points(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1,
                                                                 const Eigen::Vector3d& q0,
                                                                 const Eigen::Vector3d& q1) noexcept {
  const Eigen::Vector3d dp = p1 - p0;
  const Eigen::Vector3d dq = q1 - q0;
  const double a = dp.squaredNorm();
  const double e = dq.squaredNorm();
  const bool p_is_point = a <= kDegenerateSegmentLengthSquared;
  const bool q_is_point = e <= kDegenerateSegmentLengthSquared;

  SegmentClosestPoints best;
  const auto finish = [&](double s, double t) noexcept {
    best.s = s;
    best.t = t;
    best.point_p = p0 + s * dp;
    best.point_q = q0 + t * dq;
    best.distance = (best.point_q - best.point_p).norm();
    return best;
  };

  if (!p_is_point && !q_is_point) {
    const Eigen::Vector3d n = dp.cross(dq);
    const double n2 = n.squaredNorm();
    const Eigen::Vector3d w = q0 - p0;
    if (n2 > kParallelSine * kParallelSine * a * e) {
      // Stationary point of the lines; inside the square it is the unique minimum.
      const double s = w.cross(dq).dot(n) / n2;
      const double t = w.cross(dp).dot(n) / n2;
      if (s >= 0.0 && s <= 1.0 && t >= 0.0 && t <= 1.0) {
        // For nearly parallel lines s and t each carry an error ~eps |w| / (|d| sin)
        // in independent directions, which would leave the pair apart by up to ~1e-6 m
        // at sin ~ 1e-11. One projection of each (t from p(s), then s from q(t)) never
        // increases the distance and brings it within ~eps |w| of the minimum: from any
        // s the distance of p(s) to Q's line exceeds the minimum by ~sin |d_p| |ds|.
        const double t_refined = detail::nearest_parameter(p0 + s * dp, q0, dq, e);
        const double s_refined = detail::nearest_parameter(q0 + t_refined * dq, p0, dp, a);
        return finish(s_refined, t_refined);
      }
    } else {
      // Parallel: the part of P whose projection falls on Q, in P's parameter.
      const double sq0 = w.dot(dp) / a;
      const double sq1 = (q1 - p0).dot(dp) / a;
      const double lo = std::max(0.0, std::min(sq0, sq1));
      const double hi = std::min(1.0, std::max(sq0, sq1));
      if (lo <= hi) {
        const double s = 0.5 * (lo + hi);
        return finish(s, detail::nearest_parameter(p0 + s * dp, q0, dq, e));
      }
      // Disjoint projections: the minimum is at an end of each, found on the edges below.
    }
  }

  // The four edges of the parameter square.
  double best_d2 = 0.0;
  bool have = false;
  const auto consider = [&](double s, double t) noexcept {
    const double d2 = ((q0 + t * dq) - (p0 + s * dp)).squaredNorm();
    if (!have || d2 < best_d2) {
      best_d2 = d2;
      best.s = s;
      best.t = t;
      have = true;
    }
  };
  consider(0.0, detail::nearest_parameter(p0, q0, dq, e));
  if (!p_is_point) consider(1.0, detail::nearest_parameter(p1, q0, dq, e));
  consider(detail::nearest_parameter(q0, p0, dp, a), 0.0);
  if (!q_is_point) consider(detail::nearest_parameter(q1, p0, dp, a), 1.0);
  return finish(best.s, best.t);
}

}  // namespace concerto::geometry
