// One 1 ms cycle of a master and its simulated drives on an in-process bus, and running
// cycles until a condition holds: shared by the CAN test rigs.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "socketcan/sim/simulated_drive.hpp"

namespace concerto::socketcan {

inline constexpr std::int64_t kCycleNs = 1'000'000;

// Advances `now_ns` by one cycle: the bus's clock, the master's cycle, then every drive.
template <class Bus, class Master, class Command>
void bus_cycle(Bus& bus, Master& master, std::vector<std::unique_ptr<SimulatedDrive>>& drives, const Command& command,
               std::int64_t& now_ns) {
  now_ns += kCycleNs;
  bus.set_time(now_ns);
  master.cycle(now_ns, command);
  for (auto& d : drives) d->step(now_ns);
}

// Runs `tick` until `done` holds, at most max_cycles times; whether it holds at the end.
template <class Tick, class Predicate>
bool run_cycles_until(Tick&& tick, Predicate&& done, int max_cycles) {
  for (int k = 0; k < max_cycles; ++k) {
    if (done()) return true;
    tick();
  }
  return done();
}

}  // namespace concerto::socketcan
