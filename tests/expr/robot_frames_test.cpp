// The robot leaves flange<G>() and link_frame<G>(k) of the KUKA iiwa14 and LWR4, alone and
// inside expressions that mix both robots, feature variables and time. Values against
// forward kinematics written out from the URDF joint tables (Eigen AngleAxis, not
// ChainKinematics); Jacobians against central differences over every joint of both
// robots, the feature variables and time, 1000 seeded random configurations each.
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "finite_difference.hpp"
#include "random_operands.hpp"

namespace concerto::test {
namespace {

constexpr int kCases = 1000;
using V3 = Eigen::Vector3d;
using M3 = Eigen::Matrix3d;
using V6 = Eigen::Matrix<double, 6, 1>;
constexpr auto kSame = [](auto e) { return e; };
constexpr auto kSameValue = [](const Frame& f) { return f; };

class RobotFrames : public ::testing::Test {
 protected:
  TestContext ctx_ = make_context();
};

TEST_F(RobotFrames, IiwaFlange) {
  EXPECT_TRUE(check_cases<TestSpace>(ctx_, 501, kCases, cases_of<IiwaFlange>(kSame, kSameValue, kAnywhere)));
}
TEST_F(RobotFrames, LwrFlange) {
  EXPECT_TRUE(check_cases<TestSpace>(ctx_, 502, kCases, cases_of<LwrFlange>(kSame, kSameValue, kAnywhere)));
}
// Every link is drawn (the link index is a run-time value); a link frame moves with the
// joints up to its own only, which the difference over all 14 joints checks.
TEST_F(RobotFrames, IiwaLinkFrames) {
  EXPECT_TRUE(check_cases<TestSpace>(ctx_, 503, kCases, cases_of<IiwaLink>(kSame, kSameValue, kAnywhere)));
}
TEST_F(RobotFrames, LwrLinkFrames) {
  EXPECT_TRUE(check_cases<TestSpace>(ctx_, 504, kCases, cases_of<LwrLink>(kSame, kSameValue, kAnywhere)));
}
// Each link index of both robots, explicitly (the random tests draw them).
TEST_F(RobotFrames, EveryLinkOfBothRobots) {
  Rng rng(511);
  for (int n = 0; n < 20; ++n) {
    const Point x = random_point(rng);
    Points::load(ctx_, x);
    for (int k = 0; k < 7; ++k) {
      const IiwaLink iiwa{k};
      const LwrLink lwr{k};
      EXPECT_TRUE(values_agree<expr::FrameKind>(iiwa.expression().eval(ctx_).value, iiwa.value<double>(x), {1e-12, 0.0}))
          << "iiwa link " << k;
      EXPECT_TRUE(values_agree<expr::FrameKind>(lwr.expression().eval(ctx_).value, lwr.value<double>(x), {1e-12, 0.0}))
          << "lwr link " << k;
    }
  }
}
// The iiwa's flange is link 7 moved 0.035 m along its z; the LWR4's flange is link 7.
TEST_F(RobotFrames, FlangeAndLastLink) {
  Rng rng(505);
  for (int n = 0; n < 100; ++n) {
    Points::load(ctx_, random_point(rng));
    const auto iiwa_flange = expr::flange<Iiwa>().eval(ctx_);
    const auto iiwa_last = expr::link_frame<Iiwa>(6).eval(ctx_);
    EXPECT_TRUE(agree(iiwa_flange.value.rotation, iiwa_last.value.rotation, {1e-14, 0.0}));
    EXPECT_TRUE(agree(iiwa_flange.value.origin, V3(iiwa_last.value.origin + 0.035 * iiwa_last.value.rotation.col(2)),
                      {1e-14, 0.0}));
    const auto lwr_flange = expr::flange<Lwr>().eval(ctx_);
    const auto lwr_last = expr::link_frame<Lwr>(6).eval(ctx_);
    EXPECT_TRUE(agree(lwr_flange.value.origin, lwr_last.value.origin, {1e-14, 0.0}));
    EXPECT_TRUE(agree(lwr_flange.jacobian, lwr_last.jacobian, {1e-14, 0.0}));
  }
}
// The pose of one robot's flange relative to the other's: 14 joint columns.
TEST_F(RobotFrames, PoseDifferenceBetweenTheRobots) {
  EXPECT_TRUE(check_cases<TestSpace>(
      ctx_, 506, kCases,
      cases_of<IiwaFlange, LwrFlange>([](auto a, auto b) { return expr::pose_difference(a, b); },
                                      [](Frame a, Frame b) {
                                        V6 d;
                                        d << b.origin - a.origin, rotation_vector<double>(b.rotation * a.rotation.transpose());
                                        return d;
                                      },
                                      [](Frame a, Frame b) {
                                        return rotation_vector<double>(b.rotation * a.rotation.transpose()).norm() <
                                               std::numbers::pi - 0.05;
                                      })));
}
// A link of one robot against the other's flange, in the first's coordinates.
TEST_F(RobotFrames, OrientationOfALinkRelativeToTheOtherFlange) {
  EXPECT_TRUE(check_cases<TestSpace>(
      ctx_, 507, kCases,
      cases_of<LwrLink, IiwaFlange>(
          [](auto a, auto b) { return expr::orientation_difference(expr::rotation(a), expr::rotation(b)); },
          [](Frame a, Frame b) { return rotation_vector<double>(a.rotation.transpose() * b.rotation); },
          [](Frame a, Frame b) {
            return rotation_vector<double>(a.rotation.transpose() * b.rotation).norm() < std::numbers::pi - 0.05;
          })));
}
// A tool point that moves with feature variables and time, carried by the flange, and
// the distance from it to a link of the other robot.
TEST_F(RobotFrames, ToolPointAndDistanceToTheOtherRobot) {
  EXPECT_TRUE(check_cases<TestSpace>(
      ctx_, 508, kCases,
      cases_of<IiwaFlange, RightVector, LwrLink>(
          [](auto f, auto p, auto l) { return expr::stack(f * p, expr::norm(f * p - expr::origin(l))); },
          [](Frame f, V3 p, Frame l) {
            Eigen::Vector4d e;
            e << f.origin + f.rotation * p, (f.origin + f.rotation * p - l.origin).norm();
            return e;
          },
          [](Frame f, V3 p, Frame l) { return (f.origin + f.rotation * p - l.origin).norm() > 0.1; })));
}
// A frame of feature variables and time hung from the flange, and the tool's z axis.
TEST_F(RobotFrames, FrameOnTheFlange) {
  EXPECT_TRUE(check_cases<TestSpace>(
      ctx_, 509, kCases,
      cases_of<LwrFlange, LeftFrame>([](auto f, auto t) { return expr::make_frame(expr::rotation(f * t), expr::unit_z(f * t)); },
                                     [](Frame f, Frame t) { return Frame{f.rotation * t.rotation, f.rotation * t.rotation.col(2)}; },
                                     kAnywhere)));
}
// Inverse of a link frame times the other robot's flange: the flange seen from the link.
TEST_F(RobotFrames, FlangeSeenFromTheOtherRobotsLink) {
  EXPECT_TRUE(check_cases<TestSpace>(
      ctx_, 510, kCases,
      cases_of<IiwaLink, LwrFlange>([](auto l, auto f) { return expr::inverse(l) * f; },
                                    [](Frame l, Frame f) {
                                      return Frame{l.rotation.transpose() * f.rotation, l.rotation.transpose() * (f.origin - l.origin)};
                                    }, kAnywhere)));
}

}  // namespace
}  // namespace concerto::test
