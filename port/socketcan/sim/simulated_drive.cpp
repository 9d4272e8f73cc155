#include "socketcan/sim/simulated_drive.hpp"

#include <cmath>

#include "socketcan/cob_id.hpp"
#include "socketcan/emergency.hpp"
#include "socketcan/sdo_abort.hpp"
#include "socketcan/sdo_frame.hpp"

namespace concerto::socketcan {
namespace {

constexpr std::uint32_t kPdoDisabled = 0x80000000u;  // COB-ID bit 31
constexpr std::uint16_t kStatusVoltageEnabled = 0x0010;
constexpr std::uint16_t kStatusRemote = 0x0200;
constexpr std::uint16_t kStatusTargetReached = 0x0400;
constexpr std::uint16_t kEmcyCommunication = 0x8100;  // left NMT operational while enabled

}  // namespace

SimulatedDrive::SimulatedDrive(FrameTransport& port, const SimulatedDriveConfig& config) noexcept
    : port_(port), config_(config), position_(config.initial_position) {
  reset_communication();
  reset_application();
}

void SimulatedDrive::power_on(std::int64_t now_ns) noexcept {
  powered_ = true;
  booted_ = false;
  boot_at_ns_ = now_ns + config_.boot_delay_ns;
}

void SimulatedDrive::reset_communication() noexcept {
  cycle_us_ = 0;
  heartbeat_ms_ = 0;
  // Factory layout: PDO1 on (RPDO1 controlword + target position, TPDO1 statusword + position
  // actual), PDOs 2..4 off and empty.
  for (unsigned n = 0; n < 4; ++n) {
    rpdo_cob_[n] = rpdo_id(n + 1, config_.node_id) | (n == 0 ? 0u : kPdoDisabled);
    tpdo_cob_[n] = tpdo_id(n + 1, config_.node_id) | (n == 0 ? 0u : kPdoDisabled);
    rpdo_type_[n] = n == 0 ? 1 : 255;
    tpdo_type_[n] = n == 0 ? 1 : 255;
    rpdo_map_[n] = PdoMapping{};
    tpdo_map_[n] = PdoMapping{};
  }
  rpdo_map_[0].add(kControlword);
  rpdo_map_[0].add(kTargetPosition);
  tpdo_map_[0].add(kStatusword);
  tpdo_map_[0].add(kPositionActual);
}

void SimulatedDrive::reset_application() noexcept {
  objects_ = DriveObjects{};
  latched_ = DriveObjects{};
  have_latched_ = false;
  ip_value_ = 0;
  ip_exponent_ = 0;
  state_ = Cia402State::kNotReadyToSwitchOn;
  previous_cw_ = 0;
  fault_code_ = 0;
  fault_reported_ = false;
  velocity_ = 0;  // the joint itself stays where it is
  last_sync_ns_ = -1;
}

void SimulatedDrive::boot_now() noexcept {
  booted_ = true;
  nmt_ = NmtState::kPreOperational;
  state_ = Cia402State::kSwitchOnDisabled;  // transition 1: automatic after initialization
  queue(heartbeat_frame(config_.node_id, NmtState::kBootUp));
  next_heartbeat_ns_ = now_ns_ + static_cast<std::int64_t>(heartbeat_ms_) * 1'000'000;
}

void SimulatedDrive::queue(const CanFrame& f) noexcept {
  if (outbox_count_ < kOutbox) outbox_[outbox_count_++] = f;
}

void SimulatedDrive::send_emergency(std::uint16_t code, std::uint8_t error_register) noexcept {
  queue(emergency_frame(config_.node_id, code, error_register));
}

void SimulatedDrive::inject_fault(std::uint16_t emcy_code) noexcept {
  if (state_ == Cia402State::kFault || state_ == Cia402State::kFaultReactionActive) return;
  state_ = Cia402State::kFaultReactionActive;  // transition 13
  fault_reported_ = false;
  fault_code_ = emcy_code;
  send_emergency(emcy_code, 0x01);  // error register bit 0: generic error
}

void SimulatedDrive::abort_sdo_on(std::uint16_t index, std::uint8_t sub, std::uint32_t code) noexcept {
  abort_armed_ = true;
  abort_index_ = index;
  abort_sub_ = sub;
  abort_code_ = code;
}

void SimulatedDrive::step(std::int64_t now_ns) noexcept {
  now_ns_ = now_ns;
  const bool alive = powered_ && !never_boot_;
  if (alive && !booted_ && now_ns >= boot_at_ns_) boot_now();
  for (;;) {
    std::size_t n = 0;
    (void)port_.receive(inbox_, n);
    for (std::size_t k = 0; k < n; ++k) {
      const CanFrame& f = inbox_[k];
      if (!alive || !booted_ || !is_standard_data(f)) continue;  // unpowered, booting: deaf
      const std::uint32_t id = f.id & kStandardIdMask;
      if (id == kNmtId) on_nmt(f);
      else if (id == kSyncId && nmt_ == NmtState::kOperational) on_sync(now_ns);
      else if (id == (rpdo_cob_[0] & kStandardIdMask) && (rpdo_cob_[0] & kPdoDisabled) == 0 &&
               nmt_ == NmtState::kOperational) {
        DriveObjects next = objects_;
        if (decode_pdo(rpdo_map_[0], f, next)) {
          latched_ = next;
          have_latched_ = true;
        } else {
          ++malformed_pdos_;
        }
      } else if (id == cob_id(FunctionCode::kSdoRequest, config_.node_id) &&
                 (nmt_ == NmtState::kPreOperational || nmt_ == NmtState::kOperational)) {
        on_sdo(f);
      }
    }
    if (n < inbox_.size()) break;
  }
  if (alive && booted_ && heartbeat_ms_ > 0 && !heartbeat_stopped_ && now_ns >= next_heartbeat_ns_) {
    queue(heartbeat_frame(config_.node_id, nmt_));
    const std::int64_t period = static_cast<std::int64_t>(heartbeat_ms_) * 1'000'000;
    next_heartbeat_ns_ = next_heartbeat_ns_ + period > now_ns ? next_heartbeat_ns_ + period : now_ns + period;
  }
  if (!alive) outbox_count_ = 0;
  if (outbox_count_ > 0) {
    std::size_t sent = 0;
    (void)port_.send(std::span<const CanFrame>(outbox_.data(), outbox_count_), sent);
    outbox_count_ = 0;
  }
}

void SimulatedDrive::leave_operational() noexcept {
  if (state_ == Cia402State::kOperationEnabled) inject_fault(kEmcyCommunication);
}

void SimulatedDrive::on_nmt(const CanFrame& f) noexcept {
  if (f.len != 2 || (f.data[1] != 0 && f.data[1] != config_.node_id) || !is_nmt_command(f.data[0])) return;
  switch (static_cast<NmtCommand>(f.data[0])) {
    case NmtCommand::kStart: nmt_ = NmtState::kOperational; break;
    case NmtCommand::kStop:
      leave_operational();
      nmt_ = NmtState::kStopped;
      break;
    case NmtCommand::kEnterPreOperational:
      leave_operational();
      nmt_ = NmtState::kPreOperational;
      break;
    case NmtCommand::kResetNode:
      reset_application();
      reset_communication();
      booted_ = false;
      boot_at_ns_ = now_ns_ + config_.boot_delay_ns;
      break;
    case NmtCommand::kResetCommunication:
      leave_operational();
      reset_communication();
      booted_ = false;
      boot_at_ns_ = now_ns_ + config_.boot_delay_ns;
      break;
  }
}

double SimulatedDrive::sync_period_s(std::int64_t now_ns) const noexcept {
  if (ip_value_ > 0) return ip_value_ * std::pow(10.0, ip_exponent_);
  if (cycle_us_ > 0) return cycle_us_ * 1e-6;
  if (last_sync_ns_ >= 0 && now_ns > last_sync_ns_) return static_cast<double>(now_ns - last_sync_ns_) * 1e-9;
  return 1e-3;
}

void SimulatedDrive::on_sync(std::int64_t now_ns) noexcept {
  ++syncs_;
  const double dt = sync_period_s(now_ns);
  last_sync_ns_ = now_ns;
  if (state_ == Cia402State::kFaultReactionActive && fault_reported_) state_ = Cia402State::kFault;  // transition 14
  if (have_latched_) {  // synchronous RPDO: what arrived since the last SYNC takes effect now
    objects_.controlword = latched_.controlword;
    objects_.modes_of_operation = latched_.modes_of_operation;
    objects_.target_position = latched_.target_position;
    objects_.target_velocity = latched_.target_velocity;
    objects_.target_torque = latched_.target_torque;
    have_latched_ = false;
    apply_controlword(objects_.controlword);
  }

  // The plant, in counts and counts/s.
  const double tau = config_.lag_time_constant_s > 0 ? config_.lag_time_constant_s : 1e-6;
  const double a = 1.0 - std::exp(-dt / tau);
  objects_.torque_actual = 0;
  if (state_ == Cia402State::kOperationEnabled) {
    switch (objects_.modes_of_operation) {
      case static_cast<std::int8_t>(OperationMode::kCyclicPosition): {
        const double next = position_ + a * (objects_.target_position - position_);
        velocity_ = (next - position_) / dt;
        position_ = next;
        break;
      }
      case static_cast<std::int8_t>(OperationMode::kCyclicVelocity):
        velocity_ += a * (objects_.target_velocity - velocity_);
        position_ += velocity_ * dt;
        break;
      case static_cast<std::int8_t>(OperationMode::kCyclicTorque):
        velocity_ += a * (config_.velocity_per_torque_unit * objects_.target_torque - velocity_);
        position_ += velocity_ * dt;
        objects_.torque_actual = objects_.target_torque;
        break;
      default: velocity_ = 0; break;  // no cyclic mode selected: hold
    }
  } else {
    velocity_ = 0;  // quick stop (its ramp taken as instantaneous) and every state without torque
  }

  std::uint16_t sw = statusword_bits(state_) | kStatusRemote;
  if (state_ == Cia402State::kReadyToSwitchOn || state_ == Cia402State::kSwitchedOn ||
      state_ == Cia402State::kOperationEnabled || state_ == Cia402State::kQuickStopActive)
    sw |= kStatusVoltageEnabled;
  if (std::fabs(objects_.target_position - position_) < 10.0) sw |= kStatusTargetReached;
  objects_.statusword = sw;
  objects_.modes_of_operation_display = objects_.modes_of_operation;
  objects_.position_actual = static_cast<std::int32_t>(std::lround(position_));
  objects_.velocity_actual = static_cast<std::int32_t>(std::lround(velocity_));
  if (state_ == Cia402State::kFaultReactionActive) fault_reported_ = true;

  if ((tpdo_cob_[0] & kPdoDisabled) == 0 && tpdo_type_[0] == 1) {
    CanFrame f;
    f.id = tpdo_cob_[0] & kStandardIdMask;
    encode_pdo(tpdo_map_[0], objects_, f);
    queue(f);
  }
}

void SimulatedDrive::apply_controlword(std::uint16_t cw) noexcept {
  const bool reset_edge = (cw & kCwFaultReset) != 0 && (previous_cw_ & kCwFaultReset) == 0;
  previous_cw_ = cw;
  // Transition numbers of CiA 402 in the comments.
  switch (state_) {
    case Cia402State::kSwitchOnDisabled:
      if (is_shutdown(cw)) state_ = Cia402State::kReadyToSwitchOn;  // 2
      break;
    case Cia402State::kReadyToSwitchOn:
      if (is_disable_voltage(cw) || is_quick_stop(cw)) state_ = Cia402State::kSwitchOnDisabled;  // 7
      else if (is_switch_on(cw) || is_enable_operation(cw)) state_ = Cia402State::kSwitchedOn;  // 3
      break;
    case Cia402State::kSwitchedOn:
      if (is_disable_voltage(cw) || is_quick_stop(cw)) state_ = Cia402State::kSwitchOnDisabled;  // 10
      else if (is_shutdown(cw)) state_ = Cia402State::kReadyToSwitchOn;                            // 6
      else if (is_enable_operation(cw)) {                                                          // 4
        state_ = Cia402State::kOperationEnabled;
        objects_.target_position = static_cast<std::int32_t>(std::lround(position_));  // no jump on enable
      }
      break;
    case Cia402State::kOperationEnabled:
      if (is_disable_voltage(cw)) state_ = Cia402State::kSwitchOnDisabled;   // 9
      else if (is_quick_stop(cw)) state_ = Cia402State::kQuickStopActive;    // 11
      else if (is_shutdown(cw)) state_ = Cia402State::kReadyToSwitchOn;      // 8
      else if (is_switch_on(cw)) state_ = Cia402State::kSwitchedOn;          // 5 (disable operation)
      break;
    case Cia402State::kQuickStopActive:
      // Quick stop option "stay in quick stop active": leaves on disable voltage or enable.
      if (is_disable_voltage(cw)) state_ = Cia402State::kSwitchOnDisabled;  // 12
      else if (is_enable_operation(cw)) state_ = Cia402State::kOperationEnabled;  // 16
      break;
    case Cia402State::kFault:
      if (reset_edge) {  // 15
        state_ = Cia402State::kSwitchOnDisabled;
        fault_code_ = 0;
        send_emergency(0x0000, 0x00);  // error reset
      }
      break;
    case Cia402State::kNotReadyToSwitchOn:
    case Cia402State::kFaultReactionActive:
    case Cia402State::kUnknown: break;  // automatic transitions only
  }
}

std::uint32_t SimulatedDrive::read_object(std::uint16_t index, std::uint8_t sub, std::uint32_t& value,
                                          unsigned& bytes) const noexcept {
  auto plain = [&](std::uint32_t v, unsigned n) -> std::uint32_t {
    if (sub != 0) return kAbortNoSubIndex;
    value = v;
    bytes = n;
    return 0;
  };
  const bool rpdo_comm = index >= 0x1400 && index <= 0x1403, tpdo_comm = index >= 0x1800 && index <= 0x1803;
  const bool rpdo_map = index >= 0x1600 && index <= 0x1603, tpdo_map = index >= 0x1A00 && index <= 0x1A03;
  if (rpdo_comm || tpdo_comm) {
    const unsigned n = index & 0x3u;
    if (sub == 0) { value = 2; bytes = 1; return 0; }
    if (sub == 1) { value = rpdo_comm ? rpdo_cob_[n] : tpdo_cob_[n]; bytes = 4; return 0; }
    if (sub == 2) { value = rpdo_comm ? rpdo_type_[n] : tpdo_type_[n]; bytes = 1; return 0; }
    return kAbortNoSubIndex;
  }
  if (rpdo_map || tpdo_map) {
    const PdoMapping& m = rpdo_map ? rpdo_map_[index & 0x3u] : tpdo_map_[index & 0x3u];
    if (sub == 0) { value = m.count; bytes = 1; return 0; }
    if (sub <= PdoMapping::kMaxEntries) { value = m.entries[sub - 1u].mapping_value(); bytes = 4; return 0; }
    return kAbortNoSubIndex;
  }
  switch (index) {
    case 0x1000: return plain(config_.device_type, 4);
    case 0x1006: return plain(cycle_us_, 4);
    case 0x1017: return plain(heartbeat_ms_, 2);
    case 0x6040: return plain(objects_.controlword, 2);
    case 0x6041: return plain(objects_.statusword, 2);
    case 0x6060: return plain(static_cast<std::uint8_t>(objects_.modes_of_operation), 1);
    case 0x6061: return plain(static_cast<std::uint8_t>(objects_.modes_of_operation_display), 1);
    case 0x6064: return plain(static_cast<std::uint32_t>(objects_.position_actual), 4);
    case 0x606C: return plain(static_cast<std::uint32_t>(objects_.velocity_actual), 4);
    case 0x6077: return plain(static_cast<std::uint16_t>(objects_.torque_actual), 2);
    case 0x607A: return plain(static_cast<std::uint32_t>(objects_.target_position), 4);
    case 0x60FF: return plain(static_cast<std::uint32_t>(objects_.target_velocity), 4);
    case 0x6071: return plain(static_cast<std::uint16_t>(objects_.target_torque), 2);
    case 0x60C2:
      if (sub == 0) { value = 2; bytes = 1; return 0; }
      if (sub == 1) { value = ip_value_; bytes = 1; return 0; }
      if (sub == 2) { value = static_cast<std::uint8_t>(ip_exponent_); bytes = 1; return 0; }
      return kAbortNoSubIndex;
    default: return kAbortNoObject;
  }
}

std::uint32_t SimulatedDrive::write_object(std::uint16_t index, std::uint8_t sub, std::uint32_t value,
                                           unsigned bytes) noexcept {
  std::uint32_t current = 0;
  unsigned size = 0;
  if (const std::uint32_t abort = read_object(index, sub, current, size); abort != 0) return abort;
  const bool record_count = sub == 0 && ((index >= 0x1400 && index <= 0x1403) || (index >= 0x1800 && index <= 0x1803) ||
                                         index == 0x60C2);
  if (index == 0x1000 || index == 0x6041 || index == 0x6061 || index == 0x6064 || index == 0x606C ||
      index == 0x6077 || record_count)
    return kAbortReadOnly;
  if (bytes != size) return kAbortLengthMismatch;

  const bool rpdo_comm = index >= 0x1400 && index <= 0x1403, tpdo_comm = index >= 0x1800 && index <= 0x1803;
  const bool rpdo_map = index >= 0x1600 && index <= 0x1603, tpdo_map = index >= 0x1A00 && index <= 0x1A03;
  if (rpdo_comm || tpdo_comm) {
    const unsigned n = index & 0x3u;
    if (sub == 1) (rpdo_comm ? rpdo_cob_[n] : tpdo_cob_[n]) = value;
    else if (value != 1) return kAbortValueRange;  // this drive implements synchronous transmission only
    else (rpdo_comm ? rpdo_type_[n] : tpdo_type_[n]) = static_cast<std::uint8_t>(value);
    return 0;
  }
  if (rpdo_map || tpdo_map) {
    const unsigned n = index & 0x3u;
    PdoMapping& m = rpdo_map ? rpdo_map_[n] : tpdo_map_[n];
    const std::uint32_t cob = rpdo_map ? rpdo_cob_[n] : tpdo_cob_[n];
    // The remapping sequence of CiA 301: only while the PDO is disabled, entries only while sub0 is 0.
    if ((cob & kPdoDisabled) == 0) return kAbortDeviceState;
    if (sub == 0) {
      if (value > PdoMapping::kMaxEntries) return kAbortValueRange;
      PdoMapping candidate = m;
      candidate.count = static_cast<std::uint8_t>(value);
      if (candidate.bits() > 64) return kAbortPdoTooLong;
      m.count = candidate.count;
      return 0;
    }
    if (m.count != 0) return kAbortDeviceState;
    const PdoEntry e = PdoEntry::from_mapping_value(value);
    if (!is_mappable(e, rpdo_map ? PdoDirection::kReceive : PdoDirection::kTransmit)) return kAbortNotMappable;
    m.entries[sub - 1u] = e;
    return 0;
  }
  switch (index) {
    case 0x1006: cycle_us_ = value; return 0;
    case 0x1017:
      heartbeat_ms_ = static_cast<std::uint16_t>(value);
      next_heartbeat_ns_ = now_ns_ + static_cast<std::int64_t>(heartbeat_ms_) * 1'000'000;
      return 0;
    case 0x6040:
      objects_.controlword = static_cast<std::uint16_t>(value);
      apply_controlword(objects_.controlword);
      return 0;
    case 0x6060:
      if (value != 8 && value != 9 && value != 10) return kAbortValueRange;
      objects_.modes_of_operation = static_cast<std::int8_t>(value);
      return 0;
    case 0x607A: objects_.target_position = static_cast<std::int32_t>(value); return 0;
    case 0x60FF: objects_.target_velocity = static_cast<std::int32_t>(value); return 0;
    case 0x6071: objects_.target_torque = static_cast<std::int16_t>(value); return 0;
    case 0x60C2:
      if (sub == 1) ip_value_ = static_cast<std::uint8_t>(value);
      else ip_exponent_ = static_cast<std::int8_t>(value);
      return 0;
    default: return kAbortUnsupportedAccess;
  }
}

void SimulatedDrive::on_sdo(const CanFrame& f) noexcept {
  ++sdo_requests_;
  SdoFrame r;
  if (sdo_silent_ || !decode_sdo(f, r) || r.command == kSdoAbort) return;  // a client abort ends nothing here
  const std::uint32_t reply_id = cob_id(FunctionCode::kSdoResponse, config_.node_id);
  auto abort = [&](std::uint32_t code) { queue(SdoFrame{kSdoAbort, r.index, r.sub, code}.to_frame(reply_id)); };
  if (abort_armed_ && r.index == abort_index_ && r.sub == abort_sub_) {
    abort(abort_code_);
    return;
  }
  if (r.command == kSdoUploadRequest) {
    std::uint32_t value = 0;
    unsigned bytes = 0;
    if (const std::uint32_t code = read_object(r.index, r.sub, value, bytes); code != 0) abort(code);
    else queue(SdoFrame{sdo_upload_command(bytes), r.index, r.sub, value}.to_frame(reply_id));
    return;
  }
  if ((r.command & 0xE0) == 0x20) {  // download initiate
    if ((r.command & 0x02) == 0) {   // segmented: this drive's objects all fit 4 bytes
      abort(kAbortCommandSpecifier);
      return;
    }
    const unsigned bytes = (r.command & 0x01) != 0 ? 4u - ((r.command >> 2) & 0x03u) : 4u;
    const std::uint32_t value = bytes == 4 ? r.data : (r.data & ((1u << (8 * bytes)) - 1u));
    if (const std::uint32_t code = write_object(r.index, r.sub, value, bytes); code != 0) abort(code);
    else queue(SdoFrame{kSdoDownloadConfirm, r.index, r.sub, 0}.to_frame(reply_id));
    return;
  }
  abort(kAbortCommandSpecifier);
}

}  // namespace concerto::socketcan
