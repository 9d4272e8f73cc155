// The pacing of a periodic loop: the absolute deadlines of PeriodicSchedule on
// CLOCK_MONOTONIC, slept to with clock_nanosleep(TIMER_ABSTIME). Used by the latency tool.
#pragma once

#include <time.h>

#include <cerrno>
#include <cstdint>

#include "concerto/core/periodic_schedule.hpp"

namespace concerto::board {

[[nodiscard]] inline std::int64_t monotonic_ns() noexcept {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

class PeriodicClock {
 public:
  explicit PeriodicClock(std::int64_t period_ns) noexcept : schedule_(period_ns) {}

  // The first deadline is one period from now.
  void start() noexcept { schedule_.start(monotonic_ns()); }

  // Sleeps until the next deadline and advances it by one period. Returns how late the
  // wake-up was (ns, >= 0); a loop that finds itself past the deadline already does not
  // sleep, and a deadline more than one period in the past is counted as missed and the
  // schedule restarts from now (PeriodicSchedule).
  std::int64_t wait() noexcept {
    const std::int64_t now = monotonic_ns();
    if (schedule_.behind(now)) {
      schedule_.restart(now);
    } else if (now < schedule_.deadline_ns()) {
      const std::int64_t deadline = schedule_.deadline_ns();
      timespec ts{static_cast<time_t>(deadline / 1'000'000'000), static_cast<long>(deadline % 1'000'000'000)};
      while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
      }
    }
    const std::int64_t late = monotonic_ns() - schedule_.deadline_ns();
    schedule_.next();
    return late > 0 ? late : 0;
  }
  [[nodiscard]] std::int64_t period_ns() const noexcept { return schedule_.period_ns(); }
  [[nodiscard]] std::uint64_t missed() const noexcept { return schedule_.missed(); }

 private:
  PeriodicSchedule schedule_;
};

}  // namespace concerto::board
