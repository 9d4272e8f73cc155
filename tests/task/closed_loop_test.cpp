// Whole cycles in a simple simulation (joints integrate the commanded velocity exactly):
// joint bounds, recovery rows and constraint rows assembled into one prioritized QP,
// solved, integrated. A pose task converges as exp(-K t); a joint that starts just outside
// its range never moves further out and returns within the acceleration limit; the cycle
// does not allocate.
#include <cmath>
#include <memory>

#include <gtest/gtest.h>

#include "concerto/qp/hierarchical_solver.hpp"
#include "concerto/task/position_constraint.hpp"
#include "concerto/task/qp_assembly.hpp"
#include "support/allocation_counter.hpp"
#include "task_fixture.hpp"

namespace concerto::test {
namespace {

using Solver = qp::HierarchicalSolver<kColumns, 0, 32, 3>;
constexpr double kDt = 0.001;  // s

task::JointLimits<7> iiwa_limits() {
  task::JointLimits<7> l;
  for (int j = 0; j < 7; ++j) {
    const ChainSegment* s = robots::kKukaIiwa14.joint(j);
    l.position_min[j] = s->lower;
    l.position_max[j] = s->upper;
    l.velocity_max[j] = s->velocity;
  }
  l.acceleration_max.setConstant(10.0);
  return l;
}

// One arm, a list of constraints: each cycle assembles, solves and integrates.
struct ArmSimulation {
  ArmContext ctx;
  ArmLayout layout = make_arm_layout();
  task::JointLimits<7> limits = iiwa_limits();
  Vector7 q;
  Vector7 qdot = Vector7::Zero();
  task::JointVelocityBounds<7> bounds;
  std::unique_ptr<ArmProblem> problem = std::make_unique<ArmProblem>();
  std::unique_ptr<Solver> solver = std::make_unique<Solver>();
  double worst_bound_violation = 0.0;  // rad/s, of qdot against the hard bounds
  double largest_velocity_step = 0.0;  // max |qdot_k - qdot_k-1| - a dt, rad/s

  explicit ArmSimulation(const Vector7& start) : ctx(make_arm_context(start)), q(start) {
    layout = ArmLayout{};
    layout.place<Arm>(0);  // no feature variable in these tests
  }

