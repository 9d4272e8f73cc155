// A CANopen (CiA 301) master for CiA 402 joint drives on one bus: it boots and configures the
// drives (NMT, SDO, PDO remapping), produces SYNC, exchanges one RPDO and one TPDO per drive
// each cycle, consumes heartbeats and emergencies, and runs each drive's state machine.
// One cycle is one drain of the transport and one send; fixed arrays sized by kDrives, no
// allocation, no exceptions, no locks, no blocking.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>

#include "concerto/port/joint_command.hpp"
#include "concerto/port/joint_state.hpp"
#include "socketcan/cob_id.hpp"
#include "socketcan/drive_state_machine.hpp"
#include "socketcan/emergency.hpp"
#include "socketcan/error_frame.hpp"
#include "socketcan/frame_transport.hpp"
#include "socketcan/heartbeat_consumer.hpp"
#include "socketcan/master_config.hpp"
#include "socketcan/nmt.hpp"
#include "socketcan/pdo_mapping.hpp"
#include "socketcan/sdo_client.hpp"

namespace concerto::socketcan {

enum class MasterPhase : std::uint8_t {
  kUnconfigured,  // configure() not called or rejected
  kIdle,          // configured, start() not called
  kBooting,       // reset communication sent, waiting for every boot-up message
  kConfiguring,   // SDO writes: PDO layout, mode, cycle, heartbeat
  kStarting,      // NMT start sent, waiting for every heartbeat to say operational
  kOperational,   // SYNC and PDOs every cycle
  kStopped,       // start-up failed: see fault()
};

enum class MasterFault : std::uint8_t {
  kNone,
  kBootTimeout,     // a node sent no boot-up within the boot timeout
  kSdoAborted,      // a configuration write or read was aborted: see the drive's sdo_abort_code
  kSdoTimeout,      // a configuration transfer got no answer
  kSdoBadResponse,  // a configuration transfer got an answer that does not fit
  kNotCia402,       // 0x1000 does not name device profile 402
  kHeartbeatLost,   // an operational node went silent: quick stop
  kUnexpectedBoot,  // an operational node sent a boot-up (it reset and lost its configuration)
  kBusOff,          // the controller went bus-off: nothing reaches the drives
  kDriveFault,      // a drive entered its CiA 402 fault state
  kDriveTimeout,    // a drive did not reach a requested state in time
  kControllerFault, // the application asked for a quick stop
};

[[nodiscard]] constexpr const char* to_string(MasterFault f) noexcept {
  switch (f) {
    case MasterFault::kNone: return "none";
    case MasterFault::kBootTimeout: return "a drive sent no boot-up within the boot timeout";
    case MasterFault::kSdoAborted: return "a configuration SDO was aborted by the drive";
    case MasterFault::kSdoTimeout: return "a configuration SDO got no answer";
    case MasterFault::kSdoBadResponse: return "a configuration SDO got an answer that does not fit";
    case MasterFault::kNotCia402: return "device type 0x1000 is not a CiA 402 drive";
    case MasterFault::kHeartbeatLost: return "heartbeat lost";
    case MasterFault::kUnexpectedBoot: return "a drive rebooted while operational";
    case MasterFault::kBusOff: return "CAN controller bus-off";
    case MasterFault::kDriveFault: return "a drive is in fault";
    case MasterFault::kDriveTimeout: return "a drive did not reach the requested state in time";
    case MasterFault::kControllerFault: return "quick stop requested by the controller";
  }
  return "unknown";
}

// What the master knows of one drive, for diagnostics.
struct DriveDiagnostics {
  DriveObjects objects;            // the last decoded TPDO values and the last RPDO values sent
  std::uint64_t pdos_received = 0;
  std::int64_t last_pdo_ns = 0;     // stamp of the last TPDO
  std::uint32_t emergencies = 0;
  Emergency last_emergency;
  std::uint32_t sdo_abort_code = 0;  // of the configuration transfer that failed
  std::uint16_t sdo_index = 0;
  std::uint8_t sdo_sub = 0;
};

struct MasterCounters {
  std::uint64_t cycles = 0;
  std::uint64_t syncs_sent = 0;
  std::uint64_t malformed_frames = 0;  // a consumed COB-ID with the wrong length (PDO DLC, heartbeat, EMCY, SDO)
  std::uint64_t unknown_frames = 0;    // not a frame this master consumes (other ids, extended, remote)
  std::uint64_t superseded_pdos = 0;   // a TPDO replaced by a newer one of the same drive in the same drain
  std::uint64_t error_frames = 0;
  std::uint64_t send_failures = 0;     // cycles whose send() did not report kOk (the transport counts the frames)
  std::uint64_t rejected_commands = 0; // non-finite set points: the previous target was held
};

template <std::size_t kDrives>
class CanopenMaster {
 public:
  static constexpr int kJoints = static_cast<int>(kDrives);
  static constexpr std::size_t kRxBatch = 8 * kDrives + 16;  // one drain: TPDOs, heartbeats, SDO, EMCY, slack
  static constexpr std::size_t kTxBatch = 2 + 3 * kDrives;   // SYNC + per drive NMT, RPDO, SDO
  static constexpr std::size_t kMaxSdoSteps = 48;             // the longest start-up sequence is 38

