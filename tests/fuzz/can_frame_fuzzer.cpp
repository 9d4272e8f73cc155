// libFuzzer target for the CAN frame decoders of port/socketcan under ASan+UBSan (and
// _GLIBCXX_ASSERTIONS, so an index past a frame's 8 data bytes traps even inside the
// struct): error frames, EMCY, SDO responses (through an SdoClient with a transfer pending),
// heartbeats (through a HeartbeatConsumer), PDO decode/encode round trips, and all of them
// through the CANopen master's receive path, in a master brought up against simulated
// drives to each of its phases (booting, configuring, starting, operational, enabled) before the
// fuzzed frames replace the bus. What each frame must do to the master's counters is
// derived here from CANOPEN.md's COB-ID table, independently of the master's dispatch; a
// violation is __builtin_trap().
//
// Input: byte 0 picks the phase (bits 0-2, modulo 5) and the command mode (bits 3-4); then records
// of 14 bytes: [control, id (u32 LE, flags included), length (0..15: also the invalid 9..15),
// 8 data bytes]. Control bit 0 ends a cycle after this frame; bits 1-3 advance the clock by
// that many ms first (timeouts, heartbeat loss); bits 4-6 ask the master for nothing,
// enable, disable, quick stop or fault reset; bit 7 makes the cycle's set points NaN.
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <span>

#include "socketcan/canopen_master.hpp"
#include "socketcan/emergency.hpp"
#include "socketcan/error_frame.hpp"
#include "socketcan/heartbeat_consumer.hpp"
#include "socketcan/sim/in_process_bus.hpp"
#include "socketcan/pdo_mapping.hpp"
#include "socketcan/sdo_client.hpp"
#include "socketcan/sdo_frame.hpp"
#include "socketcan/sim/simulated_drive.hpp"

