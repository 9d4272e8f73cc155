// A simple simulation for skill tests: one iiwa14 and one feature variable, joints and chi
// integrating the commanded velocities exactly, one prioritized QP per cycle assembled
// from the joint limits and a skill's rows, the measured wrench in input slot 0.
#pragma once

#include <algorithm>
#include <memory>

#include <Eigen/Core>
#include <gtest/gtest.h>

#include "concerto/expr.hpp"
#include "concerto/qp/hierarchical_solver.hpp"
#include "concerto/task/qp_assembly.hpp"
#include "concerto/task/task_row_writer.hpp"
#include "robots/kuka_iiwa14.hpp"

namespace concerto::test {

using SimArm = expr::JointGroup<0, 7>;
using SimChi = expr::FeatureGroup<5, 1>;
using SimSpace = expr::VariableSpace<SimArm, SimChi>;
using SimContext = expr::EvalContext<SimSpace, 16, 16>;
using SimLayout = expr::ColumnLayout<SimSpace>;
using SimProblem = qp::HierarchicalProblem<8, 0, 48>;
using SimSolver = qp::HierarchicalSolver<8, 0, 48, 3>;
using SimWriter = task::TaskRowWriter<SimProblem, SimLayout>;
using SimVector7 = Eigen::Matrix<double, 7, 1>;
constexpr int kWrenchSlot = 0;  // [F; tau], base coordinates

inline SimVector7 sim_home() {
  SimVector7 q;
  q << 0.3, 0.6, -0.2, -1.2, 0.4, 0.8, 0.1;
  return q;
}

struct SkillSimulation {
  double dt = 0.001;  // s
  SimContext ctx;
  SimLayout layout;
  task::JointLimits<7> limits;
  SimVector7 q = sim_home();
  SimVector7 qdot = SimVector7::Zero();
  double chidot = 0.0;
  task::JointVelocityBounds<7> bounds;
  std::unique_ptr<SimProblem> problem = std::make_unique<SimProblem>();
  std::unique_ptr<SimSolver> solver = std::make_unique<SimSolver>();
  double worst_bound_violation = 0.0;  // of qdot against this cycle's hard bounds, rad/s

  SkillSimulation() {
    EXPECT_EQ(ctx.set_chain<SimArm>(robots::kKukaIiwa14), ChainStatus::kOk);
    ctx.set_values<SimArm>(q);
    layout.place<SimArm>(0);
    layout.place<SimChi>(7);
    for (int j = 0; j < 7; ++j) {
      const ChainSegment* s = robots::kKukaIiwa14.joint(j);
      limits.position_min[j] = s->lower;
      limits.position_max[j] = s->upper;
      limits.velocity_max[j] = s->velocity;
    }
    limits.acceleration_max.setConstant(10.0);
  }
  [[nodiscard]] double chi() const { return ctx.values<SimChi>()[0]; }
  void set_wrench(const Eigen::Matrix<double, 6, 1>& w) {
    for (int i = 0; i < 6; ++i) ctx.inputs()[kWrenchSlot + i] = w[i];
  }

  // One cycle of skill s: assemble, solve, integrate, step. False on any failure.
  template <class S>
  [[nodiscard]] bool cycle(S& s) {
    if (task::joint_velocity_bounds(limits, q, qdot, dt, bounds) != task::JointLimitStatus::kOk) return false;
    if (!problem->resize(8, 0, S::kRows + bounds.outside_count)) return false;
    task::set_joint_bounds<SimArm>(layout, bounds, *problem);
    SimWriter writer(*problem, layout);
    if (!task::write_recovery_rows<SimArm>(writer, bounds, 1.0)) return false;
    if (!s.write_task_rows(ctx, writer, {}) || !s.write_progress_rows(ctx, writer, {})) return false;
    if (solver->solve(*problem, qp::QpSettings{}) != qp::QpStatus::kOptimal) return false;
    const auto& x = solver->x();
    for (int j = 0; j < 7; ++j)
      worst_bound_violation = std::max({worst_bound_violation, bounds.lower[j] - x[j], x[j] - bounds.upper[j]});
    qdot = x.head<7>();
    chidot = x[7];
    q += qdot * dt;
    Eigen::Matrix<double, 1, 1> c;
    c << chi() + chidot * dt;
    ctx.set_values<SimArm>(q);
    ctx.set_values<SimChi>(c);
    ctx.set_time(ctx.time() + dt);
    s.step(ctx, dt);
    return true;
  }
};

}  // namespace concerto::test