  explicit CanopenMaster(FrameTransport& transport) noexcept : transport_(transport) { node_to_drive_.fill(-1); }

  // Validates and stores the configuration (not RT). On an error the master stays unconfigured.
  [[nodiscard]] ConfigReport configure(const MasterConfig<kDrives>& config) noexcept {
    const ConfigReport report = check_config(config);
    phase_ = MasterPhase::kUnconfigured;
    if (!report.ok()) return report;
    config_ = config;
    node_to_drive_.fill(-1);
    for (std::size_t i = 0; i < kDrives; ++i) {
      const DriveConfig& d = config_.drives[i];
      node_to_drive_[d.node_id] = static_cast<std::int8_t>(i);
      sdo_[i].set_node(d.node_id);
      machines_[i] = DriveStateMachine(config_.bus.enable_timeout_ns);
      build_steps(i);
    }
    phase_ = MasterPhase::kIdle;
    return report;
  }

  // Starts the boot sequence: reset communication of every node, then wait for boot-ups.
  [[nodiscard]] bool start(std::int64_t now_ns) noexcept {
    if (phase_ == MasterPhase::kUnconfigured) return false;
    fault_ = MasterFault::kNone;
    fault_drive_ = -1;
    bus_state_ = BusState::kErrorActive;
    for (std::size_t i = 0; i < kDrives; ++i) {
      queue(nmt_frame(NmtCommand::kResetCommunication, config_.drives[i].node_id));
      heartbeats_[i].arm(now_ns, config_.bus.boot_timeout_ns, 0);
      step_[i] = 0;
      step_started_[i] = false;
      diagnostics_[i] = DriveDiagnostics{};
      machines_[i] = DriveStateMachine(config_.bus.enable_timeout_ns);
      sdo_[i].set_node(config_.drives[i].node_id);
    }
    phase_ = MasterPhase::kBooting;
    return true;
  }

  // CiA 402 requests for every drive. enable() is refused while a fault is latched.
  [[nodiscard]] bool enable(std::int64_t now_ns) noexcept {
    if (phase_ != MasterPhase::kOperational || fault_ != MasterFault::kNone) return false;
    for (DriveStateMachine& m : machines_) m.enable(now_ns);
    return true;
  }
  void disable(std::int64_t now_ns) noexcept {
    for (DriveStateMachine& m : machines_) m.disable(now_ns);
  }
  // A controller fault: every drive stops on its quick-stop ramp.
  void quick_stop(std::int64_t now_ns) noexcept { latch(MasterFault::kControllerFault, -1, now_ns); }
  // Clears a latched fault whose cause is gone and fault-resets drives in fault; the drives
  // end disabled. False while a heartbeat is lost or the bus is off.
  [[nodiscard]] bool fault_reset(std::int64_t now_ns) noexcept {
    if (phase_ != MasterPhase::kOperational || bus_state_ == BusState::kBusOff) return false;
    for (const HeartbeatConsumer& h : heartbeats_)
      if (h.status() != HeartbeatStatus::kAlive) return false;
    for (DriveStateMachine& m : machines_) {
      if (m.state() == Cia402State::kFault || m.state() == Cia402State::kFaultReactionActive) m.fault_reset(now_ns);
      else m.disable(now_ns);
    }
    fault_ = MasterFault::kNone;
    fault_drive_ = -1;
    return true;
  }

