// Full FRI 1.0 sessions (KRC, LWR4) over loopback UDP: the simulated KRC (SimulatedKrc)
// ramps the quality in monitor mode, switches to command mode at PERFECT, drops back when
// the quality falls, and checks every reply; the remote side is UdpEndpoint + lwr4::Session
// in its own thread, clocked by the KRC's packets, commanding a 0.3 rad step the session
// must turn into steps of at most 2 mrad. With 10 % loss, bursts of 5 lost, duplicates,
// reordering, delay, garbled datagrams and a stranger: no contract violation, no jump, every
// burst declared a lost connection 15 ms (3 periods) after the last measurement (before the packets return), and
// recovery after it. The KRC's own checks are shown to catch broken remote sides, and to be
// no stricter than a real KRC: a remote side written the way Stanford's FRILibrary behaves
// shows no violation, only observations; late replies are late, not missing.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <ctime>
#include <limits>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "fri/lwr4_codec.hpp"
#include "fri/lwr4_session.hpp"
#include "fri/sim/simulated_krc.hpp"
#include "fri/udp_endpoint.hpp"

namespace concerto::fri::lwr4 {
namespace {

constexpr double kMaxStep = 0.002;   // rad per reply: the session's guard and the KRC's limit check
constexpr double kTargetStep = 0.3;  // rad on joint 0, asked for at once

using JointArray = std::array<double, kJoints>;

std::int64_t monotonic_ns() {
  timespec t{};
  clock_gettime(CLOCK_MONOTONIC, &t);
  return static_cast<std::int64_t>(t.tv_sec) * 1'000'000'000 + t.tv_nsec;
}

JointArray start_position() { return {0.1, 0.5, -0.2, -1.0, 0.3, 0.6, 0.0}; }

// A remote side's endpoint on an ephemeral port of 127.0.0.1, hearing 127.0.0.1 (the KRC's
// port is set once it has one).
UdpStatus open_loopback(UdpEndpoint& endpoint) {
  UdpConfig u;
  u.bind_address = "127.0.0.1";
  u.controller_address = "127.0.0.1";
  return endpoint.open(u);
}
JointArray start_offset() { return {0.01, 0.0, 0.0, -0.02, 0.0, 0.0, 0.005}; }

// Where the arm stands at the start: cmdJntPos + cmdJntPosFriOffset, as the KRC rounds them.
JointArray start_mirror() {
  JointArray q{};
  for (std::size_t k = 0; k < q.size(); ++k) {
    q[k] = static_cast<double>(static_cast<float>(start_position()[k])) +
           static_cast<double>(static_cast<float>(start_offset()[k]));
  }
  return q;
}

struct ClientOptions {
  int nan_every = 0;      // every n-th command-mode reply asks for a NaN (0: never)
  int reverse_after = 0;  // after this many command-mode replies the target goes back to the start (0: never)
  std::int64_t lost_after_ns = 15'000'000;  // the loss limit (the session's and the loop's): 3 of the usual 5 ms periods
};

struct ClientLog {
  std::vector<std::int64_t> lost_at_ns;     // when the client declared the connection lost
  std::vector<std::int64_t> last_heard_ns;  // when it last accepted a measurement before that
  int recoveries = 0;
  int replies = 0;
  int reply_failures = 0;
  int malformed = 0;  // datagrams from the KRC's address that did not decode
};

// The loop a board runner would run: wait for the next measurement (at most until the loss
// deadline, lost_after_ns after the last one accepted), feed the session, answer at once.
class Client {
 public:
  explicit Client(const ClientOptions& options) : options_(options), session_(session_config(options)) {}

  static SessionConfig session_config(const ClientOptions& options) {
    SessionConfig c;
    c.lower_limit.fill(-2.9);
    c.upper_limit.fill(2.9);
    c.max_step = kMaxStep;
    c.lost_after_ns = options.lost_after_ns;
    return c;
  }

