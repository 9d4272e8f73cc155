// Leaves that are QP variables or time: a robot's joint position, a feature variable and
// the time itself. Their Jacobian is a unit row in their group's columns.
#pragma once

#include "concerto/expr/expression.hpp"
#include "concerto/expr/variable_space.hpp"

namespace concerto::expr {

// Entry `index` of variable group G (a joint of a robot, or a feature variable).
template <class G>
struct GroupVariable {
  static constexpr bool kIsExpression = true;
  using Operands = expr::Operands<>;
  using Kind = Scalar;
  using Cols = Columns<typename G::BlockType>;
  int index = 0;

  template <class Context>
  [[nodiscard]] Result<Kind, Cols> eval(const Context& ctx) const noexcept {
    Result<Kind, Cols> r;
    r.value = ctx.template values<G>()[index];
    r.jacobian.setZero();
    r.jacobian(0, index) = 1.0;
    return r;
  }
};

// Joint position q_j (rad or m) of the robot G.
template <class G>
[[nodiscard]] constexpr GroupVariable<G> joint(int j) noexcept {
  static_assert(G::kIsRobot, "concerto: joint() reads a JointGroup; use feature() for feature variables");
  return {j};
}
// Feature variable chi_i of the feature group G.
template <class G>
[[nodiscard]] constexpr GroupVariable<G> feature(int i) noexcept {
  static_assert(!G::kIsRobot, "concerto: feature() reads a FeatureGroup; use joint() for robot joints");
  return {i};
}

// Time t (s); its Jacobian is the time column, so d/dt of any expression of it appears there.
struct Time {
  static constexpr bool kIsExpression = true;
  using Operands = expr::Operands<>;
  using Kind = Scalar;
  using Cols = Columns<TimeBlock>;

  template <class Context>
  [[nodiscard]] Result<Kind, Cols> eval(const Context& ctx) const noexcept {
    Result<Kind, Cols> r;
    r.value = ctx.time();
    r.jacobian(0, 0) = 1.0;
    return r;
  }
};
[[nodiscard]] constexpr Time time() noexcept { return {}; }

}  // namespace concerto::expr