  // One control cycle at now_ns: drain, decode, supervise, run the state machines, encode,
  // send. The command's set points (rad, rad/s, N m) reach the drives at the next SYNC.
  MasterPhase cycle(std::int64_t now_ns, const JointCommand<kJoints>& command) noexcept {
    ++counters_.cycles;
    now_hint_ = now_ns;
    pdo_this_cycle_.fill(false);
    std::size_t received = 0;
    (void)transport_.receive(rx_, received);  // an empty or failed drain leaves the PDO data stale, caught below
    for (std::size_t k = 0; k < received; ++k) dispatch(rx_[k]);
    if (bus_off_seen_) {  // nothing reaches the drives: a fault in every phase
      bus_off_seen_ = false;
      latch(MasterFault::kBusOff, -1, now_ns);
    }

    switch (phase_) {
      case MasterPhase::kBooting: boot(now_ns); break;
      case MasterPhase::kConfiguring: configure_drives(now_ns); break;
      case MasterPhase::kStarting: starting(now_ns); break;
      case MasterPhase::kOperational: operate(now_ns, command); break;
      default: break;
    }
    for (std::size_t i = 0; i < kDrives; ++i) {
      CanFrame f;
      if (sdo_[i].take_outgoing(f)) queue(f);
    }
    flush();
    return phase_;
  }

  [[nodiscard]] const JointState<kJoints>& joint_state() const noexcept { return joint_state_; }
  [[nodiscard]] MasterPhase phase() const noexcept { return phase_; }
  [[nodiscard]] MasterFault fault() const noexcept { return fault_; }
  [[nodiscard]] int fault_drive() const noexcept { return fault_drive_; }  // -1: the bus, or none
  [[nodiscard]] BusState bus_state() const noexcept { return bus_state_; }
  [[nodiscard]] const MasterCounters& counters() const noexcept { return counters_; }
  [[nodiscard]] const DriveDiagnostics& drive(std::size_t i) const noexcept { return diagnostics_[i]; }
  [[nodiscard]] const DriveStateMachine& state_machine(std::size_t i) const noexcept { return machines_[i]; }
  [[nodiscard]] const HeartbeatConsumer& heartbeat(std::size_t i) const noexcept { return heartbeats_[i]; }
  [[nodiscard]] TransportStatus last_send_status() const noexcept { return last_send_; }
  [[nodiscard]] bool all_enabled() const noexcept {
    for (const DriveStateMachine& m : machines_)
      if (!m.enabled()) return false;
    return true;
  }
  [[nodiscard]] bool all_in(DriveStatus s) const noexcept {
    for (const DriveStateMachine& m : machines_)
      if (m.status() != s) return false;
    return true;
  }

 private:
  struct SdoStep {
    bool upload = false;
    std::uint16_t index = 0;
    std::uint8_t sub = 0;
    std::uint32_t value = 0;
    std::uint8_t bytes = 0;
  };

