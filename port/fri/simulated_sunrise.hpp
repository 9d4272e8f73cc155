// A simulated Sunrise FRI controller (LBR iiwa) for tests and the demo: over UDP (loopback)
// it walks MONITORING_WAIT, MONITORING_READY, COMMANDING_WAIT, COMMANDING_ACTIVE and IDLE
// at a configured send period, checks every reply against the client contract of
// ../shared/fri/WIRE.md section 1, integrates the commanded positions of the robot it
// pretends to be, and injects network faults. Not RT: it runs in a test's or tool's own
// thread, blocks on the socket and draws random numbers; it does not allocate.
#pragma once

#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>

#include "fri/faulty_link.hpp"
#include "fri/iiwa_messages.hpp"
#include "fri/simulated_arm.hpp"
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

// Contract violations seen in the replies, by kind, and what happened on the way (the
// network's faults: sent, lost, ..., burst_end_ns, from NetworkCounters).
struct SimulatedSunriseReport : NetworkCounters {
  std::uint32_t messages = 0;   // monitoring messages the walk made (each sequence counter once)
  std::uint32_t replies = 0;    // datagrams received from the client
  std::uint32_t active_replies = 0;  // valid replies to COMMANDING_ACTIVE messages
  std::uint32_t late_replies = 0;    // arrived after the next message was due (quality, not contract)
  std::uint32_t missing_replies = 0; // messages due a reply that got none
  // Violations:
  std::uint32_t undecodable_replies = 0;   // not a command message
  std::uint32_t counter_violations = 0;    // own counter not +1, or not from 0
  std::uint32_t reflect_violations = 0;    // reflects no message sent, one not due, or not increasing
  std::uint32_t idle_replies = 0;          // a reply to an IDLE message
  std::uint32_t field_violations = 0;      // no jointPosition, a non-finite value, a field the mode needs absent,
                                           // an IO write outside COMMANDING_ACTIVE or to no configured boolean output
  std::uint32_t position_violations = 0;   // monitoring: not the mirror; COMMANDING_WAIT: not the IPO position
  std::uint32_t jump_violations = 0;       // COMMANDING_ACTIVE: an axis moved more than max_axis_delta
  double max_active_delta = 0.0;           // rad, the largest axis step seen in COMMANDING_ACTIVE
  std::array<double, kIiwaJointCount> final_position{};  // rad, the robot's commanded position at the end
  std::array<char, 200> first_violation{};  // a description of the first violation, NUL-terminated

  [[nodiscard]] std::uint32_t violations() const noexcept {
    return undecodable_replies + counter_violations + reflect_violations + idle_replies + field_violations +
           position_violations + jump_violations;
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
  void add_io(MessageMonitorData& data) const noexcept;
  // The reply's IO writes: applied when every one is to a configured boolean output in
  // COMMANDING_ACTIVE; false (nothing applied) otherwise.
  [[nodiscard]] bool apply_io(const MessageCommandData& command, SessionState state) noexcept;

  SimulatedSunriseConfig config_;
  FaultyLink link_;
  SimulatedSunriseReport report_;
  MonitoringMessage message_;
  CommandMessage reply_;
  std::array<std::uint8_t, kMaxDatagramSize> bytes_{};
  std::array<Sent, kHistory> history_{};
  std::array<double, kIiwaJointCount> commanded_{};  // the robot's commanded position, rad
  std::array<double, kIiwaJointCount> ipo_{};        // the interpolator's position, rad
  bool has_reply_ = false;
  std::uint32_t last_client_sequence_ = 0;
  std::uint32_t last_reflected_ = 0;
  std::uint32_t consecutive_missing_ = 0;
  SimulatedArmSample arm_sample_;
  std::uint16_t outputs_ = 0;  // the boolean outputs as the client last wrote them
  std::atomic<bool> stop_{false};
};

}  // namespace concerto::fri
