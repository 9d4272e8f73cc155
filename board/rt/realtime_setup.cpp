// Linux real-time set-up (not RT: runs once before the loop).
#include "rt/realtime_setup.hpp"

#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>

#include <cerrno>
#include <cstring>

namespace concerto::board {

RealtimeResult configure_realtime(const RealtimeRequest& request) {
  RealtimeResult r;
  auto warn = [&](const char* what, int error) {
    r.warnings += std::string("warning: ") + what + " not permitted (" + std::strerror(error) +
                  "); running without it, latencies will include what it would have prevented\n";
  };
  if (request.lock_memory) {
    if (mlockall(MCL_CURRENT | MCL_FUTURE) == 0)
      r.memory_locked = true;
    else
      warn("mlockall", errno);
  }
  if (request.priority > 0) {
    sched_param p{};
    p.sched_priority = request.priority;
    const int error = pthread_setschedparam(pthread_self(), SCHED_FIFO, &p);
    if (error == 0)
      r.fifo = true;
    else
      warn("SCHED_FIFO", error);
  }
  if (request.cpu >= 0) {
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(static_cast<unsigned>(request.cpu), &set);
    const int error = pthread_setaffinity_np(pthread_self(), sizeof set, &set);
    if (error == 0)
      r.pinned = true;
    else
      warn("CPU affinity", error);
  }
  return r;
}

}  // namespace concerto::board