  void add_step(std::size_t drive, const SdoStep& s) noexcept {
    if (step_count_[drive] < kMaxSdoSteps) steps_[drive][step_count_[drive]++] = s;
  }
  void add_write(std::size_t drive, std::uint16_t index, std::uint8_t sub, std::uint32_t value, std::uint8_t bytes) noexcept {
    add_step(drive, SdoStep{false, index, sub, value, bytes});
  }
  // The PDO remapping sequence of CANOPEN.md, for one PDO: disable, clear the mapping, write
  // the entries, set the count, synchronous transmission, enable.
  void add_pdo(std::size_t drive, std::uint16_t communication, std::uint16_t mapping, std::uint32_t id,
               const PdoMapping& m) noexcept {
    add_write(drive, communication, 1, 0x80000000u | id, 4);
    add_write(drive, mapping, 0, 0, 1);
    for (std::uint8_t k = 0; k < m.count; ++k)
      add_write(drive, mapping, static_cast<std::uint8_t>(k + 1), m.entries[k].mapping_value(), 4);
    add_write(drive, mapping, 0, m.count, 1);
    add_write(drive, communication, 2, 1, 1);  // transmission type 1: synchronous, every SYNC
    add_write(drive, communication, 1, id, 4);
  }
  void build_steps(std::size_t i) noexcept {
    const DriveConfig& d = config_.drives[i];
    step_count_[i] = 0;
    add_step(i, SdoStep{true, 0x1000, 0, 0, 4});  // device type: must be profile 402
    if (config_.bus.remap_pdos) {
      for (unsigned n = 2; n <= 4; ++n) {  // PDOs 2..4 off: they would load the bus unaccounted
        add_write(i, static_cast<std::uint16_t>(0x1400 + n - 1), 1, 0x80000000u | rpdo_id(n, d.node_id), 4);
        add_write(i, static_cast<std::uint16_t>(0x1800 + n - 1), 1, 0x80000000u | tpdo_id(n, d.node_id), 4);
      }
      add_pdo(i, 0x1400, 0x1600, rpdo_id(1, d.node_id), d.rpdo);
      add_pdo(i, 0x1800, 0x1A00, tpdo_id(1, d.node_id), d.tpdo);
    }
    add_write(i, 0x6060, 0, static_cast<std::uint8_t>(d.mode), 1);
    add_write(i, 0x1006, 0, config_.bus.cycle_us, 4);
    std::uint8_t value = 0;
    std::int8_t exponent = 0;
    (void)interpolation_period(config_.bus.cycle_us, value, exponent);  // checked in configure()
    add_write(i, 0x60C2, 1, value, 1);
    add_write(i, 0x60C2, 2, static_cast<std::uint8_t>(exponent), 1);
    add_write(i, 0x1017, 0, d.heartbeat_period_ms, 2);  // last: heartbeats start once configured
  }

  void queue(const CanFrame& f) noexcept {
    if (tx_count_ < kTxBatch) tx_[tx_count_++] = f;
  }
  void flush() noexcept {
    if (tx_count_ == 0) return;
    std::size_t sent = 0;
    last_send_ = transport_.send(std::span<const CanFrame>(tx_.data(), tx_count_), sent);
    if (last_send_ != TransportStatus::kOk) ++counters_.send_failures;
    tx_count_ = 0;
  }

  void latch(MasterFault f, int drive, std::int64_t now_ns) noexcept {
    if (fault_ == MasterFault::kNone) {  // the first cause is kept
      fault_ = f;
      fault_drive_ = drive;
    }
    if (phase_ == MasterPhase::kOperational)
      for (DriveStateMachine& m : machines_) m.quick_stop(now_ns);
    else if (phase_ != MasterPhase::kIdle && phase_ != MasterPhase::kUnconfigured)
      phase_ = MasterPhase::kStopped;
  }

