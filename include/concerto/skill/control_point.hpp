// The point of a robot a Cartesian skill moves, holds and reads its target and start pose
// at: the tool centre point (ChainModel::set_tool) by default, or the flange.
#pragma once

#include <cstdint>

#include "concerto/core/frame.hpp"
#include "concerto/expr/robot_frames.hpp"

namespace concerto::skill {

// A skill's parameters choose it; the skill reads it on activate() and keeps it until its
// next activation. With no tool set the TCP is the flange, so kTcp and kFlange act alike.
// The wrench a skill reads must be about the same point (WrenchCompensationSettings::about,
// control/control_point_rule.hpp refuses a machine whose skills disagree with it).
enum class ControlPoint : std::uint8_t {
  kTcp,     // the tool centre point: targets, start poses, twists and depths are the TCP's
  kFlange,  // the flange (the chain's last frame): for tasks specified on it (the paper's cell)
};

[[nodiscard]] constexpr const char* to_string(ControlPoint p) noexcept {
  switch (p) {
    case ControlPoint::kTcp: return "tcp";
    case ControlPoint::kFlange: return "flange";
  }
  return "unknown";
}

// The control point of robot G as an expression (pose and geometric Jacobian, cell
// coordinates, the twist's velocity that of the point itself). One type for both points.
template <class G>
[[nodiscard]] constexpr expr::RobotFrame<G> control_frame(ControlPoint p) noexcept {
  return p == ControlPoint::kFlange ? expr::flange<G>() : expr::tool<G>();
}

// Its pose in this cycle's kinematics (ChainFrames or ChainKinematics: cell coordinates, m).
template <class Kinematics>
[[nodiscard]] const Frame& control_pose(const Kinematics& kinematics, ControlPoint p) noexcept {
  return p == ControlPoint::kFlange ? kinematics.flange() : kinematics.tool();
}

}  // namespace concerto::skill
