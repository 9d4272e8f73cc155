// A simple simulation for skill tests: an iiwa14 and an LWR4 and a feature variable for
// each, joints and chis integrating the commanded velocities exactly, one prioritized QP
// per cycle assembled from both robots' joint limits and a skill's rows, the measured
// wrench on the iiwa in input slot 0, on the LWR4 in slot 6. A robot without rows stays.
#pragma once

#include <algorithm>
#include <chrono>
#include <memory>

#include <Eigen/Core>

#include "concerto/expr.hpp"
#include "concerto/qp/hierarchical_solver.hpp"
#include "concerto/task/qp_assembly.hpp"
#include "concerto/task/task_row_writer.hpp"
#include "concerto/robots/kuka_iiwa14.hpp"
#include "concerto/robots/kuka_lwr4.hpp"

namespace concerto::test {

using SimArm = expr::JointGroup<0, 7>;  // the iiwa14
using SimLwr = expr::JointGroup<1, 7>;  // the LWR4
using SimChi = expr::FeatureGroup<5, 1>;
using SimChi2 = expr::FeatureGroup<6, 1>;
using SimSpace = expr::VariableSpace<SimArm, SimLwr, SimChi, SimChi2>;
using SimContext = expr::EvalContext<SimSpace, 16, 16>;
using SimLayout = expr::ColumnLayout<SimSpace>;
constexpr int kSimColumns = 16;  // iiwa 0-6, LWR4 7-13, chi 14, chi2 15
using SimProblem = qp::HierarchicalProblem<kSimColumns, 0, 64>;
using SimSolver = qp::HierarchicalSolver<kSimColumns, 0, 64, 3>;
using SimWriter = task::TaskRowWriter<SimProblem, SimLayout>;
using SimVector7 = Eigen::Matrix<double, 7, 1>;
constexpr int kWrenchSlot = 0;   // on the iiwa: [F; tau], base coordinates
constexpr int kWrenchSlot2 = 6;  // on the LWR4

inline SimVector7 sim_home() {
  SimVector7 q;
  q << 0.3, 0.6, -0.2, -1.2, 0.4, 0.8, 0.1;
  return q;
}
inline SimVector7 sim_home_lwr() {
  SimVector7 q;
  q << -0.2, 0.7, 0.3, -1.1, -0.3, 0.6, 0.2;
  return q;
}

template <int kSegments>
task::JointLimits<7> sim_limits(const SerialChain<kSegments>& chain) {
  task::JointLimits<7> limits;
  for (int j = 0; j < 7; ++j) {
    const ChainSegment* s = chain.joint(j);
    limits.position_min[j] = s->lower;
    limits.position_max[j] = s->upper;
    limits.velocity_max[j] = s->velocity;
  }
  limits.acceleration_max.setConstant(10.0);
  return limits;
}

struct SkillSimulation {
  double dt = 0.001;  // s
  SimContext ctx;
  SimLayout layout;
  task::JointLimits<7> limits = sim_limits(robots::kKukaIiwa14);
  task::JointLimits<7> limits2 = sim_limits(robots::kKukaLwr4);
  SimVector7 q = sim_home();
  SimVector7 q2 = sim_home_lwr();
  SimVector7 qdot = SimVector7::Zero();
  SimVector7 qdot2 = SimVector7::Zero();
  task::JointVelocityBounds<7> bounds;
  task::JointVelocityBounds<7> bounds2;
  std::unique_ptr<SimProblem> problem = std::make_unique<SimProblem>();
  std::unique_ptr<SimSolver> solver = std::make_unique<SimSolver>();
  double worst_bound_violation = 0.0;  // of qdot against this cycle's hard bounds, rad/s
  bool configured = false;             // both chains attached
  // The last cycle's phases (ns, steady clock): bounds and rows into the QP; the solve; both
  // robots' kinematics on the new joint positions (for the next cycle's rows).
  double assembly_ns = 0.0;
  double solve_ns = 0.0;
  double kinematics_ns = 0.0;

  SkillSimulation() {
    configured = ctx.set_chain<SimArm>(robots::kKukaIiwa14) == ChainStatus::kOk &&
                 ctx.set_chain<SimLwr>(robots::kKukaLwr4) == ChainStatus::kOk;
    ctx.set_values<SimArm>(q);
    ctx.set_values<SimLwr>(q2);
    layout.place<SimArm>(0);
    layout.place<SimLwr>(7);
    layout.place<SimChi>(14);
    layout.place<SimChi2>(15);
  }
  [[nodiscard]] double chi() const { return ctx.values<SimChi>()[0]; }
  [[nodiscard]] double chi2() const { return ctx.values<SimChi2>()[0]; }
  void set_wrench(const Eigen::Matrix<double, 6, 1>& w, int slot = kWrenchSlot) {
    for (int i = 0; i < 6; ++i) ctx.inputs()[slot + i] = w[i];
  }

  // One cycle of skill s: assemble, solve, integrate, step. False on any failure.
  template <class S>
  [[nodiscard]] bool cycle(S& s) {
    using Clock = std::chrono::steady_clock;
    const auto t0 = Clock::now();
    if (!configured) return false;
    if (task::joint_velocity_bounds(limits, q, qdot, dt, bounds) != task::JointLimitStatus::kOk ||
        task::joint_velocity_bounds(limits2, q2, qdot2, dt, bounds2) != task::JointLimitStatus::kOk)
      return false;
    if (!problem->resize(kSimColumns, 0, S::kRows + bounds.outside_count + bounds2.outside_count)) return false;
    task::set_joint_bounds<SimArm>(layout, bounds, *problem);
    task::set_joint_bounds<SimLwr>(layout, bounds2, *problem);
    SimWriter writer(*problem, layout);
    if (!task::write_recovery_rows<SimArm>(writer, bounds, 1.0) || !task::write_recovery_rows<SimLwr>(writer, bounds2, 1.0))
      return false;
    if (!s.write_task_rows(ctx, writer, {}) || !s.write_progress_rows(ctx, writer, {})) return false;
    const auto t1 = Clock::now();
    const qp::QpStatus status = solver->solve(*problem, qp::QpSettings{});
    const auto t2 = Clock::now();
    assembly_ns = std::chrono::duration<double, std::nano>(t1 - t0).count();
    solve_ns = std::chrono::duration<double, std::nano>(t2 - t1).count();
    if (status != qp::QpStatus::kOptimal) return false;
    const auto& x = solver->x();
    for (int j = 0; j < 7; ++j)
      worst_bound_violation = std::max({worst_bound_violation, bounds.lower[j] - x[j], x[j] - bounds.upper[j],
                                        bounds2.lower[j] - x[7 + j], x[7 + j] - bounds2.upper[j]});
    qdot = x.segment<7>(0);
    qdot2 = x.segment<7>(7);
    q += qdot * dt;
    q2 += qdot2 * dt;
    Eigen::Matrix<double, 1, 1> c, c2;
    c << chi() + x[14] * dt;
    c2 << chi2() + x[15] * dt;
    const auto t3 = Clock::now();
    ctx.set_values<SimArm>(q);
    ctx.set_values<SimLwr>(q2);
    kinematics_ns = std::chrono::duration<double, std::nano>(Clock::now() - t3).count();
    ctx.set_values<SimChi>(c);
    ctx.set_values<SimChi2>(c2);
    ctx.set_time(ctx.time() + dt);
    s.step(ctx, dt);
    return true;
  }
};

}  // namespace concerto::test
