// Per-cycle cost of the CANopen master for a 7-joint arm on 3 buses (3 + 2 + 2 drives, 1 kHz,
// issue 7): one cycle of all three masters, each draining its bus, decoding the TPDOs and
// heartbeats, supervising the links, stepping the CiA 402 state machines, encoding SYNC and
// the RPDOs, and sending. The masters are brought up against simulated drives on in-process
// buses, then the timed loop replays what enabled drives send (one TPDO each per cycle, a
// heartbeat each every 10 cycles) through a transport that is a copy, so the figure is the
// master's own work. A second benchmark keeps the simulated drives and the in-process buses
// in the loop, for the whole simulated cell; a third is one drive on one bus, for scaling.
#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <numbers>
#include <span>

#include <benchmark/benchmark.h>

#include "socketcan/canopen_master.hpp"
#include "socketcan/sim/in_process_bus.hpp"
#include "socketcan/sim/simulated_drive.hpp"

namespace {

using namespace concerto;
using namespace concerto::socketcan;

constexpr std::int64_t kMs = 1'000'000;
constexpr double kCountsPerRadian = 1048576.0 / (2 * std::numbers::pi);  // 2^20 counts per turn

// The bring-up runs over the in-process bus; `replay` switches the transport to handing
// out `frames` (refilled by the benchmark each cycle) and swallowing what the master sends.
class BenchTransport final : public FrameTransport {
 public:
  FrameTransport* bus = nullptr;
  bool replay = false;
  std::span<const CanFrame> frames{};
  std::size_t sent_total = 0;

  TransportStatus send(std::span<const CanFrame> out, std::size_t& sent) noexcept override {
    if (!replay) return bus->send(out, sent);
    sent = out.size();
    sent_total += sent;
    return TransportStatus::kOk;
  }
  TransportStatus receive(std::span<CanFrame> in, std::size_t& received) noexcept override {
    if (!replay) return bus->receive(in, received);
    received = frames.size() < in.size() ? frames.size() : in.size();
    for (std::size_t k = 0; k < received; ++k) in[k] = frames[k];
    frames = {};
    return TransportStatus::kOk;
  }
  const TransportCounters& counters() const noexcept override { return counters_; }

 private:
  TransportCounters counters_{};
};

// One bus: a master and kDrives simulated drives (node ids first_node...), brought up to
// operation enabled in cyclic synchronous position.
template <std::size_t kDrives>
struct BusRig {
  InProcessBus<kDrives + 1, 64> bus;
  BenchTransport transport;
  CanopenMaster<kDrives> master{transport};
  std::array<std::unique_ptr<SimulatedDrive>, kDrives> drives;
  MasterConfig<kDrives> config;
  // The replayed drains of 10 cycles (the heartbeat period), prepared before the timed loop:
  // a TPDO per drive each cycle, and in the first of the 10 a heartbeat per drive too.
  static constexpr std::size_t kSlots = 10;
  std::array<std::array<CanFrame, 2 * kDrives>, kSlots> replay{};
  std::array<std::size_t, kSlots> replay_count{};

