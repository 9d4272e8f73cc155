// A constraint at velocity level: an expression's rate set to a desired velocity that may
// read inputs (admittance to a measured wrench, force control along an axis).
#pragma once

#include <type_traits>

#include "concerto/expr/expression.hpp"
#include "concerto/task/constraint_weight.hpp"
#include "concerto/task/kind_difference.hpp"

namespace concerto::task {

// Rows (kRows of the expression's kind): J x = v_d - de/dt|partial, where v_d is the value
// of the Desired expression times `gain` entry by entry (1 by default), the desired a
// scalar for one row or a vector of kRows entries, in the
// kind's derivative coordinates (a frame's twist [v; w], base coordinates). Only the
// desired expression's value is used: a desired velocity is a set point, not a task on
// what it reads. Examples: admittance J_flange x = A W_meas; force control along n,
// n' J_v x = k_f (F_d - n' F_meas).
template <class E, class Desired>
struct VelocityConstraint {
  using Kind = expr::KindOf<E>;
  using Operands = expr::Operands<E, Desired>;
  static constexpr int kRows = Kind::kRows;
  static_assert((kRows == 1 && expr::is_scalar_kind<expr::KindOf<Desired>>) ||
                    std::is_same_v<expr::KindOf<Desired>, expr::Vector<kRows>>,
                "concerto: a desired velocity has one entry per derivative row of its expression");

  E expression;
  Desired desired;
  KindRows<Kind> gain = KindRows<Kind>::Ones();  // v_d = gain .* desired (a diagonal admittance)
  ConstraintWeight weight{};
  int level = 1;
  KindRows<Kind> target_rate = KindRows<Kind>::Zero();  // v_d at the last write

  template <class Context, class Writer>
  [[nodiscard]] bool write(const Context& ctx, Writer& writer, double weight_factor) noexcept {
    const auto r = expression.eval(ctx);
    const auto d = desired.eval(ctx);
    if constexpr (kRows == 1 && expr::is_scalar_kind<expr::KindOf<Desired>>) {
      target_rate(0) = d.value;
    } else {
      target_rate = d.value;
    }
    target_rate = target_rate.cwiseProduct(gain);
    const KindRows<Kind> rhs = target_rate - r.time_derivative();
    const int first = writer.template claim<kRows>(level, weight.value() * weight_factor);
    if (first < 0) return false;
    writer.add_jacobian(first, r, 1.0);
    for (int i = 0; i < kRows; ++i) writer.set_bounds(first + i, rhs[i], rhs[i]);
    return true;
  }
};

template <expr::Expression E, expr::Expression Desired>
[[nodiscard]] auto velocity_constraint(const E& e, const Desired& desired) noexcept {
  return VelocityConstraint<E, Desired>{e, desired};
}

}  // namespace concerto::task