  void dispatch(const CanFrame& f) noexcept {
    if (is_error_frame(f)) {
      ++counters_.error_frames;
      ErrorFrame e;
      if (decode_error_frame(f, e) != ErrorFrameStatus::kOk) {
        ++counters_.malformed_frames;
        return;
      }
      bus_state_ = e.next_state(bus_state_);
      if (bus_state_ == BusState::kBusOff) bus_off_seen_ = true;
      return;
    }
    if (!is_standard_data(f)) {
      ++counters_.unknown_frames;
      return;
    }
    const std::int8_t drive = node_to_drive_[node_of(f.id)];
    if (drive < 0) {
      ++counters_.unknown_frames;
      return;
    }
    const std::size_t i = static_cast<std::size_t>(drive);
    switch (function_of(f.id)) {
      case static_cast<std::uint32_t>(FunctionCode::kTpdo1): {
        DriveDiagnostics& d = diagnostics_[i];
        if (!decode_pdo(config_.drives[i].tpdo, f, d.objects)) {
          ++counters_.malformed_frames;
          return;
        }
        if (pdo_this_cycle_[i]) ++counters_.superseded_pdos;  // the older one is stale: overwritten
        pdo_this_cycle_[i] = true;
        ++d.pdos_received;
        d.last_pdo_ns = now_hint_;
        return;
      }
      case static_cast<std::uint32_t>(FunctionCode::kSdoResponse):
        if (f.len != 8) {
          ++counters_.malformed_frames;
          return;
        }
        sdo_[i].on_response(f);
        return;
      case static_cast<std::uint32_t>(FunctionCode::kHeartbeat):
        if (f.len != 1 || !is_nmt_state(f.data[0])) {
          ++counters_.malformed_frames;
          return;
        }
        // Timed by the drain (this cycle's monotonic clock), not by a kernel stamp on another clock.
        heartbeats_[i].on_heartbeat(static_cast<NmtState>(f.data[0]), now_hint_);
        return;
      case static_cast<std::uint32_t>(FunctionCode::kEmergency): {
        Emergency e;
        if (!decode_emergency(f, e)) {
          ++counters_.malformed_frames;
          return;
        }
        ++diagnostics_[i].emergencies;
        diagnostics_[i].last_emergency = e;
        return;
      }
      default: ++counters_.unknown_frames; return;
    }
  }

  void boot(std::int64_t now_ns) noexcept {
    bool all = true;
    for (std::size_t i = 0; i < kDrives; ++i) {
      if (heartbeats_[i].poll(now_ns) == HeartbeatStatus::kBootTimeout) {
        latch(MasterFault::kBootTimeout, static_cast<int>(i), now_ns);
        return;
      }
      if (heartbeats_[i].boot_ups_since_arm() == 0) all = false;
    }
    if (all) phase_ = MasterPhase::kConfiguring;
  }

  void configure_drives(std::int64_t now_ns) noexcept {
    bool all = true;
    for (std::size_t i = 0; i < kDrives; ++i) {
      SdoClient& c = sdo_[i];
      c.poll(now_ns);
      if (step_started_[i]) {
        const SdoStatus s = c.status();
        if (s == SdoStatus::kBusy) {
          all = false;
          continue;
        }
        if (s != SdoStatus::kDone) {
          DriveDiagnostics& d = diagnostics_[i];
          d.sdo_abort_code = c.abort_code();
          d.sdo_index = c.index();
          d.sdo_sub = c.sub();
          latch(s == SdoStatus::kAborted   ? MasterFault::kSdoAborted
                : s == SdoStatus::kTimeout ? MasterFault::kSdoTimeout
                                           : MasterFault::kSdoBadResponse,
                static_cast<int>(i), now_ns);
          return;
        }
        const SdoStep& done = steps_[i][step_[i]];
        if (done.upload && done.index == 0x1000 && (c.value() & 0xFFFFu) != 402u) {
          diagnostics_[i].sdo_index = 0x1000;
          latch(MasterFault::kNotCia402, static_cast<int>(i), now_ns);
          return;
        }
        c.acknowledge();
        step_started_[i] = false;
        ++step_[i];
      }
      if (step_[i] >= step_count_[i]) continue;
      all = false;
      const SdoStep& s = steps_[i][step_[i]];
      const bool started = s.upload ? c.upload(s.index, s.sub, now_ns, config_.bus.sdo_timeout_ns)
                                    : c.download(s.index, s.sub, s.value, s.bytes, now_ns, config_.bus.sdo_timeout_ns);
      step_started_[i] = started;
    }
    if (!all) return;
    for (std::size_t i = 0; i < kDrives; ++i) {
      queue(nmt_frame(NmtCommand::kStart, config_.drives[i].node_id));
      heartbeats_[i].arm(now_ns, config_.bus.boot_timeout_ns,
                         static_cast<std::int64_t>(config_.drives[i].heartbeat_timeout_ms) * 1'000'000);
    }
    phase_ = MasterPhase::kStarting;
  }

