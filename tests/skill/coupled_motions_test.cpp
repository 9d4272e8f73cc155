// Master-slave and peers on real motions of both arms (CartesianMotion of the iiwa and of
// the LWR4): the slave's gap to the master decays at the coupling gain's rate; peers settle
// at (r1 - r2) / 2K from their nominal rates, and when one is pushed back both slow down.
#include <cmath>

#include <gtest/gtest.h>

#include "concerto/skill/admittance.hpp"
#include "concerto/skill/cartesian_motion.hpp"
#include "concerto/skill/master_slave.hpp"
#include "concerto/skill/peers.hpp"
#include "concerto/skill/weight_scaling.hpp"
#include "skill_simulation.hpp"

namespace concerto::test {
namespace {

using IiwaMotion = skill::CartesianMotion<SimArm, SimChi>;
using LwrMotion = skill::CartesianMotion<SimLwr, SimChi2>;
using Vector6 = Eigen::Matrix<double, 6, 1>;

void aim(SkillSimulation& sim, IiwaMotion& a, LwrMotion& b, double speed_a, double speed_b) {
  a.parameters.target = sim.ctx.kinematics<SimArm>().flange();
  a.parameters.target.origin += Eigen::Vector3d(0.0, -0.4, 0.0);
  a.parameters.limits = {speed_a, 0.5, 0.5, 1.0};
  b.parameters.target = sim.ctx.kinematics<SimLwr>().flange();
  b.parameters.target.origin += Eigen::Vector3d(0.2, 0.0, 0.2);
  b.parameters.limits = {speed_b, 0.5, 0.5, 1.0};
}

// The slave is put 0.05 ahead in s (its chi moved while cruising): the coupling row
// d s_slave = ds_master + K (s_master - s_slave) closes the gap as (1 - K dt)^k. (Ahead, so
// that closing it slows the slave: catching up from behind is held to the profile's
// acceleration limit by design and would not be a pure exponential.)
TEST(CoupledMotions, SlaveGapDecaysAtTheGain) {
  SkillSimulation sim;
  auto ms = skill::master_slave(IiwaMotion{}, LwrMotion{}, 3.0);
  aim(sim, ms.first, ms.second, 0.08, 0.2);
  ms.activate(sim.ctx);
  for (int k = 0; k < 400; ++k) ASSERT_TRUE(sim.cycle(ms)) << k;  // both cruising, in step
  Eigen::Matrix<double, 1, 1> ahead;
  ahead << sim.chi2() + 0.05;
  sim.ctx.set_values<SimChi2>(ahead);
  ms.second.step(sim.ctx, sim.dt);
  ASSERT_TRUE(sim.cycle(ms));
  const double gap_0 = ms.first.progress() - ms.second.progress();
  for (int k = 0; k < 500; ++k) ASSERT_TRUE(sim.cycle(ms)) << k;
  const double gap = ms.first.progress() - ms.second.progress();
  const double expected = gap_0 * std::pow(1.0 - 3.0 * sim.dt, 500);
  EXPECT_NEAR(gap, expected, 0.02 * std::abs(expected));
  EXPECT_LE(sim.worst_bound_violation, 1e-9);
}

// Nominal cruise rates r1 = 0.08 / 0.4 = 0.2 /s and r2 = 0.1 / 0.283 = 0.354 /s, K = 2: the
// gap s1 - s2 settles at (r1 - r2) / (2 K) = -0.0384. A 20 N push on the iiwa hands it over
// to its admittance (weight scaling on |F|: w = 0.998), its progress stops, and through the
// coupling the LWR4 slows down too.
TEST(CoupledMotions, PeersSettleAndBothAdapt) {
  SkillSimulation sim;
  auto pushed = skill::weight_scaling(IiwaMotion{}, skill::Admittance<SimArm, kWrenchSlot>{},
                                      expr::norm(expr::input<expr::Vector3, kWrenchSlot>()), 0.2, 3.0);
  auto p = skill::peers(pushed, LwrMotion{}, 2.0);
  aim(sim, p.first.first, p.second, 0.08, 0.1);
  p.activate(sim.ctx);
  const double r1 = 0.08 / 0.4;
  const double r2 = 0.1 / std::sqrt(0.08);
  double lwr_rate_before = 0.0, lwr_rate_push = 0.0, iiwa_rate_push = 0.0, gap_before = 0.0;
  for (int k = 0; k < 2200; ++k) {
    const double t = k * sim.dt;
    Vector6 w = Vector6::Zero();
    if (t >= 1.5) w[1] = 20.0;  // against the iiwa's -y motion
    sim.set_wrench(w);
    ASSERT_TRUE(sim.cycle(p)) << k;
    if (k + 1 == 1500) {
      gap_before = p.first.progress() - p.second.progress();
      lwr_rate_before = p.second.progress_rate();
    }
    if (k + 1 == 2200) {
      lwr_rate_push = p.second.progress_rate();
      iiwa_rate_push = p.first.progress_rate();
    }
  }
  EXPECT_NEAR(gap_before, (r1 - r2) / (2.0 * 2.0), 0.002);
  EXPECT_NEAR(p.progress(), 0.5 * (p.first.progress() + p.second.progress()), 1e-15);
  EXPECT_LT(iiwa_rate_push, 0.05 * r1);            // the pushed one stops
  EXPECT_LT(lwr_rate_push, 0.5 * lwr_rate_before);  // and its peer adapts
  EXPECT_LE(sim.worst_bound_violation, 1e-9);
}

}  // namespace
}  // namespace concerto::test
