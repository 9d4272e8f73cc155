// Two FRI connections, one control cycle: an LBR iiwa over Sunrise FRI and an LWR4 over
// FRI 1.0, each on its own UDP endpoint, driven by one clock.
//
// The clock (CycleClock):
//  - kIiwaPackets: a cycle is due when a monitoring message of the iiwa arrives that is due
//    a reply; the iiwa's reply leaves after the controller ran (send()), so its command is
//    the cycle's. The cycle's period, and the controller's dt, is the iiwa's sendPeriod x
//    receiveMultiplier. Should the iiwa fall silent for fallback_after_ns (by default
//    iiwa::SessionConfig::lost_after_ns), a local timer at the cycle's period takes over
//    (cycles flagged timer_driven) until its packets return: the controller keeps running,
//    sees the iiwa's sample age and latches its fault, and brings the LWR4 to a standstill
//    through its replies.
//  - kLocalTimer: a cycle every timer_period_ns on CLOCK_MONOTONIC (the absolute deadlines
//    of PeriodicSchedule, as the latency tool's PeriodicClock); both robots are answered as
//    their messages arrive.
// The robot that does not clock the cycle (the LWR4, or both under the timer) is answered
// the moment its message arrives, so a reply never waits for the other robot's packets,
// with the controller's last command carried forward to that moment along its velocity
// feed-forward (q + qdot (now - the command's stamp), at most one cycle period ahead): its
// own clock then sees steps of qdot times its own period however the two clocks' phases
// drift, where the bare last command would step 0 or 2 cycles' worth now and then. The
// controller uses its latest sample, whose age (now - arrival, one monotonic clock for
// both) it checks against max_sample_age_ns.
// A robot answered on arrival whose message is late (lost, delayed, its controller
// stalled) stands at the position it was last sent while the cycles go on: were the
// controller to keep advancing its command, the reply that finally goes out would step the
// whole lead at once, and the session would clamp it. So at each cycle the link checks
// whether one more cycle could take that robot's next reply further than the step guard
// allows (kOverdueStepShare of max_step) from the position last sent: the command advances
// a period in this cycle and its reply may be carried forward another (the message arriving
// just before the next cycle), so the test is |q + 2 qdot T - q_sent| for every joint. When
// it could, the robot is overdue (CycleTick::lwr_overdue, iiwa_overdue) until its next reply
// goes out, and the controller should hold it (RobotChannel::accepts_commands false): it then
// restarts from rest where it stands. Without a late message the test holds nothing as long
// as the robot is planned within kOverdueStepShare max_step / (2 T) per joint.
//
// A backlog (several iiwa messages queued when the loop wakes, after a host stall): every
// message the receive multiplier makes due is answered, in order, as KUKA's client answers
// each message it reads: an older one the moment a newer one is read, with the last
// command (held: the controller never ran for it), the newest by the cycle it clocks
// (IiwaBacklog::kAnswerEach; board/README.md has the measurement behind the choice).
//
// The controllers' addresses and ports: with a controller port of 0 (any, as for real
// controllers, whose source ports are not known beforehand) each endpoint is pinned to the
// source of its robot's first valid message (accepted by its session) and released after
// the connection-loss silence (iiwa::SessionConfig::lost_after_ns for the iiwa,
// lwr4::SessionConfig::lost_after_ns for the LWR4) or when the iiwa's session is
// IDLE or the LWR4's FRI is OFF, so a restarted controller on a new port is taken again;
// datagrams from anyone else are counted (foreign_datagrams()) and ignored.
//
// No allocation, no exceptions; wait_cycle() blocks in ppoll (this is the transport, not
// the controller's cycle).
#pragma once

#include <cstddef>
#include <cstdint>

#include "concerto/port/joint_command.hpp"
#include "concerto/core/periodic_schedule.hpp"
#include "concerto/port/wrench.hpp"
#include "fri/iiwa_session.hpp"
#include "fri/lwr4_codec.hpp"
#include "fri/lwr4_session.hpp"
#include "fri/udp_endpoint.hpp"

