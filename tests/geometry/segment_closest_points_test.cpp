// segment_closest_points against a brute-force reference (nested golden-section search in
// long double over both parameters, no projection formula) on thousands of seeded random
// pairs per family: general, crossing, parallel, collinear, nearly parallel, degenerate
// and touching; plus hand-computed pairs and the continuity of the parallel choice.
#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <random>
#include <sstream>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "concerto/geometry/segment_closest_points.hpp"

namespace concerto::test {
namespace {

using geometry::segment_closest_points;
using geometry::SegmentClosestPoints;
using V3 = Eigen::Vector3d;
using LV3 = Eigen::Matrix<long double, 3, 1>;
using Rng = std::mt19937_64;

constexpr int kPairsPerFamily = 2000;
constexpr double kDistanceTolerance = 1e-9;  // m, for coordinates of O(1) m

double uniform(Rng& rng, double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); }
V3 random_point(Rng& rng, double half_width = 1.0) {
  return {uniform(rng, -half_width, half_width), uniform(rng, -half_width, half_width),
          uniform(rng, -half_width, half_width)};
}
V3 random_unit(Rng& rng) {
  while (true) {
    const V3 v = random_point(rng);
    if (v.norm() > 0.1 && v.norm() <= 1.0) return v.normalized();
  }
}

// Minimum of a convex function on [0, 1] by golden-section search: each step keeps the
// part that holds a minimizer, so 80 steps narrow the interval to 0.618^80 ~ 2e-17.
long double golden_minimum(const std::function<long double(long double)>& f) {
  const long double r = (std::sqrt(5.0L) - 1.0L) / 2.0L;
  long double lo = 0.0L, hi = 1.0L;
  long double x1 = hi - r * (hi - lo), x2 = lo + r * (hi - lo);
  long double f1 = f(x1), f2 = f(x2);
  for (int i = 0; i < 80; ++i) {
    if (f1 <= f2) {
      hi = x2;
      x2 = x1;
      f2 = f1;
      x1 = hi - r * (hi - lo);
      f1 = f(x1);
    } else {
      lo = x1;
      x1 = x2;
      f1 = f2;
      x2 = lo + r * (hi - lo);
      f2 = f(x2);
    }
  }
  return std::min({f(0.0L), f(1.0L), f1, f2});
}

// min over s of min over t of |p(s) - q(t)|^2 (both convex: the inner is a convex
// quadratic, the outer a partial minimum of a jointly convex function), as a distance.
double reference_distance(const V3& p0, const V3& p1, const V3& q0, const V3& q1) {
  const LV3 a0 = p0.cast<long double>(), a1 = p1.cast<long double>();
  const LV3 b0 = q0.cast<long double>(), b1 = q1.cast<long double>();
  const auto inner = [&](long double s) {
    const LV3 p = a0 + s * (a1 - a0);
    return golden_minimum([&](long double t) { return (p - (b0 + t * (b1 - b0))).squaredNorm(); });
  };
  return static_cast<double>(std::sqrt(golden_minimum(inner)));
}

struct Pair {
  V3 p0, p1, q0, q1;
};

// The checks every pair must pass: parameters in [0, 1], points on their segments at
// those parameters, distance = |point_q - point_p|, the reference distance, and the same
// distance with the segments swapped or reversed.
::testing::AssertionResult check_pair(const Pair& c, double tolerance = kDistanceTolerance) {
  const SegmentClosestPoints r = segment_closest_points(c.p0, c.p1, c.q0, c.q1);
  Eigen::IOFormat fmt(Eigen::FullPrecision, Eigen::DontAlignCols, ", ", ", ", "", "", "(", ")");
  const auto describe = [&] {
    std::ostringstream os;
    os << "p0 " << c.p0.format(fmt) << " p1 " << c.p1.format(fmt) << " q0 " << c.q0.format(fmt) << " q1 "
       << c.q1.format(fmt) << ": s " << r.s << " t " << r.t << " distance " << r.distance;
    return os.str();
  };
  if (!(r.s >= 0.0 && r.s <= 1.0 && r.t >= 0.0 && r.t <= 1.0))
    return ::testing::AssertionFailure() << "parameters outside [0, 1]: " << describe();
  const double scale = 1.0 + c.p0.norm() + c.p1.norm() + c.q0.norm() + c.q1.norm();
  if ((r.point_p - (c.p0 + r.s * (c.p1 - c.p0))).norm() > 1e-15 * scale ||
      (r.point_q - (c.q0 + r.t * (c.q1 - c.q0))).norm() > 1e-15 * scale)
    return ::testing::AssertionFailure() << "points not at their parameters: " << describe();
  if (std::abs(r.distance - (r.point_q - r.point_p).norm()) > 1e-15 * scale)
    return ::testing::AssertionFailure() << "distance is not that of the points: " << describe();
  const double reference = reference_distance(c.p0, c.p1, c.q0, c.q1);
  if (!(std::abs(r.distance - reference) <= tolerance))
    return ::testing::AssertionFailure() << "reference distance " << reference << ", error "
                                         << r.distance - reference << ": " << describe();
  const double swapped = segment_closest_points(c.q0, c.q1, c.p0, c.p1).distance;
  const double reversed = segment_closest_points(c.p1, c.p0, c.q1, c.q0).distance;
  if (!(std::abs(swapped - r.distance) <= tolerance) || !(std::abs(reversed - r.distance) <= tolerance))
    return ::testing::AssertionFailure() << "swapped " << swapped << ", reversed " << reversed << ": " << describe();
  return ::testing::AssertionSuccess();
}

// Runs check_pair on `count` pairs from draw(rng); stops at the first failure.
template <class Draw>
::testing::AssertionResult check_family(std::uint64_t seed, Draw&& draw, int count = kPairsPerFamily) {
  Rng rng(seed);
  for (int i = 0; i < count; ++i) {
    const Pair c = draw(rng);
    const auto ok = check_pair(c);
    if (!ok) return ::testing::AssertionFailure() << "seed " << seed << ", pair " << i << ": " << ok.message();
  }
  return ::testing::AssertionSuccess();
}

// A segment of length `length` along `u` that passes through x at parameter s0.
std::array<V3, 2> through(const V3& x, const V3& u, double length, double s0) {
  const V3 start = x - s0 * length * u;
  return {start, V3(start + length * u)};
}

// through() with a length in [0.05, 2] and s0 in [s_lo, s_hi], drawn in that order.
std::array<V3, 2> through_random(Rng& rng, const V3& x, const V3& u, double s_lo, double s_hi) {
  const double length = uniform(rng, 0.05, 2.0);
  return through(x, u, length, uniform(rng, s_lo, s_hi));
}

TEST(SegmentClosestPoints, GeneralRandomPairs) {
  EXPECT_TRUE(check_family(1001, [](Rng& rng) {
    return Pair{random_point(rng), random_point(rng), random_point(rng), random_point(rng)};
  }));
}

// Segments through a common point: distance 0, points coincide.
TEST(SegmentClosestPoints, CrossingSegments) {
  Rng rng(1002);
  for (int i = 0; i < kPairsPerFamily; ++i) {
    const V3 x = random_point(rng);
    const auto p = through_random(rng, x, random_unit(rng), 0.0, 1.0);
    const auto q = through_random(rng, x, random_unit(rng), 0.0, 1.0);
    const Pair c{p[0], p[1], q[0], q[1]};
    ASSERT_TRUE(check_pair(c)) << "pair " << i;
    const SegmentClosestPoints r = segment_closest_points(c.p0, c.p1, c.q0, c.q1);
    ASSERT_LE(r.distance, 1e-14) << "pair " << i;
    ASSERT_LE((r.point_p - x).norm(), 1e-9) << "pair " << i;  // the crossing is the unique pair
  }
}

// Parallel (same or opposite direction, any length ratio) at a random offset, with and
// without overlapping projections.
TEST(SegmentClosestPoints, ParallelSegments) {
  EXPECT_TRUE(check_family(1003, [](Rng& rng) {
    const V3 u = random_unit(rng);
    const V3 p0 = random_point(rng);
    const V3 p1 = p0 + uniform(rng, 0.05, 2.0) * u;
    const V3 offset = random_point(rng);
    const V3 q0 = p0 + offset + uniform(rng, -2.0, 2.0) * u;
    const V3 q1 = q0 + uniform(rng, -2.0, 2.0) * u;
    return Pair{p0, p1, q0, q1};
  }));
}

// On one line: overlapping (distance 0) or disjoint (distance = the gap).
TEST(SegmentClosestPoints, CollinearSegments) {
  Rng rng(1004);
  for (int i = 0; i < kPairsPerFamily; ++i) {
    const V3 u = random_unit(rng);
    const V3 o = random_point(rng);
    const double a = uniform(rng, -1.0, 1.0), b = uniform(rng, -1.0, 1.0);
    const double c = uniform(rng, -1.0, 1.0), d = uniform(rng, -1.0, 1.0);
    const Pair pair{o + a * u, o + b * u, o + c * u, o + d * u};
    ASSERT_TRUE(check_pair(pair)) << "pair " << i;
    const double gap = std::max({0.0, std::min(c, d) - std::max(a, b), std::min(a, b) - std::max(c, d)});
    ASSERT_NEAR(segment_closest_points(pair.p0, pair.p1, pair.q0, pair.q1).distance, gap, 1e-14) << "pair " << i;
  }
}

// Directions that differ by 1e-4 .. 1e-15 rad, crossing or offset: the region where
// the normal-equation form a e - b^2 loses all its digits.
TEST(SegmentClosestPoints, NearlyParallelSegments) {
  EXPECT_TRUE(check_family(1005, [](Rng& rng) {
    const V3 u = random_unit(rng);
    const double angle = std::pow(10.0, uniform(rng, -15.0, -4.0));
    const V3 v = (u + angle * u.cross(random_unit(rng)).normalized()).normalized();
    const V3 x = random_point(rng);
    const V3 offset = std::uniform_int_distribution<int>(0, 1)(rng) == 0 ? V3::Zero() : V3(0.1 * random_point(rng));
    const auto p = through_random(rng, x, u, -0.5, 1.5);
    const auto q = through_random(rng, x + offset, v, -0.5, 1.5);
    return Pair{p[0], p[1], q[0], q[1]};
  }));
}

// Zero-length segments: point-point, point-segment, segment-point, and segments just
// below (1e-13 m, a point) and above (1e-9 m, a segment) the degenerate length.
TEST(SegmentClosestPoints, DegenerateSegments) {
  EXPECT_TRUE(check_family(1006, [](Rng& rng) {
    const V3 a = random_point(rng);
    const V3 b = random_point(rng);
    return Pair{a, a, b, b};
  }));
  EXPECT_TRUE(check_family(1007, [](Rng& rng) {
    const V3 a = random_point(rng);
    return Pair{a, a, random_point(rng), random_point(rng)};
  }));
  EXPECT_TRUE(check_family(1008, [](Rng& rng) {
    const V3 a = random_point(rng);
    return Pair{random_point(rng), random_point(rng), a, a};
  }));
  EXPECT_TRUE(check_family(1009, [](Rng& rng) {
    const V3 a = random_point(rng);
    const double length = std::uniform_int_distribution<int>(0, 1)(rng) == 0 ? 1e-13 : 1e-9;
    return Pair{random_point(rng), random_point(rng), a, V3(a + length * random_unit(rng))};
  }));
  // A point on a segment: distance 0.
  Rng rng(1010);
  for (int i = 0; i < kPairsPerFamily; ++i) {
    const V3 p0 = random_point(rng), p1 = random_point(rng);
    const V3 x = p0 + uniform(rng, 0.0, 1.0) * (p1 - p0);
    ASSERT_LE(segment_closest_points(x, x, p0, p1).distance, 1e-15 * 8) << "pair " << i;
    ASSERT_LE(segment_closest_points(p0, p1, x, x).distance, 1e-15 * 8) << "pair " << i;
  }
}

// Touching at an endpoint, T-junctions (an end on the other's interior) and an end
// pointing at the other segment from a distance.
TEST(SegmentClosestPoints, TouchingSegments) {
  EXPECT_TRUE(check_family(1011, [](Rng& rng) {
    const V3 p0 = random_point(rng), p1 = random_point(rng);
    const int kind = std::uniform_int_distribution<int>(0, 2)(rng);
    const V3 foot = kind == 0 ? p1 : V3(p0 + uniform(rng, 0.0, 1.0) * (p1 - p0));
    const V3 q0 = kind == 2 ? V3(foot + 0.1 * random_unit(rng)) : foot;
    return Pair{p0, p1, q0, V3(q0 + random_point(rng))};
  }));
}

// Coordinates of 1e3 m and 1e-3 m: the method has no absolute scale but the degenerate
// thresholds; tolerance scaled with the coordinates.
TEST(SegmentClosestPoints, LargeAndSmallScales) {
  for (const double scale : {1e-3, 1e3}) {
    Rng rng(1012);
    for (int i = 0; i < 500; ++i) {
      const Pair c{scale * random_point(rng), scale * random_point(rng), scale * random_point(rng),
                   scale * random_point(rng)};
      ASSERT_TRUE(check_pair(c, kDistanceTolerance * scale)) << "scale " << scale << ", pair " << i;
    }
  }
}

// Hand-computed pairs: the exact s, t, points and distance.
TEST(SegmentClosestPoints, HandComputedPairs) {
  // Skew, perpendicular, through each other's middle at a height of 1.
  auto r = segment_closest_points(V3(-1, 0, 0), V3(1, 0, 0), V3(0, -1, 1), V3(0, 1, 1));
  EXPECT_DOUBLE_EQ(r.s, 0.5);
  EXPECT_DOUBLE_EQ(r.t, 0.5);
  EXPECT_DOUBLE_EQ(r.distance, 1.0);
  EXPECT_LT(r.point_p.norm(), 1e-15);
  EXPECT_TRUE(r.point_q.isApprox(V3(0, 0, 1), 1e-15));
  // Skew with the stationary point outside Q: the end q0 = (2, 1, 0) faces p1 = (1, 0, 0).
  r = segment_closest_points(V3(0, 0, 0), V3(1, 0, 0), V3(2, 1, 0), V3(2, 2, 0));
  EXPECT_DOUBLE_EQ(r.s, 1.0);
  EXPECT_DOUBLE_EQ(r.t, 0.0);
  EXPECT_DOUBLE_EQ(r.distance, std::sqrt(2.0));
  // Parallel at 0.5 in y, projections overlapping over x in [1, 2]: the middle, x = 1.5.
  r = segment_closest_points(V3(0, 0, 0), V3(2, 0, 0), V3(1, 0.5, 0), V3(3, 0.5, 0));
  EXPECT_DOUBLE_EQ(r.s, 0.75);
  EXPECT_DOUBLE_EQ(r.t, 0.25);
  EXPECT_DOUBLE_EQ(r.distance, 0.5);
  // Anti-parallel, same overlap.
  r = segment_closest_points(V3(0, 0, 0), V3(2, 0, 0), V3(3, 0, 0.5), V3(1, 0, 0.5));
  EXPECT_DOUBLE_EQ(r.s, 0.75);
  EXPECT_DOUBLE_EQ(r.t, 0.75);
  EXPECT_DOUBLE_EQ(r.distance, 0.5);
  // Parallel, disjoint projections: ends p1 = (1, 0, 0) and q0 = (3, 1, 0).
  r = segment_closest_points(V3(0, 0, 0), V3(1, 0, 0), V3(3, 1, 0), V3(4, 1, 0));
  EXPECT_DOUBLE_EQ(r.s, 1.0);
  EXPECT_DOUBLE_EQ(r.t, 0.0);
  EXPECT_DOUBLE_EQ(r.distance, std::sqrt(5.0));
  // Crossing at (0.25, 0, 0).
  r = segment_closest_points(V3(0, 0, 0), V3(1, 0, 0), V3(0.25, -1, 0), V3(0.25, 3, 0));
  EXPECT_DOUBLE_EQ(r.s, 0.25);
  EXPECT_DOUBLE_EQ(r.t, 0.25);
  EXPECT_DOUBLE_EQ(r.distance, 0.0);
  // Point to segment: (0.5, 2, 0) above the middle of [0, 1] on x.
  r = segment_closest_points(V3(0.5, 2, 0), V3(0.5, 2, 0), V3(0, 0, 0), V3(1, 0, 0));
  EXPECT_DOUBLE_EQ(r.s, 0.0);
  EXPECT_DOUBLE_EQ(r.t, 0.5);
  EXPECT_DOUBLE_EQ(r.distance, 2.0);
  // Point to point.
  r = segment_closest_points(V3(1, 2, 3), V3(1, 2, 3), V3(1, 2, 5), V3(1, 2, 5));
  EXPECT_DOUBLE_EQ(r.s, 0.0);
  EXPECT_DOUBLE_EQ(r.t, 0.0);
  EXPECT_DOUBLE_EQ(r.distance, 2.0);
}

// Sliding one of two parallel segments along the other moves the chosen pair
// continuously (the middle of the overlap), never jumping between the overlap's ends.
TEST(SegmentClosestPoints, ParallelChoiceIsContinuous) {
  const V3 p0(0, 0, 0), p1(2, 0, 0);
  double previous_s = -1.0;
  for (int k = 0; k <= 400; ++k) {
    const double shift = -2.5 + 5.0 * k / 400.0;  // q spans x in [shift, shift + 1]
    const auto r = segment_closest_points(p0, p1, V3(shift, 0.3, 0.1), V3(shift + 1.0, 0.3, 0.1));
    const double lo = std::max(0.0, shift), hi = std::min(2.0, shift + 1.0);
    if (lo <= hi) {
      EXPECT_NEAR(r.point_p.x(), 0.5 * (lo + hi), 1e-14) << "shift " << shift;
      EXPECT_NEAR(r.distance, std::hypot(0.3, 0.1), 1e-14) << "shift " << shift;
    }
    if (previous_s >= 0.0) {
      EXPECT_LE(std::abs(r.s - previous_s), 5.0 / 400.0 / 2.0 + 1e-12) << "shift " << shift;
    }
    previous_s = r.s;
  }
}

}  // namespace
}  // namespace concerto::test
