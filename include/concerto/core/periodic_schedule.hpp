// The deadlines of a periodic loop on a monotonic clock (ns), whatever it waits with:
// absolute deadlines one period apart, so the period does not drift with the loop's own
// time, and a deadline more than one period in the past is a missed period that restarts
// the schedule from now (no burst of catch-up cycles). board/rt's PeriodicClock sleeps to
// it with clock_nanosleep; fri::DualArmLink's timer waits for it in ppoll beside its sockets.
#pragma once

#include <cstdint>

namespace concerto {

class PeriodicSchedule {
 public:
  explicit constexpr PeriodicSchedule(std::int64_t period_ns) noexcept : period_ns_(period_ns) {}

  // The first deadline, one period after now_ns.
  constexpr void start(std::int64_t now_ns) noexcept { deadline_ns_ = now_ns + period_ns_; }
  // A deadline of the caller's choosing (e.g. a watchdog pushed back by each message).
  constexpr void set_deadline(std::int64_t deadline_ns) noexcept { deadline_ns_ = deadline_ns; }
  constexpr void set_period(std::int64_t period_ns) noexcept { period_ns_ = period_ns; }

  [[nodiscard]] constexpr std::int64_t deadline_ns() const noexcept { return deadline_ns_; }
  [[nodiscard]] constexpr std::int64_t period_ns() const noexcept { return period_ns_; }
  [[nodiscard]] constexpr std::uint64_t missed() const noexcept { return missed_; }

  // At now_ns the deadline lies more than one period in the past.
  [[nodiscard]] constexpr bool behind(std::int64_t now_ns) const noexcept { return now_ns - deadline_ns_ > period_ns_; }
  // Counts a missed period and makes now_ns the deadline.
  constexpr void restart(std::int64_t now_ns) noexcept {
    ++missed_;
    deadline_ns_ = now_ns;
  }
  // The deadline was met (or restarted): the next one is a period later.
  constexpr void next() noexcept { deadline_ns_ += period_ns_; }

 private:
  std::int64_t period_ns_;
  std::int64_t deadline_ns_ = 0;
  std::uint64_t missed_ = 0;
};

}  // namespace concerto
