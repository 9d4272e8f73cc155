// The reply to a robot answered on arrival: the command carried forward to the message's
// arrival, and the overdue check at its exact bound (DualArmLink holds the robot when it
// fires, so a late message's reply never steps past the session's guard).
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <limits>

#include "fri/reply_on_arrival.hpp"

namespace concerto::fri {
namespace {

constexpr std::int64_t kPeriodNs = 1'000'000;  // 1 ms
constexpr double kGuard = 0.002;               // rad per reply, the sessions' max_step
constexpr double kAllowed = 0.975 * kGuard;    // DualArmLink::kOverdueStepShare of it

JointCommand<3> moving(double q, double qdot, std::int64_t stamp_ns) {
  JointCommand<3> c;
  c.mode = CommandMode::kPosition;
  c.position = {q, -q, 0.5 * q};
  c.velocity = {qdot, -qdot, 0.5 * qdot};
  c.stamp_ns = stamp_ns;
  return c;
}

TEST(CarriedForward, AdvancesAlongTheVelocityByAtMostTheHorizon) {
  const JointCommand<3> c = moving(0.1, 0.5, 10 * kPeriodNs);
  // 0.4 ms after its stamp: q + 0.5 rad/s * 0.4 ms.
  JointCommand<3> out = carried_forward(c, 10 * kPeriodNs + 400'000, kPeriodNs);
  EXPECT_DOUBLE_EQ(out.position[0], 0.1 + 0.5 * 0.0004);
  EXPECT_DOUBLE_EQ(out.position[1], -0.1 - 0.5 * 0.0004);
  EXPECT_DOUBLE_EQ(out.position[2], 0.05 + 0.25 * 0.0004);
  EXPECT_EQ(out.velocity, c.velocity);
  // 5 ms after: one period's worth only, never further.
  out = carried_forward(c, 15 * kPeriodNs, kPeriodNs);
  EXPECT_DOUBLE_EQ(out.position[0], 0.1 + 0.5 * 0.001);
  // Before its stamp (a message that arrived while the cycle ran): not backward.
  out = carried_forward(c, 9 * kPeriodNs, kPeriodNs);
  EXPECT_EQ(out.position, c.position);
  // A torque command is not a position to carry.
  JointCommand<3> torque = c;
  torque.mode = CommandMode::kTorque;
  EXPECT_EQ(carried_forward(torque, 15 * kPeriodNs, kPeriodNs).position, c.position);
}

TEST(ReplyCouldOutrun, FiresExactlyPastTheAllowedStepForEveryJointAndSign) {
  const double qdot = 0.3;                  // rad/s: 2 qdot T = 0.6 mrad
  const double lead = 2.0 * qdot * 1e-3;    // rad, what one more cycle and a carry add
  for (std::size_t joint = 0; joint < 3; ++joint) {
    for (double sign : {1.0, -1.0}) {
      JointCommand<3> c;
      c.mode = CommandMode::kPosition;
      c.position = {0.2, -0.4, 1.0};
      c.velocity = {0.0, 0.0, 0.0};
      c.velocity[joint] = sign * qdot;
      std::array<double, 3> sent = c.position;
      // The command ahead of the sent position by d along its velocity: overdue iff
      // d + 2 qdot T > allowed.
      const double edge = kAllowed - lead;
      sent[joint] = c.position[joint] - sign * (edge - 1e-9);
      EXPECT_FALSE(reply_could_outrun(c, sent, kAllowed, kPeriodNs)) << joint << " " << sign;
      sent[joint] = c.position[joint] - sign * (edge + 1e-9);
      EXPECT_TRUE(reply_could_outrun(c, sent, kAllowed, kPeriodNs)) << joint << " " << sign;
      // Behind the sent position (the last reply carried it forward past the command): the
      // next cycle closes that gap first.
      sent[joint] = c.position[joint] + sign * (kAllowed - 1e-9) + sign * lead;
      EXPECT_FALSE(reply_could_outrun(c, sent, kAllowed, kPeriodNs)) << joint << " " << sign;
    }
  }
}

TEST(ReplyCouldOutrun, AHeldCommandIsOverdueOnlyWhenItsOwnGapIsTooLarge) {
  JointCommand<3> held = moving(0.3, 0.0, 0);
  std::array<double, 3> sent = held.position;
  sent[0] -= kAllowed * 0.999;
  EXPECT_FALSE(reply_could_outrun(held, sent, kAllowed, kPeriodNs));
  sent[0] = held.position[0] - kAllowed * 1.001;
  EXPECT_TRUE(reply_could_outrun(held, sent, kAllowed, kPeriodNs));
}

TEST(ReplyCouldOutrun, ANonFiniteCommandIsOverdueAndOtherModesNever) {
  JointCommand<3> c = moving(0.3, 0.1, 0);
  const std::array<double, 3> sent = c.position;
  c.position[1] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(reply_could_outrun(c, sent, kAllowed, kPeriodNs));
  c = moving(0.3, 0.1, 0);
  c.velocity[2] = std::numeric_limits<double>::infinity();
  EXPECT_TRUE(reply_could_outrun(c, sent, kAllowed, kPeriodNs));
  c.mode = CommandMode::kNone;
  EXPECT_FALSE(reply_could_outrun(c, sent, kAllowed, kPeriodNs));
}

// The steady state the FRI cell plans for: a robot at the velocity limit it is given,
// 0.95 guard / 2T, its messages a period apart at any phase against the cycles: each
// reply is the command carried forward to its arrival, and the check never fires. A
// message late by a period fires it before the reply could step past the guard.
TEST(ReplyCouldOutrun, NeverFiresAtThePlannedVelocityUnlessAMessageIsLate) {
  const double v = 0.95 * kGuard / (2.0 * 1e-3);  // rad/s
  for (int phase_us = 0; phase_us < 1000; phase_us += 50) {
    const std::int64_t phase = phase_us * 1'000;
    // Cycle n at n T: command q_n = v n T with velocity v. Messages arrive at n T + phase
    // (after cycle n's send) and are answered with q_n carried forward.
    double worst_step = 0.0;
    std::array<double, 1> sent{v * 1e-9 * static_cast<double>(phase)};  // the reply after cycle 0 (q_0 = 0)
    bool fired = false;
    for (int n = 1; n < 20; ++n) {
      JointCommand<1> c;
      c.mode = CommandMode::kPosition;
      c.position = {v * 1e-3 * (n - 1)};  // the last cycle's command, before this cycle runs
      c.velocity = {v};
      c.stamp_ns = (n - 1) * kPeriodNs;
      fired = fired || reply_could_outrun(c, sent, kAllowed, kPeriodNs);
      c.position[0] += v * 1e-3;  // this cycle's command
      c.stamp_ns = n * kPeriodNs;
      const JointCommand<1> reply = carried_forward(c, n * kPeriodNs + phase, kPeriodNs);
      worst_step = std::fmax(worst_step, std::abs(reply.position[0] - sent[0]));
      sent = reply.position;
    }
    EXPECT_FALSE(fired) << "phase " << phase_us << " us";
    EXPECT_LE(worst_step, v * 1e-3 + 1e-12);
    // Now the next message is late: the cycles go on without a reply. The check fires at
    // the first cycle whose advance could take the late reply past the allowed step, and
    // the reply to a message arriving just before that cycle stays within it.
    JointCommand<1> c;
    c.mode = CommandMode::kPosition;
    c.position = {v * 1e-3 * 19};
    c.velocity = {v};
    int cycles_late = 0;
    while (!reply_could_outrun(c, sent, kAllowed, kPeriodNs)) {
      c.position[0] += v * 1e-3;
      ++cycles_late;
      const double latest_reply = c.position[0] + v * 1e-3;  // carried a whole period
      ASSERT_LE(latest_reply - sent[0], kAllowed + 1e-15) << "phase " << phase_us << " us, " << cycles_late << " cycles late";
    }
    // At this velocity the planned lead is already 0.95 of the guard: the command advances
    // one more cycle, or two when the last reply was carried far (a late phase), then holds.
    EXPECT_GE(cycles_late, 1) << "phase " << phase_us << " us";
    EXPECT_LE(cycles_late, 2) << "phase " << phase_us << " us";
  }
}

}  // namespace
}  // namespace concerto::fri
