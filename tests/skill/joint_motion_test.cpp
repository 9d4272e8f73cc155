// JointMotion and Hold in the simple simulation: the goal reached with all joints
// synchronized on the straight line and the nominal profile followed; a held robot
// returns to its hold positions at the gain's rate after being displaced.
#include <cmath>

#include <gtest/gtest.h>

#include "concerto/skill/hold.hpp"
#include "concerto/skill/joint_motion.hpp"
#include "skill_simulation.hpp"

namespace concerto::test {
namespace {

using Motion = skill::JointMotion<SimArm, SimChi>;

TEST(JointMotion, ReachesTheGoalSynchronized) {
  SkillSimulation sim;
  Motion m;
  const SimVector7 start = sim.q;
  SimVector7 d;
  d << 0.4, -0.3, 0.2, 0.5, -0.6, 0.3, 0.8;
  m.parameters.goal = start + d;
  m.parameters.velocity_max << 0.5, 0.5, 0.6, 0.6, 0.8, 0.8, 0.3;
  m.parameters.acceleration_max.setConstant(1.0);
  m.activate(sim.ctx);
  const double duration = m.profile().duration();
  // Joint 6 (0.8 rad at 0.3 rad/s) alone needs more than 0.8 / 0.3 s: the synchronized
  // profile takes at least that.
  ASSERT_GE(duration, 0.8 / 0.3);
  double worst_profile_gap = 0.0;
  double worst_line_gap = 0.0;  // rad, distance from the straight line in joint space
  for (int k = 0; k < static_cast<int>((duration + 1.0) / sim.dt); ++k) {
    ASSERT_TRUE(sim.cycle(m)) << k;
    worst_profile_gap = std::max(worst_profile_gap, std::abs(m.progress() - m.profile().chi_profile().chi((k + 1) * sim.dt)));
    const SimVector7 moved = sim.q - start;
    const double along = moved.dot(d) / d.squaredNorm();
    worst_line_gap = std::max(worst_line_gap, (moved - along * d).norm());
    for (int j = 0; j < 7; ++j) ASSERT_LE(std::abs(sim.qdot[j]), m.parameters.velocity_max[j] * (1.0 + 1e-6) + 1e-9);
  }
  EXPECT_TRUE(m.done());
  EXPECT_LE(worst_profile_gap, 0.01);
  EXPECT_LE(worst_line_gap, 1e-4);
  EXPECT_LE((sim.q - m.parameters.goal).cwiseAbs().maxCoeff(), 1e-6);
}

TEST(Hold, ReturnsAtTheGainsRate) {
  SkillSimulation sim;
  skill::Hold<SimArm> h;
  h.parameters.gain = 4.0;
  h.activate(sim.ctx);
  const SimVector7 held = sim.q;
  sim.q[2] += 0.01;  // displaced by hand (an impact)
  sim.ctx.set_values<SimArm>(sim.q);
  for (int k = 0; k < 100; ++k) ASSERT_TRUE(sim.cycle(h)) << k;  // the first cycles accelerate from rest
  const double at_100 = sim.q[2] - held[2];
  for (int k = 0; k < 500; ++k) ASSERT_TRUE(sim.cycle(h)) << k;
  const double decay = std::pow(1.0 - 4.0 * sim.dt, 500);
  EXPECT_NEAR((sim.q[2] - held[2]) / at_100, decay, 0.02 * decay);
  EXPECT_LE((sim.q - held).norm(), 0.01 * decay * 1.02);  // the other joints stayed
}

}  // namespace
}  // namespace concerto::test
