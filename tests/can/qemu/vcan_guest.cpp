// The guest side of the real-kernel CAN test (issue 7), a static binary run by the QEMU
// guest's /init on vcan0 of a real Linux CAN stack:
//   vcan_guest canopen   the CANopen master and one simulated CiA 402 drive, each on its own
//                        CAN_RAW socket (SocketCanTransport), through boot, SDO configuration,
//                        enable, a cyclic-position ramp and hold, an EMCY, and disable;
//   vcan_guest linkdown  ENETDOWN on send and receive while vcan0 is down, and the same
//                        sockets working again once it is up (CANOPEN.md);
//   vcan_guest overflow  a socket left undrained under a burst: the kernel's SO_RXQ_OVFL
//                        count accounts for every frame it dropped.
// Each mode checks its own outcome and exits non-zero with a "FAIL:" line on the first
// violation; "guest: key value" lines report the counts the host compares with the candump
// trace it gets from the same run. Not RT: a test driver (it prints).
#include <net/if.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <span>

#include <linux/can.h>

#include "socketcan/canopen_master.hpp"
#include "socketcan/sim/simulated_drive.hpp"
#include "socketcan/socketcan_transport.hpp"
#include "vcan_plan.hpp"

namespace {

using namespace concerto;
using namespace concerto::socketcan;
namespace plan = concerto::socketcan::vcan_plan;

int g_failures = 0;

// Records a failed check; the first one's line is what the host test shows.
bool check(bool ok, const char* what) {
  if (!ok) {
    std::printf("FAIL: %s\n", what);
    ++g_failures;
  }
  return ok;
}

void report(const char* key, unsigned long long value) { std::printf("guest: %s %llu\n", key, value); }

void report_counters(const char* who, const TransportCounters& c) {
  std::printf("guest: %s_frames_sent %llu\n", who, static_cast<unsigned long long>(c.frames_sent));
  std::printf("guest: %s_frames_received %llu\n", who, static_cast<unsigned long long>(c.frames_received));
  std::printf("guest: %s_tx_dropped %llu\n", who, static_cast<unsigned long long>(c.tx_dropped));
  std::printf("guest: %s_rx_overflow %llu\n", who, static_cast<unsigned long long>(c.rx_overflow));
  std::printf("guest: %s_rx_malformed %llu\n", who, static_cast<unsigned long long>(c.rx_malformed));
  std::printf("guest: %s_network_down %llu\n", who, static_cast<unsigned long long>(c.network_down));
}

MasterConfig<1> master_config() {
  MasterConfig<1> c;
  c.bus.cycle_us = 1000;
  // Generous start-up bounds in virtual time: nothing here may depend on TCG speed anyway.
  c.bus.boot_timeout_ns = 200 * plan::kCycleNs;
  c.bus.sdo_timeout_ns = 50 * plan::kCycleNs;
  c.bus.enable_timeout_ns = 50 * plan::kCycleNs;
  DriveConfig& d = c.drives[0];
  d.node_id = plan::kNode;
  d.mode = OperationMode::kCyclicPosition;
  d.counts_per_radian = plan::kCountsPerRadian;
  d.torque_units_per_newton_metre = 1000.0 / 50.0;  // per mille of a 50 N m rated torque
  d.rpdo = default_rpdo(OperationMode::kCyclicPosition);
  d.tpdo = default_tpdo(OperationMode::kCyclicPosition);
  d.heartbeat_period_ms = 10;
  d.heartbeat_timeout_ms = 35;
  return c;
}

int run_canopen() {
  // The master's socket passes only node 5's frames (its kernel filter), asks for error
  // frames and kernel timestamps; the drive's socket takes everything (NMT and SYNC carry
  // node bits 0). CAN_RAW does not loop a socket's own frames back to it, so each side sees
  // exactly the other's traffic, as two nodes on a bus.
  const std::array<std::uint8_t, 1> nodes = {plan::kNode};
  SocketCanTransport master_port;
  SocketCanConfig mc;
  mc.interface = plan::kInterface;
  mc.node_ids = nodes;
  mc.error_frames = true;
  mc.kernel_timestamps = true;
  if (const TransportStatus s = master_port.open(mc); s != TransportStatus::kOk) {
    std::printf("FAIL: master socket on %s: %s (errno %d)\n", plan::kInterface, to_string(s), master_port.last_errno());
    return 1;
  }
  SocketCanTransport drive_port;
  SocketCanConfig dc;
  dc.interface = plan::kInterface;
  dc.error_frames = false;
  if (const TransportStatus s = drive_port.open(dc); s != TransportStatus::kOk) {
    std::printf("FAIL: drive socket on %s: %s (errno %d)\n", plan::kInterface, to_string(s), drive_port.last_errno());
    return 1;
  }

  // A third node that sends frames the master's filter must drop; it listens to node 127
  // only, which nobody is, so its own queue stays empty.
  const std::array<std::uint8_t, 1> nobody = {127};
  SocketCanTransport stranger_port;
  SocketCanConfig xc;
  xc.interface = plan::kInterface;
  xc.node_ids = nobody;
  xc.error_frames = false;
  if (const TransportStatus s = stranger_port.open(xc); s != TransportStatus::kOk) {
    std::printf("FAIL: third socket on %s: %s (errno %d)\n", plan::kInterface, to_string(s), stranger_port.last_errno());
    return 1;
  }
  std::array<CanFrame, 3> strangers{};
  strangers[0].id = plan::kStrangerOtherNode;
  strangers[0].len = 8;
  strangers[1].id = plan::kStrangerExtended;
  strangers[1].len = 8;
  strangers[2].id = plan::kStrangerRemote;
  strangers[2].len = 0;
  for (std::size_t k = 0; k < 2; ++k) strangers[k].data = {0x27, 0x02, 0xDE, 0xAD, 0xBE, 0xEF, 0x00, 0x00};

  CanopenMaster<1> master(master_port);
  SimulatedDriveConfig sc;
  sc.node_id = plan::kNode;
  sc.initial_position = plan::kInitialCounts;
  SimulatedDrive drive(drive_port, sc);

  const ConfigReport report_config = master.configure(master_config());
  if (!check(report_config.ok(), "configuration accepted")) return 1;

  std::int64_t now = 0;
  JointCommand<1> command;
  command.mode = CommandMode::kPosition;
  command.position[0] = plan::kInitialCounts / plan::kCountsPerRadian;
  int cycles = 0;
  // One cycle as the real-time runner would do it: the master drains and sends, then the
  // drive (another node) reacts. The kernel delivers a CAN_RAW frame to the other sockets
  // of vcan0 before send returns, so the drive sees this cycle's SYNC and RPDO at once.
  auto tick = [&] {
    now += plan::kCycleNs;
    ++cycles;
    command.stamp_ns = now;
    master.cycle(now, command);
    drive.step(now);
  };
  auto run_until = [&](auto done, int max_cycles) {
    for (int k = 0; k < max_cycles && !done(); ++k) tick();
    return done();
  };

  drive.power_on(now);
  if (!check(master.start(now), "master started")) return 1;
  if (!run_until([&] { return master.phase() == MasterPhase::kOperational || master.phase() == MasterPhase::kStopped; },
                 500) ||
      master.phase() != MasterPhase::kOperational) {
    std::printf("FAIL: not operational: phase %d fault %s\n", static_cast<int>(master.phase()), to_string(master.fault()));
    return 1;
  }
  report("operational_at_cycle", static_cast<unsigned long long>(cycles));
  for (int k = 0; k < 3; ++k) tick();  // the first TPDOs: the master learns where the joint is
  if (!check(master.enable(now), "enable accepted")) return 1;
  if (!check(run_until([&] { return master.all_enabled(); }, 50), "drive enabled within 50 cycles")) return 1;
  check(std::fabs(master.joint_state().position[0] - plan::kInitialCounts / plan::kCountsPerRadian) < 1e-9,
        "the joint starts at the simulated drive's initial position");

  // Cyclic synchronous position: the ramp, then the hold with the EMCY in its middle.
  for (int k = 1; k <= plan::kRampCycles; ++k) {
    command.position[0] = (plan::kInitialCounts + k * plan::kRampCountsPerCycle) / plan::kCountsPerRadian;
    tick();
  }
  for (int k = 0; k < plan::kHoldCycles; ++k) {
    if (k == plan::kEmcyAtHoldCycle) drive.send_emergency(plan::kEmcyCode, plan::kEmcyRegister);
    if (k == plan::kStrangersAtHoldCycle) {
      std::size_t sent = 0;
      check(stranger_port.send(strangers, sent) == TransportStatus::kOk && sent == strangers.size(),
            "the third socket sent its frames");
    }
    tick();
  }
  const double final_rad = plan::kFinalCounts / plan::kCountsPerRadian;
  // After 100 ms of hold behind a 4 ms lag the joint is at the count: 1e-4 rad is ~17 counts.
  check(std::fabs(master.joint_state().position[0] - final_rad) < 1e-4, "joint position reached the ramp's end");
  check(std::lround(drive.position()) == plan::kFinalCounts, "the simulated drive is at the ramp's end count");
  check(master.joint_state().valid, "joint state valid while operational");

  master.disable(now);
  if (!check(run_until([&] { return master.all_in(DriveStatus::kDisabled); }, 50), "drive disabled within 50 cycles"))
    return 1;
  for (int k = 0; k < 3; ++k) tick();  // the switch-on-disabled TPDO and the last heartbeat go on the wire
  check(drive.state() == Cia402State::kSwitchOnDisabled, "drive ends in switch on disabled");
  check(master.fault() == MasterFault::kNone, "no master fault");
  check(master.phase() == MasterPhase::kOperational, "master stays operational");

  const DriveDiagnostics& d = master.drive(0);
  check(d.emergencies == 1, "exactly one EMCY received");
  check(d.last_emergency.error_code == plan::kEmcyCode && d.last_emergency.error_register == plan::kEmcyRegister,
        "EMCY code and register decoded");
  // SO_TIMESTAMPNS on a real kernel: the EMCY's stamp is CLOCK_REALTIME of its reception,
  // so it lies within the last minute of this run's wall clock.
  timespec wall{};
  ::clock_gettime(CLOCK_REALTIME, &wall);
  const std::int64_t wall_ns = static_cast<std::int64_t>(wall.tv_sec) * 1'000'000'000 + wall.tv_nsec;
  check(d.last_emergency.stamp_ns > 0 && d.last_emergency.stamp_ns <= wall_ns &&
            wall_ns - d.last_emergency.stamp_ns < 60'000'000'000LL,
        "EMCY carries a kernel receive timestamp from this run");

  const MasterCounters& mcount = master.counters();
  check(mcount.syncs_sent == drive.syncs(), "the drive saw every SYNC the master sent");
  check(mcount.malformed_frames == 0 && mcount.unknown_frames == 0 && mcount.error_frames == 0,
        "no malformed, unknown or error frames at the master");
  check(mcount.send_failures == 0, "no failed send");
  check(mcount.superseded_pdos == 0, "one TPDO per cycle: none superseded");
  // The drive answered the last SYNC after the master's last drain: that TPDO (and nothing
  // else but perhaps a heartbeat) still waits in the master's socket.
  std::array<CanFrame, 16> rest{};
  std::size_t left = 0;
  check(master_port.receive(rest, left) == TransportStatus::kOk, "final drain");
  std::size_t left_tpdos = 0;
  for (std::size_t k = 0; k < left; ++k) left_tpdos += rest[k].id == tpdo_id(1, plan::kNode) ? 1 : 0;
  check(left_tpdos == 1, "the last SYNC's TPDO waits in the master's socket");
  check(d.pdos_received + left_tpdos == drive.syncs(), "one TPDO per SYNC reached the master");
  check(drive.malformed_pdos() == 0, "no malformed RPDO at the drive");
  for (const TransportCounters* c : {&master_port.counters(), &drive_port.counters()})
    check(c->tx_dropped == 0 && c->rx_overflow == 0 && c->rx_malformed == 0 && c->network_down == 0,
          "no frame dropped, lost or malformed on either socket");
  // The kernel filter: the master got exactly the drive's frames, none of the third
  // socket's (the master counts nothing unknown); the unfiltered drive socket got both.
  check(master_port.counters().frames_received == drive_port.counters().frames_sent,
        "the master received every frame the drive sent and nothing else (kernel filter)");
  check(drive_port.counters().frames_received == master_port.counters().frames_sent + strangers.size(),
        "the drive received every frame the master and the third socket sent");
  check(stranger_port.counters().frames_received == 0, "the third socket's filter passed nothing");

  report("cycles", static_cast<unsigned long long>(cycles));
  report("master_syncs", mcount.syncs_sent);
  report("drive_syncs", drive.syncs());
  report("master_pdos_received", d.pdos_received);
  report("drive_sdo_requests", drive.sdo_requests());
  report_counters("master", master_port.counters());
  report_counters("drive", drive_port.counters());
  report_counters("stranger", stranger_port.counters());
  std::printf("guest: canopen %s\n", g_failures == 0 ? "ok" : "failed");
  return g_failures == 0 ? 0 : 1;
}

// vcan0 up or down through SIOCSIFFLAGS, as `ip link set` does (the guest runs as root).
bool set_link(bool up) {
  const int fd = ::socket(PF_CAN, SOCK_RAW | SOCK_CLOEXEC, CAN_RAW);
  if (fd < 0) return false;
  ifreq request{};
  std::strncpy(request.ifr_name, plan::kInterface, IFNAMSIZ - 1);
  bool ok = ::ioctl(fd, SIOCGIFFLAGS, &request) == 0;
  if (ok) {
    if (up) request.ifr_flags = static_cast<short>(request.ifr_flags | IFF_UP);
    else request.ifr_flags = static_cast<short>(request.ifr_flags & ~IFF_UP);
    ok = ::ioctl(fd, SIOCSIFFLAGS, &request) == 0;
  }
  ::close(fd);
  return ok;
}

int run_linkdown() {
  SocketCanTransport a, b;
  SocketCanConfig c;
  c.interface = plan::kInterface;
  c.error_frames = false;
  if (!check(a.open(c) == TransportStatus::kOk && b.open(c) == TransportStatus::kOk, "two sockets on vcan0")) return 1;
  CanFrame probe;
  probe.id = plan::kLinkProbeId;
  probe.len = 2;
  probe.data[0] = 0xAB;
  probe.data[1] = 0xCD;
  const std::array<CanFrame, 1> out = {probe};
  std::array<CanFrame, 4> in{};
  std::size_t sent = 0, received = 0;

  if (!check(set_link(false), "vcan0 set down")) return 1;
  const TransportStatus down_send = a.send(out, sent);
  std::printf("guest: send_while_down %s\n", to_string(down_send));
  check(down_send == TransportStatus::kNetworkDown, "send on a down link is kNetworkDown (ENETDOWN), not a block");
  check(sent == 0 && a.counters().tx_dropped == 1 && a.counters().network_down == 1,
        "the frame was dropped and counted");
  // The kernel reports the link going down to every socket bound to it (sk_err ENETDOWN)
  // once: the first drain says so, the next one is an empty drain.
  const TransportStatus down_receive = b.receive(in, received);
  std::printf("guest: receive_while_down %s\n", to_string(down_receive));
  check(down_receive == TransportStatus::kNetworkDown && received == 0, "receive reports ENETDOWN once");
  check(b.counters().network_down == 1, "receive counted the down link");
  check(b.receive(in, received) == TransportStatus::kOk && received == 0, "then drains empty without blocking");

  if (!check(set_link(true), "vcan0 set up again")) return 1;
  check(a.send(out, sent) == TransportStatus::kOk && sent == 1, "the same socket sends again once the link is up");
  check(b.receive(in, received) == TransportStatus::kOk && received == 1, "and the other socket receives it");
  check(received == 1 && in[0].id == plan::kLinkProbeId && in[0].len == 2 && in[0].data[0] == 0xAB &&
            in[0].data[1] == 0xCD,
        "the frame arrives intact");
  report_counters("linkdown_a", a.counters());
  report_counters("linkdown_b", b.counters());
  std::printf("guest: linkdown %s\n", g_failures == 0 ? "ok" : "failed");
  return g_failures == 0 ? 0 : 1;
}

// The kernel's receive-overflow count (SO_RXQ_OVFL, CANOPEN.md) on a socket that is not
// drained while another sends kOverflowFrames (and, after the drain, one more): whatever the
// queue could not hold is counted, exactly, in rx_overflow, and sending never blocks.
int run_overflow() {
  constexpr std::size_t kOverflowFrames = 2000;  // far beyond a default rmem's ~200-400 frames
  SocketCanTransport a, b;
  SocketCanConfig c;
  c.interface = plan::kInterface;
  c.error_frames = false;
  if (!check(a.open(c) == TransportStatus::kOk && b.open(c) == TransportStatus::kOk, "two sockets on vcan0")) return 1;
  std::array<CanFrame, 100> out{};
  for (std::size_t k = 0; k < out.size(); ++k) {
    out[k].id = plan::kLinkProbeId;
    out[k].len = 8;
  }
  std::size_t total = 0;
  for (std::size_t round = 0; round < kOverflowFrames / out.size(); ++round) {
    for (std::size_t k = 0; k < out.size(); ++k) out[k].data[0] = static_cast<std::uint8_t>(round);
    std::size_t sent = 0;
    const TransportStatus s = a.send(out, sent);
    if (!check(s == TransportStatus::kOk && sent == out.size(), "a burst of 100 frames goes out at once")) {
      std::printf("guest: overflow_send_status %s\n", to_string(s));
      return 1;
    }
    total += sent;
  }
  std::array<CanFrame, 64> in{};
  std::size_t received = 0, drained = 0;
  do {
    check(b.receive(in, received) == TransportStatus::kOk, "drain");
    drained += received;
  } while (received == in.size());
  // The kernel hands its drop count out with the next frame it queues (SO_RXQ_OVFL is the
  // socket's running total at that frame's enqueue): the frames already queued when the
  // queue filled carry none. One more frame brings the count in.
  check(b.counters().rx_overflow == 0, "no overflow reported before a frame queued after the drops");
  std::size_t sent = 0;
  check(a.send(std::span<const CanFrame>(out.data(), 1), sent) == TransportStatus::kOk && sent == 1, "one more frame");
  total += sent;
  check(b.receive(in, received) == TransportStatus::kOk && received == 1, "it is received");
  drained += received;
  const TransportCounters& r = b.counters();
  report("overflow_sent", total);
  report("overflow_received", drained);
  report("overflow_rx_overflow", r.rx_overflow);
  check(total == kOverflowFrames + 1, "every frame was sent");
  check(drained > 1 && drained < kOverflowFrames, "the receive queue overflowed and kept some");
  check(drained + r.rx_overflow == total, "received + counted overflow = sent, exactly");
  std::printf("guest: overflow %s\n", g_failures == 0 ? "ok" : "failed");
  return g_failures == 0 ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  std::setvbuf(stdout, nullptr, _IOLBF, 0);  // lines reach the serial console in order
  if (argc == 2 && std::strcmp(argv[1], "canopen") == 0) return run_canopen();
  if (argc == 2 && std::strcmp(argv[1], "linkdown") == 0) return run_linkdown();
  if (argc == 2 && std::strcmp(argv[1], "overflow") == 0) return run_overflow();
  std::fprintf(stderr, "usage: %s canopen|linkdown|overflow\n", argv[0]);
  return 2;
}