  void starting(std::int64_t now_ns) noexcept {
    bool all = true;
    for (std::size_t i = 0; i < kDrives; ++i) {
      const HeartbeatStatus s = heartbeats_[i].poll(now_ns);
      if (s == HeartbeatStatus::kBootTimeout || s == HeartbeatStatus::kLost) {
        latch(MasterFault::kHeartbeatLost, static_cast<int>(i), now_ns);
        return;
      }
      if (s != HeartbeatStatus::kAlive || heartbeats_[i].state() != NmtState::kOperational) all = false;
    }
    if (all) {
      for (std::size_t i = 0; i < kDrives; ++i) heartbeats_[i].arm(now_ns, config_.bus.boot_timeout_ns,
                                                                    static_cast<std::int64_t>(config_.drives[i].heartbeat_timeout_ms) * 1'000'000);
      phase_ = MasterPhase::kOperational;
    }
  }

  // Before the state machines run: the links (heartbeats, unexpected boot-ups), so a lost
  // drive's quick stop goes out in this very cycle.
  void supervise_links(std::int64_t now_ns) noexcept {
    for (std::size_t i = 0; i < kDrives; ++i) {
      const HeartbeatStatus s = heartbeats_[i].poll(now_ns);
      if (s == HeartbeatStatus::kLost || s == HeartbeatStatus::kBootTimeout)
        latch(MasterFault::kHeartbeatLost, static_cast<int>(i), now_ns);
      if (heartbeats_[i].boot_ups_since_arm() > 0) latch(MasterFault::kUnexpectedBoot, static_cast<int>(i), now_ns);
    }
  }
  // After them: what the drives report (fault, a request that timed out).
  void supervise_drives(std::int64_t now_ns) noexcept {
    for (std::size_t i = 0; i < kDrives; ++i) {
      const DriveStateMachine& m = machines_[i];
      if (m.status() == DriveStatus::kFault) latch(MasterFault::kDriveFault, static_cast<int>(i), now_ns);
      if (m.status() == DriveStatus::kTimeout) latch(MasterFault::kDriveTimeout, static_cast<int>(i), now_ns);
    }
  }

  static std::int32_t to_i32(double x) noexcept {
    constexpr double lo = std::numeric_limits<std::int32_t>::min(), hi = std::numeric_limits<std::int32_t>::max();
    return static_cast<std::int32_t>(std::lround(x < lo ? lo : x > hi ? hi : x));
  }
  static std::int16_t to_i16(double x) noexcept {
    constexpr double lo = std::numeric_limits<std::int16_t>::min(), hi = std::numeric_limits<std::int16_t>::max();
    return static_cast<std::int16_t>(std::lround(x < lo ? lo : x > hi ? hi : x));
  }

