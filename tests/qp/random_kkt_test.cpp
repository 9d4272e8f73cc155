// The QP solver on seeded random problems with a known solution (sizes 1-60 x 0-120, cond(H)
// 1 to 1e8, degenerate, duplicate and equality rows, infinite bounds), infeasible and invalid input.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <memory>
#include <random>
#include <string>

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include "concerto/qp/dual_active_set_solver.hpp"
#include "qp/kkt_residuals.hpp"
#include "qp/qp_test_problems.hpp"

namespace concerto::test {
namespace {

constexpr int kMaxVariables = 60;
constexpr int kMaxRows = 124;  // 120 random rows plus the few an infeasibility test appends
using Problem = qp::QpProblem<kMaxVariables, kMaxRows>;
using Solver = qp::DualActiveSetSolver<kMaxVariables, kMaxRows>;

// Every scaled KKT residual of kkt_residuals.hpp must be below this.
constexpr double kKktTolerance = 1e-8;

// x against the known x*, the unique minimizer (H positive definite), by an a posteriori
// bound that follows from the KKT conditions of both points, so no tolerance is tuned to what
// the solver happens to reach. With d = x - x*, r = Hx + f + A'y + z and Hx* + f + A'y* + z* = 0:
//   d'Hd = r'd - (y - y*)'A d - (z - z*)'d <= |r| |d| + C,
//   C = sum over constraints of |mult| |v - side| + |mult*| violation(v),
// since a multiplier of x on the upper side times a'x* - a'x is at most |mult| (u - a'x), and
// a multiplier of x* on the upper side times a'x - a'x* = a'x - u is at most its violation
// (likewise at lower sides and bounds). With d'Hd >= lambda_min |d|^2:
//   |d|_2 <= (|r| + sqrt(|r|^2 + 4 lambda_min C)) / (2 lambda_min).
// |r| gets a rounding allowance of 1e-14 sqrt(n) times the largest term of the sum, for
// the rounding in f = -(Hx* + A'y* + z*) and in r itself. In a degenerate problem (dependent
// active rows, zero multipliers) C is of the order of the solver's primal tolerance and d
// of its square root; in a nondegenerate one d is of the order of the tolerance itself.
double x_error_bound(const Problem& p, const KnownSolution& known, const Eigen::VectorXd& x, const Eigen::VectorXd& y,
                     const Eigen::VectorXd& z) {
  const int n = p.variables();
  const int m = p.rows();
  const Eigen::VectorXd aty = m > 0 ? Eigen::VectorXd(p.A.transpose() * y) : Eigen::VectorXd::Zero(n);
  const Eigen::VectorXd hx = p.H * x;
  const Eigen::VectorXd r = hx + p.f + aty + z;
  const double term_scale = std::max({hx.cwiseAbs().maxCoeff(), p.f.cwiseAbs().maxCoeff(), aty.cwiseAbs().maxCoeff(),
                                      z.cwiseAbs().maxCoeff(), 1e-300});
  const double r_norm = r.norm() + 1e-14 * std::sqrt(static_cast<double>(n)) * term_scale;
  double c = 0.0;
  auto add = [&](double v, double lo, double hi, double mult, double mult_star) {
    if (mult > 0.0) c += mult * std::abs(v - hi);
    if (mult < 0.0) c += -mult * std::abs(v - lo);
    c += std::abs(mult_star) * std::max({0.0, lo - v, v - hi});
  };
  for (int j = 0; j < n; ++j) add(x[j], p.lb[j], p.ub[j], z[j], known.z_star[j]);
  for (int i = 0; i < m; ++i) add(p.A.row(i).dot(x), p.lA[i], p.uA[i], y[i], known.y_star[i]);
  const double l = known.lambda_min;
  return (r_norm + std::sqrt(r_norm * r_norm + 4.0 * l * c)) / (2.0 * l);
}

struct SuiteStats {
  int problems = 0;
  int active = 0;
  int iterations = 0;
  double worst_kkt = 0.0;
  double worst_x_error = 0.0;        // |x - x*|_2
  double worst_x_error_ratio = 0.0;  // |x - x*|_2 / x_error_bound
};

// Builds and solves `count` problems from seeds base_seed + k; every one must be optimal,
// meet the KKT tolerance and land on x*. The seed is in every failure message, so one
// problem can be rebuilt alone.
SuiteStats run_random_suite(std::uint64_t base_seed, int count, const RandomQpOptions& options) {
  auto problem = std::make_unique<Problem>();
  auto solver = std::make_unique<Solver>();
  const qp::QpSettings settings;
  SuiteStats stats;
  KnownSolution known;
  int failures = 0;
  for (int k = 0; k < count && failures < 10; ++k) {
    const std::uint64_t seed = base_seed + static_cast<std::uint64_t>(k);
    std::mt19937_64 rng(seed);
    if (!make_random_qp(rng, options, *problem, known)) {
      ADD_FAILURE() << "seed " << seed << ": generator sizes over capacity";
      ++failures;
      continue;
    }
    solver->reset();  // each problem cold: warm starts have their own test
    const qp::QpStatus status = solver->solve(*problem, settings);
    const KktResiduals kkt = kkt_residuals(*problem, solver->x(), solver->row_multipliers(), solver->bound_multipliers());
    const double x_error = (solver->x() - known.x_star).norm();
    const double x_bound = x_error_bound(*problem, known, solver->x(), solver->row_multipliers(), solver->bound_multipliers());
    const bool ok = status == qp::QpStatus::kOptimal && kkt.worst() <= kKktTolerance && x_error <= x_bound;
    if (!ok) {
      ++failures;
      ADD_FAILURE() << "seed " << seed << " (n " << problem->variables() << ", m " << problem->rows() << ", cond "
                    << known.cond << ", active " << known.active_count << "): status " << qp::to_string(status)
                    << ", " << kkt << ", |x - x*| " << x_error << " (bound " << x_bound << "), iterations "
                    << solver->iterations();
    }
    ++stats.problems;
    stats.active += known.active_count;
    stats.iterations += solver->iterations();
    stats.worst_kkt = std::max(stats.worst_kkt, kkt.worst());
    stats.worst_x_error = std::max(stats.worst_x_error, x_error);
    stats.worst_x_error_ratio = std::max(stats.worst_x_error_ratio, x_error / x_bound);
  }
  return stats;
}

void report(const char* name, const SuiteStats& s) {
  std::printf("%s: %d problems, %.1f active constraints and %.1f iterations on average, worst KKT %.2e, worst "
              "|x - x*| %.2e, worst |x - x*| / bound %.2e\n",
              name, s.problems, static_cast<double>(s.active) / std::max(1, s.problems),
              static_cast<double>(s.iterations) / std::max(1, s.problems), s.worst_kkt, s.worst_x_error,
              s.worst_x_error_ratio);
}

// ---- optimal problems: 15,500 in all -----------------------------------------------------------

TEST(RandomKkt, SmallProblems) {
  RandomQpOptions o;
  o.max_variables = 8;
  o.max_rows = 16;
  const SuiteStats s = run_random_suite(1000000, 5000, o);
  report("small", s);
  EXPECT_EQ(s.problems, 5000);
}

TEST(RandomKkt, MediumProblems) {
  RandomQpOptions o;
  o.min_variables = 8;
  o.max_variables = 30;
  o.max_rows = 60;
  const SuiteStats s = run_random_suite(2000000, 3000, o);
  report("medium", s);
  EXPECT_EQ(s.problems, 3000);
}

TEST(RandomKkt, LargeProblems) {
  RandomQpOptions o;
  o.min_variables = 30;
  o.max_variables = 60;
  o.min_rows = 40;
  o.max_rows = 120;
  const SuiteStats s = run_random_suite(3000000, 1500, o);
  report("large", s);
  EXPECT_EQ(s.problems, 1500);
}

// cond(H) in [1e6, 1e8] only, all sizes.
TEST(RandomKkt, IllConditioned) {
  RandomQpOptions o;
  o.min_log10_cond = 6.0;
  o.max_log10_cond = 8.0;
  const SuiteStats s = run_random_suite(4000000, 1500, o);
  report("ill-conditioned", s);
  EXPECT_EQ(s.problems, 1500);
}

// Many duplicate and dependent active rows, many weakly active ones (zero multipliers):
// the working set meets linearly dependent candidates on every path.
TEST(RandomKkt, Degenerate) {
  RandomQpOptions o;
  o.max_variables = 30;
  o.max_rows = 90;
  o.active_row_fraction = 0.5;
  o.duplicate_fraction = 0.2;
  o.dependent_fraction = 0.2;
  o.weakly_active_fraction = 0.4;
  o.active_bound_fraction = 0.4;
  const SuiteStats s = run_random_suite(5000000, 2000, o);
  report("degenerate", s);
  EXPECT_EQ(s.problems, 2000);
}

// Mostly equalities and fixed variables, and rows that are free or one-sided.
TEST(RandomKkt, EqualitiesAndInfiniteBounds) {
  RandomQpOptions o;
  o.max_variables = 40;
  o.max_rows = 40;
  o.equality_fraction = 0.4;
  o.fixed_variable_fraction = 0.1;
  o.infinite_bound_fraction = 0.7;
  o.free_row_fraction = 0.1;
  const SuiteStats s = run_random_suite(6000000, 1500, o);
  report("equalities", s);
  EXPECT_EQ(s.problems, 1500);
}

// The generator really produces what the suites claim (a suite of trivially unconstrained
// problems would pass the KKT checks too).
TEST(RandomKkt, GeneratorCoversTheClaimedRange) {
  RandomQpOptions o;
  auto problem = std::make_unique<Problem>();
  KnownSolution known;
  int max_n = 0;
  int max_m = 0;
  int min_n = 1000;
  int min_m = 1000;
  double min_cond = 1e300;
  double max_cond = 0.0;
  int equalities = 0;
  int infinite = 0;
  int more_active_than_variables = 0;
  for (std::uint64_t seed = 0; seed < 300; ++seed) {
    std::mt19937_64 rng(seed);
    ASSERT_TRUE(make_random_qp(rng, o, *problem, known));
    max_n = std::max(max_n, problem->variables());
    min_n = std::min(min_n, problem->variables());
    max_m = std::max(max_m, problem->rows());
    min_m = std::min(min_m, problem->rows());
    min_cond = std::min(min_cond, known.cond);
    max_cond = std::max(max_cond, known.cond);
    for (int i = 0; i < problem->rows(); ++i) {
      equalities += problem->lA[i] == problem->uA[i];
      infinite += std::isinf(problem->lA[i]) + std::isinf(problem->uA[i]);
    }
    more_active_than_variables += known.active_count > problem->variables();
    // The known point is feasible and stationary with its multipliers.
    const KktResiduals kkt = kkt_residuals(*problem, known.x_star, known.y_star, known.z_star);
    ASSERT_LE(kkt.worst(), 1e-12) << "seed " << seed << ": " << kkt;
    // cond(H) is what the generator says.
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(Eigen::MatrixXd(problem->H));
    if (problem->variables() > 1) {
      EXPECT_NEAR(std::log10(eig.eigenvalues().maxCoeff() / eig.eigenvalues().minCoeff()), std::log10(known.cond), 0.1)
          << "seed " << seed;
    }
  }
  EXPECT_EQ(min_n, 1);
  EXPECT_GE(max_n, 58);
  EXPECT_LE(min_m, 2);
  EXPECT_GE(max_m, 115);
  EXPECT_LT(min_cond, 10.0);
  EXPECT_GT(max_cond, 1e7);
  EXPECT_GT(equalities, 100);
  EXPECT_GT(infinite, 1000);
  EXPECT_GT(more_active_than_variables, 5);
}

// Rows of A scaled from 1e-3 to 1e3: the solver's normalization of the rows must not turn
// into violations in x.
TEST(RandomKkt, BadlyScaledRows) {
  RandomQpOptions o;
  o.max_variables = 40;
  o.max_rows = 80;
  o.max_log10_cond = 6.0;
  o.log10_row_scale = 3.0;
  const SuiteStats s = run_random_suite(6500000, 1500, o);
  report("badly scaled", s);
  EXPECT_EQ(s.problems, 1500);
}

// ---- infeasible problems ----------------------------------------------------------------------

// Appends row a with bounds [lo, hi] to a problem.
void append_row(Problem& p, const Eigen::RowVectorXd& a, double lo, double hi) {
  const int m = p.rows();
  const int n = p.variables();
  Problem copy = p;
  ASSERT_TRUE(p.resize(n, m + 1));
  p.H = copy.H;
  p.f = copy.f;
  p.lb = copy.lb;
  p.ub = copy.ub;
  p.A.topRows(m) = copy.A.topRows(m);
  p.lA.head(m) = copy.lA.head(m);
  p.uA.head(m) = copy.uA.head(m);
  p.A.row(m) = a;
  p.lA[m] = lo;
  p.uA[m] = hi;
}

// Random feasible problems made infeasible four ways; every one must say kInfeasible.
TEST(RandomKkt, InfeasibleProblemsAreNeverOptimal) {
  auto base = std::make_unique<Problem>();
  auto problem = std::make_unique<Problem>();
  auto solver = std::make_unique<Solver>();
  RandomQpOptions o;
  o.max_variables = 30;
  o.max_rows = 60;
  KnownSolution known;
  int counts[4] = {0, 0, 0, 0};
  for (std::uint64_t seed = 7000000; seed < 7000000 + 800; ++seed) {
    std::mt19937_64 rng(seed);
    ASSERT_TRUE(make_random_qp(rng, o, *base, known));
    std::normal_distribution<double> gauss(0.0, 1.0);
    const int n = base->variables();
    Eigen::RowVectorXd a(n);
    Eigen::RowVectorXd b(n);
    for (int j = 0; j < n; ++j) a[j] = gauss(rng), b[j] = gauss(rng);
    *problem = *base;
    const int kind = static_cast<int>(seed % 4);
    std::string what;
    switch (kind) {
      case 0:  // a'x <= 1 and a'x >= 2
        append_row(*problem, a, -qp::kInfinity, 1.0);
        append_row(*problem, a, 2.0, qp::kInfinity);
        what = "a'x <= 1, a'x >= 2";
        break;
      case 1:  // a'x <= 0, b'x <= 0, (a + b)'x >= 1: no two of them conflict, all three do
        append_row(*problem, a, -qp::kInfinity, 0.0);
        append_row(*problem, b, -qp::kInfinity, 0.0);
        append_row(*problem, a + b, 1.0, qp::kInfinity);
        what = "a'x <= 0, b'x <= 0, (a+b)'x >= 1";
        break;
      case 2: {  // every variable in [-1, 1], and an equality sum |x| beyond reach
        for (int j = 0; j < n; ++j) {
          problem->lb[j] = std::max(problem->lb[j], -1.0);
          problem->ub[j] = std::min(problem->ub[j], 1.0);
          if (problem->lb[j] > problem->ub[j]) problem->lb[j] = problem->ub[j] = 0.0;
        }
        append_row(*problem, Eigen::RowVectorXd::Ones(n), n + 0.5, n + 0.5);
        what = "bounds [-1, 1] and sum x = n + 0.5";
        break;
      }
      case 3:  // the same equality twice with different values
        append_row(*problem, a, 1.0, 1.0);
        append_row(*problem, 2.0 * a, 2.5, 2.5);
        what = "a'x = 1 and 2a'x = 2.5";
        break;
    }
    solver->reset();
    const qp::QpStatus status = solver->solve(*problem, qp::QpSettings{});
    EXPECT_EQ(status, qp::QpStatus::kInfeasible) << "seed " << seed << " (" << what << "): " << qp::to_string(status);
    ++counts[kind];
  }
  for (int c : counts) EXPECT_EQ(c, 200);
}

// A zero row of A with 0 outside its bounds, and bounds that contradict an equality on
// one variable: the smallest infeasible problems.
TEST(RandomKkt, SmallInfeasibleProblems) {
  auto solver = std::make_unique<Solver>();
  Problem p;
  ASSERT_TRUE(p.resize(2, 1));
  p.H.setIdentity();
  p.lA[0] = 1.0;  // 0'x >= 1
  EXPECT_EQ(solver->solve(p, qp::QpSettings{}), qp::QpStatus::kInfeasible);

  ASSERT_TRUE(p.resize(2, 1));
  p.H.setIdentity();
  p.A << 1.0, 0.0;
  p.lA[0] = p.uA[0] = 3.0;  // x0 = 3
  p.lb << -1.0, -1.0;
  p.ub << 1.0, 1.0;  // x0 <= 1
  solver->reset();
  EXPECT_EQ(solver->solve(p, qp::QpSettings{}), qp::QpStatus::kInfeasible);

  // The same infeasible problem after the solver held a working set from a feasible one.
  Problem feasible = p;
  feasible.lA[0] = feasible.uA[0] = 0.5;
  ASSERT_EQ(solver->solve(feasible, qp::QpSettings{}), qp::QpStatus::kOptimal);
  EXPECT_EQ(solver->solve_changed_vectors(p, qp::QpSettings{}), qp::QpStatus::kInfeasible);
}

// ---- invalid input ----------------------------------------------------------------------------

// After a refused problem: x zero with its n (f.size()), the multipliers zero with its n and m.
void expect_results_of_size(const Solver& solver, const Problem& p, const char* what) {
  EXPECT_EQ(solver.x().size(), p.variables()) << what;
  EXPECT_TRUE(solver.x().isZero(0.0)) << what;
  EXPECT_EQ(solver.bound_multipliers().size(), p.variables()) << what;
  EXPECT_EQ(solver.row_multipliers().size(), p.rows()) << what;
}

TEST(RandomKkt, InvalidInputIsRejected) {
  auto base = std::make_unique<Problem>();
  auto problem = std::make_unique<Problem>();
  auto solver = std::make_unique<Solver>();
  RandomQpOptions o;
  o.min_variables = 2;
  o.max_variables = 10;
  o.min_rows = 2;
  o.max_rows = 10;
  KnownSolution known;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (std::uint64_t seed = 8000000; seed < 8000000 + 50; ++seed) {
    std::mt19937_64 rng(seed);
    ASSERT_TRUE(make_random_qp(rng, o, *base, known));
    ASSERT_EQ(solver->solve(*base, qp::QpSettings{}), qp::QpStatus::kOptimal) << "seed " << seed;
    const int n = base->variables();
    const int m = base->rows();
    std::uniform_int_distribution<int> var(0, n - 1);
    std::uniform_int_distribution<int> row(0, m - 1);
    const int j = var(rng);
    const int i = row(rng);
    struct Case {
      const char* what;
      void (*mutate)(Problem&, int, int, double);
      bool matrix_entry = false;  // an entry of H or A: solve_changed_vectors does not read them
    };
    const Case cases[] = {
        {"NaN in H", [](Problem& p, int jj, int, double v) { p.H(jj, jj) = v; }, true},
        {"NaN in H off the diagonal", [](Problem& p, int jj, int, double v) { p.H(jj, (jj + 1) % p.variables()) = v; },
         true},
        {"infinity in H", [](Problem& p, int jj, int, double) { p.H(jj, jj) = qp::kInfinity; }, true},
        {"NaN in f", [](Problem& p, int jj, int, double v) { p.f[jj] = v; }},
        {"infinity in f", [](Problem& p, int jj, int, double) { p.f[jj] = -qp::kInfinity; }},
        {"NaN in A", [](Problem& p, int jj, int ii, double v) { p.A(ii, jj) = v; }, true},
        {"infinity in A", [](Problem& p, int jj, int ii, double) { p.A(ii, jj) = qp::kInfinity; }, true},
        {"NaN in lb", [](Problem& p, int jj, int, double v) { p.lb[jj] = v; }},
        {"NaN in uA", [](Problem& p, int, int ii, double v) { p.uA[ii] = v; }},
        {"NaN in lA", [](Problem& p, int, int ii, double v) { p.lA[ii] = v; }},
        {"lb > ub", [](Problem& p, int jj, int, double) { p.lb[jj] = 1.0, p.ub[jj] = 0.5; }},
        {"lA > uA", [](Problem& p, int, int ii, double) { p.lA[ii] = 1.0, p.uA[ii] = 0.5; }},
        {"lb = +inf", [](Problem& p, int jj, int, double) { p.lb[jj] = p.ub[jj] = qp::kInfinity; }},
        {"uA = -inf", [](Problem& p, int, int ii, double) { p.lA[ii] = p.uA[ii] = -qp::kInfinity; }},
        {"f shorter than H", [](Problem& p, int, int, double) { p.f.resize(p.variables() - 1); }},
        {"H not square", [](Problem& p, int, int, double) { p.H.conservativeResize(p.H.rows(), p.H.cols() - 1); }},
        {"A with too few columns", [](Problem& p, int, int, double) { p.A.conservativeResize(p.A.rows(), p.A.cols() - 1); }},
        {"uA shorter than lA", [](Problem& p, int, int, double) { p.uA.conservativeResize(p.rows() - 1); }},
        {"A with too few rows", [](Problem& p, int, int, double) { p.A.conservativeResize(p.rows() - 1, p.A.cols()); }},
    };
    for (const Case& c : cases) {
      *problem = *base;
      c.mutate(*problem, j, i, nan);
      EXPECT_EQ(solver->solve(*problem, qp::QpSettings{}), qp::QpStatus::kInvalidInput) << "seed " << seed << ": " << c.what;
      EXPECT_EQ(solver->status(), qp::QpStatus::kInvalidInput);
      EXPECT_TRUE(solver->x().allFinite()) << c.what;
      expect_results_of_size(*solver, *problem, c.what);
      // The changed-vectors path validates the sizes and the vectors it reads. It does not
      // read H and A (the factors of the last solve stand for them): a bad entry there leaves
      // the solution of the base problem, finite and unchanged.
      ASSERT_EQ(solver->solve(*base, qp::QpSettings{}), qp::QpStatus::kOptimal);
      const Eigen::VectorXd base_x = solver->x();
      const double base_objective = solver->objective();
      const qp::QpStatus changed = solver->solve_changed_vectors(*problem, qp::QpSettings{});
      if (c.matrix_entry) {
        EXPECT_EQ(changed, qp::QpStatus::kOptimal) << "seed " << seed << ": " << c.what << " (solve_changed_vectors)";
        EXPECT_LE((solver->x() - base_x).cwiseAbs().maxCoeff(), 1e-12 * std::max(1.0, base_x.cwiseAbs().maxCoeff()))
            << c.what;
        EXPECT_TRUE(std::isfinite(solver->objective())) << c.what;
        EXPECT_NEAR(solver->objective(), base_objective, 1e-12 * std::max(1.0, std::abs(base_objective))) << c.what;
      } else {
        EXPECT_EQ(changed, qp::QpStatus::kInvalidInput) << "seed " << seed << ": " << c.what << " (solve_changed_vectors)";
      }
    }
    // Sizes over the capacity cannot be set: resize refuses them and leaves the problem usable.
    EXPECT_FALSE(problem->resize(kMaxVariables + 1, 0));
    EXPECT_FALSE(problem->resize(1, kMaxRows + 1));
    EXPECT_FALSE(problem->resize(0, 0));
  }
  // A problem of a smaller capacity in a solver: sizes within the solver but over a
  // capacity of one cannot happen by type; an empty problem (no variables) is invalid.
  Problem empty;
  EXPECT_EQ(solver->solve(empty, qp::QpSettings{}), qp::QpStatus::kInvalidInput);
  expect_results_of_size(*solver, empty, "no variables");
}

// x() and the multipliers have the sizes of the problem just refused, not of the solve
// before it (nor max(n, 1) of a solver that never solved): a caller reading x.head(n) or
// x[j] for j < n stays in range.
TEST(RandomKkt, InvalidInputLeavesResultsOfTheProblemsSize) {
  auto problem = std::make_unique<Problem>();
  ASSERT_TRUE(problem->resize(5, 3));
  problem->H.setIdentity();
  problem->f.setOnes();
  problem->A.setOnes();
  problem->uA.setOnes();
  problem->H(2, 2) = std::numeric_limits<double>::quiet_NaN();
  auto fresh = std::make_unique<Solver>();
  ASSERT_EQ(fresh->solve(*problem, qp::QpSettings{}), qp::QpStatus::kInvalidInput);
  expect_results_of_size(*fresh, *problem, "a fresh solver");
  // After a solve of another size (2 variables, 1 row).
  auto other = std::make_unique<Problem>();
  ASSERT_TRUE(other->resize(2, 1));
  other->H.setIdentity();
  other->f << -3.0, 1.0;
  other->A << 1.0, 1.0;
  other->uA[0] = 1.0;
  ASSERT_EQ(fresh->solve(*other, qp::QpSettings{}), qp::QpStatus::kOptimal);
  ASSERT_EQ(fresh->solve(*problem, qp::QpSettings{}), qp::QpStatus::kInvalidInput);
  expect_results_of_size(*fresh, *problem, "after a 2 x 1 solve");
  EXPECT_EQ(fresh->objective(), 0.0);
}

// ---- iteration limit --------------------------------------------------------------------------

TEST(RandomKkt, TightIterationCapGivesIterationLimit) {
  auto problem = std::make_unique<Problem>();
  auto solver = std::make_unique<Solver>();
  RandomQpOptions o;
  o.min_variables = 30;
  o.max_variables = 40;
  o.min_rows = 60;
  o.max_rows = 80;
  o.active_row_fraction = 0.5;
  o.max_log10_cond = 3.0;
  KnownSolution known;
  for (std::uint64_t seed = 9000000; seed < 9000000 + 20; ++seed) {
    std::mt19937_64 rng(seed);
    ASSERT_TRUE(make_random_qp(rng, o, *problem, known));
    solver->reset();
    ASSERT_EQ(solver->solve(*problem, qp::QpSettings{}), qp::QpStatus::kOptimal) << "seed " << seed;
    const int needed = solver->iterations();
    ASSERT_GT(needed, 4) << "seed " << seed << ": the problem must need several iterations";
    qp::QpSettings tight;
    tight.max_iterations = needed / 2;
    solver->reset();
    EXPECT_EQ(solver->solve(*problem, tight), qp::QpStatus::kIterationLimit) << "seed " << seed;
    EXPECT_LE(solver->iterations(), tight.max_iterations);
    EXPECT_TRUE(solver->x().allFinite());
    // One iteration fewer than needed still stops; exactly enough does not.
    tight.max_iterations = needed - 1;
    solver->reset();
    EXPECT_EQ(solver->solve(*problem, tight), qp::QpStatus::kIterationLimit) << "seed " << seed;
    tight.max_iterations = needed;
    solver->reset();
    EXPECT_EQ(solver->solve(*problem, tight), qp::QpStatus::kOptimal) << "seed " << seed;
  }
}

}  // namespace
}  // namespace concerto::test
