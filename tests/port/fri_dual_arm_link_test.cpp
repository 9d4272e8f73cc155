// DualArmLink against controllers played by plain sockets on 127.0.0.1, each datagram put
// there by the test, so a backlog (several messages queued before the loop wakes), a
// stranger on another port of the controller's address and a controller restarting on a
// new port happen exactly when the test says: every iiwa message the receive multiplier
// makes due is answered, in order, on the controller's phase; the controller's address and
// port are pinned at the first valid message and released after the connection-loss
// silence or in IDLE (the LWR4's after its silence); everything else is counted and ignored.
#include <chrono>
#include <cstdint>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "fri/dual_arm_link.hpp"
#include "fri/iiwa_codec.hpp"
#include "fri/lwr4_codec.hpp"
#include "port/fri_test_peer.hpp"

namespace concerto::fri {
namespace {

using Bytes = std::vector<std::uint8_t>;

using Peer = test::FriPeer;

DualArmLinkConfig link_config() {
  DualArmLinkConfig c;
  // Any source port of the controller's address, as with real controllers.
  c.iiwa_udp = {"127.0.0.1", 0, "127.0.0.1", 0};
  c.lwr_udp = {"127.0.0.1", 0, "127.0.0.1", 0};
  c.iiwa.lower_limit.fill(-2.9);
  c.iiwa.upper_limit.fill(2.9);
  c.iiwa.max_torque.fill(10.0);
  c.lwr.lower_limit.fill(-2.9);
  c.lwr.upper_limit.fill(2.9);
  // Three of the test controllers' 5 ms periods: the waits below stay inside or go beyond
  // this silence as each test means to.
  c.iiwa.lost_after_ns = c.lwr.lost_after_ns = 15'000'000;
  c.clock = CycleClock::kIiwaPackets;
  return c;
}

// A monitoring message in `state` (positions where the mirror and the IPO position differ).
Bytes iiwa_message(std::uint32_t sequence, SessionState state, std::uint32_t multiplier = 1,
                   std::uint32_t period_ms = 5) {
  auto m = std::make_unique<MonitoringMessage>();
  m->header = {kMonitoringMessageId, sequence, 0};
  m->has_monitor_data = true;
  MessageMonitorData& d = m->monitor_data;
  d.has_measured_joint_position = d.has_commanded_joint_position = true;
  for (std::size_t k = 0; k < kIiwaJointCount; ++k) {
    d.commanded_joint_position[k] = 0.1 * static_cast<double>(k);
    d.measured_joint_position[k] = d.commanded_joint_position[k] + 1e-4;
  }
  m->has_connection_info = true;
  m->connection_info = {state, ConnectionQuality::kExcellent, true, period_ms, true, multiplier};
  if (state == SessionState::kCommandingWait || state == SessionState::kCommandingActive) {
    m->has_ipo_data = true;
    m->ipo_data.has_joint_position = true;
    m->ipo_data.joint_position = d.commanded_joint_position;
    m->ipo_data.has_client_command_mode = true;
    m->ipo_data.client_command_mode = ClientCommandMode::kPosition;
  }
  Bytes out(kMaxDatagramSize);
  const EncodeResult r = encode_monitoring(*m, out.data(), out.size());
  EXPECT_TRUE(r.ok());
  out.resize(r.size);
  return out;
}

Bytes lwr_measurement(std::uint16_t sequence, lwr4::State state = lwr4::State::kMonitor, float period_s = 0.005F) {
  lwr4::Measurement m;
  m.header = {sequence, 0, static_cast<std::uint16_t>(lwr4::kMeasurementSize), lwr4::kMeasurementId};
  m.state = state;
  m.quality = lwr4::Quality::kPerfect;
  m.desired_measurement_period = m.desired_command_period = period_s;
  m.power = 0x7f;
  for (std::size_t k = 0; k < 7; ++k) m.commanded_joint_position[k] = 0.1F * static_cast<float>(k);
  Bytes out(lwr4::kMeasurementSize);
  EXPECT_EQ(lwr4::encode_measurement(m, out.data(), out.size()), lwr4::CodecStatus::kOk);
  return out;
}

// The reflected counters of the iiwa replies among `datagrams`.
std::vector<std::uint32_t> reflected_iiwa(const std::vector<Bytes>& datagrams) {
  std::vector<std::uint32_t> out;
  for (const Bytes& b : datagrams) {
    auto c = std::make_unique<CommandMessage>();
    EXPECT_EQ(decode_command(b.data(), b.size(), *c), DecodeStatus::kOk);
    out.push_back(c->header.reflected_sequence_counter);
  }
  return out;
}

std::vector<std::uint16_t> reflected_lwr(const std::vector<Bytes>& datagrams) {
  std::vector<std::uint16_t> out;
  for (const Bytes& b : datagrams) {
    lwr4::Command c;
    EXPECT_EQ(lwr4::decode_command(b.data(), b.size(), c), lwr4::CodecStatus::kOk);
    out.push_back(c.header.reflected_sequence);
  }
  return out;
}

// Cycles for `ms` of wall time (the fallback or local timer makes them while nobody sends).
void cycles_for(DualArmLink& link, int ms);

// One cycle: wait for it, then the controller's commands (holding: no command mode).
void cycle(DualArmLink& link, CycleTick* tick = nullptr) {
  CycleTick t;
  ASSERT_EQ(link.wait_cycle(t), DualArmLinkStatus::kOk);
  link.send(JointCommand<iiwa::kJoints>{}, JointCommand<lwr4::kJoints>{});
  if (tick != nullptr) *tick = t;
}

void cycles_for(DualArmLink& link, int ms) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::milliseconds(ms);
  while (std::chrono::steady_clock::now() < end) cycle(link);
}

// The socket buffer holds every datagram sent before the next receive: a short pause lets
// loopback deliver them.
void settle() { std::this_thread::sleep_for(std::chrono::milliseconds(2)); }

TEST(DualArmLinkBacklog, EveryDueIiwaMessageIsAnsweredInOrder) {
  Peer sunrise;
  auto link = std::make_unique<DualArmLink>(link_config());
  ASSERT_EQ(link->open(), DualArmLinkStatus::kOk);
  const std::uint16_t port = link->iiwa_endpoint().bound_port();
  // Three messages queue up before the loop wakes: each is answered, oldest first, with
  // the own counter going on by one.
  for (std::uint32_t s = 1; s <= 3; ++s) sunrise.send_to(port, iiwa_message(s, SessionState::kMonitoringReady));
  settle();
  cycle(*link);
  const std::vector<Bytes> replies = sunrise.receive_all();
  EXPECT_EQ(reflected_iiwa(replies), (std::vector<std::uint32_t>{1, 2, 3}));
  for (std::size_t k = 0; k < replies.size(); ++k) {
    auto c = std::make_unique<CommandMessage>();
    ASSERT_EQ(decode_command(replies[k].data(), replies[k].size(), *c), DecodeStatus::kOk);
    EXPECT_EQ(c->header.sequence_counter, k);
  }
  EXPECT_EQ(link->counters().cycles, 1u);  // the newest clocked the cycle
  EXPECT_EQ(link->counters().iiwa_replies, 3u);
  EXPECT_EQ(link->iiwa().skipped_replies(), 0u);
}

TEST(DualArmLinkBacklog, TheMultiplierPhaseHoldsThroughABacklog) {
  Peer sunrise;
  // 50 ms periods: the waits below (the fallback timer, 5 ms, makes the cycle of a message
  // not due) stay far inside the connection-loss silence, which would start a new count.
  DualArmLinkConfig config = link_config();
  config.fallback_after_ns = 5'000'000;
  config.iiwa.lost_after_ns = 150'000'000;  // three of its 50 ms periods
  auto link = std::make_unique<DualArmLink>(config);
  ASSERT_EQ(link->open(), DualArmLinkStatus::kOk);
  const std::uint16_t port = link->iiwa_endpoint().bound_port();
  // receiveMultiplier 2: the controller's 2nd, 4th, 6th ... messages are due. 1, 2, 3 queue
  // up: 2 is answered, 3 is not due.
  for (std::uint32_t s = 1; s <= 3; ++s) sunrise.send_to(port, iiwa_message(s, SessionState::kMonitoringReady, 2, 50));
  settle();
  cycle(*link);
  std::vector<std::uint32_t> reflected = reflected_iiwa(sunrise.receive_all());
  // Then 4, 5, 6 and 7 together, 8, 9: one cycle each time (a message not due lets the
  // fallback timer make it).
  const std::vector<std::vector<std::uint32_t>> batches = {{4}, {5}, {6, 7}, {8}, {9}};
  for (const std::vector<std::uint32_t>& batch : batches) {
    for (const std::uint32_t s : batch) sunrise.send_to(port, iiwa_message(s, SessionState::kMonitoringReady, 2, 50));
    settle();
    cycle(*link);
    for (const std::uint32_t r : reflected_iiwa(sunrise.receive_all(5))) reflected.push_back(r);
  }
  EXPECT_EQ(reflected, (std::vector<std::uint32_t>{2, 4, 6, 8}));
}

// Answering only the newest message of a backlog (the alternative measured in
// board/README.md): the older due ones get no reply, counted as skipped by the session.
TEST(DualArmLinkBacklog, AnsweringOnlyTheNewestSkipsTheOlder) {
  Peer sunrise;
  DualArmLinkConfig config = link_config();
  config.iiwa_backlog = IiwaBacklog::kAnswerNewest;
  auto link = std::make_unique<DualArmLink>(config);
  ASSERT_EQ(link->open(), DualArmLinkStatus::kOk);
  for (std::uint32_t s = 1; s <= 3; ++s)
    sunrise.send_to(link->iiwa_endpoint().bound_port(), iiwa_message(s, SessionState::kMonitoringReady));
  settle();
  cycle(*link);
  EXPECT_EQ(reflected_iiwa(sunrise.receive_all()), (std::vector<std::uint32_t>{3}));
  EXPECT_EQ(link->iiwa().skipped_replies(), 2u);
}

// A stranger on another port of the controller's address, with counters far ahead (the
// drill: datagrams with wrong counters from another port of 127.0.0.1): once the
// controller's first valid message pinned its port, the stranger's are counted and ignored:
// no reply goes to it, the session never follows its counter.
TEST(DualArmLinkPin, AStrangerOnAnotherPortOfTheControllersAddressIsIgnored) {
  Peer sunrise;
  Peer krc;
  Peer stranger;
  auto link = std::make_unique<DualArmLink>(link_config());
  ASSERT_EQ(link->open(), DualArmLinkStatus::kOk);
  const std::uint16_t iiwa_port = link->iiwa_endpoint().bound_port();
  const std::uint16_t lwr_port = link->lwr_endpoint().bound_port();
  krc.send_to(lwr_port, lwr_measurement(500));
  sunrise.send_to(iiwa_port, iiwa_message(100, SessionState::kMonitoringReady));
  settle();
  cycle(*link);
  for (std::uint32_t k = 0; k < 20; ++k) {
    stranger.send_to(iiwa_port, iiwa_message(100'000 + k, SessionState::kCommandingActive));
    stranger.send_to(lwr_port, lwr_measurement(static_cast<std::uint16_t>(20'000 + k), lwr4::State::kCommand));
    krc.send_to(lwr_port, lwr_measurement(static_cast<std::uint16_t>(501 + k)));
    sunrise.send_to(iiwa_port, iiwa_message(101 + k, SessionState::kMonitoringReady));
    settle();
    cycle(*link);
  }
  EXPECT_TRUE(stranger.receive_all(5).empty()) << "no reply to the stranger";
  const std::vector<std::uint32_t> iiwa_reflected = reflected_iiwa(sunrise.receive_all());
  ASSERT_EQ(iiwa_reflected.size(), 21u);
  for (std::uint32_t k = 0; k < 21; ++k) EXPECT_EQ(iiwa_reflected[k], 100 + k);
  const std::vector<std::uint16_t> lwr_reflected = reflected_lwr(krc.receive_all());
  ASSERT_EQ(lwr_reflected.size(), 21u);
  for (std::uint16_t k = 0; k < 21; ++k) EXPECT_EQ(lwr_reflected[k], 500 + k);
  EXPECT_EQ(link->iiwa_endpoint().foreign_datagrams(), 20u);
  EXPECT_EQ(link->lwr_endpoint().foreign_datagrams(), 20u);
  EXPECT_EQ(link->iiwa().resynchronizations(), 0u);
  EXPECT_EQ(link->iiwa().session_state(), SessionState::kMonitoringReady);
  EXPECT_EQ(link->lwr().state(), lwr4::State::kMonitor);
}

// Cycles until `peer` got a reply (at most `cycles`); its reflected counters.
std::vector<std::uint32_t> cycle_until_iiwa_reply(DualArmLink& link, const Peer& peer, int cycles = 50) {
  for (int k = 0; k < cycles; ++k) {
    cycle(link);
    const std::vector<Bytes> replies = peer.receive_all(1);
    if (!replies.empty()) return reflected_iiwa(replies);
  }
  return {};
}

// A Sunrise controller restarted on a new port (a new session from another socket): taken
// once the old one's silence reached the connection-loss limit (3 periods of 5 ms), or at
// once after an IDLE message from it; refused before.
TEST(DualArmLinkPin, ARestartedControllerOnANewPortIsTakenAfterTheSilenceOrIdle) {
  auto link = std::make_unique<DualArmLink>(link_config());
  ASSERT_EQ(link->open(), DualArmLinkStatus::kOk);
  const std::uint16_t port = link->iiwa_endpoint().bound_port();
  Peer first;
  first.send_to(port, iiwa_message(100, SessionState::kMonitoringReady));
  settle();
  EXPECT_EQ(cycle_until_iiwa_reply(*link, first), (std::vector<std::uint32_t>{100}));
  // Too soon: the first controller is still the one.
  Peer second;
  second.send_to(port, iiwa_message(5000, SessionState::kMonitoringReady));
  first.send_to(port, iiwa_message(101, SessionState::kMonitoringReady));
  settle();
  EXPECT_EQ(cycle_until_iiwa_reply(*link, first), (std::vector<std::uint32_t>{101}));
  EXPECT_TRUE(second.receive_all(5).empty());
  EXPECT_EQ(link->iiwa_endpoint().foreign_datagrams(), 1u);
  // After 3 periods of silence (the loop running on its fallback timer) the pin is
  // released: the second controller is taken.
  cycles_for(*link, 40);
  second.send_to(port, iiwa_message(5001, SessionState::kMonitoringReady));
  settle();
  EXPECT_EQ(cycle_until_iiwa_reply(*link, second), (std::vector<std::uint32_t>{5001}));
  // Now the first is the stranger; an IDLE message from the second releases it at once.
  first.send_to(port, iiwa_message(102, SessionState::kMonitoringReady));
  second.send_to(port, iiwa_message(5002, SessionState::kIdle));
  settle();
  cycle(*link);
  EXPECT_EQ(link->iiwa_endpoint().foreign_datagrams(), 2u);
  Peer third;  // a new session counts from the start again: far behind, followed
  third.send_to(port, iiwa_message(1, SessionState::kMonitoringWait));
  settle();
  EXPECT_EQ(cycle_until_iiwa_reply(*link, third), (std::vector<std::uint32_t>{1}));
  EXPECT_TRUE(first.receive_all(5).empty());
  EXPECT_EQ(link->iiwa_endpoint().pins(), 3u);
}

// After the silence a restarted controller's counter means nothing against the old one's:
// one a few messages behind it (which would otherwise be a reordered datagram) is taken.
TEST(DualArmLinkPin, AfterTheSilenceAnyCounterStartsTheNewSession) {
  auto link = std::make_unique<DualArmLink>(link_config());
  ASSERT_EQ(link->open(), DualArmLinkStatus::kOk);
  const std::uint16_t port = link->iiwa_endpoint().bound_port();
  Peer first;
  first.send_to(port, iiwa_message(20, SessionState::kMonitoringReady));
  settle();
  EXPECT_EQ(cycle_until_iiwa_reply(*link, first), (std::vector<std::uint32_t>{20}));
  cycles_for(*link, 40);
  Peer second;
  second.send_to(port, iiwa_message(3, SessionState::kMonitoringWait));
  settle();
  EXPECT_EQ(cycle_until_iiwa_reply(*link, second), (std::vector<std::uint32_t>{3}));
  EXPECT_EQ(link->iiwa().stale_messages(), 0u);
}

// The LWR4's KRC restarted on a new port: taken once the old one's silence reached 3 of
// its periods (5 ms each), refused before.
TEST(DualArmLinkPin, ARestartedKrcOnANewPortIsTakenAfterTheSilence) {
  DualArmLinkConfig config = link_config();
  config.clock = CycleClock::kLocalTimer;  // no iiwa here: a timer drives the cycles
  auto link = std::make_unique<DualArmLink>(config);
  ASSERT_EQ(link->open(), DualArmLinkStatus::kOk);
  const std::uint16_t port = link->lwr_endpoint().bound_port();
  Peer first;
  Peer second;
  first.send_to(port, lwr_measurement(10));
  settle();
  cycle(*link);
  second.send_to(port, lwr_measurement(900));
  first.send_to(port, lwr_measurement(11));
  settle();
  cycle(*link);

  EXPECT_EQ(reflected_lwr(first.receive_all()), (std::vector<std::uint16_t>{10, 11}));
  EXPECT_TRUE(second.receive_all(5).empty());
  EXPECT_EQ(link->lwr_endpoint().foreign_datagrams(), 1u);
  cycles_for(*link, 40);  // the KRC silent for 3 of its periods and more
  second.send_to(port, lwr_measurement(901));
  settle();
  for (int k = 0; k < 5; ++k) cycle(*link);
  EXPECT_EQ(reflected_lwr(second.receive_all()), (std::vector<std::uint16_t>{901}));
}

// A stall of the loop itself (the host did not run it for longer than the loss limit) is no
// silence of the controller: its messages are waiting, the pin holds, the stranger's
// datagrams among them stay foreign, the count goes on.
TEST(DualArmLinkPin, AStallOfTheLoopKeepsThePin) {
  auto link = std::make_unique<DualArmLink>(link_config());
  ASSERT_EQ(link->open(), DualArmLinkStatus::kOk);
  const std::uint16_t port = link->iiwa_endpoint().bound_port();
  Peer sunrise;
  Peer stranger;
  sunrise.send_to(port, iiwa_message(60, SessionState::kMonitoringReady));
  settle();
  EXPECT_EQ(cycle_until_iiwa_reply(*link, sunrise), (std::vector<std::uint32_t>{60}));
  for (std::uint32_t k = 0; k < 6; ++k) {  // 30 ms of messages while the loop does not run
    stranger.send_to(port, iiwa_message(9'000 + k, SessionState::kMonitoringReady));
    sunrise.send_to(port, iiwa_message(61 + k, SessionState::kMonitoringReady));
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  cycle(*link);
  EXPECT_EQ(reflected_iiwa(sunrise.receive_all()), (std::vector<std::uint32_t>{61, 62, 63, 64, 65, 66}));
  EXPECT_TRUE(stranger.receive_all(5).empty());
  EXPECT_EQ(link->iiwa_endpoint().foreign_datagrams(), 6u);
  EXPECT_EQ(link->iiwa_endpoint().pins(), 1u);
  EXPECT_EQ(link->iiwa().resynchronizations(), 0u);
}

// ---- Time limits are times: refused at open() when they make no sense at the cell's period ---

TEST(DualArmLinkConfig, TimeLimitsShorterThanThePeriodAreRefusedNamingTheSetting) {
  DualArmLinkConfig config = link_config();
  config.timer_period_ns = 4'000'000;
  config.iiwa.lost_after_ns = 3'999'999;
  {
    DualArmLink link(config);
    EXPECT_EQ(link.open(), DualArmLinkStatus::kIiwaLossBelowPeriod);
    EXPECT_NE(std::string(link.config_reason(DualArmLinkStatus::kIiwaLossBelowPeriod)).find("iiwa.lost_after_ns"),
              std::string::npos);
  }
  config.iiwa.lost_after_ns = 4'000'000;  // one period: a loss at the first message missing
  config.lwr.lost_after_ns = 3'000'000;   // the sessions' default, below a 4 ms period
  {
    DualArmLink link(config);
    EXPECT_EQ(link.open(), DualArmLinkStatus::kLwrLossBelowPeriod);
    EXPECT_NE(std::string(to_string(DualArmLinkStatus::kLwrLossBelowPeriod)).find("lwr.lost_after_ns"),
              std::string::npos);
  }
  config.lwr.lost_after_ns = 12'000'000;
  config.fallback_after_ns = 2'000'000;
  EXPECT_EQ(DualArmLink(config).open(), DualArmLinkStatus::kBadFallback);
  config.fallback_after_ns = -1;
  EXPECT_EQ(DualArmLink(config).open(), DualArmLinkStatus::kBadFallback);
  EXPECT_NE(std::string(to_string(DualArmLinkStatus::kBadFallback)).find("fallback_after_ns"), std::string::npos);
  // A session's own setting: the session's reason, which names it.
  config.fallback_after_ns = 0;
  config.lwr.lost_after_ns = 0;
  {
    DualArmLink link(config);
    EXPECT_EQ(link.open(), DualArmLinkStatus::kBadLwrConfig);
    EXPECT_STREQ(link.config_reason(DualArmLinkStatus::kBadLwrConfig), "lost_after_ns not positive");
  }
  config.lwr.lost_after_ns = 12'000'000;
  config.iiwa.lost_after_ns = -4'000'000;
  {
    DualArmLink link(config);
    EXPECT_EQ(link.open(), DualArmLinkStatus::kBadIiwaConfig);
    EXPECT_STREQ(link.config_reason(DualArmLinkStatus::kBadIiwaConfig), "lost_after_ns not positive");
  }
  config.iiwa.lost_after_ns = 4'000'000;
  EXPECT_EQ(DualArmLink(config).open(), DualArmLinkStatus::kOk);
}

// The iiwa falls silent: the fallback timer (fallback_after_ns 0: iiwa.lost_after_ns) takes
// over after the configured 12 ms, not after a count of the iiwa's periods, whether the
// iiwa sends at 1, 2 or 4 ms; then it goes on ticking. (Counted in periods, as
// 3 periods were, it would have been 3, 6 and 12 ms.) The iiwa's last message clocks a
// cycle; the next cycle is the timer's, never before 12 ms of silence; after it, by at most
// one period plus the host's wake-up latency (real time on a shared machine: the bound
// asserted above the period is a generous 10 ms, the lower bound is exact).
TEST(DualArmLinkClock, TheFallbackTimerStartsAfterTheConfiguredSilenceAtEveryPeriod) {
  constexpr std::int64_t kLostAfter = 12'000'000;
  constexpr std::int64_t kWakeUpLatency = 10'000'000;
  for (const std::uint32_t period_ms : {1u, 2u, 4u}) {
    SCOPED_TRACE(testing::Message() << "iiwa sendPeriod " << period_ms << " ms");
    const std::int64_t period = static_cast<std::int64_t>(period_ms) * 1'000'000;
    DualArmLinkConfig config = link_config();
    config.timer_period_ns = period;
    config.iiwa.lost_after_ns = config.lwr.lost_after_ns = kLostAfter;
    auto link = std::make_unique<DualArmLink>(config);
    ASSERT_EQ(link->open(), DualArmLinkStatus::kOk);
    const std::uint16_t port = link->iiwa_endpoint().bound_port();
    Peer sunrise;
    sunrise.send_to(port, iiwa_message(7, SessionState::kMonitoringReady, 1, period_ms));
    CycleTick heard;
    cycle(*link, &heard);
    ASSERT_FALSE(heard.timer_driven);  // the message's own cycle
    ASSERT_EQ(link->cycle_period_ns(), period);
    CycleTick fallback;
    cycle(*link, &fallback);
    EXPECT_TRUE(fallback.timer_driven);
    const std::int64_t silence = fallback.now_ns - link->iiwa().joint_state().stamp_ns;
    EXPECT_GE(silence, kLostAfter);
    EXPECT_LE(silence, kLostAfter + period + kWakeUpLatency);
    EXPECT_TRUE(link->iiwa().connection_lost(fallback.now_ns + 1));
    CycleTick next;
    cycle(*link, &next);
    EXPECT_TRUE(next.timer_driven);  // and it goes on ticking while the iiwa is silent
    EXPECT_EQ(link->counters().timer_cycles, 2u);
  }
}

}  // namespace
}  // namespace concerto::fri
