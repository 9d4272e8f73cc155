// Full Sunrise FRI sessions over loopback UDP: the simulated controller (SimulatedSunrise)
// walks MONITORING_WAIT, MONITORING_READY, COMMANDING_WAIT, COMMANDING_ACTIVE and IDLE and
// checks every reply; the client is UdpEndpoint + iiwa::Session in its own thread, clocked by
// the controller's packets, commanding a 0.3 rad step the session must turn into steps of
// at most 2 mrad. With loss, bursts of 5 lost, duplicates, reordering, garbled datagrams
// and a stranger: no contract violation, no jump, every burst detected as a lost
// connection before the packets return, and recovery after it. The simulator's own checks
// are shown to catch a broken client, and to be no stricter than a real controller: a
// client written the way KUKA's SDK behaves shows no violation, only observations; late
// replies are late, not missing.
#include <atomic>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdint>
#include <ctime>
#include <limits>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "fri/iiwa_codec.hpp"
#include "fri/iiwa_session.hpp"
#include "fri/sim/simulated_sunrise.hpp"
#include "fri/udp_endpoint.hpp"

namespace concerto::fri {
namespace {

constexpr double kMaxStep = 0.002;    // rad per reply: the session's guard and the controller's jump check
constexpr double kTargetStep = 0.3;   // rad on joint 0, asked for at once

std::int64_t monotonic_ns() {
  timespec t{};
  clock_gettime(CLOCK_MONOTONIC, &t);
  return static_cast<std::int64_t>(t.tv_sec) * 1'000'000'000 + t.tv_nsec;
}

iiwa::JointArray start_position() { return {0.1, -0.4, 0.2, 1.2, -0.3, 0.5, 0.0}; }

// A client's endpoint on an ephemeral port of 127.0.0.1, hearing 127.0.0.1 (the simulator's
// port is set once it has one).
UdpStatus open_loopback(UdpEndpoint& endpoint) {
  UdpConfig u;
  u.bind_address = "127.0.0.1";
  u.controller_address = "127.0.0.1";
  return endpoint.open(u);
}

struct ClientOptions {
  int nan_every = 0;        // every n-th commanding reply asks for a NaN (0: never)
  int reverse_after = 0;    // after this many commanding replies the target steps back (0: never)
  std::int64_t lost_after_ns = 15'000'000;  // the session's loss limit: three of the usual 5 ms periods
};

// What the client saw: its loss events (when it declared the connection lost, and when it
// last heard the controller before) and its recoveries.
struct ClientLog {
  std::vector<std::int64_t> lost_at_ns;
  std::vector<std::int64_t> last_heard_ns;
  int recoveries = 0;
  int replies = 0;
  int reply_failures = 0;  // encode or send failed
};

// The client loop a board runner would run: wait for the next datagram (at most until the
// loss deadline), feed the session, answer when a reply is due.
class Client {
 public:
  explicit Client(const ClientOptions& options) : options_(options) {
    iiwa::SessionConfig c;
    c.lower_limit.fill(-2.9);
    c.upper_limit.fill(2.9);
    c.max_step = kMaxStep;
    c.max_torque.fill(20.0);
    c.lost_after_ns = options.lost_after_ns;
    session_ = std::make_unique<iiwa::Session>(c);
  }

  // On an ephemeral port; the controller's port follows once the simulator has one.
  UdpStatus open() { return open_loopback(endpoint_); }
  void accept_controller_port(std::uint16_t port) { endpoint_.set_controller_port(port); }
  [[nodiscard]] std::uint16_t port() const { return endpoint_.bound_port(); }
  [[nodiscard]] const iiwa::Session& session() const { return *session_; }
  [[nodiscard]] const UdpEndpoint& endpoint() const { return endpoint_; }
  [[nodiscard]] const ClientLog& log() const { return log_; }

