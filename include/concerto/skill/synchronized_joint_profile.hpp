// A synchronized joint-space trapezoidal motion of N joints: one chi profile shared by all
// joints, so they start and finish together and stay on the straight line in joint space.
#pragma once

// Units: joint positions in rad (revolute) or m (prismatic), velocity limits in rad/s or
// m/s, acceleration limits in rad/s^2 or m/s^2, per joint; times in s; chi dimensionless.
//
// q(chi) = q_start + chi (q_goal - q_start), chi following a TrapezoidalProfile whose
// chi-limits are V = min_i v_max_i / |d_i| and A = min_i a_max_i / |d_i| over the joints
// with a non-zero displacement d_i = q_goal_i - q_start_i. Every joint then keeps
// |qdot_i| = |d_i| |chidot| <= v_max_i and |qddot_i| <= a_max_i. The duration is that of
// the slowest joint when one joint binds both V and A; when V comes from one joint and A
// from another it is somewhat longer than each joint's own time-optimal duration, the
// price of keeping one profile shape for all joints (the straight line).
//
// Complexity: construction O(N), every query O(N) (O(1) for the chi functions), no heap,
// no exceptions; the object holds four N-vectors and one TrapezoidalProfile.

#include <cmath>

#include <Eigen/Core>

#include "concerto/skill/trapezoidal_profile.hpp"

namespace concerto::skill {

template <int N>
class SynchronizedJointProfile {
  static_assert(N > 0, "SynchronizedJointProfile needs at least one joint (N is a fixed size, not Dynamic)");

 public:
  using Vector = Eigen::Matrix<double, N, 1>;

  // The zero motion at q = 0 (valid, zero duration).
  SynchronizedJointProfile() noexcept
      : start_(Vector::Zero()), goal_(Vector::Zero()), displacement_(Vector::Zero()) {}

  // From q_start to q_goal under per-joint limits v_max, a_max (all finite, >= 0; a
  // joint's limits may be zero only if it does not move). Status as TrapezoidalProfile:
  // kNotFinite, kNegative, kZeroLimit, kOutOfRange. An invalid profile never moves: it
  // holds q_start (or 0 if q_start is not finite) with zero velocity, and never reports
  // completion (chi stays 0).
  SynchronizedJointProfile(const Vector& q_start, const Vector& q_goal, const Vector& v_max,
                           const Vector& a_max) noexcept
      : SynchronizedJointProfile() {
    if (q_start.allFinite()) start_ = goal_ = q_start;
    const Vector d = q_goal - q_start;
    // Not finite also when the difference of two huge finite positions overflowed.
    if (!q_start.allFinite() || !q_goal.allFinite() || !d.allFinite()) {
      profile_ = TrapezoidalProfile::with_status(ProfileStatus::kNotFinite);
      return;
    }
    detail::ChiLimits l;
    for (int i = 0; i < N; ++i) {
      const double extent = std::abs(d[i]);
      const ProfileStatus s = detail::check_axis(extent, v_max[i], a_max[i]);
      if (s != ProfileStatus::kOk) {
        profile_ = TrapezoidalProfile::with_status(s);
        return;
      }
      detail::restrict_chi_limits(l, extent, v_max[i], a_max[i]);
    }
    // The limits are non-zero where a joint moves, so a zero chi-limit is an underflow
    // (e.g. 1e300 rad at 1e-300 rad/s): no representable duration.
    if (l.chidot == 0.0 || l.chiddot == 0.0) {
      profile_ = TrapezoidalProfile::with_status(ProfileStatus::kOutOfRange);
      return;
    }
    // No joint moves measurably: the zero motion (T = 0), which lands on q_goal.
    const TrapezoidalProfile p = std::isinf(l.chidot) ? TrapezoidalProfile()
                                                      : TrapezoidalProfile::from_chi_limits(l.chidot, l.chiddot);
    profile_ = p;
    if (!p.valid()) return;
    goal_ = q_goal;
    displacement_ = d;
  }

  [[nodiscard]] ProfileStatus status() const noexcept { return profile_.status(); }
  [[nodiscard]] bool valid() const noexcept { return profile_.valid(); }
  [[nodiscard]] double duration() const noexcept { return profile_.duration(); }  // T (s)
  // The shared profile of chi (chi-limits, nominal chi(t), next_chidot for the progress row).
  [[nodiscard]] const TrapezoidalProfile& chi_profile() const noexcept { return profile_; }

  [[nodiscard]] const Vector& start() const noexcept { return start_; }
  [[nodiscard]] const Vector& goal() const noexcept { return goal_; }
  // dq/dchi = q_goal - q_start (rad or m per unit chi); zero for an invalid profile.
  [[nodiscard]] const Vector& displacement() const noexcept { return displacement_; }

  // Joint positions on the line at path parameter chi, clamped to [0, 1]; q_goal
  // exactly at chi >= 1 (no rounding left at the goal).
  [[nodiscard]] Vector position_at(double chi) const noexcept {
    if (!valid() || !(chi > 0.0)) return start_;
    if (chi >= 1.0) return goal_;
    return start_ + chi * displacement_;
  }

  // Nominal motion at time t (s) since the start, t clamped to [0, T].
  [[nodiscard]] Vector position(double t) const noexcept { return position_at(profile_.chi(t)); }
  [[nodiscard]] Vector velocity(double t) const noexcept {  // rad/s or m/s
    return profile_.chidot(t) * displacement_;
  }
  [[nodiscard]] Vector acceleration(double t) const noexcept {  // rad/s^2 or m/s^2
    return profile_.chiddot(t) * displacement_;
  }

  // The chi-velocity to command next cycle (1/s); see TrapezoidalProfile::next_chidot.
  // The joint velocities it implies are next_chidot(...) * displacement().
  [[nodiscard]] double next_chidot(double chi, double chidot_prev, double dt) const noexcept {
    return profile_.next_chidot(chi, chidot_prev, dt);
  }

 private:
  Vector start_;
  Vector goal_;
  Vector displacement_;
  TrapezoidalProfile profile_;
};

}  // namespace concerto::skill
