// Skills that read inputs, for the compile checks of the input slots a controller provides:
// the library's guarded motion, and a user's own skills written outside the library (one
// that reads a second sensor at input slot 8 through its expressions, one that forgets to
// declare what it evaluates, one whose own expression node forgets it). One robot (an
// iiwa's 7 joints), one region of the skill and a hold.
#pragma once

#include "concerto/control/controller.hpp"
#include "concerto/expr.hpp"
#include "concerto/fsm/machine.hpp"
#include "concerto/skill/guarded_motion.hpp"
#include "concerto/skill/hold.hpp"
#include "concerto/skill/reactive_skill.hpp"
#include "concerto/task/velocity_constraint.hpp"

namespace concerto::compile_check {

using Arm = expr::JointGroup<0, 7>;
using UserContext = expr::EvalContext<expr::VariableSpace<Arm>, 16, 8>;
struct Pressing { static constexpr const char* kName = "pressing"; };
struct Resting { static constexpr const char* kName = "resting"; };

// Admittance to a wrench measured by a second sensor, written to inputs [8, 14).
struct PressWithSensor : skill::ReactiveSkill {
  using Row = task::VelocityConstraint<expr::RobotFrame<Arm>, expr::Input<expr::Vector6, 8>>;
  using Operands = expr::Operands<Row>;
  static constexpr int kRows = Row::kRows;
  Row row{expr::flange<Arm>(), expr::input<expr::Vector6, 8>()};
  template <class Context, class Writer>
  bool write_task_rows(const Context& ctx, Writer& writer, skill::SkillWeights factors) noexcept {
    return row.write(ctx, writer, factors.task * weights.task);
  }
};

struct SkillWithoutOperands : skill::ReactiveSkill {
  static constexpr int kRows = 1;
  template <class Context, class Writer>
  bool write_task_rows(const Context&, Writer&, skill::SkillWeights) noexcept {
    return true;
  }
};

// An expression node that declares no Operands, used by a skill that does.
struct NodeWithoutOperands {
  static constexpr bool kIsExpression = true;
  using Kind = expr::Scalar;
  using Cols = expr::NoColumns;
  template <class Context>
  expr::Result<Kind, Cols> eval(const Context&) const noexcept {
    return {0.0, {}};
  }
};
struct SkillOfUndeclaredNode : skill::ReactiveSkill {
  using Operands = expr::Operands<NodeWithoutOperands>;
  static constexpr int kRows = 1;
  template <class Context, class Writer>
  bool write_task_rows(const Context&, Writer&, skill::SkillWeights) noexcept {
    return true;
  }
};

template <class Skill>
using OneSkillMachine = fsm::Machine<fsm::Regions<fsm::Region<
    Pressing, fsm::StateList<fsm::State<Pressing, Skill>, fsm::State<Resting, skill::Hold<Arm>>>, fsm::TransitionTable<>>>>;

}  // namespace concerto::compile_check
