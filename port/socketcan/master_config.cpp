#include "socketcan/master_config.hpp"

#include <cmath>
#include <cstdio>

#include "socketcan/cob_id.hpp"

namespace concerto::socketcan {
namespace {

bool positive_finite(double x) noexcept { return std::isfinite(x) && x > 0; }

const PdoEntry& target_of(OperationMode mode) noexcept {
  switch (mode) {
    case OperationMode::kCyclicVelocity: return kTargetVelocity;
    case OperationMode::kCyclicTorque: return kTargetTorque;
    case OperationMode::kCyclicPosition: break;
  }
  return kTargetPosition;
}

bool is_cyclic_mode(OperationMode mode) noexcept {
  return mode == OperationMode::kCyclicPosition || mode == OperationMode::kCyclicVelocity ||
         mode == OperationMode::kCyclicTorque;
}

}  // namespace

const char* to_string(ConfigError e) noexcept {
  switch (e) {
    case ConfigError::kOk: return "ok";
    case ConfigError::kNodeIdOutOfRange: return "node id not in 1..127";
    case ConfigError::kDuplicateNodeId: return "node id used twice on one bus";
    case ConfigError::kBadMode: return "mode of operation is not 8 (cyclic position), 9 (velocity) or 10 (torque)";
    case ConfigError::kBadScaling: return "scaling between drive units and SI not finite and positive";
    case ConfigError::kRpdoInvalid: return "RPDO layout does not fit 8 bytes of mappable, byte-aligned objects";
    case ConfigError::kTpdoInvalid: return "TPDO layout does not fit 8 bytes of mappable, byte-aligned objects";
    case ConfigError::kRpdoMissingObject: return "RPDO lacks the controlword or the mode's target";
    case ConfigError::kTpdoMissingObject: return "TPDO lacks the statusword or the position actual value";
    case ConfigError::kBadHeartbeat: return "heartbeat producer time zero or consumer time not above it";
    case ConfigError::kBadTiming: return "bit rate, cycle time or a timeout not positive";
    case ConfigError::kCycleNotRepresentable: return "cycle time not representable in 0x60C2";
    case ConfigError::kBusOverloaded: return "bus overloaded: the cycle's frames do not fit the cycle";
  }
  return "unknown";
}

bool interpolation_period(std::uint32_t cycle_us, std::uint8_t& value, std::int8_t& exponent) noexcept {
  // Units of 1 ms, 100 us, 10 us, 1 us: the first that divides the cycle with a value <= 255.
  std::uint32_t unit_us = 1000;
  for (std::int8_t e = -3; e >= -6; --e, unit_us /= 10) {
    if (cycle_us % unit_us == 0 && cycle_us / unit_us >= 1 && cycle_us / unit_us <= 255) {
      value = static_cast<std::uint8_t>(cycle_us / unit_us);
      exponent = e;
      return true;
    }
  }
  return false;
}

BusLoad compute_bus_load(std::span<const DriveConfig> drives, const BusSettings& bus) noexcept {
  BusLoad l;
  l.nominal_bits = frame_bits_nominal(0);
  l.worst_bits = frame_bits_worst(0);
  for (const DriveConfig& d : drives) {
    l.nominal_bits += frame_bits_nominal(d.rpdo.bytes()) + frame_bits_nominal(d.tpdo.bytes());
    l.worst_bits += frame_bits_worst(d.rpdo.bytes()) + frame_bits_worst(d.tpdo.bytes());
    if (d.heartbeat_period_ms > 0) {
      const double per_cycle = static_cast<double>(bus.cycle_us) / (1000.0 * d.heartbeat_period_ms);
      l.nominal_bits += per_cycle * frame_bits_nominal(1);
      l.worst_bits += per_cycle * frame_bits_worst(1);
    }
  }
  l.cycle_us = bus.cycle_us;
  l.worst_us = bus.bitrate_bps > 0 ? l.worst_bits * 1e6 / bus.bitrate_bps : 0;
  l.load = bus.cycle_us > 0 ? l.worst_us / bus.cycle_us : 0;
  return l;
}

ConfigReport check_config(std::span<const DriveConfig> drives, const BusSettings& bus) noexcept {
  ConfigReport r;
  auto fail = [&r](ConfigError e, int drive) {
    r.error = e;
    r.drive = drive;
    return r;
  };
  if (bus.bitrate_bps == 0 || bus.cycle_us == 0 || bus.boot_timeout_ns <= 0 || bus.sdo_timeout_ns <= 0 ||
      bus.enable_timeout_ns <= 0 || !(bus.max_bus_load > 0))
    return fail(ConfigError::kBadTiming, -1);
  std::uint8_t value = 0;
  std::int8_t exponent = 0;
  if (!interpolation_period(bus.cycle_us, value, exponent)) return fail(ConfigError::kCycleNotRepresentable, -1);
  for (std::size_t i = 0; i < drives.size(); ++i) {
    const DriveConfig& d = drives[i];
    const int at = static_cast<int>(i);
    if (!is_node_id(d.node_id)) return fail(ConfigError::kNodeIdOutOfRange, at);
    for (std::size_t j = 0; j < i; ++j)
      if (drives[j].node_id == d.node_id) return fail(ConfigError::kDuplicateNodeId, at);
    if (!is_cyclic_mode(d.mode)) return fail(ConfigError::kBadMode, at);
    // Position feedback is always used; the set point's own scale for its mode.
    bool scaled = positive_finite(d.counts_per_radian);
    if (d.mode == OperationMode::kCyclicVelocity || d.tpdo.contains(kVelocityActual))
      scaled = scaled && positive_finite(d.velocity_units_per_radian_per_second);
    if (d.mode == OperationMode::kCyclicTorque || d.tpdo.contains(kTorqueActual))
      scaled = scaled && positive_finite(d.torque_units_per_newton_metre);
    if (!scaled) return fail(ConfigError::kBadScaling, at);
    if (!d.rpdo.is_valid(PdoDirection::kReceive)) return fail(ConfigError::kRpdoInvalid, at);
    if (!d.tpdo.is_valid(PdoDirection::kTransmit)) return fail(ConfigError::kTpdoInvalid, at);
    if (!d.rpdo.contains(kControlword) || !d.rpdo.contains(target_of(d.mode)))
      return fail(ConfigError::kRpdoMissingObject, at);
    if (!d.tpdo.contains(kStatusword) || !d.tpdo.contains(kPositionActual))
      return fail(ConfigError::kTpdoMissingObject, at);
    if (d.heartbeat_period_ms == 0 || d.heartbeat_timeout_ms <= d.heartbeat_period_ms)
      return fail(ConfigError::kBadHeartbeat, at);
  }
  r.bus_load = compute_bus_load(drives, bus);
  if (r.bus_load.load > bus.max_bus_load) return fail(ConfigError::kBusOverloaded, -1);
  return r;
}

int describe(const ConfigReport& report, std::span<const DriveConfig> drives, char* buffer, std::size_t size) noexcept {
  if (report.error == ConfigError::kBusOverloaded) {
    const BusLoad& l = report.bus_load;
    return std::snprintf(buffer, size,
                         "CANopen configuration rejected: bus overloaded: %zu drives need %.0f us of worst-case "
                         "bus time per %.0f us cycle (%.0f bits with bit stuffing, %.0f nominal): %.0f%% bus load; "
                         "split the drives over more buses (2-3 per 1 Mbit/s bus at 1 kHz) or lengthen the cycle",
                         drives.size(), l.worst_us, l.cycle_us, l.worst_bits, l.nominal_bits, 100.0 * l.load);
  }
  if (report.drive >= 0 && static_cast<std::size_t>(report.drive) < drives.size())
    return std::snprintf(buffer, size, "CANopen configuration rejected: drive %d (node id %u): %s", report.drive,
                         static_cast<unsigned>(drives[static_cast<std::size_t>(report.drive)].node_id),
                         to_string(report.error));
  return std::snprintf(buffer, size, "CANopen configuration %s: %s", report.ok() ? "accepted" : "rejected",
                       to_string(report.error));
}

PdoMapping default_rpdo(OperationMode mode) noexcept {
  PdoMapping m;
  m.add(kControlword);
  m.add(target_of(mode));
  return m;
}

PdoMapping default_tpdo(OperationMode /*mode*/) noexcept {
  PdoMapping m;
  m.add(kStatusword);
  m.add(kPositionActual);
  m.add(kTorqueActual);
  return m;
}

}  // namespace concerto::socketcan
