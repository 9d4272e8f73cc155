// Vector expressions: sums, scaling, dot and cross products, norms, normalization,
// coordinates, stacking. Values against Eigen, Jacobian and time derivative against
// central differences, 1000 seeded random cases each.
#include <cmath>

#include <gtest/gtest.h>

#include "finite_difference.hpp"
#include "random_operands.hpp"

namespace concerto::test {
namespace {

constexpr int kCases = 1000;
using V3 = Eigen::Vector3d;

class VectorOps : public ::testing::Test {
 protected:
  TestContext ctx_ = make_context();
};

TEST_F(VectorOps, Sum) {
  EXPECT_TRUE(check_cases<TestSpace>(ctx_, 101, kCases,
                                     cases_of<LeftVector, RightVector>([](auto a, auto b) { return a + b; },
                                                                       [](V3 a, V3 b) { return V3(a + b); }, kAnywhere)));
}
TEST_F(VectorOps, Difference) {
  EXPECT_TRUE(check_cases<TestSpace>(ctx_, 102, kCases,
                                     cases_of<LeftVector, RightVector>([](auto a, auto b) { return a - b; },
                                                                       [](V3 a, V3 b) { return V3(a - b); }, kAnywhere)));
}
TEST_F(VectorOps, Negation) {
  EXPECT_TRUE(check_cases<TestSpace>(
      ctx_, 103, kCases, cases_of<RightVector>([](auto a) { return -a; }, [](V3 a) { return V3(-a); }, kAnywhere)));
}
// A constant vector on either side of + and -.
TEST_F(VectorOps, ConstantVectorOperands) {
  const V3 c(0.3, -1.2, 2.0);
  EXPECT_TRUE(check_cases<TestSpace>(
      ctx_, 104, kCases,
      cases_of<LeftVector>([c](auto a) { return (c - a) + c; }, [c](V3 a) { return V3((c - a) + c); }, kAnywhere)));
}
TEST_F(VectorOps, ScalarTimesVectorAndVectorTimesScalar) {
  EXPECT_TRUE(check_cases<TestSpace>(
      ctx_, 105, kCases,
      cases_of<RightScalar, LeftVector, LeftScalar>([](auto s, auto v, auto k) { return s * v + v * k; },
                                                    [](double s, V3 v, double k) { return V3(s * v + v * k); },
                                                    kAnywhere)));
}
TEST_F(VectorOps, QuotientAwayFromAZeroDivisor) {
  EXPECT_TRUE(check_cases<TestSpace>(
      ctx_, 106, kCases,
      cases_of<LeftVector, RightScalar>([](auto v, auto s) { return v / s; }, [](V3 v, double s) { return V3(v / s); },
                                        [](const V3&, double s) { return std::abs(s) > 0.2; })));
}
TEST_F(VectorOps, Dot) {
  EXPECT_TRUE(check_cases<TestSpace>(ctx_, 107, kCases,
                                     cases_of<LeftVector, RightVector>([](auto a, auto b) { return expr::dot(a, b); },
                                                                       [](V3 a, V3 b) { return a.dot(b); }, kAnywhere)));
}
TEST_F(VectorOps, Cross) {
  EXPECT_TRUE(check_cases<TestSpace>(
      ctx_, 108, kCases,
      cases_of<LeftVector, RightVector>([](auto a, auto b) { return expr::cross(a, b); },
                                        [](V3 a, V3 b) { return V3(a.cross(b)); }, kAnywhere)));
}
// Cross with a constant on the left: the constant's (empty) columns drop out.
TEST_F(VectorOps, CrossWithAConstant) {
  const V3 c(-0.4, 0.9, 0.25);
  EXPECT_TRUE(check_cases<TestSpace>(ctx_, 109, kCases,
                                     cases_of<RightVector>([c](auto a) { return expr::cross(c, a); },
                                                           [c](V3 a) { return V3(c.cross(a)); }, kAnywhere)));
}
TEST_F(VectorOps, NormAwayFromZero) {
  EXPECT_TRUE(check_cases<TestSpace>(ctx_, 110, kCases,
                                     cases_of<LeftVector>([](auto a) { return expr::norm(a); },
                                                          [](V3 a) { return std::sqrt(a.x() * a.x() + a.y() * a.y() + a.z() * a.z()); },
                                                          [](V3 a) { return a.norm() > 0.1; })));
}
TEST_F(VectorOps, SquaredNorm) {
  EXPECT_TRUE(check_cases<TestSpace>(ctx_, 111, kCases,
                                     cases_of<RightVector>([](auto a) { return expr::squared_norm(a); },
                                                           [](V3 a) { return a.x() * a.x() + a.y() * a.y() + a.z() * a.z(); },
                                                           kAnywhere)));
}
TEST_F(VectorOps, NormalizedAwayFromZero) {
  EXPECT_TRUE(check_cases<TestSpace>(ctx_, 112, kCases,
                                     cases_of<RightVector>([](auto a) { return expr::normalized(a); },
                                                           [](V3 a) { return V3(a / std::sqrt(a.dot(a))); },
                                                           [](V3 a) { return a.norm() > 0.1; })));
}
// Norms of a longer vector: norm and normalized of [a; b] (6 entries).
TEST_F(VectorOps, NormalizedSixVector) {
  using V6 = Eigen::Matrix<double, 6, 1>;
  EXPECT_TRUE(check_cases<TestSpace>(
      ctx_, 113, kCases,
      cases_of<LeftVector, RightVector>([](auto a, auto b) { return expr::normalized(expr::stack(a, b)) * expr::norm(expr::stack(b, a)); },
                                        [](V3 a, V3 b) {
                                          V6 ab, ba;
                                          ab << a, b;
                                          ba << b, a;
                                          return V6(ab / ab.norm() * ba.norm());
                                        },
                                        [](V3 a, V3 b) { return a.squaredNorm() + b.squaredNorm() > 0.01; })));
}
// coordinate(v, i) with i drawn at run time, and x_of, y_of, z_of.
TEST_F(VectorOps, Coordinates) {
  EXPECT_TRUE(check_cases<TestSpace>(
      ctx_, 114, kCases,
      cases_of<LeftVector, RightVector>(
          [](auto a, auto b) { return expr::make_vector(expr::x_of(a), expr::y_of(b), expr::z_of(a)) * expr::coordinate(b, 2); },
          [](V3 a, V3 b) { return V3(V3(a.x(), b.y(), a.z()) * b.z()); }, kAnywhere)));
  // The index is a run-time value: every index of a 6-vector reads its own entry.
  Rng rng(115);
  for (int i = 0; i < 6; ++i) {
    const LeftVector a = LeftVector::random(rng);
    const RightVector b = RightVector::random(rng);
    const Point x = random_point(rng);
    Points::load(ctx_, x);
    const auto r = expr::coordinate(expr::stack(a.expression(), b.expression()), i).eval(ctx_);
    const auto whole = expr::stack(a.expression(), b.expression()).eval(ctx_);
    EXPECT_EQ(r.value, whole.value(i));
    EXPECT_EQ(r.jacobian, whole.jacobian.row(i));
    const double expected = i < 3 ? a.value<double>(x)(i) : b.value<double>(x)(i - 3);
    EXPECT_NEAR(r.value, expected, 1e-12);
  }
}
TEST_F(VectorOps, StackScalarOnVectorAndVectorOnScalar) {
  using V5 = Eigen::Matrix<double, 5, 1>;
  EXPECT_TRUE(check_cases<TestSpace>(
      ctx_, 116, kCases,
      cases_of<LeftScalar, RightVector>([](auto s, auto v) { return expr::stack(expr::stack(s, v), s); },
                                        [](double s, V3 v) {
                                          V5 e;
                                          e << s, v, s;
                                          return e;
                                        },
                                        kAnywhere)));
}
TEST_F(VectorOps, MakeVectorOfScalarsAndConstants) {
  EXPECT_TRUE(check_cases<TestSpace>(
      ctx_, 117, kCases,
      cases_of<RightScalar, LeftScalar>([](auto s, auto t) { return expr::make_vector(s, 0.5, t * s); },
                                        [](double s, double t) { return V3(s, 0.5, t * s); }, kAnywhere)));
}

}  // namespace
}  // namespace concerto::test
