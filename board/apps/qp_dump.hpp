// --dump-qp: one cycle's prioritized QP written level by level in the solver's dense text
// format (io/qp_file.hpp), each soft row turned into a slack variable so that any QP solver
// (concerto-qp among them) can solve the file as it stands. Not RT.
#pragma once

#include <cstdint>
#include <filesystem>
#include <limits>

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

// Writes qp_cycle<N>_level<L>.txt into `dir` for every level of the controller's last QP;
// prints what it wrote. False when a file could not be written.
bool dump_cycle_qp(const cell::Controller& controller, const std::filesystem::path& dir, long cycle);

}  // namespace concerto::board
