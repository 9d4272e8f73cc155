// Allocation-freedom of the QP solver (DESIGN.md section 6): no heap in solve,
// solve_changed_vectors, with soft rows or the proximal path for a positive semidefinite H,
// over many solves.

// Before every include: Eigen checks its own heap use only with EIGEN_RUNTIME_NO_MALLOC,
// and reports through eigen_assert, which NDEBUG (RelWithDebInfo) would compile out. This
// TU is the binary's only user of Eigen, so the changed definitions cannot clash.
#undef NDEBUG
#define EIGEN_RUNTIME_NO_MALLOC

#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <random>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include "concerto/qp/dual_active_set_solver.hpp"
#include "qp/qp_test_problems.hpp"
#include "support/allocation_counter.hpp"

namespace concerto::test {
namespace {

constexpr int kMaxVariables = 40;
constexpr int kMaxRows = 80;
using Problem = qp::QpProblem<kMaxVariables, kMaxRows>;
using Solver = qp::DualActiveSetSolver<kMaxVariables, kMaxRows>;

// Problems built (with heap, outside any counting scope) before the counted loops.
std::vector<std::unique_ptr<Problem>> make_problems(std::uint64_t seed, int count) {
  std::vector<std::unique_ptr<Problem>> problems;
  RandomQpOptions o;
  o.max_variables = kMaxVariables;
  o.max_rows = kMaxRows;
  // Conditioning and degeneracy kept moderate: this binary is about the heap, and the
  // known solver failures on degenerate ill-conditioned problems (solver_regression_test)
  // must not mask it.
  o.max_log10_cond = 4.0;
  o.duplicate_fraction = 0.0;
  o.dependent_fraction = 0.0;
  KnownSolution known;
  for (int k = 0; k < count; ++k) {
    std::mt19937_64 rng(seed + static_cast<std::uint64_t>(k));
    problems.push_back(std::make_unique<Problem>());
    EXPECT_TRUE(make_random_qp(rng, o, *problems.back(), known));
  }
  return problems;
}

// Eigen's own guard as well as the counter: the guard names an Eigen temporary in an
// assertion, the counter catches every other allocation.
struct NoMallocGuard {
  NoMallocGuard() { Eigen::internal::set_is_malloc_allowed(false); }
  ~NoMallocGuard() { Eigen::internal::set_is_malloc_allowed(true); }
  NoMallocGuard(const NoMallocGuard&) = delete;
  NoMallocGuard& operator=(const NoMallocGuard&) = delete;
};

TEST(QpAllocation, CounterIsLiveInThisBinary) {
  CountingScope scope;
  int* p = new int(7);
  escape(p);
  delete p;
  std::vector<double> v(100, 1.0);
  escape(v.data());
  EXPECT_GE(scope.allocations(), 2u);
  EXPECT_GE(scope.deallocations(), 1u);
  EXPECT_GE(scope.bytes_requested(), sizeof(int) + 100 * sizeof(double));
}

TEST(QpAllocation, SolveOfNewMatricesDoesNotAllocate) {
  const auto problems = make_problems(10000, 50);
  auto solver = std::make_unique<Solver>();
  int optimal = 0;
  int iterations = 0;
  {
    CountingScope scope;
    NoMallocGuard guard;
    for (int lap = 0; lap < 4; ++lap)
      for (const auto& p : problems) {
        optimal += solver->solve(*p, qp::QpSettings{}) == qp::QpStatus::kOptimal;
        iterations += solver->iterations();
      }
    EXPECT_EQ(scope.allocations(), 0u);
    EXPECT_EQ(scope.deallocations(), 0u);
  }
  EXPECT_EQ(optimal, 4 * 50);  // the loop really solved
  EXPECT_GT(iterations, 4 * 50);
}

// Each problem solved once by solve() and then `variants` times by solve_changed_vectors()
// with f moved along one direction and back (every variant a valid problem), all inside a
// counting scope: no heap event, and every solve optimal.
template <typename SolverType>
void expect_solves_without_allocating(const std::vector<std::unique_ptr<Problem>>& problems, int variants) {
  auto solver = std::make_unique<SolverType>();
  auto varied = std::make_unique<Problem>();
  int optimal = 0;
  int solves = 0;
  {
    CountingScope scope;
    NoMallocGuard guard;
    for (const auto& p : problems) {
      *varied = *p;  // fixed-capacity storage: a copy, not an allocation
      optimal += solver->solve(*varied, qp::QpSettings{}) == qp::QpStatus::kOptimal;
      ++solves;
      for (int k = 1; k <= variants; ++k) {
        const double s = 0.01 * static_cast<double>(k % 20 - 10);
        varied->f = p->f + s * p->f.cwiseAbs();
        optimal += solver->solve_changed_vectors(*varied, qp::QpSettings{}) == qp::QpStatus::kOptimal;
        ++solves;
      }
    }
    EXPECT_EQ(scope.allocations(), 0u);
    EXPECT_EQ(scope.deallocations(), 0u);
  }
  EXPECT_EQ(optimal, solves);
}

TEST(QpAllocation, SolveChangedVectorsDoesNotAllocate) {
  expect_solves_without_allocating<Solver>(make_problems(20000, 10), 100);
}

// Soft rows (a slack coordinate of their own in the working set) through both solve paths.
TEST(QpAllocation, SoftRowsDoNotAllocate) {
  auto problems = make_problems(21000, 10);
  for (auto& p : problems)
    for (int i = 0; i < p->rows(); i += 2) p->soft_weight[i] = 1.0 + i;  // every other row soft
  expect_solves_without_allocating<qp::DualActiveSetSolver<kMaxVariables, kMaxRows, kMaxRows>>(problems, 20);
}

// A positive semidefinite H (rank n - 2, every variable bounded) takes the proximal path:
// the Cholesky of H itself fails, so the solver must factorize H + eps I.
TEST(QpAllocation, ProximalPathDoesNotAllocate) {
  std::vector<std::unique_ptr<Problem>> problems;
  std::mt19937_64 rng(30000);
  std::normal_distribution<double> gauss(0.0, 1.0);
  for (int k = 0; k < 20; ++k) {
    const int n = 4 + k;
    const int m = n;
    auto p = std::make_unique<Problem>();
    ASSERT_TRUE(p->resize(n, m));
    Eigen::MatrixXd g(n, n - 2);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n - 2; ++j) g(i, j) = gauss(rng);
    p->H = g * g.transpose();
    for (int j = 0; j < n; ++j) {
      p->f[j] = gauss(rng);
      p->lb[j] = -1.0;
      p->ub[j] = 1.0;
    }
    for (int i = 0; i < m; ++i) {
      for (int j = 0; j < n; ++j) p->A(i, j) = gauss(rng);
      p->lA[i] = -2.0;
      p->uA[i] = 2.0;
    }
    // The control: H is singular, so this problem cannot take the definite path.
    const double smallest = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(Eigen::MatrixXd(p->H)).eigenvalues()[0];
    EXPECT_LT(std::abs(smallest), 1e-10 * p->H.norm());
    problems.push_back(std::move(p));
  }
  auto solver = std::make_unique<Solver>();
  auto varied = std::make_unique<Problem>();
  int optimal = 0;
  int solves = 0;
  {
    CountingScope scope;
    NoMallocGuard guard;
    for (int lap = 0; lap < 3; ++lap)
      for (const auto& p : problems) {
        *varied = *p;
        optimal += solver->solve(*varied, qp::QpSettings{}) == qp::QpStatus::kOptimal;
        varied->f *= 0.9;
        optimal += solver->solve_changed_vectors(*varied, qp::QpSettings{}) == qp::QpStatus::kOptimal;
        solves += 2;
      }
    EXPECT_EQ(scope.allocations(), 0u);
    EXPECT_EQ(scope.deallocations(), 0u);
  }
  EXPECT_EQ(optimal, solves);
}

// The failure paths return without allocating too: invalid input, infeasibility, the cap.
TEST(QpAllocation, FailureStatusesDoNotAllocate) {
  auto problems = make_problems(40000, 30);
  auto solver = std::make_unique<Solver>();
  auto bad = std::make_unique<Problem>();
  qp::QpSettings capped;
  capped.max_iterations = 1;
  int invalid = 0;
  int infeasible = 0;
  int capped_count = 0;
  int contradictions = 0;
  {
    CountingScope scope;
    NoMallocGuard guard;
    for (const auto& p : problems) {
      *bad = *p;
      bad->f[0] = std::numeric_limits<double>::quiet_NaN();
      invalid += solver->solve(*bad, qp::QpSettings{}) == qp::QpStatus::kInvalidInput;
      if (p->rows() >= 2 && p->A.row(0).cwiseAbs().maxCoeff() > 0.0) {
        *bad = *p;  // a'x <= 1 and a'x >= 2
        bad->A.row(1) = bad->A.row(0);
        bad->lA[0] = -qp::kInfinity;
        bad->uA[0] = 1.0;
        bad->lA[1] = 2.0;
        bad->uA[1] = qp::kInfinity;
        infeasible += solver->solve(*bad, qp::QpSettings{}) == qp::QpStatus::kInfeasible;
        ++contradictions;
      }
      solver->reset();
      capped_count += solver->solve(*p, capped) == qp::QpStatus::kIterationLimit;
    }
    EXPECT_EQ(scope.allocations(), 0u);
  }
  EXPECT_EQ(invalid, 30);
  EXPECT_GT(contradictions, 20);
  EXPECT_EQ(infeasible, contradictions);
  EXPECT_GT(capped_count, 10);  // most random problems need more than one iteration
}

// The answer's check in the problem's units and its last tier (held bounds set, held rows
// refined, the iteration resumed without the floor), the objective evaluated from H and f,
// and the refusals kInaccurate and kInvalidSettings, on data spread over 1e-150..1e150 and
// beside small H: no heap either. The statuses are counted so that the loop is known to
// reach both outcomes.
TEST(QpAllocation, CheckOfTheAnswerDoesNotAllocate) {
  std::vector<std::unique_ptr<Problem>> problems;
  RandomQpOptions o;
  o.max_variables = 20;
  o.max_rows = 40;
  o.max_log10_cond = 4.0;
  KnownSolution known;
  for (int k = 0; k < 60; ++k) {
    std::mt19937_64 rng(50000 + static_cast<std::uint64_t>(k));
    problems.push_back(std::make_unique<Problem>());
    Problem& p = *problems.back();
    ASSERT_TRUE(make_random_qp(rng, o, p, known));
    std::uniform_real_distribution<double> exponent(-150.0, 150.0);
    if (k % 2 == 0) {  // every bound pair spread over 1e-150..1e150
      for (int j = 0; j < p.variables(); ++j) {
        const double factor = std::pow(10.0, exponent(rng));
        p.lb[j] *= factor;
        p.ub[j] *= factor;
      }
    } else {  // H and f apart
      p.H *= std::pow(10.0, exponent(rng));
      p.f *= std::pow(10.0, exponent(rng));
    }
  }
  auto two = std::make_unique<Problem>();  // lb = ub = 1e155: the objective overflows
  ASSERT_TRUE(two->resize(2, 0));
  two->H.setIdentity();
  two->lb.setConstant(1e155);
  two->ub.setConstant(1e155);
  qp::QpSettings nan_tolerance;
  nan_tolerance.primal_tolerance = std::numeric_limits<double>::quiet_NaN();
  auto solver = std::make_unique<Solver>();
  int optimal = 0;
  int inaccurate = 0;
  int invalid_settings = 0;
  {
    CountingScope scope;
    NoMallocGuard guard;
    for (const auto& p : problems) {
      solver->reset();
      const qp::QpStatus status = solver->solve(*p, qp::QpSettings{});
      optimal += status == qp::QpStatus::kOptimal ? 1 : 0;
      inaccurate += status == qp::QpStatus::kInaccurate ? 1 : 0;
    }
    inaccurate += solver->solve(*two, qp::QpSettings{}) == qp::QpStatus::kInaccurate ? 1 : 0;
    invalid_settings += solver->solve(*two, nan_tolerance) == qp::QpStatus::kInvalidSettings ? 1 : 0;
    EXPECT_EQ(scope.allocations(), 0u);
    EXPECT_EQ(scope.deallocations(), 0u);
  }
  EXPECT_GT(optimal, 10);
  EXPECT_GT(inaccurate, 1);
  EXPECT_EQ(invalid_settings, 1);
}

}  // namespace
}  // namespace concerto::test
