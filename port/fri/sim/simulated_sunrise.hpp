// A simulated Sunrise FRI controller (LBR iiwa) for tests and the demo: over UDP (loopback)
// it walks MONITORING_WAIT, MONITORING_READY, COMMANDING_WAIT, COMMANDING_ACTIVE and IDLE
// at a configured send period, checks every reply against the client contract of
// ../shared/fri/WIRE.md section 1, integrates the commanded positions of the robot it
// pretends to be, and injects network faults. Not RT: it runs in a test's or tool's own
// thread, blocks on the socket and draws random numbers; it does not allocate.
//
// As strict as a real controller and no stricter: a reply is a contract violation only
// where a real controller would drop out of commanding or refuse the datagram; what a real
// controller runs with but concerto's client never does is an observation, counted apart.
// The rules and their sources (WIRE.md; KUKA's FRI client SDK 1.15 as published, whose
// clients run real controllers; facts, not code):
//  violations
//  - not a command message (WIRE.md: id 0x34001) or larger than a datagram;
//  - sequenceCounter not from 0 and +1 per reply (WIRE.md; the SDK's counter);
//  - reflects no message this controller sent (the reply of a client that talks to
//    someone else);
//  - a reply to an IDLE message (WIRE.md: IDLE gets nothing; the SDK sends none);
//  - no finite jointPosition, or in a commanding state without the field its client
//    command mode needs (WIRE.md: every commanding message carries every field its mode
//    needs): the controller cannot use it;
//  - an IO write to an IO the controller's monitoring message does not list as a boolean
//    output (the SDK refuses to make such a write: no KUKA client sends one, and the
//    controller has nothing to apply it to);
//  - COMMANDING_WAIT: a position further than max_axis_delta from ipoData.jointPosition,
//    COMMANDING_ACTIVE: an axis more than max_axis_delta from the commanded position
//    (WIRE.md: the controller rejects jumps, "illegal axis delta"); not applied;
//  observations (what KUKA's SDK does; the controller runs with it)
//  - a reply reflecting a message older than or equal to the last one reflected: the SDK
//    answers every datagram it receives, duplicates and reordered ones too; checked and
//    applied like any other;
//  - monitoring: a position other than the mirrored commandedJointPosition (the controller
//    takes no command outside commanding); COMMANDING_WAIT: one other than exactly
//    ipoData.jointPosition but within max_axis_delta of it;
//  - an answer to a message that only arrived garbled (the controller cannot know);
//  - an IO write outside COMMANDING_ACTIVE (the SDK's IO example writes IOs in monitor(),
//    waitForCommand() and command() alike): applied like one in COMMANDING_ACTIVE, and noted,
//    since concerto's client writes only while commanding;
//  - receiveMultiplier > 1: a reply to a message other than the last of its window of
//    receiveMultiplier messages (the SDK counts received datagrams, so a duplicate or a lost
//    message shifts its phase).
// Timing: a reply that arrives after the next message was due is late; a message due a
// reply (with receiveMultiplier n, the n-th of each window of n messages counted from the
// first one that reached the client intact) whose window got no reply at all by the end of
// the walk (or kHistory messages later) is missing. A reply not in within two periods
// lowers the quality (WIRE.md: "a late or missing reply lowers the quality").
#pragma once

#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>

#include "fri/sim/faulty_link.hpp"
#include "fri/iiwa_messages.hpp"
#include "fri/sim/simulated_arm.hpp"
#include "fri/udp_endpoint.hpp"

namespace concerto::fri {

// The faults on the controller -> client path (see faulty_link.hpp).
using SimulatedFaults = NetworkFaults;

struct SimulatedSunriseConfig {
  const char* client_address = "127.0.0.1";
  std::uint16_t client_port = 0;  // where the client under test listens
  std::uint32_t send_period_ms = 5;
  std::uint32_t receive_multiplier = 1;
  ClientCommandMode command_mode = ClientCommandMode::kPosition;
  // Messages sent in each state, walked in this order: MONITORING_WAIT, MONITORING_READY,
  // COMMANDING_WAIT, COMMANDING_ACTIVE, IDLE.
  std::array<int, 5> messages_per_state = {20, 20, 20, 200, 20};
  std::array<double, kIiwaJointCount> start_position{};  // rad, where the robot stands
  double max_axis_delta = 0.002;  // rad between two commands, the controller's jump check
  std::uint32_t first_sequence = 0;
  SimulatedFaults faults;
  // The robot behind the controller (not owned); nullptr: a perfect servo with no load.
  SimulatedArm* arm = nullptr;
  // The FRI IO configuration: boolean outputs the client may write (bit i of the arm's
  // outputs) and boolean inputs it reads (bit i of the arm's inputs), by name; nullptr: none.
  // Every one is in every monitoring message's readIORequest.
  std::array<const char*, 4> boolean_outputs{};
  std::array<const char*, 4> boolean_inputs{};
};

// Contract violations and observations seen in the replies, by kind (the rules above), and
// what happened on the way (the network's faults: sent, lost, ..., burst_end_ns, from
// NetworkCounters).
struct SimulatedSunriseReport : NetworkCounters {
  std::uint32_t messages = 0;   // monitoring messages the walk made (each sequence counter once)
  std::uint32_t replies = 0;    // datagrams received from the client
  std::uint32_t active_replies = 0;  // valid replies to COMMANDING_ACTIVE messages, applied
  std::uint32_t late_replies = 0;    // arrived after the next message was due (quality, not contract)
  std::uint32_t missing_replies = 0; // messages due a reply whose window never got one
  // Violations:
  std::uint32_t undecodable_replies = 0;   // not a command message
  std::uint32_t counter_violations = 0;    // own counter not +1, or not from 0
  std::uint32_t reflect_violations = 0;    // reflects no message sent
  std::uint32_t idle_replies = 0;          // a reply to an IDLE message
  std::uint32_t field_violations = 0;      // no finite jointPosition, a field the mode needs absent, an IO write
                                           // to an IO the message does not list as a boolean output
  std::uint32_t position_violations = 0;   // COMMANDING_WAIT: further than max_axis_delta from the IPO position
  std::uint32_t jump_violations = 0;       // COMMANDING_ACTIVE: an axis moved more than max_axis_delta
  // Observations:
  std::uint32_t stale_replies = 0;       // reflects a message older than or equal to the last reflected
  std::uint32_t inexact_positions = 0;   // monitoring: not the mirror; COMMANDING_WAIT: not exactly the IPO position
  std::uint32_t garbled_answers = 0;     // answers a message that only arrived garbled
  std::uint32_t io_writes_outside_active = 0;  // IO writes outside COMMANDING_ACTIVE (applied)
  std::uint32_t off_phase_replies = 0;   // receiveMultiplier > 1: not the last message of its window
  double max_active_delta = 0.0;           // rad, the largest axis step seen in COMMANDING_ACTIVE
  std::array<double, kIiwaJointCount> final_position{};  // rad, the robot's commanded position at the end
  std::array<char, 200> first_violation{};    // a description of the first violation, NUL-terminated
  std::array<char, 200> first_observation{};  // and of the first observation