namespace concerto::fri {

enum class CycleClock : std::uint8_t { kIiwaPackets, kLocalTimer };

// kIiwaPackets: what a backlog of due iiwa messages gets.
enum class IiwaBacklog : std::uint8_t {
  kAnswerEach,    // every due message answered, in order (KUKA's client; the default)
  kAnswerNewest,  // only the newest: the older get no reply (iiwa::Session::skipped_replies)
};

struct DualArmLinkConfig {
  UdpConfig iiwa_udp;  // bind_port iiwa::kDefaultPort on a real cell
  UdpConfig lwr_udp;   // bind_port lwr4::kDefaultPort
  iiwa::SessionConfig iiwa;
  lwr4::SessionConfig lwr;
  CycleClock clock = CycleClock::kIiwaPackets;
  // ns: the timer's period (kLocalTimer), and the cycle's period under kIiwaPackets until
  // the iiwa's first message tells its own.
  std::int64_t timer_period_ns = 1'000'000;
  // kIiwaPackets: how long the iiwa may stay silent before the fallback timer drives the
  // cycle (ns, at least timer_period_ns; 0: iiwa::SessionConfig::lost_after_ns). Until then the
  // cell waits for its clock; set it to the controller's sample age limit, so the timer
  // starts when the iiwa's silence becomes a fault the controller acts on.
  std::int64_t fallback_after_ns = 0;
  IiwaBacklog iiwa_backlog = IiwaBacklog::kAnswerEach;
};

enum class DualArmLinkStatus : std::uint8_t {
  kOk,
  kBadIiwaConfig,  // validate(iiwa::SessionConfig) failed (config_reason() names the setting)
  kBadLwrConfig,   // validate(lwr4::SessionConfig) failed (likewise)
  kBadPeriod,      // timer_period_ns < 100 us or above 1 s
  // A time limit shorter than the cell's period (timer_period_ns, which the robot
  // controllers' periods must equal: check_period()), so that every gap between two
  // messages would be a lost connection or a fallback cycle:
  kIiwaLossBelowPeriod,  // iiwa.lost_after_ns < timer_period_ns
  kLwrLossBelowPeriod,   // lwr.lost_after_ns < timer_period_ns
  kBadFallback,          // fallback_after_ns negative, or positive and < timer_period_ns
  kIiwaSocket,     // the iiwa's endpoint did not open (see iiwa_endpoint().last_errno())
  kLwrSocket,      // the LWR4's
  kSocketError,    // ppoll or a receive failed while waiting
};

[[nodiscard]] const char* to_string(DualArmLinkStatus status) noexcept;

// Whether both robot controllers run at the period the cell was configured for (the
// controller's dt): the iiwa's sendPeriod x receiveMultiplier (its ConnectionInfo), the
// LWR4's desiredMsrSampleTime and desiredCmdSampleTime (its measurement). A cell planned at
// another period than its robots interpolate at moves at the wrong speed and steps past the
// sessions' guards: nothing may be commanded unless this is kAgrees.
enum class PeriodCheck : std::uint8_t {
  kAgrees,
  kNotYetKnown,    // a robot controller has not told its period yet (no message, or none with it)
  kIiwaDisagrees,  // iiwa().reply_period_ns() is not the configured period
  kLwrDisagrees,   // the LWR4's measurement or command period is not the configured period
};

[[nodiscard]] const char* to_string(PeriodCheck check) noexcept;

// What wait_cycle() found.
struct CycleTick {
  std::int64_t now_ns = 0;     // CLOCK_MONOTONIC of the cycle: the driving message's arrival, or the deadline's wake-up
  bool timer_driven = false;   // kIiwaPackets only: the iiwa is silent and the fallback timer ticked
  // The robot's message is late by so much that one more cycle of its command could step
  // its next reply past the step guard (see above): hold it this cycle. The iiwa only
  // under kLocalTimer (its packets otherwise clock the cycle).
  bool iiwa_overdue = false;
  bool lwr_overdue = false;
};

// Counts since open(), for the report and the tests.
struct DualArmLinkCounters {
  std::uint64_t cycles = 0;
  std::uint64_t timer_cycles = 0;        // kIiwaPackets: cycles the fallback timer drove
  std::uint64_t iiwa_replies = 0;
  std::uint64_t iiwa_backlog_replies = 0;  // of those, to a due message a newer one arrived behind
  std::uint64_t lwr_replies = 0;
  std::uint64_t lwr_malformed = 0;       // LWR4 datagrams that did not decode
  std::uint64_t send_errors = 0;         // replies the socket refused
  std::int64_t max_lwr_age_ns = 0;       // the LWR4 sample's largest age at a cycle
  std::int64_t max_cycle_gap_ns = 0;     // the largest time between two cycles
  std::uint64_t iiwa_overdue_cycles = 0; // cycles the iiwa was overdue (kLocalTimer)
  std::uint64_t lwr_overdue_cycles = 0;  // cycles the LWR4 was overdue
};

class DualArmLink {
 public:
  // The share of the sessions' max_step a robot answered on arrival may be sent in one
  // reply before it is overdue; the rest covers one cycle's change of velocity in the
  // prediction (2 a T^2: 20 urad at 10 rad/s^2 and 1 ms, against 50 urad of a 2 mrad guard).
  static constexpr double kOverdueStepShare = 0.975;

  explicit DualArmLink(const DualArmLinkConfig& config) noexcept;

  // Checks the configuration and binds both endpoints (not in the cycle).
  [[nodiscard]] DualArmLinkStatus open() noexcept;
  // Why open() refused the configuration, naming the setting: the session's own reason for
  // kBadIiwaConfig and kBadLwrConfig, to_string(status) otherwise.
  [[nodiscard]] const char* config_reason(DualArmLinkStatus status) const noexcept;

