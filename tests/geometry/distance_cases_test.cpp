// Distance nodes on hand-computable shapes (parallel capsules at a known separation,
// skew capsules, spheres, a sphere and a capsule) and at the places where the distance
// has a kink: the documented directions at distance 0 and the middle pair of parallel
// axes, asserted by value and against one-sided differences; never NaN.
#include <cmath>

#include <gtest/gtest.h>

#include "concerto/geometry/capsule_distance.hpp"
#include "concerto/geometry/point_distance.hpp"
#include "concerto/geometry/point_segment_distance.hpp"
#include "concerto/geometry/segment_distance.hpp"
#include "concerto/geometry/sphere_capsule_distance.hpp"
#include "concerto/geometry/sphere_distance.hpp"
#include "expr/finite_difference.hpp"
#include "expr/random_operands.hpp"

namespace concerto::test {
namespace {

using V3 = Eigen::Vector3d;
using Row3 = Eigen::RowVector3d;

// A constant point translated by the three feature variables of Features (u) or by
// (m0, m1, 0) of MoreFeatures: ends that move in known directions.
auto moved_by_u(const V3& c) {
  return expr::constant(c) + expr::make_vector(expr::feature<Features>(0), expr::feature<Features>(1),
                                               expr::feature<Features>(2));
}

class DistanceCases : public ::testing::Test {
 protected:
  void SetUp() override { load(Point::Zero()); }
  void load(const Point& x) { Points::load(ctx_, x); }
  // The point with u = (u0, u1, u2) and every other variable 0.
  static Point at_u(double u0, double u1, double u2) {
    Point x = Point::Zero();
    x(Points::index_of<Features>(0)) = u0;
    x(Points::index_of<Features>(1)) = u1;
    x(Points::index_of<Features>(2)) = u2;
    return x;
  }
  template <class E>
  double value_at(const E& e, const Point& x) {
    load(x);
    return e.eval(ctx_).value;
  }
  TestContext ctx_ = make_context();
};

// Capsule axes along x at y = 0 and y = 0.5 + u1, radii 0.1 and 0.15: 0.25 m apart.
// Moving Q along y changes the distance one for one; along z (perpendicular to the
// plane of the axes) and along x (sliding) not at all: exact rows.
TEST_F(DistanceCases, ParallelCapsulesAtAKnownSeparation) {
  const auto d = geometry::capsule_distance(V3(0, 0, 0), V3(1, 0, 0), 0.1, moved_by_u(V3(0, 0.5, 0)),
                                            moved_by_u(V3(1, 0.5, 0)), 0.15);
  for (const double slide : {-0.6, -0.2, 0.0, 0.3, 0.9}) {
    load(at_u(slide, 0.0, 0.0));
    const auto r = d.eval(ctx_);
    EXPECT_NEAR(r.value, 0.25, 1e-15) << "slide " << slide;
    EXPECT_TRUE(agree(r.jacobian_of<Features>(), Row3(0, 1, 0), {1e-15, 0.0})) << "slide " << slide;
    EXPECT_TRUE(agree(r.jacobian_of<MoreFeatures>(), Eigen::RowVector2d(0, 0), {1e-15, 0.0}));
  }
  load(at_u(0.0, 0.3, 0.0));
  EXPECT_NEAR(d.eval(ctx_).value, 0.55, 1e-15);
  load(at_u(0.0, 0.0, 0.4));  // now apart in y and z
  EXPECT_NEAR(d.eval(ctx_).value, std::hypot(0.5, 0.4) - 0.25, 1e-15);
}

// Two parallel axes are a kink: tilting Q by moving its end q0 in y (m0) gives
// distance 0.5 for m0 >= 0 (the end q1 stays nearest) and 0.5 + m0 for m0 < 0 (q0 comes
// nearer). The middle pair s = t = 0.5 gives the mean of the one-sided derivatives, 0.5.
TEST_F(DistanceCases, ParallelAxesTiltedGiveTheMeanOfBothSides) {
  const auto q0 = expr::constant(V3(0, 0.5, 0)) + expr::make_vector(0.0, expr::feature<MoreFeatures>(0), 0.0);
  const auto d = geometry::segment_distance(V3(0, 0, 0), V3(1, 0, 0), q0, V3(1, 0.5, 0));
  const auto r = d.eval(ctx_);
  EXPECT_DOUBLE_EQ(r.value, 0.5);
  EXPECT_TRUE(agree(r.jacobian_of<MoreFeatures>(), Eigen::RowVector2d(0.5, 0.0), {1e-15, 0.0}));
  Point x = Point::Zero();
  const double h = 1e-6;
  x(Points::index_of<MoreFeatures>(0)) = h;
  const double right = (value_at(d, x) - 0.5) / h;
  x(Points::index_of<MoreFeatures>(0)) = -h;
  const double left = (0.5 - value_at(d, x)) / h;
  EXPECT_NEAR(right, 0.0, 1e-9);
  EXPECT_NEAR(left, 1.0, 1e-6);
  EXPECT_NEAR(r.jacobian_of<MoreFeatures>()(0), 0.5 * (left + right), 1e-6);
}

// Skew capsules: axes along x at z = 0 and along y at z = 1, radii 0.1 and 0.2.
TEST_F(DistanceCases, SkewCapsules) {
  const auto d = geometry::capsule_distance(V3(-1, 0, 0), V3(1, 0, 0), 0.1, moved_by_u(V3(0, -1, 1)),
                                            moved_by_u(V3(0, 1, 1)), 0.2);
  auto r = d.eval(ctx_);
  EXPECT_NEAR(r.value, 0.7, 1e-15);
  EXPECT_TRUE(agree(r.jacobian_of<Features>(), Row3(0, 0, 1), {1e-15, 0.0}));
  // Q moved beyond P's end x = 1 by 1 and up by 0.5: nearest pair (1, 0, 0), (2, 0, 1.5).
  load(at_u(2.0, 0.0, 0.5));
  r = d.eval(ctx_);
  EXPECT_NEAR(r.value, std::hypot(1.0, 1.5) - 0.3, 1e-15);
  EXPECT_TRUE(agree(r.jacobian_of<Features>(), Row3(1.0 / std::hypot(1.0, 1.5), 0, 1.5 / std::hypot(1.0, 1.5)),
                    {1e-15, 0.0}));
}

// Spheres at centres 5 m apart (3, 4, 0), radii 0.1 and 0.4: 4.5; moving the first
// centre by u changes the distance by -(0.6, 0.8, 0) u.
TEST_F(DistanceCases, Spheres) {
  const auto d = geometry::sphere_distance(moved_by_u(V3(0, 0, 0)), 0.1, V3(3, 4, 0), 0.4);
  const auto r = d.eval(ctx_);
  EXPECT_NEAR(r.value, 4.5, 1e-15);
  EXPECT_TRUE(agree(r.jacobian_of<Features>(), Row3(-0.6, -0.8, 0), {1e-15, 0.0}));
}

// A sphere (radius 0.2) above the middle of a capsule's axis [0, 1] on x (radius 0.1),
// and beyond its end.
TEST_F(DistanceCases, SphereAndCapsule) {
  const auto above = geometry::sphere_capsule_distance(moved_by_u(V3(0.5, 1, 0)), 0.2, V3(0, 0, 0), V3(1, 0, 0), 0.1);
  auto r = above.eval(ctx_);
  EXPECT_NEAR(r.value, 0.7, 1e-15);
  EXPECT_TRUE(agree(r.jacobian_of<Features>(), Row3(0, 1, 0), {1e-15, 0.0}));
  const auto beyond = geometry::sphere_capsule_distance(moved_by_u(V3(2, 0, 0)), 0.2, V3(0, 0, 0), V3(1, 0, 0), 0.1);
  r = beyond.eval(ctx_);
  EXPECT_NEAR(r.value, 0.7, 1e-15);
  EXPECT_TRUE(agree(r.jacobian_of<Features>(), Row3(1, 0, 0), {1e-15, 0.0}));
}

// Axes crossing at the origin (x and y): distance 0, n the common normal x cross y = z,
// so the row for moving Q by u is (0, 0, 1), which is the derivative for u_z > 0 (the
// distance is |u_z| there). The capsules overlap by the radii's sum.
TEST_F(DistanceCases, CrossingAxesTakeTheCommonNormal) {
  const auto d = geometry::capsule_distance(V3(-1, 0, 0), V3(1, 0, 0), 0.1, moved_by_u(V3(0, -1, 0)),
                                            moved_by_u(V3(0, 1, 0)), 0.05);
  const auto r = d.eval(ctx_);
  EXPECT_NEAR(r.value, -0.15, 1e-15);
  EXPECT_TRUE(agree(r.jacobian_of<Features>(), Row3(0, 0, 1), {1e-15, 0.0}));
  const double h = 1e-6;
  EXPECT_NEAR((value_at(d, at_u(0, 0, h)) - r.value) / h, 1.0, 1e-9);
  EXPECT_NEAR((value_at(d, at_u(0, 0, -h)) - r.value) / h, 1.0, 1e-9);  // |u_z|: a kink
}

// Collinear overlapping axes: distance 0; n = unit_perpendicular(P's direction): for
// (2, 0, 0) the least aligned axis is y, x cross y = z.
TEST_F(DistanceCases, CollinearOverlappingAxesTakeAPerpendicular) {
  const auto d = geometry::segment_distance(V3(0, 0, 0), V3(2, 0, 0), moved_by_u(V3(1, 0, 0)), moved_by_u(V3(3, 0, 0)));
  const auto r = d.eval(ctx_);
  EXPECT_EQ(r.value, 0.0);
  EXPECT_TRUE(agree(r.jacobian_of<Features>(), Row3(0, 0, 1), {1e-15, 0.0}));
}

// A sphere centre on a capsule's axis (z): n = unit_perpendicular(z) = z cross x = y;
// the row of the centre is -n.
TEST_F(DistanceCases, CentreOnTheAxisTakesAPerpendicular) {
  const auto d = geometry::sphere_capsule_distance(moved_by_u(V3(0, 0, 0.5)), 0.1, V3(0, 0, 0), V3(0, 0, 1), 0.2);
  const auto r = d.eval(ctx_);
  EXPECT_NEAR(r.value, -0.3, 1e-15);
  EXPECT_TRUE(agree(r.jacobian_of<Features>(), Row3(0, -1, 0), {1e-15, 0.0}));
}

// Concentric spheres: n = base z; the distance is minus the radii's sum.
TEST_F(DistanceCases, ConcentricSpheresTakeBaseZ) {
  const auto d = geometry::sphere_distance(V3(0.3, 0.2, 0.1), 0.1, moved_by_u(V3(0.3, 0.2, 0.1)), 0.2);
  const auto r = d.eval(ctx_);
  EXPECT_NEAR(r.value, -0.3, 1e-15);
  EXPECT_TRUE(agree(r.jacobian_of<Features>(), Row3(0, 0, 1), {1e-15, 0.0}));
}

// Every distance node at zero distance on seeded random shapes (crossing axes, an end on
// the other axis, collinear overlaps, a point on the other axis, coinciding points): the value 0 and a Jacobian row
// that is finite and of unit norm in the columns that translate Q.
TEST_F(DistanceCases, NeverNaNAtZeroDistance) {
  Rng rng(721);
  const auto random_v3 = [&] {
    V3 v;
    for (int k = 0; k < 3; ++k) v(k) = uniform(rng, -1, 1);  // in draw order
    return v;
  };
  for (int i = 0; i < 1000; ++i) {
    const V3 p0 = random_v3();
    const V3 p1 = random_v3();
    const V3 dir = random_v3();
    const V3 x = p0 + uniform(rng, 0.0, 1.0) * (p1 - p0);
    const int kind = i % 4;
    const double t0 = uniform(rng, 0.0, 1.0);
    V3 q0 = x - t0 * dir, q1 = x + (1.0 - t0) * dir;                    // crossing at x
    if (kind == 1) q0 = x;                                              // an end on P
    if (kind == 2) q0 = x, q1 = x + uniform(rng, -1.0, 1.0) * (p1 - p0);  // collinear
    if (kind == 3) q0 = x, q1 = x;                                        // a point on P
    const auto segment = geometry::segment_distance(p0, p1, moved_by_u(q0), moved_by_u(q1)).eval(ctx_);
    EXPECT_LE(segment.value, 1e-14) << "case " << i;
    EXPECT_TRUE(segment.jacobian.allFinite()) << "case " << i;
    EXPECT_NEAR(segment.jacobian_of<Features>().norm(), 1.0, 1e-12) << "case " << i;
    const auto point = geometry::point_segment_distance(moved_by_u(x), p0, p1).eval(ctx_);
    EXPECT_LE(point.value, 1e-14) << "case " << i;
    EXPECT_NEAR(point.jacobian_of<Features>().norm(), 1.0, 1e-12) << "case " << i;
    const auto points = geometry::point_distance(x, moved_by_u(x)).eval(ctx_);
    EXPECT_EQ(points.value, 0.0) << "case " << i;
    EXPECT_NEAR(points.jacobian_of<Features>().norm(), 1.0, 1e-15) << "case " << i;
  }
}

// A capsule of zero length is a sphere: same value and row as sphere_distance and
// sphere_capsule_distance, on random configurations of both robots.
TEST_F(DistanceCases, ZeroLengthCapsuleIsASphere) {
  Rng rng(722);
  const V3 a(0.05, 0.0, 0.1), b(0.0, 0.03, -0.05), c(0.0, 0.0, 0.2);
  for (int i = 0; i < 200; ++i) {
    load(random_point(rng));
    const auto pa = expr::apply(expr::link_frame<Iiwa>(5), a);
    const auto pb = expr::apply(expr::link_frame<Lwr>(4), b);
    const auto pc = expr::apply(expr::link_frame<Lwr>(6), c);
    const auto as_capsules = geometry::capsule_distance(pa, pa, 0.1, pb, pb, 0.05).eval(ctx_);
    const auto as_spheres = geometry::sphere_distance(pa, 0.1, pb, 0.05).eval(ctx_);
    EXPECT_NEAR(as_capsules.value, as_spheres.value, 1e-15) << "case " << i;
    EXPECT_TRUE(agree(as_capsules.jacobian, as_spheres.jacobian, {1e-14, 0.0})) << "case " << i;
    const auto point_capsule = geometry::capsule_distance(pa, pa, 0.1, pb, pc, 0.05).eval(ctx_);
    const auto sphere_capsule = geometry::sphere_capsule_distance(pa, 0.1, pb, pc, 0.05).eval(ctx_);
    EXPECT_NEAR(point_capsule.value, sphere_capsule.value, 1e-15) << "case " << i;
    EXPECT_TRUE(agree(point_capsule.jacobian, sphere_capsule.jacobian, {1e-14, 0.0})) << "case " << i;
  }
}

}  // namespace
}  // namespace concerto::test