  UdpStatus open() { return open_loopback(endpoint_); }
  void accept_controller_port(std::uint16_t port) { endpoint_.set_controller_port(port); }
  [[nodiscard]] std::uint16_t port() const { return endpoint_.bound_port(); }
  [[nodiscard]] const Session& session() const { return session_; }
  [[nodiscard]] const UdpEndpoint& endpoint() const { return endpoint_; }
  [[nodiscard]] const ClientLog& log() const { return log_; }

  void run(const std::atomic<bool>& stop) {
    std::array<std::uint8_t, 2048> in{};
    std::array<std::uint8_t, kCommandSize> out{};
    Measurement m;
    Command reply;
    std::int64_t period_ns = 5'000'000;  // until the KRC's desiredMsrSampleTime says otherwise
    bool lost = false;
    bool has_target = false;
    JointArray target{};
    JointArray first_start{};
    int command_replies = 0;
    while (!stop.load()) {
      std::int64_t timeout_ns = period_ns;
      if (session_.received() && !lost) {
        timeout_ns = std::min(period_ns, session_.joint_state().stamp_ns + options_.lost_after_ns - monotonic_ns());
      }
      const int timeout_ms = static_cast<int>(std::max<std::int64_t>(1, (timeout_ns + 999'999) / 1'000'000));
      std::size_t size = 0;
      const UdpStatus status = endpoint_.receive(in.data(), in.size(), size, timeout_ms);
      const std::int64_t now = monotonic_ns();
      if (status == UdpStatus::kOk) {
        if (decode_measurement(in.data(), size, m) != CodecStatus::kOk) {
          ++log_.malformed;
        } else {
          session_.on_measurement(m, now);
          if (session_.reply_due()) {
            period_ns = static_cast<std::int64_t>(std::lround(m.desired_measurement_period * 1e9));
            if (lost) {
              lost = false;
              ++log_.recoveries;
            }
            answer(m, reply, out, has_target, target, first_start, command_replies);
          }
        }
      }
      if (!lost && session_.received() && now - session_.joint_state().stamp_ns >= options_.lost_after_ns) {
        lost = true;
        log_.lost_at_ns.push_back(now);
        log_.last_heard_ns.push_back(session_.joint_state().stamp_ns);
      }
    }
  }

 private:
  // The controller's command: an absolute target 0.3 rad from where command mode first
  // began on joint 0 (later entries resume toward it), back to the start after
  // reverse_after replies, NaN now and then.
  void answer(const Measurement& m, Command& reply, std::array<std::uint8_t, kCommandSize>& out, bool& has_target,
              JointArray& target, JointArray& first_start, int& command_replies) {
    JointCommand<kJoints> desired;
    desired.mode = CommandMode::kPosition;
    if (m.state == State::kCommand) {
      if (!has_target) {
        for (std::size_t k = 0; k < target.size(); ++k) {
          first_start[k] = static_cast<double>(m.commanded_joint_position[k]) + m.commanded_joint_position_offset[k];
        }
        target = first_start;
        target[0] += kTargetStep;
        has_target = true;
      }
      ++command_replies;
      if (options_.reverse_after > 0 && command_replies == options_.reverse_after) target[0] = first_start[0];
      desired.position = target;
      if (options_.nan_every > 0 && command_replies % options_.nan_every == 0) {
        desired.position[3] = std::numeric_limits<double>::quiet_NaN();
      }
    }
    (void)session_.make_reply(desired, reply);
    if (encode_command(reply, out.data(), out.size()) == CodecStatus::kOk &&
        endpoint_.reply(out.data(), kCommandSize) == UdpStatus::kOk) {
      ++log_.replies;
    } else {
      ++log_.reply_failures;
    }
  }

  ClientOptions options_;
  Session session_;
  UdpEndpoint endpoint_;
  ClientLog log_;
};

SimulatedKrcConfig krc_config(std::uint32_t period_ms, int command_messages, int final_monitor_messages) {
  SimulatedKrcConfig c;
  c.send_period_ms = period_ms;
  c.command_messages = command_messages;
  c.final_monitor_messages = final_monitor_messages;
  c.start_position = start_position();
  c.start_fri_offset = start_offset();
  c.max_axis_delta = kMaxStep;
  c.first_sequence = 65500;  // the 16-bit counters wrap during every session
  return c;
}

template <class AnyRemoteSide>
void connect(AnyRemoteSide& client, SimulatedKrc& krc, SimulatedKrcConfig config) {
  ASSERT_EQ(client.open(), UdpStatus::kOk);
  config.client_port = client.port();
  ASSERT_EQ(krc.open(config), UdpStatus::kOk);
  client.accept_controller_port(krc.port());
}

// A remote side's loop written in the test: its endpoint, the KRC sending to it.
void connect_endpoint(UdpEndpoint& endpoint, SimulatedKrc& krc, SimulatedKrcConfig config) {
  ASSERT_EQ(open_loopback(endpoint), UdpStatus::kOk);
  config.client_port = endpoint.bound_port();
  ASSERT_EQ(krc.open(config), UdpStatus::kOk);
  endpoint.set_controller_port(krc.port());
}

template <class AnyRemoteSide>
SimulatedKrcReport run_session(AnyRemoteSide& client, SimulatedKrc& krc, std::int64_t* walk_end_ns = nullptr) {
  std::atomic<bool> stop{false};
  std::thread client_thread([&] { client.run(stop); });
  const SimulatedKrcReport report = krc.run();
  if (walk_end_ns != nullptr) *walk_end_ns = monotonic_ns();
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  stop.store(true);
  client_thread.join();
  return report;
}

void expect_no_violation(const SimulatedKrcReport& r) {
  EXPECT_EQ(r.violations(), 0u) << "first: " << r.first_violation.data();
  EXPECT_EQ(r.undecodable_replies, 0u);
  EXPECT_EQ(r.counter_violations, 0u);
  EXPECT_EQ(r.reflect_violations, 0u);
  EXPECT_EQ(r.field_violations, 0u);
  EXPECT_EQ(r.jump_violations, 0u);
  EXPECT_LE(r.max_command_delta, kMaxStep + SimulatedKrc::kWireQuantization);  // f32 on the wire
  // Nor anything a real KRC runs with but concerto's remote side never does.
  EXPECT_EQ(r.observations(), 0u) << "first: " << r.first_observation.data();
}

TEST(SimulatedKrcModel, TheQualityRampsByOneLevelPerRampStep) {
  QualityModel m;
  m.ramp_step = 4;
  EXPECT_EQ(SimulatedKrc::quality_of(0, m), Quality::kUnacceptable);
  EXPECT_EQ(SimulatedKrc::quality_of(3, m), Quality::kUnacceptable);
  EXPECT_EQ(SimulatedKrc::quality_of(4, m), Quality::kBad);
  EXPECT_EQ(SimulatedKrc::quality_of(8, m), Quality::kOk);
  EXPECT_EQ(SimulatedKrc::quality_of(11, m), Quality::kOk);
  EXPECT_EQ(SimulatedKrc::quality_of(12, m), Quality::kPerfect);
  EXPECT_EQ(SimulatedKrc::quality_of(100, m), Quality::kPerfect);
}

// The session's guard against stale measurements (added with the simulated KRC): a
// duplicate or an older datagram is not used and not answered; the wrap at 2^16 and a KRC
// that restarts its counter are followed.
TEST(FriLwr4Session, IgnoresDuplicateAndReorderedMeasurements) {
  Session s(Client::session_config(ClientOptions{}));
  Measurement m;
  m.state = State::kMonitor;
  m.power = 0x7f;
  Command reply;
  const auto feed = [&](std::uint16_t sequence, float q0) {
    m.header.send_sequence = sequence;
    m.measured_joint_position[0] = q0;
    s.on_measurement(m, sequence);
  };
  feed(65534, 0.1F);
  ASSERT_TRUE(s.reply_due());
  (void)s.make_reply(JointCommand<kJoints>{}, reply);
  EXPECT_FALSE(s.reply_due());  // answered
  feed(65534, 0.2F);            // a duplicate
  EXPECT_FALSE(s.reply_due());
  EXPECT_FLOAT_EQ(static_cast<float>(s.joint_state().position[0]), 0.1F);
  feed(1, 0.3F);  // across the wrap: newer
  EXPECT_TRUE(s.reply_due());
  EXPECT_FLOAT_EQ(static_cast<float>(s.joint_state().position[0]), 0.3F);
  feed(65535, 0.4F);  // the one before it, late
  EXPECT_FALSE(s.reply_due());
  EXPECT_FLOAT_EQ(static_cast<float>(s.joint_state().position[0]), 0.3F);
  EXPECT_EQ(s.stale_measurements(), 2u);
  feed(40000, 0.5F);  // far behind: a restarted KRC, followed
  EXPECT_TRUE(s.reply_due());
  (void)s.make_reply(JointCommand<kJoints>{}, reply);
  EXPECT_EQ(reply.header.reflected_sequence, 40000);
  EXPECT_EQ(s.stale_measurements(), 2u);
}

TEST(Lwr4Simulation, ACleanSessionRampsCommandsAndReachesTheTarget) {
  ClientOptions options;
  options.lost_after_ns = 30'000'000;  // three of the 10 ms periods
  Client client(options);
  SimulatedKrc krc;
  // 10 ms: a reply counts missing one period after it was due, and three periods (the loss
  // threshold) are 30 ms, far above a busy machine's jitter; the exact counts below hold.
  connect(client, krc, krc_config(10, 200, 20));
  std::int64_t walk_end_ns = 0;
  const SimulatedKrcReport r = run_session(client, krc, &walk_end_ns);
  expect_no_violation(r);
  // The ramp: 12 answered measurements to PERFECT (ramp_step 4), each counted a period
  // after it was due, so the 14th measurement is the first in command mode.
  EXPECT_EQ(r.messages_before_command, 13u);
  EXPECT_EQ(r.messages, 13u + 200u + 20u);
  EXPECT_EQ(r.sent, r.messages);
  EXPECT_EQ(r.replies, r.messages);  // FRI 1.0: every measurement is answered
  EXPECT_EQ(r.command_messages, 200u);
  EXPECT_EQ(r.command_replies, 200u);
  EXPECT_EQ(r.command_entries, 1u);
  EXPECT_EQ(r.command_drops, 0u);
  EXPECT_EQ(r.missing_replies, 0u);
  EXPECT_EQ(client.log().replies, static_cast<int>(r.messages));
  EXPECT_EQ(client.log().reply_failures, 0);
  // 0.3 rad at 2 mrad per reply: 150 replies of the 200; the other joints stay.
  const JointArray start = start_mirror();
  EXPECT_NEAR(r.final_position[0], start[0] + kTargetStep, 1e-6);
  for (std::size_t k = 1; k < start.size(); ++k) EXPECT_NEAR(r.final_position[k], start[k], 1e-6) << k;
  EXPECT_GT(r.max_command_delta, 0.999 * kMaxStep);  // it did move at the limit
  for (const std::int64_t lost_at : client.log().lost_at_ns) EXPECT_GT(lost_at, walk_end_ns);
  EXPECT_EQ(client.session().stale_measurements(), 0u);
  EXPECT_EQ(client.log().malformed, 0);
  EXPECT_EQ(client.endpoint().foreign_datagrams(), 0u);
  EXPECT_EQ(client.session().state(), State::kMonitor);
  EXPECT_EQ(client.session().quality(), Quality::kPerfect);
  EXPECT_NEAR(client.session().joint_state().position[0], start[0] + kTargetStep + 1e-4, 1e-6);
  // Every step but the landing one clamped: 149, or 150 when 0.3 - 149 * 0.002 rounds a hair
  // above the limit and a last sliver follows.
  EXPECT_GE(client.session().faults(), 149u);
  EXPECT_LE(client.session().faults(), 150u);
}

TEST(Lwr4Simulation, SurvivesLossBurstsDuplicatesReorderingDelayGarbageAndAStranger) {
  ClientOptions options;
  options.nan_every = 37;       // the controller's command is NaN now and then
  options.reverse_after = 180;  // and then jumps 0.3 rad back at once
  Client client(options);
  SimulatedKrc krc;
  SimulatedKrcConfig c = krc_config(5, 500, 20);
  c.max_messages = 1400;
  c.faults.network.loss = 0.10;
  c.faults.network.burst_every = 100;
  c.faults.network.burst_length = 5;
  c.faults.network.duplicate = 0.05;
  c.faults.network.reorder = 0.05;
  c.faults.network.corrupt = 0.03;
  c.faults.network.foreign = 0.03;
  c.faults.network.seed = 20240607;
  c.faults.delay = 0.05;
  c.faults.delay_ms = 2;
  connect(client, krc, c);
  const SimulatedKrcReport r = run_session(client, krc);
  expect_no_violation(r);
  // The faults happened.
  EXPECT_GE(r.bursts, 5u);
  EXPECT_GT(r.lost, r.messages / 10);  // 10 % random + 5 per burst
  EXPECT_GT(r.duplicated, 10u);
  EXPECT_GT(r.reordered, 10u);
  EXPECT_GT(r.delayed, 10u);
  EXPECT_GT(r.corrupted, 5u);
  EXPECT_GT(r.foreign, 5u);
  // Every stranger's datagram dropped at the socket, every garbled one at the decoder,
  // duplicates and late arrivals ignored by the session as stale.
  EXPECT_EQ(client.endpoint().foreign_datagrams(), r.foreign);
  EXPECT_GE(client.log().malformed, static_cast<int>(r.corrupted));
  EXPECT_GT(client.session().stale_measurements(), 0u);
  // Every reply reached the KRC (but the last few, if the client sent them after the KRC
  // stopped listening a period after its last measurement).
  EXPECT_EQ(client.log().reply_failures, 0);
  EXPECT_LE(static_cast<int>(r.replies), client.log().replies);
  EXPECT_GT(static_cast<int>(r.replies), client.log().replies - 3);
  // The walk completed: the command budget spent over several entries, each drop (a burst
  // or unlucky losses) followed by a ramp back to PERFECT and a re-entry.
  EXPECT_EQ(r.command_messages, 500u);
  EXPECT_LT(r.messages, static_cast<std::uint32_t>(c.max_messages));
  EXPECT_GE(r.command_drops, 1u);
  EXPECT_EQ(r.command_entries, r.command_drops + 1);
  EXPECT_GT(r.command_replies, 300u);
  // It kept commanding without a jump and ended where it was sent: after the reverse the
  // target is the start again (0.3 rad in 150 applied steps).
  EXPECT_NEAR(r.final_position[0], start_mirror()[0], 1e-6);
  // Every burst of 5 lost (6 periods of silence) was declared a lost connection 3 periods
  // after the last measurement heard, before the packets came back, and the loop recovered.
  const ClientLog& log = client.log();
  const double lost_after_ms = static_cast<double>(options.lost_after_ns) * 1e-6;
  double worst_ms = 0.0;
  double best_ms = 1e9;
  for (std::uint32_t b = 0; b < std::min<std::uint32_t>(r.bursts, SimulatedKrcReport::kMaxBursts); ++b) {
    bool detected = false;
    for (std::size_t e = 0; e < log.lost_at_ns.size(); ++e) {
      if (log.lost_at_ns[e] > r.burst_begin_ns[b] && log.lost_at_ns[e] <= r.burst_end_ns[b]) {
        detected = true;
        const double ms = static_cast<double>(log.lost_at_ns[e] - log.last_heard_ns[e]) * 1e-6;
        worst_ms = std::max(worst_ms, ms);
        best_ms = std::min(best_ms, ms);
      }
    }
    EXPECT_TRUE(detected) << "burst " << b;
  }
  EXPECT_GE(log.recoveries, static_cast<int>(r.bursts));
  std::printf("%u measurements: %u lost (%u bursts), %u duplicated, %u reordered, %u delayed, %u garbled, "
              "%u stranger's; %u replies, %u applied in command mode over %u entries, %u late, %u missing; "
              "loss declared %.1f..%.1f ms after the last measurement heard (3 periods = 15 ms)\n",
              r.messages, r.lost, r.bursts, r.duplicated, r.reordered, r.delayed, r.corrupted, r.foreign, r.replies,
              r.command_replies, r.command_entries, r.late_replies, r.missing_replies, best_ms, worst_ms);
  // Never before 3 periods of silence; how long after depends on the machine's scheduling
  // (printed above: 15.3..16 ms when idle, up to ~25 ms seen under load), so the bound
  // asserted is the one that matters: declared before the packets came back (the
  // detection window above, 6 periods).
  EXPECT_GE(best_ms, lost_after_ms);
}

// A remote side that answers without the session: how it departs from concerto's decides
// what the KRC must report, a violation or an observation, in exact numbers for a short
// walk (13 measurements of ramp, 5 in command mode, 5 in monitor mode at the end).
enum class Broken { kMirrorsMeasured, kJumps, kAnswersEveryDatagram, kTorqueFlags };

SimulatedKrcReport run_broken(Broken how, bool duplicate_everything) {
  UdpEndpoint endpoint;
  SimulatedKrc krc;
  SimulatedKrcConfig c = krc_config(5, 5, 5);
  if (duplicate_everything) c.faults.network.duplicate = 1.0;
  connect_endpoint(endpoint, krc, c);
  std::atomic<bool> stop{false};
  std::thread broken([&] {
    std::array<std::uint8_t, 2048> in{};
    std::array<std::uint8_t, kCommandSize> out{};
    Measurement m;
    Command reply;
    std::uint16_t counter = 0;
    while (!stop.load()) {
      std::size_t size = 0;
      if (endpoint.receive(in.data(), in.size(), size, 5) != UdpStatus::kOk) continue;
      if (decode_measurement(in.data(), size, m) != CodecStatus::kOk) continue;
      reply = Command{};
      reply.header.send_sequence = ++counter;
      reply.header.reflected_sequence = m.header.send_sequence;
      reply.flags = command_flags::kJointPosition;
      if (how == Broken::kTorqueFlags) reply.flags |= command_flags::kJointTorque;
      for (std::size_t k = 0; k < static_cast<std::size_t>(kJoints); ++k) {
        reply.joint_position[k] = how == Broken::kMirrorsMeasured
                                      ? m.measured_joint_position[k]
                                      : m.commanded_joint_position[k] + m.commanded_joint_position_offset[k];
      }
      if (how == Broken::kJumps && m.state == State::kCommand) reply.joint_position[0] += 0.3F;
      (void)encode_command(reply, out.data(), out.size());
      (void)endpoint.reply(out.data(), kCommandSize);
    }
  });
  const SimulatedKrcReport r = krc.run();
  stop.store(true);
  broken.join();
  return r;
}

TEST(Lwr4Simulation, TheKrcCatchesBrokenRemoteSidesAndNotesTheRest) {
  {
    // msrJntPos (1e-4 off the command) sent back in monitor mode, as FRILibrary does: the
    // KRC commands nothing there, so 13 + 5 observations and no violation; in command mode
    // it is within the step limit and applied.
    const SimulatedKrcReport r = run_broken(Broken::kMirrorsMeasured, false);
    EXPECT_EQ(r.messages, 23u);
    EXPECT_EQ(r.violations(), 0u) << r.first_violation.data();
    EXPECT_EQ(r.inexact_positions, 18u);
    EXPECT_EQ(r.observations(), 18u);
    EXPECT_EQ(r.command_replies, 5u);
    EXPECT_NE(std::string(r.first_observation.data()).find("monitor mode"), std::string::npos)
        << r.first_observation.data();
  }
  {
    // A 0.3 rad jump at every command-mode measurement: refused each time, command mode
    // left at the next measurement and entered again at the one after (quality PERFECT).
    const SimulatedKrcReport r = run_broken(Broken::kJumps, false);
    EXPECT_EQ(r.jump_violations, 5u);
    EXPECT_EQ(r.violations(), 5u);
    EXPECT_EQ(r.command_replies, 0u);
    EXPECT_EQ(r.command_entries, 5u);
    EXPECT_EQ(r.command_drops, 4u);
    EXPECT_EQ(r.observations(), 0u) << r.first_observation.data();
    EXPECT_EQ(r.messages, 13u + 5u + 4u + 5u);
  }
  {
    // Every datagram sent twice and answered twice, as FRILibrary answers: the second answer
    // reflects a counter already answered, every time, an observation; nothing is missing.
    const SimulatedKrcReport r = run_broken(Broken::kAnswersEveryDatagram, true);
    EXPECT_EQ(r.duplicated, r.messages);
    EXPECT_EQ(r.violations(), 0u) << r.first_violation.data();
    EXPECT_EQ(r.stale_replies, r.messages);
    EXPECT_EQ(r.observations(), r.messages);
    EXPECT_EQ(r.replies, 2 * r.messages);
    EXPECT_EQ(r.missing_replies, 0u);
    EXPECT_EQ(r.command_replies, 10u);  // both answers to each of the 5 applied
  }
  {
    // cmdFlags asking for a torque the position-controlled arm does not take: in monitor
    // mode an observation (18), in command mode a violation, not applied (5).
    const SimulatedKrcReport r = run_broken(Broken::kTorqueFlags, false);
    EXPECT_EQ(r.messages, 23u);
    EXPECT_EQ(r.field_violations, 5u);
    EXPECT_EQ(r.violations(), 5u);
    EXPECT_EQ(r.monitor_flag_differences, 18u);
    EXPECT_EQ(r.command_replies, 0u);
    EXPECT_NE(std::string(r.first_violation.data()).find("cmdFlags"), std::string::npos) << r.first_violation.data();
  }
}

// ---- A remote side written the way Stanford's FRILibrary behaves ----------------------------

// A remote side as Stanford's FRILibrary (Kroeger, 2014) behaves, which runs real KRCs
// (facts from its published KRCCommunicationThreadMain, UDPSocket, SetControlScheme and
// StartRobot; code written here): it answers every datagram it receives at once, duplicates
// and reordered ones included (it keeps no sequence state), its own counter from 1 and +1,
// reflecting the datagram's counter, to the sender of the last datagram; its first reply
// carries cmdFlags 0 (the control scheme is set once the application starts the robot, in
// monitor mode, then JNTPOS); in monitor mode jntPos is the measured position (its
// SetControlScheme sets the commanded to the measured positions); in command mode the
// application's command, which starts at the measured position at entry and here moves
// joint 0 by 1 mrad per new measurement.
class FriLibraryLikeRemoteSide {
 public:
  UdpStatus open() { return open_loopback(endpoint_); }
  void accept_controller_port(std::uint16_t port) { endpoint_.set_controller_port(port); }
  [[nodiscard]] std::uint16_t port() const { return endpoint_.bound_port(); }
  [[nodiscard]] int replies() const { return replies_; }

  void run(const std::atomic<bool>& stop) {
    std::array<std::uint8_t, 2048> in{};
    std::array<std::uint8_t, kCommandSize> out{};
    Measurement m;
    Command command;  // what the application last set
    std::uint16_t counter = 0;
    std::uint16_t last_new = 0;
    bool seen = false;
    bool commanding = false;
    while (!stop.load()) {
      std::size_t size = 0;
      if (endpoint_.receive(in.data(), in.size(), size, 5) != UdpStatus::kOk) continue;
      if (decode_measurement(in.data(), size, m) != CodecStatus::kOk) continue;
      // The application's thread acts once per new measurement (a duplicate repeats the
      // last command); the communication thread answers every datagram.
      const bool fresh = !seen || static_cast<std::int16_t>(m.header.send_sequence - last_new) > 0;
      if (fresh) {
        if (m.state == State::kCommand) {
          if (!commanding) command.joint_position = m.measured_joint_position;
          command.joint_position[0] += 0.001F;
          commanding = true;
        } else {
          command.joint_position = m.measured_joint_position;
          commanding = false;
        }
        if (seen) command.flags = command_flags::kJointPosition;  // StartRobot after the first tick
        last_new = m.header.send_sequence;
        seen = true;
      }
      Command reply = command;
      reply.header.send_sequence = ++counter;
      reply.header.reflected_sequence = m.header.send_sequence;
      reply.header.packet_size = static_cast<std::uint16_t>(kCommandSize);
      reply.header.datagram_id = kCommandId;
      if (encode_command(reply, out.data(), out.size()) == CodecStatus::kOk &&
          endpoint_.reply(out.data(), kCommandSize) == UdpStatus::kOk) {
        ++replies_;
      }
    }
  }

 private:
  UdpEndpoint endpoint_;
  int replies_ = 0;
};

// FRILibrary's first reply with cmdFlags 0, its measured position in monitor mode and its
// answers to duplicated and reordered measurements are what real KRCs run with: no
// violation; command mode entered, every command applied.
TEST(Lwr4Simulation, ARemoteSideBehavingLikeFriLibraryIsNoViolation) {
  FriLibraryLikeRemoteSide remote;
  SimulatedKrc krc;
  SimulatedKrcConfig c = krc_config(5, 100, 10);
  c.faults.network.duplicate = 0.10;
  c.faults.network.reorder = 0.05;
  c.faults.network.seed = 20251222;
  connect(remote, krc, c);
  const SimulatedKrcReport r = run_session(remote, krc);
  EXPECT_EQ(r.violations(), 0u) << "first: " << r.first_violation.data();
  EXPECT_GT(r.duplicated, 5u);
  EXPECT_GT(r.reordered, 3u);
  EXPECT_EQ(r.missing_replies, 0u);
  // What it does that concerto's remote side does not, noted: the measured position and the
  // first reply's flags in monitor mode, the answers to duplicates and late arrivals.
  EXPECT_EQ(r.monitor_flag_differences, 1u);
  EXPECT_GE(r.inexact_positions, 13u);
  EXPECT_GE(r.stale_replies, r.duplicated);
  EXPECT_GE(r.command_entries, 1u);
  EXPECT_GT(r.command_replies, 80u);
  EXPECT_EQ(static_cast<int>(r.replies), remote.replies());
}

// A remote side that answers every measurement three measurements late: every reply is
// late, and only the last three (never sent: no measurement followed them) are missing.
TEST(Lwr4Simulation, LateRepliesAreLateNotMissing) {
  UdpEndpoint endpoint;
  SimulatedKrc krc;
  SimulatedKrcConfig c = krc_config(5, 5, 5);
  c.max_messages = 60;  // the late replies keep the quality down: monitor mode throughout
  connect_endpoint(endpoint, krc, c);
  std::atomic<bool> stop{false};
  int sent = 0;
  std::thread late([&] {
    std::array<std::uint8_t, 2048> in{};
    std::array<std::uint8_t, kCommandSize> out{};
    Measurement m;
    std::vector<Command> queue;
    std::uint16_t counter = 0;
    while (!stop.load()) {
      std::size_t size = 0;
      if (endpoint.receive(in.data(), in.size(), size, 5) != UdpStatus::kOk) continue;
      if (decode_measurement(in.data(), size, m) != CodecStatus::kOk) continue;
      Command reply;
      reply.header.reflected_sequence = m.header.send_sequence;
      reply.header.packet_size = static_cast<std::uint16_t>(kCommandSize);
      reply.header.datagram_id = kCommandId;
      reply.flags = command_flags::kJointPosition;
      for (std::size_t k = 0; k < static_cast<std::size_t>(kJoints); ++k)
        reply.joint_position[k] = m.commanded_joint_position[k] + m.commanded_joint_position_offset[k];
      queue.push_back(reply);
      if (queue.size() > 3) {
        reply = queue.front();
        queue.erase(queue.begin());
        reply.header.send_sequence = ++counter;
        if (encode_command(reply, out.data(), out.size()) == CodecStatus::kOk &&
            endpoint.reply(out.data(), kCommandSize) == UdpStatus::kOk)
          ++sent;
      }
    }
  });
  const SimulatedKrcReport r = krc.run();
  stop.store(true);
  late.join();
  EXPECT_EQ(r.violations(), 0u) << r.first_violation.data();
  EXPECT_EQ(r.messages, 60u);
  EXPECT_EQ(r.command_entries, 0u);
  EXPECT_EQ(r.replies, 57u);
  EXPECT_EQ(sent, 57);
  EXPECT_EQ(r.late_replies, 57u);
  EXPECT_EQ(r.missing_replies, 3u);
}

}  // namespace
}  // namespace concerto::fri::lwr4
