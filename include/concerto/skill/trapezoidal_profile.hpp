// The trapezoidal (or triangular) velocity profile of a Type I motion skill's path
// parameter chi in [0, 1], timed by linear and angular limits and driven as a function of chi.
#pragma once

// Units: chi is dimensionless (0 at the start, 1 at the goal), so chi-velocities are in
// 1/s and chi-accelerations in 1/s^2; extents and limits are in m, m/s, m/s^2 (linear)
// and rad, rad/s, rad/s^2 (angular); times in s.
//
// Two views of one profile:
//  - the nominal time profile chi(t), chidot(t), chiddot(t), t in [0, T], for planning,
//    monitors and Type II style estimates;
//  - the phase-plane profile chidot_at(chi) and the discrete-time command
//    next_chidot(chi, chidot_prev, dt) that a velocity-level progress row drives chidot
//    toward. Being a function of chi (not of time), it makes a stalled motion resume from
//    where it stopped, within the acceleration limit, instead of catching up to a clock.
//
// Complexity: every function is O(1), constant time, no heap, no exceptions; an object is
// a handful of doubles.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

namespace concerto::skill {

enum class ProfileStatus : std::uint8_t {
  kOk,
  kNotFinite,   // a NaN or an infinity in an extent, a limit or a position
  kNegative,    // a negative extent or limit
  kZeroLimit,   // a zero velocity or acceleration limit for a non-zero extent
  kOutOfRange,  // finite inputs whose duration does not fit in a double (e.g. 1e-300 m/s)
};

[[nodiscard]] constexpr const char* to_string(ProfileStatus s) noexcept {
  switch (s) {
    case ProfileStatus::kOk: return "ok";
    case ProfileStatus::kNotFinite: return "NaN or infinity in an extent, a limit or a position";
    case ProfileStatus::kNegative: return "negative extent or limit";
    case ProfileStatus::kZeroLimit: return "zero limit for a non-zero extent";
    case ProfileStatus::kOutOfRange: return "duration not representable";
  }
  return "unknown";
}

// Limits of a Cartesian motion. All must be finite and >= 0; a limit may be zero only if
// its extent is zero (e.g. w_max = alpha_max = 0 for a pure translation).
struct CartesianLimits {
  double v_max = 0.0;      // linear speed of the moving frame's origin (m/s)
  double a_max = 0.0;      // linear acceleration (m/s^2)
  double w_max = 0.0;      // angular speed (rad/s)
  double alpha_max = 0.0;  // angular acceleration (rad/s^2)
};

namespace detail {

// The chi-limits one axis of a motion (extent e, limits v, a) imposes: v / e and a / e,
// or "no limit" (infinity) when the extent is zero or so small relative to the limits
// that the ratio overflows (then the axis does not move measurably). Inputs are
// already validated (finite, >= 0, non-zero limits where e > 0).
struct ChiLimits {
  double chidot = std::numeric_limits<double>::infinity();   // 1/s
  double chiddot = std::numeric_limits<double>::infinity();  // 1/s^2
};

inline void restrict_chi_limits(ChiLimits& l, double extent, double v_max, double a_max) noexcept {
  if (!(extent > 0.0)) return;
  const double v = v_max / extent;
  const double a = a_max / extent;
  if (!std::isfinite(v) || !std::isfinite(a)) return;
  l.chidot = std::min(l.chidot, v);
  l.chiddot = std::min(l.chiddot, a);
}

// Status of one (extent, velocity limit, acceleration limit) triple.
[[nodiscard]] inline ProfileStatus check_axis(double extent, double v_max, double a_max) noexcept {
  if (!std::isfinite(extent) || !std::isfinite(v_max) || !std::isfinite(a_max)) return ProfileStatus::kNotFinite;
  if (extent < 0.0 || v_max < 0.0 || a_max < 0.0) return ProfileStatus::kNegative;
  if (extent > 0.0 && (v_max == 0.0 || a_max == 0.0)) return ProfileStatus::kZeroLimit;
  return ProfileStatus::kOk;
}

}  // namespace detail

// A rest-to-rest time-optimal profile of chi from 0 to 1 under |chidot| <= V and
// |chiddot| <= A. Trapezoidal when V^2 / A < 1 (T = 1/V + V/A, cruising at V), else
// triangular (peak sqrt(A), T = 2/sqrt(A)).
//
// Special cases:
//  - zero extent (both L and Theta zero, or default-constructed): valid, T = 0, chi(t) = 1
//    for t >= 0, all nominal velocities 0; next_chidot returns (1 - chi) / dt so that chi
//    reaches 1 in one cycle (nothing physical moves, so the jump costs nothing);
//  - invalid input (status() != kOk): T = 0, chi(t) = 0 and every velocity 0: it never
//    moves and never reports completion; no output is ever NaN.
class TrapezoidalProfile {
 public:
  // The zero-extent motion (valid, zero duration).
  TrapezoidalProfile() noexcept = default;

