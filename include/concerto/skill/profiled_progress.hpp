// The progress of a profiled Type I motion: chi in [0, 1] driven along a trapezoidal
// profile by one velocity-level row, with the acceleration bound that makes it resume
// smoothly after a stall. Shared by CartesianMotion and JointMotion.
#pragma once

#include <algorithm>
#include <limits>

#include "concerto/expr/variables.hpp"
#include "concerto/skill/trapezoidal_profile.hpp"

namespace concerto::skill {

// Progress row (1 row): scale chidot = scale v(chi), v(chi) the profile's rate at chi
// (next_chidot without its acceleration term); scale is the motion's extent (m, or rad
// for a pure rotation or a joint motion), so the row's residual is a velocity comparable
// with the task rows'. Hard bound: chidot in [0, chidot_prev + A dt], chidot_prev measured
// over the last cycle, A the profile's chi acceleration: after a stall chi resumes within
// the acceleration limit, never catches up in a jump and never runs backward. s = chi.
template <class F>
class ProfiledProgress {
  static_assert(!F::kIsRobot && F::size == 1, "concerto: a profiled progress is a FeatureGroup of one variable");
  using Chi = expr::GroupVariable<F>;

 public:
  // Starts a motion: chi restarts at 0 (the caller sets the context's chi).
  void start(const TrapezoidalProfile& profile, double scale) noexcept {
    profile_ = profile;
    scale_ = scale > 0.0 ? scale : 1.0;
    s_ = 0.0;
    rate_ = 0.0;
    target_rate_ = 0.0;
  }
  // First in a cycle (with the task rows): the chidot bound and this cycle's profile rate,
  // which a composition reads as the nominal rate even where it replaces the progress row.
  template <class Writer>
  void bound_rate(Writer& writer, double dt) noexcept {
    const double step = profile_.zero_motion() ? kInfinity : profile_.chiddot_limit() * dt;
    writer.template bound_variable<F>(0, 0.0, std::max(rate_, 0.0) + step);
    target_rate_ = profile_.next_chidot(s_, kInfinity, dt);
  }
  template <class Context, class Writer>
  [[nodiscard]] bool write_progress_row(const Context& ctx, Writer& writer, int level, double weight) noexcept {
    return write_rate_row(ctx, writer, level, weight, target_rate_);
  }
  // The coupling of a composition in place of the progress row: chidot = rate + K (target - s).
  template <class Context, class Writer>
  [[nodiscard]] bool write_tracking_row(const Context& ctx, Writer& writer, int level, double weight, double target,
                                        double target_rate, double gain) noexcept {
    return write_rate_row(ctx, writer, level, weight, target_rate + gain * (target - s_));
  }
  template <class Context>
  void step(const Context& ctx, double dt) noexcept {
    const double chi = ctx.template values<F>()[0];
    rate_ = dt > 0.0 ? (chi - s_) / dt : 0.0;
    s_ = chi;
  }

  [[nodiscard]] double progress() const noexcept { return s_; }
  [[nodiscard]] double rate() const noexcept { return rate_; }
  [[nodiscard]] double target_rate() const noexcept { return target_rate_; }
  [[nodiscard]] bool done() const noexcept { return s_ >= 1.0 - kDoneTolerance; }
  [[nodiscard]] const TrapezoidalProfile& profile() const noexcept { return profile_; }

 private:
  static constexpr double kInfinity = std::numeric_limits<double>::infinity();
  static constexpr double kDoneTolerance = 1e-9;

  template <class Context, class Writer>
  [[nodiscard]] bool write_rate_row(const Context& ctx, Writer& writer, int level, double weight,
                                    double rate) noexcept {
    const int row = writer.template claim<1>(level, weight);
    if (row < 0) return false;
    writer.add_jacobian(row, Chi{0}.eval(ctx), scale_);
    writer.set_bounds(row, scale_ * rate, scale_ * rate);
    return true;
  }

  TrapezoidalProfile profile_{};
  double scale_ = 1.0;
  double s_ = 0.0;
  double rate_ = 0.0;         // measured ds/dt over the last cycle, 1/s
  double target_rate_ = 0.0;  // the progress row's rate this cycle, 1/s
};

}  // namespace concerto::skill