  [[nodiscard]] std::uint32_t violations() const noexcept {
    return undecodable_replies + counter_violations + reflect_violations + idle_replies + field_violations +
           position_violations + jump_violations;
  }
  [[nodiscard]] std::uint32_t observations() const noexcept {
    return stale_replies + inexact_positions + garbled_answers + io_writes_outside_active + off_phase_replies;
  }
};

class SimulatedSunrise {
 public:
  // Binds a socket on 127.0.0.1 (an ephemeral port) for the controller and one for the
  // stranger; replies are accepted from the client's address and port only.
  [[nodiscard]] UdpStatus open(const SimulatedSunriseConfig& config) noexcept;
  [[nodiscard]] std::uint16_t port() const noexcept { return link_.port(); }

  // Walks every state once, at the send period; returns when the last IDLE message has
  // been sent and one more period has passed for late replies.
  [[nodiscard]] SimulatedSunriseReport run() noexcept;

  // From any thread: the walk leaves the state it is in at the next message and goes on
  // with IDLE (the end of an application that commands for as long as the client runs).
  void request_stop() noexcept { stop_.store(true, std::memory_order_relaxed); }

  // Records kept per sent sequence counter (the last kHistory), to check replies against.
  static constexpr std::size_t kHistory = 256;

 private:
  struct Sent {
    std::uint32_t sequence = 0;
    std::int64_t index = 0;  // in the walk
    bool valid = false;
    bool replied = false;
    bool delivered = false;  // at least one copy reached the wire undamaged
    SessionState state = SessionState::kIdle;
    std::array<double, kIiwaJointCount> mirror{};  // commandedJointPosition sent
    std::array<double, kIiwaJointCount> ipo{};
    std::int64_t sent_ns = 0;
  };

  void build(std::uint32_t sequence, SessionState state) noexcept;
  void send_message(Sent& record) noexcept;
  void drain_replies(std::int64_t until_ns) noexcept;
  // data is nullptr for a datagram too large to receive.
  void check_reply(const std::uint8_t* data, std::size_t size, std::int64_t now_ns) noexcept;
  void violation(std::uint32_t& counter, const char* what, std::uint32_t sequence) noexcept;
  void observation(std::uint32_t& counter, const char* what, std::uint32_t sequence) noexcept;
  void add_io(MessageMonitorData& data) const noexcept;
  // The reply's IO writes: applied when every one is to a configured boolean output
  // (kAppliedOutsideActive outside COMMANDING_ACTIVE); kRefused (nothing applied) otherwise.
  enum class IoWrites : std::uint8_t { kApplied, kAppliedOutsideActive, kRefused };
  [[nodiscard]] IoWrites apply_io(const MessageCommandData& command, SessionState state) noexcept;
  // Receive-multiplier windows, counted from the first message that reached the client intact.
  [[nodiscard]] bool due(const Sent& record) const noexcept;
  [[nodiscard]] std::int64_t window_of(const Sent& record) const noexcept;
  [[nodiscard]] bool window_answered(std::int64_t window) const noexcept;
  // A record about to be overwritten, or left at the end: missing if due and never answered.
  void settle(Sent& record) noexcept;

  SimulatedSunriseConfig config_;
  FaultyLink link_;
  SimulatedSunriseReport report_;
  MonitoringMessage message_;
  CommandMessage reply_;
  std::array<std::uint8_t, kMaxDatagramSize> bytes_{};
  std::array<Sent, kHistory> history_{};
  std::array<std::int64_t, kHistory> answered_windows_{};  // window number + 1 per slot, 0: none answered
  std::int64_t origin_index_ = -1;  // the walk index of the first message delivered intact
  std::array<double, kIiwaJointCount> commanded_{};  // the robot's commanded position, rad
  std::array<double, kIiwaJointCount> ipo_{};        // the interpolator's position, rad
  bool has_reply_ = false;
  std::uint32_t last_client_sequence_ = 0;
  std::uint32_t last_reflected_ = 0;
  bool has_reflected_ = false;
  std::uint32_t consecutive_unanswered_ = 0;  // due messages in a row not answered within two periods
  SimulatedArmSample arm_sample_;
  std::uint16_t outputs_ = 0;  // the boolean outputs as the client last wrote them
  std::atomic<bool> stop_{false};
};

}  // namespace concerto::fri
