// Real-time set-up of the calling thread on Linux: memory locked, SCHED_FIFO at a given
// priority, pinned to a CPU; each step reports whether it was permitted, so a host without
// the privileges still runs (with a warning) rather than fails.
#pragma once

#include <string>

namespace concerto::board {

struct RealtimeRequest {
  bool lock_memory = true;  // mlockall(MCL_CURRENT | MCL_FUTURE): no page faults in the cycle
  int priority = 80;        // SCHED_FIFO priority (1..99); 0 leaves the scheduler alone
  int cpu = -1;             // pin to this CPU; -1 leaves the affinity alone
};

struct RealtimeResult {
  bool memory_locked = false;
  bool fifo = false;
  bool pinned = false;
  std::string warnings;  // one line per step that was refused, with the reason  // not RT
};

// Configuration time (not RT): call from the thread that will run the cycle.
RealtimeResult configure_realtime(const RealtimeRequest& request);

}  // namespace concerto::board
