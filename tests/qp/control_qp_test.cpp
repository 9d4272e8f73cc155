// The QPs a controller solves, by their structure: a dual-arm cycle in eTaSL's formulation
// (diagonal H, one slack per soft task row, the task rows as equalities, hard inequality rows
// mostly inactive). Asserts the work a solve takes (working-set changes, factorizations), so
// that a solver change that costs the control cycle fails here and not only in bench/.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory>
#include <random>

#include <Eigen/Core>
#include <gtest/gtest.h>

#include "concerto/qp/dual_active_set_solver.hpp"
#include "qp/kkt_residuals.hpp"

namespace concerto::test {
namespace {

// Two 7-joint arms and one feature (path progress) velocity each: 16 columns; 15 soft task
// rows with a slack each: 31 variables; 15 task equalities and 20 hard rows.
constexpr int kJoints = 7;
constexpr int kColumns = 2 * kJoints + 2;
constexpr int kTaskRows = 15;
constexpr int kHardRows = 20;
constexpr int kVariables = kColumns + kTaskRows;
constexpr int kRows = kTaskRows + kHardRows;
constexpr double kRegularization = 1e-4;  // eTaSL's weight on the velocities
using Problem = qp::QpProblem<kVariables, kRows>;
using Solver = qp::DualActiveSetSolver<kVariables, kRows>;

// Column of arm a's joint j, and of arm a's feature velocity.
int joint_column(int arm, int j) { return arm * kJoints + j; }
int feature_column(int arm) { return 2 * kJoints + arm; }

// One cycle: per arm 6 Cartesian path rows J q - t chi - s = r (t the path's tangent),
// a progress row chi - s = v_ref per arm, the synchronization chi_0 - chi_1 - s = 0; hard
// rows: one position-limit interval per joint velocity (14), the features' progress range
// (2) and four collision distances over both arms' joints, two of which `tight` of them cut
// the equality-only optimum x0 (so the optimum holds up to `tight` inequalities), the others
// loose around x0. Bounds: velocity limits, slacks free.
void make_etasl_cycle(std::mt19937_64& rng, int tight, Problem& p) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::uniform_real_distribution<double> weight(1.0, 100.0);
  ASSERT_TRUE(p.resize(kVariables, kRows));
  for (int j = 0; j < kColumns; ++j) {
    p.H(j, j) = kRegularization;
    p.lb[j] = -1.5;
    p.ub[j] = 1.5;
  }
  int row = 0;
  const auto task_row = [&](double target) {
    const int slack = kColumns + row;
    p.H(slack, slack) = 2.0 * weight(rng);
    p.A(row, slack) = -1.0;
    p.lA[row] = p.uA[row] = target;
    ++row;
  };
  for (int arm = 0; arm < 2; ++arm) {
    for (int k = 0; k < 6; ++k) {
      for (int j = 0; j < kJoints; ++j) p.A(row, joint_column(arm, j)) = 0.5 * unit(rng);
      p.A(row, feature_column(arm)) = -0.3 * unit(rng);
      task_row(0.1 * unit(rng));
    }
  }
  for (int arm = 0; arm < 2; ++arm) {
    p.A(row, feature_column(arm)) = 1.0;
    task_row(0.2 + 0.05 * unit(rng));
  }
  p.A(row, feature_column(0)) = 1.0;
  p.A(row, feature_column(1)) = -1.0;
  task_row(0.0);
  ASSERT_EQ(row, kTaskRows);

  // The equality-only optimum, by a solve without the hard rows (bounds kept).
  Problem free_of_rows = p;
  for (int i = kTaskRows; i < kRows; ++i) {
    free_of_rows.lA[i] = -qp::kInfinity;
    free_of_rows.uA[i] = qp::kInfinity;
  }
  auto reference = std::make_unique<Solver>();
  ASSERT_EQ(reference->solve(free_of_rows, qp::QpSettings{}), qp::QpStatus::kOptimal);
  const Eigen::VectorXd x0 = reference->x();

