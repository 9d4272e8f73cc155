// CartesianMotion (Type I): the flange from its pose at activation to a target pose along a
// straight line with the orientation by slerp, timed by a trapezoidal profile in chi.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "concerto/expr.hpp"
#include "concerto/math/so3.hpp"
#include "concerto/skill/skill_type.hpp"
#include "concerto/skill/trapezoidal_profile.hpp"
#include "concerto/task/position_constraint.hpp"

namespace concerto::skill {

struct CartesianMotionParameters {
  Frame target;  // the flange's goal pose, base coordinates (m)
  CartesianLimits limits{0.1, 0.5, 0.5, 1.0};  // m/s, m/s^2, rad/s, rad/s^2 along the path
  double task_gain = 4.0;    // K of the task rows, 1/s
  double cycle_time = 0.001;  // dt of the controller, s
  int level = 1;              // of the task and the progress rows
};

// Feature variable chi in [0, 1] (group F, one entry) parametrizes the path pose
//   P(chi) = (R0 exp(chi omega), p0 + chi (p1 - p0)),  omega = log(R0' R1) (R0's coordinates).
// Task constraint (6 rows, weight w_t): the flange on P(chi), PositionConstraint with gain
//   K: J_flange qdot - J_P chidot = K (P(chi) (-) flange).
// Progress constraint (1 row, weight w_p): scale chidot = scale v(chi), scale the path length
//   in m (the angle in rad for a pure rotation), so its residual is a velocity comparable
//   with the task rows'; v(chi) the profile's rate at chi (TrapezoidalProfile::next_chidot
//   without its acceleration term), timed by both the linear and the angular limits.
// Hard bound on chidot: [0, chidot_prev + A dt], chidot_prev measured over the last cycle,
//   A the profile's chi acceleration: after a stall chi resumes within the acceleration
//   limit and never catches up in a jump, and s never runs backward.
// s = chi. done() once chi reached 1. Parameters set before activate().
template <class G, class F>
class CartesianMotion {
  static_assert(G::kIsRobot, "concerto: CartesianMotion moves the flange of a JointGroup");
  static_assert(!F::kIsRobot && F::size == 1, "concerto: CartesianMotion's chi is a FeatureGroup of one variable");

  using Chi = expr::GroupVariable<F>;
  using PathPose = decltype(expr::make_frame(
      expr::compose(expr::constant_rotation(std::declval<Eigen::Matrix3d>()),
                    expr::exp_map(Chi{0} * expr::constant(std::declval<Eigen::Vector3d>()))),
      expr::constant(std::declval<Eigen::Vector3d>()) + Chi{0} * expr::constant(std::declval<Eigen::Vector3d>())));
  using Task = task::PositionConstraint<expr::RobotFrame<G>, PathPose>;

 public:
  static constexpr SkillType kType = SkillType::kI;
  static constexpr int kRows = Task::kRows + 1;

  CartesianMotionParameters parameters{};
  SkillWeights weights{};

  // Starts from the flange's present pose: the path, the profile, chi = 0.
  template <class Context>
  void activate(Context& ctx) noexcept {
    const Frame start = ctx.template kinematics<G>().flange();
    const Eigen::Vector3d d = parameters.target.origin - start.origin;
    const Eigen::Vector3d omega = so3::log(start.rotation.transpose() * parameters.target.rotation);
    task_ = make_task(start, omega, d);
    task_.gain = parameters.task_gain;
    const double length = d.norm();
    const double angle = omega.norm();
    profile_ = TrapezoidalProfile(length, angle, parameters.limits);
    progress_scale_ = length > 0.0 ? length : (angle > 0.0 ? angle : 1.0);
    Eigen::Matrix<double, 1, 1> zero = Eigen::Matrix<double, 1, 1>::Zero();
    ctx.template set_values<F>(zero);
    s_ = 0.0;
    rate_ = 0.0;
    target_rate_ = 0.0;
  }

  template <class Context, class Writer>
  [[nodiscard]] bool write_task_rows(const Context& ctx, Writer& writer, SkillWeights factors) noexcept {
    task_.level = parameters.level;
    const double a_dt = profile_.chiddot_limit() * parameters.cycle_time;
    writer.template bound_variable<F>(0, 0.0, std::max(rate_, 0.0) + (profile_.zero_motion() ? kInfinity : a_dt));
    return task_.write(ctx, writer, factors.task * weights.task);
  }
  template <class Context, class Writer>
  [[nodiscard]] bool write_progress_rows(const Context& ctx, Writer& writer, SkillWeights factors) noexcept {
    target_rate_ = profile_.next_chidot(s_, kInfinity, parameters.cycle_time);
    return write_rate_row(ctx, writer, target_rate_, factors.progress * weights.progress);
  }
  template <class Context, class Writer>
  [[nodiscard]] bool write_progress_tracking(const Context& ctx, Writer& writer, double target, double target_rate,
                                             double gain, double weight) noexcept {
    return write_rate_row(ctx, writer, target_rate + gain * (target - s_), weight);
  }
  template <class Context>
  void step(const Context& ctx, double dt) noexcept {
    const double chi = ctx.template values<F>()[0];
    rate_ = dt > 0.0 ? (chi - s_) / dt : 0.0;
    s_ = chi;
  }

  [[nodiscard]] double progress() const noexcept { return s_; }
  [[nodiscard]] double progress_rate() const noexcept { return rate_; }
  [[nodiscard]] double nominal_progress_rate() const noexcept { return target_rate_; }
  [[nodiscard]] bool done() const noexcept { return s_ >= 1.0 - kDoneTolerance; }
  [[nodiscard]] const TrapezoidalProfile& profile() const noexcept { return profile_; }
  // The flange's error from the path pose at chi at the last write: [m; rad], base coordinates.
  [[nodiscard]] const task::KindRows<expr::FrameKind>& path_error() const noexcept { return task_.error; }

 private:
  static constexpr double kInfinity = std::numeric_limits<double>::infinity();
  static constexpr double kDoneTolerance = 1e-9;

  // The task on the path (R0 exp(chi omega), p0 + chi d) from start frame (R0, p0).
  [[nodiscard]] static Task make_task(const Frame& start, const Eigen::Vector3d& omega, const Eigen::Vector3d& d) noexcept {
    return Task{expr::flange<G>(),
                expr::make_frame(expr::compose(expr::constant_rotation(start.rotation),
                                               expr::exp_map(Chi{0} * expr::constant(omega))),
                                 expr::constant(start.origin) + Chi{0} * expr::constant(d))};
  }

  template <class Context, class Writer>
  [[nodiscard]] bool write_rate_row(const Context& ctx, Writer& writer, double rate, double weight) noexcept {
    const int row = writer.template claim<1>(parameters.level, weight);
    if (row < 0) return false;
    writer.add_jacobian(row, Chi{0}.eval(ctx), progress_scale_);
    writer.set_bounds(row, progress_scale_ * rate, progress_scale_ * rate);
    return true;
  }

  Task task_ = make_task(Frame{}, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
  TrapezoidalProfile profile_{};
  double progress_scale_ = 1.0;  // m (rad for a pure rotation)
  double s_ = 0.0;
  double rate_ = 0.0;         // measured ds/dt over the last cycle, 1/s
  double target_rate_ = 0.0;  // the progress row's rate this cycle, 1/s
};

}  // namespace concerto::skill