  template <class... C>
  [[nodiscard]] qp::QpStatus cycle(C&... constraints) {
    if (task::joint_velocity_bounds(limits, q, qdot, kDt, bounds) != task::JointLimitStatus::kOk)
      return qp::QpStatus::kInvalidInput;
    const int rows = task::kRowsOf<C...> + bounds.outside_count;
    if (!problem->resize(7, 0, rows)) return qp::QpStatus::kInvalidInput;
    task::set_joint_bounds<Arm>(layout, bounds, *problem);
    ArmWriter writer(*problem, layout);
    if (!task::write_recovery_rows<Arm>(writer, bounds, 1.0)) return qp::QpStatus::kInvalidInput;
    if (!task::write_constraints(ctx, writer, 1.0, constraints...)) return qp::QpStatus::kInvalidInput;
    const qp::QpStatus status = solver->solve(*problem, qp::QpSettings{});
    if (status != qp::QpStatus::kOptimal) return status;
    const Vector7 next = solver->x().head<7>();
    for (int j = 0; j < 7; ++j) {
      worst_bound_violation =
          std::max({worst_bound_violation, bounds.lower[j] - next[j], next[j] - bounds.upper[j]});
      largest_velocity_step = std::max(largest_velocity_step, std::abs(next[j] - qdot[j]) - limits.acceleration_max[j] * kDt);
    }
    qdot = next;
    q += qdot * kDt;
    ctx.set_values<Arm>(q);
    return status;
  }
};

TEST(ClosedLoop, PoseTaskConvergesExponentially) {
  ArmSimulation sim(arm_home());
  const Frame start = sim.ctx.kinematics<Arm>().flange();
  Frame target;
  target.origin = start.origin + Eigen::Vector3d(0.03, -0.02, 0.04);  // 5.4 cm
  target.rotation = Eigen::AngleAxisd(0.1, Eigen::Vector3d(0, 1, 1).normalized()).toRotationMatrix() * start.rotation;
  auto pose = task::position_constraint(expr::flange<Arm>(), expr::constant(target), 4.0);
  const double initial_position = (target.origin - start.origin).norm();
  // Velocities start at rest: the first cycles are acceleration-limited. Let them pass
  // (0.2 s), then the error must decay as (1 - K dt)^k, the discrete exp(-K t).
  for (int k = 0; k < 200; ++k) ASSERT_EQ(sim.cycle(pose), qp::QpStatus::kOptimal) << k;
  const double at_200 = pose.error.head<3>().norm();
  const double angle_200 = pose.error.tail<3>().norm();
  EXPECT_LT(at_200, initial_position);
  for (int k = 200; k < 700; ++k) ASSERT_EQ(sim.cycle(pose), qp::QpStatus::kOptimal) << k;
  const double decay = std::pow(1.0 - 4.0 * kDt, 500);  // about exp(-2)
  EXPECT_NEAR(pose.error.head<3>().norm() / at_200, decay, 0.02 * decay);
  EXPECT_NEAR(pose.error.tail<3>().norm() / angle_200, decay, 0.02 * decay);
  EXPECT_LE(sim.worst_bound_violation, 1e-9);
  EXPECT_LE(sim.largest_velocity_step, 1e-9);
}

// Joint 3 starts 0.02 rad beyond its upper limit and a joint task pulls it further out at
// a lower level: it never moves outward, returns toward its range at the recovery rate,
// and its velocity never steps by more than the acceleration limit.
TEST(ClosedLoop, JointStartingOutsideReturnsWithoutASlam) {
  Vector7 start = arm_home();
  const double limit = robots::kKukaIiwa14.joint(3)->upper;
  start[3] = limit + 0.02;
  ArmSimulation sim(start);
  auto outward = task::position_constraint(expr::joint<Arm>(3), expr::constant(limit + 0.5), 2.0);
  outward.level = 2;
  double previous = sim.q[3];
  for (int k = 0; k < 3000; ++k) {
    ASSERT_EQ(sim.cycle(outward), qp::QpStatus::kOptimal) << k;
    ASSERT_LE(sim.q[3], previous + 1e-12) << k;  // never further out
    previous = sim.q[3];
  }
  // The recovery row (level 1, recovery_gain 1/s) wins over the outward task (level 2): the
  // excess decays as exp(-t), 0.02 e^-3 after 3 s (the first 2 ms accelerate from rest).
  EXPECT_NEAR((sim.q[3] - limit) / 0.02, std::exp(-3.0), 0.03 * std::exp(-3.0));
  EXPECT_LE(sim.largest_velocity_step, 1e-9);
  EXPECT_LE(sim.worst_bound_violation, 1e-9);
}

TEST(ClosedLoop, CyclesDoNotAllocate) {
  ArmSimulation sim(arm_home());
  Frame target = sim.ctx.kinematics<Arm>().flange();
  target.origin += Eigen::Vector3d(0.05, 0.0, -0.03);
  auto pose = task::position_constraint(expr::flange<Arm>(), expr::constant(target), 4.0);
  auto joint = task::position_constraint(expr::joint<Arm>(2), expr::constant(0.0), 1.0);
  joint.level = 2;
  ASSERT_EQ(sim.cycle(pose, joint), qp::QpStatus::kOptimal);  // first solve outside the scope
  CountingScope scope;
  for (int k = 0; k < 2000; ++k) ASSERT_EQ(sim.cycle(pose, joint), qp::QpStatus::kOptimal) << k;
  EXPECT_EQ(scope.allocations(), 0u);
  // Positive control: the counter is live in this binary.
  CountingScope control;
  auto* p = new double(1.0);
  escape(p);
  delete p;
  EXPECT_GE(control.allocations(), 1u);
}

}  // namespace
}  // namespace concerto::test
