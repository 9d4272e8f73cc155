// Frame expressions: make_frame, composition, inverse, application to a point, origin,
// rotation and unit axes. Values against frame algebra written out by hand; Jacobians
// (twist [v; w] of the origin, base coordinates) and time derivatives against
// [p(x + h) - p(x - h); log(R(x + h) R(x - h)')] / 2h, 1000 seeded random cases each.
#include <gtest/gtest.h>

#include "finite_difference.hpp"
#include "random_operands.hpp"

namespace concerto::test {
namespace {

constexpr int kCases = 1000;
using V3 = Eigen::Vector3d;
using M3 = Eigen::Matrix3d;

class FrameOps : public ::testing::Test {
 protected:
  TestContext ctx_ = make_context();
};

TEST_F(FrameOps, MakeFrame) {
  EXPECT_TRUE(check_cases<TestSpace>(ctx_, 301, kCases,
                                     cases_of<LeftRotation, RightVector>([](auto r, auto p) { return expr::make_frame(r, p); },
                                                                         [](M3 r, V3 p) { return Frame{r, p}; }, kAnywhere)));
}
// A constant origin or a constant rotation: one half of the twist is then zero.
TEST_F(FrameOps, MakeFrameWithAConstantPart) {
  const V3 p(0.1, 0.2, -0.3);
  const M3 r = Eigen::AngleAxisd(1.1, V3(0.3, 0.4, -0.2).normalized()).toRotationMatrix();
  EXPECT_TRUE(check_cases<TestSpace>(
      ctx_, 302, kCases,
      cases_of<RightRotation, LeftVector>(
          [p, r](auto rot, auto v) { return expr::make_frame(rot, p) * expr::make_frame(expr::constant_rotation(r), v); },
          [p, r](M3 rot, V3 v) { return Frame{rot * r, p + rot * v}; }, kAnywhere)));
}
TEST_F(FrameOps, ComposeByOperator) {
  EXPECT_TRUE(check_cases<TestSpace>(
      ctx_, 303, kCases,
      cases_of<LeftFrame, RightFrame>([](auto a, auto b) { return a * b; },
                                      [](Frame a, Frame b) { return Frame{a.rotation * b.rotation, a.origin + a.rotation * b.origin}; },
                                      kAnywhere)));
}
TEST_F(FrameOps, ComposeByName) {
  EXPECT_TRUE(check_cases<TestSpace>(
      ctx_, 304, kCases,
      cases_of<RightFrame, LeftFrame>([](auto a, auto b) { return expr::compose(a, b); },
                                      [](Frame a, Frame b) { return Frame{a.rotation * b.rotation, a.origin + a.rotation * b.origin}; },
                                      kAnywhere)));
}
TEST_F(FrameOps, Inverse) {
  EXPECT_TRUE(check_cases<TestSpace>(ctx_, 305, kCases,
                                     cases_of<LeftFrame>([](auto a) { return expr::inverse(a); },
                                                         [](Frame a) { return Frame{a.rotation.transpose(), -a.rotation.transpose() * a.origin}; },
                                                         kAnywhere)));
}
// T^-1 T is the identity with zero twist whatever T does.
TEST_F(FrameOps, InverseTimesItselfIsConstant) {
  EXPECT_TRUE(check_cases<TestSpace>(ctx_, 306, kCases,
                                     cases_of<RightFrame>([](auto a) { return expr::inverse(a) * a; },
                                                          [](Frame) { return Frame{}; }, kAnywhere)));
}
TEST_F(FrameOps, ApplyByOperator) {
  EXPECT_TRUE(check_cases<TestSpace>(ctx_, 307, kCases,
                                     cases_of<LeftFrame, RightVector>([](auto f, auto v) { return f * v; },
                                                                      [](Frame f, V3 v) { return V3(f.origin + f.rotation * v); },
                                                                      kAnywhere)));
}
TEST_F(FrameOps, ApplyByNameToAConstantPoint) {
  const V3 c(-0.5, 0.25, 0.8);
  EXPECT_TRUE(check_cases<TestSpace>(ctx_, 308, kCases,
                                     cases_of<RightFrame>([c](auto f) { return expr::apply(f, c); },
                                                          [c](Frame f) { return V3(f.origin + f.rotation * c); }, kAnywhere)));
}
TEST_F(FrameOps, Origin) {
  EXPECT_TRUE(check_cases<TestSpace>(ctx_, 309, kCases,
                                     cases_of<LeftFrame, RightFrame>([](auto a, auto b) { return expr::origin(a * b); },
                                                                     [](Frame a, Frame b) { return V3(a.origin + a.rotation * b.origin); },
                                                                     kAnywhere)));
}
TEST_F(FrameOps, Rotation) {
  EXPECT_TRUE(check_cases<TestSpace>(ctx_, 310, kCases,
                                     cases_of<LeftFrame, RightFrame>([](auto a, auto b) { return expr::rotation(a * b); },
                                                                     [](Frame a, Frame b) { return M3(a.rotation * b.rotation); },
                                                                     kAnywhere)));
}
TEST_F(FrameOps, UnitAxes) {
  EXPECT_TRUE(check_cases<TestSpace>(
      ctx_, 311, kCases,
      cases_of<LeftFrame, RightFrame>(
          [](auto a, auto b) { return expr::stack(expr::unit_x(b), expr::stack(expr::unit_y(a), expr::unit_z(b))); },
          [](Frame a, Frame b) {
            Eigen::Matrix<double, 9, 1> e;
            e << b.rotation.col(0), a.rotation.col(1), b.rotation.col(2);
            return e;
          },
          kAnywhere)));
}

}  // namespace
}  // namespace concerto::test
