// --dump-qp: one cycle's prioritized QP written level by level in the solver's dense text
// format (io/qp_file.hpp), each soft row turned into a slack variable so that any QP solver
// (concerto-qp among them) can solve the file as it stands. The levels are captured in the
// cycle (copied into storage allocated beforehand: the control thread may do it) and
// written after the run (not RT).
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "cell/dual_arm_cell.hpp"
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

// How many priority levels a HierarchicalSolver holds (its last template argument).
template <class Solver>
struct SolverLevels;
template <int kVariables, int kHardRows, int kTaskRows, int kLevels>
struct SolverLevels<qp::HierarchicalSolver<kVariables, kHardRows, kTaskRows, kLevels>> {
  static constexpr int value = kLevels;
};

// The QP levels of one cycle of the cell's controller, asked for before the run.
class CycleQpDump {
 public:
  using Solver = cell::Controller::Solver;
  using LevelQp = Solver::LevelQp;
  static constexpr int kMaxLevels = SolverLevels<Solver>::value;

  enum class Outcome : std::uint8_t {
    kPending,   // the cycle asked for has not run (yet)
    kCaptured,  // it ran and solved its QP: levels() levels held
    kNoQp,      // it ran but solved no QP (cycle_status() says why: not started, or a safe stop)
  };

  explicit CycleQpDump(std::uint64_t cycle);  // not RT: the storage of every level

  // After each cycle of the controller, `cycle` the index of the one that just ran (from
  // 0): that cycle's levels copied when it is the one asked for. No allocation, no I/O.
  void after_cycle(const cell::Controller& controller, std::uint64_t cycle) noexcept;

  [[nodiscard]] std::uint64_t cycle() const noexcept { return cycle_; }
  [[nodiscard]] Outcome outcome() const noexcept { return outcome_; }
  [[nodiscard]] control::CycleStatus cycle_status() const noexcept { return cycle_status_; }
  [[nodiscard]] int levels() const noexcept { return levels_; }
  [[nodiscard]] const LevelQp& level(int l) const noexcept { return (*storage_)[static_cast<std::size_t>(l - 1)]; }

  // Writes qp_cycle<N>_level<L>.txt into `dir` for every level captured (each written
  // beside its name and renamed once whole) and prints each file written. Returns one
  // message per file that could not be written. not RT.
  [[nodiscard]] std::vector<std::string> write(const std::filesystem::path& dir) const;

 private:
  std::uint64_t cycle_;
  Outcome outcome_ = Outcome::kPending;
  control::CycleStatus cycle_status_ = control::CycleStatus::kNotStarted;
  int levels_ = 0;
  std::unique_ptr<std::array<LevelQp, kMaxLevels>> storage_;
};

}  // namespace concerto::board
