// The pacing of a periodic loop: absolute deadlines on CLOCK_MONOTONIC, slept to with
// clock_nanosleep(TIMER_ABSTIME), so the period does not drift with the loop's own time.
// Used by the latency tool and the hardware runners alike.
#pragma once

#include <time.h>

#include <cerrno>
#include <cstdint>

namespace concerto::board {

[[nodiscard]] inline std::int64_t monotonic_ns() noexcept {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

class PeriodicClock {
 public:
  explicit PeriodicClock(std::int64_t period_ns) noexcept : period_ns_(period_ns) {}

  // The first deadline is one period from now.
  void start() noexcept { deadline_ns_ = monotonic_ns() + period_ns_; }

  // Sleeps until the next deadline and advances it by one period. Returns how late the
  // wake-up was (ns, >= 0); a loop that finds itself past the deadline already does not
  // sleep, and a deadline more than one period in the past is counted as missed and the
  // schedule restarts from now (no burst of catch-up cycles).
  std::int64_t wait() noexcept {
    const std::int64_t now = monotonic_ns();
    if (now - deadline_ns_ > period_ns_) {
      ++missed_;
      deadline_ns_ = now;
    } else if (now < deadline_ns_) {
      timespec ts{static_cast<time_t>(deadline_ns_ / 1'000'000'000), static_cast<long>(deadline_ns_ % 1'000'000'000)};
      while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
      }
    }
    const std::int64_t late = monotonic_ns() - deadline_ns_;
    deadline_ns_ += period_ns_;
    return late > 0 ? late : 0;
  }
  [[nodiscard]] std::int64_t period_ns() const noexcept { return period_ns_; }
  [[nodiscard]] std::uint64_t missed() const noexcept { return missed_; }

 private:
  std::int64_t period_ns_;
  std::int64_t deadline_ns_ = 0;
  std::uint64_t missed_ = 0;
};

}  // namespace concerto::board
