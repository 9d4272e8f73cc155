// A can_id with bits above the 11-bit identifier but without CAN_EFF_FLAG is not a standard
// frame (vcan delivers such an id as written; a controller sends only the low 11 bits): the
// master must not take it for the CANopen object its low bits name. Found by
// can_frame_fuzzer (an id 0x0004FF03 was consumed as node 3's heartbeat).

#include <gtest/gtest.h>

#include "socketcan/canopen_master.hpp"
#include "socketcan/sim/in_process_bus.hpp"

namespace concerto::socketcan {
namespace {

TEST(CanStandardId, OnlyElevenBitIdentifiersAreStandardData) {
  CanFrame f;
  f.id = 0x7FF;
  EXPECT_TRUE(is_standard_data(f));
  f.id = 0x800;  // bit 11 without the extended flag
  EXPECT_FALSE(is_standard_data(f));
  f.id = 0x1185;
  EXPECT_FALSE(is_standard_data(f));
  f.id = kExtendedFlag | 0x185;
  EXPECT_FALSE(is_standard_data(f));
  f.id = 0x185;
  f.len = 9;
  EXPECT_FALSE(is_standard_data(f));
}

TEST(CanStandardId, MasterCountsAWideIdAsUnknownNotAsAPdo) {
  InProcessBus<2, 8> bus;
  CanopenMaster<1> master(bus.port(1));
  MasterConfig<1> c;
  c.drives[0].node_id = 5;
  c.drives[0].counts_per_radian = 1000;
  c.drives[0].torque_units_per_newton_metre = 20;
  c.drives[0].rpdo = default_rpdo(OperationMode::kCyclicPosition);
  c.drives[0].tpdo = default_tpdo(OperationMode::kCyclicPosition);
  ASSERT_TRUE(master.configure(c).ok());
  CanFrame wide;
  wide.id = 0x1185;  // low 11 bits: TPDO1 of node 5, with the right length
  wide.len = 8;
  bus.port(1).inject(wide);
  master.cycle(1'000'000, JointCommand<1>{});
  EXPECT_EQ(master.counters().unknown_frames, 1u);
  EXPECT_EQ(master.counters().malformed_frames, 0u);
  EXPECT_EQ(master.drive(0).pdos_received, 0u);
}

}  // namespace
}  // namespace concerto::socketcan
