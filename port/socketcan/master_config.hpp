// The configuration of a CANopen master on one bus: its drives (node ids, CiA 402 mode, PDO
// layout, scaling between drive units and SI), the bus and cycle timing, and the check that
// validates all of it at start, with a report that says what is wrong and where.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "socketcan/bus_load.hpp"
#include "socketcan/cia402_state.hpp"
#include "socketcan/pdo_mapping.hpp"

namespace concerto::socketcan {

struct DriveConfig {
  std::uint8_t node_id = 0;  // 1..127, unique on the bus
  OperationMode mode = OperationMode::kCyclicPosition;
  // Scaling from SI at the joint to drive units, per drive (CANOPEN.md):
  double counts_per_radian = 0;                   // 0x6064 / 0x607A counts per rad (counts per turn * gear / 2 pi)
  double velocity_units_per_radian_per_second = 0;  // 0x606C / 0x60FF units per rad/s
  double torque_units_per_newton_metre = 0;         // 0x6077 / 0x6071 units (per mille of rated) per N m
  PdoMapping rpdo;  // RPDO1, master -> drive
  PdoMapping tpdo;  // TPDO1, drive -> master
  std::uint16_t heartbeat_period_ms = 10;   // the drive's producer time, written to 0x1017
  std::uint16_t heartbeat_timeout_ms = 35;  // the master's consumer time: loss after this silence
};

struct BusSettings {
  std::uint32_t bitrate_bps = 1'000'000;
  std::uint32_t cycle_us = 1000;  // SYNC period; written to 0x1006 and 0x60C2 of each drive
  double max_bus_load = 0.9;      // allowed worst-case (fully stuffed) bus time over the cycle
  std::int64_t boot_timeout_ns = 2'000'000'000;  // a node must send its boot-up within this
  std::int64_t sdo_timeout_ns = 100'000'000;     // per SDO transfer
  std::int64_t enable_timeout_ns = 500'000'000;  // per CiA 402 request (enable, disable, quick stop, reset)
  bool remap_pdos = true;  // write the PDO layout at start (CANOPEN.md sequence); false: the drives' own
};

template <std::size_t kDrives>
struct MasterConfig {
  static_assert(kDrives >= 1, "a master drives at least one node");
  BusSettings bus;
  std::array<DriveConfig, kDrives> drives{};
};

enum class ConfigError : std::uint8_t {
  kOk,
  kNodeIdOutOfRange,       // not in 1..127
  kDuplicateNodeId,
  kBadMode,                // not 8, 9 or 10
  kBadScaling,             // a scale the mode or the feedback needs is not finite and > 0
  kRpdoInvalid,            // more than 8 bytes, an object it cannot carry, not byte aligned
  kTpdoInvalid,
  kRpdoMissingObject,      // no controlword, or no target for the mode
  kTpdoMissingObject,      // no statusword or no position actual
  kBadHeartbeat,           // producer time 0, or consumer time not above it
  kBadTiming,              // bit rate, cycle or a timeout not positive
  kCycleNotRepresentable,  // the cycle does not fit 0x60C2 (u8 value times 10^-3..10^-6 s)
  kBusOverloaded,          // one cycle's frames need more than max_bus_load of the cycle
};

[[nodiscard]] const char* to_string(ConfigError e) noexcept;

struct ConfigReport {
  ConfigError error = ConfigError::kOk;
  int drive = -1;  // index into drives of the first offending drive, -1 for the bus
  BusLoad bus_load;
  [[nodiscard]] bool ok() const noexcept { return error == ConfigError::kOk; }
};

// 0x60C2: the cycle as value * 10^exponent s, value 1..255, exponent -3..-6 (coarsest first).
[[nodiscard]] bool interpolation_period(std::uint32_t cycle_us, std::uint8_t& value, std::int8_t& exponent) noexcept;

// Frames of one cycle: a SYNC, each drive's RPDO and TPDO, heartbeats at their average rate.
[[nodiscard]] BusLoad compute_bus_load(std::span<const DriveConfig> drives, const BusSettings& bus) noexcept;

// Checks everything the master relies on; the first error found is reported.
[[nodiscard]] ConfigReport check_config(std::span<const DriveConfig> drives, const BusSettings& bus) noexcept;
template <std::size_t kDrives>
[[nodiscard]] ConfigReport check_config(const MasterConfig<kDrives>& c) noexcept {
  return check_config(std::span<const DriveConfig>(c.drives), c.bus);
}

// A sentence for the log: what is wrong, which drive, and for the bus load the numbers and
// what to change. Returns the length written (snprintf semantics). Not RT.
int describe(const ConfigReport& report, std::span<const DriveConfig> drives, char* buffer, std::size_t size) noexcept;

// The standard layouts for the three cyclic modes: RPDO controlword + target (6 bytes, or 4
// for torque), TPDO statusword + position actual + torque actual (8 bytes).
[[nodiscard]] PdoMapping default_rpdo(OperationMode mode) noexcept;
[[nodiscard]] PdoMapping default_tpdo(OperationMode mode) noexcept;

}  // namespace concerto::socketcan
