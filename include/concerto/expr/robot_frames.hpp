// Leaves that read a robot's kinematics from the context: the flange frame, the tool (TCP)
// frame and the frame of any link, with the geometric Jacobian (twist of the frame origin, cell coordinates).
#pragma once

#include "concerto/expr/expression.hpp"
#include "concerto/expr/variable_space.hpp"

namespace concerto::expr {

// The frame of link `link` of robot G (the child link of joint `link`, 0-based), the
// flange when link == kFlange, or the TCP (the flange times the model's tool) when link == kTool. The kinematics was computed when the joint positions were
// set, so any number of these cost one copy each.
template <class G>
struct RobotFrame {
  static_assert(G::kIsRobot, "concerto: robot frames belong to a JointGroup");
  static constexpr bool kIsExpression = true;
  using Operands = expr::Operands<>;
  static constexpr int kFlange = -1;
  static constexpr int kTool = -2;
  using Kind = FrameKind;
  using Cols = Columns<typename G::BlockType>;
  int link = kFlange;

  template <class Context>
  [[nodiscard]] Result<Kind, Cols> eval(const Context& ctx) const noexcept {
    const auto& kin = ctx.template kinematics<G>();
    Result<Kind, Cols> r;
    if (link == kFlange) {
      r.value = kin.flange();
      r.jacobian = kin.flange_jacobian();
    } else if (link == kTool) {
      r.value = kin.tool();
      r.jacobian = kin.tool_jacobian();
    } else {
      r.value = kin.link_frame(link);
      kin.point_jacobian(link, r.value.origin, r.jacobian);
    }
    return r;
  }
};

template <class G>
[[nodiscard]] constexpr RobotFrame<G> flange() noexcept {
  return {RobotFrame<G>::kFlange};
}
template <class G>
[[nodiscard]] constexpr RobotFrame<G> tool() noexcept {
  return {RobotFrame<G>::kTool};
}
template <class G>
[[nodiscard]] constexpr RobotFrame<G> link_frame(int link) noexcept {
  return {link};
}

}  // namespace concerto::expr
