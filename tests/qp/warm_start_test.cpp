// Warm starts of the QP solver: slowly varying sequences solved with one solver object give
// the cold solution of a fresh solver in fewer iterations, also when rows come and go by row_id.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <numeric>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "concerto/qp/dual_active_set_solver.hpp"
#include "qp/kkt_residuals.hpp"
#include "qp/qp_test_problems.hpp"

namespace concerto::test {
namespace {

constexpr int kMaxVariables = 30;
constexpr int kMaxRows = 60;
using Problem = qp::QpProblem<kMaxVariables, kMaxRows>;
using Solver = qp::DualActiveSetSolver<kMaxVariables, kMaxRows>;

constexpr int kSteps = 48;           // variants per sequence, along one closed curve
constexpr double kDelta = 0.05;      // size of the perturbation, relative to the data's RMS
constexpr double kSameSolution = 1e-9;  // |x_warm - x_cold| / max(1, |x_cold|)

// Nondegenerate problems (no duplicate, dependent or weakly active rows): there the
// solution is a smooth function of the data and one active set is the answer, so a warm
// and a cold solve can only differ by rounding.
RandomQpOptions sequence_options() {
  RandomQpOptions o;
  o.min_variables = 5;
  o.max_variables = kMaxVariables;
  o.min_rows = 5;
  o.max_rows = kMaxRows;
  o.max_log10_cond = 4.0;
  o.duplicate_fraction = 0.0;
  o.dependent_fraction = 0.0;
  o.weakly_active_fraction = 0.0;
  return o;
}

double rms(const Eigen::MatrixXd& m) { return std::sqrt(m.squaredNorm() / std::max<Eigen::Index>(1, m.size())); }

Eigen::MatrixXd gaussian(std::mt19937_64& rng, int rows, int cols) {
  std::normal_distribution<double> g(0.0, 1.0);
  Eigen::MatrixXd m(rows, cols);
  for (int i = 0; i < rows; ++i)
    for (int j = 0; j < cols; ++j) m(i, j) = g(rng);
  return m;
}

// The perturbation of step k along the closed curve d = delta (cos t - 1) u1 + delta sin t u2.
Eigen::MatrixXd curve(int k, const Eigen::MatrixXd& u1, const Eigen::MatrixXd& u2) {
  const double t = 2.0 * 3.14159265358979323846 * k / kSteps;
  return kDelta * (std::cos(t) - 1.0) * u1 + kDelta * std::sin(t) * u2;
}

// Shifts the bounds as if the feasible set moved by w (lb + w, lA + A w, ...): the point x*
// + w stays feasible, so every variant is feasible, and equalities stay equalities.
void translate_bounds(Problem& p, const Problem& base, const Eigen::VectorXd& w) {
  const Eigen::VectorXd aw = base.rows() > 0 ? Eigen::VectorXd(p.A * w) : Eigen::VectorXd();
  for (int j = 0; j < p.variables(); ++j) {
    p.lb[j] = base.lb[j] + w[j];
    p.ub[j] = base.ub[j] + w[j];
  }
  for (int i = 0; i < p.rows(); ++i) {
    p.lA[i] = base.lA[i] + aw[i];
    p.uA[i] = base.uA[i] + aw[i];
  }
}

struct SequenceTotals {
  int warm_iterations = 0;
  int cold_iterations = 0;
  int solves = 0;
};

// Solves `p` cold with a fresh solver and compares with the warm solver's result.
void compare_with_cold(const Problem& p, const Solver& warm, qp::QpStatus warm_status, SequenceTotals& totals,
                       std::uint64_t seed, int step) {
  auto cold = std::make_unique<Solver>();
  const qp::QpStatus cold_status = cold->solve(p, qp::QpSettings{});
  ASSERT_EQ(cold_status, qp::QpStatus::kOptimal) << "seed " << seed << " step " << step;
  ASSERT_EQ(warm_status, qp::QpStatus::kOptimal) << "seed " << seed << " step " << step;
  const double scale = std::max(1.0, cold->x().cwiseAbs().maxCoeff());
  EXPECT_LE((warm.x() - cold->x()).cwiseAbs().maxCoeff(), kSameSolution * scale) << "seed " << seed << " step " << step;
  const KktResiduals kkt = kkt_residuals(p, warm.x(), warm.row_multipliers(), warm.bound_multipliers());
  EXPECT_LE(kkt.worst(), 1e-8) << "seed " << seed << " step " << step << ": " << kkt;
  totals.warm_iterations += warm.iterations();
  totals.cold_iterations += cold->iterations();
  ++totals.solves;
}

// Regime "fb": only f and the bounds change; warm solves go through solve_changed_vectors.
TEST(WarmStart, ChangedVectorsGiveTheColdSolutionInFewerIterations) {
  SequenceTotals totals;
  for (std::uint64_t seed = 100; seed < 120; ++seed) {
    std::mt19937_64 rng(seed);
    auto base = std::make_unique<Problem>();
    auto p = std::make_unique<Problem>();
    KnownSolution known;
    ASSERT_TRUE(make_random_qp(rng, sequence_options(), *base, known));
    const int n = base->variables();
    const Eigen::MatrixXd f1 = gaussian(rng, n, 1) * rms(base->f);
    const Eigen::MatrixXd f2 = gaussian(rng, n, 1) * rms(base->f);
    const Eigen::MatrixXd w1 = gaussian(rng, n, 1) * rms(known.x_star);
    const Eigen::MatrixXd w2 = gaussian(rng, n, 1) * rms(known.x_star);
    auto warm = std::make_unique<Solver>();
    for (int lap = 0; lap < 2; ++lap)
      for (int k = 0; k < kSteps; ++k) {
        *p = *base;
        p->f = base->f + curve(k, f1, f2);
        translate_bounds(*p, *base, curve(k, w1, w2));
        const bool first = lap == 0 && k == 0;
        const qp::QpStatus s = first ? warm->solve(*p, qp::QpSettings{}) : warm->solve_changed_vectors(*p, qp::QpSettings{});
        compare_with_cold(*p, *warm, s, totals, seed, k);
      }
  }
  std::printf("fb: %d solves, iterations warm %d, cold %d\n", totals.solves, totals.warm_iterations, totals.cold_iterations);
  EXPECT_EQ(totals.solves, 20 * 2 * kSteps);
  EXPECT_LT(totals.warm_iterations, totals.cold_iterations / 2);
}

// Regime "all": H gets a small positive semidefinite addition and A a perturbation at every
// step (bounds follow so x* stays feasible); warm solves go through solve.
TEST(WarmStart, ChangedMatricesGiveTheColdSolutionInFewerIterations) {
  SequenceTotals totals;
  for (std::uint64_t seed = 200; seed < 220; ++seed) {
    std::mt19937_64 rng(seed);
    auto base = std::make_unique<Problem>();
    auto p = std::make_unique<Problem>();
    KnownSolution known;
    ASSERT_TRUE(make_random_qp(rng, sequence_options(), *base, known));
    const int n = base->variables();
    const int m = base->rows();
    const Eigen::MatrixXd a_dense = base->A;
    const Eigen::MatrixXd a1 = gaussian(rng, m, n) * rms(a_dense);
    const Eigen::MatrixXd a2 = gaussian(rng, m, n) * rms(a_dense);
    const Eigen::MatrixXd g = gaussian(rng, n, 2) * std::sqrt(rms(Eigen::MatrixXd(base->H)));
    const Eigen::MatrixXd f1 = gaussian(rng, n, 1) * rms(base->f);
    const Eigen::MatrixXd f2 = gaussian(rng, n, 1) * rms(base->f);
    auto warm = std::make_unique<Solver>();
    for (int lap = 0; lap < 2; ++lap)
      for (int k = 0; k < kSteps; ++k) {
        *p = *base;
        const double t = 2.0 * 3.14159265358979323846 * k / kSteps;
        p->H = base->H + kDelta * (1.0 - std::cos(t)) * g * g.transpose();  // PSD, closed curve
        const Eigen::MatrixXd da = curve(k, a1, a2);
        p->A = a_dense + da;
        p->f = base->f + curve(k, f1, f2);
        const Eigen::VectorXd shift = da * known.x_star;  // keeps x* feasible for the new A
        for (int i = 0; i < m; ++i) {
          p->lA[i] = base->lA[i] + shift[i];
          p->uA[i] = base->uA[i] + shift[i];
        }
        const qp::QpStatus s = warm->solve(*p, qp::QpSettings{});
        compare_with_cold(*p, *warm, s, totals, seed, k);
      }
  }
  std::printf("all: %d solves, iterations warm %d, cold %d\n", totals.solves, totals.warm_iterations,
              totals.cold_iterations);
  EXPECT_EQ(totals.solves, 20 * 2 * kSteps);
  EXPECT_LT(totals.warm_iterations, totals.cold_iterations);
}

// Rows come and go: each step's problem holds a subset of a pool of rows, in a shuffled
// order, with row_id = the row's index in the pool; two rows leave and two enter per
// step. A warm start must find the surviving working-set rows by their id, whatever their
// position. With deliberately wrong ids (a fresh random id per row and step) the warm
// start only gets a worse hint: the answer must still be the cold one.
void run_row_churn(bool honest_ids, SequenceTotals& totals) {
  for (std::uint64_t seed = 300; seed < 315; ++seed) {
    std::mt19937_64 rng(seed);
    auto pool = std::make_unique<Problem>();
    auto p = std::make_unique<Problem>();
    KnownSolution known;
    RandomQpOptions o = sequence_options();
    o.min_rows = 40;
    o.active_row_fraction = 0.5;
    ASSERT_TRUE(make_random_qp(rng, o, *pool, known));
    const int n = pool->variables();
    const int pool_rows = pool->rows();
    std::vector<int> in(static_cast<std::size_t>(pool_rows));
    std::iota(in.begin(), in.end(), 0);
    std::shuffle(in.begin(), in.end(), rng);
    std::vector<int> out(in.begin() + pool_rows * 2 / 3, in.end());
    in.resize(static_cast<std::size_t>(pool_rows * 2 / 3));
    const Eigen::MatrixXd f1 = gaussian(rng, n, 1) * rms(pool->f);
    const Eigen::MatrixXd f2 = gaussian(rng, n, 1) * rms(pool->f);
    auto warm = std::make_unique<Solver>();
    for (int k = 0; k < kSteps; ++k) {
      for (int swap = 0; swap < 2 && !out.empty(); ++swap) {
        std::uniform_int_distribution<std::size_t> pick_in(0, in.size() - 1);
        std::uniform_int_distribution<std::size_t> pick_out(0, out.size() - 1);
        std::swap(in[pick_in(rng)], out[pick_out(rng)]);
      }
      std::shuffle(in.begin(), in.end(), rng);
      ASSERT_TRUE(p->resize(n, static_cast<int>(in.size())));
      p->H = pool->H;
      p->f = pool->f + curve(k, f1, f2);
      p->lb = pool->lb;
      p->ub = pool->ub;
      for (std::size_t r = 0; r < in.size(); ++r) {
        const int i = static_cast<int>(r);
        p->A.row(i) = pool->A.row(in[r]);
        p->lA[i] = pool->lA[in[r]];
        p->uA[i] = pool->uA[in[r]];
        p->row_id[r] = honest_ids ? static_cast<std::uint32_t>(in[r]) : static_cast<std::uint32_t>(rng() % 1000);
      }
      const qp::QpStatus s = warm->solve(*p, qp::QpSettings{});
      compare_with_cold(*p, *warm, s, totals, seed, k);
    }
  }
}

TEST(WarmStart, RowsDroppedAndAddedByRowIdKeepTheColdSolution) {
  SequenceTotals honest;
  run_row_churn(true, honest);
  std::printf("rows by id: %d solves, iterations warm %d, cold %d\n", honest.solves, honest.warm_iterations,
              honest.cold_iterations);
  EXPECT_EQ(honest.solves, 15 * kSteps);
  EXPECT_LT(honest.warm_iterations, honest.cold_iterations);

  SequenceTotals scrambled;
  run_row_churn(false, scrambled);
  std::printf("rows by wrong ids: %d solves, iterations warm %d, cold %d\n", scrambled.solves,
              scrambled.warm_iterations, scrambled.cold_iterations);
  EXPECT_EQ(scrambled.solves, 15 * kSteps);
  // The identity is what carries the warm start: honest ids must do better than noise.
  EXPECT_LT(honest.warm_iterations, scrambled.warm_iterations);
}

// reset() really forgets: a solve after it takes exactly the cold path of a fresh solver.
TEST(WarmStart, ResetGivesTheColdPath) {
  std::mt19937_64 rng(400);
  auto p = std::make_unique<Problem>();
  KnownSolution known;
  ASSERT_TRUE(make_random_qp(rng, sequence_options(), *p, known));
  auto used = std::make_unique<Solver>();
  auto fresh = std::make_unique<Solver>();
  ASSERT_EQ(used->solve(*p, qp::QpSettings{}), qp::QpStatus::kOptimal);
  ASSERT_EQ(fresh->solve(*p, qp::QpSettings{}), qp::QpStatus::kOptimal);
  ASSERT_GT(fresh->iterations(), 1);
  // Re-solving the same problem warm needs at most one iteration (the working set is right).
  ASSERT_EQ(used->solve_changed_vectors(*p, qp::QpSettings{}), qp::QpStatus::kOptimal);
  EXPECT_LE(used->iterations(), 1);
  ASSERT_EQ(used->solve(*p, qp::QpSettings{}), qp::QpStatus::kOptimal);
  EXPECT_LE(used->iterations(), 1);
  used->reset();
  ASSERT_EQ(used->solve(*p, qp::QpSettings{}), qp::QpStatus::kOptimal);
  EXPECT_EQ(used->iterations(), fresh->iterations());
  EXPECT_EQ((used->x() - fresh->x()).cwiseAbs().maxCoeff(), 0.0);
}

}  // namespace
}  // namespace concerto::test
