// The composition patterns of DESIGN.md section 1 on minimal feature-variable skills,
// solved as one QP per cycle with the chis integrated exactly: master-slave tracking and
// stall, peers consensus and adaptation, the weight-scaling formula with its deadband,
// nesting, and the composite types.
#include <cmath>
#include <memory>

#include <gtest/gtest.h>

#include "concerto/qp/hierarchical_solver.hpp"
#include "concerto/skill/master_slave.hpp"
#include "concerto/skill/parallel.hpp"
#include "concerto/skill/peers.hpp"
#include "concerto/skill/weight_scaling.hpp"
#include "concerto/task/task_row_writer.hpp"
#include "feature_skills.hpp"

namespace concerto::test {
namespace {

using ChiA = expr::FeatureGroup<1, 1>;
using ChiB = expr::FeatureGroup<2, 1>;
using ChiC = expr::FeatureGroup<3, 1>;
using Space = expr::VariableSpace<ChiA, ChiB, ChiC>;
using Context = expr::EvalContext<Space, 8, 8>;
using Layout = expr::ColumnLayout<Space>;
using Problem = qp::HierarchicalProblem<3, 0, 16>;
using Solver = qp::HierarchicalSolver<3, 0, 16, 2>;
using Writer = task::TaskRowWriter<Problem, Layout>;
constexpr double kDt = 0.001;

// Runs cycles of one composite skill over the three feature variables.
struct Bench {
  Context ctx;
  Layout layout;
  std::unique_ptr<Problem> problem = std::make_unique<Problem>();
  std::unique_ptr<Solver> solver = std::make_unique<Solver>();
  Eigen::Vector3d chi = Eigen::Vector3d::Zero();
  Eigen::Vector3d upper_rate = Eigen::Vector3d::Constant(10.0);  // hard bounds on chidot

