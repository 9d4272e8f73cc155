// GuardedMotion in the simple simulation against a stiff surface (10 kN/m) 3 cm ahead:
// the time-based estimate before contact, one contact event when the force crosses the
// threshold, and the flange stopping there instead of pressing on.
#include <cmath>

#include <gtest/gtest.h>

#include "concerto/skill/guarded_motion.hpp"
#include "skill_simulation.hpp"

namespace concerto::test {
namespace {

using Guarded = skill::GuardedMotion<SimArm, kWrenchSlot>;
using Vector6 = Eigen::Matrix<double, 6, 1>;

TEST(GuardedMotion, StopsOnContact) {
  SkillSimulation sim;
  const Eigen::Vector3d n(0.0, 0.0, -1.0);  // moving down
  const double stiffness = 1e4;             // N/m
  const double gap = 0.03;                  // m to the surface
  const Frame start = sim.ctx.kinematics<SimArm>().flange();
  Guarded g;
  g.parameters.direction = n;
  g.parameters.speed = 0.02;
  g.parameters.force_threshold = 10.0;
  g.parameters.expected_distance = gap;
  g.parameters.max_distance = 0.1;
  g.activate(sim.ctx);
  int events = 0;
  double event_time = -1.0;
  double worst_force = 0.0;
  double estimate_at_1s = -1.0;
  for (int k = 0; k < 4000; ++k) {
    const double depth = n.dot(sim.ctx.kinematics<SimArm>().flange().origin - start.origin) - gap;
    const double force = stiffness * std::max(depth, 0.0);  // N, pushing back against n
    Vector6 w = Vector6::Zero();
    w.head<3>() = -force * n;
    sim.set_wrench(w);
    ASSERT_TRUE(sim.cycle(g)) << k;
    worst_force = std::max(worst_force, force);
    if (g.contact_event()) {
      ++events;
      event_time = sim.ctx.time();
    }
    if (k + 1 == 1000) estimate_at_1s = g.progress();
  }
  EXPECT_NEAR(estimate_at_1s, 0.02 * 1.0 / gap, 1e-9);  // speed t / expected distance
  EXPECT_EQ(events, 1);
  // The target's time derivative is fed forward, so the flange tracks the sliding target
  // without lag (a few cycles of acceleration from rest aside): it reaches the surface at
  // gap / speed = 1.5 s and has pressed 1 mm (10 N) 0.05 s later.
  EXPECT_NEAR(event_time, 1.55, 0.005);
  EXPECT_TRUE(g.contact());
  EXPECT_EQ(g.progress(), 1.0);
  // Stopped at the flange's pose of the contact: the force stays near the threshold.
  EXPECT_LT(worst_force, 12.0);
}

}  // namespace
}  // namespace concerto::test