  void operate(std::int64_t now_ns, const JointCommand<kJoints>& command) noexcept {
    supervise_links(now_ns);
    queue(sync_frame());  // SYNC opens the window; the RPDOs below take effect at the next one
    ++counters_.syncs_sent;
    bool all_fresh = true;
    std::int64_t oldest = std::numeric_limits<std::int64_t>::max();
    for (std::size_t i = 0; i < kDrives; ++i) {
      const DriveConfig& c = config_.drives[i];
      DriveDiagnostics& d = diagnostics_[i];
      DriveObjects& o = d.objects;
      // Statusword of the last TPDO; before the first, "not ready" keeps the machine waiting.
      o.controlword = machines_[i].update(d.pdos_received > 0 ? o.statusword : 0, now_ns);
      o.modes_of_operation = static_cast<std::int8_t>(c.mode);
      const bool enabled = machines_[i].enabled();
      switch (c.mode) {
        case OperationMode::kCyclicPosition: {
          const double q = command.position[i];
          if (!enabled) o.target_position = o.position_actual;  // enabling starts where the joint is
          else if (command.mode == CommandMode::kPosition && std::isfinite(q)) o.target_position = to_i32(q * c.counts_per_radian);
          else if (command.mode == CommandMode::kPosition) ++counters_.rejected_commands;
          break;
        }
        case OperationMode::kCyclicVelocity: {
          const double v = command.velocity[i];
          const bool use = enabled && command.mode == CommandMode::kVelocity && std::isfinite(v);
          if (enabled && command.mode == CommandMode::kVelocity && !std::isfinite(v)) ++counters_.rejected_commands;
          o.target_velocity = use ? to_i32(v * c.velocity_units_per_radian_per_second) : 0;
          break;
        }
        case OperationMode::kCyclicTorque: {
          const double t = command.torque[i];
          const bool use = enabled && command.mode == CommandMode::kTorque && std::isfinite(t);
          if (enabled && command.mode == CommandMode::kTorque && !std::isfinite(t)) ++counters_.rejected_commands;
          o.target_torque = use ? to_i16(t * c.torque_units_per_newton_metre) : 0;
          break;
        }
      }
      CanFrame f;
      f.id = rpdo_id(1, c.node_id);
      encode_pdo(c.rpdo, o, f);
      queue(f);

      if (d.pdos_received == 0) all_fresh = false;
      if (d.last_pdo_ns < oldest) oldest = d.last_pdo_ns;
      joint_state_.position[i] = o.position_actual / c.counts_per_radian;
      if (c.tpdo.contains(kVelocityActual)) joint_state_.velocity[i] = o.velocity_actual / c.velocity_units_per_radian_per_second;
      if (c.tpdo.contains(kTorqueActual)) joint_state_.torque[i] = o.torque_actual / c.torque_units_per_newton_metre;
    }
    supervise_drives(now_ns);
    std::uint8_t fields = kJointPosition;
    bool all_velocity = true, all_torque = true;
    for (const DriveConfig& c : config_.drives) {
      all_velocity = all_velocity && c.tpdo.contains(kVelocityActual);
      all_torque = all_torque && c.tpdo.contains(kTorqueActual);
    }
    if (all_velocity) fields |= kJointVelocity;
    if (all_torque) fields |= kJointTorque;
    joint_state_.fields = fields;
    joint_state_.valid = all_fresh && bus_state_ != BusState::kBusOff;
    joint_state_.stamp_ns = all_fresh ? oldest : 0;
  }

  FrameTransport& transport_;
  MasterConfig<kDrives> config_{};
  MasterPhase phase_ = MasterPhase::kUnconfigured;
  MasterFault fault_ = MasterFault::kNone;
  int fault_drive_ = -1;
  BusState bus_state_ = BusState::kErrorActive;
  bool bus_off_seen_ = false;
  std::int64_t now_hint_ = 0;  // this cycle's time (monotonic ns): heartbeats and TPDOs are timed by the drain
  std::array<std::int8_t, 128> node_to_drive_{};
  std::array<SdoClient, kDrives> sdo_{};
  std::array<HeartbeatConsumer, kDrives> heartbeats_{};
  std::array<DriveStateMachine, kDrives> machines_{};
  std::array<DriveDiagnostics, kDrives> diagnostics_{};
  std::array<bool, kDrives> pdo_this_cycle_{};
  std::array<std::array<SdoStep, kMaxSdoSteps>, kDrives> steps_{};
  std::array<std::size_t, kDrives> step_count_{};
  std::array<std::size_t, kDrives> step_{};
  std::array<bool, kDrives> step_started_{};
  std::array<CanFrame, kRxBatch> rx_{};
  std::array<CanFrame, kTxBatch> tx_{};
  std::size_t tx_count_ = 0;
  TransportStatus last_send_ = TransportStatus::kOk;
  JointState<kJoints> joint_state_{};
  MasterCounters counters_{};
};

}  // namespace concerto::socketcan
