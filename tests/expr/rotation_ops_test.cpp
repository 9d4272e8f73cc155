// Rotation expressions: principal rotations, rotation about an axis, the exponential map,
// composition, inverse, application to a vector, unit axes. Values against Eigen's
// AngleAxis and plain matrix products; Jacobians (angular velocity, base coordinates) and
// time derivatives against log(R(x + h) R(x - h)') / 2h, 1000 seeded random cases each.
#include <cmath>

#include <gtest/gtest.h>

#include "finite_difference.hpp"
#include "random_operands.hpp"

namespace concerto::test {
namespace {

constexpr int kCases = 1000;
using V3 = Eigen::Vector3d;
using M3 = Eigen::Matrix3d;

// A constant axis of random direction and length in [0.5, 2] (rotation_about normalizes it).
struct ConstantAxis {
  V3 axis;
  static ConstantAxis random(Rng& rng) {
    V3 v;
    do {
      v = V3(uniform(rng, -1, 1), uniform(rng, -1, 1), uniform(rng, -1, 1));
    } while (v.norm() < 0.25 || v.norm() > 1.0);
    return {v * 2.0};
  }
  [[nodiscard]] V3 expression() const { return axis; }  // a plain vector: rotation_about's constant-axis path
  template <class T>
  [[nodiscard]] V3 value(const PointOf<T>&) const {
    return axis;
  }
};

M3 angle_axis(double angle, const V3& axis) { return Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix(); }

class RotationOps : public ::testing::Test {
 protected:
  TestContext ctx_ = make_context();
};

TEST_F(RotationOps, RotX) {
  EXPECT_TRUE(check_cases<TestSpace>(ctx_, 201, kCases,
                                     cases_of<LeftScalar>([](auto a) { return expr::rot_x(a); },
                                                          [](double a) { return angle_axis(a, V3::UnitX()); }, kAnywhere)));
}
TEST_F(RotationOps, RotY) {
  EXPECT_TRUE(check_cases<TestSpace>(ctx_, 202, kCases,
                                     cases_of<RightScalar>([](auto a) { return expr::rot_y(a); },
                                                           [](double a) { return angle_axis(a, V3::UnitY()); }, kAnywhere)));
}
TEST_F(RotationOps, RotZ) {
  EXPECT_TRUE(check_cases<TestSpace>(ctx_, 203, kCases,
                                     cases_of<LeftScalar>([](auto a) { return expr::rot_z(a); },
                                                          [](double a) { return angle_axis(a, V3::UnitZ()); }, kAnywhere)));
}
TEST_F(RotationOps, RotationAboutAConstantAxis) {
  EXPECT_TRUE(check_cases<TestSpace>(
      ctx_, 204, kCases,
      cases_of<ConstantAxis, RightScalar>([](V3 axis, auto angle) { return expr::rotation_about(axis, angle); },
                                          [](V3 axis, double angle) { return angle_axis(angle, axis); }, kAnywhere)));
}
// The axis an expression too (normalized inside): its derivative enters through
// normalized() and the exponential map's left Jacobian. Axis length kept above 0.1.
TEST_F(RotationOps, RotationAboutAnExpressionAxis) {
  EXPECT_TRUE(check_cases<TestSpace>(
      ctx_, 205, kCases,
      cases_of<RightVector, LeftScalar>([](auto axis, auto angle) { return expr::rotation_about(axis, angle); },
                                        [](V3 axis, double angle) { return angle_axis(angle, axis); },
                                        [](V3 axis, double) { return axis.norm() > 0.1; })));
}
// Rotation vectors of length up to about 7 rad: past a half turn and a full turn too.
TEST_F(RotationOps, ExpMap) {
  EXPECT_TRUE(check_cases<TestSpace>(
      ctx_, 206, kCases,
      cases_of<LeftVector>([](auto v) { return expr::exp_map(v); },
                           [](V3 v) { return v.norm() == 0.0 ? M3(M3::Identity()) : angle_axis(v.norm(), v); },
                           kAnywhere)));
}
// Rotation vectors below 1e-3 rad, where so3 switches to its Taylor series.
TEST_F(RotationOps, ExpMapNearZero) {
  EXPECT_TRUE(check_cases<TestSpace>(
      ctx_, 207, kCases,
      cases_of<RightVector>([](auto v) { return expr::exp_map(2e-4 * v); },
                            [](V3 v) { return (2e-4 * v).norm() == 0.0 ? M3(M3::Identity()) : angle_axis((2e-4 * v).norm(), v); },
                            kAnywhere)));
}
TEST_F(RotationOps, ComposeByOperator) {
  EXPECT_TRUE(check_cases<TestSpace>(ctx_, 208, kCases,
                                     cases_of<LeftRotation, RightRotation>([](auto a, auto b) { return a * b; },
                                                                           [](M3 a, M3 b) { return M3(a * b); }, kAnywhere)));
}
TEST_F(RotationOps, ComposeByName) {
  EXPECT_TRUE(check_cases<TestSpace>(
      ctx_, 209, kCases,
      cases_of<RightRotation, LeftRotation>([](auto a, auto b) { return expr::compose(a, b); },
                                            [](M3 a, M3 b) { return M3(a * b); }, kAnywhere)));
}
// A constant rotation on either side.
TEST_F(RotationOps, ComposeWithConstants) {
  const M3 c = angle_axis(0.7, V3(1, -2, 0.5));
  EXPECT_TRUE(check_cases<TestSpace>(ctx_, 210, kCases,
                                     cases_of<LeftRotation>(
                                         [c](auto a) { return expr::constant_rotation(c) * a * expr::constant_rotation(c.transpose()); },
                                         [c](M3 a) { return M3(c * a * c.transpose()); }, kAnywhere)));
}
TEST_F(RotationOps, Inverse) {
  EXPECT_TRUE(check_cases<TestSpace>(ctx_, 211, kCases,
                                     cases_of<RightRotation>([](auto a) { return expr::inverse(a); },
                                                             [](M3 a) { return M3(a.transpose()); }, kAnywhere)));
}
TEST_F(RotationOps, ApplyByOperator) {
  EXPECT_TRUE(check_cases<TestSpace>(ctx_, 212, kCases,
                                     cases_of<LeftRotation, RightVector>([](auto r, auto v) { return r * v; },
                                                                         [](M3 r, V3 v) { return V3(r * v); }, kAnywhere)));
}
TEST_F(RotationOps, ApplyByNameToAConstant) {
  const V3 c(0.2, -0.7, 1.1);
  EXPECT_TRUE(check_cases<TestSpace>(ctx_, 213, kCases,
                                     cases_of<RightRotation>([c](auto r) { return expr::apply(r, c); },
                                                             [c](M3 r) { return V3(r * c); }, kAnywhere)));
}
TEST_F(RotationOps, UnitAxes) {
  EXPECT_TRUE(check_cases<TestSpace>(
      ctx_, 214, kCases,
      cases_of<LeftRotation, RightRotation>(
          [](auto a, auto b) { return expr::stack(expr::unit_x(a), expr::stack(expr::unit_y(b), expr::unit_z(a))); },
          [](M3 a, M3 b) {
            Eigen::Matrix<double, 9, 1> e;
            e << a.col(0), b.col(1), a.col(2);
            return e;
          },
          kAnywhere)));
}

// The checker's rotation rule: a node reporting its angular velocity in body coordinates
// (R' w instead of w) must be rejected.
template <class A>
struct BodyVelocityRotation {
  static constexpr bool kIsExpression = true;
  using Operands = expr::Operands<A>;
  using Kind = expr::Rotation;
  using Cols = expr::ColsOf<A>;
  A a;
  template <class Context>
  [[nodiscard]] expr::Result<Kind, Cols> eval(const Context& ctx) const noexcept {
    auto r = a.eval(ctx);
    r.jacobian = (r.value.transpose() * r.jacobian).eval();
    return r;
  }
};
TEST_F(RotationOps, TheCheckerRejectsBodyCoordinates) {
  EXPECT_FALSE(check_cases<TestSpace>(ctx_, 215, 10,
                                      cases_of<LeftRotation>([](auto a) { return BodyVelocityRotation<decltype(a)>{a}; },
                                                             [](M3 a) { return a; }, kAnywhere)));
}

}  // namespace
}  // namespace concerto::test
