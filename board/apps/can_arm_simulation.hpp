// A 7-joint arm (the iiwa14's kinematics) on CiA 402 drives over CAN, in simulation: three
// buses at 1 Mbit/s and 1 kHz (3 + 2 + 2 drives: seven do not fit one bus), a CANopen master
// per bus, simulated drives, and the controller running a JointMotion then holding.
// The board configuration of issue 7, shared by `concerto-demo --port can` and its test.
#pragma once

#include <array>
#include <cstdint>
#include <memory>

#include "concerto/control/controller.hpp"
#include "concerto/fsm/machine.hpp"
#include "concerto/skill/hold.hpp"
#include "concerto/skill/joint_motion.hpp"
#include "socketcan/canopen_master.hpp"
#include "socketcan/sim/in_process_bus.hpp"
#include "socketcan/sim/simulated_drive.hpp"

namespace concerto::board {

namespace can_arm {
using Arm = expr::JointGroup<0, 7>;
using Chi = expr::FeatureGroup<1, 1>;
using Context = expr::EvalContext<expr::VariableSpace<Arm, Chi>, 4, 4>;
struct Move { static constexpr const char* kName = "joint motion"; };
struct Stay { static constexpr const char* kName = "hold"; };
struct Safe { static constexpr const char* kName = "safe stop"; };
using Region = fsm::Region<Move,
                           fsm::StateList<fsm::State<Move, skill::JointMotion<Arm, Chi>>, fsm::State<Stay, skill::Hold<Arm>>,
                                          fsm::State<Safe, skill::Hold<Arm>>>,
                           fsm::TransitionTable<fsm::Transition<fsm::AnyState, fsm::Fault, Safe>,
                                                fsm::Transition<Move, fsm::Done, Stay>>>;
using Machine = fsm::Machine<fsm::Regions<Region>>;
using Controller = control::Controller<Machine, Context, 24, 1, control::Robot<Arm>>;
struct NoDevices {};

// Bus b carries joints [kFirstJoint[b], kFirstJoint[b] + kDrivesOn[b]), node ids 1 + joint.
inline constexpr std::array<int, 3> kDrivesOn{3, 2, 2};
inline constexpr std::array<int, 3> kFirstJoint{0, 3, 5};
inline constexpr double kCountsPerRadian = 1048576.0 / 6.283185307179586;  // a 2^20-count encoder on the joint
}  // namespace can_arm

struct CanArmSummary {
  bool operational = false;           // every bus started (boot, SDO configuration, NMT start)
  bool enabled = false;               // every drive in operation enabled
  double bring_up_s = 0.0;            // power on to every drive enabled
  std::array<double, 3> bus_load{};   // worst-case load of each bus (fraction of the cycle)
  bool reached = false;               // the joint motion finished
  double motion_s = 0.0;              // its duration
  double motion_nominal_s = 0.0;      // its profile's duration
  double max_tracking_error = 0.0;    // rad, |q_cmd - q_measured| over the motion (servo lag and the SYNC pipeline)
  double final_error = 0.0;           // rad, |q_measured - goal| after the hold, largest joint
  double final_hold_error = 0.0;      // rad, |q_hold - q_measured| after the hold: the hold captures the
                                      // measured position when the motion's progress completes
  std::uint64_t malformed_frames = 0;
  std::uint64_t send_failures = 0;
  std::uint32_t controller_faults = 0;
  socketcan::MasterFault master_fault = socketcan::MasterFault::kNone;
};

class CanArmSimulation {
 public:
  static constexpr std::int64_t kPeriodNs = 1'000'000;

  CanArmSimulation();  // not RT: builds the buses, drives, masters and the controller

  // Powers the drives on, configures and starts every bus, enables every drive (at most 2 s
  // simulated). False, with the fault in summary(), when a bus does not come up.
  bool bring_up() noexcept;
  // One 1 kHz cycle once up: the masters' drains and sends, the controller, the drives.
  void step() noexcept;
  // bring_up(), then the motion to its end and `hold_s` of holding.
  CanArmSummary run(double hold_s) noexcept;

  [[nodiscard]] const can_arm::Controller& controller() const noexcept { return *controller_; }
  [[nodiscard]] const CanArmSummary& summary() const noexcept { return summary_; }
  [[nodiscard]] Eigen::Matrix<double, 7, 1> goal() const noexcept;

 private:
  void cycle_masters() noexcept;
  void step_drives() noexcept;
  [[nodiscard]] socketcan::MasterFault first_fault() const noexcept;

  socketcan::InProcessBus<4, 64> bus0_;
  socketcan::InProcessBus<3, 64> bus1_;
  socketcan::InProcessBus<3, 64> bus2_;
  socketcan::CanopenMaster<3> master0_{bus0_.port(0)};
  socketcan::CanopenMaster<2> master1_{bus1_.port(0)};
  socketcan::CanopenMaster<2> master2_{bus2_.port(0)};
  std::array<std::unique_ptr<socketcan::SimulatedDrive>, 7> drives_;
  JointCommand<3> command0_{};
  JointCommand<2> command1_{};
  JointCommand<2> command2_{};
  std::unique_ptr<can_arm::Controller> controller_;
  can_arm::NoDevices io_;
  std::int64_t now_ns_ = 0;
  CanArmSummary summary_;
};

}  // namespace concerto::board