  bool setup(std::uint8_t first_node, std::int64_t now) {
    transport.bus = &bus.port(0);
    for (std::size_t i = 0; i < kDrives; ++i) {
      DriveConfig& d = config.drives[i];
      d.node_id = static_cast<std::uint8_t>(first_node + i);
      d.counts_per_radian = kCountsPerRadian;
      d.torque_units_per_newton_metre = 1000.0 / 50.0;
      d.rpdo = default_rpdo(OperationMode::kCyclicPosition);
      d.tpdo = default_tpdo(OperationMode::kCyclicPosition);
      SimulatedDriveConfig s;
      s.node_id = d.node_id;
      s.initial_position = static_cast<std::int32_t>(10'000 * (i + 1));
      drives[i] = std::make_unique<SimulatedDrive>(bus.port(i + 1), s);
      drives[i]->power_on(now);
    }
    return master.configure(config).ok() && master.start(now);
  }
  void start_replay() {
    for (std::size_t slot = 0; slot < kSlots; ++slot) {
      std::size_t n = 0;
      for (std::size_t i = 0; i < kDrives; ++i) {
        DriveObjects o = drives[i]->objects();  // operation enabled, where the drive stands
        o.position_actual += static_cast<std::int32_t>(3 * slot);
        CanFrame& f = replay[slot][n++];
        f.id = tpdo_id(1, config.drives[i].node_id);
        encode_pdo(config.drives[i].tpdo, o, f);
      }
      if (slot == 0)
        for (std::size_t i = 0; i < kDrives; ++i)
          replay[slot][n++] = heartbeat_frame(config.drives[i].node_id, NmtState::kOperational);
      replay_count[slot] = n;
    }
    transport.replay = true;
  }

  void step(std::int64_t now, const JointCommand<static_cast<int>(kDrives)>& command) {
    bus.set_time(now);
    master.cycle(now, command);
    for (auto& d : drives) d->step(now);
  }

  // What enabled drives send this cycle: a pointer into the prepared drains.
  std::span<const CanFrame> drain(std::int64_t cycle) const {
    const std::size_t slot = static_cast<std::size_t>(cycle) % kSlots;
    return std::span<const CanFrame>(replay[slot].data(), replay_count[slot]);
  }
};

template <std::size_t kDrives>
bool healthy(const BusRig<kDrives>& r) {
  return r.master.phase() == MasterPhase::kOperational && r.master.fault() == MasterFault::kNone &&
         r.master.all_enabled() && r.master.counters().malformed_frames == 0 && r.master.joint_state().valid;
}

// The arm's seven set points, a slow ramp, split over the buses as joints 0-2, 3-4, 5-6.
template <int kDof>
void fill(JointCommand<kDof>& c, int first_joint, std::int64_t cycle) {
  c.mode = CommandMode::kPosition;
  for (int j = 0; j < kDof; ++j)
    c.position[static_cast<std::size_t>(j)] =
        (10'000.0 * (j + 1)) / kCountsPerRadian + 1e-6 * static_cast<double>(cycle) * (first_joint + j + 1);
}

// Brings a rig, or the arm's three, up together: boot, configure, start, enable.
template <class Step, class All>
bool bring_up(std::int64_t& now, Step step, All all) {
  for (int k = 0; k < 300 && !all([](auto& r) { return r.master.phase() == MasterPhase::kOperational; }); ++k) step(now += kMs);
  for (int k = 0; k < 3; ++k) step(now += kMs);  // the first TPDOs
  if (!all([&](auto& r) { return r.master.enable(now); })) return false;
  for (int k = 0; k < 50 && !all([](auto& r) { return r.master.all_enabled(); }); ++k) step(now += kMs);
  return all([](auto& r) { return r.master.all_enabled() && r.master.fault() == MasterFault::kNone; });
}

struct Arm {
  BusRig<3> can0;
  BusRig<2> can1;
  BusRig<2> can2;
  std::int64_t now = 0;
  bool ok = false;
  Arm() {
    // Node ids 1..3 on can0, 1..2 on can1 and can2: each bus is its own CANopen network.
    ok = can0.setup(1, now) && can1.setup(1, now) && can2.setup(1, now);
    const JointCommand<3> h3{};
    const JointCommand<2> h2{};
    ok = ok && bring_up(
                   now,
                   [&](std::int64_t t) {
                     can0.step(t, h3);
                     can1.step(t, h2);
                     can2.step(t, h2);
                   },
                   [&](auto&& p) { return p(can0) && p(can1) && p(can2); });
  }
};

void CanopenMaster7Drives3Buses(benchmark::State& state) {
  auto arm = std::make_unique<Arm>();
  if (!arm->ok) {
    state.SkipWithError("bring-up against the simulated drives failed");
    return;
  }
  arm->can0.start_replay();
  arm->can1.start_replay();
  arm->can2.start_replay();
  JointCommand<3> c0;
  JointCommand<2> c1, c2;
  std::int64_t cycle = 0;
  for (auto _ : state) {
    ++cycle;
    arm->now += kMs;
    fill(c0, 0, cycle);
    fill(c1, 3, cycle);
    fill(c2, 5, cycle);
    arm->can0.transport.frames = arm->can0.drain(cycle);
    arm->can1.transport.frames = arm->can1.drain(cycle);
    arm->can2.transport.frames = arm->can2.drain(cycle);
    benchmark::DoNotOptimize(arm->can0.master.cycle(arm->now, c0));
    benchmark::DoNotOptimize(arm->can1.master.cycle(arm->now, c1));
    benchmark::DoNotOptimize(arm->can2.master.cycle(arm->now, c2));
    benchmark::ClobberMemory();
  }
  if (!healthy(arm->can0) || !healthy(arm->can1) || !healthy(arm->can2))
    state.SkipWithError("a master left operation enabled during the run");
  // 3 SYNC + 7 RPDO per cycle went out.
  const std::size_t sent = arm->can0.transport.sent_total + arm->can1.transport.sent_total + arm->can2.transport.sent_total;
  if (sent != static_cast<std::size_t>(cycle) * 10) state.SkipWithError("not one SYNC per bus and one RPDO per drive");
  state.SetItemsProcessed(state.iterations() * 7);  // drives per second
  state.counters["drives"] = 7;
}
BENCHMARK(CanopenMaster7Drives3Buses);

// The same cell with the simulated drives and the in-process buses in the timed loop.
void CanopenCell7Drives3BusesWithSimulatedDrives(benchmark::State& state) {
  auto arm = std::make_unique<Arm>();
  if (!arm->ok) {
    state.SkipWithError("bring-up against the simulated drives failed");
    return;
  }
  JointCommand<3> c0;
  JointCommand<2> c1, c2;
  std::int64_t cycle = 0;
  for (auto _ : state) {
    ++cycle;
    arm->now += kMs;
    fill(c0, 0, cycle);
    fill(c1, 3, cycle);
    fill(c2, 5, cycle);
    arm->can0.step(arm->now, c0);
    arm->can1.step(arm->now, c1);
    arm->can2.step(arm->now, c2);
    benchmark::ClobberMemory();
  }
  if (!healthy(arm->can0) || !healthy(arm->can1) || !healthy(arm->can2))
    state.SkipWithError("a master left operation enabled during the run");
  state.SetItemsProcessed(state.iterations() * 7);
}
BENCHMARK(CanopenCell7Drives3BusesWithSimulatedDrives);

void CanopenMaster1Drive(benchmark::State& state) {
  auto rig = std::make_unique<BusRig<1>>();
  std::int64_t now = 0;
  const JointCommand<1> hold{};
  if (!rig->setup(1, now) ||
      !bring_up(now, [&](std::int64_t t) { rig->step(t, hold); }, [&](auto&& p) { return p(*rig); })) {
    state.SkipWithError("bring-up against the simulated drive failed");
    return;
  }
  rig->start_replay();
  JointCommand<1> c;
  std::int64_t cycle = 0;
  for (auto _ : state) {
    ++cycle;
    now += kMs;
    fill(c, 0, cycle);
    rig->transport.frames = rig->drain(cycle);
    benchmark::DoNotOptimize(rig->master.cycle(now, c));
    benchmark::ClobberMemory();
  }
  if (!healthy(*rig)) state.SkipWithError("the master left operation enabled during the run");
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(CanopenMaster1Drive);

}  // namespace

BENCHMARK_MAIN();
