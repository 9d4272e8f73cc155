// Synchronized joint-space motions: the duration in closed form, all joints finishing
// together on the straight line, every joint within its own limits in the nominal and the
// discrete-time (progress command) motion, zero motions and invalid input.
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <utility>

#include <Eigen/Core>
#include <gtest/gtest.h>

#include "concerto/skill/synchronized_joint_profile.hpp"

namespace concerto::skill {
namespace {

constexpr double kDt = 1e-3;  // s
constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

using Profile2 = SynchronizedJointProfile<2>;
using Profile7 = SynchronizedJointProfile<7>;
using Vec2 = Profile2::Vector;
using Vec7 = Profile7::Vector;

static_assert(noexcept(Profile7(std::declval<const Vec7&>(), std::declval<const Vec7&>(), std::declval<const Vec7&>(),
                                std::declval<const Vec7&>())));
static_assert(noexcept(std::declval<const Profile7&>().position(0.0)));
static_assert(noexcept(std::declval<const Profile7&>().next_chidot(0.0, 0.0, kDt)));

// Rest-to-rest time-optimal duration of one joint alone (closed form, independent of the
// class): d / v + v / a if v^2 / a < d, else 2 sqrt(d / a).
double single_joint_duration(double d, double v, double a) {
  d = std::abs(d);
  if (d == 0.0) return 0.0;
  return v * v / a < d ? d / v + v / a : 2.0 * std::sqrt(d / a);
}

// Joint 0: 1 rad at 1 rad/s, 1 rad/s^2 alone takes 2 s. Joint 1: -2 rad at 0.5 rad/s,
// 2 rad/s^2 alone takes 4 + 0.25 = 4.25 s. Joint 1 binds both chi-limits (V = 0.25 /s,
// A = 1 /s^2), so the slowest joint's 4.25 s is the duration.
TEST(SynchronizedJointProfile, TheSlowestJointSetsTheDuration) {
  const Profile2 p(Vec2(0.5, 1.0), Vec2(1.5, -1.0), Vec2(1.0, 0.5), Vec2(1.0, 2.0));
  ASSERT_EQ(p.status(), ProfileStatus::kOk);
  EXPECT_NEAR(p.duration(), 4.25, 1e-12);
  EXPECT_NEAR(p.duration(), single_joint_duration(-2.0, 0.5, 2.0), 1e-12);
  EXPECT_NEAR(p.chi_profile().chidot_limit(), 0.25, 1e-15);
  EXPECT_NEAR(p.chi_profile().chiddot_limit(), 1.0, 1e-15);
  const Vec2 cruise = p.velocity(2.0);
  EXPECT_NEAR(cruise[0], 0.25, 1e-15);  // scaled down from its own 1 rad/s
  EXPECT_NEAR(cruise[1], -0.5, 1e-15);  // at its limit
  const Vec2 ramp = p.acceleration(0.1);
  EXPECT_NEAR(ramp[0], 1.0, 1e-15);
  EXPECT_NEAR(ramp[1], -2.0, 1e-15);
  EXPECT_EQ(p.position(0.0), Vec2(0.5, 1.0));
  EXPECT_EQ(p.position(p.duration()), Vec2(1.5, -1.0));
  EXPECT_EQ(p.position(10.0), Vec2(1.5, -1.0));
  EXPECT_NEAR(p.position(p.duration() / 2.0)[0], 1.0, 1e-14);
  EXPECT_NEAR(p.position(p.duration() / 2.0)[1], 0.0, 1e-14);
}

// V from joint 0 (1 rad at 0.5 rad/s, 10 rad/s^2: alone 2.05 s), A from joint 1 (1 rad at
// 10 rad/s, 0.5 rad/s^2: alone triangular, 2 sqrt(2) = 2.83 s). One shared shape with
// V = 0.5 /s, A = 0.5 /s^2 takes 1/V + V/A = 3 s: longer than either alone.
TEST(SynchronizedJointProfile, LimitsFromDifferentJointsCombine) {
  const Profile2 p(Vec2::Zero(), Vec2(1.0, 1.0), Vec2(0.5, 10.0), Vec2(10.0, 0.5));
  ASSERT_TRUE(p.valid());
  EXPECT_NEAR(p.duration(), 3.0, 1e-12);
  EXPECT_GT(p.duration(), single_joint_duration(1.0, 0.5, 10.0));
  EXPECT_GT(p.duration(), single_joint_duration(1.0, 10.0, 0.5));
  EXPECT_NEAR(p.velocity(1.5)[0], 0.5, 1e-15);      // joint 0 at its velocity limit
  EXPECT_NEAR(p.acceleration(0.5)[1], 0.5, 1e-15);  // joint 1 at its acceleration limit
}

struct RandomMotion {
  Vec7 q0, q1, v, a;
};

RandomMotion random_motion(std::mt19937_64& rng) {
  auto uniform = [&](double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); };
  RandomMotion m;
  for (int i = 0; i < 7; ++i) {
    m.q0[i] = uniform(-2.9, 2.9);  // rad
    m.q1[i] = uniform(-2.9, 2.9);
    m.v[i] = uniform(0.2, 2.5);    // rad/s
    m.a[i] = uniform(0.5, 15.0);   // rad/s^2
  }
  // Some joints do not move (zero displacement), with zero limits on half of those.
  const int still = std::uniform_int_distribution<int>(-3, 2)(rng);
  for (int j = 0; j < still; ++j) {
    const int i = std::uniform_int_distribution<int>(0, 6)(rng);
    m.q1[i] = m.q0[i];
    if (j % 2 == 0) m.v[i] = m.a[i] = 0.0;
  }
  return m;
}

// Nominal motion over 1000 seeded random 7-joint motions: every joint within its own
// velocity and acceleration limit (relative 1e-12), the binding joints at their limit,
// every point on the straight line, all moving joints short of their goal until T and
// exactly on it at T, and T at least the slowest joint's own duration.
TEST(SynchronizedJointProfile, RandomMotionsStaySynchronizedAndWithinEachJointsLimits) {
  std::mt19937_64 rng(314159);
  for (int n = 0; n < 1000; ++n) {
    const RandomMotion m = random_motion(rng);
    const Profile7 p(m.q0, m.q1, m.v, m.a);
    ASSERT_EQ(p.status(), ProfileStatus::kOk) << "motion " << n;
    const Vec7 d = m.q1 - m.q0;
    if (d.isZero(0.0)) {
      EXPECT_EQ(p.duration(), 0.0);
      EXPECT_EQ(p.position(0.0), m.q1);
      continue;
    }
    const double T = p.duration();
    double slowest = 0.0;
    for (int i = 0; i < 7; ++i) slowest = std::max(slowest, single_joint_duration(d[i], m.v[i], m.a[i]));
    EXPECT_GE(T, slowest * (1.0 - 1e-12)) << "motion " << n;

    double max_v_ratio = 0.0;  // max over joints and time of |qdot_i| / v_max_i
    double max_a_ratio = 0.0;
    const int samples = 2000;
    for (int k = 0; k <= samples; ++k) {
      const double t = T * k / samples;
      const Vec7 q = p.position(t);
      const Vec7 qd = p.velocity(t);
      const Vec7 qdd = p.acceleration(t);
      const double chi = p.chi_profile().chi(t);
      for (int i = 0; i < 7; ++i) {
        if (d[i] == 0.0) {
          EXPECT_EQ(q[i], m.q0[i]);
          EXPECT_EQ(qd[i], 0.0);
          continue;
        }
        max_v_ratio = std::max(max_v_ratio, std::abs(qd[i]) / m.v[i]);
        max_a_ratio = std::max(max_a_ratio, std::abs(qdd[i]) / m.a[i]);
        // On the line: every joint at the same fraction chi of its displacement (up to
        // the rounding of positions of magnitude |q0| + |q1|).
        EXPECT_NEAR(q[i] - m.q0[i], chi * d[i], 4e-16 * (std::abs(m.q0[i]) + std::abs(m.q1[i])))
            << "motion " << n << " joint " << i;
        if (k < samples) {
          EXPECT_GT(std::abs(m.q1[i] - q[i]), 0.0) << "joint " << i << " arrived early";
        } else {
          EXPECT_EQ(q[i], m.q1[i]) << "joint " << i << " not at its goal at T";
        }
      }
    }
    // The peak speed is reached at T/2 (cruise or the triangle's apex).
    const Vec7 qd_mid = p.velocity(T / 2.0);
    for (int i = 0; i < 7; ++i) {
      if (d[i] != 0.0) max_v_ratio = std::max(max_v_ratio, std::abs(qd_mid[i]) / m.v[i]);
    }
    EXPECT_LE(max_v_ratio, 1.0 + 1e-12) << "motion " << n;
    EXPECT_LE(max_a_ratio, 1.0 + 1e-12) << "motion " << n;
    EXPECT_NEAR(max_a_ratio, 1.0, 1e-12) << "motion " << n;  // one joint binds the acceleration
    if (!p.chi_profile().triangular()) {
      EXPECT_NEAR(max_v_ratio, 1.0, 1e-12) << "motion " << n;  // one joint binds the velocity
    }
  }
}

// The discrete-time loop a skill runs (chi += next_chidot dt, q = position_at(chi)) keeps
// each joint's commanded velocity within v_max_i and its change per cycle within
// a_max_i dt, and lands every joint on its goal in the same cycle.
TEST(SynchronizedJointProfile, DiscreteTimeCommandKeepsEachJointsLimits) {
  std::mt19937_64 rng(2718);
  for (int n = 0; n < 300; ++n) {
    const RandomMotion m = random_motion(rng);
    const Profile7 p(m.q0, m.q1, m.v, m.a);
    ASSERT_TRUE(p.valid());
    const Vec7& d = p.displacement();
    double chi = 0.0;
    double chidot = 0.0;
    Vec7 qdot_prev = Vec7::Zero();
    int k = 0;
    const int cap = static_cast<int>(std::ceil(p.duration() / kDt)) + 10;
    while (chi < 1.0 && k < cap) {
      chidot = p.next_chidot(chi, chidot, kDt);
      const Vec7 qdot = chidot * d;
      for (int i = 0; i < 7; ++i) {
        if (d[i] == 0.0) continue;
        ASSERT_LE(std::abs(qdot[i]), m.v[i] * (1.0 + 1e-12)) << "motion " << n << " joint " << i;
        ASSERT_LE(std::abs(qdot[i] - qdot_prev[i]), m.a[i] * kDt * (1.0 + 1e-6)) << "motion " << n << " joint " << i;
      }
      qdot_prev = qdot;
      chi += chidot * kDt;
      ++k;
      if (chi >= 1.0 - 1e-9) break;
    }
    ASSERT_GE(chi, 1.0 - 1e-9) << "motion " << n << " did not finish";
    EXPECT_LE(k, static_cast<int>(std::ceil(p.duration() / kDt - 1e-9)) + 1) << "motion " << n;
    const Vec7 q = p.position_at(chi);
    for (int i = 0; i < 7; ++i) EXPECT_NEAR(q[i], m.q1[i], 1e-9 * std::max(1.0, std::abs(d[i])));
    EXPECT_EQ(p.position_at(1.0), m.q1);
  }
}

TEST(SynchronizedJointProfile, ZeroMotionIsValidAndLandsOnTheGoal) {
  const Profile2 zero(Vec2(0.3, -0.2), Vec2(0.3, -0.2), Vec2::Zero(), Vec2::Zero());
  ASSERT_EQ(zero.status(), ProfileStatus::kOk);
  EXPECT_EQ(zero.duration(), 0.0);
  EXPECT_EQ(zero.position(0.0), Vec2(0.3, -0.2));
  EXPECT_EQ(zero.velocity(0.0), Vec2::Zero());
  EXPECT_DOUBLE_EQ(zero.next_chidot(0.0, 0.0, kDt) * kDt, 1.0);
  const Profile2 defaulted;
  EXPECT_TRUE(defaulted.valid());
  EXPECT_EQ(defaulted.duration(), 0.0);
  EXPECT_EQ(defaulted.position(1.0), Vec2::Zero());
  // One joint still (with zero limits), the other moving: valid, the still one stays put.
  const Profile2 one(Vec2(0.0, 1.0), Vec2(1.0, 1.0), Vec2(1.0, 0.0), Vec2(1.0, 0.0));
  ASSERT_TRUE(one.valid());
  EXPECT_NEAR(one.duration(), 2.0, 1e-12);
  EXPECT_EQ(one.position(0.7)[1], 1.0);
}

void expect_inert(const Profile2& p, ProfileStatus expected, const Vec2& held) {
  EXPECT_EQ(p.status(), expected);
  EXPECT_FALSE(p.valid());
  EXPECT_EQ(p.duration(), 0.0);
  for (double t : {0.0, 0.5, 10.0, kNan}) {
    EXPECT_EQ(p.position(t), held);
    EXPECT_EQ(p.velocity(t), Vec2::Zero());
    EXPECT_EQ(p.acceleration(t), Vec2::Zero());
  }
  EXPECT_EQ(p.position_at(1.0), held);
  EXPECT_EQ(p.next_chidot(0.0, 0.0, kDt), 0.0);
  EXPECT_EQ(p.chi_profile().chi(10.0), 0.0);  // never reports completion
  EXPECT_TRUE(p.displacement().allFinite());
}

TEST(SynchronizedJointProfile, InvalidInputGivesAStatusAndNoNan) {
  const Vec2 q0(0.1, 0.2);
  const Vec2 q1(1.0, -1.0);
  const Vec2 v(1.0, 1.0);
  const Vec2 a(2.0, 2.0);
  expect_inert(Profile2(q0, Vec2(kNan, 0.0), v, a), ProfileStatus::kNotFinite, q0);
  expect_inert(Profile2(Vec2(kInf, 0.0), q1, v, a), ProfileStatus::kNotFinite, Vec2::Zero());
  expect_inert(Profile2(q0, q1, Vec2(1.0, kNan), a), ProfileStatus::kNotFinite, q0);
  expect_inert(Profile2(q0, q1, v, Vec2(kInf, 1.0)), ProfileStatus::kNotFinite, q0);
  // Finite positions whose difference overflows.
  expect_inert(Profile2(Vec2(-1e308, 0.0), Vec2(1e308, 0.0), v, a), ProfileStatus::kNotFinite, Vec2(-1e308, 0.0));
  expect_inert(Profile2(q0, q1, Vec2(-1.0, 1.0), a), ProfileStatus::kNegative, q0);
  // A negative limit is invalid even on a joint that does not move.
  expect_inert(Profile2(q0, Vec2(1.0, 0.2), v, Vec2(2.0, -2.0)), ProfileStatus::kNegative, q0);
  expect_inert(Profile2(q0, q1, Vec2(0.0, 1.0), a), ProfileStatus::kZeroLimit, q0);
  expect_inert(Profile2(q0, q1, v, Vec2(2.0, 0.0)), ProfileStatus::kZeroLimit, q0);
  expect_inert(Profile2(q0, Vec2(1e300, 0.2), Vec2(1e-300, 1.0), a), ProfileStatus::kOutOfRange, q0);
}

}  // namespace
}  // namespace concerto::skill
