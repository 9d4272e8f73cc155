// The board's decision whether a robot on FRI takes this cycle's command
// (RobotInputs::accepts_commands, board/apps/fri_assembly.hpp): the session's answer
// (the iiwa in COMMANDING_ACTIVE with safety NORMAL and every drive ACTIVE from RobotInfo,
// the LWR4 in command mode with every drive powered) and the cycle's timing (the iiwa's
// packet clocked it, neither robot overdue). Sessions are fed decoded messages; no sockets.
#include <cstdint>

#include <gtest/gtest.h>

#include "apps/fri_assembly.hpp"

namespace concerto::board {
namespace {

fri::MonitoringMessage iiwa_message(std::uint32_t sequence, fri::SessionState state,
                                    fri::SafetyState safety = fri::SafetyState::kNormal,
                                    fri::DriveState drives = fri::DriveState::kActive) {
  fri::MonitoringMessage m;
  m.header = {fri::kMonitoringMessageId, sequence, 0};
  m.has_monitor_data = true;
  m.monitor_data.has_measured_joint_position = m.monitor_data.has_commanded_joint_position = true;
  m.has_connection_info = true;
  m.connection_info = {state, fri::ConnectionQuality::kExcellent, true, 1, true, 1};
  m.has_ipo_data = true;
  m.ipo_data.has_joint_position = true;
  m.has_robot_info = true;
  m.robot_info.has_safety_state = true;
  m.robot_info.safety_state = safety;
  m.robot_info.drive_state.fill(drives);
  m.robot_info.drive_state_count = fri::kIiwaJointCount;
  return m;
}

fri::iiwa::SessionConfig iiwa_config() {
  fri::iiwa::SessionConfig c;
  c.lower_limit.fill(-2.9);
  c.upper_limit.fill(2.9);
  c.max_torque.fill(20.0);
  return c;
}

TEST(FriRobotHold, TheIiwaTakesCommandsOnlyWhenItsSessionAcceptsThemAndItsPacketClockedTheCycle) {
  fri::iiwa::Session session(iiwa_config());
  std::uint32_t sequence = 1;
  const fri::CycleTick on_time{};
  (void)session.on_monitoring(iiwa_message(sequence++, fri::SessionState::kCommandingActive), 0);
  ASSERT_TRUE(session.accepts_commands());
  EXPECT_TRUE(iiwa_takes_commands(session, on_time));
  fri::CycleTick timer{};
  timer.timer_driven = true;
  EXPECT_FALSE(iiwa_takes_commands(session, timer));
  fri::CycleTick overdue{};
  overdue.iiwa_overdue = true;
  EXPECT_FALSE(iiwa_takes_commands(session, overdue));
  // COMMANDING_ACTIVE but drives OFF, or a safety stop: held, however well timed.
  (void)session.on_monitoring(iiwa_message(sequence++, fri::SessionState::kCommandingActive,
                                           fri::SafetyState::kNormal, fri::DriveState::kOff),
                              0);
  EXPECT_FALSE(iiwa_takes_commands(session, on_time)) << "drives OFF";
  (void)session.on_monitoring(iiwa_message(sequence++, fri::SessionState::kCommandingActive, fri::SafetyState::kStop1),
                              0);
  EXPECT_FALSE(iiwa_takes_commands(session, on_time)) << "safety STOP_1";
  (void)session.on_monitoring(iiwa_message(sequence++, fri::SessionState::kCommandingWait), 0);
  EXPECT_FALSE(iiwa_takes_commands(session, on_time)) << "COMMANDING_WAIT";
  (void)session.on_monitoring(iiwa_message(sequence++, fri::SessionState::kCommandingActive), 0);
  EXPECT_TRUE(iiwa_takes_commands(session, on_time)) << "ready again";
}

TEST(FriRobotHold, TheLwr4TakesCommandsOnlyInCommandModeWithEveryDrivePoweredAndNotOverdue) {
  fri::lwr4::SessionConfig c;
  c.lower_limit.fill(-2.9);
  c.upper_limit.fill(2.9);
  fri::lwr4::Session session(c);
  fri::lwr4::Measurement m;
  m.header.datagram_id = fri::lwr4::kMeasurementId;
  m.header.packet_size = static_cast<std::uint16_t>(fri::lwr4::kMeasurementSize);
  m.desired_measurement_period = 0.001F;
  m.desired_command_period = 0.001F;
  m.quality = fri::lwr4::Quality::kPerfect;
  std::uint16_t sequence = 1;
  const auto feed = [&](fri::lwr4::State state, std::uint16_t power) {
    m.header.send_sequence = sequence++;
    m.state = state;
    m.power = power;
    session.on_measurement(m, 0);
  };
  const fri::CycleTick on_time{};
  feed(fri::lwr4::State::kCommand, 0x7f);
  ASSERT_TRUE(session.accepts_commands());
  EXPECT_TRUE(lwr_takes_commands(session, on_time));
  fri::CycleTick overdue{};
  overdue.lwr_overdue = true;
  EXPECT_FALSE(lwr_takes_commands(session, overdue));
  feed(fri::lwr4::State::kCommand, 0x7f & ~(1u << 3));
  EXPECT_FALSE(lwr_takes_commands(session, on_time)) << "drive 3 unpowered";
  feed(fri::lwr4::State::kMonitor, 0x7f);
  EXPECT_FALSE(lwr_takes_commands(session, on_time)) << "monitor mode";
}

}  // namespace
}  // namespace concerto::board
