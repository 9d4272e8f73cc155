// CartesianMotion alone and in parallel with Admittance, in the simple simulation: the
// target reached, the nominal profile followed, and the weighted balance of DESIGN.md
// section 1 under a push (the numbers, derived in the comments before the test).
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "concerto/skill/admittance.hpp"
#include "concerto/skill/cartesian_motion.hpp"
#include "concerto/skill/parallel.hpp"
#include "skill_simulation.hpp"

namespace concerto::test {
namespace {

using Motion = skill::CartesianMotion<SimArm, SimChi>;
using Push = skill::Admittance<SimArm, kWrenchSlot>;
using Vector6 = Eigen::Matrix<double, 6, 1>;
// The QP holds chidot's hard bound to its primal tolerance (1e-9 for a bound below 1): a
// measured chi acceleration may exceed the limit by that over dt.
constexpr double kRateTolerance = 1e-9;

Eigen::Vector3d rotation_vector(const Eigen::Matrix3d& r) {
  const Eigen::AngleAxisd aa(Eigen::Quaterniond(r).normalized());
  return aa.angle() * aa.axis();
}

TEST(CartesianMotion, ReachesItsTargetAlongTheNominalProfile) {
  SkillSimulation sim;
  const Frame start = sim.ctx.kinematics<SimArm>().flange();
  Motion m;
  m.parameters.target.origin = start.origin + Eigen::Vector3d(0.12, -0.1, 0.08);
  m.parameters.target.rotation =
      Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, -1, 2).normalized()).toRotationMatrix() * start.rotation;
  m.parameters.limits = {0.1, 0.5, 0.5, 1.0};
  m.activate(sim.ctx);
  const double duration = m.profile().duration();
  ASSERT_GT(duration, 1.0);
  double worst_profile_gap = 0.0;
  int k = 0;
  for (; k < static_cast<int>((duration + 1.0) / sim.dt); ++k) {
    ASSERT_TRUE(sim.cycle(m)) << k;
    worst_profile_gap = std::max(worst_profile_gap, std::abs(m.progress() - m.profile().chi((k + 1) * sim.dt)));
  }
  EXPECT_TRUE(m.done());
  EXPECT_LE(worst_profile_gap, 0.01);  // s(t) within 1 % of the nominal profile
  const Frame end = sim.ctx.kinematics<SimArm>().flange();
  EXPECT_LE((end.origin - m.parameters.target.origin).norm(), 1e-4);
  EXPECT_LE(rotation_vector(m.parameters.target.rotation * end.rotation.transpose()).norm(), 1e-3);
  EXPECT_LE(sim.worst_bound_violation, 1e-9);
}

// A pure rotation is timed by the angular limits alone.
TEST(CartesianMotion, PureRotation) {
  SkillSimulation sim;
  const Frame start = sim.ctx.kinematics<SimArm>().flange();
  Motion m;
  m.parameters.target = start;
  m.parameters.target.rotation = Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitZ()).toRotationMatrix() * start.rotation;
  m.parameters.limits = {0.1, 0.5, 0.2, 0.4};
  m.activate(sim.ctx);
  EXPECT_NEAR(m.profile().duration(), 0.4 / 0.2 + 0.2 / 0.4, 1e-9);  // trapezoid: L/v + v/a
  for (int k = 0; k < 3500; ++k) ASSERT_TRUE(sim.cycle(m)) << k;
  const Frame end = sim.ctx.kinematics<SimArm>().flange();
  EXPECT_LE((end.origin - start.origin).norm(), 1e-4);
  EXPECT_LE(rotation_vector(m.parameters.target.rotation * end.rotation.transpose()).norm(), 1e-3);
}

