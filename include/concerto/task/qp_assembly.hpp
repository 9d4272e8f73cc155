// Assembling the QP of one cycle from evaluated constraints: the row capacity computed at
// compile time, the robots' joint velocity bounds as hard bounds, recovery rows for joints
// outside their range, then every constraint's rows.
#pragma once

#include <cstddef>

#include "concerto/expr/result.hpp"
#include "concerto/expr/variable_space.hpp"
#include "concerto/task/joint_limits.hpp"

namespace concerto::task {

// Task rows the constraints C... can write in one cycle.
template <class... C>
inline constexpr int kRowsOf = (0 + ... + C::kRows);

// The level of the recovery rows: the most important soft level, above every skill's.
inline constexpr int kRecoveryLevel = 1;

// Hard bounds lb <= qdot <= ub of robot G's columns, from this cycle's joint velocity bounds.
template <class G, class Layout, class Problem>
void set_joint_bounds(const Layout& layout, const JointVelocityBounds<G::size>& bounds, Problem& problem) noexcept {
  const int column = layout.template offset<G>();
  if (column < 0) return;
  problem.hard.lb.template segment<G::size>(column) = bounds.lower;
  problem.hard.ub.template segment<G::size>(column) = bounds.upper;
}

// One row qdot_j = recovery velocity per joint of G outside its range, on kRecoveryLevel
// with `weight`; false when the writer has no room.
template <class G, class Writer>
[[nodiscard]] bool write_recovery_rows(Writer& writer, const JointVelocityBounds<G::size>& bounds,
                                       double weight) noexcept {
  for (int j = 0; j < G::size; ++j) {
    if (!bounds.outside(j)) continue;
    const int row = writer.template claim<1>(kRecoveryLevel, weight);
    if (row < 0) return false;
    expr::Result<expr::Scalar, expr::Columns<typename G::BlockType>> unit{0.0, {}};
    unit.jacobian.setZero();
    unit.jacobian(0, j) = 1.0;
    writer.add_jacobian(row, unit, 1.0);
    writer.set_bounds(row, bounds.recovery_velocity[j], bounds.recovery_velocity[j]);
  }
  return true;
}

// Writes every constraint's rows with one weight factor; false as soon as one has no room.
template <class Context, class Writer, class... C>
[[nodiscard]] bool write_constraints(const Context& ctx, Writer& writer, double weight_factor,
                                     C&... constraints) noexcept {
  return (constraints.write(ctx, writer, weight_factor) && ...);
}

}  // namespace concerto::task
