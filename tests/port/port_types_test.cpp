// The port data types: which samples the controller may use, and the wrench convention's
// change of coordinates and of reference point.
#include <cmath>
#include <limits>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "concerto/port/joint_command.hpp"
#include "concerto/port/joint_state.hpp"
#include "concerto/core/periodic_schedule.hpp"
#include "concerto/port/wrench.hpp"

namespace concerto {
namespace {

constexpr std::int64_t kMs = 1'000'000;

JointState<7> good_state() {
  JointState<7> s;
  for (int i = 0; i < 7; ++i) s.position[static_cast<std::size_t>(i)] = 0.1 * i;
  s.fields = kJointPosition | kJointTorque;
  s.stamp_ns = 100 * kMs;
  s.valid = true;
  return s;
}

TEST(JointState, AcceptsAFreshFiniteSample) { EXPECT_EQ(good_state().check(101 * kMs, 5 * kMs), SampleStatus::kOk); }

TEST(JointState, RejectsInvalidOrPositionlessSamples) {
  JointState<7> s = good_state();
  s.valid = false;
  EXPECT_EQ(s.check(101 * kMs, 5 * kMs), SampleStatus::kInvalid);
  s = good_state();
  s.fields = kJointTorque;
  EXPECT_EQ(s.check(101 * kMs, 5 * kMs), SampleStatus::kInvalid);
}

TEST(JointState, RejectsNonFiniteValuesOnlyInFilledFields) {
  JointState<7> s = good_state();
  s.position[3] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(s.check(101 * kMs, 5 * kMs), SampleStatus::kNotFinite);
  s = good_state();
  s.torque[6] = std::numeric_limits<double>::infinity();
  EXPECT_EQ(s.check(101 * kMs, 5 * kMs), SampleStatus::kNotFinite);
  s = good_state();
  s.velocity[0] = std::numeric_limits<double>::quiet_NaN();  // velocity not filled in: unused
  EXPECT_EQ(s.check(101 * kMs, 5 * kMs), SampleStatus::kOk);
  s.fields |= kJointVelocity;
  EXPECT_EQ(s.check(101 * kMs, 5 * kMs), SampleStatus::kNotFinite);
  s = good_state();
  s.commanded_position[2] = std::numeric_limits<double>::infinity();
  EXPECT_EQ(s.check(101 * kMs, 5 * kMs), SampleStatus::kOk) << "not reported: unused";
  s.fields |= kJointCommandedPosition;
  EXPECT_EQ(s.check(101 * kMs, 5 * kMs), SampleStatus::kNotFinite);
}

TEST(JointState, RejectsStaleAndFutureSamples) {
  const JointState<7> s = good_state();
  EXPECT_EQ(s.check(105 * kMs, 5 * kMs), SampleStatus::kOk);
  EXPECT_EQ(s.check(105 * kMs + 1, 5 * kMs), SampleStatus::kStale);
  EXPECT_EQ(s.check(99 * kMs, 5 * kMs), SampleStatus::kStale);
}

// The age is now - stamp, which overflows a signed 64-bit difference for stamps far in the
// past (a corrupt or uninitialized stamp of INT64_MIN looked fresh: the difference wrapped
// negative). Ages are exact over the whole range of both clocks.
TEST(JointState, AStampAtTheEndsOfTheClockRangeIsNotFresh) {
  constexpr std::int64_t kMin = std::numeric_limits<std::int64_t>::min();
  constexpr std::int64_t kMax = std::numeric_limits<std::int64_t>::max();
  JointState<7> s = good_state();
  s.stamp_ns = kMin;
  EXPECT_EQ(s.check(1'000'000'000, 5 * kMs), SampleStatus::kStale);
  EXPECT_EQ(s.check(0, 5 * kMs), SampleStatus::kStale);
  EXPECT_EQ(s.check(kMax, kMax), SampleStatus::kStale) << "an age of 2^64 - 1 ns is above any limit";
  EXPECT_EQ(s.check(kMin + 5 * kMs, 5 * kMs), SampleStatus::kOk) << "exactly the limit old";
  EXPECT_EQ(s.check(kMin + 5 * kMs + 1, 5 * kMs), SampleStatus::kStale);
  s.stamp_ns = kMax;
  EXPECT_EQ(s.check(kMin, 5 * kMs), SampleStatus::kStale) << "stamped in the future";
  EXPECT_EQ(s.check(kMax, 0), SampleStatus::kOk) << "age 0";
  s.stamp_ns = kMax - 5 * kMs;
  EXPECT_EQ(s.check(kMax, 5 * kMs), SampleStatus::kOk);
  EXPECT_FALSE(is_fresh(0, 0, -1)) << "a negative age limit accepts nothing";
  EXPECT_FALSE(is_fresh(kMin, kMax, kMax));
  Wrench w;
  w.valid = true;
  w.stamp_ns = kMin;
  EXPECT_EQ(w.check(1'000'000'000, 5 * kMs), SampleStatus::kStale);
}

// Absolute deadlines a period apart; more than a period behind is one missed period and a
// restart from then, never a burst of catch-up deadlines.
TEST(PeriodicSchedule, KeepsAbsoluteDeadlinesAndRestartsAfterAMiss) {
  PeriodicSchedule s(kMs);
  s.start(10 * kMs);
  EXPECT_EQ(s.deadline_ns(), 11 * kMs);
  s.next();  // met late (at 11.9 ms): the next deadline does not move with the lateness
  EXPECT_EQ(s.deadline_ns(), 12 * kMs);
  EXPECT_FALSE(s.behind(13 * kMs));  // exactly one period behind is still on schedule
  EXPECT_TRUE(s.behind(13 * kMs + 1));
  s.restart(15 * kMs + 300);
  s.next();
  EXPECT_EQ(s.deadline_ns(), 16 * kMs + 300);
  EXPECT_EQ(s.missed(), 1u);
  s.set_period(2 * kMs);
  s.next();
  EXPECT_EQ(s.deadline_ns(), 18 * kMs + 300);
  s.set_deadline(5 * kMs);
  EXPECT_EQ(s.deadline_ns(), 5 * kMs);
  EXPECT_EQ(s.period_ns(), 2 * kMs);
}

TEST(JointCommand, DefaultsToNoMotion) {
  const JointCommand<7> c;
  EXPECT_EQ(c.mode, CommandMode::kNone);
  for (double p : c.position) EXPECT_EQ(p, 0.0);
}

TEST(Wrench, ChecksValidityFinitenessAndAge) {
  Wrench w;
  w.force = {1, 2, 3};
  w.stamp_ns = 10 * kMs;
  EXPECT_EQ(w.check(10 * kMs, kMs), SampleStatus::kInvalid);
  w.valid = true;
  EXPECT_EQ(w.check(10 * kMs, kMs), SampleStatus::kOk);
  EXPECT_EQ(w.check(12 * kMs, kMs), SampleStatus::kStale);
  w.torque.y() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(w.check(10 * kMs, kMs), SampleStatus::kNotFinite);
}

TEST(Wrench, InBaseRotatesForceAndTorque) {
  Wrench w;
  w.force = {1.0, 0.0, 0.0};   // along flange x
  w.torque = {0.0, 0.0, 2.0};  // about flange z
  // Flange turned +90 degrees about base z: flange x is base y.
  const Eigen::Matrix3d r = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Wrench b = w.in_base(r);
  EXPECT_NEAR(b.force.x(), 0.0, 1e-15);
  EXPECT_NEAR(b.force.y(), 1.0, 1e-15);
  EXPECT_NEAR(b.torque.z(), 2.0, 1e-15);
}

TEST(Wrench, AboutPointKeepsThePowerOfAnyTwist) {
  // The power w . twist is the same whichever reference point both are taken about:
  // the twist's linear part moves as v_B = v_A + omega x (B - A).
  Wrench w;
  w.force = {3.0, -1.0, 2.0};
  w.torque = {0.5, 0.2, -0.7};
  const Eigen::Vector3d offset(0.1, -0.3, 0.25);
  const Eigen::Vector3d v_a(0.2, 0.1, -0.4), omega(-0.3, 0.8, 0.5);
  const Eigen::Vector3d v_b = v_a + omega.cross(offset);
  const Wrench moved = w.about_point(offset);
  EXPECT_NEAR(w.force.dot(v_a) + w.torque.dot(omega), moved.force.dot(v_b) + moved.torque.dot(omega), 1e-14);
  EXPECT_EQ(moved.force, w.force);
}

}  // namespace
}  // namespace concerto
