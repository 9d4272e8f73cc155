// A simulated KRC (KUKA LWR4, FRI 1.0) for tests and the demo: over UDP (loopback) it walks
// monitor mode while the connection quality ramps up, command mode once it is PERFECT (as a
// KRL program's friStart waits for), back to monitor mode when the quality drops or a
// command jumps, and a last stretch of monitor mode; it sends a measurement every period,
// checks every reply against the client contract of ../shared/fri/WIRE.md section 2,
// integrates the commanded positions and injects network faults. Not RT: it runs in a
// test's or tool's own thread and blocks on the socket; it does not allocate.
//
// As strict as a real KRC and no stricter: a reply is a contract violation only where a
// real KRC would drop out of command mode or refuse the datagram; what a real KRC runs with
// but concerto's remote side never does is an observation, counted apart. The rules and
// their sources (WIRE.md; Stanford's FRILibrary, a remote side that runs real KRCs, as
// published; facts, not code):
//  violations
//  - not a 376-byte datagram with id 0x1005 (WIRE.md: the KRC accepts only those);
//  - sendSeqCount not the last reply's + 1 (WIRE.md; FRILibrary's counter, from 1);
//  - reflects no measurement this KRC sent;
//  - a non-finite jntPos;
//  - command mode: cmdFlags other than the ones the control strategy needs (WIRE.md:
//    cmdFlags change only in monitor mode; the KRC commands what they select), or an axis
//    more than max_axis_delta from the commanded position (the KRC's limit check; it drops
//    back to monitor mode); not applied;
//  observations (what FRILibrary does; the KRC runs with it)
//  - a reply reflecting a measurement not newer than the last one reflected: FRILibrary
//    answers every datagram it receives, duplicates and reordered ones too; checked and
//    applied like any other;
//  - monitor mode: jntPos other than cmdJntPos + cmdJntPosFriOffset (the KRC commands
//    nothing in monitor mode; FRILibrary sends the measured position), or cmdFlags other
//    than the required ones (FRILibrary's first reply carries 0: it sets the control
//    scheme, in monitor mode, when the application starts the robot);
//  - an answer to a measurement that only arrived garbled (the KRC cannot know).
// Timing: a reply that arrives after the next measurement was due is late; a measurement
// never answered by the end of the walk (or kHistory measurements later) is missing. The
// quality counts a reply not in within two periods as a miss (WIRE.md: the KRC drops back
// to monitor mode on timing violations).
#pragma once

#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>

#include "fri/sim/faulty_link.hpp"
#include "fri/lwr4_messages.hpp"
#include "fri/sim/simulated_arm.hpp"
#include "fri/sim/simulated_sunrise.hpp"
#include "fri/udp_endpoint.hpp"

namespace concerto::fri::lwr4 {

// The faults of the link (loss, bursts, duplicates, reordering, garbling, a stranger), plus
// delay: a measurement sent late by delay_ms within or past its period (drawn after loss).
struct SimulatedKrcFaults {
  NetworkFaults network;
  double delay = 0.0;  // probability a measurement leaves delay_ms after it was due
  int delay_ms = 0;
};

// The KRC's connection quality, a leaky bucket over the replies (the simulation's model of
// the KRC's supervision): each measurement answered in time adds 1 to a score, each one
// left unanswered one period after it was due takes miss_penalty off; the score lives in
// [0, 3 * ramp_step] and the quality is score / ramp_step (UNACCEPTABLE 0 ... PERFECT 3).
// From a clean start PERFECT comes after 3 * ramp_step answered measurements.
struct QualityModel {
  int ramp_step = 4;
  int miss_penalty = 2;
  Quality leave_command_below = Quality::kOk;  // command mode ends when the quality falls below this
};

struct SimulatedKrcConfig {
  const char* client_address = "127.0.0.1";
  std::uint16_t client_port = 0;  // where the remote side under test listens
  std::uint32_t send_period_ms = 5;  // desiredMsrSampleTime = desiredCmdSampleTime
  // The walk: command mode until command_messages measurements were sent in it (over as
  // many entries as drops make necessary), then final_monitor_messages in monitor mode; at
  // most max_messages in all, whatever happens.
  int command_messages = 200;
  int final_monitor_messages = 20;
  int max_messages = 2000;
  QualityModel quality;
  std::array<double, kJoints> start_position{};    // rad, the KRL program's position (cmdJntPos)
  std::array<double, kJoints> start_fri_offset{};  // rad, cmdJntPosFriOffset at the start
  // rad between two commands, the KRC's limit check. The wire carries f32: a step of exactly
  // max_axis_delta in double arrives up to a float ulp longer or shorter at each end, so the
  // check allows kWireQuantization on top.
  double max_axis_delta = 0.002;
  std::uint16_t first_sequence = 0;  // sendSeqCount of the first measurement (wraps at 2^16)
  // cmdFlags the remote side must send in command mode (it may change them in monitor
  // mode only); the simulated arm is position controlled.
  std::uint32_t required_flags = command_flags::kJointPosition;
  SimulatedKrcFaults faults;
  // The robot behind the KRC (not owned); nullptr: a perfect servo with fixed loads.
  SimulatedArm* arm = nullptr;
};

// What happened, and the contract violations and observations seen in the replies, by kind
// (the rules above; the network's faults: sent, lost, ..., burst_end_ns, from NetworkCounters).
struct SimulatedKrcReport : NetworkCounters {
  std::uint32_t messages = 0;   // measurements the walk made (each sequence counter once)
  std::uint32_t delayed = 0;
  std::uint32_t replies = 0;          // datagrams received from the remote side
  std::uint32_t command_replies = 0;  // replies to command-mode measurements the KRC applied
  std::uint32_t command_messages = 0; // measurements sent in command mode
  std::uint32_t command_entries = 0;  // switches from monitor to command mode
  std::uint32_t command_drops = 0;    // returns to monitor mode forced by the quality or a jump
  std::uint32_t late_replies = 0;     // arrived after the next measurement was due (quality only)
  std::uint32_t missing_replies = 0;  // measurements never answered
  std::uint32_t messages_before_command = 0;  // measurements sent before the first command mode
  // Violations:
  std::uint32_t undecodable_replies = 0;  // not a 376-byte command datagram with id 0x1005
  std::uint32_t counter_violations = 0;   // sendSeqCount not the last reply's + 1
  std::uint32_t reflect_violations = 0;   // reflects no measurement sent
  std::uint32_t field_violations = 0;     // a non-finite jntPos; in command mode cmdFlags not the required ones
  std::uint32_t jump_violations = 0;      // command mode: an axis moved more than max_axis_delta
  // Observations:
  std::uint32_t stale_replies = 0;        // reflects a measurement not newer than the last reflected
  std::uint32_t inexact_positions = 0;    // monitor mode: jntPos not cmdJntPos + cmdJntPosFriOffset
  std::uint32_t monitor_flag_differences = 0;  // monitor mode: cmdFlags not the required ones
  std::uint32_t garbled_answers = 0;      // answers a measurement that only arrived garbled
  double max_command_delta = 0.0;         // rad, the largest axis step seen in command mode
  std::array<double, kJoints> final_position{};  // rad, the KRC's commanded position at the end
  std::array<char, 200> first_violation{};    // a description of the first violation, NUL-terminated
  std::array<char, 200> first_observation{};  // and of the first observation

