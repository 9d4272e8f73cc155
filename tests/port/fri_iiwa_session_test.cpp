// The Sunrise FRI client contract (../shared/fri/WIRE.md section 1) of iiwa::Session: the
// SDK's own replies to the golden monitoring messages reproduced byte for byte, counters,
// receiveMultiplier, silence in IDLE, the mirror, the IPO position in COMMANDING_WAIT, the
// start from it and the step and limit guards in COMMANDING_ACTIVE, the fields each client
// command mode needs, stale and malformed datagrams, loss detection (and a restarted count
// after it), the multiplier's phase on the controller's counter, boolean outputs written
// only while the controller lists them, no NaN on the wire and no heap. Synthetic
// monitoring messages are encoded by the codec and fed as bytes.
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "fri/iiwa_codec.hpp"
#include "fri/iiwa_session.hpp"
#include "port/fri_golden.hpp"
#include "support/allocation_counter.hpp"
#include "support/shared_data.hpp"

namespace concerto::fri {
namespace {

using test::Bytes;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr std::int64_t kMs = 1'000'000;  // ns

iiwa::SessionConfig config() {
  iiwa::SessionConfig c;
  c.lower_limit.fill(-2.0);
  c.upper_limit.fill(2.0);
  c.max_step = 0.01;
  c.max_torque.fill(50.0);
  return c;
}

// Positions the synthetic controller reports: measured, commanded (the mirror source) and
// the interpolator's, all different so a reply taken from the wrong one shows. Product and
// sum are separate statements: clang's default -ffp-contract=on may fuse "a * b + c" where
// it folds a constant and not where it computes at run time, and the tests compare bits.
double tenth_of(std::size_t k) {
  const double tenth = 0.1 * static_cast<double>(k);
  return tenth;
}
double measured_at(std::size_t k) {
  const double tenth = tenth_of(k);
  return tenth + 0.003;
}
double commanded_at(std::size_t k) { return tenth_of(k); }
double ipo_at(std::size_t k) {
  const double tenth = tenth_of(k);
  return tenth - 0.02;
}

MonitoringMessage monitoring(std::uint32_t sequence, SessionState state,
                             ClientCommandMode mode = ClientCommandMode::kPosition, std::uint32_t multiplier = 1,
                             std::uint32_t period_ms = 1) {
  MonitoringMessage m;
  m.header = {kMonitoringMessageId, sequence, 0};
  m.has_monitor_data = true;
  MessageMonitorData& d = m.monitor_data;
  d.has_measured_joint_position = d.has_measured_torque = d.has_commanded_joint_position = true;
  d.has_external_torque = d.has_timestamp = true;
  for (std::size_t k = 0; k < kIiwaJointCount; ++k) {
    d.measured_joint_position[k] = measured_at(k);
    d.commanded_joint_position[k] = commanded_at(k);
    d.measured_torque[k] = 10.0 + static_cast<double>(k);
    d.external_torque[k] = -1.0 - static_cast<double>(k);
  }
  d.timestamp = {1000 + sequence / 1000, (sequence % 1000) * 1'000'000};
  m.has_connection_info = true;
  m.connection_info = {state, ConnectionQuality::kExcellent, true, period_ms, true, multiplier};
  if (state == SessionState::kCommandingWait || state == SessionState::kCommandingActive) {
    m.has_ipo_data = true;
    m.ipo_data.has_joint_position = true;
    for (std::size_t k = 0; k < kIiwaJointCount; ++k) m.ipo_data.joint_position[k] = ipo_at(k);
    m.ipo_data.has_client_command_mode = true;
    m.ipo_data.client_command_mode = mode;
    m.ipo_data.has_overlay_type = true;
    m.ipo_data.overlay_type = OverlayType::kJoint;
  }
  return m;
}

Bytes encoded(const MonitoringMessage& m) {
  Bytes out(kMaxDatagramSize);
  const EncodeResult r = encode_monitoring(m, out.data(), out.size());
  EXPECT_TRUE(r.ok()) << to_string(r.status);
  out.resize(r.size);
  return out;
}

Bytes encoded(const CommandMessage& c) {
  Bytes out(kMaxDatagramSize);
  const EncodeResult r = encode_command(c, out.data(), out.size());
  EXPECT_TRUE(r.ok()) << to_string(r.status);
  out.resize(r.size);
  return out;
}

// Through the bytes, as the transport delivers them.
iiwa::MessageNote feed(iiwa::Session& s, const MonitoringMessage& m, std::int64_t now_ns = 0) {
  const Bytes bytes = encoded(m);
  return s.on_datagram(bytes.data(), bytes.size(), now_ns);
}

iiwa::JointArray ipo_array() {
  iiwa::JointArray q{};
  for (std::size_t k = 0; k < kIiwaJointCount; ++k) q[k] = ipo_at(k);
  return q;
}

JointCommand<iiwa::kJoints> position_command(double q) {
  JointCommand<iiwa::kJoints> c;
  c.mode = CommandMode::kPosition;
  c.position.fill(q);
  return c;
}

JointCommand<iiwa::kJoints> position_command(const iiwa::JointArray& q) {
  JointCommand<iiwa::kJoints> c;
  c.mode = CommandMode::kPosition;
  c.position = q;
  return c;
}

// The reply as the controller receives it: encoded, then decoded by the codec.
CommandMessage on_the_wire(const CommandMessage& reply) {
  const Bytes bytes = encoded(reply);
  CommandMessage back;
  EXPECT_EQ(decode_command(bytes.data(), bytes.size(), back), DecodeStatus::kOk);
  return back;
}

void expect_positions(const iiwa::JointArray& actual, double (*expected)(std::size_t), const std::string& what) {
  for (std::size_t k = 0; k < kIiwaJointCount; ++k) EXPECT_EQ(actual[k], expected(k)) << what << " joint " << k;
}

// ---- The SDK's replies to its controller, reproduced --------------------------------------

// The golden file holds the controller's messages at sequence 1000 (MONITORING_WAIT) and
// 1025 (COMMANDING_ACTIVE) and the SDK's replies 0 (to 1000), 25 (to 1025) and 30 (to
// 1030, the joint sine overlay having moved joint 2). A session fed the same messages
// (the ones in between made from the golden ones) and the overlay's positions writes the
// same bytes.
TEST(IiwaSessionGolden, RepliesAsTheSdkReplied) {
  CONCERTO_REQUIRE_SHARED_FILE(path, test::kFriGoldenFile);
  const std::vector<test::GoldenDatagram> all = test::read_golden(path);
  const std::vector<test::GoldenDatagram> monitors = test::golden_of_kind(all, true);
  const std::vector<test::GoldenDatagram> replies = test::golden_of_kind(all, false);
  ASSERT_EQ(monitors.size(), 2u);
  ASSERT_EQ(replies.size(), 3u);
  MonitoringMessage waiting;
  MonitoringMessage active;
  ASSERT_EQ(decode_monitoring(monitors[0].bytes.data(), monitors[0].bytes.size(), waiting), DecodeStatus::kOk);
  ASSERT_EQ(decode_monitoring(monitors[1].bytes.data(), monitors[1].bytes.size(), active), DecodeStatus::kOk);
  ASSERT_EQ(waiting.header.sequence_counter, 1000u);
  ASSERT_EQ(active.header.sequence_counter, 1025u);
  CommandMessage golden_last;
  ASSERT_EQ(decode_command(replies[2].bytes.data(), replies[2].bytes.size(), golden_last), DecodeStatus::kOk);
  ASSERT_EQ(golden_last.header.reflected_sequence_counter, 1030u);

  iiwa::SessionConfig c = config();
  c.max_step = 1e-3;  // the overlay moves joint 2 by ~1e-8 rad: well inside
  iiwa::Session s(c);
  CommandMessage reply;
  const JointCommand<iiwa::kJoints> hold = position_command(active.ipo_data.joint_position);
  // The same bytes in, the first reply out.
  ASSERT_EQ(s.on_datagram(monitors[0].bytes.data(), monitors[0].bytes.size(), 0), iiwa::MessageNote::kReplyDue);
  ASSERT_EQ(s.make_reply(hold, reply), iiwa::ReplyNote::kMirrored);
  EXPECT_EQ(encoded(reply), replies[0].bytes);

  // 1001..1024: monitoring, then commanding wait; 1025 is the golden active message.
  for (std::uint32_t sequence = 1001; sequence <= 1030; ++sequence) {
    MonitoringMessage m = sequence < 1020 ? waiting : active;
    m.header.sequence_counter = sequence;
    if (sequence >= 1010 && sequence < 1020) m.connection_info.session_state = SessionState::kMonitoringReady;
    if (sequence >= 1020 && sequence < 1025) m.connection_info.session_state = SessionState::kCommandingWait;
    SCOPED_TRACE(sequence);
    const iiwa::MessageNote note =
        sequence == 1025 ? s.on_datagram(monitors[1].bytes.data(), monitors[1].bytes.size(), sequence)
                         : feed(s, m, sequence);
    ASSERT_EQ(note, iiwa::MessageNote::kReplyDue);
    const JointCommand<iiwa::kJoints> desired =
        sequence == 1030 ? position_command(golden_last.command_data.joint_position) : hold;
    const iiwa::ReplyNote reply_note = s.make_reply(desired, reply);
    if (sequence == 1025) {
      EXPECT_EQ(reply_note, iiwa::ReplyNote::kAsCommanded);
      EXPECT_EQ(encoded(reply), replies[1].bytes);
    }
    if (sequence == 1030) {
      EXPECT_EQ(reply_note, iiwa::ReplyNote::kAsCommanded);
      EXPECT_EQ(encoded(reply), replies[2].bytes);
    }
  }
  EXPECT_EQ(s.faults(), 0u);
  EXPECT_EQ(s.replies(), 31u);
}

// ---- Counters and when to reply -------------------------------------------------------------

TEST(IiwaSession, CountersStartAtZeroAdvanceByOneAndReflectTheController) {
  iiwa::Session s(config());
  CommandMessage reply;
  const std::uint32_t first = 0xFFFFFF00u;  // the controller's counter wraps on the way
  for (std::uint32_t i = 0; i < 600; ++i) {
    const std::uint32_t sequence = first + i;
    ASSERT_EQ(feed(s, monitoring(sequence, SessionState::kMonitoringReady), i * kMs), iiwa::MessageNote::kReplyDue)
        << i;
    ASSERT_EQ(s.make_reply(JointCommand<iiwa::kJoints>{}, reply), iiwa::ReplyNote::kMirrored);
    const CommandMessage wire = on_the_wire(reply);
    ASSERT_EQ(wire.header.message_identifier, kCommandMessageId);
    ASSERT_EQ(wire.header.sequence_counter, i);
    ASSERT_EQ(wire.header.reflected_sequence_counter, sequence);
  }
  EXPECT_EQ(s.replies(), 600u);
  EXPECT_EQ(s.stale_messages(), 0u);
  EXPECT_EQ(s.resynchronizations(), 0u);
}

TEST(IiwaSession, AnswersEveryReceiveMultiplierthMessage) {
  iiwa::Session s(config());
  CommandMessage reply;
  std::vector<std::uint32_t> reflected;
  for (std::uint32_t sequence = 1; sequence <= 12; ++sequence) {
    const iiwa::MessageNote note = feed(s, monitoring(sequence, SessionState::kMonitoringWait,
                                                    ClientCommandMode::kPosition, 3));
    EXPECT_EQ(note, sequence % 3 == 0 ? iiwa::MessageNote::kReplyDue : iiwa::MessageNote::kNoReplyDue) << sequence;
    if (s.make_reply(JointCommand<iiwa::kJoints>{}, reply) != iiwa::ReplyNote::kNotDue) {
      reflected.push_back(reply.header.reflected_sequence_counter);
      EXPECT_EQ(reply.header.sequence_counter, reflected.size() - 1);
    }
  }
  EXPECT_EQ(reflected, (std::vector<std::uint32_t>{3, 6, 9, 12}));
  EXPECT_EQ(s.receive_multiplier(), 3u);
  // A multiplier of 0 (or none) would mean never replying: the last valid one is kept.
  MonitoringMessage zero = monitoring(13, SessionState::kMonitoringWait, ClientCommandMode::kPosition, 0);
  EXPECT_EQ(feed(s, zero), iiwa::MessageNote::kNoReplyDue);
  EXPECT_EQ(s.receive_multiplier(), 3u);
  iiwa::Session fresh(config());
  zero.connection_info.has_receive_multiplier = false;
  EXPECT_EQ(feed(fresh, zero), iiwa::MessageNote::kReplyDue);  // default 1
}

TEST(IiwaSession, SendsNothingInIdle) {
  iiwa::Session s(config());
  CommandMessage reply;
  reply.header.sequence_counter = 0xABCD;  // a canary: make_reply must not touch it
  for (std::uint32_t sequence = 1; sequence <= 5; ++sequence) {
    EXPECT_EQ(feed(s, monitoring(sequence, SessionState::kIdle)), iiwa::MessageNote::kNoReplyDue);
    EXPECT_EQ(s.make_reply(position_command(0.0), reply), iiwa::ReplyNote::kNotDue);
    EXPECT_EQ(reply.header.sequence_counter, 0xABCDu);
    EXPECT_EQ(s.session_state(), SessionState::kIdle);
  }
  EXPECT_EQ(s.replies(), 0u);
  EXPECT_TRUE(s.joint_state().valid);  // measured values still reach the controller
  // Out of IDLE the first reply carries sequence counter 0: IDLE used none.
  EXPECT_EQ(feed(s, monitoring(6, SessionState::kMonitoringWait)), iiwa::MessageNote::kReplyDue);
  EXPECT_EQ(s.make_reply(position_command(0.0), reply), iiwa::ReplyNote::kMirrored);
  EXPECT_EQ(reply.header.sequence_counter, 0u);
  EXPECT_EQ(reply.header.reflected_sequence_counter, 6u);
  // A second make_reply for the same message is refused: one reply per message.
  EXPECT_EQ(s.make_reply(position_command(0.0), reply), iiwa::ReplyNote::kNotDue);
  EXPECT_EQ(s.replies(), 1u);
}

// ---- What each session state sends ----------------------------------------------------------

TEST(IiwaSession, MonitoringMirrorsTheCommandedPositionNotTheMeasuredOne) {
  iiwa::Session s(config());
  CommandMessage reply;
  for (const SessionState state : {SessionState::kMonitoringWait, SessionState::kMonitoringReady}) {
    ASSERT_EQ(feed(s, monitoring(static_cast<std::uint32_t>(state), state)), iiwa::MessageNote::kReplyDue);
    EXPECT_EQ(s.make_reply(position_command(1.5), reply), iiwa::ReplyNote::kMirrored);  // the command is ignored
    const CommandMessage wire = on_the_wire(reply);
    ASSERT_TRUE(wire.has_command_data && wire.command_data.has_joint_position);
    expect_positions(wire.command_data.joint_position, commanded_at, "mirror");
    EXPECT_FALSE(wire.command_data.has_joint_torque);
    EXPECT_FALSE(wire.command_data.has_cartesian_wrench_feed_forward);
    EXPECT_FALSE(s.commanding());
  }
}

TEST(IiwaSession, CommandingWaitSendsExactlyTheIpoPosition) {
  iiwa::Session s(config());
  CommandMessage reply;
  for (std::uint32_t sequence = 1000; sequence < 1020; ++sequence) {
    ASSERT_EQ(feed(s, monitoring(sequence, SessionState::kCommandingWait)), iiwa::MessageNote::kReplyDue);
    EXPECT_EQ(s.make_reply(position_command(0.7), reply), iiwa::ReplyNote::kIpoPosition);
    const CommandMessage wire = on_the_wire(reply);
    expect_positions(wire.command_data.joint_position, ipo_at, "COMMANDING_WAIT");
    EXPECT_EQ(encoded(reply).size(), 78u) << "position only";  // WIRE.md: 78 bytes (2-byte varints below)
  }
  EXPECT_EQ(s.faults(), 0u);
  EXPECT_TRUE(s.has_ipo_position());
  expect_positions(s.ipo_position(), ipo_at, "ipo_position()");
}

TEST(IiwaSession, CommandingActiveStartsFromTheIpoPositionAndNeverJumps) {
  iiwa::Session s(config());  // max_step 0.01 rad
  CommandMessage reply;
  std::uint32_t sequence = 200;
  ASSERT_EQ(feed(s, monitoring(sequence++, SessionState::kCommandingWait)), iiwa::MessageNote::kReplyDue);
  ASSERT_EQ(s.make_reply(position_command(0.5), reply), iiwa::ReplyNote::kIpoPosition);
  // The controller asks for 0.5 rad on every joint at once; the first active reply starts
  // at the IPO position and each later one moves 0.01 rad until the target is reached.
  iiwa::JointArray previous = s.last_sent_position();
  expect_positions(previous, ipo_at, "last WAIT reply");
  int clamped = 0;
  int expected_clamped = 0;  // replies where some joint is still more than a step away
  for (int i = 0; i < 120; ++i) {
    ASSERT_EQ(feed(s, monitoring(sequence++, SessionState::kCommandingActive)), iiwa::MessageNote::kReplyDue);
    const iiwa::ReplyNote note = s.make_reply(position_command(0.5), reply);
    const CommandMessage wire = on_the_wire(reply);
    for (std::size_t k = 0; k < kIiwaJointCount; ++k) {
      const double step = wire.command_data.joint_position[k] - previous[k];
      ASSERT_LE(std::abs(step), 0.01) << "reply " << i << " joint " << k;
      const double expected = std::abs(0.5 - previous[k]) > 0.01 ? previous[k] + std::copysign(0.01, 0.5 - previous[k])
                                                                  : 0.5;
      ASSERT_NEAR(wire.command_data.joint_position[k], expected, 1e-15) << "reply " << i << " joint " << k;
    }
    if (note == iiwa::ReplyNote::kStepClamped) ++clamped;
    bool far = false;
    for (double q : previous) far = far || std::abs(0.5 - q) > 0.01;
    expected_clamped += far ? 1 : 0;
    previous = wire.command_data.joint_position;
    EXPECT_TRUE(s.commanding());
  }
  // Joint 0 starts farthest away: 0.52 rad, 52 steps of 0.01 (51 clamped and an exact
  // last one, or 52 clamped and a rounding-sized last one).
  EXPECT_EQ(clamped, expected_clamped);
  EXPECT_GE(clamped, 51);
  EXPECT_LE(clamped, 52);
  const auto faults = static_cast<std::uint32_t>(clamped);
  EXPECT_EQ(s.faults(), faults);
  for (double q : previous) EXPECT_EQ(q, 0.5);  // the last step lands on the target exactly
  // Within the step, the command passes unchanged.
  ASSERT_EQ(feed(s, monitoring(sequence++, SessionState::kCommandingActive)), iiwa::MessageNote::kReplyDue);
  EXPECT_EQ(s.make_reply(position_command(0.505), reply), iiwa::ReplyNote::kAsCommanded);
  EXPECT_EQ(reply.command_data.joint_position[6], 0.505);
  // No position command (the controller in kNone): the last position is held, no fault.
  ASSERT_EQ(feed(s, monitoring(sequence++, SessionState::kCommandingActive)), iiwa::MessageNote::kReplyDue);
  EXPECT_EQ(s.make_reply(JointCommand<iiwa::kJoints>{}, reply), iiwa::ReplyNote::kHeld);
  EXPECT_EQ(reply.command_data.joint_position[3], 0.505);
  EXPECT_EQ(s.faults(), faults);
}

TEST(IiwaSession, LeavingCommandingRestartsFromTheNewIpoPosition) {
  iiwa::Session s(config());
  CommandMessage reply;
  ASSERT_EQ(feed(s, monitoring(1, SessionState::kCommandingActive)), iiwa::MessageNote::kReplyDue);
  ASSERT_EQ(s.make_reply(position_command(0.3), reply), iiwa::ReplyNote::kStepClamped);
  ASSERT_EQ(feed(s, monitoring(2, SessionState::kMonitoringReady)), iiwa::MessageNote::kReplyDue);
  EXPECT_EQ(s.make_reply(position_command(0.3), reply), iiwa::ReplyNote::kMirrored);
  EXPECT_FALSE(s.commanding());
  MonitoringMessage moved = monitoring(3, SessionState::kCommandingActive);
  moved.ipo_data.joint_position.fill(1.0);
  ASSERT_EQ(feed(s, moved), iiwa::MessageNote::kReplyDue);
  EXPECT_EQ(s.make_reply(position_command(0.3), reply), iiwa::ReplyNote::kStepClamped);
  for (double q : reply.command_data.joint_position) {
    EXPECT_NEAR(q, 0.99, 1e-15);  // from 1.0, not from 0.3
    EXPECT_LE(1.0 - q, 0.01);     // the step as the robot computes it, rounding included
  }
}

TEST(IiwaSession, JointLimitGuardClampsAndNeverPushesFurtherOut) {
  iiwa::SessionConfig c = config();
  c.max_step = 10.0;  // only the limit guard here
  iiwa::Session s(c);
  CommandMessage reply;
  ASSERT_EQ(feed(s, monitoring(1, SessionState::kCommandingActive)), iiwa::MessageNote::kReplyDue);
  EXPECT_EQ(s.make_reply(position_command(3.0), reply), iiwa::ReplyNote::kLimitClamped);
  for (double q : reply.command_data.joint_position) EXPECT_EQ(q, 2.0);
  ASSERT_EQ(feed(s, monitoring(2, SessionState::kCommandingActive)), iiwa::MessageNote::kReplyDue);
  EXPECT_EQ(s.make_reply(position_command(-7.0), reply), iiwa::ReplyNote::kLimitClamped);
  for (double q : reply.command_data.joint_position) EXPECT_EQ(q, -2.0);
  EXPECT_EQ(s.faults(), 2u);

  // The robot's own IPO position beyond the upper limit: commanding starts there (no jump
  // onto the limit), may not go further out, may come back.
  iiwa::SessionConfig tight = config();  // max_step 0.01
  tight.upper_limit.fill(0.25);
  iiwa::Session t(tight);
  MonitoringMessage beyond = monitoring(1, SessionState::kCommandingActive);
  beyond.ipo_data.joint_position.fill(0.3);
  ASSERT_EQ(feed(t, beyond), iiwa::MessageNote::kReplyDue);
  EXPECT_EQ(t.make_reply(position_command(0.4), reply), iiwa::ReplyNote::kLimitClamped);
  for (double q : reply.command_data.joint_position) EXPECT_EQ(q, 0.3);
  beyond.header.sequence_counter = 2;
  ASSERT_EQ(feed(t, beyond), iiwa::MessageNote::kReplyDue);
  EXPECT_EQ(t.make_reply(position_command(0.295), reply), iiwa::ReplyNote::kAsCommanded);
  for (double q : reply.command_data.joint_position) EXPECT_EQ(q, 0.295);
  // The same below the lower limit.
  iiwa::SessionConfig low = config();
  low.lower_limit.fill(-0.25);
  iiwa::Session u(low);
  beyond.ipo_data.joint_position.fill(-0.3);
  ASSERT_EQ(feed(u, beyond), iiwa::MessageNote::kReplyDue);
  EXPECT_EQ(u.make_reply(position_command(-0.4), reply), iiwa::ReplyNote::kLimitClamped);
  for (double q : reply.command_data.joint_position) EXPECT_EQ(q, -0.3);
}

TEST(IiwaSession, NoNanOrInfinityEverReachesTheWire) {
  iiwa::Session s(config());
  CommandMessage reply;
  ASSERT_EQ(feed(s, monitoring(1, SessionState::kCommandingActive)), iiwa::MessageNote::kReplyDue);
  ASSERT_EQ(s.make_reply(position_command(ipo_array()), reply), iiwa::ReplyNote::kAsCommanded);
  const iiwa::JointArray held = s.last_sent_position();
  for (const double bad : {kNaN, kInf, -kInf}) {
    JointCommand<iiwa::kJoints> c = position_command(held);
    c.position[4] = bad;
    ASSERT_EQ(feed(s, monitoring(s.replies() + 1, SessionState::kCommandingActive)), iiwa::MessageNote::kReplyDue);
    EXPECT_EQ(s.make_reply(c, reply), iiwa::ReplyNote::kNotFinite);
    const CommandMessage wire = on_the_wire(reply);
    EXPECT_EQ(wire.command_data.joint_position, held);  // every joint held, not only joint 4
  }
  EXPECT_EQ(s.faults(), 3u);
  // A NaN where the reply would come from (the IPO position, the mirror) is no reply at all.
  const std::uint32_t replies = s.replies();
  MonitoringMessage nan_ipo = monitoring(100, SessionState::kCommandingActive);
  nan_ipo.ipo_data.joint_position[2] = kNaN;
  EXPECT_EQ(feed(s, nan_ipo), iiwa::MessageNote::kIncomplete);
  EXPECT_EQ(s.make_reply(position_command(held), reply), iiwa::ReplyNote::kNotDue);
  MonitoringMessage inf_mirror = monitoring(101, SessionState::kMonitoringReady);
  inf_mirror.monitor_data.commanded_joint_position[0] = kInf;
  EXPECT_EQ(feed(s, inf_mirror), iiwa::MessageNote::kIncomplete);
  EXPECT_EQ(s.make_reply(position_command(held), reply), iiwa::ReplyNote::kNotDue);
  EXPECT_EQ(s.replies(), replies);
  EXPECT_EQ(s.incomplete_messages(), 2u);
}

TEST(IiwaSession, MessagesLackingWhatTheStateNeedsGetNoReply) {
  iiwa::Session s(config());
  CommandMessage reply;
  MonitoringMessage no_ipo = monitoring(1, SessionState::kCommandingWait);
  no_ipo.has_ipo_data = false;
  EXPECT_EQ(feed(s, no_ipo), iiwa::MessageNote::kIncomplete);
  MonitoringMessage no_mirror = monitoring(2, SessionState::kMonitoringWait);
  no_mirror.monitor_data.has_commanded_joint_position = false;
  EXPECT_EQ(feed(s, no_mirror), iiwa::MessageNote::kIncomplete);
  MonitoringMessage no_connection = monitoring(3, SessionState::kMonitoringWait);
  no_connection.has_connection_info = false;
  EXPECT_EQ(feed(s, no_connection), iiwa::MessageNote::kIncomplete);
  MonitoringMessage unknown_state = monitoring(4, static_cast<SessionState>(9));
  EXPECT_EQ(feed(s, unknown_state), iiwa::MessageNote::kIncomplete);
  EXPECT_EQ(s.make_reply(position_command(0.0), reply), iiwa::ReplyNote::kNotDue);
  EXPECT_EQ(s.incomplete_messages(), 4u);
  EXPECT_EQ(s.replies(), 0u);
}

// ---- Client command modes: every field the mode needs ------------------------------------

TEST(IiwaSession, TorqueAndWrenchModesCarryTheirFields) {
  CommandMessage reply;
  {  // TORQUE: zero torque while waiting, the controller's (clamped) torque when active.
    iiwa::Session s(config());  // max_torque 50 Nm
    ASSERT_EQ(feed(s, monitoring(1000, SessionState::kCommandingWait, ClientCommandMode::kTorque)),
              iiwa::MessageNote::kReplyDue);
    JointCommand<iiwa::kJoints> c = position_command(s.ipo_position());
    c.torque = {1.0, -2.0, 3.0, -4.0, 5.0, -6.0, 7.0};
    ASSERT_EQ(s.make_reply(c, reply), iiwa::ReplyNote::kIpoPosition);
    CommandMessage wire = on_the_wire(reply);
    ASSERT_TRUE(wire.command_data.has_joint_position && wire.command_data.has_joint_torque);
    for (double t : wire.command_data.joint_torque) EXPECT_EQ(t, 0.0);
    EXPECT_EQ(encoded(reply).size(), 144u);  // WIRE.md: position + torque
    ASSERT_EQ(feed(s, monitoring(1001, SessionState::kCommandingActive, ClientCommandMode::kTorque)),
              iiwa::MessageNote::kReplyDue);
    ASSERT_EQ(s.make_reply(c, reply), iiwa::ReplyNote::kAsCommanded);
    wire = on_the_wire(reply);
    EXPECT_EQ(wire.command_data.joint_torque, c.torque);
    expect_positions(wire.command_data.joint_position, ipo_at, "TORQUE position");
    c.torque[5] = 80.0;
    ASSERT_EQ(feed(s, monitoring(1002, SessionState::kCommandingActive, ClientCommandMode::kTorque)),
              iiwa::MessageNote::kReplyDue);
    ASSERT_EQ(s.make_reply(c, reply), iiwa::ReplyNote::kTorqueClamped);
    EXPECT_EQ(reply.command_data.joint_torque[5], 50.0);
    EXPECT_EQ(reply.command_data.joint_torque[6], 7.0);
    // A torque set point (CommandMode kTorque): the position is held, the torque sent.
    JointCommand<iiwa::kJoints> torque_only;
    torque_only.mode = CommandMode::kTorque;
    torque_only.torque.fill(-3.0);
    ASSERT_EQ(feed(s, monitoring(1003, SessionState::kCommandingActive, ClientCommandMode::kTorque)),
              iiwa::MessageNote::kReplyDue);
    ASSERT_EQ(s.make_reply(torque_only, reply), iiwa::ReplyNote::kHeld);
    for (double t : reply.command_data.joint_torque) EXPECT_EQ(t, -3.0);
    expect_positions(reply.command_data.joint_position, ipo_at, "held under a torque set point");
    // A NaN torque: zero torque, position held.
    torque_only.torque[1] = kNaN;
    ASSERT_EQ(feed(s, monitoring(1004, SessionState::kCommandingActive, ClientCommandMode::kTorque)),
              iiwa::MessageNote::kReplyDue);
    ASSERT_EQ(s.make_reply(torque_only, reply), iiwa::ReplyNote::kNotFinite);
    ASSERT_TRUE(reply.command_data.has_joint_torque);
    for (double t : reply.command_data.joint_torque) EXPECT_EQ(t, 0.0);
  }
  {  // WRENCH: a six-element wrench in every commanding reply.
    iiwa::Session s(config());
    for (const SessionState state : {SessionState::kCommandingWait, SessionState::kCommandingActive}) {
      ASSERT_EQ(feed(s, monitoring(1000 + static_cast<std::uint32_t>(state), state, ClientCommandMode::kWrench)),
                iiwa::MessageNote::kReplyDue);
      (void)s.make_reply(position_command(s.ipo_position()), reply);
      const CommandMessage wire = on_the_wire(reply);
      ASSERT_TRUE(wire.command_data.has_joint_position);
      ASSERT_TRUE(wire.command_data.has_cartesian_wrench_feed_forward);
      EXPECT_EQ(wire.command_data.cartesian_wrench_feed_forward.element_count, 6u);
      EXPECT_FALSE(wire.command_data.has_joint_torque);
      EXPECT_EQ(encoded(reply).size(), 130u);  // WIRE.md: position + wrench
    }
  }
  {  // POSITION: the joint position alone.
    iiwa::Session s(config());
    ASSERT_EQ(feed(s, monitoring(1000, SessionState::kCommandingActive, ClientCommandMode::kPosition)),
              iiwa::MessageNote::kReplyDue);
    JointCommand<iiwa::kJoints> c = position_command(s.ipo_position());
    c.torque.fill(5.0);  // feed-forward the POSITION mode has no field for
    (void)s.make_reply(c, reply);
    EXPECT_FALSE(reply.command_data.has_joint_torque);
    EXPECT_FALSE(reply.command_data.has_cartesian_wrench_feed_forward);
    EXPECT_EQ(encoded(reply).size(), 78u);
  }
}

// ---- What reaches the controller ----------------------------------------------------------

TEST(IiwaSession, ExposesTheMeasuredStateToTheController) {
  iiwa::Session s(config());
  EXPECT_FALSE(s.joint_state().valid);
  EXPECT_EQ(s.joint_state().check(0, kMs), SampleStatus::kInvalid);
  ASSERT_EQ(feed(s, monitoring(4321, SessionState::kCommandingActive, ClientCommandMode::kTorque, 2, 5), 77 * kMs),
            iiwa::MessageNote::kNoReplyDue);  // the first of two
  const JointState<iiwa::kJoints>& q = s.joint_state();
  EXPECT_TRUE(q.valid);
  EXPECT_EQ(q.stamp_ns, 77 * kMs);
  EXPECT_TRUE(q.has(kJointPosition) && q.has(kJointTorque) && q.has(kJointExternalTorque));
  EXPECT_FALSE(q.has(kJointVelocity));  // FRI sends none
  for (std::size_t k = 0; k < kIiwaJointCount; ++k) {
    EXPECT_EQ(q.position[k], measured_at(k));
    EXPECT_EQ(q.torque[k], 10.0 + static_cast<double>(k));
    EXPECT_EQ(q.external_torque[k], -1.0 - static_cast<double>(k));
  }
  // The robot's own commanded position, where the controller (re)starts its commands: the
  // interpolator's (IPO) position, the one COMMANDING_ACTIVE replies continue from.
  ASSERT_TRUE(q.has(kJointCommandedPosition));
  for (std::size_t k = 0; k < kIiwaJointCount; ++k) EXPECT_EQ(q.commanded_position[k], ipo_at(k));
  EXPECT_EQ(q.check(78 * kMs, 5 * kMs), SampleStatus::kOk);
  EXPECT_EQ(s.session_state(), SessionState::kCommandingActive);
  EXPECT_EQ(s.quality(), ConnectionQuality::kExcellent);
  EXPECT_EQ(s.client_command_mode(), ClientCommandMode::kTorque);
  EXPECT_EQ(s.send_period_ms(), 5u);
  EXPECT_EQ(s.receive_multiplier(), 2u);
  ASSERT_TRUE(s.has_controller_time());
  EXPECT_EQ(s.controller_time().sec, 1004u);
  EXPECT_EQ(s.controller_time().nanosec, 321'000'000u);

  // Without torques the fields say so; without measured positions the sample is invalid.
  MonitoringMessage partial = monitoring(4322, SessionState::kMonitoringReady);
  partial.monitor_data.has_measured_torque = false;
  partial.monitor_data.has_external_torque = false;
  partial.monitor_data.measured_joint_position[0] = kNaN;
  (void)feed(s, partial, 80 * kMs);
  EXPECT_FALSE(s.joint_state().has(kJointTorque));
  EXPECT_FALSE(s.joint_state().has(kJointExternalTorque));
  EXPECT_EQ(s.joint_state().check(80 * kMs, kMs), SampleStatus::kNotFinite);  // the controller's own check
  // Without IPO data (outside the commanding states), the monitoring message's commanded
  // position stands in; without either, the sample says it has none.
  partial.monitor_data.measured_joint_position[0] = 0.0;
  partial.header.sequence_counter = 4324;
  (void)feed(s, partial, 82 * kMs);
  ASSERT_TRUE(s.joint_state().has(kJointCommandedPosition));
  for (std::size_t k = 0; k < kIiwaJointCount; ++k) EXPECT_EQ(s.joint_state().commanded_position[k], commanded_at(k));
  partial.monitor_data.has_commanded_joint_position = false;
  partial.header.sequence_counter = 4325;
  (void)feed(s, partial, 83 * kMs);
  EXPECT_FALSE(s.joint_state().has(kJointCommandedPosition));
  partial.monitor_data.has_commanded_joint_position = true;
  partial.monitor_data.measured_joint_position[0] = kNaN;
  partial.header.sequence_counter = 4326;
  partial.header.sequence_counter = 4327;
  partial.monitor_data.has_measured_joint_position = false;
  (void)feed(s, partial, 84 * kMs);
  EXPECT_EQ(s.joint_state().check(84 * kMs, kMs), SampleStatus::kInvalid);
}

// ---- The network's faults ------------------------------------------------------------------

TEST(IiwaSession, DuplicatesAndReorderedMessagesAreIgnored) {
  iiwa::Session s(config());
  CommandMessage reply;
  ASSERT_EQ(feed(s, monitoring(500, SessionState::kMonitoringReady), 1), iiwa::MessageNote::kReplyDue);
  ASSERT_EQ(s.make_reply(JointCommand<iiwa::kJoints>{}, reply), iiwa::ReplyNote::kMirrored);
  MonitoringMessage old = monitoring(500, SessionState::kMonitoringReady);
  old.monitor_data.measured_joint_position.fill(9.0);
  EXPECT_EQ(feed(s, old, 2), iiwa::MessageNote::kStale);  // a duplicate
  old.header.sequence_counter = 499;
  EXPECT_EQ(feed(s, old, 3), iiwa::MessageNote::kStale);  // arrived after its successor
  old.header.sequence_counter = 500 - iiwa::Session::kReorderWindow;
  EXPECT_EQ(feed(s, old, 4), iiwa::MessageNote::kStale);
  EXPECT_EQ(s.make_reply(JointCommand<iiwa::kJoints>{}, reply), iiwa::ReplyNote::kNotDue);
  EXPECT_EQ(s.stale_messages(), 3u);
  EXPECT_EQ(s.joint_state().position[0], measured_at(0));  // nothing of them used
  EXPECT_EQ(s.joint_state().stamp_ns, 1);
  // A gap (lost messages) is normal; far behind is a controller that restarted its count.
  EXPECT_EQ(feed(s, monitoring(510, SessionState::kMonitoringReady), 5), iiwa::MessageNote::kReplyDue);
  EXPECT_EQ(feed(s, monitoring(3, SessionState::kMonitoringReady), 6), iiwa::MessageNote::kReplyDue);
  EXPECT_EQ(s.resynchronizations(), 1u);
  ASSERT_EQ(s.make_reply(JointCommand<iiwa::kJoints>{}, reply), iiwa::ReplyNote::kMirrored);
  EXPECT_EQ(reply.header.reflected_sequence_counter, 3u);
  EXPECT_EQ(reply.header.sequence_counter, 1u);  // the own counter goes on
}

TEST(IiwaSession, MalformedDatagramsAreCountedAndChangeNothing) {
  iiwa::Session s(config());
  ASSERT_EQ(feed(s, monitoring(7, SessionState::kMonitoringReady), 1), iiwa::MessageNote::kReplyDue);
  Bytes bytes = encoded(monitoring(8, SessionState::kCommandingActive));
  bytes.resize(bytes.size() - 3);  // truncated
  EXPECT_EQ(s.on_datagram(bytes.data(), bytes.size(), 2), iiwa::MessageNote::kMalformed);
  EXPECT_EQ(s.last_decode_status(), DecodeStatus::kOverlongLength);  // ipoData's length runs past the end
  CommandMessage command;
  command.header = {kCommandMessageId, 1, 2};
  const Bytes wrong_kind = encoded(command);
  EXPECT_EQ(s.on_datagram(wrong_kind.data(), wrong_kind.size(), 3), iiwa::MessageNote::kMalformed);
  EXPECT_EQ(s.last_decode_status(), DecodeStatus::kWrongMessageId);
  EXPECT_EQ(s.malformed_datagrams(), 2u);
  EXPECT_EQ(s.session_state(), SessionState::kMonitoringReady);
  EXPECT_EQ(s.joint_state().stamp_ns, 1);
  // The reply due to message 7 is still due, and still answers 7.
  CommandMessage reply;
  ASSERT_EQ(s.make_reply(JointCommand<iiwa::kJoints>{}, reply), iiwa::ReplyNote::kMirrored);
  EXPECT_EQ(reply.header.reflected_sequence_counter, 7u);
}

// After the connection-loss silence the controller may have restarted, counting anew: a
// counter a few behind the last one is a new session, not a reordered datagram.
TEST(IiwaSession, AfterTheLossSilenceACounterBehindStartsANewSession) {
  iiwa::Session s(config());  // lost after the default 3 ms
  CommandMessage reply;
  ASSERT_EQ(feed(s, monitoring(40, SessionState::kMonitoringReady), 10 * kMs), iiwa::MessageNote::kReplyDue);
  EXPECT_EQ(feed(s, monitoring(38, SessionState::kMonitoringReady), 12 * kMs), iiwa::MessageNote::kStale);
  ASSERT_EQ(feed(s, monitoring(5, SessionState::kMonitoringReady), 14 * kMs), iiwa::MessageNote::kReplyDue);
  ASSERT_EQ(s.make_reply(JointCommand<iiwa::kJoints>{}, reply), iiwa::ReplyNote::kMirrored);
  EXPECT_EQ(reply.header.reflected_sequence_counter, 5u);
  EXPECT_EQ(s.stale_messages(), 1u);
  EXPECT_EQ(feed(s, monitoring(4, SessionState::kMonitoringReady), 15 * kMs), iiwa::MessageNote::kStale);  // and then counts on
  EXPECT_EQ(s.resynchronizations(), 1u);
  // A counter ahead after the silence (the loop stalled, the controller went on) keeps the
  // multiplier's phase: 2 due messages apart whatever the gap.
  iiwa::Session p(config());
  const auto message = [](std::uint32_t sequence) {
    return monitoring(sequence, SessionState::kMonitoringReady, ClientCommandMode::kPosition, 2);
  };
  EXPECT_EQ(feed(p, message(1), 0), iiwa::MessageNote::kNoReplyDue);
  EXPECT_EQ(feed(p, message(2), 1 * kMs), iiwa::MessageNote::kReplyDue);
  EXPECT_EQ(feed(p, message(3), 40 * kMs), iiwa::MessageNote::kNoReplyDue);
  EXPECT_EQ(feed(p, message(4), 40 * kMs), iiwa::MessageNote::kReplyDue);
  EXPECT_EQ(p.resynchronizations(), 0u);
}

TEST(IiwaSession, ConnectionLossAfterTheConfiguredTime) {
  iiwa::SessionConfig c = config();
  c.lost_after_ns = 15 * kMs;
  iiwa::Session s(c);
  EXPECT_TRUE(s.connection_lost(0));  // nothing received yet
  ASSERT_EQ(feed(s, monitoring(1, SessionState::kMonitoringReady, ClientCommandMode::kPosition, 1, 5), 100 * kMs),
            iiwa::MessageNote::kReplyDue);
  EXPECT_FALSE(s.connection_lost(100 * kMs));
  EXPECT_FALSE(s.connection_lost(115 * kMs));  // 15 ms: not yet
  EXPECT_TRUE(s.connection_lost(115 * kMs + 1));
  // Stale or malformed datagrams do not count as the controller being there.
  EXPECT_EQ(feed(s, monitoring(1, SessionState::kMonitoringReady), 114 * kMs), iiwa::MessageNote::kStale);
  EXPECT_TRUE(s.connection_lost(116 * kMs));
  // A fresh message restores it.
  ASSERT_EQ(feed(s, monitoring(2, SessionState::kMonitoringReady, ClientCommandMode::kPosition, 1, 5), 130 * kMs),
            iiwa::MessageNote::kReplyDue);
  EXPECT_FALSE(s.connection_lost(131 * kMs));
}

// The loss limit is a time, not a count of the controller's send periods: the same 10 ms
// at a sendPeriod of 1, 2 and 4 ms (and 4 ms x receiveMultiplier 2). A client that checks
// at each of its periods after the last message declares the loss at the first check past
// 10 ms: within one period of the configured time, whatever the period. (Counted in
// periods, 10 ms would have been 10, 20 and 40 ms.)
TEST(IiwaSession, LossFollowsTheConfiguredTimeAtEveryPeriod) {
  constexpr std::int64_t kLostAfter = 10 * kMs;
  struct Clock {
    std::uint32_t send_period_ms;
    std::uint32_t multiplier;
  };
  for (const Clock clock : {Clock{1, 1}, Clock{2, 1}, Clock{4, 1}, Clock{4, 2}}) {
    SCOPED_TRACE(testing::Message() << "sendPeriod " << clock.send_period_ms << " ms x " << clock.multiplier);
    iiwa::SessionConfig c = config();
    c.lost_after_ns = kLostAfter;
    iiwa::Session s(c);
    const std::int64_t period = static_cast<std::int64_t>(clock.send_period_ms) * kMs;
    std::int64_t last = 0;
    for (std::uint32_t k = 0; k < 20; ++k) {  // 20 messages on the controller's clock, then silence
      last = 50 * kMs + static_cast<std::int64_t>(k) * period;
      (void)feed(s, monitoring(k + 1, SessionState::kMonitoringReady, ClientCommandMode::kPosition, clock.multiplier,
                               clock.send_period_ms),
                 last);
      ASSERT_FALSE(s.connection_lost(last + period)) << "message " << k;  // the next is not late yet
    }
    ASSERT_EQ(s.send_period_ms(), clock.send_period_ms);
    EXPECT_FALSE(s.connection_lost(last + kLostAfter));
    EXPECT_TRUE(s.connection_lost(last + kLostAfter + 1));
    std::int64_t declared = last;
    while (!s.connection_lost(declared)) declared += period;  // the client's checks, one a period
    EXPECT_GT(declared - last, kLostAfter);
    EXPECT_LE(declared - last, kLostAfter + period);
  }
}

// ---- Seeded random sessions: the invariants hold whatever the controller does --------------

TEST(IiwaSession, RandomSessionsKeepEveryInvariant) {
  std::mt19937_64 rng(20240606);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::uniform_int_distribution<int> pick(0, 99);
  const iiwa::SessionConfig c = config();
  int active_replies = 0;
  for (int run = 0; run < 20; ++run) {
    iiwa::Session s(c);
    CommandMessage reply;
    std::uint32_t sequence = static_cast<std::uint32_t>(rng());
    SessionState state = SessionState::kMonitoringWait;
    iiwa::JointArray ipo{};
    for (auto& q : ipo) q = 2.5 * unit(rng);  // sometimes beyond the +-2 rad limits
    iiwa::JointArray previous{};
    bool was_active = false;
    std::uint32_t own = 0;
    for (int i = 0; i < 500; ++i) {
      if (pick(rng) < 5) state = static_cast<SessionState>(pick(rng) % 5);
      if (state != SessionState::kCommandingActive && pick(rng) < 10) {
        for (auto& q : ipo) q = std::clamp(q + 0.1 * unit(rng), -2.5, 2.5);  // the robot moved on its own
      }
      MonitoringMessage m = monitoring(sequence, state);
      m.ipo_data.joint_position = ipo;
      m.monitor_data.commanded_joint_position = ipo;
      sequence += pick(rng) < 10 ? 3u : 1u;  // some lost
      const iiwa::MessageNote note = feed(s, m, i * kMs);
      ASSERT_EQ(note, state == SessionState::kIdle ? iiwa::MessageNote::kNoReplyDue : iiwa::MessageNote::kReplyDue);
      JointCommand<iiwa::kJoints> desired = position_command(0.0);
      for (auto& q : desired.position) q = pick(rng) < 50 ? 3.0 * unit(rng) : s.last_sent_position()[0];
      if (pick(rng) < 3) desired.position[static_cast<std::size_t>(pick(rng) % 7)] = kNaN;
      if (pick(rng) < 3) desired.mode = CommandMode::kNone;
      const iiwa::ReplyNote reply_note = s.make_reply(desired, reply);
      if (state == SessionState::kIdle) {
        ASSERT_EQ(reply_note, iiwa::ReplyNote::kNotDue);
        was_active = false;
        continue;
      }
      const CommandMessage wire = on_the_wire(reply);
      ASSERT_EQ(wire.header.sequence_counter, own++);
      ASSERT_EQ(wire.header.reflected_sequence_counter, m.header.sequence_counter);
      const iiwa::JointArray& sent = wire.command_data.joint_position;
      for (std::size_t k = 0; k < kIiwaJointCount; ++k) {
        ASSERT_TRUE(std::isfinite(sent[k]));
        if (state != SessionState::kCommandingActive) {
          ASSERT_EQ(sent[k], ipo[k]) << "run " << run << " message " << i;
        } else {
          const double from = was_active ? previous[k] : ipo[k];
          ASSERT_LE(std::abs(sent[k] - from), c.max_step) << "run " << run << " message " << i;
          // Inside the limits, or no further out than where it already was.
          ASSERT_LE(sent[k], std::max(c.upper_limit[k], from));
          ASSERT_GE(sent[k], std::min(c.lower_limit[k], from));
        }
      }
      if (state == SessionState::kCommandingActive) ++active_replies;
      was_active = state == SessionState::kCommandingActive;
      previous = sent;
    }
  }
  EXPECT_GT(active_replies, 1000);  // the walk spent real time commanding
}

TEST(IiwaSessionConfig, ValidatesEveryField) {
  EXPECT_EQ(validate(config()), iiwa::ConfigStatus::kOk);
  iiwa::SessionConfig c = config();
  c.lower_limit[3] = 2.5;
  EXPECT_EQ(validate(c), iiwa::ConfigStatus::kBadLimits);
  c = config();
  c.upper_limit[0] = kNaN;
  EXPECT_EQ(validate(c), iiwa::ConfigStatus::kBadLimits);
  c = config();
  c.max_step = 0.0;
  EXPECT_EQ(validate(c), iiwa::ConfigStatus::kBadStep);
  c.max_step = kInf;
  EXPECT_EQ(validate(c), iiwa::ConfigStatus::kBadStep);
  c = config();
  c.max_torque[6] = -1.0;
  EXPECT_EQ(validate(c), iiwa::ConfigStatus::kBadTorque);
  c = config();
  c.lost_after_ns = 0;
  EXPECT_EQ(validate(c), iiwa::ConfigStatus::kBadLossTime);
  c.lost_after_ns = -1;
  EXPECT_EQ(validate(c), iiwa::ConfigStatus::kBadLossTime);
  EXPECT_STREQ(to_string(iiwa::ConfigStatus::kBadLossTime), "lost_after_ns not positive");
  c.lost_after_ns = 1;
  EXPECT_EQ(validate(c), iiwa::ConfigStatus::kOk);
  EXPECT_STREQ(to_string(iiwa::ConfigStatus::kBadStep), "max_step not finite or not positive");
  c = config();
  c.boolean_outputs[0] = "";
  EXPECT_EQ(validate(c), iiwa::ConfigStatus::kBadIoName);
  c.boolean_outputs[0] = "Gripper_Close";
  c.boolean_outputs[2] = "Gripper_Close";  // twice
  EXPECT_EQ(validate(c), iiwa::ConfigStatus::kBadIoName);
  c = config();
  const std::string long_name(kMaxNameLength + 1, 'x');
  c.boolean_inputs[1] = long_name.c_str();
  EXPECT_EQ(validate(c), iiwa::ConfigStatus::kBadIoName);
  const std::string longest(kMaxNameLength, 'x');
  c.boolean_inputs[1] = longest.c_str();
  EXPECT_EQ(validate(c), iiwa::ConfigStatus::kOk);
}

// ---- Digital I/O ----------------------------------------------------------------------------

FriIOValue boolean_io(const char* name, IODirection direction, std::uint64_t value, IOType type = IOType::kBoolean) {
  FriIOValue io;
  io.name.length = std::char_traits<char>::length(name);
  std::copy(name, name + io.name.length, io.name.chars.begin());
  io.type = type;
  io.direction = direction;
  io.has_digital_value = true;
  io.digital_value = value;
  return io;
}

// Outputs travel in COMMANDING_ACTIVE replies only, every configured one the controller lists
// at its present value, in the configuration's order; inputs are read by name from each
// accepted message and are absent when it lacks them.
TEST(IiwaSession, BooleanIoByNameOutputsOnlyWhileCommanding) {
  iiwa::SessionConfig c = config();
  c.boolean_outputs = {"Gripper_Close", nullptr, "Lamp", nullptr};
  c.boolean_inputs = {"Gripper_Closed", "Gripper_Opened", nullptr, nullptr};
  ASSERT_EQ(validate(c), iiwa::ConfigStatus::kOk);
  iiwa::Session s(c);
  EXPECT_EQ(s.set_boolean_output(0, true), iiwa::IoStatus::kNotListed);  // no message yet: kept, refused for now
  EXPECT_EQ(s.set_boolean_output(7, true), iiwa::IoStatus::kNotConfigured);  // no such index: ignored
  EXPECT_EQ(s.set_boolean_output(1, true), iiwa::IoStatus::kNotConfigured);  // no name there
  EXPECT_EQ(s.refused_io_writes(), 1u);
  CommandMessage reply;
  std::uint32_t sequence = 1;
  for (SessionState state : {SessionState::kMonitoringReady, SessionState::kCommandingWait}) {
    MonitoringMessage m = monitoring(sequence++, state);
    m.monitor_data.read_io_request[0] = boolean_io("Gripper_Opened", IODirection::kInput, 1);
    m.monitor_data.read_io_request[1] = boolean_io("Gripper_Closed", IODirection::kInput, 0);
    m.monitor_data.read_io_request[2] = boolean_io("Gripper_Close", IODirection::kOutput, 0);
    m.monitor_data.read_io_request_count = 3;
    ASSERT_EQ(feed(s, m), iiwa::MessageNote::kReplyDue);
    (void)s.make_reply(position_command(0.0), reply);
    EXPECT_EQ(on_the_wire(reply).command_data.write_io_request_count, 0u) << "no IO write outside COMMANDING_ACTIVE";
    bool closed = true, opened = false;
    ASSERT_TRUE(s.boolean_input(0, closed));
    ASSERT_TRUE(s.boolean_input(1, opened));
    EXPECT_FALSE(closed);
    EXPECT_TRUE(opened);
  }
  MonitoringMessage m = monitoring(sequence++, SessionState::kCommandingActive);
  m.monitor_data.read_io_request[0] = boolean_io("Gripper_Closed", IODirection::kInput, 1, IOType::kDigital);
  m.monitor_data.read_io_request[1] = boolean_io("Lamp", IODirection::kOutput, 1);
  m.monitor_data.read_io_request[2] = boolean_io("Gripper_Close", IODirection::kOutput, 0);
  m.monitor_data.read_io_request_count = 3;  // Gripper_Opened absent
  ASSERT_EQ(feed(s, m), iiwa::MessageNote::kReplyDue);
  (void)s.make_reply(position_command(ipo_array()), reply);
  const CommandMessage wire = on_the_wire(reply);
  ASSERT_EQ(wire.command_data.write_io_request_count, 2u);
  const FriIOValue& close = wire.command_data.write_io_request[0];
  EXPECT_EQ(std::string(close.name.chars.data(), close.name.length), "Gripper_Close");
  EXPECT_EQ(close.type, IOType::kBoolean);
  EXPECT_EQ(close.direction, IODirection::kOutput);
  EXPECT_TRUE(close.has_digital_value);
  EXPECT_EQ(close.digital_value, 1u);
  const FriIOValue& lamp = wire.command_data.write_io_request[1];
  EXPECT_EQ(std::string(lamp.name.chars.data(), lamp.name.length), "Lamp");
  EXPECT_EQ(lamp.digital_value, 0u);
  bool closed = false, opened = true;
  ASSERT_TRUE(s.boolean_input(0, closed));
  EXPECT_TRUE(closed);
  EXPECT_FALSE(s.boolean_input(1, opened));
  EXPECT_TRUE(opened) << "an absent input leaves the value alone";
  EXPECT_FALSE(s.boolean_input(2, opened));  // not configured
}

// KUKA's SDK writes an output only when the monitoring message it answers lists it as a
// boolean output (its setBooleanIOValue refuses any other: "Could not locate IO"): a
// configured output the controller does not list, lists as an input or with another
// type, never reaches the wire.
TEST(IiwaSession, WritesOnlyOutputsTheControllersMessageLists) {
  iiwa::SessionConfig c = config();
  c.boolean_outputs = {"Gripper_Close", "Lamp", "Valve", "Horn"};
  ASSERT_EQ(validate(c), iiwa::ConfigStatus::kOk);
  iiwa::Session s(c);
  CommandMessage reply;
  MonitoringMessage m = monitoring(1, SessionState::kCommandingActive);
  m.monitor_data.read_io_request[0] = boolean_io("Lamp", IODirection::kOutput, 0);
  m.monitor_data.read_io_request[1] = boolean_io("Valve", IODirection::kInput, 0);          // an input
  m.monitor_data.read_io_request[2] = boolean_io("Horn", IODirection::kOutput, 0, IOType::kDigital);  // not boolean
  m.monitor_data.read_io_request_count = 3;  // Gripper_Close not listed at all
  ASSERT_EQ(feed(s, m), iiwa::MessageNote::kReplyDue);
  EXPECT_EQ(s.set_boolean_output(0, true), iiwa::IoStatus::kNotListed);
  EXPECT_EQ(s.set_boolean_output(1, true), iiwa::IoStatus::kOk);
  EXPECT_EQ(s.set_boolean_output(2, true), iiwa::IoStatus::kNotAnOutput);
  EXPECT_EQ(s.set_boolean_output(3, true), iiwa::IoStatus::kNotBoolean);
  EXPECT_EQ(s.refused_io_writes(), 3u);
  for (const iiwa::IoStatus status : {iiwa::IoStatus::kOk, iiwa::IoStatus::kNotConfigured, iiwa::IoStatus::kNotListed,
                                    iiwa::IoStatus::kNotAnOutput, iiwa::IoStatus::kNotBoolean})
    EXPECT_STRNE(to_string(status), "unknown");
  (void)s.make_reply(position_command(ipo_array()), reply);
  const CommandMessage wire = on_the_wire(reply);
  ASSERT_EQ(wire.command_data.write_io_request_count, 1u);
  const FriIOValue& lamp = wire.command_data.write_io_request[0];
  EXPECT_EQ(std::string(lamp.name.chars.data(), lamp.name.length), "Lamp");
  EXPECT_EQ(lamp.digital_value, 1u);
  // The next message lists none: nothing written, though Lamp was accepted before.
  MonitoringMessage bare = monitoring(2, SessionState::kCommandingActive);
  ASSERT_EQ(feed(s, bare), iiwa::MessageNote::kReplyDue);
  (void)s.make_reply(position_command(ipo_array()), reply);
  EXPECT_EQ(on_the_wire(reply).command_data.write_io_request_count, 0u);
  EXPECT_EQ(s.set_boolean_output(1, false), iiwa::IoStatus::kNotListed);
  EXPECT_EQ(s.refused_io_writes(), 4u);
}

// receiveMultiplier n: the n-th message of each window of n, counted from the first the
// session accepted, whatever else happens: a backlog (the next message decoded before the
// due one was answered), a lost message (the phase stays the controller's), a duplicate.
TEST(IiwaSession, TheMultiplierPhaseFollowsTheControllersMessages) {
  iiwa::Session s(config());
  CommandMessage reply;
  const auto message = [](std::uint32_t sequence) {
    return monitoring(sequence, SessionState::kMonitoringReady, ClientCommandMode::kPosition, 2);
  };
  EXPECT_EQ(feed(s, message(11)), iiwa::MessageNote::kNoReplyDue);
  EXPECT_EQ(feed(s, message(12)), iiwa::MessageNote::kReplyDue);
  // A backlog: 13 arrives before 12 was answered. 13 is not due, and 12's reply is gone.
  EXPECT_EQ(feed(s, message(13)), iiwa::MessageNote::kNoReplyDue);
  EXPECT_EQ(s.make_reply(JointCommand<iiwa::kJoints>{}, reply), iiwa::ReplyNote::kNotDue);
  EXPECT_EQ(s.skipped_replies(), 1u);
  ASSERT_EQ(feed(s, message(14)), iiwa::MessageNote::kReplyDue);
  ASSERT_EQ(s.make_reply(JointCommand<iiwa::kJoints>{}, reply), iiwa::ReplyNote::kMirrored);
  EXPECT_EQ(reply.header.reflected_sequence_counter, 14u);
  // 15 and 16 lost: 17 is not due (it opens the window after 16's), 18 is.
  EXPECT_EQ(feed(s, message(17)), iiwa::MessageNote::kNoReplyDue);
  EXPECT_EQ(feed(s, message(17)), iiwa::MessageNote::kStale);  // a duplicate changes nothing
  ASSERT_EQ(feed(s, message(18)), iiwa::MessageNote::kReplyDue);
  ASSERT_EQ(s.make_reply(JointCommand<iiwa::kJoints>{}, reply), iiwa::ReplyNote::kMirrored);
  EXPECT_EQ(reply.header.reflected_sequence_counter, 18u);
  EXPECT_EQ(feed(s, message(19)), iiwa::MessageNote::kNoReplyDue);
  EXPECT_EQ(feed(s, message(20)), iiwa::MessageNote::kReplyDue);
  EXPECT_EQ(s.skipped_replies(), 1u);
  // Across the 32-bit wrap the phase goes on.
  iiwa::Session w(config());
  for (std::uint32_t k = 0; k < 8; ++k) {
    const std::uint32_t sequence = 0xFFFFFFFCu + k;
    EXPECT_EQ(feed(w, message(sequence)), k % 2 == 1 ? iiwa::MessageNote::kReplyDue : iiwa::MessageNote::kNoReplyDue)
        << sequence;
  }
}

// ---- No heap ------------------------------------------------------------------------------

TEST(IiwaSession, FullCyclesNeverAllocate) {
  {  // positive control: the counter sees an allocation
    test::CountingScope scope;
    auto* p = new std::vector<int>(100);
    test::escape(p);
    delete p;
    ASSERT_GT(scope.allocations(), 0u);
  }
  std::vector<Bytes> datagrams;
  const SessionState states[] = {SessionState::kMonitoringWait, SessionState::kMonitoringReady,
                                 SessionState::kCommandingWait, SessionState::kCommandingActive, SessionState::kIdle};
  for (std::uint32_t i = 0; i < 1000; ++i) {
    datagrams.push_back(encoded(monitoring(i, states[(i / 200) % 5], ClientCommandMode::kTorque)));
  }
  static iiwa::Session s(config());  // static: a few kB, kept off the test's stack
  static CommandMessage reply;
  std::array<std::uint8_t, kMaxDatagramSize> out{};
  JointCommand<iiwa::kJoints> desired = position_command(0.2);
  std::size_t sent = 0;
  test::CountingScope scope;
  for (int round = 0; round < 10; ++round) {
    for (std::size_t i = 0; i < datagrams.size(); ++i) {
      (void)s.on_datagram(datagrams[i].data(), datagrams[i].size(), static_cast<std::int64_t>(i) * kMs);
      if (s.make_reply(desired, reply) == iiwa::ReplyNote::kNotDue) continue;
      const EncodeResult r = encode_command(reply, out.data(), out.size());
      sent += r.ok() ? 1 : 0;
    }
  }
  EXPECT_EQ(scope.allocations(), 0u);
  EXPECT_EQ(sent, 8000u);  // 4 of the 5 states reply
  EXPECT_EQ(s.resynchronizations(), 9u);  // each round starts the controller's counter again
}

// ---- accepts_commands(): COMMANDING_ACTIVE, safety NORMAL, every drive ACTIVE --------------

// The message of `state` with the RobotInfo a controller sends: 7 joints, the given safety
// state and every drive in `drives`.
MonitoringMessage with_robot_info(std::uint32_t sequence, SessionState state, SafetyState safety = SafetyState::kNormal,
                                  DriveState drives = DriveState::kActive) {
  MonitoringMessage m = monitoring(sequence, state);
  m.has_robot_info = true;
  m.robot_info.has_number_of_joints = true;
  m.robot_info.number_of_joints = static_cast<std::int32_t>(kIiwaJointCount);
  m.robot_info.has_safety_state = true;
  m.robot_info.safety_state = safety;
  m.robot_info.drive_state.fill(drives);
  m.robot_info.drive_state_count = kIiwaJointCount;
  return m;
}

TEST(IiwaSession, AcceptsCommandsOnlyInCommandingActiveWithSafetyNormalAndEveryDriveActive) {
  iiwa::Session s(config());
  std::uint32_t sequence = 1;
  EXPECT_FALSE(s.accepts_commands());  // nothing received
  for (SessionState state : {SessionState::kIdle, SessionState::kMonitoringWait, SessionState::kMonitoringReady,
                             SessionState::kCommandingWait}) {
    (void)feed(s, with_robot_info(sequence++, state));
    EXPECT_FALSE(s.accepts_commands()) << "session state " << static_cast<int>(state);
  }
  ASSERT_EQ(feed(s, with_robot_info(sequence++, SessionState::kCommandingActive)), iiwa::MessageNote::kReplyDue);
  EXPECT_TRUE(s.accepts_commands());
  // Each safety stop, then NORMAL again.
  for (SafetyState stop : {SafetyState::kStop0, SafetyState::kStop1, SafetyState::kStop2}) {
    ASSERT_EQ(feed(s, with_robot_info(sequence++, SessionState::kCommandingActive, stop)), iiwa::MessageNote::kReplyDue);
    EXPECT_FALSE(s.accepts_commands()) << "safety state " << static_cast<int>(stop);
    ASSERT_EQ(feed(s, with_robot_info(sequence++, SessionState::kCommandingActive)), iiwa::MessageNote::kReplyDue);
    EXPECT_TRUE(s.accepts_commands());
  }
  // Every drive OFF or TRANSITIONING, and a single drive of the seven not ACTIVE.
  for (DriveState drives : {DriveState::kOff, DriveState::kTransitioning}) {
    ASSERT_EQ(feed(s, with_robot_info(sequence++, SessionState::kCommandingActive, SafetyState::kNormal, drives)),
              iiwa::MessageNote::kReplyDue);
    EXPECT_FALSE(s.accepts_commands()) << "drives " << static_cast<int>(drives);
    for (std::size_t k = 0; k < kIiwaJointCount; ++k) {
      MonitoringMessage m = with_robot_info(sequence++, SessionState::kCommandingActive);
      m.robot_info.drive_state[k] = drives;
      ASSERT_EQ(feed(s, m), iiwa::MessageNote::kReplyDue);
      EXPECT_FALSE(s.accepts_commands()) << "drive " << k << " in " << static_cast<int>(drives);
    }
  }
  // A message that cannot say: no RobotInfo, no safety state, six drive states.
  ASSERT_EQ(feed(s, monitoring(sequence++, SessionState::kCommandingActive)), iiwa::MessageNote::kReplyDue);
  EXPECT_FALSE(s.accepts_commands()) << "no RobotInfo";
  MonitoringMessage no_safety = with_robot_info(sequence++, SessionState::kCommandingActive);
  no_safety.robot_info.has_safety_state = false;
  ASSERT_EQ(feed(s, no_safety), iiwa::MessageNote::kReplyDue);
  EXPECT_FALSE(s.accepts_commands()) << "no safety state";
  MonitoringMessage six_drives = with_robot_info(sequence++, SessionState::kCommandingActive);
  six_drives.robot_info.drive_state_count = kIiwaJointCount - 1;
  ASSERT_EQ(feed(s, six_drives), iiwa::MessageNote::kReplyDue);
  EXPECT_FALSE(s.accepts_commands()) << "six drive states";
  // A stale message does not count: the newest accepted one decides.
  ASSERT_EQ(feed(s, with_robot_info(sequence++, SessionState::kCommandingActive)), iiwa::MessageNote::kReplyDue);
  ASSERT_TRUE(s.accepts_commands());
  ASSERT_EQ(feed(s, with_robot_info(sequence - 2, SessionState::kCommandingActive, SafetyState::kStop1)),
            iiwa::MessageNote::kStale);
  EXPECT_TRUE(s.accepts_commands());
  // Leaving COMMANDING_ACTIVE ends it, whatever RobotInfo says.
  (void)feed(s, with_robot_info(sequence++, SessionState::kMonitoringReady));
  EXPECT_FALSE(s.accepts_commands());
}

// The controller's own messages (the golden file, as KUKA's controller sent them): its
// COMMANDING_ACTIVE message accepts commands, its MONITORING_WAIT one does not.
TEST(IiwaSessionGolden, TheControllersCommandingActiveMessageAcceptsCommands) {
  CONCERTO_REQUIRE_SHARED_FILE(path, test::kFriGoldenFile);
  const std::vector<test::GoldenDatagram> monitors = test::golden_of_kind(test::read_golden(path), true);
  ASSERT_EQ(monitors.size(), 2u);
  int active = 0;
  for (const test::GoldenDatagram& d : monitors) {
    iiwa::Session s(config());
    (void)s.on_datagram(d.bytes.data(), d.bytes.size(), 0);
    const bool is_active = d.session_state_name() == "COMMANDING_ACTIVE";
    EXPECT_EQ(s.accepts_commands(), is_active) << d.label;
    active += is_active ? 1 : 0;
  }
  EXPECT_EQ(active, 1);
}

}  // namespace
}  // namespace concerto::fri