  Bench() {
    layout.place<ChiA>(0);
    layout.place<ChiB>(1);
    layout.place<ChiC>(2);
    load();
  }
  void load() {
    ctx.set_values<ChiA>(chi.segment<1>(0));
    ctx.set_values<ChiB>(chi.segment<1>(1));
    ctx.set_values<ChiC>(chi.segment<1>(2));
  }
  template <class S>
  void cycle(S& s) {
    ASSERT_TRUE(problem->resize(3, 0, S::kRows));
    problem->hard.lb = -upper_rate;
    problem->hard.ub = upper_rate;
    Writer writer(*problem, layout);
    ASSERT_TRUE(s.write_task_rows(ctx, writer, {}));
    ASSERT_TRUE(s.write_progress_rows(ctx, writer, {}));
    ASSERT_EQ(solver->solve(*problem, qp::QpSettings{}), qp::QpStatus::kOptimal);
    chi += solver->x() * kDt;
    load();
    s.step(ctx, kDt);
  }
};

TEST(Compositions, TypesFollowTheRules) {
  using Ramp = FeatureRamp<ChiA>;
  using Hold = FeatureHold<ChiC>;
  static_assert(skill::MasterSlave<Ramp, FeatureRamp<ChiB>>::kType == skill::SkillType::kI);
  static_assert(skill::Peers<Ramp, FeatureRamp<ChiB>>::kType == skill::SkillType::kI);
  using Scaled = skill::WeightScaling<Ramp, Hold, expr::Input<expr::Scalar, 0>>;
  static_assert(Scaled::kType == skill::SkillType::kI);
  // A composition is a skill: the nested pattern of the issue compiles and counts its rows.
  using Nested = skill::MasterSlave<Scaled, FeatureRamp<ChiB>>;
  static_assert(skill::Skill<Nested> && Nested::kType == skill::SkillType::kI);
  static_assert(Nested::kRows == 1 + 1 + 1 + 1);
  static_assert(skill::Parallel<Hold, Ramp>::kType == skill::SkillType::kIII);
}

// The slave starts 0.2 ahead at three times the master's nominal rate; the coupling row
// replaces its own progress row, so the gap decays as (1 - K dt)^k, then a stalled
// master stops the slave.
TEST(Compositions, MasterSlaveTracksAndStops) {
  Bench b;
  b.chi << 0.0, 0.2, 0.0;
  b.load();
  auto ms = skill::master_slave(FeatureRamp<ChiA>{0.1}, FeatureRamp<ChiB>{0.3}, 2.0);
  ms.activate(b.ctx);
  b.cycle(ms);  // the master's measured rate exists from the second cycle on
  const double gap_1 = b.chi[1] - b.chi[0];
  for (int k = 1; k < 1001; ++k) b.cycle(ms);
  const double expected = gap_1 * std::pow(1.0 - 2.0 * kDt, 1000);
  EXPECT_NEAR(b.chi[1] - b.chi[0], expected, 0.01 * expected);
  EXPECT_NEAR(ms.second.progress_rate(), 0.1, 1e-2 * 0.1 + 2.0 * expected);  // follows the master's rate
  EXPECT_DOUBLE_EQ(ms.progress(), b.chi[0]);
  // Master stalled by a hard bound: its measured rate goes to 0 and the slave stops.
  b.upper_rate[0] = 0.0;
  for (int k = 0; k < 3000; ++k) b.cycle(ms);
  EXPECT_LT(std::abs(ms.second.progress_rate()), 1e-3);
  EXPECT_LT(std::abs(b.chi[1] - b.chi[0]), 1e-3);
}

// Consensus: d(s1 - s2)/dt = (r1 - r2) - 2 K (s1 - s2), so the gap settles at
// (r1 - r2) / (2K) with time constant 1 / (2K); holding one back slows the other.
TEST(Compositions, PeersConvergeAndBothAdapt) {
  Bench b;
  b.chi << 0.0, 0.3, 0.0;
  b.load();
  const double k = 1.5, r1 = 0.1, r2 = 0.2;
  auto p = skill::peers(FeatureRamp<ChiA>{r1}, FeatureRamp<ChiB>{r2}, k);
  p.activate(b.ctx);
  const double steady = (r1 - r2) / (2.0 * k);
  const double gap_0 = b.chi[0] - b.chi[1];
  for (int c = 0; c < 1000; ++c) b.cycle(p);
  const double expected = steady + (gap_0 - steady) * std::pow(1.0 - 2.0 * k * kDt, 1000);
  EXPECT_NEAR(b.chi[0] - b.chi[1], expected, 1e-6);
  EXPECT_NEAR(p.progress(), 0.5 * (b.chi[0] + b.chi[1]), 1e-15);
  // Skill 1 held back: skill 2 slows toward s1 + r2 / K, its rate decays toward 0.
  b.upper_rate[0] = 0.0;
  for (int c = 0; c < 4000; ++c) b.cycle(p);
  EXPECT_LT(std::abs(p.second.progress_rate()), 0.01 * r2);
  EXPECT_NEAR(b.chi[1] - b.chi[0], r2 / k, 1e-3);
}

// w = tanh(alpha max(0, zeta - zeta_0)) from input slot 0: in the deadband nothing changes;
// above it the primary's progress weight falls to (1 - w) w_p and the reactive skill's
// task weight rises to w w_t; the weights written into the QP show it.
TEST(Compositions, WeightScalingFormulaAndDeadband) {
  Bench b;
  auto ws = skill::weight_scaling(FeatureRamp<ChiA>{0.2}, FeatureHold<ChiA>{}, expr::input<expr::Scalar, 0>(), 0.2,
                                  2.0);
  ws.first.weights.progress = 3.0;
  ws.second.weights.task = 5.0;
  ws.activate(b.ctx);
  b.ctx.inputs()[0] = 1.5;  // inside the deadband
  b.cycle(ws);
  EXPECT_EQ(ws.w, 0.0);
  // The ramp alone: its row against the last level's regularization, w r / (w + reg).
  const double reg = b.problem->regularization;
  EXPECT_NEAR(b.solver->x()[0], 3.0 * 0.2 / (3.0 + reg), 1e-12);
  b.ctx.inputs()[0] = 20.0;
  b.cycle(ws);
  const double w = std::tanh(0.2 * 18.0);
  EXPECT_DOUBLE_EQ(ws.w, w);
  // Rows: the reactive hold first (task rows), then the ramp's progress row.
  EXPECT_NEAR(b.problem->weight[0], w * 5.0, 1e-15);
  EXPECT_NEAR(b.problem->weight[1], (1.0 - w) * 3.0, 1e-15);
  // The weighted compromise on chidot_A: (w_p' 0.2 + w_h' 0) / (w_p' + w_h').
  const double compromise = (1.0 - w) * 3.0 * 0.2 / ((1.0 - w) * 3.0 + w * 5.0 + reg);
  EXPECT_NEAR(b.solver->x()[0], compromise, 1e-12);
  EXPECT_LT(b.solver->x()[0], 0.01 * 0.2);  // progress all but stops at 20
  // A NaN activation stops the motion rather than poisoning the weights.
  b.ctx.inputs()[0] = std::nan("");
  b.cycle(ws);
  EXPECT_EQ(ws.w, 1.0);
  EXPECT_NEAR(b.solver->x()[0], 0.0, 1e-9);
}

}  // namespace
}  // namespace concerto::test
