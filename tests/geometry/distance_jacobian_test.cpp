// Jacobians (time column included) of every distance node against central finite
// differences over the joints of both robots, feature variables and time, 1000 seeded
// random cases each, kept away from the kinks (touching shapes, parallel axes, a closest
// point about to leave or reach an end). Values against closest points of endpoints
// computed by the tests' independent forward kinematics.
#include <algorithm>
#include <array>
#include <cmath>
#include <utility>

#include <gtest/gtest.h>

#include "concerto/geometry/capsule_distance.hpp"
#include "concerto/geometry/point_distance.hpp"
#include "concerto/geometry/point_segment_distance.hpp"
#include "concerto/geometry/segment_closest_points.hpp"
#include "concerto/geometry/segment_distance.hpp"
#include "concerto/geometry/sphere_capsule_distance.hpp"
#include "concerto/geometry/sphere_distance.hpp"
#include "expr/finite_difference.hpp"
#include "expr/random_operands.hpp"

namespace concerto::test {
namespace {

constexpr int kCases = 1000;
using V3 = Eigen::Vector3d;
using Ends = std::pair<V3, V3>;

// A point fixed on link `link` of robot G, `local` in the link's coordinates (m):
// apply(link_frame, constant point), as a collision skill places capsule ends.
template <class G, int kSegments, const SerialChain<kSegments>& kChain>
struct LinkPoint {
  int link;
  V3 local;

  static LinkPoint random(Rng& rng) {
    const int link = uniform_index(rng, G::size);
    V3 local;
    for (int i = 0; i < 3; ++i) local(i) = uniform(rng, -0.1, 0.1) * (i == 2 ? 2.0 : 1.0);  // in draw order
    return {link, local};
  }
  [[nodiscard]] auto expression() const { return expr::apply(expr::link_frame<G>(link), local); }
  template <class T>
  [[nodiscard]] V3 value(const PointOf<T>& x) const {
    const Eigen::Matrix<double, G::size, 1> q = x.template segment<G::size>(Points::index_of<G>(0));
    return reference_link_frame(kChain, q.data(), link).apply(local);
  }
};

// A capsule axis on one link: two points 0.05 .. 0.3 m apart in the link's coordinates.
template <class G, int kSegments, const SerialChain<kSegments>& kChain>
struct LinkAxis {
  LinkPoint<G, kSegments, kChain> first, second;

  static LinkAxis random(Rng& rng) {
    const auto a = LinkPoint<G, kSegments, kChain>::random(rng);
    V3 offset;
    do {
      for (int i = 0; i < 3; ++i) offset(i) = uniform(rng, -0.3, 0.3);
    } while (offset.norm() < 0.05 || offset.norm() > 0.3);
    return {a, {a.link, a.local + offset}};
  }
  [[nodiscard]] auto expression() const { return std::pair{first.expression(), second.expression()}; }
  template <class T>
  [[nodiscard]] Ends value(const PointOf<T>& x) const {
    return {first.template value<T>(x), second.template value<T>(x)};
  }
};

// Two vector operands of feature variables and time as the ends of a segment.
template <class A, class B>
struct FeatureAxis {
  A first;
  B second;

