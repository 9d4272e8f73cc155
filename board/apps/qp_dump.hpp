// --dump-qp: the prioritized QPs of chosen cycles written level by level in the solver's dense
// text format (io/qp_file.hpp), each soft row turned into a slack variable so that any QP solver
// (concerto-qp among them) can solve the file as it stands; beside them each cycle's whole
// stack (io/hierarchical_qp_file.hpp) and the same cycle in eTaSL's slack formulation. The
// levels are captured in the cycle (copied into storage allocated beforehand: the control
// thread may do it) and written after the run (not RT).
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "cell/dual_arm_cell.hpp"
#include "concerto/io/hierarchical_qp_file.hpp"
#include "concerto/io/qp_file.hpp"

namespace concerto::board {

// A level's QP with soft rows (rho_i > 0: penalty 0.5 rho_i dist(a_i'x, [l_i, u_i])^2) as a
// plain QP: one slack s_i per soft row, l_i <= a_i'x - s_i <= u_i, objective + 0.5 rho_i s_i^2.
// The two have the same x at their optimum. not RT.
template <class LevelQp>
io::QpData to_plain_qp(const LevelQp& level) {
  const int n = level.variables();
  const int m = level.rows();
  int soft = 0;
  for (int i = 0; i < m; ++i) soft += level.soft_weight[i] > 0.0 ? 1 : 0;
  io::QpData d;
  const int nn = n + soft;
  d.P = Eigen::MatrixXd::Zero(nn, nn);
  d.P.topLeftCorner(n, n) = level.H;
  d.q = Eigen::VectorXd::Zero(nn);
  d.q.head(n) = level.f;
  d.A = Eigen::MatrixXd::Zero(m, nn);
  d.A.leftCols(n) = level.A.topRows(m);
  d.l = level.lA.head(m);
  d.u = level.uA.head(m);
  d.lb = Eigen::VectorXd::Constant(nn, -std::numeric_limits<double>::infinity());
  d.ub = Eigen::VectorXd::Constant(nn, std::numeric_limits<double>::infinity());
  d.lb.head(n) = level.lb;
  d.ub.head(n) = level.ub;
  int k = n;
  for (int i = 0; i < m; ++i) {
    if (!(level.soft_weight[i] > 0.0)) continue;
    d.P(k, k) = level.soft_weight[i];
    d.A(i, k) = -1.0;
    ++k;
  }
  return d;
}

// eTaSL's formulation of one cycle (its QP as eTaSL's solver gets it, for comparing solvers
// on the same control problem), written from the HierarchicalProblem itself. Variables:
// [x (n); one slack s_i per task row of level >= 2]. Objective 0.5 v'Hv with
// H = diag(kEtaslRegularization on x, 2 w_i on s_i) (0.5 * 2 w_i s_i^2 = w_i s_i^2, the
// level objective's w_i dist^2) and no linear term. Rows, in this order: the hard rows as
// they are; every task row in task-row order (so consecutive cycles of one state have the
// same structure): a level-1 row (the cell's capsule distances and recovery rows) hard,
// lo_i <= J_i x <= hi_i (an equality when lo_i == hi_i); a row of level >= 2 with its
// slack, lo_i <= J_i x - s_i <= hi_i (an equality task J_i x - s_i = r_i). The variable
// bounds lb <= x <= ub stay bounds (the cell's joint position, velocity and acceleration
// limits are bounds, not rows), the slacks are free. Strict priorities become weights: the
// optimum is eTaSL's, not the hierarchy's. not RT.
inline constexpr double kEtaslRegularization = 1e-4;

template <class Problem>
io::QpData to_etasl_qp(const Problem& problem) {
  const int n = problem.variables();
  const int m = problem.hard.rows();
  const int t = problem.task_rows();
  int slacks = 0;
  for (int i = 0; i < t; ++i) slacks += problem.level[static_cast<std::size_t>(i)] >= 2 ? 1 : 0;
  const int nn = n + slacks;
  io::QpData d;
  d.P = Eigen::MatrixXd::Zero(nn, nn);
  d.P.diagonal().head(n).setConstant(kEtaslRegularization);
  d.q = Eigen::VectorXd::Zero(nn);
  d.A = Eigen::MatrixXd::Zero(m + t, nn);
  d.l.resize(m + t);
  d.u.resize(m + t);
  if (m > 0) {
    d.A.topLeftCorner(m, n) = problem.hard.A;
    d.l.head(m) = problem.hard.lA;
    d.u.head(m) = problem.hard.uA;
  }
  d.lb = Eigen::VectorXd::Constant(nn, -std::numeric_limits<double>::infinity());
  d.ub = Eigen::VectorXd::Constant(nn, std::numeric_limits<double>::infinity());
  d.lb.head(n) = problem.hard.lb;
  d.ub.head(n) = problem.hard.ub;
  int slack = n;
  for (int i = 0; i < t; ++i) {
    const int row = m + i;
    d.A.row(row).head(n) = problem.J.row(i);
    d.l[row] = problem.lo[i];
    d.u[row] = problem.hi[i];
    if (problem.level[static_cast<std::size_t>(i)] < 2) continue;
    d.P(slack, slack) = 2.0 * problem.weight[i];
    d.A(row, slack) = -1.0;
    ++slack;
  }
  return d;
}

// How many priority levels a HierarchicalSolver holds (its last template argument).
template <class Solver>
struct SolverLevels;
template <int kVariables, int kHardRows, int kTaskRows, int kLevels>
struct SolverLevels<qp::HierarchicalSolver<kVariables, kHardRows, kTaskRows, kLevels>> {
  static constexpr int value = kLevels;
};

// The most cycles one run dumps: the storage of each (its levels and its problem, about
// 40 KB) is allocated before the run.
inline constexpr std::size_t kMaxDumpCycles = 128;

enum class CycleListStatus : std::uint8_t {
  kOk,
  kEmpty,          // no cycle, or an empty item ("1,,2", a trailing comma)
  kBadNumber,      // an item is not a cycle number >= 0 or a range A-B of them
  kReversedRange,  // a range A-B with A > B
  kTooMany,        // more than kMaxDumpCycles distinct cycles
};

[[nodiscard]] const char* to_string(CycleListStatus status) noexcept;

// --dump-qp's LIST: comma-separated cycles N and ranges A-B (both ends included), e.g.
// "199,200,4000-4019", into the distinct cycles in increasing order. not RT.
[[nodiscard]] CycleListStatus parse_cycle_list(std::string_view text, std::vector<std::uint64_t>& cycles);

// The QP levels and the problem of chosen cycles of the cell's controller, asked for before the run.
class CycleQpDump {
 public:
  using Solver = cell::Controller::Solver;
  using Problem = cell::Controller::Problem;
  using LevelQp = Solver::LevelQp;
  static constexpr int kMaxLevels = SolverLevels<Solver>::value;

