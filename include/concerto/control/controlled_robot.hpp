// One robot as the controller's type sees it: its joint group and its wrench input slot.
// Its data is split in four by who writes it (ros2_control's read / update / write split).
#pragma once

namespace concerto::control {

inline constexpr int kNoWrench = -1;

// A Controller keeps four parts per robot, each with one writer, which its accessors
// enforce (const where the caller must not write):
//   RobotConfiguration<R>  the application, not RT (before start, between runs): limits, names,
//                          wrench compensation; Controller::robot_configuration<I>(), mutable;
//   RobotInputs<R>         the port, before each update(): joint state, raw wrench, whether the
//                          robot takes commands; Controller::robot_inputs<I>(), mutable;
//   RobotOutput<R>         the controller's update(), for the port after it: the joint command;
//                          Controller::robot_output<I>(), const;
//   RobotControlState<R>   the controller alone, carried between cycles: q_cmd, qdot, bounds,
//                          the last reading, the torque-wrench estimator;
//                          Controller::robot_control_state<I>(), const.
//
// G: the robot's expr::JointGroup. kWrenchSlot: where its skills read the wrench at the TCP
// (base coordinates, [F; tau], six inputs of the context), or kNoWrench.
template <class G, int kWrenchSlot = kNoWrench>
struct Robot {
  static_assert(G::kIsRobot, "concerto: a controlled robot is a JointGroup");
  using Group = G;
  static constexpr int kDof = G::size;
  static constexpr int kWrench = kWrenchSlot;
};

}  // namespace concerto::control
