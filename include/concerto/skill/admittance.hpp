// Admittance (Type III): the flange moves with a measured wrench, twist = A W, at velocity
// level; no progress. A position-controlled robot yields to a push only through this row.
#pragma once

#include "concerto/expr.hpp"
#include "concerto/skill/reactive_skill.hpp"
#include "concerto/task/velocity_constraint.hpp"

namespace concerto::skill {

struct AdmittanceParameters {
  double linear_gain = 0.0025;  // (m/s)/N
  double angular_gain = 0.05;   // (rad/s)/(N m)
  int level = 1;
};

// Rows (6, weight w_t): J_flange x = [a_lin F; a_ang tau], the wrench W = [F; tau] the
// environment applies at the flange origin, base coordinates (N, N m), read from the
// context's inputs at doubles [kWrenchSlot, kWrenchSlot + 6).
template <class G, int kWrenchSlot>
class Admittance : public ReactiveSkill {
  static_assert(G::kIsRobot, "concerto: Admittance moves the flange of a JointGroup");
  using Row = task::VelocityConstraint<expr::RobotFrame<G>, expr::Input<expr::Vector6, kWrenchSlot>>;

 public:
  using Operands = expr::Operands<Row>;
  static constexpr int kRows = Row::kRows;

  AdmittanceParameters parameters{};

  template <class Context, class Writer>
  [[nodiscard]] bool write_task_rows(const Context& ctx, Writer& writer, SkillWeights factors) noexcept {
    row_.gain << Eigen::Vector3d::Constant(parameters.linear_gain), Eigen::Vector3d::Constant(parameters.angular_gain);
    row_.level = parameters.level;
    return row_.write(ctx, writer, factors.task * weights.task);
  }
  // The twist the wrench asked for at the last write, [m/s; rad/s], base coordinates.
  [[nodiscard]] const task::KindRows<expr::FrameKind>& commanded_twist() const noexcept { return row_.target_rate; }

 private:
  Row row_{expr::flange<G>(), {}};
};

}  // namespace concerto::skill