  [[nodiscard]] std::uint32_t violations() const noexcept {
    return undecodable_replies + counter_violations + reflect_violations + field_violations + jump_violations;
  }
  [[nodiscard]] std::uint32_t observations() const noexcept {
    return stale_replies + inexact_positions + monitor_flag_differences + garbled_answers;
  }
};

class SimulatedKrc {
 public:
  // Two ulps of a float at |q| < 4 rad (2^-22 each): the rounding of both positions a step
  // is taken between, rad.
  static constexpr double kWireQuantization = 0x1.0p-21;

  // Binds a socket on 127.0.0.1 (an ephemeral port) for the KRC and one for the stranger;
  // replies are accepted from the remote side's address and port only.
  [[nodiscard]] UdpStatus open(const SimulatedKrcConfig& config) noexcept;
  [[nodiscard]] std::uint16_t port() const noexcept { return link_.port(); }

  // Walks the states at the send period; returns after the last measurement and one more
  // period for late replies.
  [[nodiscard]] SimulatedKrcReport run() noexcept;

  // From any thread: command mode ends at the next measurement and the walk goes on with
  // its final monitor-mode stretch (a KRL program's friStop).
  void request_stop() noexcept { stop_.store(true, std::memory_order_relaxed); }

  // Records kept per sent sequence counter (the last kHistory), to check replies against.
  static constexpr std::size_t kHistory = 256;

  // The quality a score gives under the model (exposed for tests of the model).
  [[nodiscard]] static Quality quality_of(int score, const QualityModel& model) noexcept;

 private:
  struct Sent {
    std::uint16_t sequence = 0;
    bool valid = false;
    bool replied = false;
    bool delivered = false;  // at least one copy reached the wire undamaged
    State state = State::kOff;
    std::array<float, kJoints> mirror{};  // cmdJntPos + cmdJntPosFriOffset as sent, in float
    std::int64_t due_ns = 0;
  };

  void build(std::uint16_t sequence, State state, std::int64_t now_ns) noexcept;
  void send_message(Sent& record) noexcept;
  void drain_replies(std::int64_t until_ns) noexcept;
  // data is nullptr for a datagram too large to receive.
  void check_reply(const std::uint8_t* data, std::size_t size, std::int64_t now_ns) noexcept;
  void violation(std::uint32_t& counter, const char* what, std::uint16_t sequence) noexcept;
  void observation(std::uint32_t& counter, const char* what, std::uint16_t sequence) noexcept;
  // A record about to be overwritten, or left at the end: missing if never answered.
  void settle(Sent& record) noexcept;

  SimulatedKrcConfig config_;
  FaultyLink link_;
  SimulatedKrcReport report_;
  Measurement message_;
  Command reply_;
  std::array<std::uint8_t, kMeasurementSize + 16> bytes_{};  // room for an oversized garbled copy
  std::array<Sent, kHistory> history_{};
  std::array<double, kJoints> krl_position_{};  // rad, cmdJntPos: the KRL program holds still
  std::array<double, kJoints> commanded_{};     // rad, the arm's commanded position (KRL + FRI offset)
  State state_ = State::kMonitor;
  int score_ = 0;
  bool jump_in_command_ = false;  // a jump was refused: leave command mode at the next measurement
  bool has_reply_ = false;
  std::uint16_t last_client_sequence_ = 0;
  std::uint16_t last_reflected_ = 0;
  bool has_reflected_ = false;
  std::uint32_t unanswered_in_time_ = 0;  // measurements not answered within two periods (the quality's misses)
  SimulatedArmSample arm_sample_;
  std::uint16_t krl_outputs_ = 0;  // $FRI_FRM_BOOL of the last accepted reply
  std::atomic<bool> stop_{false};
};

}  // namespace concerto::fri::lwr4
