// The plan of the real-kernel CAN test (issue 7): the numbers the guest binary drives the
// simulated drive with, shared with the host-side check of the candump trace, so both sides
// agree on what the wire must carry without the host reading anything back from the guest.
#pragma once

#include <cstdint>
#include <numbers>

namespace concerto::socketcan::vcan_plan {

inline constexpr const char* kInterface = "vcan0";
inline constexpr std::uint8_t kNode = 5;

// Virtual time: each master cycle advances a counted clock by 1 ms instead of reading the
// guest's clock, so the protocol's timeouts cannot fire from TCG slowness (CANOPEN.md: do
// not assert timing in the guest); what runs on the real kernel is the sockets and frames.
inline constexpr std::int64_t kCycleNs = 1'000'000;

inline constexpr double kCountsPerRadian = 1048576.0 / (2 * std::numbers::pi);  // 2^20 counts per turn
inline constexpr std::int32_t kInitialCounts = 100'000;  // where the simulated joint starts
// Cyclic position: a ramp of kRampCycles steps of kRampCountsPerCycle counts, then a hold of
// kHoldCycles cycles at the end point (long enough for the 4 ms lag to settle to the count).
inline constexpr std::int32_t kRampCountsPerCycle = 250;  // 1.5 mrad per 1 ms cycle, 1.5 rad/s
inline constexpr int kRampCycles = 200;
inline constexpr int kHoldCycles = 100;
inline constexpr std::int32_t kFinalCounts = kInitialCounts + kRampCycles * kRampCountsPerCycle;

// One EMCY the drive sends in the middle of the hold: manufacturer-specific code 0xFF00,
// error register bit 7 (manufacturer). The master records it; it does not fault on it.
inline constexpr int kEmcyAtHoldCycle = kHoldCycles / 2;
inline constexpr std::uint16_t kEmcyCode = 0xFF00;
inline constexpr std::uint8_t kEmcyRegister = 0x80;

// Three frames a third socket sends during the hold, which the master's kernel filter (node
// 5 on the 7 node-id bits, extended and remote frames excluded) must keep from the master:
// node 6's TPDO1, an extended frame and a remote request whose low bits name node 5's TPDO1.
inline constexpr int kStrangersAtHoldCycle = kHoldCycles / 2 + 10;
inline constexpr std::uint32_t kStrangerOtherNode = 0x186;
inline constexpr std::uint32_t kStrangerExtended = 0x80000000u | 0x185;  // CAN_EFF_FLAG
inline constexpr std::uint32_t kStrangerRemote = 0x40000000u | 0x185;    // CAN_RTR_FLAG

// The frame the link-down check sends before and after the link goes down.
inline constexpr std::uint32_t kLinkProbeId = 0x123;

}  // namespace concerto::socketcan::vcan_plan
