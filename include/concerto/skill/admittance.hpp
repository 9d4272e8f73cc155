// Admittance (Type III): the control point (TCP or flange) moves with a measured wrench,
// twist = A W, at velocity level; no progress. A position-controlled robot yields only so.
#pragma once

#include "concerto/expr.hpp"
#include "concerto/skill/control_point.hpp"
#include "concerto/skill/reactive_skill.hpp"
#include "concerto/task/velocity_constraint.hpp"

namespace concerto::skill {

struct AdmittanceParameters {
  double linear_gain = 0.0025;  // (m/s)/N
  double angular_gain = 0.05;   // (rad/s)/(N m)
  int level = 1;
  // The point whose twist follows the wrench: the TCP (the flange while no tool is set), or
  // the flange. The wrench read must be about the same point (WrenchCompensationSettings::about).
  ControlPoint control_point = ControlPoint::kTcp;
};

// Rows (6, weight w_t): J_c x = [a_lin F; a_ang tau], with c the control point
// (parameters.control_point, read on activation) and W = [F; tau] the wrench the
// environment applies, tau about c's origin, base coordinates (N, N m), read from the
// context's inputs at doubles [kWrenchSlot, kWrenchSlot + 6). The twist's linear part is
// the velocity of c's origin: a torque alone turns the robot about c, which stays put.
template <class G, int kWrenchSlot>
class Admittance : public ReactiveSkill {
  static_assert(G::kIsRobot, "concerto: Admittance moves a point of a JointGroup (its TCP or flange)");
  using Row = task::VelocityConstraint<expr::RobotFrame<G>, expr::Input<expr::Vector6, kWrenchSlot>>;

 public:
  using Operands = expr::Operands<Row>;
  static constexpr int kRows = Row::kRows;

  AdmittanceParameters parameters{};

  template <class Context>
  void activate(Context&) noexcept {
    point_ = parameters.control_point;
    row_.expression = control_frame<G>(point_);
  }
  template <class Context, class Writer>
  [[nodiscard]] bool write_task_rows(const Context& ctx, Writer& writer, SkillWeights factors) noexcept {
    row_.gain << Eigen::Vector3d::Constant(parameters.linear_gain), Eigen::Vector3d::Constant(parameters.angular_gain);
    row_.level = parameters.level;
    return row_.write(ctx, writer, factors.task * weights.task);
  }
  // The twist the wrench asked for at the last write, [m/s; rad/s], base coordinates.
  [[nodiscard]] const task::KindRows<expr::FrameKind>& commanded_twist() const noexcept { return row_.target_rate; }
  // The point the twist moves since the last activation.
  [[nodiscard]] ControlPoint control_point() const noexcept { return point_; }

 private:
  ControlPoint point_ = ControlPoint::kTcp;
  Row row_{control_frame<G>(point_), {}};
};

}  // namespace concerto::skill
