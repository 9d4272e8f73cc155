// The chi profile of Type I motions: closed-form durations, the triangular/trapezoidal
// switch, the limit that binds, the phase-plane command and its stall/resume behaviour,
// tracking of the nominal profile over seeded random motions, and invalid input.
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <type_traits>
#include <utility>

#include <gtest/gtest.h>

#include "concerto/skill/trapezoidal_profile.hpp"

namespace concerto::skill {
namespace {

constexpr double kDt = 1e-3;  // s, the control cycle of the simulated loops
constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

static_assert(noexcept(TrapezoidalProfile(1.0, 1.0, CartesianLimits{})));
static_assert(noexcept(std::declval<const TrapezoidalProfile&>().next_chidot(0.0, 0.0, kDt)));
static_assert(noexcept(std::declval<const TrapezoidalProfile&>().chidot_at(0.0)));
static_assert(noexcept(std::declval<const TrapezoidalProfile&>().chi(0.0)));
static_assert(std::is_trivially_copyable_v<TrapezoidalProfile>);

// --- closed form -------------------------------------------------------------------------

// L = 0.5 m, v = 0.1 m/s, a = 0.5 m/s^2: V = 0.2 /s, A = 1 /s^2, V^2/A = 0.04 < 1, so a
// trapezoid with 0.2 s ramps (0.02 of chi each) and T = 1/V + V/A = 5 + 0.2 = 5.2 s.
TEST(TrapezoidalProfile, HandComputedTrapezoid) {
  const TrapezoidalProfile p(0.5, 0.0, {.v_max = 0.1, .a_max = 0.5, .w_max = 0.0, .alpha_max = 0.0});
  ASSERT_EQ(p.status(), ProfileStatus::kOk);
  ASSERT_TRUE(p.valid());
  EXPECT_FALSE(p.triangular());
  EXPECT_NEAR(p.duration(), 5.2, 1e-12);
  EXPECT_NEAR(p.chidot_limit(), 0.2, 1e-15);
  EXPECT_NEAR(p.chiddot_limit(), 1.0, 1e-15);
  EXPECT_NEAR(p.peak_chidot(), 0.2, 1e-15);
  EXPECT_NEAR(p.accel_time(), 0.2, 1e-15);
  EXPECT_EQ(p.chi(0.0), 0.0);
  EXPECT_NEAR(p.chi(0.1), 0.005, 1e-15);  // 1/2 A t^2
  EXPECT_NEAR(p.chi(0.2), 0.02, 1e-15);
  EXPECT_NEAR(p.chi(2.6), 0.5, 1e-14);   // symmetric: half way at T/2
  EXPECT_NEAR(p.chi(5.1), 1.0 - 0.005, 1e-14);
  EXPECT_NEAR(p.chi(5.2), 1.0, 1e-15);
  EXPECT_EQ(p.chi(100.0), 1.0);
  EXPECT_NEAR(p.chidot(0.1), 0.1, 1e-15);
  EXPECT_NEAR(p.chidot(2.6), 0.2, 1e-15);
  EXPECT_NEAR(p.chidot(5.1), 0.1, 1e-14);
  EXPECT_NEAR(p.chidot(5.2), 0.0, 1e-14);
  EXPECT_EQ(p.chiddot(0.1), 1.0);
  EXPECT_EQ(p.chiddot(2.6), 0.0);
  EXPECT_EQ(p.chiddot(5.1), -1.0);
  EXPECT_EQ(p.chiddot(5.3), 0.0);
  // In metres: the cruise runs at exactly v_max, the ramps at exactly a_max.
  EXPECT_NEAR(0.5 * p.chidot(2.6), 0.1, 1e-15);
  EXPECT_NEAR(0.5 * p.chiddot(0.1), 0.5, 1e-15);
}

// L = 0.01 m, v = 0.1 m/s, a = 0.5 m/s^2: V^2/A = 2 >= 1, too short to reach v: a
// triangle with T = 2 sqrt(L / a) = 0.28284 s and peak speed sqrt(a L) = 0.0707 m/s.
TEST(TrapezoidalProfile, TriangularWhenTooShortForCruise) {
  const TrapezoidalProfile p(0.01, 0.0, {.v_max = 0.1, .a_max = 0.5, .w_max = 0.0, .alpha_max = 0.0});
  ASSERT_TRUE(p.valid());
  EXPECT_TRUE(p.triangular());
  EXPECT_NEAR(p.duration(), 2.0 * std::sqrt(0.02), 1e-14);
  EXPECT_NEAR(0.01 * p.peak_chidot(), std::sqrt(0.005), 1e-15);
  EXPECT_LT(0.01 * p.peak_chidot(), 0.1);
  EXPECT_NEAR(p.chi(p.duration() / 2.0), 0.5, 1e-14);
  EXPECT_NEAR(p.chidot(p.duration() / 2.0), p.peak_chidot(), 1e-12);
  EXPECT_DOUBLE_EQ(p.chiddot(0.9 * p.duration() / 2.0), 50.0);   // A = a / L
  EXPECT_DOUBLE_EQ(p.chiddot(1.1 * p.duration() / 2.0), -50.0);  // no cruise phase
}

// The switch is at L = v^2 / a = 0.02 m (T = 0.4 s from both formulas): below it the
// profile is triangular, above trapezoidal, and T is continuous across it.
TEST(TrapezoidalProfile, TriangularTrapezoidalSwitchIsContinuous) {
  const CartesianLimits lim{.v_max = 0.1, .a_max = 0.5, .w_max = 0.0, .alpha_max = 0.0};
  const TrapezoidalProfile below(0.02 * (1.0 - 1e-6), 0.0, lim);
  const TrapezoidalProfile above(0.02 * (1.0 + 1e-6), 0.0, lim);
  ASSERT_TRUE(below.valid());
  ASSERT_TRUE(above.valid());
  EXPECT_TRUE(below.triangular());
  EXPECT_FALSE(above.triangular());
  EXPECT_NEAR(below.duration(), 0.4, 1e-6);
  EXPECT_NEAR(above.duration(), 0.4, 1e-6);
  EXPECT_NEAR(0.02 * (1.0 + 1e-6) * above.peak_chidot(), 0.1, 1e-15);  // cruise at v_max
  EXPECT_NEAR(0.02 * (1.0 - 1e-6) * below.peak_chidot(), 0.1, 1e-7);   // just short of it
  // Far from the switch on both sides (L = 0.005 and 0.08): 2 sqrt(L/a) and L/v + v/a.
  EXPECT_NEAR(TrapezoidalProfile(0.005, 0.0, lim).duration(), 0.2, 1e-14);
  EXPECT_NEAR(TrapezoidalProfile(0.08, 0.0, lim).duration(), 1.0, 1e-14);
}

// A pure rotation with zero linear limits: Theta = pi/2, w = 0.5 rad/s, alpha = 1 rad/s^2,
// w^2/alpha = 0.25 rad < pi/2 so a trapezoid, T = Theta/w + w/alpha = pi + 0.5 s.
TEST(TrapezoidalProfile, PureRotation) {
  const double theta = std::numbers::pi / 2.0;
  const TrapezoidalProfile p(0.0, theta, {.v_max = 0.0, .a_max = 0.0, .w_max = 0.5, .alpha_max = 1.0});
  ASSERT_EQ(p.status(), ProfileStatus::kOk);
  EXPECT_FALSE(p.triangular());
  EXPECT_NEAR(p.duration(), std::numbers::pi + 0.5, 1e-12);
  EXPECT_NEAR(theta * p.peak_chidot(), 0.5, 1e-15);     // rad/s
  EXPECT_NEAR(theta * p.chiddot_limit(), 1.0, 1e-15);  // rad/s^2
  // The mirror image, a pure translation with zero angular limits: 2 m at 0.5 m/s, 1 m/s^2.
  const TrapezoidalProfile t(2.0, 0.0, {.v_max = 0.5, .a_max = 1.0, .w_max = 0.0, .alpha_max = 0.0});
  ASSERT_EQ(t.status(), ProfileStatus::kOk);
  EXPECT_NEAR(t.duration(), 4.5, 1e-12);
}

// L = 1 m, Theta = 1 rad, v = 1 m/s, a = 1 m/s^2, w = 0.1 rad/s, alpha = 10 rad/s^2: the
// angular speed limit binds the chi-speed (0.1 /s), the linear acceleration limit the
// chi-acceleration (1 /s^2): T = 1/0.1 + 0.1/1 = 10.1 s. Swapping roles gives the same.
TEST(TrapezoidalProfile, TheMoreRestrictiveLimitTimesTheProfile) {
  const CartesianLimits lim{.v_max = 1.0, .a_max = 1.0, .w_max = 0.1, .alpha_max = 10.0};
  const TrapezoidalProfile p(1.0, 1.0, lim);
  ASSERT_TRUE(p.valid());
  EXPECT_NEAR(p.chidot_limit(), 0.1, 1e-15);
  EXPECT_NEAR(p.chiddot_limit(), 1.0, 1e-15);
  EXPECT_NEAR(p.duration(), 10.1, 1e-12);
  const TrapezoidalProfile q(1.0, 1.0, {.v_max = 0.1, .a_max = 10.0, .w_max = 1.0, .alpha_max = 1.0});
  EXPECT_NEAR(q.duration(), 10.1, 1e-12);

  // Sampled: neither the linear nor the angular limit is ever exceeded, and each of the
  // binding ones is reached.
  const double L = 0.3;
  const double theta = 2.0;
  const CartesianLimits m{.v_max = 0.25, .a_max = 0.2, .w_max = 0.8, .alpha_max = 3.0};
  const TrapezoidalProfile r(L, theta, m);  // V = min(0.833, 0.4) angular, A = min(0.667, 1.5) linear
  ASSERT_TRUE(r.valid());
  double v_lin = 0.0, a_lin = 0.0, v_ang = 0.0, a_ang = 0.0;
  for (double t = 0.0; t <= r.duration(); t += 1e-3) {
    v_lin = std::max(v_lin, L * r.chidot(t));
    a_lin = std::max(a_lin, L * std::abs(r.chiddot(t)));
    v_ang = std::max(v_ang, theta * r.chidot(t));
    a_ang = std::max(a_ang, theta * std::abs(r.chiddot(t)));
  }
  EXPECT_LE(v_lin, m.v_max * (1.0 + 1e-12));
  EXPECT_LE(a_lin, m.a_max * (1.0 + 1e-12));
  EXPECT_LE(v_ang, m.w_max * (1.0 + 1e-12));
  EXPECT_LE(a_ang, m.alpha_max * (1.0 + 1e-12));
  EXPECT_NEAR(v_ang, m.w_max, 1e-12);  // the angular speed binds
  EXPECT_NEAR(a_lin, m.a_max, 1e-12);  // the linear acceleration binds
  EXPECT_LT(v_lin, 0.6 * m.v_max);
  EXPECT_LT(a_ang, 0.6 * m.alpha_max);
}

// Both extents zero: a valid zero-duration motion; the progress command lands chi on 1
// in one cycle. The default-constructed profile is the same motion.
TEST(TrapezoidalProfile, ZeroExtentIsAZeroDurationMotion) {
  for (const TrapezoidalProfile& p :
       {TrapezoidalProfile(0.0, 0.0, {.v_max = 0.1, .a_max = 0.5, .w_max = 0.2, .alpha_max = 1.0}),
        TrapezoidalProfile(0.0, 0.0, CartesianLimits{}), TrapezoidalProfile()}) {
    ASSERT_EQ(p.status(), ProfileStatus::kOk);
    EXPECT_TRUE(p.zero_motion());
    EXPECT_EQ(p.duration(), 0.0);
    EXPECT_EQ(p.chi(0.0), 1.0);
    EXPECT_EQ(p.chi(1.0), 1.0);
    EXPECT_EQ(p.chidot(0.0), 0.0);
    EXPECT_EQ(p.chidot_at(0.5), 0.0);
    const double v = p.next_chidot(0.0, 0.0, kDt);
    EXPECT_DOUBLE_EQ(v, 1.0 / kDt);
    EXPECT_DOUBLE_EQ(0.0 + v * kDt, 1.0);
    EXPECT_EQ(p.next_chidot(1.0, v, kDt), 0.0);
  }
  // An extent so small that v_max / L overflows moves nothing measurable: zero motion.
  const TrapezoidalProfile tiny(1e-320, 0.0, {.v_max = 1.0, .a_max = 1.0, .w_max = 0.0, .alpha_max = 0.0});
  EXPECT_TRUE(tiny.zero_motion());
}

// --- the phase-plane profile chidot_at(chi) ----------------------------------------------

TrapezoidalProfile random_profile(std::mt19937_64& rng) {
  auto uniform = [&](double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); };
  auto log_uniform = [&](double lo, double hi) { return std::exp(uniform(std::log(lo), std::log(hi))); };
  // Extents from 0.1 mm to 2 m and from 1e-4 rad to pi; a third pure translations, a
  // third pure rotations. Limits spanning slow cobot to fast industrial values.
  double L = log_uniform(1e-4, 2.0);
  double theta = log_uniform(1e-4, std::numbers::pi);
  const int kind = std::uniform_int_distribution<int>(0, 2)(rng);
  if (kind == 1) theta = 0.0;
  if (kind == 2) L = 0.0;
  const CartesianLimits lim{.v_max = uniform(0.01, 1.5), .a_max = uniform(0.1, 10.0), .w_max = uniform(0.05, 3.0),
                            .alpha_max = uniform(0.1, 20.0)};
  return TrapezoidalProfile(L, theta, lim);
}

TEST(TrapezoidalProfile, ChidotAtIsSymmetricAndIsTheNominalPhasePlane) {
  std::mt19937_64 rng(20240611);
  for (int i = 0; i < 2000; ++i) {
    const TrapezoidalProfile p = random_profile(rng);
    ASSERT_TRUE(p.valid());
    const double peak = p.peak_chidot();
    EXPECT_EQ(p.chidot_at(0.0), 0.0);
    EXPECT_EQ(p.chidot_at(1.0), 0.0);
    EXPECT_EQ(p.chidot_at(-0.5), 0.0);
    EXPECT_EQ(p.chidot_at(1.5), 0.0);
    EXPECT_NEAR(p.chidot_at(0.5), peak, 1e-12 * peak);
    for (int j = 0; j < 20; ++j) {
      const double chi = std::uniform_real_distribution<double>(0.0, 1.0)(rng);
      EXPECT_NEAR(p.chidot_at(chi), p.chidot_at(1.0 - chi), 1e-7 * peak) << "chi " << chi;
      EXPECT_LE(p.chidot_at(chi), peak);
      const double t = std::uniform_real_distribution<double>(0.0, p.duration())(rng);
      // The phase-plane curve is the nominal profile: chidot(t) = chidot_at(chi(t)).
      EXPECT_NEAR(p.chidot_at(p.chi(t)), p.chidot(t), 1e-6 * peak) << "t " << t << " of " << p.duration();
    }
  }
}

// --- the discrete-time progress command --------------------------------------------------

// A disturbance-free loop: chi += next_chidot * dt, chidot_prev = the last command.
struct Tracking {
  double max_error = 0.0;      // max over cycles |chi_k - chi(k dt)|, chi units
  double max_rise = 0.0;       // max over cycles of (command - previous) / (A dt)
  double max_drop = 0.0;       // max over cycles of (previous - command) / (A dt)
  double max_chidot = 0.0;     // 1/s
  double max_chi = 0.0;
  int cycles = 0;              // cycles until chi >= 1 - 1e-9
  double final_chi = 0.0;      // after 100 more cycles
  double final_command = 0.0;  // the command after those 100 cycles (1/s)
};

Tracking track(const TrapezoidalProfile& p, double dt) {
  Tracking r;
  const double a_dt = p.chiddot_limit() * dt;
  double chi = 0.0;
  double v = 0.0;
  const int cap = static_cast<int>(std::ceil(p.duration() / dt)) + 1000;
  for (int k = 1; k <= cap; ++k) {
    const double next = p.next_chidot(chi, v, dt);
    r.max_rise = std::max(r.max_rise, (next - v) / a_dt);
    r.max_drop = std::max(r.max_drop, (v - next) / a_dt);
    v = next;
    chi += v * dt;
    r.max_chidot = std::max(r.max_chidot, v);
    r.max_chi = std::max(r.max_chi, chi);
    r.max_error = std::max(r.max_error, std::abs(chi - p.chi(k * dt)));
    if (r.cycles == 0 && chi >= 1.0 - 1e-9) r.cycles = k;
    if (r.cycles != 0 && k == r.cycles + 100) break;
  }
  r.final_chi = chi;
  r.final_command = p.next_chidot(chi, v, dt);
  return r;
}

// From rest at chi = 0 the command starts (A dt / 2, then + A dt per cycle) although
// chidot_at(0) = 0: the start is the accelerating branch evaluated half a cycle ahead.
TEST(TrapezoidalProfile, NextChidotStartsFromRest) {
  const TrapezoidalProfile p(0.5, 0.0, {.v_max = 0.1, .a_max = 0.5, .w_max = 0.0, .alpha_max = 0.0});  // A = 1
  EXPECT_EQ(p.chidot_at(0.0), 0.0);
  const double v1 = p.next_chidot(0.0, 0.0, kDt);
  EXPECT_NEAR(v1, 0.5e-3, 1e-15);
  const double v2 = p.next_chidot(v1 * kDt, v1, kDt);
  EXPECT_NEAR(v2, 1.5e-3, 1e-12);
  // Exactly on the nominal 1/2 A t^2 after two cycles.
  EXPECT_NEAR(v1 * kDt + v2 * kDt, p.chi(2 * kDt), 1e-15);
}

// The brief's tolerance, stated before measuring: |chi_k - chi(k dt)| <= 0.01 (1 % of the
// whole motion) at dt = 1 ms, over 4000 seeded random motions with T >= 10 dt (a motion
// of fewer cycles cannot be sampled that finely; those are only checked to finish and
// keep the limits). Measured with this seed: worst 0.0074, on motions of about 11 cycles;
// about 2e-4 for T >= 0.1 s and 1e-5 for T >= 1 s (the error is a fraction of one
// cycle's chi-step).
TEST(TrapezoidalProfile, UndisturbedCommandTracksTheNominalProfileWithinOnePercent) {
  std::mt19937_64 rng(1234567);
  int tracked = 0;
  double worst = 0.0;
  for (int i = 0; i < 4000; ++i) {
    const TrapezoidalProfile p = random_profile(rng);
    ASSERT_TRUE(p.valid());
    const Tracking r = track(p, kDt);
    const int nominal_cycles = static_cast<int>(std::ceil(p.duration() / kDt - 1e-9));
    if (p.duration() >= 10.0 * kDt) {
      ++tracked;
      worst = std::max(worst, r.max_error);
      ASSERT_LE(r.max_error, 0.01) << "profile " << i << " T " << p.duration();
    }
    ASSERT_GT(r.cycles, 0) << "profile " << i << " never finished, T " << p.duration();
    EXPECT_LE(r.cycles, nominal_cycles + 1) << "profile " << i;  // at most one cycle late
    EXPECT_GE(r.cycles, nominal_cycles - 1) << "profile " << i;  // and never early
    EXPECT_LE(r.max_rise, 1.0 + 1e-9) << "profile " << i;
    EXPECT_LE(r.max_drop, 1.0 + 1e-6) << "profile " << i;
    EXPECT_LE(r.max_chidot, p.peak_chidot() * (1.0 + 1e-12)) << "profile " << i;
    EXPECT_LE(r.max_chi, 1.0 + 1e-12) << "profile " << i;
  }
  EXPECT_GE(tracked, 3500);  // the suite really checks thousands of motions
  EXPECT_GT(worst, 0.0);
}

// The motion ends on chi = 1 within 1e-9 and stays there with a zero command.
TEST(TrapezoidalProfile, FinalChiReachesOneAndStops) {
  std::mt19937_64 rng(99);
  for (int i = 0; i < 1000; ++i) {
    const TrapezoidalProfile p = random_profile(rng);
    const Tracking r = track(p, kDt);
    ASSERT_GT(r.cycles, 0);
    EXPECT_NEAR(r.final_chi, 1.0, 1e-9) << "profile " << i;
    EXPECT_LE(r.final_chi, 1.0 + 1e-12) << "profile " << i;
    EXPECT_LE(r.final_command, 1e-9) << "profile " << i;
    EXPECT_GE(r.final_command, 0.0) << "profile " << i;
  }
  const TrapezoidalProfile p(0.5, 0.0, {.v_max = 0.1, .a_max = 0.5, .w_max = 0.0, .alpha_max = 0.0});
  EXPECT_EQ(p.next_chidot(1.0, 0.2, kDt), 0.0);
  EXPECT_EQ(p.next_chidot(1.0 + 1e-6, 0.2, kDt), 0.0);
  EXPECT_NEAR(track(p, kDt).cycles, 5200, 1);  // T = 5.2 s is 5200 cycles of 1 ms
}

// Stall: the motion runs until chi reaches `stall_at`, the QP then applies chidot = 0 for
// 1 s (a conflicting push), then lets the command through again. After the stall the
// command never rises by more than A dt per cycle (no catch-up jump), never exceeds
// chidot_at(chi) (by more than A dt / 2 on the accelerating branch), chi never runs
// ahead of the nominal profile delayed by the stall, and the motion ends 1 s plus the
// cost of re-accelerating later than undisturbed.
void stall_and_resume(double stall_at, bool on_accelerating_branch) {
  const TrapezoidalProfile p(0.5, 0.0, {.v_max = 0.1, .a_max = 0.5, .w_max = 0.0, .alpha_max = 0.0});
  const double a_dt = p.chiddot_limit() * kDt;
  const double hold = 1.0;  // s
  double chi = 0.0;
  double applied = 0.0;
  int k = 0;
  while (chi < stall_at) {
    applied = p.next_chidot(chi, applied, kDt);
    chi += applied * kDt;
    ++k;
  }
  const double chi_stalled = chi;
  const double t_stall = k * kDt;
  const double speed_at_stall = applied;
  const int hold_cycles = static_cast<int>(std::lround(hold / kDt));
  for (int j = 0; j < hold_cycles; ++j, ++k) {
    (void)p.next_chidot(chi, applied, kDt);  // commanded but not followed
    applied = 0.0;
  }
  EXPECT_EQ(chi, chi_stalled);
  double max_excess = -1.0;  // max of command - chidot_at(chi), 1/s
  bool first = true;
  while (chi < 1.0 - 1e-9 && k < 100000) {
    const double cmd = p.next_chidot(chi, applied, kDt);
    ASSERT_LE(cmd - applied, a_dt * (1.0 + 1e-9)) << "cycle " << k;
    if (first) {
      EXPECT_NEAR(cmd, a_dt, 1e-15);  // resumes from rest, not from the speed it had
      first = false;
    }
    max_excess = std::max(max_excess, cmd - p.chidot_at(chi));
    applied = cmd;
    chi += applied * kDt;
    ++k;
    ASSERT_LE(chi, p.chi(k * kDt - hold) + 1e-12) << "ran ahead of the delayed nominal at cycle " << k;
  }
  EXPECT_GT(speed_at_stall, 10.0 * a_dt);
  EXPECT_NEAR(chi, 1.0, 1e-9);
  if (on_accelerating_branch) {
    EXPECT_LE(max_excess, 0.5 * a_dt + 1e-12);
  } else {
    EXPECT_LE(max_excess, 1e-12);
  }
  // After the hold, the rest of the way is a rest-to-rest motion over r = 1 - chi_stalled
  // under the same chi-limits: r/V + V/A if V^2/A < r, else 2 sqrt(r/A).
  const double r = 1.0 - chi_stalled;
  const double V = p.chidot_limit();
  const double A = p.chiddot_limit();
  const double rest_of_way = V * V / A < r ? r / V + V / A : 2.0 * std::sqrt(r / A);
  const double expected_end = t_stall + hold + rest_of_way;
  EXPECT_GT(expected_end, p.duration() + hold);  // the stall costs more than its hold
  EXPECT_NEAR(k * kDt, expected_end, 3.0 * kDt);
}

TEST(TrapezoidalProfile, StallMidCruiseResumesWithinTheAccelerationLimit) { stall_and_resume(0.5, false); }
TEST(TrapezoidalProfile, StallDuringAccelerationResumesWithinTheAccelerationLimit) { stall_and_resume(0.01, true); }
TEST(TrapezoidalProfile, StallDuringDecelerationResumesWithinTheAccelerationLimit) { stall_and_resume(0.985, false); }

// --- invalid input ------------------------------------------------------------------------

void expect_inert(const TrapezoidalProfile& p, ProfileStatus expected) {
  EXPECT_EQ(p.status(), expected);
  EXPECT_FALSE(p.valid());
  EXPECT_FALSE(p.zero_motion());
  EXPECT_EQ(p.duration(), 0.0);
  for (double t : {-1.0, 0.0, 0.5, 10.0, kNan}) {
    EXPECT_EQ(p.chi(t), 0.0);
    EXPECT_EQ(p.chidot(t), 0.0);
    EXPECT_EQ(p.chiddot(t), 0.0);
  }
  for (double chi : {0.0, 0.5, 1.0, kNan}) {
    EXPECT_EQ(p.chidot_at(chi), 0.0);
    EXPECT_EQ(p.next_chidot(chi, 0.1, kDt), 0.0);
  }
  EXPECT_TRUE(std::isfinite(p.peak_chidot()) && std::isfinite(p.chidot_limit()) && std::isfinite(p.chiddot_limit()));
}

TEST(TrapezoidalProfile, InvalidInputGivesAStatusAndNoNan) {
  const CartesianLimits ok{.v_max = 0.1, .a_max = 0.5, .w_max = 0.2, .alpha_max = 1.0};
  auto with = [&](double CartesianLimits::*field, double value) {
    CartesianLimits l = ok;
    l.*field = value;
    return l;
  };
  expect_inert(TrapezoidalProfile(kNan, 0.1, ok), ProfileStatus::kNotFinite);
  expect_inert(TrapezoidalProfile(0.1, kNan, ok), ProfileStatus::kNotFinite);
  expect_inert(TrapezoidalProfile(kInf, 0.1, ok), ProfileStatus::kNotFinite);
  expect_inert(TrapezoidalProfile(0.1, 0.1, with(&CartesianLimits::a_max, kNan)), ProfileStatus::kNotFinite);
  expect_inert(TrapezoidalProfile(0.1, 0.1, with(&CartesianLimits::w_max, kInf)), ProfileStatus::kNotFinite);
  expect_inert(TrapezoidalProfile(-0.1, 0.1, ok), ProfileStatus::kNegative);
  expect_inert(TrapezoidalProfile(0.1, -0.1, ok), ProfileStatus::kNegative);
  expect_inert(TrapezoidalProfile(0.1, 0.1, with(&CartesianLimits::v_max, -1.0)), ProfileStatus::kNegative);
  // A negative limit is invalid even for an axis that does not move.
  expect_inert(TrapezoidalProfile(0.1, 0.0, with(&CartesianLimits::alpha_max, -1.0)), ProfileStatus::kNegative);
  expect_inert(TrapezoidalProfile(0.1, 0.1, with(&CartesianLimits::v_max, 0.0)), ProfileStatus::kZeroLimit);
  expect_inert(TrapezoidalProfile(0.1, 0.1, with(&CartesianLimits::a_max, 0.0)), ProfileStatus::kZeroLimit);
  expect_inert(TrapezoidalProfile(0.1, 0.1, with(&CartesianLimits::w_max, 0.0)), ProfileStatus::kZeroLimit);
  expect_inert(TrapezoidalProfile(0.1, 0.1, with(&CartesianLimits::alpha_max, 0.0)), ProfileStatus::kZeroLimit);
  // 1e300 m at 1e-300 m/s: the chi-speed limit underflows, the duration is not a double.
  expect_inert(TrapezoidalProfile(1e300, 0.0, {.v_max = 1e-300, .a_max = 1.0, .w_max = 0.0, .alpha_max = 0.0}),
               ProfileStatus::kOutOfRange);
  expect_inert(TrapezoidalProfile::from_chi_limits(kNan, 1.0), ProfileStatus::kNotFinite);
  expect_inert(TrapezoidalProfile::from_chi_limits(1.0, kInf), ProfileStatus::kNotFinite);
  expect_inert(TrapezoidalProfile::from_chi_limits(-1.0, 1.0), ProfileStatus::kNegative);
  expect_inert(TrapezoidalProfile::from_chi_limits(1.0, 0.0), ProfileStatus::kZeroLimit);
  expect_inert(TrapezoidalProfile::with_status(ProfileStatus::kZeroLimit), ProfileStatus::kZeroLimit);
  // Zero limits on an axis that does not move are fine (pure translation).
  EXPECT_TRUE(TrapezoidalProfile(0.1, 0.0, with(&CartesianLimits::w_max, 0.0)).valid());

  // A valid profile given bad cycle inputs: a finite, non-negative command.
  const TrapezoidalProfile p(0.5, 0.0, ok);
  ASSERT_TRUE(p.valid());
  EXPECT_EQ(p.next_chidot(kNan, 0.1, kDt), 0.0);
  EXPECT_EQ(p.next_chidot(0.5, 0.1, kNan), 0.0);
  EXPECT_EQ(p.next_chidot(0.5, 0.1, -kDt), 0.0);
  EXPECT_EQ(p.next_chidot(0.5, 0.1, 0.0), 0.0);
  EXPECT_EQ(p.next_chidot(-kInf, 0.1, kDt), 0.0);
  EXPECT_NEAR(p.next_chidot(0.5, kNan, kDt), p.chiddot_limit() * kDt, 1e-15);  // NaN previous = at rest
  EXPECT_NEAR(p.next_chidot(0.5, -3.0, kDt), p.chiddot_limit() * kDt, 1e-15);  // negative = at rest
  EXPECT_EQ(p.next_chidot(0.5, kInf, kDt), p.peak_chidot());
  const double below = p.next_chidot(-0.2, 0.0, kDt);  // chi pushed below 0: starts as from 0
  EXPECT_NEAR(below, 0.5 * p.chiddot_limit() * kDt, 1e-15);

  // Every status has its own text.
  EXPECT_STRNE(to_string(ProfileStatus::kOk), to_string(ProfileStatus::kNotFinite));
  EXPECT_STRNE(to_string(ProfileStatus::kNegative), to_string(ProfileStatus::kZeroLimit));
  EXPECT_STRNE(to_string(ProfileStatus::kZeroLimit), to_string(ProfileStatus::kOutOfRange));
  EXPECT_STREQ(to_string(static_cast<ProfileStatus>(200)), "unknown");
}

}  // namespace
}  // namespace concerto::skill
