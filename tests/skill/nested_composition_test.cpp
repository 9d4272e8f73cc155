// The nested composition of the issue on both arms: master_slave(weight_scaling(
// CartesianMotion of the iiwa, Admittance, |F|), CartesianMotion of the LWR4). Weight
// scaling under sensor noise and under a 20 N push, the slave following the master and
// stopping with it, the joint velocity steps, and 10,000 cycles without an allocation.
#include <cmath>

#include <gtest/gtest.h>

#include "nested_composition.hpp"
#include "support/allocation_counter.hpp"

namespace concerto::test {
namespace {

TEST(NestedComposition, WeightScalingNoiseAndPushAndTheSlaveFollows) {
  SkillSimulation sim;
  Nested n = make_nested(sim);
  Disturbance d;
  double worst_w_noise = 0.0, least_w_push = 1.0;
  double worst_master_rate_push = 0.0, worst_slave_rate_push = 0.0;
  double worst_gap = 0.0;
  double s_at_push_end = 0.0;
  double worst_velocity_step = 0.0;  // |qdot_k - qdot_k-1| - a dt over both arms, rad/s
  SimVector7 previous = sim.qdot, previous2 = sim.qdot2;
  for (int k = 0; k < 2500; ++k) {
    const double t = k * sim.dt;
    sim.set_wrench(d.at(t, true));
    ASSERT_TRUE(sim.cycle(n)) << k;
    const double w = n.first.w;
    if (t < 1.0) worst_w_noise = std::max(worst_w_noise, w);
    if (t >= 1.0 && t < 2.0) least_w_push = std::min(least_w_push, w);
    if (t >= 1.2 && t < 2.0) {
      worst_master_rate_push = std::max(worst_master_rate_push, std::abs(n.first.first.progress_rate()));
      worst_slave_rate_push = std::max(worst_slave_rate_push, std::abs(n.second.progress_rate()));
    }
    worst_gap = std::max(worst_gap, std::abs(n.second.progress() - n.first.first.progress()));
    if (k + 1 == 2000) s_at_push_end = n.progress();
    worst_velocity_step = std::max({worst_velocity_step, ((sim.qdot - previous).cwiseAbs().array() - 10.0 * sim.dt).maxCoeff(),
                                    ((sim.qdot2 - previous2).cwiseAbs().array() - 10.0 * sim.dt).maxCoeff()});
    previous = sim.qdot;
    previous2 = sim.qdot2;
  }
  const double nominal = 0.08 / 0.4;  // the master's cruise rate of s, 1/s
  EXPECT_LT(worst_w_noise, 0.05);
  EXPECT_GT(least_w_push, 0.95);
  EXPECT_LT(worst_master_rate_push, 0.05 * nominal);  // the progress stops under the push
  EXPECT_LT(worst_slave_rate_push, 0.05 * nominal);   // and the slave with it
  EXPECT_LT(worst_gap, 0.01);                         // the slave never runs ahead
  EXPECT_LE(worst_velocity_step, 1e-9);
  EXPECT_LE(sim.worst_bound_violation, 1e-9);
  // It resumes after the push within the acceleration limit: 0.5 s at the cruise rate 0.2 /s
  // less the ramp from rest at A = 0.5 / 0.4 = 1.25 /s^2 (0.2^2 / (2 A) = 0.016).
  EXPECT_NEAR(n.progress() - s_at_push_end, 0.5 * nominal - 0.016, 0.005);
}

TEST(NestedComposition, TenThousandCyclesDoNotAllocate) {
  SkillSimulation sim;
  Nested n = make_nested(sim);
  Disturbance d;
  sim.set_wrench(d.at(0.0, false));
  ASSERT_TRUE(sim.cycle(n));
  CountingScope scope;
  for (int k = 1; k < 10000; ++k) {
    sim.set_wrench(d.at(k * sim.dt, true));
    ASSERT_TRUE(sim.cycle(n)) << k;
  }
  EXPECT_EQ(scope.allocations(), 0u);
  CountingScope control;
  auto* p = new double(2.0);
  escape(p);
  delete p;
  EXPECT_GE(control.allocations(), 1u);
}

}  // namespace
}  // namespace concerto::test