  for (int j = 0; j < 2 * kJoints; ++j) {
    p.A(row, j) = 1.0;
    p.lA[row] = x0[j] - 0.5 - std::abs(unit(rng));
    p.uA[row] = x0[j] + 0.5 + std::abs(unit(rng));
    ++row;
  }
  for (int arm = 0; arm < 2; ++arm) {
    p.A(row, feature_column(arm)) = 1.0;
    p.lA[row] = -1.0;
    p.uA[row] = 1.0;
    ++row;
  }
  for (int k = 0; k < 4; ++k) {
    for (int j = 0; j < 2 * kJoints; ++j) p.A(row, j) = 0.3 * unit(rng);
    const double value = p.A.row(row).dot(x0);
    const double scale = p.A.row(row).norm();
    p.lA[row] = k < tight ? value + 0.05 * scale : value - (0.3 + std::abs(unit(rng))) * scale;
    ++row;
  }
  ASSERT_EQ(row, kRows);
}

double kkt_worst(const Problem& p, const Solver& s) {
  return kkt_residuals(p, s.x(), s.row_multipliers(), s.bound_multipliers()).worst();
}

// Issue 17: the cold solve of an eTaSL-form cycle takes at most 3 working-set changes where
// no collision row cuts the path (the 15 equalities start in the working set, only active
// bounds enter; before, each equality took a pass: 15-24 changes), one factorization (H is
// diagonal and positive definite: no proximal path), and is KKT-exact.
TEST(ControlQp, EtaslCycleSolvesColdInAtMostThreeWorkingSetChanges) {
  std::mt19937_64 rng(20261222);
  auto p = std::make_unique<Problem>();
  for (int trial = 0; trial < 200; ++trial) {
    const int tight = trial % 3;  // 0, 1 or 2 collision rows cut the equality-only optimum
    make_etasl_cycle(rng, tight, *p);
    auto solver = std::make_unique<Solver>();
    ASSERT_EQ(solver->solve(*p, qp::QpSettings{}), qp::QpStatus::kOptimal) << "trial " << trial;
    const qp::QpResult<kVariables, kRows>& r = solver->result();
    // The equalities are in the working set from the start: every change is an inequality
    // row or bound entering (at most one of them also leaving again and re-entering). With no
    // collision row cut, the answer holds at most the bounds the equality-only optimum held.
    const int inequality_entries = solver->working_set_size() - kTaskRows;
    EXPECT_LE(r.working_set_changes, inequality_entries + 2) << "trial " << trial;
    if (tight == 0) {
      EXPECT_LE(r.working_set_changes, 3) << "trial " << trial;
    }
    EXPECT_EQ(r.factorizations, 1) << "trial " << trial;
    EXPECT_EQ(r.proximal_iterations, 0) << "trial " << trial;
    EXPECT_LE(kkt_worst(*p, *solver), 1e-8) << "trial " << trial;
    // Every equality is held: its multiplier is part of the answer, its row exact.
    for (int i = 0; i < kTaskRows; ++i)
      EXPECT_NEAR(p->A.row(i).dot(solver->x()), p->lA[i], 1e-9 * std::max(1.0, std::abs(p->lA[i]))) << "row " << i;
  }
}

// The same cycles warm: the previous cycle's working set, then a cycle whose data moved a
// little (H and A new: solve()); no more working-set changes than cold.
TEST(ControlQp, EtaslCycleWarmTakesNoMoreChangesThanCold) {
  std::mt19937_64 rng(7);
  auto p = std::make_unique<Problem>();
  auto warm = std::make_unique<Solver>();
  make_etasl_cycle(rng, 2, *p);
  ASSERT_EQ(warm->solve(*p, qp::QpSettings{}), qp::QpStatus::kOptimal);
  std::normal_distribution<double> noise(0.0, 1e-3);
  for (int cycle = 0; cycle < 50; ++cycle) {
    for (int i = 0; i < kRows; ++i)
      for (int j = 0; j < kColumns; ++j)
        if (p->A(i, j) != 0.0 && p->A(i, j) != 1.0 && p->A(i, j) != -1.0) p->A(i, j) += noise(rng);
    ASSERT_EQ(warm->solve(*p, qp::QpSettings{}), qp::QpStatus::kOptimal) << "cycle " << cycle;
    auto cold = std::make_unique<Solver>();
    ASSERT_EQ(cold->solve(*p, qp::QpSettings{}), qp::QpStatus::kOptimal) << "cycle " << cycle;
    EXPECT_LE(warm->result().working_set_changes, cold->result().working_set_changes) << "cycle " << cycle;
    EXPECT_LE((warm->x() - cold->x()).cwiseAbs().maxCoeff(), 1e-9 * std::max(1.0, cold->x().cwiseAbs().maxCoeff()));
    EXPECT_LE(kkt_worst(*p, *warm), 1e-8) << "cycle " << cycle;
  }
}

// A diagonal H takes the factorization's diagonal path (n square roots); one entry off the
// diagonal, on one side only, must not: H is read as its symmetric part, so the cycle with
// c below the diagonal between two slacks and 0 above solves as the one with c / 2 on both
// sides, and not as the diagonal cycle (whose answer the entry moves far beyond tolerance).
TEST(ControlQp, AnEntryOffTheDiagonalOnOneSideIsReadAsTheSymmetricPart) {
  std::mt19937_64 rng(3);
  auto diagonal = std::make_unique<Problem>();
  make_etasl_cycle(rng, 1, *diagonal);
  auto one_sided = std::make_unique<Problem>(*diagonal);
  auto symmetric = std::make_unique<Problem>(*diagonal);
  const int a = kColumns;  // the first two task rows' slacks
  const int b = kColumns + 1;
  const double c = std::min(diagonal->H(a, a), diagonal->H(b, b));  // H stays positive definite
  one_sided->H(b, a) = c;
  symmetric->H(b, a) = symmetric->H(a, b) = 0.5 * c;
  auto solve = [](const Problem& p) {
    auto s = std::make_unique<Solver>();
    EXPECT_EQ(s->solve(p, qp::QpSettings{}), qp::QpStatus::kOptimal);
    return Eigen::VectorXd(s->x());
  };
  const Eigen::VectorXd x_diagonal = solve(*diagonal);
  const Eigen::VectorXd x_one_sided = solve(*one_sided);
  const Eigen::VectorXd x_symmetric = solve(*symmetric);
  EXPECT_LE((x_one_sided - x_symmetric).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_GT((x_one_sided - x_diagonal).cwiseAbs().maxCoeff(), 1e-6);
}

// Equalities that start in the working set and depend on each other: a redundant consistent
// one (the sum of two others) leaves the answer optimal; a contradictory one (the same sum,
// another right-hand side) is certified infeasible, as when equalities entered one by one.
TEST(ControlQp, DependentEqualitiesAreRedundantOrInfeasible) {
  std::mt19937_64 rng(11);
  auto p = std::make_unique<Problem>();
  make_etasl_cycle(rng, 0, *p);
  // Hard row 19 (a loose collision row) becomes the sum of task rows 0 and 1 as an equality.
  const int r = kRows - 1;
  p->A.row(r) = p->A.row(0) + p->A.row(1);
  auto solver = std::make_unique<Solver>();
  ASSERT_EQ(solver->solve(*p, qp::QpSettings{}), qp::QpStatus::kOptimal);
  const double consistent = p->A.row(r).dot(solver->x());
  p->lA[r] = p->uA[r] = consistent;
  auto redundant = std::make_unique<Solver>();
  ASSERT_EQ(redundant->solve(*p, qp::QpSettings{}), qp::QpStatus::kOptimal);
  EXPECT_LE((redundant->x() - solver->x()).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LE(kkt_worst(*p, *redundant), 1e-8);
  // The sum's slacks are free, so only a row over the joints alone contradicts: x_0 fixed by
  // a bound (lb = ub) and by a row x_0 = another value.
  make_etasl_cycle(rng, 0, *p);
  p->lb[0] = p->ub[0] = 0.25;
  p->A.row(r).setZero();
  p->A(r, 0) = 2.0;
  p->lA[r] = p->uA[r] = 2.0 * 0.25;
  auto fixed = std::make_unique<Solver>();
  ASSERT_EQ(fixed->solve(*p, qp::QpSettings{}), qp::QpStatus::kOptimal);
  EXPECT_NEAR(fixed->x()[0], 0.25, 1e-12);
  EXPECT_LE(kkt_worst(*p, *fixed), 1e-8);
  p->lA[r] = p->uA[r] = 2.0 * 0.3;
  auto contradiction = std::make_unique<Solver>();
  EXPECT_EQ(contradiction->solve(*p, qp::QpSettings{}), qp::QpStatus::kInfeasible);
}

}  // namespace
}  // namespace concerto::test
