// Strict priority levels: a more important level keeps the optimum it has alone, a less
// important one is optimal within what remains, checked against a null-space computation
// written independently of the solver; plus input checks and allocation-freedom.
#include <memory>
#include <random>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "concerto/qp/hierarchical_solver.hpp"
#include "support/allocation_counter.hpp"

namespace concerto {
namespace {

constexpr int kN = 8;
constexpr int kHard = 4;
constexpr int kTasks = 16;
constexpr int kLevels = 4;
using Problem = qp::HierarchicalProblem<kN, kHard, kTasks>;
using Solver = qp::HierarchicalSolver<kN, kHard, kTasks, kLevels>;

// Two levels that conflict: x0 + x1 = 2 first, then x0 = 5 and x1 = 5. A weighted sum
// would split the difference; strict priorities keep x0 + x1 = 2 and take x0 = x1 = 1.
TEST(HierarchicalSolver, AMoreImportantEqualityIsNeverTraded) {
  auto p = std::make_unique<Problem>();
  ASSERT_TRUE(p->resize(2, 0, 3));
  p->hard.lb.setConstant(-10.0);
  p->hard.ub.setConstant(10.0);
  p->J.row(0) << 1.0, 1.0;
  p->lo[0] = p->hi[0] = 2.0;
  p->level[0] = 1;
  p->J.row(1) << 1.0, 0.0;
  p->J.row(2) << 0.0, 1.0;
  p->lo[1] = p->hi[1] = p->lo[2] = p->hi[2] = 5.0;
  p->level[1] = p->level[2] = 2;
  p->weight[1] = p->weight[2] = 1000.0;  // heavy, and still below level 1
  p->regularization = 0.0;
  auto s = std::make_unique<Solver>();
  ASSERT_EQ(s->solve(*p, qp::QpSettings{}), qp::QpStatus::kOptimal);
  EXPECT_NEAR(s->x()[0], 1.0, 1e-7);
  EXPECT_NEAR(s->x()[1], 1.0, 1e-7);
  EXPECT_NEAR(s->achieved(1), 0.0, 1e-12);
  EXPECT_NEAR(s->achieved(2), 1000.0 * (16.0 + 16.0), 1e-4);
}

// A soft inequality that the hard bounds make impossible keeps its least violation, and a
// lower level that would pull further away cannot: x0 >= 3 (level 1) with x0 <= 2 (hard),
// then x0 = 0 (level 2): x0 stays at 2.
TEST(HierarchicalSolver, ASoftInequalityKeepsItsLeastViolation) {
  auto p = std::make_unique<Problem>();
  ASSERT_TRUE(p->resize(1, 0, 2));
  p->hard.lb[0] = -5.0;
  p->hard.ub[0] = 2.0;
  p->J(0, 0) = 1.0;
  p->lo[0] = 3.0;
  p->level[0] = 1;
  p->J(1, 0) = 1.0;
  p->lo[1] = p->hi[1] = 0.0;
  p->level[1] = 2;
  auto s = std::make_unique<Solver>();
  ASSERT_EQ(s->solve(*p, qp::QpSettings{}), qp::QpStatus::kOptimal);
  EXPECT_NEAR(s->x()[0], 2.0, 1e-7);
  EXPECT_NEAR(s->achieved(1), 1.0, 1e-6);
}

// Random equality levels, bounds far away: the lexicographic solution by null spaces.
// Level l minimizes |W_l^(1/2) (J_l x - r_l)|^2 over the minimizers of the levels above;
// the last level adds regularization |x|^2.
Eigen::VectorXd null_space_reference(const std::vector<Eigen::MatrixXd>& j, const std::vector<Eigen::VectorXd>& r,
                                     const std::vector<Eigen::VectorXd>& w, double regularization, int n) {
  Eigen::VectorXd x = Eigen::VectorXd::Zero(n);
  Eigen::MatrixXd basis = Eigen::MatrixXd::Identity(n, n);  // x = x0 + basis z spans what is left
  for (std::size_t l = 0; l < j.size(); ++l) {
    const Eigen::VectorXd sw = w[l].cwiseSqrt();
    Eigen::MatrixXd a = sw.asDiagonal() * j[l] * basis;
    Eigen::VectorXd b = sw.asDiagonal() * (r[l] - j[l] * x);
    const bool last = l + 1 == j.size();
    if (last) {  // stack sqrt(reg) (x0 + basis z) = 0
      Eigen::MatrixXd a2(a.rows() + basis.rows(), a.cols());
      a2 << a, std::sqrt(regularization) * basis;
      Eigen::VectorXd b2(b.size() + n);
      b2 << b, -std::sqrt(regularization) * x;
      a = a2;
      b = b2;
    }
    const Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> cod(a);
    const Eigen::VectorXd z = cod.solve(b);
    x += basis * z;
    if (!last) {
      // The minimizers keep a z: z + null(a); continue in that null space.
      const Eigen::FullPivLU<Eigen::MatrixXd> lu(a);
      basis = basis * lu.kernel();
      if (lu.kernel().cols() == 1 && lu.kernel().norm() == 0.0) basis.resize(n, 0);
    }
    if (basis.cols() == 0) break;
  }
  return x;
}

TEST(HierarchicalSolver, MatchesTheNullSpaceSolutionOfRandomEqualityLevels) {
  std::mt19937_64 rng(424242);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::uniform_int_distribution<int> rows(1, 3);
  int checked = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const int n = 6;
    const int levels = 3;
    std::vector<Eigen::MatrixXd> j;
    std::vector<Eigen::VectorXd> r, w;
    int t = 0;
    for (int l = 0; l < levels; ++l) {
      const int k = l + 1 == levels ? 4 : rows(rng);
      j.push_back(Eigen::MatrixXd::NullaryExpr(k, n, [&] { return u(rng); }));
      r.push_back(Eigen::VectorXd::NullaryExpr(k, [&] { return u(rng); }));
      w.push_back(Eigen::VectorXd::NullaryExpr(k, [&] { return 0.5 + std::abs(u(rng)); }));
      t += k;
    }
    auto p = std::make_unique<Problem>();
    ASSERT_TRUE(p->resize(n, 0, t));
    p->hard.lb.setConstant(-1e3);
    p->hard.ub.setConstant(1e3);
    p->regularization = 1e-3;
    int row = 0;
    for (int l = 0; l < levels; ++l)
      for (int i = 0; i < j[static_cast<std::size_t>(l)].rows(); ++i, ++row) {
        p->J.row(row) = j[static_cast<std::size_t>(l)].row(i);
        p->lo[row] = p->hi[row] = r[static_cast<std::size_t>(l)][i];
        p->weight[row] = w[static_cast<std::size_t>(l)][i];
        p->level[static_cast<std::size_t>(row)] = l + 1;
      }
    const Eigen::VectorXd reference = null_space_reference(j, r, w, p->regularization, n);
    auto s = std::make_unique<Solver>();
    ASSERT_EQ(s->solve(*p, qp::QpSettings{}), qp::QpStatus::kOptimal) << "trial " << trial;
    EXPECT_LE((s->x() - reference).cwiseAbs().maxCoeff(), 1e-5 * std::max(1.0, reference.cwiseAbs().maxCoeff()))
        << "trial " << trial << "\nsolver    " << s->x().transpose() << "\nreference " << reference.transpose();
    ++checked;
  }
  EXPECT_EQ(checked, 200);
}

// A solver kept across a sequence of slowly moving problems (as in a control loop) starts
// each level from its working set of the last solve: the same answers as a fresh solver,
// in fewer iterations in all.
TEST(HierarchicalSolver, WarmStartAcrossSolvesGivesTheColdAnswerInFewerIterations) {
  std::mt19937_64 rng(777);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const int n = 8;
  const int t = 12;
  const Eigen::MatrixXd j0 = Eigen::MatrixXd::NullaryExpr(t, n, [&] { return u(rng); });
  const Eigen::MatrixXd dj = Eigen::MatrixXd::NullaryExpr(t, n, [&] { return u(rng); });
  const Eigen::VectorXd r0 = Eigen::VectorXd::NullaryExpr(t, [&] { return u(rng); });
  const Eigen::VectorXd dr = Eigen::VectorXd::NullaryExpr(t, [&] { return u(rng); });
  auto warm = std::make_unique<Solver>();
  int warm_iterations = 0;
  int cold_iterations = 0;
  for (int k = 0; k < 40; ++k) {
    const double s = 0.02 * k;
    auto p = std::make_unique<Problem>();
    ASSERT_TRUE(p->resize(n, kHard, t));
    p->hard.lb.setConstant(-0.8);  // some bounds bind
    p->hard.ub.setConstant(0.8);
    p->hard.A.setZero(kHard, n);
    for (int i = 0; i < kHard; ++i) p->hard.A(i, i) = p->hard.A(i, i + 1) = 1.0;
    p->hard.uA.setConstant(1.0);
    p->J = j0 + s * dj;
    for (int i = 0; i < t; ++i) {
      p->level[static_cast<std::size_t>(i)] = i < 3 ? 1 : (i < 9 ? 2 : 3);
      if (i < 3) {
        p->lo[i] = 0.5 + r0[i] + s * dr[i];  // inequalities on level 1
      } else {
        p->lo[i] = p->hi[i] = 2.0 * (r0[i] + s * dr[i]);
      }
    }
    p->regularization = 1e-3;
    ASSERT_EQ(warm->solve(*p, qp::QpSettings{}), qp::QpStatus::kOptimal) << "step " << k;
    auto cold = std::make_unique<Solver>();
    ASSERT_EQ(cold->solve(*p, qp::QpSettings{}), qp::QpStatus::kOptimal) << "step " << k;
    EXPECT_LE((warm->x() - cold->x()).cwiseAbs().maxCoeff(), 1e-6) << "step " << k;
    for (int l = 1; l <= 3; ++l)
      EXPECT_NEAR(warm->achieved(l), cold->achieved(l), 1e-8 * std::max(1.0, cold->achieved(l))) << "step " << k;
    warm_iterations += warm->iterations();
    cold_iterations += cold->iterations();
  }
  EXPECT_LT(warm_iterations, cold_iterations / 2) << warm_iterations << " warm, " << cold_iterations << " cold";
}

// A level whose rows already hold where the levels above left x costs no QP: there x
// minimizes it (objective 0). Level 1: x0 + x1 <= 5 and x0 >= -1, both true at 0 clipped to
// the bounds [0.5, 3]; level 2: x0 = 1, x1 = 2 (not at that point: solved). Level 3 (the last,
// without regularization): x0 - x1 <= 0, true at level 2's answer: certified too. The answer
// is the one the levels give solved one by one: x = (1, 2).
TEST(HierarchicalSolver, ALevelThatHoldsAtTheLevelsAbovesPointCostsNoQp) {
  auto p = std::make_unique<Problem>();
  ASSERT_TRUE(p->resize(2, 0, 5));
  p->hard.lb.setConstant(0.5);
  p->hard.ub.setConstant(3.0);
  p->J.row(0) << 1.0, 1.0;
  p->hi[0] = 5.0;
  p->J.row(1) << 1.0, 0.0;
  p->lo[1] = -1.0;
  p->level[0] = p->level[1] = 1;
  p->J.row(2) << 1.0, 0.0;
  p->lo[2] = p->hi[2] = 1.0;
  p->J.row(3) << 0.0, 1.0;
  p->lo[3] = p->hi[3] = 2.0;
  p->level[2] = p->level[3] = 2;
  p->J.row(4) << 1.0, -1.0;
  p->hi[4] = 0.0;
  p->level[4] = 3;
  p->regularization = 0.0;
  auto s = std::make_unique<Solver>();
  ASSERT_EQ(s->solve(*p, qp::QpSettings{}), qp::QpStatus::kOptimal);
  EXPECT_TRUE(s->level_report(1).solved_without_qp);
  EXPECT_EQ(s->level_report(1).factorizations, 0);
  EXPECT_FALSE(s->level_report(2).solved_without_qp);
  EXPECT_EQ(s->level_report(2).factorizations, 1);  // two folded equalities: H positive definite
  EXPECT_TRUE(s->level_report(3).solved_without_qp);
  EXPECT_NEAR(s->x()[0], 1.0, 1e-9);
  EXPECT_NEAR(s->x()[1], 2.0, 1e-9);
  EXPECT_EQ(s->achieved(1), 0.0);
  EXPECT_NEAR(s->achieved(2), 0.0, 1e-15);
  EXPECT_EQ(s->achieved(3), 0.0);
  // A row of level 1 that does not hold at the clipped 0 (x0 >= 0.6 > 0.5): level 1 is solved.
  p->lo[1] = 0.6;
  ASSERT_EQ(s->solve(*p, qp::QpSettings{}), qp::QpStatus::kOptimal);
  EXPECT_FALSE(s->level_report(1).solved_without_qp);
  EXPECT_GE(s->level_report(1).factorizations, 1);
  EXPECT_NEAR(s->x()[0], 1.0, 1e-9);
  EXPECT_NEAR(s->x()[1], 2.0, 1e-9);
  // The last level with regularization is never certified (its objective is not 0 at x).
  p->lo[1] = -1.0;
  p->regularization = 1e-3;
  ASSERT_EQ(s->solve(*p, qp::QpSettings{}), qp::QpStatus::kOptimal);
  EXPECT_FALSE(s->level_report(3).solved_without_qp);
}

// A level's equality rows are folded into its QP as sum_i 2 w_i J_i'J_i (H) and
// -sum_i 2 w_i r_i J_i (f), each over its row's nonzero run: against the dense sums over
// rows whose runs start, end and break anywhere (one entry, interior zeros, the full width),
// H symmetric exactly, its inequality rows the only rows of the level's QP.
TEST(HierarchicalSolver, ALevelsEqualitiesFoldIntoItsHessianAsTheirWeightedGram) {
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  auto p = std::make_unique<Problem>();
  constexpr int n = kN;
  constexpr int kEqualities = 7;
  ASSERT_TRUE(p->resize(n, 0, kEqualities + 3));
  p->hard.lb.setConstant(-10.0);
  p->hard.ub.setConstant(10.0);
  const int runs[kEqualities][2] = {{0, 3}, {2, 6}, {5, 8}, {0, 8}, {4, 5}, {1, 7}, {7, 8}};
  for (int i = 0; i < kEqualities; ++i) {
    for (int j = runs[i][0]; j < runs[i][1]; ++j) p->J(i, j) = unit(rng);
    p->lo[i] = p->hi[i] = unit(rng);
    p->weight[i] = 1.0 + 99.0 * std::abs(unit(rng));
    p->level[i] = 2;
  }
  p->J(5, 3) = 0.0;  // a zero inside a run
  for (int i = kEqualities; i < kEqualities + 2; ++i) {  // level 2's inequalities: rows of its QP
    for (int j = 0; j < n; ++j) p->J(i, j) = unit(rng);
    p->lo[i] = -qp::kInfinity;
    p->hi[i] = 0.5;
    p->level[i] = 2;
  }
  p->J(kEqualities + 2, 0) = 1.0;  // level 3 below it, so level 2 is not the regularized last
  p->lo[kEqualities + 2] = p->hi[kEqualities + 2] = 0.0;
  p->level[kEqualities + 2] = 3;
  p->regularization = 1e-3;
  auto s = std::make_unique<Solver>();
  ASSERT_EQ(s->solve(*p, qp::QpSettings{}), qp::QpStatus::kOptimal);
  auto level = std::make_unique<Solver::LevelQp>();
  s->level_problem(*p, 2, *level);

  Eigen::MatrixXd h = Eigen::MatrixXd::Zero(n, n);
  Eigen::VectorXd f = Eigen::VectorXd::Zero(n);
  for (int i = 0; i < kEqualities; ++i) {
    const Eigen::VectorXd row = p->J.row(i).transpose();
    h += 2.0 * p->weight[i] * row * row.transpose();
    f -= 2.0 * p->weight[i] * p->lo[i] * row;
  }
  ASSERT_EQ(level->variables(), n);
  EXPECT_EQ(level->rows(), 2);
  EXPECT_TRUE(level->H == level->H.transpose());
  EXPECT_LE((level->H - h).cwiseAbs().maxCoeff(), 1e-14 * h.cwiseAbs().maxCoeff());
  EXPECT_LE((level->f - f).cwiseAbs().maxCoeff(), 1e-14 * f.cwiseAbs().maxCoeff());
  for (int j = 0; j < n; ++j) {
    for (int k = 0; k < n; ++k) {
      if (h(j, k) == 0.0) {
        EXPECT_EQ(level->H(j, k), 0.0) << j << ", " << k;  // outside every run: untouched
      }
    }
  }
}

TEST(HierarchicalSolver, RejectsInvalidTaskRows) {
  auto p = std::make_unique<Problem>();
  ASSERT_TRUE(p->resize(2, 0, 1));
  p->J.row(0) << 1.0, 0.0;
  p->lo[0] = p->hi[0] = 1.0;
  auto s = std::make_unique<Solver>();
  p->weight[0] = 0.0;
  EXPECT_EQ(s->solve(*p, qp::QpSettings{}), qp::QpStatus::kInvalidInput);
  p->weight[0] = 1.0;
  p->lo[0] = 2.0;  // above hi
  EXPECT_EQ(s->solve(*p, qp::QpSettings{}), qp::QpStatus::kInvalidInput);
  p->lo[0] = 1.0;
  p->level[0] = kLevels + 1;
  EXPECT_EQ(s->solve(*p, qp::QpSettings{}), qp::QpStatus::kInvalidInput);
  p->level[0] = 1;
  p->J(0, 1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(s->solve(*p, qp::QpSettings{}), qp::QpStatus::kInvalidInput);
  p->J(0, 1) = -std::numeric_limits<double>::infinity();
  EXPECT_EQ(s->solve(*p, qp::QpSettings{}), qp::QpStatus::kInvalidInput);
  p->J(0, 1) = 0.0;
  EXPECT_EQ(s->solve(*p, qp::QpSettings{}), qp::QpStatus::kOptimal);
}

// x() after invalid input has the refused problem's n and is zero, not the last solution.
TEST(HierarchicalSolver, InvalidInputLeavesXOfTheProblemsSize) {
  auto valid = std::make_unique<Problem>();
  ASSERT_TRUE(valid->resize(3, 0, 1));
  valid->hard.lb.setConstant(-10.0);
  valid->hard.ub.setConstant(10.0);
  valid->J.row(0) << 1.0, 1.0, 1.0;
  valid->lo[0] = valid->hi[0] = 3.0;
  auto s = std::make_unique<Solver>();
  ASSERT_EQ(s->solve(*valid, qp::QpSettings{}), qp::QpStatus::kOptimal);
  ASSERT_EQ(s->x().size(), 3);
  auto invalid = std::make_unique<Problem>();
  ASSERT_TRUE(invalid->resize(2, 0, 1));
  invalid->J.row(0) << 1.0, 0.0;
  invalid->lo[0] = invalid->hi[0] = 1.0;
  invalid->weight[0] = 0.0;
  ASSERT_EQ(s->solve(*invalid, qp::QpSettings{}), qp::QpStatus::kInvalidInput);
  EXPECT_EQ(s->x().size(), 2);
  EXPECT_TRUE(s->x().isZero(0.0)) << s->x().transpose();
}

TEST(HierarchicalSolver, InfeasibleHardLevelIsReported) {
  auto p = std::make_unique<Problem>();
  ASSERT_TRUE(p->resize(1, 2, 1));
  p->hard.A(0, 0) = 1.0;
  p->hard.lA[0] = 1.0;  // x >= 1
  p->hard.A(1, 0) = 1.0;
  p->hard.uA[1] = 0.0;  // x <= 0
  p->J(0, 0) = 1.0;
  p->lo[0] = p->hi[0] = 0.5;
  auto s = std::make_unique<Solver>();
  EXPECT_EQ(s->solve(*p, qp::QpSettings{}), qp::QpStatus::kInfeasible);
}

TEST(HierarchicalSolver, SolvesWithoutAllocating) {
  auto p = std::make_unique<Problem>();
  ASSERT_TRUE(p->resize(2, 0, 3));
  p->hard.lb.setConstant(-10.0);
  p->hard.ub.setConstant(10.0);
  p->J.row(0) << 1.0, 1.0;
  p->lo[0] = p->hi[0] = 2.0;
  p->J.row(1) << 1.0, 0.0;
  p->J.row(2) << 0.0, 1.0;
  p->lo[1] = p->hi[1] = p->lo[2] = p->hi[2] = 5.0;
  p->level[1] = p->level[2] = 2;
  auto s = std::make_unique<Solver>();
  int optimal = 0;
  {
    test::CountingScope scope;
    for (int k = 0; k < 200; ++k) {
      p->lo[0] = p->hi[0] = 2.0 + 0.01 * k;
      optimal += s->solve(*p, qp::QpSettings{}) == qp::QpStatus::kOptimal ? 1 : 0;
    }
    EXPECT_EQ(scope.allocations(), 0u);
  }
  EXPECT_EQ(optimal, 200);
  {  // positive control: the counter counts in this binary
    test::CountingScope scope;
    auto* q = new double[4];
    test::escape(q);
    delete[] q;
    EXPECT_EQ(scope.allocations(), 1u);
  }
}

}  // namespace
}  // namespace concerto
