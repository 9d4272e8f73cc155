// Soft rows (QpProblem::soft_weight > 0): the solver's answer must be the optimum of the
// equivalent QP with one explicit slack variable per soft row,
//   minimize 0.5 x'Hx + f'x + sum_i 0.5 rho_i s_i^2  s.t.  lA_i <= A_i x - s_i <= uA_i,
// checked two ways: the soft solution, extended by its slacks s_i = A_i x - clamp(A_i x),
// satisfies that QP's KKT conditions (multipliers y_i = rho_i s_i), and its objective equals
// the optimum the solver finds for the explicit QP.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory>
#include <random>

#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include "concerto/qp/dual_active_set_solver.hpp"
#include "qp/kkt_residuals.hpp"
#include "qp/qp_test_problems.hpp"

namespace concerto::test {
namespace {

constexpr int kMaxVariables = 30;
constexpr int kMaxRows = 60;
using Problem = qp::QpProblem<kMaxVariables, kMaxRows>;
using Solver = qp::DualActiveSetSolver<kMaxVariables, kMaxRows, kMaxRows>;
using SlackProblem = qp::QpProblem<kMaxVariables + kMaxRows, kMaxRows>;
using SlackSolver = qp::DualActiveSetSolver<kMaxVariables + kMaxRows, kMaxRows>;

// The explicit form: variables [x; s], one s per soft row, s free with curvature rho.
void make_slack_problem(const Problem& p, SlackProblem& q) {
  const int n = p.variables();
  const int m = p.rows();
  int soft = 0;
  for (int i = 0; i < m; ++i) soft += p.soft_weight[i] > 0.0 ? 1 : 0;
  ASSERT_TRUE(q.resize(n + soft, m));
  q.H.topLeftCorner(n, n) = p.H;
  q.f.head(n) = p.f;
  q.lb.head(n) = p.lb;
  q.ub.head(n) = p.ub;
  int k = n;
  for (int i = 0; i < m; ++i) {
    q.A.row(i).head(n) = p.A.row(i);
    q.lA[i] = p.lA[i];
    q.uA[i] = p.uA[i];
    if (p.soft_weight[i] > 0.0) {
      q.A(i, k) = -1.0;
      q.H(k, k) = p.soft_weight[i];
      ++k;
    }
  }
}

// The soft solution as a point of the explicit QP: x, then each soft row's violation.
Eigen::VectorXd extended_point(const Problem& p, const Eigen::VectorXd& x) {
  const int n = p.variables();
  int soft = 0;
  for (int i = 0; i < p.rows(); ++i) soft += p.soft_weight[i] > 0.0 ? 1 : 0;
  Eigen::VectorXd xs(n + soft);
  xs.head(n) = x;
  int k = n;
  for (int i = 0; i < p.rows(); ++i) {
    if (!(p.soft_weight[i] > 0.0)) continue;
    const double v = p.A.row(i).dot(x);
    xs[k++] = v - std::clamp(v, p.lA[i], p.uA[i]);
  }
  return xs;
}

// The random problems of these tests: a seeded random QP (make_random_qp) with a third of its
// rows soft, rho = 10^U(-2, 2), their targets moved so that soft rows conflict with the optimum
// of the hard problem (x* holds every row). Returns the number of soft rows, -1 when the
// generator's sizes exceed the capacity.
int make_conflicting_soft_problem(std::uint64_t seed, Problem& p) {
  RandomQpOptions o;
  o.max_variables = kMaxVariables;
  o.max_rows = kMaxRows;
  o.max_log10_cond = 5.0;
  KnownSolution known;
  std::mt19937_64 rng(seed);
  if (!make_random_qp(rng, o, p, known)) return -1;
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  int soft_rows = 0;
  for (int i = 0; i < p.rows(); ++i) {
    if (unit(rng) > 1.0 / 3.0 || p.A.row(i).cwiseAbs().maxCoeff() == 0.0) continue;
    p.soft_weight[i] = std::pow(10.0, -2.0 + 4.0 * unit(rng));
    const double shift = (unit(rng) - 0.5) * (1.0 + p.A.row(i).norm());
    if (std::isfinite(p.lA[i])) p.lA[i] += shift;
    if (std::isfinite(p.uA[i])) p.uA[i] += shift;
    ++soft_rows;
  }
  return soft_rows;
}

TEST(SoftRows, SolutionIsTheOptimumOfTheExplicitSlackProblem) {
  auto p = std::make_unique<Problem>();
  auto q = std::make_unique<SlackProblem>();
  auto solver = std::make_unique<Solver>();
  auto slack_solver = std::make_unique<SlackSolver>();
  int problems = 0;
  int soft_rows = 0;
  int violated_soft_rows = 0;
  for (std::uint64_t seed = 9100000; seed < 9100000 + 2000; ++seed) {
    const int soft = make_conflicting_soft_problem(seed, *p);
    ASSERT_GE(soft, 0) << "seed " << seed;
    soft_rows += soft;
    solver->reset();
    ASSERT_EQ(solver->solve(*p, qp::QpSettings{}), qp::QpStatus::kOptimal) << "seed " << seed;
    make_slack_problem(*p, *q);
    const Eigen::VectorXd xs = extended_point(*p, solver->x());
    for (int k = p->variables(); k < xs.size(); ++k) violated_soft_rows += std::abs(xs[k]) > 1e-6 ? 1 : 0;
    Eigen::VectorXd z = Eigen::VectorXd::Zero(xs.size());
    z.head(p->variables()) = solver->bound_multipliers();
    const KktResiduals kkt = kkt_residuals(*q, xs, solver->row_multipliers(), z);
    EXPECT_LE(kkt.worst(), 1e-8) << "seed " << seed << ": " << kkt;
    slack_solver->reset();
    ASSERT_EQ(slack_solver->solve(*q, qp::QpSettings{}), qp::QpStatus::kOptimal) << "seed " << seed;
    EXPECT_NEAR(solver->objective(), slack_solver->objective(), 1e-8 * std::max(1.0, std::abs(slack_solver->objective())))
        << "seed " << seed;
    ++problems;
  }
  EXPECT_EQ(problems, 2000);
  EXPECT_GT(violated_soft_rows, soft_rows / 10) << "the soft rows must really conflict";
}

// A working set of the problem's own equalities (restored first, as every solve now starts)
// leaves a feasible QP feasible: the problem of seed 9101402 of the test above solved with
// only its equalities, then whole by the same solver (its equalities restored with multiplier
// 0). Before lambda was refined ahead of each scan of a nearly dependent working set, this
// path entered a bound violated only by rounding (a pivot of 3e-8), found it dependent and
// certified the QP infeasible; cold, the same QP was optimal.
TEST(SoftRows, EqualitiesRestoredFirstKeepAFeasibleProblemFeasible) {
  auto p = std::make_unique<Problem>();
  auto equalities = std::make_unique<Problem>();
  auto solver = std::make_unique<Solver>();
  ASSERT_GE(make_conflicting_soft_problem(9101402, *p), 0);
  *equalities = *p;
  int equality_count = 0;
  for (int i = 0; i < p->rows(); ++i) {
    if (p->lA[i] == p->uA[i]) {
      ++equality_count;
      continue;
    }
    equalities->lA[i] = -qp::kInfinity;
    equalities->uA[i] = qp::kInfinity;
  }
  equalities->lb.setConstant(-qp::kInfinity);
  equalities->ub.setConstant(qp::kInfinity);
  ASSERT_EQ(equality_count, 4);
  ASSERT_EQ(solver->solve(*equalities, qp::QpSettings{}), qp::QpStatus::kOptimal);
  ASSERT_EQ(solver->working_set_size(), 4);
  ASSERT_EQ(solver->solve(*p, qp::QpSettings{}), qp::QpStatus::kOptimal);
  auto cold = std::make_unique<Solver>();
  ASSERT_EQ(cold->solve(*p, qp::QpSettings{}), qp::QpStatus::kOptimal);
  EXPECT_LE((solver->x() - cold->x()).cwiseAbs().maxCoeff(), 1e-8 * std::max(1.0, cold->x().cwiseAbs().maxCoeff()));
  EXPECT_NEAR(solver->objective(), cold->objective(), 1e-9 * std::max(1.0, std::abs(cold->objective())));
}

// min 0.5 x^2 with the hard row x <= 0 and the soft row x >= 1 (rho): the hard row wins,
// x = 0, at the penalty 0.5 rho; never infeasible.
TEST(SoftRows, HardRowWinsAgainstAConflictingSoftRow) {
  auto p = std::make_unique<Problem>();
  ASSERT_TRUE(p->resize(1, 2));
  p->H(0, 0) = 1.0;
  p->A(0, 0) = 1.0;
  p->uA[0] = 0.0;
  p->A(1, 0) = 1.0;
  p->lA[1] = 1.0;
  p->soft_weight[1] = 4.0;
  auto solver = std::make_unique<Solver>();
  ASSERT_EQ(solver->solve(*p, qp::QpSettings{}), qp::QpStatus::kOptimal);
  EXPECT_NEAR(solver->x()[0], 0.0, 1e-12);
  EXPECT_NEAR(solver->objective(), 0.5 * 4.0, 1e-12);
  EXPECT_NEAR(solver->row_multipliers()[1], -4.0, 1e-12);  // y = rho s, s = 0 - 1
}

// Two soft rows that contradict each other, x >= 1 and x <= -1, with weights 1 and 3, and
// 0.5 x^2: the weighted compromise x = (1 - 3) / (1 + 1 + 3) = -0.4.
TEST(SoftRows, ConflictingSoftRowsMeetAtTheWeightedCompromise) {
  auto p = std::make_unique<Problem>();
  ASSERT_TRUE(p->resize(1, 2));
  p->H(0, 0) = 1.0;
  p->A(0, 0) = 1.0;
  p->lA[0] = 1.0;
  p->soft_weight[0] = 1.0;
  p->A(1, 0) = 1.0;
  p->uA[1] = -1.0;
  p->soft_weight[1] = 3.0;
  auto solver = std::make_unique<Solver>();
  ASSERT_EQ(solver->solve(*p, qp::QpSettings{}), qp::QpStatus::kOptimal);
  EXPECT_NEAR(solver->x()[0], -0.4, 1e-12);
  const double objective = 0.5 * 0.16 + 0.5 * 1.0 * 1.4 * 1.4 + 0.5 * 3.0 * 0.6 * 0.6;
  EXPECT_NEAR(solver->objective(), objective, 1e-12);
}

// A negative, NaN or infinite weight is invalid input, and so are more soft rows than the
// solver's capacity for them.
TEST(SoftRows, BadWeightsAreInvalidInput) {
  auto p = std::make_unique<Problem>();
  ASSERT_TRUE(p->resize(2, 1));
  p->H.setIdentity();
  p->A.setOnes();
  p->lA[0] = 1.0;
  auto solver = std::make_unique<Solver>();
  for (const double w : {-1.0, std::nan(""), qp::kInfinity}) {
    p->soft_weight[0] = w;
    EXPECT_EQ(solver->solve(*p, qp::QpSettings{}), qp::QpStatus::kInvalidInput) << w;
    EXPECT_TRUE(solver->x().allFinite());
  }
  p->soft_weight[0] = 2.0;
  EXPECT_EQ(solver->solve(*p, qp::QpSettings{}), qp::QpStatus::kOptimal);
  auto hard_only = std::make_unique<qp::DualActiveSetSolver<kMaxVariables, kMaxRows>>();
  EXPECT_EQ(hard_only->solve(*p, qp::QpSettings{}), qp::QpStatus::kInvalidInput);
}

}  // namespace
}  // namespace concerto::test
