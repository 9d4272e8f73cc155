#include "fri/dual_arm_link.hpp"

#include <poll.h>
#include <time.h>

#include <cerrno>

#include "fri/reply_on_arrival.hpp"

namespace concerto::fri {
namespace {

std::int64_t monotonic_ns() noexcept {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

constexpr std::int64_t kMinPeriodNs = 100'000;        // 10 kHz: faster than any FRI controller sends
constexpr std::int64_t kMaxPeriodNs = 1'000'000'000;  // 1 Hz

}  // namespace

const char* to_string(DualArmLinkStatus status) noexcept {
  switch (status) {
    case DualArmLinkStatus::kOk: return "ok";
    case DualArmLinkStatus::kBadIiwaConfig: return "the iiwa session's configuration is invalid";
    case DualArmLinkStatus::kBadLwrConfig: return "the LWR4 session's configuration is invalid";
    case DualArmLinkStatus::kBadPeriod: return "the timer period is not within 100 us .. 1 s";
    case DualArmLinkStatus::kIiwaLossBelowPeriod:
      return "iiwa.lost_after_ns is shorter than timer_period_ns (every gap between two messages would be a loss)";
    case DualArmLinkStatus::kLwrLossBelowPeriod:
      return "lwr.lost_after_ns is shorter than timer_period_ns (every gap between two messages would be a loss)";
    case DualArmLinkStatus::kBadFallback:
      return "fallback_after_ns is negative, or positive and shorter than timer_period_ns (0: iiwa.lost_after_ns)";
    case DualArmLinkStatus::kIiwaSocket: return "the iiwa's UDP endpoint did not open";
    case DualArmLinkStatus::kLwrSocket: return "the LWR4's UDP endpoint did not open";
    case DualArmLinkStatus::kSocketError: return "a socket failed while waiting for the cycle";
  }
  return "?";
}

DualArmLink::DualArmLink(const DualArmLinkConfig& config) noexcept
    : config_(config), iiwa_(config.iiwa), lwr_(config.lwr), timer_(config.timer_period_ns) {}

DualArmLinkStatus DualArmLink::open() noexcept {
  if (validate(config_.iiwa) != iiwa::ConfigStatus::kOk) return DualArmLinkStatus::kBadIiwaConfig;
  if (validate(config_.lwr) != lwr4::ConfigStatus::kOk) return DualArmLinkStatus::kBadLwrConfig;
  if (config_.timer_period_ns < kMinPeriodNs || config_.timer_period_ns > kMaxPeriodNs) {
    return DualArmLinkStatus::kBadPeriod;
  }
  if (config_.iiwa.lost_after_ns < config_.timer_period_ns) return DualArmLinkStatus::kIiwaLossBelowPeriod;
  if (config_.lwr.lost_after_ns < config_.timer_period_ns) return DualArmLinkStatus::kLwrLossBelowPeriod;
  const std::int64_t fallback = config_.fallback_after_ns;
  if (fallback < 0 || (fallback > 0 && fallback < config_.timer_period_ns)) return DualArmLinkStatus::kBadFallback;
  if (iiwa_udp_.open(config_.iiwa_udp) != UdpStatus::kOk) return DualArmLinkStatus::kIiwaSocket;
  if (lwr_udp_.open(config_.lwr_udp) != UdpStatus::kOk) return DualArmLinkStatus::kLwrSocket;
  const std::int64_t now = monotonic_ns();
  last_cycle_ns_ = now;
  const bool timer = config_.clock == CycleClock::kLocalTimer;
  timer_.set_deadline(now + (timer ? config_.timer_period_ns : fallback_after_ns()));
  return DualArmLinkStatus::kOk;
}

std::int64_t DualArmLink::fallback_after_ns() const noexcept {
  return config_.fallback_after_ns > 0 ? config_.fallback_after_ns : config_.iiwa.lost_after_ns;
}

const char* DualArmLink::config_reason(DualArmLinkStatus status) const noexcept {
  if (status == DualArmLinkStatus::kBadIiwaConfig) return iiwa::to_string(validate(config_.iiwa));
  if (status == DualArmLinkStatus::kBadLwrConfig) return lwr4::to_string(validate(config_.lwr));
  return to_string(status);
}

const char* to_string(PeriodCheck check) noexcept {
  switch (check) {
    case PeriodCheck::kAgrees: return "both robot controllers run at the configured period";
    case PeriodCheck::kNotYetKnown: return "a robot controller has not told its period yet";
    case PeriodCheck::kIiwaDisagrees: return "the iiwa's sendPeriod x receiveMultiplier is not the configured period";
    case PeriodCheck::kLwrDisagrees: return "the LWR4's desiredMsrSampleTime or desiredCmdSampleTime is not the configured period";
  }
  return "?";
}

PeriodCheck DualArmLink::check_period(std::int64_t configured_ns) const noexcept {
  if (iiwa_.has_send_period() && iiwa_.reply_period_ns() != configured_ns) return PeriodCheck::kIiwaDisagrees;
  const std::int64_t lwr_measurement = lwr_.measurement_period_ns();
  const std::int64_t lwr_command = lwr_.command_period_ns();
  if ((lwr_measurement != 0 && lwr_measurement != configured_ns) || (lwr_command != 0 && lwr_command != configured_ns))
    return PeriodCheck::kLwrDisagrees;
  if (!iiwa_.has_send_period() || lwr_measurement == 0 || lwr_command == 0) return PeriodCheck::kNotYetKnown;
  return PeriodCheck::kAgrees;
}

std::int64_t DualArmLink::cycle_period_ns() const noexcept {
  if (config_.clock == CycleClock::kIiwaPackets && iiwa_.received()) {
    return iiwa_.reply_period_ns();
  }
  return config_.timer_period_ns;
}

DualArmLinkStatus DualArmLink::wait_cycle(CycleTick& tick) noexcept {
  const bool timer = config_.clock == CycleClock::kLocalTimer;
  for (;;) {
    std::int64_t now = monotonic_ns();
    if (now >= timer_.deadline_ns()) {
      // Whatever arrived while this thread was not running first: a loop that woke late
      // (the host stalled it) finds the robots' messages waiting, and they, not the timer,
      // make the cycle; the timer ticks only for a robot that really fell silent.
      bool cycle_due = false;
      if (!drain_lwr(now) || !drain_iiwa(now, cycle_due)) return DualArmLinkStatus::kSocketError;
      if (cycle_due) {
        begin_cycle(tick, now, false);
        return DualArmLinkStatus::kOk;
      }
      if (now < timer_.deadline_ns()) continue;  // an iiwa message moved the fallback's deadline
      timer_.set_period(cycle_period_ns());
      if (timer_.behind(now)) timer_.restart(now);  // after a stall: no burst of catch-up cycles
      timer_.next();
      begin_cycle(tick, now, !timer);
      return DualArmLinkStatus::kOk;
    }
    pollfd fds[2] = {{iiwa_udp_.native_handle(), POLLIN, 0}, {lwr_udp_.native_handle(), POLLIN, 0}};
    const std::int64_t wait = timer_.deadline_ns() - now;
    const timespec timeout{static_cast<time_t>(wait / 1'000'000'000), static_cast<long>(wait % 1'000'000'000)};
    const int ready = ::ppoll(fds, 2, &timeout, nullptr);
    if (ready < 0) {
      if (errno == EINTR) continue;
      return DualArmLinkStatus::kSocketError;
    }
    if (ready == 0) continue;
    now = monotonic_ns();
    if ((fds[1].revents & POLLIN) != 0 && !drain_lwr(now)) return DualArmLinkStatus::kSocketError;
    if ((fds[0].revents & POLLIN) != 0) {
      bool cycle_due = false;
      if (!drain_iiwa(now, cycle_due)) return DualArmLinkStatus::kSocketError;
      if (cycle_due) {
        begin_cycle(tick, now, false);
        return DualArmLinkStatus::kOk;
      }
    }
  }
}

void DualArmLink::begin_cycle(CycleTick& tick, std::int64_t now_ns, bool timer_driven) noexcept {
  tick.now_ns = now_ns;
  tick.timer_driven = timer_driven;
  ++counters_.cycles;
  if (timer_driven) ++counters_.timer_cycles;
  if (counters_.cycles > 1 && now_ns - last_cycle_ns_ > counters_.max_cycle_gap_ns) {
    counters_.max_cycle_gap_ns = now_ns - last_cycle_ns_;
  }
  last_cycle_ns_ = now_ns;
  if (lwr_.received()) {
    const std::int64_t age = now_ns - lwr_.joint_state().stamp_ns;
    if (age > counters_.max_lwr_age_ns) counters_.max_lwr_age_ns = age;
  }
  // Only a robot that takes commands can be overdue (otherwise it is held anyway).
  lwr_overdue_ = lwr_.accepts_commands() &&
                 (lwr_overdue_ || reply_could_outrun(lwr_command_, lwr_.last_sent_position(),
                                                     kOverdueStepShare * config_.lwr.max_step, cycle_period_ns()));
  iiwa_overdue_ = config_.clock == CycleClock::kLocalTimer && iiwa_.session_state() == SessionState::kCommandingActive &&
                  (iiwa_overdue_ || reply_could_outrun(iiwa_command_, iiwa_.last_sent_position(),
                                                       kOverdueStepShare * config_.iiwa.max_step, cycle_period_ns()));
  tick.iiwa_overdue = iiwa_overdue_;
  tick.lwr_overdue = lwr_overdue_;
  if (iiwa_overdue_) ++counters_.iiwa_overdue_cycles;
  if (lwr_overdue_) ++counters_.lwr_overdue_cycles;
}

// A valid message pins the iiwa's controller; IDLE (its session over) releases it.
void DualArmLink::follow_iiwa_pin(iiwa::MessageNote note) noexcept {
  if (note != iiwa::MessageNote::kReplyDue && note != iiwa::MessageNote::kNoReplyDue) return;
  if (iiwa_.session_state() == SessionState::kIdle) {
    iiwa_udp_.release_pin();
  } else if (!iiwa_udp_.pinned()) {
    iiwa_udp_.pin_to_last_sender();
  }
}

void DualArmLink::follow_lwr_pin() noexcept {
  if (lwr_.state() == lwr4::State::kOff) {
    lwr_udp_.release_pin();
  } else if (!lwr_udp_.pinned()) {
    lwr_udp_.pin_to_last_sender();
  }
}

// Every datagram queued: under kIiwaPackets the newest one due a reply clocks the cycle, an
// older due one is answered (kAnswerEach) the moment a newer datagram is read, with the last
// command; under kLocalTimer each one due a reply is answered at once with the last command.
bool DualArmLink::drain_iiwa(std::int64_t now_ns, bool& cycle_due) noexcept {
  for (;;) {
    std::size_t size = 0;
    const UdpStatus status = iiwa_udp_.receive(buffer_, sizeof buffer_, size, 0);
    if (status == UdpStatus::kTimeout) {
      // Nothing more waiting and the controller silent for the loss limit: its session is
      // over, a new one may come from another port. (Judged once the queue is read: after a
      // stall of this loop its messages are waiting, and it was not silent.)
      if (iiwa_udp_.pinned() && iiwa_.connection_lost(now_ns)) iiwa_udp_.release_pin();
      return true;
    }
    if (status == UdpStatus::kTruncated) continue;  // counted by the endpoint
    if (status != UdpStatus::kOk) return false;
    if (iiwa_reply_pending_ && config_.iiwa_backlog == IiwaBacklog::kAnswerEach) {
      // A newer datagram behind the due one: answer that one first, as its turn came, with
      // the last command (the controller ran for none of them since; the robot holds).
      iiwa_reply_pending_ = false;
      const std::uint64_t before = counters_.iiwa_replies;
      reply_iiwa(iiwa_command_);
      counters_.iiwa_backlog_replies += counters_.iiwa_replies - before;
    }
    const iiwa::MessageNote note = iiwa_.on_datagram(buffer_, size, now_ns);
    follow_iiwa_pin(note);
    if (note != iiwa::MessageNote::kReplyDue && note != iiwa::MessageNote::kNoReplyDue) continue;
    if (config_.clock == CycleClock::kLocalTimer) {
      if (note == iiwa::MessageNote::kReplyDue) reply_iiwa(carried_forward(iiwa_command_, now_ns, cycle_period_ns()));
      continue;
    }
    // The fallback timer waits for fallback_after_ns of silence from here.
    timer_.set_deadline(now_ns + fallback_after_ns());
    if (note == iiwa::MessageNote::kReplyDue) {
      cycle_due = true;
      iiwa_reply_pending_ = true;
    }
  }
}

bool DualArmLink::drain_lwr(std::int64_t now_ns) noexcept {
  for (;;) {
    std::size_t size = 0;
    const UdpStatus status = lwr_udp_.receive(buffer_, sizeof buffer_, size, 0);
    if (status == UdpStatus::kTimeout) {
      if (lwr_udp_.pinned() && lwr_.connection_lost(now_ns)) lwr_udp_.release_pin();  // as the iiwa's
      return true;
    }
    if (status == UdpStatus::kTruncated) {
      ++counters_.lwr_malformed;
      continue;
    }
    if (status != UdpStatus::kOk) return false;
    if (lwr4::decode_measurement(buffer_, size, lwr_scratch_) != lwr4::CodecStatus::kOk) {
      ++counters_.lwr_malformed;
      continue;
    }
    lwr_.on_measurement(lwr_scratch_, now_ns);
    if (!lwr_.reply_due()) continue;  // stale: nothing of it is used
    follow_lwr_pin();
    lwr_message_ = lwr_scratch_;
    const Eigen::Matrix<double, 6, 1> w = lwr4::tcp_wrench_in_xyz_order(lwr_message_.estimated_external_tcp_wrench);
    lwr_wrench_.force = w.head<3>();
    lwr_wrench_.torque = w.tail<3>();
    lwr_wrench_.stamp_ns = now_ns;
    lwr_wrench_.valid = w.allFinite();
    // Its faults (a clamped step, a non-finite command) are counted by the session.
    (void)lwr_.make_reply(carried_forward(lwr_command_, now_ns, cycle_period_ns()), lwr_reply_);
    lwr_overdue_ = false;  // it stands at this reply's position now
    if (lwr4::encode_command(lwr_reply_, send_buffer_, sizeof send_buffer_) != lwr4::CodecStatus::kOk ||
        lwr_udp_.reply(send_buffer_, lwr4::kCommandSize) != UdpStatus::kOk) {
      ++counters_.send_errors;
    } else {
      ++counters_.lwr_replies;
    }
  }
}

void DualArmLink::reply_iiwa(const JointCommand<iiwa::kJoints>& command) noexcept {
  if (iiwa_.make_reply(command, iiwa_reply_) == iiwa::ReplyNote::kNotDue) return;
  iiwa_overdue_ = false;
  const EncodeResult encoded = encode_command(iiwa_reply_, send_buffer_, sizeof send_buffer_);
  if (!encoded.ok() || iiwa_udp_.reply(send_buffer_, encoded.size) != UdpStatus::kOk) {
    ++counters_.send_errors;
  } else {
    ++counters_.iiwa_replies;
  }
}

void DualArmLink::send(const JointCommand<iiwa::kJoints>& iiwa, const JointCommand<lwr4::kJoints>& lwr) noexcept {
  iiwa_command_ = iiwa;
  lwr_command_ = lwr;
  if (iiwa_reply_pending_) {
    iiwa_reply_pending_ = false;
    reply_iiwa(iiwa_command_);
  }
}

}  // namespace concerto::fri
