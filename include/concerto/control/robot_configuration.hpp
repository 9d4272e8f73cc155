// What the application configures for one robot of a controller (not RT: before the first
// update() or between runs): its joint limits, its names in reports, its wrench compensation.
#pragma once

#include "concerto/sensing/wrench_compensator.hpp"
#include "concerto/task/joint_limits.hpp"

namespace concerto::control {

// R: a control::Robot<G, slot>. The controller reads it every cycle and never writes it,
// except the wrench compensation's tare (below). Written through
// Controller::robot_configuration<I>() by the application, never by a port or a skill.
template <class R>
struct RobotConfiguration {
  // Position (rad, or m for a prismatic joint), velocity (rad/s) and acceleration (rad/s^2)
  // limits: until they pass their check, nothing is commanded (kConfigurationInvalid).
  task::JointLimits<R::kDof> limits;
  const char* name = "robot";
  const char* speed_limit_name = "flange speed";  // its flange speed limit in cycle reports
  // The payload, the sensor's frame and bias: what the skills read is wrench_compensation's
  // output, at the TCP in cell coordinates. Its bias is a calibration the application asks
  // for (wrench_compensation.request_tare(): lock-free, from any thread, also while the
  // cycles run) and the next cycle records; nothing else in it changes while cycles run.
  WrenchCompensator wrench_compensation;
};

}  // namespace concerto::control
