// Reproductions of QP solver failures found by the random suites, reduced and kept as data
// files (tests/qp/data, refdata text format), so each one stays fixed once it is fixed.

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <memory>
#include <string>
#include <iomanip>

#include <gtest/gtest.h>

#include "concerto/qp/dual_active_set_solver.hpp"
#include "qp/kkt_residuals.hpp"
#include "qp/qp_test_problems.hpp"

namespace concerto::test {
namespace {

constexpr int kMaxVariables = 31;
constexpr int kMaxRows = 71;
using Problem = qp::QpProblem<kMaxVariables, kMaxRows>;
using Solver = qp::DualActiveSetSolver<kMaxVariables, kMaxRows>;

std::unique_ptr<Problem> load(const std::string& name) {
  auto p = std::make_unique<Problem>();
  std::string error;
  const std::filesystem::path path = std::filesystem::path(CONCERTO_QP_TEST_DATA_DIR) / name;
  EXPECT_TRUE(read_qp_text(path, *p, error)) << error;
  return p;
}

bool same_constraints(const Problem& a, const Problem& b) {
  return a.variables() == b.variables() && a.rows() == b.rows() && a.H == b.H && a.A == b.A && a.lA == b.lA &&
         a.uA == b.uA && a.lb == b.lb && a.ub == b.ub;
}

// Found by RandomKkt.BadlyScaledRows, seed 6501182, then reduced by dropping rows and
// bounds while the failure stayed: 31 variables, 25 rows, 7 finite bounds, H positive
// definite (cond about 60), feasible by construction (a subset of the constraints of a
// problem built around a feasible x*). The solver cycled (kIterationLimit at 1000 and at
// 100000 iterations) while it ranked violations relative to each row's tolerance; the
// largest normalized violation (DAQP's rule) solves it.
TEST(SolverRegression, FeasibleProblemDoesNotCycle) {
  const auto p = load("cycling_feasible_31x25.txt");
  auto solver = std::make_unique<Solver>();
  qp::QpSettings settings;
  settings.max_iterations = 100000;
  EXPECT_EQ(solver->solve(*p, settings), qp::QpStatus::kOptimal) << solver->iterations() << " iterations";
  const KktResiduals kkt = kkt_residuals(*p, solver->x(), solver->row_multipliers(), solver->bound_multipliers());
  EXPECT_LE(kkt.worst(), 1e-8) << kkt;
}

// The whole problem of seed 6501182 (31 variables, 71 rows, written by the generator of
// RandomKkt): the working set fills up (31 rows) with a pivot D of 4.4e-11, just above
// the pivot tolerance; lambda* is then wrong by rounding, the dual objective 0.5 |u|^2 falls
// and the iteration circles through the same working sets (period about 30, kIterationLimit
// at any cap). The cycling guard sees the dual objective stall, raises the pivot tolerance
// and refactorizes; the row then enters as a dependent one and the solve ends optimal.
TEST(SolverRegression, NearlyDependentFullWorkingSetDoesNotCycle) {
  const auto p = load("cycling_full_working_set_31x71.txt");
  auto solver = std::make_unique<Solver>();
  qp::QpSettings settings;
  EXPECT_EQ(solver->solve(*p, settings), qp::QpStatus::kOptimal) << solver->iterations() << " iterations";
  EXPECT_LT(solver->iterations(), 200);
  const KktResiduals kkt = kkt_residuals(*p, solver->x(), solver->row_multipliers(), solver->bound_multipliers());
  EXPECT_LE(kkt.worst(), 1e-8) << kkt;
}

// Found by QpAllocation (make_random_qp seed 20004 with the default options, f scaled):
// 10 variables, 46 rows (duplicate and dependent rows), cond(H) 7.9e7. The two files share
// H, A and all bounds and differ in f only; the second one solves optimal, which proves
// the constraints feasible, yet the first one is reported kInfeasible.
TEST(SolverRegression, FeasibleIllConditionedProblemIsNotInfeasible) {
  const auto bad = load("false_infeasible_10x46.txt");
  const auto good = load("feasible_same_constraints_10x46.txt");
  ASSERT_TRUE(same_constraints(*bad, *good));
  auto solver = std::make_unique<Solver>();
  ASSERT_EQ(solver->solve(*good, qp::QpSettings{}), qp::QpStatus::kOptimal);
  solver->reset();
  EXPECT_EQ(solver->solve(*bad, qp::QpSettings{}), qp::QpStatus::kOptimal);
  const KktResiduals kkt = kkt_residuals(*bad, solver->x(), solver->row_multipliers(), solver->bound_multipliers());
  EXPECT_LE(kkt.worst(), 1e-8) << kkt;
}

// The warm solution is a KKT point of the suite's accuracy with the cold objective. Its x
// is not compared entry by entry: with cond(H) 7.9e7 and duplicate rows, KKT points within
// the primal tolerance differ in x by about 1e-9 (1.03e-9 measured between a warm and a
// cold path that end in working sets of the same size) while their objectives agree to
// 4e-11 relative.
void expect_same_optimum(const Problem& p, const Solver& warm, const Solver& cold) {
  const KktResiduals kkt = kkt_residuals(p, warm.x(), warm.row_multipliers(), warm.bound_multipliers());
  EXPECT_LE(kkt.worst(), 1e-8) << kkt;
  EXPECT_NEAR(warm.objective(), cold.objective(), 1e-9 * std::max(1.0, std::abs(cold.objective())));
}

// After a solve that ended kInfeasible, a warm solve of a problem that is optimal cold is
// reported kInfeasible as well: here through solve() after solve_changed_vectors() of the
// infeasible variant (solve_changed_vectors() right after the first infeasible solve does
// recover here; after the false kInfeasible of the test above it does not either).
// The infeasible problem first is genuinely infeasible (every variable fixed at 0 and row
// 0, which is not zero, held at 1), built from the same H and A by changing vectors only.
TEST(SolverRegression, WarmStartAfterInfeasibleRecovers) {
  const auto good = load("feasible_same_constraints_10x46.txt");
  auto cold = std::make_unique<Solver>();
  ASSERT_EQ(cold->solve(*good, qp::QpSettings{}), qp::QpStatus::kOptimal);
  auto infeasible = std::make_unique<Problem>(*good);
  infeasible->lb.setZero();
  infeasible->ub.setZero();
  ASSERT_GT(infeasible->A.row(0).cwiseAbs().maxCoeff(), 0.0);
  infeasible->lA[0] = infeasible->uA[0] = 1.0;

  auto solver = std::make_unique<Solver>();
  ASSERT_EQ(solver->solve(*infeasible, qp::QpSettings{}), qp::QpStatus::kInfeasible);
  EXPECT_EQ(solver->solve_changed_vectors(*good, qp::QpSettings{}), qp::QpStatus::kOptimal) << "solve_changed_vectors";
  expect_same_optimum(*good, *solver, *cold);
  ASSERT_EQ(solver->solve_changed_vectors(*infeasible, qp::QpSettings{}), qp::QpStatus::kInfeasible);
  EXPECT_EQ(solver->solve(*good, qp::QpSettings{}), qp::QpStatus::kOptimal) << "solve";
  expect_same_optimum(*good, *solver, *cold);
}

// The same minimizer for every s > 0: minimize s/2 |x - (10, 0)|^2 s.t. x0 <= 10 - 5e-7.
// The solver's primal tolerance (1e-9) is applied in its least-distance space, where the
// row x0 has norm |R^-T e0| = 1/sqrt(s); in x the accepted violation is 1e-9 / sqrt(s):
// for s = 1e-6 the solver returns x0 = 10, the constraint violated by 5e-7 (5e-8 relative
// to the bound), status kOptimal. Feasibility must not depend on the scale of the objective.
TEST(SolverRegression, FeasibilityDoesNotDependOnTheObjectiveScale) {
  for (double s : {1.0, 1e-2, 1e-4, 1e-6, 1e-8}) {
    SCOPED_TRACE(s);
    Problem p;  // the file's capacity: g++ 12 warns (-Warray-bounds) inside Eigen for capacity 2
    ASSERT_TRUE(p.resize(2, 1));
    p.H << s, 0.0, 0.0, s;
    p.f << -10.0 * s, 0.0;
    p.A << 1.0, 0.0;
    p.uA[0] = 10.0 - 5e-7;
    auto solver = std::make_unique<Solver>();
    ASSERT_EQ(solver->solve(p, qp::QpSettings{}), qp::QpStatus::kOptimal);
    EXPECT_LE(solver->x()[0] - p.uA[0], 1e-9 * 10.0);
    EXPECT_GT(solver->row_multipliers()[0], 0.0);
  }
}

// Found by the hierarchical solver's first test: H = diag(0, 0, 2000, 2000) (no curvature
// in x, much in the slacks s), rows x0 + x1 in [2 - 2e-9, 2 + 2e-9] and x_i - s_i = 5.
// With the proximal eps absolute (1e-6 against entries of 2000) the three active rows were
// nearly dependent in the least-distance space and the answer broke row 0 by 3e-6 while
// reported optimal; eps relative to the scale of H keeps the rows to their tolerance. The
// three rows still meet with a pivot D of 1e-6, enough for rounding to move row 0 by
// 2.4e-9 (over its tolerance of 2e-9) after one change of rounding in the bounds; the final
// iterative refinement of lambda holds it.
TEST(SolverRegression, ProximalRowsHoldWhenCurvaturesDifferByOrdersOfMagnitude) {
  auto p = std::make_unique<Problem>();  // a larger capacity: g++ 12 -Warray-bounds misfires on 4 x 3
  ASSERT_TRUE(p->resize(4, 3));
  p->H.diagonal() << 0.0, 0.0, 2000.0, 2000.0;
  p->lb << -10.0, -10.0, -qp::kInfinity, -qp::kInfinity;
  p->ub << 10.0, 10.0, qp::kInfinity, qp::kInfinity;
  p->A.row(0) << 1.0, 1.0, 0.0, 0.0;
  p->lA[0] = 2.0 - 2e-9;
  p->uA[0] = 2.0 + 2e-9;
  p->A.row(1) << 1.0, 0.0, -1.0, 0.0;
  p->A.row(2) << 0.0, 1.0, 0.0, -1.0;
  p->lA[1] = p->uA[1] = p->lA[2] = p->uA[2] = 5.0;
  auto solver = std::make_unique<Solver>();
  ASSERT_EQ(solver->solve(*p, qp::QpSettings{}), qp::QpStatus::kOptimal);
  const double row0 = solver->x()[0] + solver->x()[1];
  EXPECT_GE(row0, p->lA[0] - 1e-9 * 2.0);
  EXPECT_LE(row0, p->uA[0] + 1e-9 * 2.0) << std::setprecision(17) << row0 - p->uA[0] << " it " << solver->iterations();
  EXPECT_NEAR(solver->x()[0], 1.0, 1e-8);
  EXPECT_NEAR(solver->x()[2], -4.0, 1e-8);
}

}  // namespace
}  // namespace concerto::test
