// The values one QP solve hands back: its status, the solution and its multipliers, the
// objective and the counts of the work it took (iterations, working-set changes, factorizations).
#pragma once

#include "concerto/qp/qp_problem.hpp"
#include "concerto/qp/qp_status.hpp"

namespace concerto::qp {

// Filled by every solve of DualActiveSetSolver; its accessors read it.
template <int kMaxVariables, int kMaxRows>
struct QpResult {
  using VariableVector = typename QpProblem<kMaxVariables, kMaxRows>::VariableVector;
  using RowVector = typename QpProblem<kMaxVariables, kMaxRows>::RowVector;

  QpStatus status = QpStatus::kInvalidInput;
  // n entries (the problem's f.size()) after every solve: the solution after kOptimal, the
  // last iterate after kInfeasible, kIterationLimit or kInaccurate (not a command), zero
  // when the solve stopped before iterating (invalid input or settings, a failed
  // factorization).
  VariableVector x;
  // 0.5 x'Hx + f'x of the problem as given (without any proximal term).
  double objective = 0.0;
  // Multipliers with H x + f + A' y + z = 0: z_j > 0 where x_j is held at its upper bound,
  // < 0 at its lower bound, 0 where it is free; y likewise for the rows.
  VariableVector bound_multipliers;
  RowVector row_multipliers;
  // Passes of the dual iteration in the solve, summed over proximal iterations
  // (DualActiveSetSolver::iterations()).
  int iterations = 0;
  // Rows that entered or left the working set in the solve (a dependent row's entry counts).
  int working_set_changes = 0;
  // Cholesky factorizations of H (+ eps I) in the solve: 0 when solve_changed_vectors() kept them.
  int factorizations = 0;
  // Outer iterations of the proximal method (0 for a positive definite H).
  int proximal_iterations = 0;
};

}  // namespace concerto::qp