  // A Cartesian motion over a straight-line distance `distance` (m) and a rotation
  // angle `angle` (rad) about a fixed axis, both interpolated by chi. chi-speed limit
  // V = min(v_max / L, w_max / Theta), chi-acceleration limit A = min(a_max / L,
  // alpha_max / Theta), an axis with zero extent ignored, so the more restrictive of the
  // linear and angular limits times the profile.
  TrapezoidalProfile(double distance, double angle, const CartesianLimits& limits) noexcept {
    status_ = detail::check_axis(distance, limits.v_max, limits.a_max);
    if (status_ == ProfileStatus::kOk) status_ = detail::check_axis(angle, limits.w_max, limits.alpha_max);
    if (status_ != ProfileStatus::kOk) return;
    detail::ChiLimits l;
    detail::restrict_chi_limits(l, distance, limits.v_max, limits.a_max);
    detail::restrict_chi_limits(l, angle, limits.w_max, limits.alpha_max);
    if (std::isinf(l.chidot)) return;  // zero extent: the default zero motion
    build(l.chidot, l.chiddot);
  }

  // A profile straight from chi-limits: chidot_max (1/s) and chiddot_max (1/s^2), both
  // finite and > 0 (for joint-space or path motions that compute their own limits).
  [[nodiscard]] static TrapezoidalProfile from_chi_limits(double chidot_max, double chiddot_max) noexcept {
    TrapezoidalProfile p;
    if (!std::isfinite(chidot_max) || !std::isfinite(chiddot_max)) {
      p.status_ = ProfileStatus::kNotFinite;
    } else if (chidot_max < 0.0 || chiddot_max < 0.0) {
      p.status_ = ProfileStatus::kNegative;
    } else if (chidot_max == 0.0 || chiddot_max == 0.0) {
      p.status_ = ProfileStatus::kZeroLimit;
    } else {
      p.build(chidot_max, chiddot_max);
    }
    return p;
  }

  // A profile that never moves, carrying status s: for composite profiles that validate
  // their own inputs (kOk gives the zero-extent motion).
  [[nodiscard]] static TrapezoidalProfile with_status(ProfileStatus s) noexcept {
    TrapezoidalProfile p;
    p.status_ = s;
    return p;
  }

  [[nodiscard]] ProfileStatus status() const noexcept { return status_; }
  [[nodiscard]] bool valid() const noexcept { return status_ == ProfileStatus::kOk; }
  // True for the valid zero-extent motion (T = 0).
  [[nodiscard]] bool zero_motion() const noexcept { return valid() && !moving_; }
  // True when the cruise phase has zero length (the distance was too short for V).
  [[nodiscard]] bool triangular() const noexcept { return moving_ && triangular_; }

  [[nodiscard]] double duration() const noexcept { return duration_; }            // T (s)
  [[nodiscard]] double chidot_limit() const noexcept { return chidot_limit_; }    // V (1/s), 0 if not moving
  [[nodiscard]] double chiddot_limit() const noexcept { return chiddot_limit_; }  // A (1/s^2), 0 if not moving
  [[nodiscard]] double peak_chidot() const noexcept { return peak_; }  // V, or sqrt(A) if triangular (1/s)
  [[nodiscard]] double accel_time() const noexcept { return t_acc_; }  // length of each ramp (s)

  // Nominal profile at time t (s) since the start; t is clamped to [0, T].
  [[nodiscard]] double chi(double t) const noexcept {
    if (!valid() || std::isnan(t)) return 0.0;
    if (!moving_) return t >= 0.0 ? 1.0 : 0.0;
    if (t <= 0.0) return 0.0;
    if (t >= duration_) return 1.0;
    if (t < t_acc_) return 0.5 * chiddot_limit_ * t * t;
    if (t <= duration_ - t_acc_) return chi_acc_ + peak_ * (t - t_acc_);
    const double tr = duration_ - t;
    return 1.0 - 0.5 * chiddot_limit_ * tr * tr;
  }
  // 1/s
  [[nodiscard]] double chidot(double t) const noexcept {
    if (!moving_ || !(t > 0.0) || !(t < duration_)) return 0.0;
    if (t < t_acc_) return chiddot_limit_ * t;
    if (t <= duration_ - t_acc_) return peak_;
    return chiddot_limit_ * (duration_ - t);
  }
  // 1/s^2; at a phase boundary the value of the later phase.
  [[nodiscard]] double chiddot(double t) const noexcept {
    if (!moving_ || !(t >= 0.0) || !(t < duration_)) return 0.0;
    if (t < t_acc_) return chiddot_limit_;
    if (t < duration_ - t_acc_) return 0.0;
    return -chiddot_limit_;
  }