  // Waits for the next cycle, answering the non-driving robot's messages meanwhile.
  [[nodiscard]] DualArmLinkStatus wait_cycle(CycleTick& tick) noexcept;

  // The controller's commands of this cycle: the iiwa's reply, when its packet clocked the
  // cycle, leaves now; both are kept for the replies until the next send().
  void send(const JointCommand<iiwa::kJoints>& iiwa, const JointCommand<lwr4::kJoints>& lwr) noexcept;

  // Digital outputs in the replies from now on: the iiwa's boolean_outputs[index]
  // (iiwa::SessionConfig; written only while the Sunrise controller lists it: the status
  // says, a refusal is counted by the session), the LWR4's KRL flags.
  [[nodiscard]] iiwa::IoStatus set_iiwa_boolean_output(std::size_t index, bool value) noexcept {
    return iiwa_.set_boolean_output(index, value);
  }
  void set_lwr_krl_booleans(std::uint16_t flags) noexcept { lwr_.set_krl_booleans(flags); }

  // The cycle's period (ns): the iiwa's sendPeriod x receiveMultiplier once known under
  // kIiwaPackets, else timer_period_ns. The controller's dt.
  [[nodiscard]] std::int64_t cycle_period_ns() const noexcept;

  // Both robot controllers' periods against the configured one (ns; the iiwa's first, both
  // judged from their sessions' last accepted messages). Real-time.
  [[nodiscard]] PeriodCheck check_period(std::int64_t configured_ns) const noexcept;

  [[nodiscard]] const iiwa::Session& iiwa() const noexcept { return iiwa_; }
  [[nodiscard]] const lwr4::Session& lwr() const noexcept { return lwr_; }
  // The LWR4's last accepted measurement and its KRC's wrench estimate at the flange (TCP at
  // the flange, flange coordinates, N and N m, stamped with its arrival; invalid until one).
  [[nodiscard]] const lwr4::Measurement& lwr_measurement() const noexcept { return lwr_message_; }
  [[nodiscard]] const Wrench& lwr_wrench() const noexcept { return lwr_wrench_; }
  [[nodiscard]] const UdpEndpoint& iiwa_endpoint() const noexcept { return iiwa_udp_; }
  [[nodiscard]] const UdpEndpoint& lwr_endpoint() const noexcept { return lwr_udp_; }
  // Accept datagrams from this source port only (0: any), for simulated controllers on
  // ephemeral ports (not in the cycle).
  void set_iiwa_controller_port(std::uint16_t port) noexcept { iiwa_udp_.set_controller_port(port); }
  void set_lwr_controller_port(std::uint16_t port) noexcept { lwr_udp_.set_controller_port(port); }
  [[nodiscard]] const DualArmLinkCounters& counters() const noexcept { return counters_; }

 private:
  // Each returns false on a socket error.
  bool drain_iiwa(std::int64_t now_ns, bool& cycle_due) noexcept;
  bool drain_lwr(std::int64_t now_ns) noexcept;
  // The pins of both endpoints after a message their session accepted (the release after
  // the silence is judged in the drains, once the queue is read).
  void follow_iiwa_pin(iiwa::MessageNote note) noexcept;
  void follow_lwr_pin() noexcept;
  void reply_iiwa(const JointCommand<iiwa::kJoints>& command) noexcept;
  void begin_cycle(CycleTick& tick, std::int64_t now_ns, bool timer_driven) noexcept;
  [[nodiscard]] std::int64_t fallback_after_ns() const noexcept;

  DualArmLinkConfig config_;
  UdpEndpoint iiwa_udp_;
  UdpEndpoint lwr_udp_;
  iiwa::Session iiwa_;
  lwr4::Session lwr_;
  lwr4::Measurement lwr_message_;
  lwr4::Measurement lwr_scratch_;  // decode buffer: a datagram that fails leaves lwr_message_ intact
  Wrench lwr_wrench_;
  CommandMessage iiwa_reply_;
  lwr4::Command lwr_reply_;
  JointCommand<iiwa::kJoints> iiwa_command_;
  JointCommand<lwr4::kJoints> lwr_command_;
  std::uint8_t buffer_[kMaxDatagramSize]{};       // the datagram received
  std::uint8_t send_buffer_[kMaxDatagramSize]{};  // the reply encoded (a backlog's reply goes out between a receive and its decode)
  bool iiwa_reply_pending_ = false;  // the cycle's driving iiwa message waits for send()
  bool iiwa_overdue_ = false;        // held until its next reply (see CycleTick)
  bool lwr_overdue_ = false;
  PeriodicSchedule timer_;           // the timer's deadlines (the fallback's under kIiwaPackets)
  std::int64_t last_cycle_ns_ = 0;
  DualArmLinkCounters counters_;
};

}  // namespace concerto::fri