  static FeatureAxis random(Rng& rng) { return {A::random(rng), B::random(rng)}; }
  [[nodiscard]] auto expression() const { return std::pair{first.expression(), second.expression()}; }
  template <class T>
  [[nodiscard]] Ends value(const PointOf<T>& x) const {
    return {first.template value<T>(x), second.template value<T>(x)};
  }
};

using IiwaPoint = LinkPoint<Iiwa, 8, robots::kKukaIiwa14>;
using LwrPoint = LinkPoint<Lwr, 7, robots::kKukaLwr4>;
using IiwaAxis = LinkAxis<Iiwa, 8, robots::kKukaIiwa14>;
using LwrAxis = LinkAxis<Lwr, 7, robots::kKukaLwr4>;
using LeftAxis = FeatureAxis<LeftVector, RightVector>;
using RightAxis = FeatureAxis<RightVector, LeftVector>;

// Where the distance is smooth: the shapes apart (>= 2 cm), the axes not within ~3 deg of
// parallel, and each closest point either inside its segment or clamped with a margin:
// u = the parameter's unclamped one-dimensional optimum (s - (c_p - c_q).d_p / |d_p|^2)
// stays 1e-3 away from 0 and 1, so no perturbation of h = 1e-6 changes the active set.
bool away_from_kinks(const V3& p0, const V3& p1, const V3& q0, const V3& q1) {
  const auto c = geometry::segment_closest_points(p0, p1, q0, q1);
  if (c.distance < 0.02) return false;
  const V3 dp = p1 - p0, dq = q1 - q0;
  const V3 gap = c.point_p - c.point_q;
  const auto margin_ok = [](double u) { return std::abs(u) > 1e-3 && std::abs(u - 1.0) > 1e-3; };
  if (dp.squaredNorm() > 0.0) {
    if (!margin_ok(c.s - gap.dot(dp) / dp.squaredNorm())) return false;
  }
  if (dq.squaredNorm() > 0.0) {
    if (!margin_ok(c.t + gap.dot(dq) / dq.squaredNorm())) return false;
  }
  if (dp.squaredNorm() > 0.0 && dq.squaredNorm() > 0.0) {
    if (dp.cross(dq).norm() < 0.05 * dp.norm() * dq.norm()) return false;
  }
  return true;
}
double segment_gap(const Ends& p, const Ends& q) {
  return geometry::segment_closest_points(p.first, p.second, q.first, q.second).distance;
}

class DistanceJacobians : public ::testing::Test {
 protected:
  TestContext ctx_ = make_context();
};

// A capsule axis on each robot: 14 joint columns. The accepted cases cover each place of
// the closest pair (at least 2% each): both inside their segments, one at an end, both
// at ends.
TEST_F(DistanceJacobians, SegmentsOnBothRobots) {
  std::array<int, 3> ends_used{};  // cases with 0, 1, 2 parameters at 0 or 1
  EXPECT_TRUE(check_cases<TestSpace>(
      ctx_, 701, kCases,
      cases_of<IiwaAxis, LwrAxis>(
          [](auto p, auto q) { return geometry::segment_distance(p.first, p.second, q.first, q.second); }, segment_gap,
          [&ends_used](const Ends& p, const Ends& q) {
            if (!away_from_kinks(p.first, p.second, q.first, q.second)) return false;
            const auto c = geometry::segment_closest_points(p.first, p.second, q.first, q.second);
            const auto at_end = [](double u) { return u == 0.0 || u == 1.0 ? 1 : 0; };
            ++ends_used[static_cast<std::size_t>(at_end(c.s) + at_end(c.t))];
            return true;
          })));
  for (std::size_t k = 0; k < ends_used.size(); ++k) EXPECT_GE(ends_used[k], kCases / 50) << k << " ends";
}
// Two axes of one robot (self-collision), links drawn at random (the same link too: the
// distance is then constant and its Jacobian zero).
TEST_F(DistanceJacobians, SegmentsOnOneRobot) {
  EXPECT_TRUE(check_cases<TestSpace>(
      ctx_, 702, kCases,
      cases_of<LwrAxis, LwrAxis>(
          [](auto p, auto q) { return geometry::segment_distance(p.first, p.second, q.first, q.second); }, segment_gap,
          [](const Ends& p, const Ends& q) { return away_from_kinks(p.first, p.second, q.first, q.second); })));
}
// Ends that depend on feature variables and time: the time column is the partial time
// derivative through the same envelope formula; columns interleave across the ends.
TEST_F(DistanceJacobians, SegmentsOfFeaturesAndTime) {
  EXPECT_TRUE(check_cases<TestSpace>(
      ctx_, 703, kCases,
      cases_of<LeftAxis, RightAxis>(
          [](auto p, auto q) { return geometry::segment_distance(p.first, p.second, q.first, q.second); }, segment_gap,
          [](const Ends& p, const Ends& q) { return away_from_kinks(p.first, p.second, q.first, q.second); })));
}
// Constant ends mixed with moving ones (columns of a constant are empty).
TEST_F(DistanceJacobians, SegmentWithConstantEnds) {
  const V3 fixed0(0.4, -0.3, 0.5), fixed1(0.2, 0.5, 0.7);
  EXPECT_TRUE(check_cases<TestSpace>(
      ctx_, 704, kCases,
      cases_of<IiwaAxis>([&](auto p) { return geometry::segment_distance(fixed0, p.second, p.first, fixed1); },
                         [&](const Ends& p) { return segment_gap({fixed0, p.second}, {p.first, fixed1}); },
                         [&](const Ends& p) { return away_from_kinks(fixed0, p.second, p.first, fixed1); })));
}
// Capsules: the axes' distance minus the radii.
TEST_F(DistanceJacobians, CapsulesOnBothRobots) {
  EXPECT_TRUE(check_cases<TestSpace>(
      ctx_, 705, kCases,
      cases_of<LwrAxis, IiwaAxis>(
          [](auto p, auto q) { return geometry::capsule_distance(p.first, p.second, 0.06, q.first, q.second, 0.08); },
          [](const Ends& p, const Ends& q) { return segment_gap(p, q) - 0.14; },
          [](const Ends& p, const Ends& q) { return away_from_kinks(p.first, p.second, q.first, q.second); })));
}
// Spheres on links of both robots.
TEST_F(DistanceJacobians, SpheresOnBothRobots) {
  EXPECT_TRUE(check_cases<TestSpace>(
      ctx_, 706, kCases,
      cases_of<IiwaPoint, LwrPoint>([](auto a, auto b) { return geometry::sphere_distance(a, 0.05, b, 0.1); },
                                    [](const V3& a, const V3& b) { return (b - a).norm() - 0.15; },
                                    [](const V3& a, const V3& b) { return (b - a).norm() > 0.02; })));
}
// Point distance of feature-and-time points (time column).
TEST_F(DistanceJacobians, PointsOfFeaturesAndTime) {
  EXPECT_TRUE(check_cases<TestSpace>(
      ctx_, 707, kCases,
      cases_of<LeftVector, RightVector>([](auto a, auto b) { return geometry::point_distance(a, b); },
                                        [](const V3& a, const V3& b) { return (b - a).norm(); },
                                        [](const V3& a, const V3& b) { return (b - a).norm() > 0.02; })));
}
// A sphere on one robot against a capsule on the other.
TEST_F(DistanceJacobians, SphereAgainstCapsuleOnBothRobots) {
  EXPECT_TRUE(check_cases<TestSpace>(
      ctx_, 708, kCases,
      cases_of<IiwaPoint, LwrAxis>(
          [](auto c, auto q) { return geometry::sphere_capsule_distance(c, 0.07, q.first, q.second, 0.05); },
          [](const V3& c, const Ends& q) { return segment_gap({c, c}, q) - 0.12; },
          [](const V3& c, const Ends& q) { return away_from_kinks(c, c, q.first, q.second); })));
}
// A point of feature variables and time against a segment of the same (time column).
TEST_F(DistanceJacobians, PointAgainstSegmentOfFeaturesAndTime) {
  EXPECT_TRUE(check_cases<TestSpace>(
      ctx_, 709, kCases,
      cases_of<RightVector, LeftAxis>(
          [](auto c, auto q) { return geometry::point_segment_distance(c, q.first, q.second); },
          [](const V3& c, const Ends& q) { return segment_gap({c, c}, q); },
          [](const V3& c, const Ends& q) { return away_from_kinks(c, c, q.first, q.second); })));
}

}  // namespace
}  // namespace concerto::test
