// Joint limits as the hard bounds of one cycle (DESIGN.md section 3): the position,
// velocity and acceleration windows intersected, braking when they miss, a joint just
// outside its range (no further outward motion, a recovery task, never a slam back), the
// hard threshold, invalid input.
#include <cmath>

#include <gtest/gtest.h>

#include "concerto/task/joint_limits.hpp"

namespace concerto::test {
namespace {

using Limits = task::JointLimits<1>;
using Bounds = task::JointVelocityBounds<1>;
using V1 = Eigen::Matrix<double, 1, 1>;

Limits one_joint() {
  Limits l;
  l.position_min << -1.0;
  l.position_max << 1.0;
  l.velocity_max << 2.0;
  l.acceleration_max << 10.0;
  l.position_gain = 10.0;
  l.recovery_gain = 1.0;
  l.hard_margin = 0.05;
  return l;
}

Bounds bounds_at(double q, double qdot, double dt = 0.001) {
  Bounds b;
  EXPECT_EQ(task::joint_velocity_bounds(one_joint(), V1(q), V1(qdot), dt, b), task::JointLimitStatus::kOk);
  return b;
}

TEST(JointLimits, WindowsIntersect) {
  ASSERT_EQ(one_joint().check(), task::JointLimitsCheck::kOk);
  // Mid-range at rest: the acceleration window (+-0.01) is the tightest.
  Bounds b = bounds_at(0.0, 0.0);
  EXPECT_DOUBLE_EQ(b.lower[0], -0.01);
  EXPECT_DOUBLE_EQ(b.upper[0], 0.01);
  EXPECT_EQ(b.outside_count, 0);
  // Cruising at 1.5 rad/s: velocity limit 2 above, acceleration below.
  b = bounds_at(0.0, 1.5, 0.1);
  EXPECT_DOUBLE_EQ(b.lower[0], 0.5);
  EXPECT_DOUBLE_EQ(b.upper[0], 2.0);
  // 0.05 rad from the upper limit: at most K * 0.05 = 0.5 rad/s toward it.
  b = bounds_at(0.95, 0.4, 0.1);
  EXPECT_NEAR(b.upper[0], 0.5, 1e-12);
  EXPECT_NEAR(b.lower[0], -0.6, 1e-12);
}

// Too fast toward the limit to stop within the position window: the bounds become the
// hardest braking the acceleration limit allows, never a jump below it.
TEST(JointLimits, BrakesWhenTheWindowsMiss) {
  const Bounds b = bounds_at(0.99, 1.0);  // allowed 0.1 rad/s, the drive can only reach 0.99
  EXPECT_DOUBLE_EQ(b.lower[0], 0.99);
  EXPECT_DOUBLE_EQ(b.upper[0], 0.99);
  const Bounds below = bounds_at(-0.99, -1.0);
  EXPECT_DOUBLE_EQ(below.lower[0], -0.99);
  EXPECT_DOUBLE_EQ(below.upper[0], -0.99);
}

// 0.02 rad beyond the upper limit, at rest: no outward motion, the inward motion within the
// acceleration window, and a recovery velocity of recovery_gain * 0.02 inward.
TEST(JointLimits, JustOutsideRecoversWithoutASlam) {
  const Bounds b = bounds_at(1.02, 0.0);
  EXPECT_EQ(b.upper[0], 0.0);
  EXPECT_DOUBLE_EQ(b.lower[0], -0.01);  // the acceleration limit, not K * 0.02 = 0.2
  EXPECT_TRUE(b.outside(0));
  EXPECT_EQ(b.outside_count, 1);
  EXPECT_NEAR(b.recovery_velocity[0], -0.02, 1e-15);
  // Still moving outward at 0.5 rad/s: brakes at the acceleration limit first.
  const Bounds moving = bounds_at(1.02, 0.5);
  EXPECT_DOUBLE_EQ(moving.lower[0], 0.49);
  EXPECT_DOUBLE_EQ(moving.upper[0], 0.49);
  const Bounds low = bounds_at(-1.03, 0.0);
  EXPECT_EQ(low.lower[0], 0.0);
  EXPECT_NEAR(low.recovery_velocity[0], 0.03, 1e-15);
}

TEST(JointLimits, HardThresholdAndInvalidInput) {
  Bounds b;
  EXPECT_EQ(task::joint_velocity_bounds(one_joint(), V1(1.06), V1(0.0), 0.001, b),
            task::JointLimitStatus::kBeyondHardLimit);
  EXPECT_EQ(b.upper[0], 0.0);  // still filled in for the safe stop
  EXPECT_EQ(task::joint_velocity_bounds(one_joint(), V1(1.04), V1(0.0), 0.001, b), task::JointLimitStatus::kOk);
  EXPECT_EQ(task::joint_velocity_bounds(one_joint(), V1(std::nan("")), V1(0.0), 0.001, b),
            task::JointLimitStatus::kInvalidInput);
  EXPECT_EQ(task::joint_velocity_bounds(one_joint(), V1(0.0), V1(INFINITY), 0.001, b),
            task::JointLimitStatus::kInvalidInput);
  EXPECT_EQ(task::joint_velocity_bounds(one_joint(), V1(0.0), V1(0.0), 0.0, b), task::JointLimitStatus::kInvalidInput);
  Limits bad = one_joint();
  bad.velocity_max << 0.0;
  EXPECT_EQ(bad.check(), task::JointLimitsCheck::kInvalid);
  bad = one_joint();
  bad.position_min << 2.0;
  EXPECT_EQ(bad.check(), task::JointLimitsCheck::kInvalid);
}

// A continuous joint (a chain table's or a URDF's: lower -inf, upper +inf) has no position
// window: its bounds are the velocity and acceleration windows wherever it is, never a NaN,
// and it is never outside. An infinity on the wrong side, or NaN, is still invalid.
TEST(JointLimits, ContinuousJointHasNoPositionWindow) {
  Limits l = one_joint();
  l.position_min << -INFINITY;
  l.position_max << INFINITY;
  ASSERT_EQ(l.check(), task::JointLimitsCheck::kOk);
  for (const double q : {0.0, 1e3, -1e6}) {
    Bounds b;
    ASSERT_EQ(task::joint_velocity_bounds(l, V1(q), V1(1.5), 0.1, b), task::JointLimitStatus::kOk) << q;
    EXPECT_DOUBLE_EQ(b.lower[0], 0.5);  // acceleration: 1.5 - 10 * 0.1
    EXPECT_DOUBLE_EQ(b.upper[0], 2.0);  // velocity
    EXPECT_EQ(b.outside_count, 0);
    EXPECT_EQ(b.recovery_velocity[0], 0.0);
  }
  Limits one_sided = one_joint();
  one_sided.position_max << INFINITY;
  EXPECT_EQ(one_sided.check(), task::JointLimitsCheck::kOk);
  Limits bad = l;
  bad.position_min << INFINITY;
  EXPECT_EQ(bad.check(), task::JointLimitsCheck::kInvalid);
  bad = l;
  bad.position_max << -INFINITY;
  EXPECT_EQ(bad.check(), task::JointLimitsCheck::kInvalid);
  bad = l;
  bad.position_min << std::nan("");
  EXPECT_EQ(bad.check(), task::JointLimitsCheck::kInvalid);
  bad = l;
  bad.velocity_max << INFINITY;  // velocity and acceleration limits stay finite
  EXPECT_EQ(bad.check(), task::JointLimitsCheck::kInvalid);
}

// Driven at full speed toward the limit and integrated with the commanded velocity at the
// upper bound every cycle, a joint stops inside its range, never beyond it, and never
// changes velocity by more than a dt in one cycle.
TEST(JointLimits, FullSpeedApproachStopsInside) {
  const Limits limits = one_joint();
  const double dt = 0.001;
  double q = 0.0, qdot = 0.0;
  Bounds b;
  for (int k = 0; k < 3000; ++k) {
    ASSERT_EQ(task::joint_velocity_bounds(limits, V1(q), V1(qdot), dt, b), task::JointLimitStatus::kOk);
    const double next = b.upper[0];  // the most outward command allowed
    ASSERT_LE(std::abs(next - qdot), 10.0 * dt + 1e-12) << k;
    qdot = next;
    q += qdot * dt;
    ASSERT_LE(q, 1.0 + 1e-9) << k;
  }
  EXPECT_NEAR(q, 1.0, 1e-3);
  EXPECT_NEAR(qdot, 0.0, 1e-2);
}

}  // namespace
}  // namespace concerto::test
