// The FRI 1.0 client contract (../shared/fri/WIRE.md section 2) of lwr4::Session: counters,
// the mirror outside command mode, command mode starting where the KRC holds the arm,
// the step and limit guards, and nothing non-finite ever reaching a command.

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "fri/lwr4_session.hpp"

namespace concerto::fri::lwr4 {
namespace {

SessionConfig config() {
  SessionConfig c;
  c.lower_limit.fill(-2.0);
  c.upper_limit.fill(2.0);
  c.max_step = 0.01;
  return c;
}

Measurement measurement(std::uint16_t sequence, State state, std::uint16_t power = 0x7f) {
  Measurement m;
  m.header.send_sequence = sequence;
  m.state = state;
  m.quality = Quality::kPerfect;
  m.power = power;
  for (std::size_t k = 0; k < 7; ++k) {
    m.measured_joint_position[k] = 0.1F * static_cast<float>(k);
    m.commanded_joint_position[k] = 0.1F * static_cast<float>(k);
    m.commanded_joint_position_offset[k] = 0.01F;
    m.measured_joint_torque[k] = static_cast<float>(k);
    m.estimated_external_joint_torque[k] = -static_cast<float>(k);
  }
  return m;
}

JointCommand<7> position_command(double q) {
  JointCommand<7> c;
  c.mode = CommandMode::kPosition;
  c.position.fill(q);
  return c;
}

TEST(FriLwr4Session, CountersAdvanceByOneAndReflectTheMeasurement) {
  Session s(config());
  Command reply;
  for (int i = 0; i < 70000; ++i) {  // past the 16-bit wrap
    const auto sequence = static_cast<std::uint16_t>(40000 + i);
    s.on_measurement(measurement(sequence, State::kMonitor), i);
    (void)s.make_reply(JointCommand<7>{}, reply);
    ASSERT_EQ(reply.header.reflected_sequence, sequence);
    ASSERT_EQ(reply.header.send_sequence, static_cast<std::uint16_t>(i + 1));
    ASSERT_EQ(reply.header.datagram_id, kCommandId);
    ASSERT_EQ(reply.header.packet_size, kCommandSize);
  }
}

// The KRL program's flags: read from each accepted measurement, written into every reply
// in monitor and command mode alike; a stale measurement's flags are not taken.
TEST(FriLwr4Session, KrlFlagsBothWays) {
  Session s(config());
  Command reply;
  s.set_krl_booleans(0x0005);
  Measurement m = measurement(10, State::kMonitor);
  m.krl.boolean = 0x0002;
  s.on_measurement(m, 0);
  EXPECT_EQ(s.krl_booleans(), 0x0002);
  (void)s.make_reply(position_command(0.0), reply);
  EXPECT_EQ(reply.krl.boolean, 0x0005);
  m = measurement(11, State::kCommand);
  m.krl.boolean = 0x0001;
  s.on_measurement(m, 1);
  (void)s.make_reply(position_command(0.0), reply);
  EXPECT_EQ(reply.krl.boolean, 0x0005);
  EXPECT_EQ(s.krl_booleans(), 0x0001);
  m = measurement(9, State::kCommand);  // a late duplicate
  m.krl.boolean = 0x00ff;
  s.on_measurement(m, 2);
  EXPECT_EQ(s.krl_booleans(), 0x0001);
}

TEST(FriLwr4Session, MonitorModeMirrorsTheCommandedPositionPlusOffset) {
  Session s(config());
  s.on_measurement(measurement(1, State::kMonitor), 0);
  EXPECT_TRUE(s.joint_state().valid);
  EXPECT_NEAR(s.joint_state().position[3], 0.3, 1e-7);
  EXPECT_NEAR(s.joint_state().external_torque[2], -2.0, 0.0);
  // Where the KRC holds the arm (commanded position plus offset) is the robot's own command.
  ASSERT_TRUE(s.joint_state().has(kJointCommandedPosition));
  for (std::size_t k = 0; k < 7; ++k)
    EXPECT_NEAR(s.joint_state().commanded_position[k], 0.1 * static_cast<double>(k) + 0.01, 1e-6);
  Command reply;
  EXPECT_EQ(s.make_reply(position_command(1.0), reply), ReplyNote::kMirrored);  // not in CMD: ignored
  for (std::size_t k = 0; k < 7; ++k) EXPECT_NEAR(reply.joint_position[k], 0.1 * static_cast<double>(k) + 0.01, 1e-6);
  EXPECT_EQ(reply.flags, command_flags::kJointPosition);
  // In command mode with a drive off: still the mirror.
  s.on_measurement(measurement(2, State::kCommand, 0x3f), 1);
  EXPECT_EQ(s.make_reply(position_command(0.0), reply), ReplyNote::kMirrored);
}

TEST(FriLwr4Session, CommandModeStartsAtTheMirrorAndNeverJumps) {
  Session s(config());
  Command reply;
  s.on_measurement(measurement(1, State::kMonitor), 0);
  (void)s.make_reply(JointCommand<7>{}, reply);
  const float start = reply.joint_position[0];  // 0.01
  // The controller asks for 0.5 at once: the reply walks there by max_step per cycle.
  for (int i = 1; i <= 100; ++i) {
    s.on_measurement(measurement(static_cast<std::uint16_t>(1 + i), State::kCommand), i);
    const float before = reply.joint_position[0];
    const ReplyNote note = s.make_reply(position_command(0.5), reply);
    EXPECT_LE(std::abs(reply.joint_position[0] - before), 0.01 + 1e-6) << i;
    if (i < 49) {
      EXPECT_EQ(note, ReplyNote::kStepClamped) << i;
    }
  }
  EXPECT_NEAR(reply.joint_position[0], 0.5, 1e-6);
  EXPECT_GT(s.faults(), 40u);
  EXPECT_NEAR(start, 0.01, 1e-7);
  // Within the step limit the command passes as it is.
  s.on_measurement(measurement(500, State::kCommand), 500);
  EXPECT_EQ(s.make_reply(position_command(0.505), reply), ReplyNote::kAsCommanded);
  EXPECT_NEAR(reply.joint_position[6], 0.505, 1e-6);
}

TEST(FriLwr4Session, LimitsAndNonFiniteCommandsNeverReachTheRobot) {
  SessionConfig c = config();
  c.max_step = 10.0;  // only the limit guard here
  Session s(c);
  Command reply;
  s.on_measurement(measurement(1, State::kCommand), 0);
  EXPECT_EQ(s.make_reply(position_command(3.0), reply), ReplyNote::kLimitClamped);
  for (float q : reply.joint_position) EXPECT_EQ(q, 2.0F);
  JointCommand<7> bad = position_command(1.0);
  bad.position[4] = std::numeric_limits<double>::quiet_NaN();
  s.on_measurement(measurement(2, State::kCommand), 1);
  EXPECT_EQ(s.make_reply(bad, reply), ReplyNote::kNotFinite);
  for (float q : reply.joint_position) {
    EXPECT_TRUE(std::isfinite(q));
    EXPECT_EQ(q, 2.0F);  // held
  }
  // A corrupt measurement (NaN in cmdJntPos) is never mirrored either.
  Measurement corrupt = measurement(3, State::kMonitor);
  corrupt.commanded_joint_position[1] = std::numeric_limits<float>::infinity();
  s.on_measurement(corrupt, 2);
  EXPECT_EQ(s.make_reply(JointCommand<7>{}, reply), ReplyNote::kNotFinite);
  for (float q : reply.joint_position) EXPECT_EQ(q, 2.0F);
  EXPECT_EQ(s.faults(), 3u);
}

TEST(FriLwr4Session, LeavingCommandModeRestartsFromTheMirror) {
  Session s(config());
  Command reply;
  s.on_measurement(measurement(1, State::kCommand), 0);
  (void)s.make_reply(position_command(0.015), reply);
  s.on_measurement(measurement(2, State::kMonitor), 1);
  EXPECT_EQ(s.make_reply(position_command(0.015), reply), ReplyNote::kMirrored);
  Measurement moved = measurement(3, State::kCommand);
  moved.commanded_joint_position.fill(1.0F);
  moved.commanded_joint_position_offset.fill(0.0F);
  s.on_measurement(moved, 2);
  // Back in command mode far from the controller's 0.015: start at 1.0, step toward it.
  EXPECT_EQ(s.make_reply(position_command(0.015), reply), ReplyNote::kStepClamped);
  EXPECT_NEAR(reply.joint_position[0], 0.99, 1e-6);
}

// The connection is lost after lost_after_ns (here 15 ms, at a 5 ms desiredMsrSampleTime)
// without an accepted measurement; after that silence a restarted KRC's counter, even a few
// behind the last one, starts anew.
TEST(FriLwr4Session, LossAfterTheConfiguredTimeThenAnyCounterStartsAnew) {
  constexpr std::int64_t kMs = 1'000'000;
  SessionConfig c = config();
  c.lost_after_ns = 15 * kMs;
  Session s(c);
  EXPECT_TRUE(s.connection_lost(0));  // nothing yet
  Measurement m = measurement(300, State::kMonitor);
  m.desired_measurement_period = 0.005F;
  s.on_measurement(m, 100 * kMs);
  EXPECT_FALSE(s.connection_lost(115 * kMs));
  EXPECT_TRUE(s.connection_lost(115 * kMs + 1));
  m.header.send_sequence = 298;
  s.on_measurement(m, 110 * kMs);
  EXPECT_FALSE(s.reply_due());  // within the silence: a reordered datagram
  EXPECT_EQ(s.stale_measurements(), 1u);
  s.on_measurement(m, 120 * kMs);
  EXPECT_TRUE(s.reply_due());  // after it: a new count
  Command reply;
  (void)s.make_reply(JointCommand<7>{}, reply);
  EXPECT_EQ(reply.header.reflected_sequence, 298);
  m.desired_measurement_period = 7.0F;  // not a period a KRC sends at: the last one kept
  m.header.send_sequence = 299;
  s.on_measurement(m, 121 * kMs);
  EXPECT_EQ(s.measurement_period_ns(), 5 * kMs);
  EXPECT_FALSE(s.connection_lost(136 * kMs));
  EXPECT_TRUE(s.connection_lost(136 * kMs + 1));
}

// The loss limit is a time, not a count of the KRC's periods: the same 10 ms at a
// desiredMsrSampleTime of 1, 2 and 4 ms. A remote side that checks at each of its periods
// after the last measurement declares the loss at the first check past 10 ms: within one
// period of the configured time. (Counted in periods it would have been 10, 20 and 40 ms.)
TEST(FriLwr4Session, LossFollowsTheConfiguredTimeAtEveryPeriod) {
  constexpr std::int64_t kMs = 1'000'000;
  constexpr std::int64_t kLostAfter = 10 * kMs;
  for (const int period_ms : {1, 2, 4}) {
    SCOPED_TRACE(testing::Message() << "desiredMsrSampleTime " << period_ms << " ms");
    SessionConfig c = config();
    c.lost_after_ns = kLostAfter;
    Session s(c);
    const std::int64_t period = period_ms * kMs;
    std::int64_t last = 0;
    for (int k = 0; k < 20; ++k) {
      Measurement m = measurement(static_cast<std::uint16_t>(k + 1), State::kMonitor);
      m.desired_measurement_period = m.desired_command_period = static_cast<float>(period_ms) * 1e-3F;
      last = 50 * kMs + k * period;
      s.on_measurement(m, last);
      ASSERT_TRUE(s.reply_due());
      ASSERT_FALSE(s.connection_lost(last + period)) << "measurement " << k;
    }
    ASSERT_EQ(s.measurement_period_ns(), period);
    EXPECT_FALSE(s.connection_lost(last + kLostAfter));
    EXPECT_TRUE(s.connection_lost(last + kLostAfter + 1));
    std::int64_t declared = last;
    while (!s.connection_lost(declared)) declared += period;
    EXPECT_GT(declared - last, kLostAfter);
    EXPECT_LE(declared - last, kLostAfter + period);
  }
}

TEST(FriLwr4SessionConfig, ValidatesEveryField) {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(validate(config()), ConfigStatus::kOk);
  SessionConfig c = config();
  c.lower_limit[2] = 2.5;  // above its upper limit
  EXPECT_EQ(validate(c), ConfigStatus::kBadLimits);
  c = config();
  c.upper_limit[6] = kNaN;
  EXPECT_EQ(validate(c), ConfigStatus::kBadLimits);
  c = config();
  c.max_step = 0.0;
  EXPECT_EQ(validate(c), ConfigStatus::kBadStep);
  c.max_step = kNaN;
  EXPECT_EQ(validate(c), ConfigStatus::kBadStep);
  c = config();
  c.lost_after_ns = 0;
  EXPECT_EQ(validate(c), ConfigStatus::kBadLossTime);
  c.lost_after_ns = -5;
  EXPECT_EQ(validate(c), ConfigStatus::kBadLossTime);
  EXPECT_STREQ(to_string(ConfigStatus::kBadLossTime), "lost_after_ns not positive");
  EXPECT_EQ(validate(SessionConfig{}), ConfigStatus::kOk);  // the defaults are valid
}

}  // namespace
}  // namespace concerto::fri::lwr4