namespace {

using namespace concerto;
using namespace concerto::socketcan;

// Names the broken invariant before the trap, so a crash report says which one.
#define CONCERTO_CHECK(condition)                                                    \
  do {                                                                               \
    if (!(condition)) {                                                              \
      std::fprintf(stderr, "invariant broken: %s (line %d)\n", #condition, __LINE__); \
      __builtin_trap();                                                              \
    }                                                                                \
  } while (false)

constexpr std::size_t kDrives = 3;
constexpr std::int64_t kMs = 1'000'000;
constexpr std::size_t kRecord = 14;
constexpr std::size_t kMaxBatch = 32;  // below the master's kRxBatch: one cycle drains a whole batch
static_assert(kMaxBatch <= CanopenMaster<kDrives>::kRxBatch);

// Three drives, one per cyclic mode, with PDO layouts of different lengths (8, 7 and 8
// bytes in, 6, 7 and 4 out), so the decoders see 8-, 16- and 32-bit objects at every offset.
MasterConfig<kDrives> fuzz_config() {
  MasterConfig<kDrives> c;
  c.bus.boot_timeout_ns = 100 * kMs;
  c.bus.sdo_timeout_ns = 20 * kMs;
  c.bus.enable_timeout_ns = 50 * kMs;
  const OperationMode modes[kDrives] = {OperationMode::kCyclicPosition, OperationMode::kCyclicVelocity,
                                        OperationMode::kCyclicTorque};
  for (std::size_t i = 0; i < kDrives; ++i) {
    DriveConfig& d = c.drives[i];
    d.node_id = static_cast<std::uint8_t>(i + 1);
    d.mode = modes[i];
    d.counts_per_radian = 1048576.0 / 6.283185307179586;
    d.velocity_units_per_radian_per_second = 1000.0;
    d.torque_units_per_newton_metre = 20.0;
    d.rpdo = default_rpdo(modes[i]);
    d.tpdo = default_tpdo(modes[i]);
  }
  // Drive 2 (velocity): the mode byte in both directions.
  c.drives[1].rpdo.add(kModesOfOperation);
  c.drives[1].tpdo = PdoMapping{};
  c.drives[1].tpdo.add(kStatusword);
  c.drives[1].tpdo.add(kModesOfOperationDisplay);
  c.drives[1].tpdo.add(kPositionActual);
  return c;
}

// The master's transport: the in-process bus while the harness brings the master up, the
// fuzzed frames afterwards. In fuzz mode it also checks what the master sends.
class FuzzTransport final : public FrameTransport {
 public:
  FrameTransport* forward = nullptr;
  std::span<const CanFrame> pending{};
  int syncs_this_cycle = 0;
  bool fault_latched = false;  // a fault was latched before this cycle began

  TransportStatus send(std::span<const CanFrame> frames, std::size_t& sent) noexcept override {
    if (forward != nullptr) return forward->send(frames, sent);
    CONCERTO_CHECK(frames.size() <= CanopenMaster<kDrives>::kTxBatch);
    for (const CanFrame& f : frames) {
      CONCERTO_CHECK(is_standard_data(f));  // 11-bit data frames of at most 8 bytes, nothing else
      CONCERTO_CHECK(f.id <= kStandardIdMask);
      if (f.id == kSyncId) ++syncs_this_cycle;
      // A latched fault quick-stops every drive: no RPDO may ask for "enable operation"
      // until the fault is reset, whatever the drives report.
      if (fault_latched && (f.id & kFunctionMask) == 0x200 && f.len >= 2)
        CONCERTO_CHECK((f.data[0] & 0x8F) != 0x0F);
    }
    CONCERTO_CHECK(syncs_this_cycle <= 1);
    sent = frames.size();
    counters_.frames_sent += sent;
    return TransportStatus::kOk;
  }
  TransportStatus receive(std::span<CanFrame> frames, std::size_t& received) noexcept override {
    if (forward != nullptr) return forward->receive(frames, received);
    received = 0;
    while (received < frames.size() && !pending.empty()) {
      frames[received++] = pending.front();
      pending = pending.subspan(1);
    }
    counters_.frames_received += received;
    return TransportStatus::kOk;
  }
  const TransportCounters& counters() const noexcept override { return counters_; }

 private:
  TransportCounters counters_{};
};

// The master at the start of each phase, made once by running it against simulated drives.
struct Snapshots {
  static constexpr int kPhases = 5;  // booting, configuring, starting, operational, enabled
  FuzzTransport transport;
  InProcessBus<kDrives + 1, 256> bus;
  std::array<CanopenMaster<kDrives>*, kPhases> master{};
  std::array<std::int64_t, kPhases> now{};

  Snapshots() {
    static CanopenMaster<kDrives> live(transport);
    static std::array<SimulatedDrive*, kDrives> drives{};
    transport.forward = &bus.port(0);
    for (std::size_t i = 0; i < kDrives; ++i) {
      SimulatedDriveConfig d;
      d.node_id = static_cast<std::uint8_t>(i + 1);
      d.initial_position = static_cast<std::int32_t>(1000 * (i + 1));
      drives[i] = new SimulatedDrive(bus.port(i + 1), d);  // not RT: once, at start, never freed
      drives[i]->power_on(0);
    }
    CONCERTO_CHECK(live.configure(fuzz_config()).ok());
    std::int64_t t = 0;
    JointCommand<kDrives> hold{};
    auto tick = [&] {
      t += kMs;
      bus.set_time(t);
      live.cycle(t, hold);
      for (SimulatedDrive* d : drives) d->step(t);
    };
    auto take = [&](int phase) {
      master[static_cast<std::size_t>(phase)] = new CanopenMaster<kDrives>(live);
      now[static_cast<std::size_t>(phase)] = t;
    };
    CONCERTO_CHECK(live.start(t));
    tick();
    CONCERTO_CHECK(live.phase() == MasterPhase::kBooting);
    take(0);
    for (int k = 0; k < 50 && live.phase() != MasterPhase::kConfiguring; ++k) tick();
    CONCERTO_CHECK(live.phase() == MasterPhase::kConfiguring);
    take(1);
    for (int k = 0; k < 300 && live.phase() != MasterPhase::kStarting; ++k) tick();
    CONCERTO_CHECK(live.phase() == MasterPhase::kStarting);
    take(2);
    for (int k = 0; k < 50 && live.phase() != MasterPhase::kOperational; ++k) tick();
    CONCERTO_CHECK(live.phase() == MasterPhase::kOperational);
    for (int k = 0; k < 3; ++k) tick();
    take(3);
    CONCERTO_CHECK(live.enable(t));
    for (int k = 0; k < 30 && !live.all_enabled(); ++k) tick();
    CONCERTO_CHECK(live.all_enabled());
    take(4);
    transport.forward = nullptr;  // from here on the fuzzer is the bus
  }
};

bool same(const DriveObjects& a, const DriveObjects& b) {
  return a.controlword == b.controlword && a.statusword == b.statusword &&
         a.modes_of_operation == b.modes_of_operation && a.modes_of_operation_display == b.modes_of_operation_display &&
         a.position_actual == b.position_actual && a.velocity_actual == b.velocity_actual &&
         a.torque_actual == b.torque_actual && a.target_position == b.target_position &&
         a.target_velocity == b.target_velocity && a.target_torque == b.target_torque;
}

std::uint32_t le32(const CanFrame& f, std::size_t at) {
  return static_cast<std::uint32_t>(f.data[at]) | (static_cast<std::uint32_t>(f.data[at + 1]) << 8) |
         (static_cast<std::uint32_t>(f.data[at + 2]) << 16) | (static_cast<std::uint32_t>(f.data[at + 3]) << 24);
}

void check_error_frame(const CanFrame& f) {
  ErrorFrame e;
  e.tx_error_count = 0xA5;  // a sentinel: anything but kOk must leave `e` untouched
  const ErrorFrameStatus s = decode_error_frame(f, e);
  const std::uint32_t classes = f.id & ~(kErrorFlag | kExtendedFlag | kRemoteFlag);
  if ((f.id & kErrorFlag) == 0) CONCERTO_CHECK(s == ErrorFrameStatus::kNotAnErrorFrame);
  else if (f.len != 8) CONCERTO_CHECK(s == ErrorFrameStatus::kBadLength);
  else if ((classes & ~kErrClassMask) != 0) CONCERTO_CHECK(s == ErrorFrameStatus::kUnknownClass);
  else CONCERTO_CHECK(s == ErrorFrameStatus::kOk);
  if (s != ErrorFrameStatus::kOk) {
    CONCERTO_CHECK(e.tx_error_count == 0xA5 && e.classes == 0);
    return;
  }
  CONCERTO_CHECK(e.classes == classes);
  CONCERTO_CHECK(e.bus_off == ((classes & kErrBusOff) != 0));
  CONCERTO_CHECK(e.restarted == ((classes & kErrRestarted) != 0));
  const bool controller = (classes & kErrController) != 0;
  CONCERTO_CHECK(e.error_passive == (controller && (f.data[1] & (kCtrlRxPassive | kCtrlTxPassive)) != 0));
  CONCERTO_CHECK(e.error_warning == (controller && (f.data[1] & (kCtrlRxWarning | kCtrlTxWarning)) != 0));
  CONCERTO_CHECK(!e.has_counters || (e.tx_error_count == f.data[6] && e.rx_error_count == f.data[7]));
  for (int b = 0; b < 4; ++b) {
    const BusState before = static_cast<BusState>(b);
    const BusState after = e.next_state(before);
    if (e.bus_off) CONCERTO_CHECK(after == BusState::kBusOff);  // bus-off dominates
    else CONCERTO_CHECK(after != BusState::kBusOff || (before == BusState::kBusOff && !e.restarted && !e.back_to_active));
    // Without a restart or "back to active" the state only gets worse.
    if (!e.restarted && !e.back_to_active) CONCERTO_CHECK(after >= before);
    if (e.error_passive && !e.bus_off) CONCERTO_CHECK(after >= BusState::kErrorPassive);
  }
}

void check_emergency(const CanFrame& f) {
  Emergency e;
  const bool ok = decode_emergency(f, e);
  CONCERTO_CHECK(ok == (f.len == 8));
  if (!ok) return;
  CONCERTO_CHECK(e.error_code == (f.data[0] | (f.data[1] << 8)) && e.error_register == f.data[2]);
  for (std::size_t i = 0; i < 5; ++i) CONCERTO_CHECK(e.manufacturer[i] == f.data[3 + i]);
}

// One transfer pending (a read or a write, of the object the frame names or of another),
// then the frame as its answer: the outcome CiA 301's expedited protocol prescribes.
void check_sdo_response(const CanFrame& f, std::uint8_t control) {
  SdoClient c;
  c.set_node(7);
  const bool named = (control & 0x04) != 0;  // the request names the frame's own object
  const std::uint16_t index = named ? static_cast<std::uint16_t>(f.data[1] | (f.data[2] << 8)) : 0x2000;
  const std::uint8_t sub = named ? f.data[3] : 1;
  const bool upload = (control & 0x08) != 0;
  const bool started = upload ? c.upload(index, sub, 0, 10 * kMs) : c.download(index, sub, 0x12345678u, 4, 0, 10 * kMs);
  CONCERTO_CHECK(started && c.status() == SdoStatus::kBusy);
  CanFrame request;
  CONCERTO_CHECK(c.take_outgoing(request) && request.id == 0x600u + 7 && request.len == 8);
  c.on_response(f);

  SdoFrame r;
  const bool decoded = decode_sdo(f, r);
  CONCERTO_CHECK(decoded == (f.len == 8));
  CanFrame out;
  const bool abort_sent = c.take_outgoing(out);
  if (!decoded) {  // not an SDO frame: ignored, counted, still waiting
    CONCERTO_CHECK(c.status() == SdoStatus::kBusy && c.unexpected_responses() == 1 && !abort_sent);
    return;
  }
  CONCERTO_CHECK(r.index == (f.data[1] | (f.data[2] << 8)) && r.sub == f.data[3] && r.data == le32(f, 4));
  const bool matches = r.index == index && r.sub == sub;
  if (r.command == kSdoAbort) {
    if (matches) CONCERTO_CHECK(c.status() == SdoStatus::kAborted && c.abort_code() == r.data);
    else CONCERTO_CHECK(c.status() == SdoStatus::kBusy && c.unexpected_responses() == 1);  // stale
    CONCERTO_CHECK(!abort_sent);  // an abort is never answered with one
    return;
  }
  bool done = false;
  if (matches && !upload) done = r.command == kSdoDownloadConfirm;
  if (matches && upload) done = (r.command & 0xE0) == 0x40 && (r.command & 0x02) != 0;
  if (!done) {
    CONCERTO_CHECK(c.status() == SdoStatus::kBadResponse);
    CONCERTO_CHECK(abort_sent && out.id == 0x600u + 7 && out.len == 8 && out.data[0] == kSdoAbort);
    CONCERTO_CHECK((out.data[1] | (out.data[2] << 8)) == index && out.data[3] == sub);
    return;
  }
  CONCERTO_CHECK(c.status() == SdoStatus::kDone && !abort_sent);
  if (upload) {
    const unsigned bytes = (r.command & 0x01) != 0 ? 4u - ((r.command >> 2) & 0x03u) : 4u;
    CONCERTO_CHECK(c.value_bytes() == bytes);
    CONCERTO_CHECK(bytes == 4 ? c.value() == r.data : c.value() == (r.data & ((1u << (8 * bytes)) - 1u)));
  }
  c.poll(100 * kMs);  // a finished transfer does not time out afterwards
  CONCERTO_CHECK(c.status() == SdoStatus::kDone);
}

void check_heartbeat(const CanFrame& f) {
  HeartbeatConsumer h;
  h.arm(0, 100 * kMs, 35 * kMs);
  if (f.len != 1 || !is_nmt_state(f.data[0])) return;  // the master counts these as malformed
  h.on_heartbeat(static_cast<NmtState>(f.data[0]), 10 * kMs);
  CONCERTO_CHECK(h.status() == HeartbeatStatus::kAlive && static_cast<std::uint8_t>(h.state()) == f.data[0]);
  CONCERTO_CHECK(h.boot_ups_since_arm() == (f.data[0] == 0 ? 1u : 0u));
  CONCERTO_CHECK(h.poll(45 * kMs) == HeartbeatStatus::kAlive);
  CONCERTO_CHECK(h.poll(45 * kMs + 1) == HeartbeatStatus::kLost);
}

// A PDO of the right length decodes and re-encodes to its own bytes (every layout here maps
// each object once); one of another length changes nothing.
void check_pdo(const CanFrame& f, const PdoMapping& m) {
  DriveObjects v;
  v.target_velocity = 0x5A5A5A5A;
  const DriveObjects before = v;
  if (!decode_pdo(m, f, v)) {
    CONCERTO_CHECK(f.len != m.bytes() && same(v, before));
    return;
  }
  CanFrame g;
  encode_pdo(m, v, g);
  CONCERTO_CHECK(g.len == f.len);
  for (std::size_t i = 0; i < g.len; ++i) CONCERTO_CHECK(g.data[i] == f.data[i]);
}

// What the master must count for one received frame (CANOPEN.md's COB-ID table).
struct Expect {
  std::uint64_t error_frames = 0, malformed = 0, unknown = 0;
  std::array<std::uint64_t, kDrives> pdos{}, emergencies{};
};

void expect_dispatch(const CanFrame& f, const MasterConfig<kDrives>& c, Expect& e) {
  if (is_error_frame(f)) {
    ++e.error_frames;
    ErrorFrame ignored;
    if (decode_error_frame(f, ignored) != ErrorFrameStatus::kOk) ++e.malformed;
    return;
  }
  if (!is_standard_data(f)) {
    ++e.unknown;
    return;
  }
  if (f.id > 0x7FF) {  // identifier bits above the 11 of a standard frame, without the EFF flag
    ++e.unknown;
    return;
  }
  const unsigned node = f.id & 0x7F, function = f.id & 0x780;
  if (node < 1 || node > kDrives) {
    ++e.unknown;
    return;
  }
  const std::size_t i = node - 1;
  switch (function) {
    case 0x180: (f.len == c.drives[i].tpdo.bytes() ? e.pdos[i] : e.malformed) += 1; return;
    case 0x580: e.malformed += f.len != 8 ? 1 : 0; return;
    case 0x700: e.malformed += (f.len != 1 || !is_nmt_state(f.data[0])) ? 1 : 0; return;
    case 0x080: (f.len == 8 ? e.emergencies[i] : e.malformed) += 1; return;
    default: ++e.unknown; return;
  }
}

JointCommand<kDrives> command_for(std::uint8_t mode_bits, std::uint8_t control, int cycle) {
  JointCommand<kDrives> c;
  c.mode = static_cast<CommandMode>(mode_bits & 3u);
  for (std::size_t k = 0; k < kDrives; ++k) {
    c.position[k] = 1e-3 * (cycle + static_cast<int>(k));
    c.velocity[k] = 0.1 * static_cast<double>(k);
    c.torque[k] = 2.0 * static_cast<double>(k) - 1.0;
  }
  if ((control & 0x80) != 0) {
    c.position[0] = NAN;
    c.velocity[1] = INFINITY;
    c.torque[2] = -INFINITY;
  }
  return c;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static Snapshots snapshots;
  static const MasterConfig<kDrives> config = fuzz_config();
  if (size < 1) return 0;
  const int phase = (data[0] & 7) % Snapshots::kPhases;
  CanopenMaster<kDrives> master(*snapshots.master[static_cast<std::size_t>(phase)]);
  std::int64_t now = snapshots.now[static_cast<std::size_t>(phase)];
  FuzzTransport& transport = snapshots.transport;

  std::array<CanFrame, kMaxBatch> batch{};
  std::size_t n = 0;
  Expect expected;
  int cycles = 0;
  std::uint8_t control = 0;

  auto run_cycle = [&] {
    now += kMs * (1 + ((control >> 1) & 7));
    switch ((control >> 4) & 7) {
      case 1: (void)master.enable(now); break;
      case 2: master.disable(now); break;
      case 3: master.quick_stop(now); break;
      case 4: (void)master.fault_reset(now); break;
      default: break;
    }
    const MasterCounters before = master.counters();
    std::array<std::uint64_t, kDrives> pdos{}, emergencies{};
    for (std::size_t i = 0; i < kDrives; ++i) {
      pdos[i] = master.drive(i).pdos_received;
      emergencies[i] = master.drive(i).emergencies;
    }
    expected = Expect{};
    for (std::size_t k = 0; k < n; ++k) expect_dispatch(batch[k], config, expected);
    transport.pending = std::span<const CanFrame>(batch.data(), n);
    transport.syncs_this_cycle = 0;
    transport.fault_latched = master.phase() == MasterPhase::kOperational && master.fault() != MasterFault::kNone;
    const MasterPhase result = master.cycle(now, command_for(static_cast<std::uint8_t>(data[0] >> 3), control, cycles++));
    CONCERTO_CHECK(transport.pending.empty());  // one drain took the whole batch

    const MasterCounters& after = master.counters();
    CONCERTO_CHECK(after.error_frames - before.error_frames == expected.error_frames);
    CONCERTO_CHECK(after.malformed_frames - before.malformed_frames == expected.malformed);
    CONCERTO_CHECK(after.unknown_frames - before.unknown_frames == expected.unknown);
    for (std::size_t i = 0; i < kDrives; ++i) {
      CONCERTO_CHECK(master.drive(i).pdos_received - pdos[i] == expected.pdos[i]);
      CONCERTO_CHECK(master.drive(i).emergencies - emergencies[i] == expected.emergencies[i]);
    }
    CONCERTO_CHECK(result == master.phase() && result != MasterPhase::kUnconfigured && result != MasterPhase::kIdle);
    if (result == MasterPhase::kOperational) {
      const JointState<kDrives>& s = master.joint_state();
      for (std::size_t i = 0; i < kDrives; ++i) CONCERTO_CHECK(std::isfinite(s.position[i]));
      if (s.valid) CONCERTO_CHECK(master.bus_state() != BusState::kBusOff);
    }
    n = 0;
  };

  for (std::size_t at = 1; at + kRecord <= size; at += kRecord) {
    const std::uint8_t* r = data + at;
    control = r[0];
    CanFrame f;
    f.id = static_cast<std::uint32_t>(r[1]) | (static_cast<std::uint32_t>(r[2]) << 8) |
           (static_cast<std::uint32_t>(r[3]) << 16) | (static_cast<std::uint32_t>(r[4]) << 24);
    f.len = static_cast<std::uint8_t>(r[5] & 0x0F);
    for (std::size_t i = 0; i < kMaxDataLength; ++i) f.data[i] = r[6 + i];
    f.stamp_ns = now;

    check_error_frame(f);
    check_emergency(f);
    check_sdo_response(f, control);
    check_heartbeat(f);
    const DriveConfig& d = config.drives[at / kRecord % kDrives];
    check_pdo(f, d.tpdo);
    check_pdo(f, d.rpdo);

    batch[n++] = f;
    if ((control & 1) != 0 || n == batch.size()) run_cycle();
  }
  if (n > 0) run_cycle();
  return 0;
}