// The push scenario of the issue: a 0.5 m path at 0.1 m/s (a = 0.5 m/s^2, so cruising from
// 0.2 s to 5 s), K = 4 /s, admittance 0.0025 (m/s)/N so that 20 N alone moves the flange at
// 5 cm/s, the push against the motion from t = 1 s to t = 2 s. Along the path, with u = L
// chidot and v the flange speed, the cycle minimizes
//   w_t (v - u - K e)^2 + w_p (u - 0.1)^2 + w_a (v + 0.05)^2,
// whose equilibrium (v = u, e constant) is u = (0.1 w_p - 0.05 w_a) / (w_p + w_a) and
// K e = -w_p (0.1 - u) / w_t ... worked out: w_t = 10, w_p = 1, w_a = 1 gives u = 0.025 m/s
// (25 % of nominal) and |e| = 1.9 mm; w_t = 1, w_p = 100 gives u = 0.0985 m/s (98.5 %) and
// e = 3.7 cm at equilibrium (time constant about 1 / K, so past 2 cm within the 1 s push).
struct PushRun {
  double advance = 0.0;          // s(2 s) - s(1 s)
  double nominal = 0.0;          // the same without the push
  double worst_path_error = 0.0;  // |flange - path pose at chi| during the push, m
  double final_path_error = 0.0;  // at the end of the push, m
  double worst_acceleration_after = 0.0;  // max (chidot_k - chidot_k-1) / dt after the push, 1/s^2
  double chi_acceleration_limit = 0.0;    // the profile's A, 1/s^2
};

PushRun run_push(double task_weight, double progress_weight) {
  SkillSimulation sim;
  const Frame start = sim.ctx.kinematics<SimArm>().flange();
  const Eigen::Vector3d direction = Eigen::Vector3d(0.0, -1.0, 0.0);
  auto skill = skill::parallel(Motion{}, Push{});
  skill.first.parameters.target = start;
  skill.first.parameters.target.origin += 0.5 * direction;
  skill.first.parameters.limits = {0.1, 0.5, 0.5, 1.0};
  skill.first.parameters.task_gain = 4.0;
  skill.first.weights = {task_weight, progress_weight};
  skill.second.parameters.linear_gain = 0.0025;
  skill.second.weights = {1.0, 1.0};
  skill.activate(sim.ctx);
  PushRun r;
  r.chi_acceleration_limit = skill.first.profile().chiddot_limit();
  const Motion& m = skill.first;
  double previous_rate = 0.0;
  for (int k = 0; k < 4000; ++k) {
    const double t = k * sim.dt;
    Vector6 w = Vector6::Zero();
    if (t >= 1.0 && t < 2.0) w.head<3>() = -20.0 * direction;
    sim.set_wrench(w);
    EXPECT_TRUE(sim.cycle(skill)) << k;
    if (k + 1 == 1000) r.advance = -m.progress();
    if (k + 1 == 2000) {
      r.advance += m.progress();
      r.final_path_error = m.path_error().head<3>().norm();
    }
    if (t >= 1.0 && t < 2.0) r.worst_path_error = std::max(r.worst_path_error, m.path_error().head<3>().norm());
    if (t >= 2.0)
      r.worst_acceleration_after = std::max(r.worst_acceleration_after, (m.progress_rate() - previous_rate) / sim.dt);
    previous_rate = m.progress_rate();
  }
  r.nominal = m.profile().chi(2.0) - m.profile().chi(1.0);
  EXPECT_LE(sim.worst_bound_violation, 1e-9);
  std::printf("w_t %g w_p %g: s advanced %.4f of nominal %.4f during the push, path error up to %.2f mm (%.2f mm at its end)\n",
              task_weight, progress_weight, r.advance, r.nominal, 1e3 * r.worst_path_error, 1e3 * r.final_path_error);
  return r;
}

TEST(CartesianMotionWithAdmittance, TaskWeightsDominateProgressYields) {
  const PushRun r = run_push(10.0, 1.0);
  EXPECT_NEAR(r.nominal, 0.2, 1e-9);
  EXPECT_LE(r.advance, 0.3 * r.nominal);
  EXPECT_LE(r.worst_path_error, 0.005);
  EXPECT_LE(r.worst_acceleration_after, r.chi_acceleration_limit + kRateTolerance / 0.001);
  EXPECT_GT(r.worst_acceleration_after, 0.5 * r.chi_acceleration_limit);  // it did resume
}

TEST(CartesianMotionWithAdmittance, ProgressWeightsDominateTheFlangeDeviates) {
  const PushRun r = run_push(1.0, 100.0);
  EXPECT_GE(r.advance, 0.98 * r.nominal);
  EXPECT_GT(r.final_path_error, 0.02);
  EXPECT_LE(r.worst_acceleration_after, r.chi_acceleration_limit + kRateTolerance / 0.001);
}

}  // namespace
}  // namespace concerto::test
