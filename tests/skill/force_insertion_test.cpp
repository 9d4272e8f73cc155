// ForceInsertion in the simple simulation: against a press fit (10 N resisting while in
// the hole) the insertion speed is the row balance the header states, the lateral axes
// hold, and the depth is reached; blocked by a stiff wall (10 kN/m) short of the depth,
// the contact force settles at F_d + w_p v_nom / (w_f k_f) and the skill never finishes.
#include <cmath>

#include <gtest/gtest.h>

#include "concerto/skill/force_insertion.hpp"
#include "skill_simulation.hpp"

namespace concerto::test {
namespace {

using Insertion = skill::ForceInsertion<SimArm, kWrenchSlot>;
using Vector6 = Eigen::Matrix<double, 6, 1>;

struct InsertionRun {
  double mid_speed = 0.0;        // n'v at 0.3 s, m/s
  double worst_lateral = 0.0;    // m
  double done_time = -1.0;       // s
  double final_contact_force = 0.0;  // N
  double final_progress = 0.0;
};

// Press fit: 10 N against the motion once inside (depth > 0); a wall at wall_depth.
InsertionRun run(double wall_depth) {
  SkillSimulation sim;
  const Eigen::Vector3d n(0.0, 0.0, -1.0);
  const Eigen::Vector3d p0 = sim.ctx.kinematics<SimArm>().flange().origin;
  Insertion ins;
  ins.parameters.axis = n;
  ins.parameters.depth = 0.02;
  ins.parameters.desired_force = 15.0;
  ins.parameters.force_gain = 0.005;
  ins.parameters.nominal_speed = 0.01;
  ins.parameters.force_weight = 10.0;
  ins.activate(sim.ctx);
  InsertionRun r;
  double previous_depth = 0.0;
  for (int k = 0; k < 3000; ++k) {
    const double depth = n.dot(sim.ctx.kinematics<SimArm>().flange().origin - p0);
    const double contact = (depth > 0.0 ? 10.0 : 0.0) + 1e4 * std::max(depth - wall_depth, 0.0);
    Vector6 w = Vector6::Zero();
    w.head<3>() = -contact * n;
    sim.set_wrench(w);
    EXPECT_TRUE(sim.cycle(ins)) << k;
    const double now = n.dot(sim.ctx.kinematics<SimArm>().flange().origin - p0);
    if (k + 1 == 300) r.mid_speed = (now - previous_depth) / sim.dt;
    previous_depth = now;
    r.worst_lateral = std::max(r.worst_lateral, ins.lateral_error().norm());
    if (r.done_time < 0.0 && ins.done()) r.done_time = sim.ctx.time();
    r.final_contact_force = contact;
  }
  r.final_progress = ins.progress();
  return r;
}

TEST(ForceInsertion, PressFitAtTheRowBalance) {
  const InsertionRun r = run(1.0);  // no wall
  // (w_f k_f (F_d - 10 N) + w_p v_nom) / (w_f + w_p) = (10 * 0.025 + 0.01) / 11.
  const double expected = (10.0 * 0.005 * (15.0 - 10.0) + 0.01) / 11.0;
  EXPECT_NEAR(r.mid_speed, expected, 0.01 * expected);
  EXPECT_LE(r.worst_lateral, 1e-4);
  EXPECT_GT(r.done_time, 0.0);
  EXPECT_NEAR(r.done_time, 0.02 / expected, 0.02);  // within a few cycles of acceleration
}

TEST(ForceInsertion, BlockedByAWallSettlesAtTheStatedForce) {
  const InsertionRun r = run(0.014);  // 70 % of the depth
  const double expected = 15.0 + 0.01 / (10.0 * 0.005);  // 15.2 N
  EXPECT_NEAR(r.final_contact_force, expected, 0.01 * expected);
  EXPECT_LT(r.final_progress, 0.75);
  EXPECT_LT(r.done_time, 0.0);  // never done
}

}  // namespace
}  // namespace concerto::test