  void run(const std::atomic<bool>& stop) {
    iiwa::Session& s = *session_;
    std::array<std::uint8_t, kMaxDatagramSize> in{};
    std::array<std::uint8_t, kMaxDatagramSize> out{};
    CommandMessage reply;
    bool lost = false;
    bool started = false;
    iiwa::JointArray start{};
    int commanding_replies = 0;
    while (!stop.load()) {
      const std::int64_t period_ns = static_cast<std::int64_t>(s.send_period_ms()) * 1'000'000;
      std::int64_t timeout_ns = period_ns;
      if (s.received() && !lost) {
        const std::int64_t deadline = s.joint_state().stamp_ns + options_.lost_after_ns;
        timeout_ns = std::min(period_ns, deadline - monotonic_ns());
      }
      const int timeout_ms = static_cast<int>(std::max<std::int64_t>(1, (timeout_ns + 999'999) / 1'000'000));
      std::size_t size = 0;
      const UdpStatus status = endpoint_.receive(in.data(), in.size(), size, timeout_ms);
      const std::int64_t now = monotonic_ns();
      if (status == UdpStatus::kOk) {
        const iiwa::MessageNote note = s.on_datagram(in.data(), size, now);
        if (lost && !s.connection_lost(now)) {
          lost = false;
          ++log_.recoveries;
        }
        if (note == iiwa::MessageNote::kReplyDue) {
          if (s.session_state() != SessionState::kCommandingActive) started = false;
          if (s.session_state() == SessionState::kCommandingActive && !started) {
            start = s.ipo_position();  // the controller's command starts where the robot is
            started = true;
          }
          JointCommand<iiwa::kJoints> desired;
          desired.mode = CommandMode::kPosition;
          desired.position = start;
          const bool back = options_.reverse_after > 0 && commanding_replies >= options_.reverse_after;
          desired.position[0] += back ? -kTargetStep : kTargetStep;
          desired.torque.fill(1.5);
          if (s.session_state() == SessionState::kCommandingActive) ++commanding_replies;
          if (options_.nan_every > 0 && commanding_replies % options_.nan_every == 0) {
            desired.position[3] = std::numeric_limits<double>::quiet_NaN();
          }
          (void)s.make_reply(desired, reply);
          const EncodeResult encoded = encode_command(reply, out.data(), out.size());
          if (encoded.ok() && endpoint_.reply(out.data(), encoded.size) == UdpStatus::kOk) {
            ++log_.replies;
          } else {
            ++log_.reply_failures;
          }
        }
      }
      if (!lost && s.received() && s.connection_lost(now)) {
        lost = true;
        log_.lost_at_ns.push_back(now);
        log_.last_heard_ns.push_back(s.joint_state().stamp_ns);
      }
    }
  }

 private:
  ClientOptions options_;
  std::unique_ptr<iiwa::Session> session_;  // a few kB: off the stack
  UdpEndpoint endpoint_;
  ClientLog log_;
};

SimulatedSunriseConfig sim_config(std::uint32_t period_ms, std::array<int, 5> per_state) {
  SimulatedSunriseConfig c;
  c.send_period_ms = period_ms;
  c.messages_per_state = per_state;
  c.start_position = start_position();
  c.max_axis_delta = kMaxStep;
  c.first_sequence = 4000;
  return c;
}

// Opens both ends, each told the other's port.
template <class AnyClient>
void connect(AnyClient& client, SimulatedSunrise& sim, SimulatedSunriseConfig config) {
  ASSERT_EQ(client.open(), UdpStatus::kOk);
  config.client_port = client.port();
  ASSERT_EQ(sim.open(config), UdpStatus::kOk);
  client.accept_controller_port(sim.port());
}

// A client loop written in the test: its endpoint, the simulator sending to it.
void connect_endpoint(UdpEndpoint& endpoint, SimulatedSunrise& sim, SimulatedSunriseConfig config) {
  ASSERT_EQ(open_loopback(endpoint), UdpStatus::kOk);
  config.client_port = endpoint.bound_port();
  ASSERT_EQ(sim.open(config), UdpStatus::kOk);
  endpoint.set_controller_port(sim.port());
}

// A client loop around the session until `stop`: each message due a reply gets one that
// holds the arm where it is; before(session) runs first, edit(reply) before it is encoded.
template <class Before, class Edit>
void serve(UdpEndpoint& endpoint, iiwa::Session& session, const std::atomic<bool>& stop, Before&& before, Edit&& edit) {
  std::array<std::uint8_t, kMaxDatagramSize> in{};
  std::array<std::uint8_t, kMaxDatagramSize> out{};
  auto reply = std::make_unique<CommandMessage>();
  while (!stop.load()) {
    std::size_t size = 0;
    if (endpoint.receive(in.data(), in.size(), size, 5) != UdpStatus::kOk) continue;
    if (session.on_datagram(in.data(), size, monotonic_ns()) != iiwa::MessageNote::kReplyDue) continue;
    before(session);
    JointCommand<iiwa::kJoints> hold;
    hold.mode = CommandMode::kPosition;
    hold.position = session.commanding() ? session.last_sent_position() : session.ipo_position();
    (void)session.make_reply(hold, *reply);
    edit(*reply);
    const EncodeResult e = encode_command(*reply, out.data(), out.size());
    if (e.ok()) (void)endpoint.reply(out.data(), e.size);
  }
}

iiwa::SessionConfig loop_session_config() {
  iiwa::SessionConfig sc;
  sc.lower_limit.fill(-2.9);
  sc.upper_limit.fill(2.9);
  sc.max_torque.fill(20.0);
  return sc;
}

// Runs one session: the client in its own thread, the simulator here; the client keeps
// listening a little after the walk so the last datagrams are read.
template <class AnyClient>
SimulatedSunriseReport run_session(AnyClient& client, SimulatedSunrise& sim, std::int64_t* walk_end_ns = nullptr) {
  std::atomic<bool> stop{false};
  std::thread client_thread([&] { client.run(stop); });
  const SimulatedSunriseReport report = sim.run();
  if (walk_end_ns != nullptr) *walk_end_ns = monotonic_ns();
  std::this_thread::sleep_for(std::chrono::milliseconds(30));
  stop.store(true);
  client_thread.join();
  return report;
}

void expect_no_violation(const SimulatedSunriseReport& r) {
  EXPECT_EQ(r.violations(), 0u) << "first: " << r.first_violation.data();
  EXPECT_EQ(r.undecodable_replies, 0u);
  EXPECT_EQ(r.counter_violations, 0u);
  EXPECT_EQ(r.reflect_violations, 0u);
  EXPECT_EQ(r.idle_replies, 0u);
  EXPECT_EQ(r.field_violations, 0u);
  EXPECT_EQ(r.position_violations, 0u);
  EXPECT_EQ(r.jump_violations, 0u);
  EXPECT_LE(r.max_active_delta, kMaxStep);
  // Nor anything a real controller runs with but concerto's client never does.
  EXPECT_EQ(r.observations(), 0u) << "first: " << r.first_observation.data();
}

TEST(IiwaSimulation, ACleanSessionWalksEveryStateAndReachesTheTarget) {
  ClientOptions options;
  options.lost_after_ns = 30'000'000;  // three of the 10 ms periods, far above a busy machine's jitter
  Client client(options);
  SimulatedSunrise sim;
  connect(client, sim, sim_config(10, {10, 10, 10, 170, 10}));
  std::int64_t walk_end_ns = 0;
  const SimulatedSunriseReport r = run_session(client, sim, &walk_end_ns);
  expect_no_violation(r);
  EXPECT_EQ(r.messages, 210u);
  EXPECT_EQ(r.sent, 210u);
  EXPECT_EQ(r.replies, 200u);  // every message but the 10 in IDLE
  EXPECT_EQ(r.active_replies, 170u);
  EXPECT_EQ(r.missing_replies, 0u);
  EXPECT_EQ(client.log().replies, 200);
  EXPECT_EQ(client.log().reply_failures, 0);
  // 0.3 rad at 2 mrad per reply: 150 replies; the robot ends at the target, the other
  // joints where they started.
  const iiwa::JointArray start = start_position();
  EXPECT_NEAR(r.final_position[0], start[0] + kTargetStep, 1e-12);
  for (std::size_t k = 1; k < kIiwaJointCount; ++k) EXPECT_EQ(r.final_position[k], start[k]) << k;
  EXPECT_GT(r.max_active_delta, 0.999 * kMaxStep);  // it did move at the limit
  // No loss while the controller was sending (after the walk the client may declare one).
  for (const std::int64_t lost_at : client.log().lost_at_ns) EXPECT_GT(lost_at, walk_end_ns);
  EXPECT_EQ(client.session().stale_messages(), 0u);
  EXPECT_EQ(client.session().malformed_datagrams(), 0u);
  EXPECT_EQ(client.endpoint().foreign_datagrams(), 0u);
  EXPECT_EQ(client.session().session_state(), SessionState::kIdle);
  EXPECT_TRUE(client.session().joint_state().valid);
  EXPECT_NEAR(client.session().joint_state().position[0], start[0] + kTargetStep + 1e-4, 1e-12);
}

TEST(IiwaSimulation, SurvivesLossBurstsDuplicatesReorderingGarbageAndAStranger) {
  ClientOptions options;
  options.nan_every = 37;       // the controller's command is NaN now and then
  options.reverse_after = 250;  // and then jumps 0.6 rad back at once
  Client client(options);
  SimulatedSunrise sim;
  SimulatedSunriseConfig c = sim_config(5, {20, 20, 20, 560, 20});
  c.faults.loss = 0.10;
  c.faults.burst_every = 110;
  c.faults.burst_length = 5;
  c.faults.duplicate = 0.05;
  c.faults.reorder = 0.05;
  c.faults.corrupt = 0.03;
  c.faults.foreign = 0.03;
  c.faults.seed = 20240606;
  connect(client, sim, c);
  const SimulatedSunriseReport r = run_session(client, sim);
  expect_no_violation(r);
  // The faults happened.
  EXPECT_EQ(r.messages, 640u);
  EXPECT_EQ(r.bursts, 5u);
  EXPECT_GT(r.lost, 64u);  // 10 % random + 25 in bursts
  EXPECT_GT(r.duplicated, 10u);
  EXPECT_GT(r.reordered, 10u);
  EXPECT_GT(r.corrupted, 5u);
  EXPECT_GT(r.foreign, 5u);
  // The client dropped every stranger's datagram at the socket, every garbled one at the
  // decoder, and ignored duplicates and late arrivals as stale.
  EXPECT_EQ(client.endpoint().foreign_datagrams(), r.foreign);
  EXPECT_GE(client.session().malformed_datagrams(), r.corrupted);
  EXPECT_GT(client.session().stale_messages(), 0u);
  EXPECT_EQ(client.session().resynchronizations(), 0u);
  // It kept commanding, without a jump: the controller accepted every active reply.
  EXPECT_GT(r.active_replies, 350u);
  EXPECT_EQ(static_cast<int>(r.replies), client.log().replies);
  // Every burst of 5 lost (6 periods of silence) was declared a lost connection before the
  // packets came back, and the session recovered when they did.
  const ClientLog& log = client.log();
  double worst_ms = 0.0;
  for (std::uint32_t b = 0; b < r.bursts; ++b) {
    bool detected = false;
    for (std::size_t e = 0; e < log.lost_at_ns.size(); ++e) {
      if (log.lost_at_ns[e] > r.burst_begin_ns[b] && log.lost_at_ns[e] <= r.burst_end_ns[b]) {
        detected = true;
        worst_ms = std::max(worst_ms, static_cast<double>(log.lost_at_ns[e] - log.last_heard_ns[e]) * 1e-6);
      }
    }
    EXPECT_TRUE(detected) << "burst " << b;
  }
  EXPECT_GE(log.recoveries, static_cast<int>(r.bursts));
  // The threshold is 3 periods (15 ms) after the last message heard; what the loop took:
  std::printf("%u messages: %u lost (%u bursts), %u duplicated, %u reordered, %u garbled, %u stranger's; "
              "%u replies, %u active, %u late; loss detected at most %.1f ms after the last message heard "
              "(threshold 15 ms)\n",
              r.messages, r.lost, r.bursts, r.duplicated, r.reordered, r.corrupted, r.foreign, r.replies,
              r.active_replies, r.late_replies, worst_ms);
  EXPECT_GT(worst_ms, 15.0);
}

TEST(IiwaSimulation, TorqueAndWrenchModesCarryTheirFieldsOverTheWire) {
  for (const ClientCommandMode mode : {ClientCommandMode::kTorque, ClientCommandMode::kWrench}) {
    SCOPED_TRACE(static_cast<int>(mode));
    Client client(ClientOptions{});
    SimulatedSunrise sim;
    SimulatedSunriseConfig c = sim_config(5, {5, 5, 10, 40, 5});
    c.command_mode = mode;
    connect(client, sim, c);
    const SimulatedSunriseReport r = run_session(client, sim);
    expect_no_violation(r);
    EXPECT_EQ(r.replies, 60u);
    EXPECT_EQ(r.active_replies, 40u);
  }
}

TEST(IiwaSimulation, AnswersEveryReceiveMultiplierthMessage) {
  Client client(ClientOptions{});
  SimulatedSunrise sim;
  SimulatedSunriseConfig c = sim_config(5, {10, 10, 10, 60, 10});
  c.receive_multiplier = 3;
  connect(client, sim, c);
  const SimulatedSunriseReport r = run_session(client, sim);
  expect_no_violation(r);
  EXPECT_EQ(r.replies, 30u);  // 90 messages outside IDLE, every third
  EXPECT_EQ(r.active_replies, 20u);
}

// The simulator's checks can fail: a client that answers without the session (replying in
// IDLE, jumping to its target, counting from 1) is caught; what it does that a real
// controller runs with (echoing the measured position while not commanding) is noted.
TEST(IiwaSimulation, TheSimulatorCatchesABrokenClient) {
  UdpEndpoint endpoint;
  SimulatedSunrise sim;
  connect_endpoint(endpoint, sim, sim_config(5, {5, 5, 5, 10, 5}));
  std::atomic<bool> stop{false};
  std::thread broken([&] {
    std::array<std::uint8_t, kMaxDatagramSize> in{};
    std::array<std::uint8_t, kMaxDatagramSize> out{};
    MonitoringMessage m;
    CommandMessage reply;
    std::uint32_t counter = 1;
    while (!stop.load()) {
      std::size_t size = 0;
      if (endpoint.receive(in.data(), in.size(), size, 5) != UdpStatus::kOk) continue;
      if (decode_monitoring(in.data(), size, m) != DecodeStatus::kOk) continue;
      reply = CommandMessage{};
      reply.header = {kCommandMessageId, counter++, m.header.sequence_counter};
      reply.has_command_data = true;
      reply.command_data.has_joint_position = true;
      reply.command_data.joint_position = m.monitor_data.measured_joint_position;
      if (m.connection_info.session_state == SessionState::kCommandingActive) {
        reply.command_data.joint_position[0] += kTargetStep;
      }
      const EncodeResult e = encode_command(reply, out.data(), out.size());
      (void)endpoint.reply(out.data(), e.size);
    }
  });
  const SimulatedSunriseReport r = sim.run();
  stop.store(true);
  broken.join();
  EXPECT_EQ(r.replies, 30u);
  EXPECT_EQ(r.counter_violations, 1u);    // the first reply counts from 1; later ones +1 from it
  EXPECT_EQ(r.idle_replies, 5u);
  EXPECT_EQ(r.position_violations, 0u);  // 1e-4 rad from the IPO position in COMMANDING_WAIT: within the delta
  EXPECT_EQ(r.jump_violations, 10u);
  EXPECT_EQ(r.violations(), 16u);
  EXPECT_EQ(r.inexact_positions, 15u);  // 10 monitoring replies echo the measured, 5 waiting too
  EXPECT_EQ(r.observations(), 15u);
  EXPECT_EQ(r.active_replies, 0u);
  EXPECT_NE(std::string(r.first_violation.data()).find("sequenceCounter"), std::string::npos)
      << r.first_violation.data();
}

// The arm behind the controller wires its boolean output 0 to its input 0 (a gripper whose
// switch follows its command at once), and holds still where it is commanded.
class WiredArm final : public SimulatedArm {
 public:
  void step(const SimulatedJointArray& commanded, std::uint16_t outputs, double, SimulatedArmSample& sample) noexcept override {
    sample.measured_position = commanded;
    sample.inputs = static_cast<std::uint16_t>(outputs & 1u);
    max_outputs = static_cast<std::uint16_t>(max_outputs | outputs);
  }
  std::uint16_t max_outputs = 0;
};

// A client writing IO through the session: its output reaches the arm only in
// COMMANDING_ACTIVE and comes back as the input; an output the controller's configuration
// does not have (its messages do not list it) the session never writes.
TEST(IiwaSimulation, BooleanIoTravelsBothWaysAndIsCheckedAgainstTheConfiguration) {
  for (const char* output_name : {"Gripper_Close", "Not_Configured"}) {
    SCOPED_TRACE(output_name);
    UdpEndpoint endpoint;
    WiredArm arm;
    SimulatedSunrise sim;
    SimulatedSunriseConfig c = sim_config(2, {5, 5, 5, 60, 5});
    c.arm = &arm;
    c.boolean_outputs[0] = "Gripper_Close";
    c.boolean_inputs[0] = "Gripper_Closed";
    connect_endpoint(endpoint, sim, c);
    iiwa::SessionConfig sc = loop_session_config();
    sc.boolean_outputs[0] = output_name;
    sc.boolean_inputs[0] = "Gripper_Closed";
    ASSERT_EQ(validate(sc), iiwa::ConfigStatus::kOk);
    auto session = std::make_unique<iiwa::Session>(sc);
    std::atomic<bool> stop{false};
    int input_seen_high = 0;
    iiwa::IoStatus last_status = iiwa::IoStatus::kOk;
    std::thread client([&] {
      serve(
          endpoint, *session, stop,
          [&](iiwa::Session& s) {
            bool closed = false;
            if (s.boolean_input(0, closed) && closed) ++input_seen_high;
            // From the start: the session holds it back until commanding, and refuses it
            // while the controller lists no such output.
            last_status = s.set_boolean_output(0, true);
          },
          [](CommandMessage&) {});
    });
    const SimulatedSunriseReport r = sim.run();
    stop.store(true);
    client.join();
    if (std::string(output_name) == "Gripper_Close") {
      EXPECT_EQ(r.violations(), 0u) << r.first_violation.data();
      EXPECT_EQ(r.observations(), 0u) << r.first_observation.data();
      EXPECT_EQ(arm.max_outputs, 1u);
      EXPECT_GT(input_seen_high, 50) << "the input follows the output through the monitoring messages";
      EXPECT_EQ(last_status, iiwa::IoStatus::kOk);
      EXPECT_EQ(session->refused_io_writes(), 0u);
    } else {
      // The controller lists no such output: the session refuses the write, nothing of it
      // reaches the wire, the controller sees a conforming client.
      EXPECT_EQ(r.violations(), 0u) << r.first_violation.data();
      EXPECT_EQ(r.observations(), 0u) << r.first_observation.data();
      EXPECT_EQ(arm.max_outputs, 0u) << "a refused write changes no output";
      EXPECT_EQ(last_status, iiwa::IoStatus::kNotListed);
      EXPECT_EQ(session->refused_io_writes(), r.replies);  // one refused write per reply made
      EXPECT_EQ(r.replies, 75u);
    }
  }
}

// The simulator's IO checks can fail: a client that writes, around the session, a
// configured output while monitoring (as KUKA's IO example does: applied, an observation)
// and an IO the controller does not have while commanding (refused: a violation, the
// command not applied).
TEST(IiwaSimulation, TheSimulatorRefusesIoWritesItCannotApply) {
  UdpEndpoint endpoint;
  WiredArm arm;
  SimulatedSunrise sim;
  SimulatedSunriseConfig c = sim_config(2, {5, 5, 5, 10, 5});
  c.arm = &arm;
  c.boolean_outputs[0] = "Gripper_Close";
  connect_endpoint(endpoint, sim, c);
  auto session = std::make_unique<iiwa::Session>(loop_session_config());
  std::atomic<bool> stop{false};
  std::thread client([&] {
    serve(
        endpoint, *session, stop, [](iiwa::Session&) {},
        [&](CommandMessage& reply) {
          const SessionState state = session->session_state();
          if (state == SessionState::kCommandingWait) return;
          FriIOValue& io = reply.command_data.write_io_request[reply.command_data.write_io_request_count++];
          const char* name = state == SessionState::kCommandingActive ? "Not_Configured" : "Gripper_Close";
          io.name.length = std::char_traits<char>::length(name);
          std::copy(name, name + io.name.length, io.name.chars.begin());
          io.type = IOType::kBoolean;
          io.direction = IODirection::kOutput;
          io.has_digital_value = true;
          io.digital_value = 1;
        });
  });
  const SimulatedSunriseReport r = sim.run();
  stop.store(true);
  client.join();
  EXPECT_EQ(r.replies, 25u);
  EXPECT_EQ(r.field_violations, 10u);
  EXPECT_EQ(r.violations(), 10u);
  EXPECT_EQ(r.io_writes_outside_active, 10u);
  EXPECT_EQ(r.observations(), 10u);
  EXPECT_EQ(r.active_replies, 0u);
  EXPECT_EQ(arm.max_outputs, 1u);  // the monitoring writes
  EXPECT_NE(std::string(r.first_observation.data()).find("outside COMMANDING_ACTIVE"), std::string::npos)
      << r.first_observation.data();
  EXPECT_NE(std::string(r.first_violation.data()).find("no configured boolean output"), std::string::npos)
      << r.first_violation.data();
}

// ---- Clients written the way KUKA's SDK and its example apps behave -------------------------

// A client as KUKA's FRI client SDK 1.15 behaves (its ClientApplication::step() and the
// LBRJointSineOverlay example, facts from the SDK as published, code written here): every
// datagram that decodes is processed, duplicates and reordered ones included (the SDK keeps
// no sequence state); IDLE gets nothing; each other message counts towards the receive
// multiplier and the receiveMultiplier-th since the last reply is answered, own counter
// from 0 and +1, reflecting that message; monitoring mirrors commandedJointPosition,
// COMMANDING_WAIT sends the IPO position, COMMANDING_ACTIVE the IPO position plus a sine
// offset on joint 2 advanced by every command() call. A datagram that does not decode ends
// the SDK's step loop: the tests feed it none.
class SdkLikeClient {
 public:
  UdpStatus open() { return open_loopback(endpoint_); }
  void accept_controller_port(std::uint16_t port) { endpoint_.set_controller_port(port); }
  [[nodiscard]] std::uint16_t port() const { return endpoint_.bound_port(); }
  [[nodiscard]] int replies() const { return replies_; }
  [[nodiscard]] int undecodable() const { return undecodable_; }

  void run(const std::atomic<bool>& stop) {
    std::array<std::uint8_t, kMaxDatagramSize> in{};
    std::array<std::uint8_t, kMaxDatagramSize> out{};
    auto m = std::make_unique<MonitoringMessage>();
    auto reply = std::make_unique<CommandMessage>();
    std::uint32_t since_send = 0;
    std::uint32_t counter = 0;
    double phi = 0.0;
    while (!stop.load()) {
      std::size_t size = 0;
      if (endpoint_.receive(in.data(), in.size(), size, 5) != UdpStatus::kOk) continue;
      if (decode_monitoring(in.data(), size, *m) != DecodeStatus::kOk) {
        ++undecodable_;
        continue;
      }
      *reply = CommandMessage{};
      reply->header.message_identifier = kCommandMessageId;
      reply->has_command_data = true;
      MessageCommandData& data = reply->command_data;
      data.has_joint_position = true;
      const SessionState state = m->connection_info.session_state;
      if (state == SessionState::kIdle) continue;
      if (state == SessionState::kCommandingActive) {
        data.joint_position = m->ipo_data.joint_position;
        data.joint_position[2] += kSineAmplitude * std::sin(phi);
        phi += kSineStep;
      } else if (state == SessionState::kCommandingWait) {
        data.joint_position = m->ipo_data.joint_position;
        phi = 0.0;
      } else {
        data.joint_position = m->monitor_data.commanded_joint_position;
      }
      if (++since_send < m->connection_info.receive_multiplier) continue;
      since_send = 0;
      reply->header.sequence_counter = counter++;
      reply->header.reflected_sequence_counter = m->header.sequence_counter;
      const EncodeResult e = encode_command(*reply, out.data(), out.size());
      if (e.ok() && endpoint_.reply(out.data(), e.size) == UdpStatus::kOk) ++replies_;
    }
  }

  // rad and rad per command() call: 0.8 mrad at most between two replies, inside 2 mrad.
  static constexpr double kSineAmplitude = 0.02;
  static constexpr double kSineStep = 0.04;

 private:
  UdpEndpoint endpoint_;
  int replies_ = 0;
  int undecodable_ = 0;
};

// KUKA's client answers the duplicates and the reordered messages the network delivers:
// the controller runs with it, so the simulated one finds no violation in that; with
// receiveMultiplier 2 and duplicates every window of two messages still gets its reply
// (its count moves on by one per datagram, so any two in a row hold one reply; a reordered
// message can take a window's replies into the next, so there the network only duplicates).
TEST(IiwaSimulation, AClientBehavingLikeKukasSdkIsNoViolation) {
  for (const std::uint32_t multiplier : {1u, 2u}) {
    SCOPED_TRACE(multiplier);
    SdkLikeClient client;
    SimulatedSunrise sim;
    SimulatedSunriseConfig c = sim_config(2, {10, 10, 10, 300, 10});
    c.receive_multiplier = multiplier;
    c.faults.duplicate = 0.10;
    c.faults.reorder = multiplier == 1 ? 0.05 : 0.0;
    c.faults.loss = multiplier == 1 ? 0.02 : 0.0;
    c.faults.seed = 20251221;
    connect(client, sim, c);
    const SimulatedSunriseReport r = run_session(client, sim);
    EXPECT_EQ(r.violations(), 0u) << "first: " << r.first_violation.data();
    EXPECT_GT(r.duplicated, 10u);
    if (multiplier == 1) {
      EXPECT_GT(r.reordered, 5u);
    }
    // Its answers to duplicates and late arrivals, noted: every duplicate at multiplier 1;
    // at 2 a duplicate is answered only when its original was not (never stale), and each
    // shifts the phase of its count off the windows'.
    if (multiplier == 1) {
      EXPECT_GE(r.stale_replies, r.duplicated);
    } else {
      EXPECT_EQ(r.stale_replies, 0u);
      EXPECT_GT(r.off_phase_replies, 0u);
    }
    EXPECT_EQ(r.inexact_positions + r.garbled_answers + r.io_writes_outside_active, 0u);
    // Every message that arrived was answered: only lost ones miss their reply.
    EXPECT_EQ(r.missing_replies, r.lost);
    EXPECT_EQ(static_cast<int>(r.replies), client.replies());
    EXPECT_EQ(client.undecodable(), 0);
    EXPECT_GT(r.active_replies, 280u / multiplier);
  }
}

// A client that answers every message, each three messages late (its loop runs behind):
// every reply is late, none is missing.
TEST(IiwaSimulation, LateRepliesAreLateNotMissing) {
  UdpEndpoint endpoint;
  SimulatedSunrise sim;
  connect_endpoint(endpoint, sim, sim_config(5, {10, 10, 10, 30, 10}));
  std::atomic<bool> stop{false};
  int sent = 0;
  std::thread late([&] {
    std::array<std::uint8_t, kMaxDatagramSize> in{};
    std::array<std::uint8_t, kMaxDatagramSize> out{};
    auto m = std::make_unique<MonitoringMessage>();
    std::vector<CommandMessage> queue;
    std::uint32_t counter = 0;
    while (!stop.load()) {
      std::size_t size = 0;
      if (endpoint.receive(in.data(), in.size(), size, 5) != UdpStatus::kOk) continue;
      if (decode_monitoring(in.data(), size, *m) != DecodeStatus::kOk) continue;
      const SessionState state = m->connection_info.session_state;
      if (state != SessionState::kIdle) {
        CommandMessage reply;
        reply.header = {kCommandMessageId, 0, m->header.sequence_counter};
        reply.has_command_data = true;
        reply.command_data.has_joint_position = true;
        reply.command_data.joint_position = state == SessionState::kCommandingWait || state == SessionState::kCommandingActive
                                                ? m->ipo_data.joint_position
                                                : m->monitor_data.commanded_joint_position;
        queue.push_back(reply);
      }
      // Three messages behind, IDLE's included, so the last replies leave during IDLE.
      if (queue.size() > 3 || (state == SessionState::kIdle && !queue.empty())) {
        CommandMessage reply = queue.front();
        queue.erase(queue.begin());
        reply.header.sequence_counter = counter++;
        const EncodeResult e = encode_command(reply, out.data(), out.size());
        if (e.ok() && endpoint.reply(out.data(), e.size) == UdpStatus::kOk) ++sent;
      }
    }
  });
  const SimulatedSunriseReport r = sim.run();
  stop.store(true);
  late.join();
  EXPECT_EQ(r.violations(), 0u) << r.first_violation.data();
  EXPECT_EQ(r.observations(), 0u) << r.first_observation.data();
  EXPECT_EQ(r.replies, 60u);
  EXPECT_EQ(sent, 60);
  EXPECT_EQ(r.missing_replies, 0u);
  EXPECT_EQ(r.late_replies, 60u);
}

}  // namespace
}  // namespace concerto::fri
