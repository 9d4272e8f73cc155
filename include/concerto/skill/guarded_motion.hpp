// GuardedMotion (Type II): the control point (TCP or flange) moves along a direction until
// the force against the motion exceeds a threshold (contact); progress estimated from time.
#pragma once

#include <algorithm>
#include <cmath>
#include <utility>

#include "concerto/expr.hpp"
#include "concerto/skill/control_point.hpp"
#include "concerto/skill/skill_type.hpp"
#include "concerto/task/monitor.hpp"
#include "concerto/task/position_constraint.hpp"

namespace concerto::skill {

struct GuardedMotionParameters {
  Eigen::Vector3d direction = Eigen::Vector3d::UnitZ() * -1.0;  // of the motion, base coordinates (unit)
  double speed = 0.02;              // m/s
  double force_threshold = 10.0;    // N, the contact force against the motion that ends it
  double expected_distance = 0.05;  // m to the expected contact: scales the progress estimate
  double max_distance = 0.1;        // m: the target stops advancing here if no contact comes
  double task_gain = 4.0;           // K, 1/s
  int level = 1;
  // The point that travels and stops: the TCP (the flange while no tool is set), or the flange.
  ControlPoint control_point = ControlPoint::kTcp;
};

struct ContactEvent {};

// Task rows (6, weight w_t): the control point c (parameters.control_point, read on
// activation) on a target sliding from its pose at activation along the direction at the
// speed, PositionConstraint with gain K (the target's rate fed forward):
//   P(t) = (R0, p0 + clamp(t - t0, 0, t_stop) speed n),
// so the motion is position-controlled, as a position-controlled KUKA finds a surface. The contact monitor watches
// -n' F_meas (the environment's force against the motion, from input slot kWrenchSlot,
// base coordinates) above the threshold; on contact the target becomes c's pose. The force
// is the same about any point: only the motion depends on c.
// Progress estimate: s = min(1, speed (t - t0) / expected_distance), set to 1 on contact.
template <class G, int kWrenchSlot>
class GuardedMotion {
  static_assert(G::kIsRobot, "concerto: GuardedMotion moves a point of a JointGroup (its TCP or flange)");

 public:
  static constexpr SkillType kType = SkillType::kII;

 private:
  [[nodiscard]] static auto make_task(ControlPoint point, const Frame& start, double t0, double t_stop,
                                      const Eigen::Vector3d& velocity) noexcept {
    const auto travelled = expr::clamp(expr::time() - expr::constant(t0), expr::constant(0.0), expr::constant(t_stop));
    return task::position_constraint(
        control_frame<G>(point),
        expr::make_frame(expr::constant_rotation(start.rotation), expr::constant(start.origin) + travelled * expr::constant(velocity)),
        1.0);
  }
  [[nodiscard]] static auto make_monitor(const Eigen::Vector3d& direction, double threshold) noexcept {
    return task::monitor<ContactEvent>(expr::dot(expr::constant(Eigen::Vector3d(-direction)), expr::input<expr::Vector3, kWrenchSlot>()),
                                       task::MonitorCondition::kAbove, threshold);
  }
  using Task =
      decltype(make_task(ControlPoint::kTcp, std::declval<Frame>(), 0.0, 0.0, std::declval<Eigen::Vector3d>()));
  using ContactMonitor = decltype(make_monitor(std::declval<Eigen::Vector3d>(), 0.0));

 public:
  using Operands = expr::Operands<Task, ContactMonitor>;
  static constexpr int kRows = Task::kRows;

  GuardedMotionParameters parameters{};
  SkillWeights weights{};

  template <class Context>
  void activate(Context& ctx) noexcept {
    point_ = parameters.control_point;
    start_ = control_pose(ctx.template kinematics<G>(), point_);
    t0_ = ctx.time();
    direction_ = parameters.direction.normalized();
    const double speed = std::max(parameters.speed, 0.0);
    const double t_stop = speed > 0.0 ? parameters.max_distance / speed : 0.0;
    task_ = make_task(point_, start_, t0_, t_stop, speed * direction_);
    task_.gain = parameters.task_gain;
    monitor_ = make_monitor(direction_, parameters.force_threshold);
    monitor_.activate();
    contact_ = false;
    contact_fired_ = false;
    estimate_ = 0.0;
    rate_ = 0.0;
  }
  template <class Context, class Writer>
  [[nodiscard]] bool write_task_rows(const Context& ctx, Writer& writer, SkillWeights factors) noexcept {
    task_.level = parameters.level;
    return task_.write(ctx, writer, factors.task * weights.task);
  }
  template <class Context, class Writer>
  [[nodiscard]] bool write_progress_rows(const Context&, Writer&, SkillWeights) noexcept {
    return true;  // Type II: the progress is never controlled
  }
  template <class Context>
  void step(const Context& ctx, double dt) noexcept {
    contact_fired_ = monitor_.update(ctx);
    if (contact_fired_ && !contact_) {
      contact_ = true;
      // Stop where the control point is, not where the target got to (any lag behind the
      // target would otherwise be pressed into the surface).
      task_ = make_task(point_, control_pose(ctx.template kinematics<G>(), point_), 0.0, 0.0, Eigen::Vector3d::Zero());
      task_.gain = parameters.task_gain;
    }
    const double previous = estimate_;
    estimate_ = contact_ ? 1.0
                         : std::clamp(parameters.speed * (ctx.time() - t0_) / parameters.expected_distance, 0.0, 1.0);
    rate_ = dt > 0.0 ? (estimate_ - previous) / dt : 0.0;
  }

  [[nodiscard]] double progress() const noexcept { return estimate_; }
  [[nodiscard]] double progress_rate() const noexcept { return rate_; }
  [[nodiscard]] double nominal_progress_rate() const noexcept {
    return contact_ ? 0.0 : parameters.speed / parameters.expected_distance;
  }
  [[nodiscard]] bool contact() const noexcept { return contact_; }
  // True in the cycle whose step() saw the contact force cross the threshold.
  [[nodiscard]] bool contact_event() const noexcept { return contact_fired_; }
  [[nodiscard]] double contact_force() const noexcept { return monitor_.value(); }  // -n' F_meas, N
  // The point that travels since the last activation.
  [[nodiscard]] ControlPoint control_point() const noexcept { return point_; }

 private:
  ControlPoint point_ = ControlPoint::kTcp;
  Frame start_{};
  double t0_ = 0.0;
  Eigen::Vector3d direction_ = -Eigen::Vector3d::UnitZ();
  Task task_ = make_task(ControlPoint::kTcp, Frame{}, 0.0, 0.0, Eigen::Vector3d::Zero());
  ContactMonitor monitor_ = make_monitor(-Eigen::Vector3d::UnitZ(), 0.0);
  bool contact_ = false;
  bool contact_fired_ = false;
  double estimate_ = 0.0;
  double rate_ = 0.0;
};

}  // namespace concerto::skill
