// The board configuration of the CAN port: a 7-joint arm on three buses (3 + 2 + 2 drives at
// 1 kHz, each bus under the load limit), brought up through NMT and SDO, a JointMotion run by
// the controller through the CiA 402 drives, then held; the cycle allocates nothing.
#include <gtest/gtest.h>

#include "apps/can_arm_simulation.hpp"
#include "support/allocation_counter.hpp"

namespace concerto::test {
namespace {

TEST(CanArm, BringsUpThreeBusesAndRunsAJointMotionThroughTheDrives) {
  board::CanArmSimulation sim;
  const board::CanArmSummary s = sim.run(0.5);
  ASSERT_TRUE(s.operational) << socketcan::to_string(s.master_fault);
  ASSERT_TRUE(s.enabled);
  for (double load : s.bus_load) {
    EXPECT_GT(load, 0.0);
    EXPECT_LE(load, 0.9) << "each bus within the configured worst-case load";
  }
  EXPECT_TRUE(s.reached);
  // The motion takes its profile's time: the chi profile plus the pipeline (a command
  // reaches a drive two SYNCs later, the drive lags 4 ms): within 0.1 s.
  EXPECT_GT(s.motion_nominal_s, 0.5);
  EXPECT_NEAR(s.motion_s, s.motion_nominal_s, 0.1);
  // Stated before the run: the command leads the measurement by the pipeline and the lag,
  // about 0.5 rad/s * 7 ms = 3.5 mrad; the controller's bound is 0.02 rad.
  EXPECT_LT(s.max_tracking_error, 0.01);
  EXPECT_GT(s.max_tracking_error, 1e-3) << "the drives do lag behind the command";
  // The hold captures the measured position when the motion's progress completes, which
  // trails the goal by at most the tracking error; after 0.5 s of holding (gain 4 /s) the
  // arm sits on it to the encoder's resolution (6e-6 rad) and the hold's residual.
  EXPECT_LT(s.final_hold_error, 1e-4);
  EXPECT_LE(s.final_error, s.max_tracking_error);
  EXPECT_EQ(s.master_fault, socketcan::MasterFault::kNone);
  EXPECT_EQ(s.controller_faults, 0u);
  EXPECT_EQ(s.malformed_frames, 0u);
  EXPECT_EQ(s.send_failures, 0u);
}

TEST(CanArm, TheCycleAllocatesNothing) {
  board::CanArmSimulation sim;
  ASSERT_TRUE(sim.bring_up());
  sim.step();
  CountingScope scope;
  for (int k = 0; k < 2000; ++k) sim.step();
  EXPECT_EQ(scope.allocations(), 0u);
  EXPECT_EQ(sim.controller().report().status, control::CycleStatus::kOk);
}

}  // namespace
}  // namespace concerto::test
