// The arm behind a simulated FRI controller (Sunrise or KRC): what the controller measures
// and what happens to the positions it accepts from the client. Without one, a simulated
// controller is its own perfect servo (measured = commanded + a fixed tracking offset, no
// external load), which is what the session tests need; the demo plugs in a simulated
// world (servo lag, grippers, contacts, a person's pushes) through this interface.
// Not RT: it is called from the simulated controller's thread.
#pragma once

#include <array>
#include <cstdint>

namespace concerto::fri {

inline constexpr int kSimulatedArmJoints = 7;
using SimulatedJointArray = std::array<double, kSimulatedArmJoints>;

// One sample of the arm, as the controller reports it.
struct SimulatedArmSample {
  SimulatedJointArray measured_position{};  // rad
  SimulatedJointArray external_torque{};    // N m: the torques the environment exerts on the joints
  // The controller's own estimate of the wrench at its TCP (the LWR4's estExtTcpFT, with
  // the TCP at the flange): force (N) then torque (N m) about the flange origin, flange
  // coordinates, exerted by the environment on the robot. Sunrise FRI carries none.
  std::array<double, 6> tcp_wrench{};
  // The arm's digital inputs (bit i: the controller's i-th boolean input, e.g. a gripper's
  // end switch), as the controller reports them to the client.
  std::uint16_t inputs = 0;
};

class SimulatedArm {
 public:
  virtual ~SimulatedArm() = default;
  // Called once per message the controller sends, before it is built: the arm moves for
  // dt (s) towards `commanded` (rad, the position the controller last accepted from the
  // client, or its own while nobody commands), its outputs set as the client last wrote
  // them (bit i: the controller's i-th boolean output), and it reports where it is.
  virtual void step(const SimulatedJointArray& commanded, std::uint16_t outputs, double dt,
                    SimulatedArmSample& sample) noexcept = 0;
};

}  // namespace concerto::fri
