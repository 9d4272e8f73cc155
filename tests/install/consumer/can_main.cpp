// Uses the installed SocketCAN port and its simulation: the CANopen master and one
// simulated CiA 402 drive on the in-process bus, 1 ms cycles. The master boots and
// configures the drive, enables it, and a 0.1 rad move in cyclic synchronous position ends
// with the drive's reported position at the target within the count resolution.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <numbers>

#include "socketcan/canopen_master.hpp"
#include "socketcan/sim/in_process_bus.hpp"
#include "socketcan/sim/simulated_drive.hpp"

int main() {
  using namespace concerto;
  using namespace concerto::socketcan;
  constexpr std::int64_t kMs = 1'000'000;
  constexpr double kCountsPerRadian = 1048576.0 / (2 * std::numbers::pi);  // 2^20 counts per turn

  MasterConfig<1> config;
  config.bus.boot_timeout_ns = 100 * kMs;
  config.bus.sdo_timeout_ns = 20 * kMs;
  config.bus.enable_timeout_ns = 50 * kMs;
  DriveConfig& d = config.drives[0];
  d.node_id = 10;
  d.counts_per_radian = kCountsPerRadian;
  d.torque_units_per_newton_metre = 1000.0 / 50.0;
  d.rpdo = default_rpdo(OperationMode::kCyclicPosition);
  d.tpdo = default_tpdo(OperationMode::kCyclicPosition);

  static InProcessBus<2, 64> bus;  // static: fixed queues, off the stack
  static CanopenMaster<1> master{bus.port(0)};
  SimulatedDriveConfig drive_config;
  drive_config.node_id = 10;
  drive_config.initial_position = 5000;  // counts
  static SimulatedDrive drive{bus.port(1), drive_config};
  drive.power_on(0);

  JointCommand<1> command{};
  std::int64_t now = 0;
  auto tick = [&] {
    now += kMs;
    bus.set_time(now);
    master.cycle(now, command);
    drive.step(now);
  };
  auto run_until = [&](auto done, int max_cycles) {
    for (int k = 0; k < max_cycles && !done(); ++k) tick();
    return done();
  };

  if (!master.configure(config).ok() || !master.start(now)) return 1;
  if (!run_until([&] { return master.phase() == MasterPhase::kOperational; }, 200)) {
    std::printf("not operational: %s\n", to_string(master.fault()));
    return 1;
  }
  for (int k = 0; k < 3; ++k) tick();  // the first TPDOs
  if (!master.enable(now) || !run_until([&] { return master.all_enabled(); }, 30)) return 1;

  const double start = master.joint_state().position[0];
  command.mode = CommandMode::kPosition;
  for (int k = 1; k <= 200; ++k) {  // 0.5 rad/s for 0.2 s, then hold 0.2 s
    command.position[0] = start + 0.5e-3 * (k < 200 ? k : 200);
    tick();
  }
  for (int k = 0; k < 200; ++k) tick();
  const double end = master.joint_state().position[0];
  const double target = start + 0.1;
  const bool ok = std::abs(start - 5000 / kCountsPerRadian) < 1e-9 && std::abs(end - target) < 1e-4 &&
                  master.fault() == MasterFault::kNone;
  std::printf("consumer: drive %.6f -> %.6f rad (target %.6f), fault %s\n", start, end, target,
              to_string(master.fault()));
  return ok ? 0 : 1;
}
