// --dump-qp's writers on the cell's own cycles: the capture of listed cycles (no allocation in
// the loop), and eTaSL's slack formulation of a cycle (to_etasl_qp): its sizes, its H diagonal,
// one -1 per slack column, and its optimum's x the same QP's with native soft rows.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory>
#include <vector>

#include "apps/assembly_simulation.hpp"
#include "apps/qp_dump.hpp"
#include "concerto/qp/dual_active_set_solver.hpp"
#include "support/allocation_counter.hpp"

namespace concerto::test {
namespace {

using board::CycleQpDump;
using Problem = CycleQpDump::Problem;
constexpr int kVariables = Problem::HardRows::kVariableCapacity;
constexpr int kHardRows = Problem::HardRows::kRowCapacity;
constexpr int kTaskRows = static_cast<int>(std::tuple_size_v<decltype(Problem{}.level)>);

// The eTaSL QP in the solver's storage: x and one slack per task row at the most.
using EtaslProblem = qp::QpProblem<kVariables + kTaskRows, kHardRows + kTaskRows>;
using EtaslSolver = qp::DualActiveSetSolver<kVariables + kTaskRows, kHardRows + kTaskRows>;
// The same QP with each slack a native soft row (weight 2 w_i: 0.5 * 2 w_i dist^2).
using SoftProblem = qp::QpProblem<kVariables, kHardRows + kTaskRows>;
using SoftSolver = qp::DualActiveSetSolver<kVariables, kHardRows + kTaskRows, kTaskRows>;

// Cycles over the whole run (approach, pre-pick, synchronization, guarded approach,
// insertion: the run lasts about 54,000 cycles).
const std::vector<std::uint64_t> kCycles{200, 4500, 9000, 15000, 22000, 30000, 38000, 46000, 52000};

// The run once, its listed cycles captured; the allocations of the loop counted.
struct CapturedRun {
  std::unique_ptr<CycleQpDump> dump;
  std::uint64_t loop_allocations = 0;
};

const CapturedRun& captured_run() {
  static const CapturedRun run = [] {
    CapturedRun r;
    r.dump = std::make_unique<CycleQpDump>(kCycles);
    board::AssemblySimulation sim(board::AssemblyOptions{});
    CountingScope scope;
    while (sim.step()) r.dump->after_cycle(sim.controller(), sim.cycle() - 1);
    r.loop_allocations = scope.allocations();
    return r;
  }();
  return run;
}

TEST(CycleQpDump, CapturesEveryListedCycleWithoutAllocating) {
  const CapturedRun& run = captured_run();
  EXPECT_EQ(run.loop_allocations, 0u) << "the capture copies into storage allocated before the run";
  ASSERT_EQ(run.dump->size(), kCycles.size());
  for (std::size_t k = 0; k < run.dump->size(); ++k) {
    SCOPED_TRACE(kCycles[k]);
    EXPECT_EQ(run.dump->capture(k).cycle, kCycles[k]);
    EXPECT_EQ(run.dump->capture(k).outcome, CycleQpDump::Outcome::kCaptured);
    EXPECT_EQ(run.dump->capture(k).levels, 2);
    EXPECT_EQ(run.dump->problem(k).level_count(), 2);
  }
}

TEST(CycleList, ParsesCyclesAndRangesIntoDistinctIncreasingCycles) {
  std::vector<std::uint64_t> cycles;
  EXPECT_EQ(board::parse_cycle_list("300,7,5-8,7", cycles), board::CycleListStatus::kOk);
  EXPECT_EQ(cycles, (std::vector<std::uint64_t>{5, 6, 7, 8, 300}));
  EXPECT_EQ(board::parse_cycle_list("0-127", cycles), board::CycleListStatus::kOk);
  EXPECT_EQ(cycles.size(), 128u);
  EXPECT_EQ(board::parse_cycle_list("0-128", cycles), board::CycleListStatus::kTooMany);
  EXPECT_EQ(board::parse_cycle_list("0-18446744073709551615", cycles), board::CycleListStatus::kTooMany);
  EXPECT_EQ(board::parse_cycle_list("1000,0-127", cycles), board::CycleListStatus::kTooMany);
  EXPECT_EQ(board::parse_cycle_list("1,,2", cycles), board::CycleListStatus::kEmpty);
  EXPECT_EQ(board::parse_cycle_list("", cycles), board::CycleListStatus::kEmpty);
  EXPECT_EQ(board::parse_cycle_list("9-3", cycles), board::CycleListStatus::kReversedRange);
  EXPECT_EQ(board::parse_cycle_list("1-2-3", cycles), board::CycleListStatus::kBadNumber);
  EXPECT_EQ(board::parse_cycle_list("+4", cycles), board::CycleListStatus::kBadNumber);
  EXPECT_EQ(board::parse_cycle_list("4 ", cycles), board::CycleListStatus::kBadNumber);
}

// The native form of to_etasl_qp: hard rows and level-1 rows hard, every row of level >= 2
// soft with weight 2 w_i, H = 1e-4 I, no linear term.
void make_soft_problem(const Problem& p, SoftProblem& q) {
  const int n = p.variables();
  const int m = p.hard.rows();
  const int t = p.task_rows();
  ASSERT_TRUE(q.resize(n, m + t));
  q.H.diagonal().setConstant(board::kEtaslRegularization);
  q.lb = p.hard.lb;
  q.ub = p.hard.ub;
  if (m > 0) {
    q.A.topRows(m) = p.hard.A;
    q.lA.head(m) = p.hard.lA;
    q.uA.head(m) = p.hard.uA;
  }
  for (int i = 0; i < t; ++i) {
    q.A.row(m + i) = p.J.row(i);
    q.lA[m + i] = p.lo[i];
    q.uA[m + i] = p.hi[i];
    if (p.level[static_cast<std::size_t>(i)] >= 2) q.soft_weight[m + i] = 2.0 * p.weight[i];
  }
}

TEST(EtaslQp, SizesDiagonalSlackColumnsAndTheNativeSoftOptimum) {
  const CapturedRun& run = captured_run();
  for (std::size_t k = 0; k < run.dump->size(); ++k) {
    SCOPED_TRACE(kCycles[k]);
    if (run.dump->capture(k).outcome != CycleQpDump::Outcome::kCaptured) continue;
    const Problem& p = run.dump->problem(k);
    const int n = p.variables();
    const int m = p.hard.rows();
    const int t = p.task_rows();
    int slacks = 0;
    for (int i = 0; i < t; ++i) slacks += p.level[static_cast<std::size_t>(i)] >= 2 ? 1 : 0;
    ASSERT_GT(slacks, 0);
    const io::QpData e = board::to_etasl_qp(p);
    ASSERT_TRUE(e.consistent());
    EXPECT_EQ(e.variables(), n + slacks);
    EXPECT_EQ(e.rows(), m + t);
    // H: diagonal, 1e-4 on x, 2 w_i on slack i (in task-row order); no linear term.
    EXPECT_EQ((e.P - Eigen::MatrixXd(e.P.diagonal().asDiagonal())).cwiseAbs().maxCoeff(), 0.0);
    EXPECT_TRUE((e.P.diagonal().head(n).array() == board::kEtaslRegularization).all());
    EXPECT_EQ(e.q.cwiseAbs().maxCoeff(), 0.0);
    int slack = n;
    for (int i = 0; i < t; ++i) {
      const int row = m + i;
      EXPECT_EQ(e.A.row(row).head(n), p.J.row(i));
      EXPECT_EQ(e.l[row], p.lo[i]);
      EXPECT_EQ(e.u[row], p.hi[i]);
      if (p.level[static_cast<std::size_t>(i)] < 2) {
        EXPECT_EQ(e.A.row(row).tail(slacks).cwiseAbs().maxCoeff(), 0.0) << "level-1 row " << i << " is hard";
        continue;
      }
      EXPECT_EQ(e.P(slack, slack), 2.0 * p.weight[i]);
      // Slack column: one -1, in its own row.
      EXPECT_EQ(e.A(row, slack), -1.0);
      EXPECT_EQ(e.A.col(slack).cwiseAbs().sum(), 1.0);
      EXPECT_EQ(e.lb[slack], -qp::kInfinity);
      EXPECT_EQ(e.ub[slack], qp::kInfinity);
      ++slack;
    }
    EXPECT_EQ(slack, n + slacks);
    // The hard rows first, as they are.
    if (m > 0) {
      EXPECT_EQ(e.A.topLeftCorner(m, n), Eigen::MatrixXd(p.hard.A));
    }
    EXPECT_EQ(e.lb.head(n), Eigen::VectorXd(p.hard.lb));

    // Both optima by the same solver: the explicit slacks' x equals the soft rows' x.
    auto etasl = std::make_unique<EtaslProblem>();
    ASSERT_TRUE(io::copy_to_problem(e, *etasl));
    auto soft = std::make_unique<SoftProblem>();
    make_soft_problem(p, *soft);
    auto etasl_solver = std::make_unique<EtaslSolver>();
    auto soft_solver = std::make_unique<SoftSolver>();
    const qp::QpSettings settings;
    ASSERT_EQ(etasl_solver->solve(*etasl, settings), qp::QpStatus::kOptimal);
    ASSERT_EQ(soft_solver->solve(*soft, settings), qp::QpStatus::kOptimal);
    const Eigen::VectorXd x_etasl = etasl_solver->x().head(n);
    const Eigen::VectorXd x_soft = soft_solver->x();
    EXPECT_LE((x_etasl - x_soft).cwiseAbs().maxCoeff(), 1e-9);
    EXPECT_NEAR(etasl_solver->objective(), soft_solver->objective(), 1e-9 * std::max(1.0, std::abs(soft_solver->objective())));
  }
}

}  // namespace
}  // namespace concerto::test
