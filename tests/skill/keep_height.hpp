// The worked example of include/concerto/skill/README.md: a user's Type III skill that keeps
// a robot's flange at a height, written as a user writes one (the guide quotes this file).
#pragma once

#include "concerto/expr.hpp"
#include "concerto/skill/reactive_skill.hpp"
#include "concerto/task/position_constraint.hpp"

namespace concerto::test {

// guide example begin
// KeepHeight (Type III): the flange origin's z (m, base coordinates) is held at the height it
// had at activation plus `offset`, through one position-level task row
//   J_z x = K (z_d - z),
// so a height error decays as exp(-K t); x, y and the orientation stay free for other skills.
template <class G>
class KeepHeight : public skill::ReactiveSkill {  // kType = kIII, weights and the progress side
  static_assert(G::kIsRobot, "KeepHeight holds the flange of a JointGroup");
  using Height = decltype(expr::z_of(expr::origin(expr::flange<G>())));
  using Row = task::PositionConstraint<Height, expr::Constant<expr::Scalar>>;

 public:
  using Operands = expr::Operands<Row>;  // what it evaluates: the controller walks it for inputs
  static constexpr int kRows = Row::kRows;  // 1

  double offset = 0.0;  // m, added to the height at activation
  double gain = 4.0;    // K, 1/s
  int level = 1;

  template <class Context>
  void activate(Context& ctx) noexcept {
    row_.target.value = row_.model.eval(ctx).value + offset;  // the measured pose, this cycle
  }
  template <class Context, class Writer>
  [[nodiscard]] bool write_task_rows(const Context& ctx, Writer& writer, skill::SkillWeights factors) noexcept {
    row_.gain = gain;
    row_.level = level;
    return row_.write(ctx, writer, factors.task * weights.task);
  }
  [[nodiscard]] double height_error() const noexcept { return row_.error[0]; }  // z_d - z at the last write, m
  [[nodiscard]] double target_height() const noexcept { return row_.target.value; }  // z_d, m

 private:
  Row row_{expr::z_of(expr::origin(expr::flange<G>())), expr::constant(0.0)};
};
// guide example end

}  // namespace concerto::test
