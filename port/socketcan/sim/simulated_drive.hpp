// A simulated CiA 402 joint drive on a FrameTransport, for tests and the demo: it boots and
// answers NMT, SYNC, PDOs (mapped through its own 0x1600 / 0x1A00 objects, as the master
// wrote them) and expedited SDOs, sends heartbeats, follows the CiA 402 state machine, tracks
// the commanded position with a first-order lag, and injects faults on request.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "socketcan/cia402_state.hpp"
#include "socketcan/frame_transport.hpp"
#include "socketcan/nmt.hpp"
#include "socketcan/pdo_mapping.hpp"

namespace concerto::socketcan {

struct SimulatedDriveConfig {
  std::uint8_t node_id = 1;
  double lag_time_constant_s = 0.004;  // position actual follows the target with this time constant
  // Cyclic torque: the crude plant is a viscous load, velocity (counts/s) = this * torque units.
  double velocity_per_torque_unit = 100.0;
  std::int64_t boot_delay_ns = 2'000'000;  // power on (or reset) to the boot-up message
  std::uint32_t device_type = 0x00020192;  // 0x1000: profile 402 in the low word, servo drive
  std::int32_t initial_position = 0;       // counts
};

class SimulatedDrive {
 public:
  SimulatedDrive(FrameTransport& port, const SimulatedDriveConfig& config) noexcept;

  // Power comes on at now_ns: the boot-up message follows after boot_delay_ns.
  void power_on(std::int64_t now_ns) noexcept;
  // Drains the port, reacts to every frame in order, then sends what is due in one batch.
  void step(std::int64_t now_ns) noexcept;

  // Fault injection.
  void send_emergency(std::uint16_t code, std::uint8_t error_register) noexcept;  // at the next step
  void stop_heartbeat() noexcept { heartbeat_stopped_ = true; }
  // Fault reaction active (with an EMCY of that code), then fault at the next SYNC.
  void inject_fault(std::uint16_t emcy_code) noexcept;
  void set_never_boot(bool never) noexcept { never_boot_ = never; }
  // Every SDO access to (index, sub) is aborted with `code`.
  void abort_sdo_on(std::uint16_t index, std::uint8_t sub, std::uint32_t code) noexcept;
  void set_sdo_silent(bool silent) noexcept { sdo_silent_ = silent; }  // SDO requests go unanswered
  void set_device_type(std::uint32_t type) noexcept { config_.device_type = type; }

  // Observation.
  [[nodiscard]] Cia402State state() const noexcept { return state_; }
  [[nodiscard]] NmtState nmt_state() const noexcept { return nmt_; }
  [[nodiscard]] bool booted() const noexcept { return booted_; }
  [[nodiscard]] double position() const noexcept { return position_; }  // counts
  [[nodiscard]] double velocity() const noexcept { return velocity_; }  // counts/s
  [[nodiscard]] const DriveObjects& objects() const noexcept { return objects_; }
  [[nodiscard]] std::uint64_t syncs() const noexcept { return syncs_; }
  [[nodiscard]] std::uint16_t heartbeat_period_ms() const noexcept { return heartbeat_ms_; }
  [[nodiscard]] std::uint32_t cycle_period_us() const noexcept { return cycle_us_; }
  [[nodiscard]] const PdoMapping& rpdo_mapping(unsigned pdo) const noexcept { return rpdo_map_[pdo - 1]; }
  [[nodiscard]] const PdoMapping& tpdo_mapping(unsigned pdo) const noexcept { return tpdo_map_[pdo - 1]; }
  [[nodiscard]] std::uint32_t rpdo_cob_id(unsigned pdo) const noexcept { return rpdo_cob_[pdo - 1]; }
  [[nodiscard]] std::uint32_t tpdo_cob_id(unsigned pdo) const noexcept { return tpdo_cob_[pdo - 1]; }
  [[nodiscard]] std::uint32_t sdo_requests() const noexcept { return sdo_requests_; }
  [[nodiscard]] std::uint32_t malformed_pdos() const noexcept { return malformed_pdos_; }
  [[nodiscard]] std::uint8_t interpolation_value() const noexcept { return ip_value_; }
  [[nodiscard]] std::int8_t interpolation_exponent() const noexcept { return ip_exponent_; }

 private:
  static constexpr std::size_t kOutbox = 8;

  void reset_communication() noexcept;
  void reset_application() noexcept;
  void boot_now() noexcept;
  void on_nmt(const CanFrame& f) noexcept;
  void on_sync(std::int64_t now_ns) noexcept;
  void on_sdo(const CanFrame& f) noexcept;
  void apply_controlword(std::uint16_t cw) noexcept;
  void leave_operational() noexcept;
  [[nodiscard]] std::uint32_t read_object(std::uint16_t index, std::uint8_t sub, std::uint32_t& value, unsigned& bytes) const noexcept;
  [[nodiscard]] std::uint32_t write_object(std::uint16_t index, std::uint8_t sub, std::uint32_t value, unsigned bytes) noexcept;
  void queue(const CanFrame& f) noexcept;
  [[nodiscard]] double sync_period_s(std::int64_t now_ns) const noexcept;

  FrameTransport& port_;
  SimulatedDriveConfig config_;

  // NMT
  bool powered_ = false;
  bool booted_ = false;
  bool never_boot_ = false;
  std::int64_t boot_at_ns_ = 0;
  NmtState nmt_ = NmtState::kBootUp;
  bool heartbeat_stopped_ = false;
  std::int64_t next_heartbeat_ns_ = 0;

  // Communication objects (0x1000..0x1FFF)
  std::uint32_t cycle_us_ = 0;      // 0x1006
  std::uint16_t heartbeat_ms_ = 0;  // 0x1017, 0 = no heartbeat
  std::array<std::uint32_t, 4> rpdo_cob_{};
  std::array<std::uint8_t, 4> rpdo_type_{};
  std::array<PdoMapping, 4> rpdo_map_{};
  std::array<std::uint32_t, 4> tpdo_cob_{};
  std::array<std::uint8_t, 4> tpdo_type_{};
  std::array<PdoMapping, 4> tpdo_map_{};

  // Application objects
  DriveObjects objects_{};  // what the drive acts on (targets, controlword) and reports
  DriveObjects latched_{};  // the last RPDO, applied at the next SYNC
  bool have_latched_ = false;
  std::uint8_t ip_value_ = 0;    // 0x60C2 sub1
  std::int8_t ip_exponent_ = 0;  // 0x60C2 sub2
  Cia402State state_ = Cia402State::kNotReadyToSwitchOn;
  std::uint16_t previous_cw_ = 0;
  std::uint16_t fault_code_ = 0;
  double position_ = 0;  // counts
  double velocity_ = 0;  // counts/s
  std::int64_t last_sync_ns_ = -1;
  std::int64_t now_ns_ = 0;
  bool fault_reported_ = false;  // fault reaction active went out in a TPDO: fault at the next SYNC
  std::uint64_t syncs_ = 0;

  // Fault injection
  bool sdo_silent_ = false;
  bool abort_armed_ = false;
  std::uint16_t abort_index_ = 0;
  std::uint8_t abort_sub_ = 0;
  std::uint32_t abort_code_ = 0;

  std::uint32_t sdo_requests_ = 0;
  std::uint32_t malformed_pdos_ = 0;
  std::array<CanFrame, kOutbox> outbox_{};
  std::size_t outbox_count_ = 0;
  std::array<CanFrame, 32> inbox_{};
};

}  // namespace concerto::socketcan
