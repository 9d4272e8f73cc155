// One robot as the controller sees it: its joint group and wrench input slot (types), its
// limits (configuration), the port's inputs of this cycle and the command it gets back.
#pragma once

#include <cstdint>

#include <Eigen/Core>

#include "concerto/port/joint_command.hpp"
#include "concerto/port/joint_state.hpp"
#include "concerto/port/wrench.hpp"
#include "concerto/sensing/flange_wrench_estimator.hpp"
#include "concerto/sensing/wrench_compensator.hpp"
#include "concerto/task/joint_limits.hpp"

namespace concerto::control {

inline constexpr int kNoWrench = -1;

// G: the robot's expr::JointGroup. kWrenchSlot: where its skills read the wrench at the TCP
// (base coordinates, [F; tau], six inputs of the context), or kNoWrench.
template <class G, int kWrenchSlot = kNoWrench>
struct Robot {
  static_assert(G::kIsRobot, "concerto: a controlled robot is a JointGroup");
  using Group = G;
  static constexpr int kDof = G::size;
  static constexpr int kWrench = kWrenchSlot;
};

// The channel between a port and the controller for one robot (ros2_control's read /
// update / write split): the port writes `measured` and `wrench` before update(), reads
// `command` after it.
template <class R>
struct RobotChannel {
  using Vector = Eigen::Matrix<double, R::kDof, 1>;

  // Configuration.
  task::JointLimits<R::kDof> limits;
  const char* name = "robot";
  const char* speed_limit_name = "flange speed";  // its flange speed limit in cycle reports
  // The payload, the sensor's frame and bias: what the skills read is wrench_compensation's
  // output, at the TCP in cell coordinates (tare: wrench_compensation.request_tare()).
  WrenchCompensator wrench_compensation;
  // A robot that reports external joint torques but no wrench (the iiwa over Sunrise FRI):
  // when set, the controller itself writes `wrench` from measured.external_torque through
  // torque_wrench (configured by the application) once per new sample, with the flange
  // Jacobian and rotation of this cycle's kinematics (no second forward pass), before it
  // checks the inputs; the port then leaves `wrench` alone.
  bool wrench_from_joint_torques = false;
  FlangeWrenchEstimator<R::kDof> torque_wrench;

  // Inputs of this cycle (from the port).
  JointState<R::kDof> measured;
  // The raw wrench, used when R::kWrench != kNoWrench: sensor axes about the sensor origin
  // (wrench_compensation's sensor frame; the identity, the default, makes it the flange).
  Wrench wrench;
  // The robot executes this cycle's command (an FRI session commanding and this cycle's
  // reply going out, its drives enabled). While it does not, the controller holds it: its
  // velocity is zero in the QP (the other robots plan around it standing), its command
  // stays the last one it took (where a position-controlled robot holds itself), and when
  // it accepts commands again it starts from rest from there, without catching up.
  bool accepts_commands = true;

  // Output of this cycle (to the port): positions and their velocity feed-forward.
  JointCommand<R::kDof> command;

  // The controller's own state (read-only for ports and tests).
  Vector q_cmd = Vector::Zero();  // rad: the commanded position, kept within max_tracking_error of the measured one
  Vector qdot = Vector::Zero();   // rad/s: the commanded velocity of the last cycle
  task::JointVelocityBounds<R::kDof> bounds;
  Eigen::Vector3d flange_velocity = Eigen::Vector3d::Zero();  // m/s, base coordinates, of the last command at the measured pose
  // The last reading that passed its check, to bound how far the next one may have moved.
  Vector last_reading = Vector::Zero();  // rad
  std::int64_t last_reading_stamp_ns = 0;
  bool has_last_reading = false;
  std::int64_t last_torque_stamp_ns = -1;  // the sample torque_wrench last took
};

}  // namespace concerto::control