  // The nominal chi-velocity as a function of chi itself (1/s): the phase-plane curve
  // min(sqrt(2 A chi), peak, sqrt(2 A (1 - chi))), chi clamped to [0, 1]. It equals
  // chidot(t) wherever chi = chi(t), is symmetric (chidot_at(chi) = chidot_at(1 - chi)),
  // and is 0 at both ends: at chi = 0 it cannot start a motion on its own, which is why
  // the progress row uses next_chidot.
  [[nodiscard]] double chidot_at(double chi) const noexcept {
    if (!moving_ || !(chi > 0.0) || !(chi < 1.0)) return 0.0;
    const double two_a = 2.0 * chiddot_limit_;
    return std::min({std::sqrt(two_a * chi), peak_, std::sqrt(two_a * (1.0 - chi))});
  }

  // The chi-velocity to command for the next cycle of length dt (s), given the current
  // chi and the chi-velocity the last cycle actually applied (1/s). This is the value a
  // velocity-level progress row `chidot = next_chidot(...)` uses. With A the
  // chi-acceleration limit, it is the minimum of
  //  - chidot_prev + A dt (never negative: a negative or NaN chidot_prev counts as 0):
  //    the acceleration limit, so after a stall the motion resumes from its actual speed
  //    and never jumps back to the profile;
  //  - sqrt(2 A chi) + A dt / 2: the accelerating branch of chidot_at evaluated half a
  //    cycle ahead (the mean velocity over the coming cycle). This is how the start is
  //    handled: at chi = 0 it is A dt / 2 > 0, so a motion at rest at chi = 0 starts, and
  //    from rest it commands A dt (k + 1/2) in cycle k, whose sum puts chi exactly on the
  //    nominal 1/2 A t^2 at every cycle boundary;
  //  - the peak chi-velocity (cruise);
  //  - the stop limit: the largest speed from which a deceleration of A dt per cycle
  //    still comes to rest exactly at chi = 1, sqrt(2 A (1 - chi)) - A dt / 2 (the
  //    mirror of the start), and (1 - chi) / dt in the last cycle (1 - chi <= A dt^2 / 2),
  //    which lands chi on 1.
  // It is never negative, never above chidot_at(chi) except by at most A dt / 2 on the
  // accelerating branch, and rises by at most A dt per cycle. Integrating chi +=
  // next_chidot * dt with chidot_prev = the last command follows chi(t) (see the tests
  // for the measured tolerance) and ends on chi = 1 with 0 velocity. Returns 0 for chi
  // >= 1, an invalid profile, a non-finite chi or a dt that is not finite and > 0.
  [[nodiscard]] double next_chidot(double chi, double chidot_prev, double dt) const noexcept {
    if (!valid() || !std::isfinite(chi) || !std::isfinite(dt) || !(dt > 0.0) || !(chi < 1.0)) return 0.0;
    const double remaining = 1.0 - chi;  // > 0; > 1 if chi was driven below 0
    if (!moving_) return remaining / dt;
    const double prev = chidot_prev > 0.0 ? chidot_prev : 0.0;  // NaN -> 0; +inf -> no bound
    const double a_dt = chiddot_limit_ * dt;                    // 1/s
    const double from_start = std::sqrt(2.0 * chiddot_limit_ * std::max(chi, 0.0)) + 0.5 * a_dt;
    const double stop = remaining <= 0.5 * a_dt * dt ? remaining / dt
                                                     : std::sqrt(2.0 * chiddot_limit_ * remaining) - 0.5 * a_dt;
    const double v = std::min({prev + a_dt, from_start, peak_, stop});
    return v > 0.0 ? v : 0.0;
  }

 private:
  // chidot_max, chiddot_max finite and > 0.
  void build(double chidot_max, double chiddot_max) noexcept {
    const double v = chidot_max;
    const double a = chiddot_max;
    // Trapezoidal iff the ramps to V and back (V^2 / A of chi) fit in 1; written as
    // (V / A) * V so that an overflow reads as "does not fit" rather than NaN.
    const bool tri = !((v / a) * v < 1.0);
    const double peak = tri ? std::sqrt(a) : v;
    const double t_acc = peak / a;
    const double duration = tri ? 2.0 * t_acc : 1.0 / v + t_acc;
    if (!std::isfinite(duration) || !(duration > 0.0) || !std::isfinite(t_acc) || !(peak > 0.0)) {
      status_ = ProfileStatus::kOutOfRange;
      return;
    }
    moving_ = true;
    triangular_ = tri;
    chidot_limit_ = v;
    chiddot_limit_ = a;
    peak_ = peak;
    t_acc_ = t_acc;
    chi_acc_ = tri ? 0.5 : 0.5 * peak * t_acc;
    duration_ = duration;
  }

  ProfileStatus status_ = ProfileStatus::kOk;
  bool moving_ = false;      // valid and T > 0
  bool triangular_ = false;
  double chidot_limit_ = 0.0;   // V (1/s)
  double chiddot_limit_ = 0.0;  // A (1/s^2)
  double peak_ = 0.0;           // highest chidot reached (1/s)
  double t_acc_ = 0.0;          // duration of the acceleration (and of the deceleration) ramp (s)
  double chi_acc_ = 0.0;        // chi at the end of the acceleration ramp
  double duration_ = 0.0;       // T (s)
};

}  // namespace concerto::skill