  enum class Outcome : std::uint8_t {
    kPending,   // the cycle asked for has not run (yet)
    kCaptured,  // it ran and solved its QP: Capture::levels levels held, and its problem
    kNoQp,      // it ran but solved no QP (Capture::cycle_status says why: not started, or a safe stop)
  };

  // One cycle asked for, and what came of it.
  struct Capture {
    std::uint64_t cycle = 0;
    Outcome outcome = Outcome::kPending;
    control::CycleStatus cycle_status = control::CycleStatus::kNotStarted;
    int levels = 0;
  };

  // `cycles` distinct, increasing, at most kMaxDumpCycles (parse_cycle_list's); more are
  // ignored. not RT: the storage of every cycle's levels and problem.
  explicit CycleQpDump(const std::vector<std::uint64_t>& cycles);

  // After each cycle of the controller, `cycle` the index of the one that just ran (from
  // 0): that cycle's levels and problem copied when it is one asked for. No allocation, no I/O.
  void after_cycle(const cell::Controller& controller, std::uint64_t cycle) noexcept;

  [[nodiscard]] std::size_t size() const noexcept { return captures_.size(); }
  [[nodiscard]] const Capture& capture(std::size_t k) const noexcept { return captures_[k]; }
  // Level l (1-based) of capture k, for l <= capture(k).levels.
  [[nodiscard]] const LevelQp& level(std::size_t k, int l) const noexcept {
    return slots_[k]->levels[static_cast<std::size_t>(l - 1)];
  }
  // The HierarchicalProblem capture k solved (valid once captured).
  [[nodiscard]] const Problem& problem(std::size_t k) const noexcept { return slots_[k]->problem; }

  // Writes, for capture k when captured, into `dir`: qp_cycle<N>_level<L>.txt per level,
  // qp_cycle<N>_stack.txt and qp_cycle<N>_etasl.txt (each beside its name, renamed once
  // whole), and prints each file written. Returns one message per file not written. not RT.
  [[nodiscard]] std::vector<std::string> write(std::size_t k, const std::filesystem::path& dir) const;

 private:
  struct Slot {
    std::array<LevelQp, kMaxLevels> levels;
    Problem problem;
  };

  std::vector<Capture> captures_;            // increasing cycles
  std::vector<std::unique_ptr<Slot>> slots_;  // one per capture
};

}  // namespace concerto::board
