// An inequality constraint at position level: a scalar or vector expression kept within
// lower and upper bounds (either may be infinite) through a proportional controller.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>

#include "concerto/expr/expression.hpp"
#include "concerto/task/constraint_weight.hpp"
#include "concerto/task/kind_difference.hpp"
#include "concerto/task/rate_limit.hpp"

namespace concerto::task {

// Row i, for lo_i <= e_i <= hi_i:
//   K (lo_i - e_i) - de_i/dt|partial <= J_i x <= K (hi_i - e_i) - de_i/dt|partial
// (an infinite bound stays infinite). Approaching a bound, the allowed velocity toward it
// falls to zero as the distance does; a violated bound asks for a return at K times the
// violation, at most saturation.linear (the unit of e per s).
template <class E>
struct PositionBounds {
  using Kind = expr::KindOf<E>;
  using Operands = expr::Operands<E>;
  static_assert(expr::is_scalar_kind<Kind> || expr::is_vector_kind<Kind>,
                "concerto: position bounds take a scalar or vector expression");
  static constexpr int kRows = Kind::kRows;
  static constexpr double kInfinity = std::numeric_limits<double>::infinity();

  E expression;
  typename Kind::Value lower;
  typename Kind::Value upper;
  double gain = 1.0;  // K, 1/s
  RateLimit saturation{};
  ConstraintWeight weight{};
  int level = 1;
  KindRows<Kind> violation = KindRows<Kind>::Zero();  // distance outside [lower, upper] at the last write, >= 0

  template <class Context, class Writer>
  [[nodiscard]] bool write(const Context& ctx, Writer& writer, double weight_factor) noexcept {
    const auto r = expression.eval(ctx);
    const KindRows<Kind> partial = r.time_derivative();
    const int first = writer.template claim<kRows>(level, weight.value() * weight_factor);
    if (first < 0) return false;
    writer.add_jacobian(first, r, 1.0);
    for (int i = 0; i < kRows; ++i) {
      const double e = kind_entry<Kind>(r.value, i);
      const double lo = kind_entry<Kind>(lower, i);
      const double hi = kind_entry<Kind>(upper, i);
      violation[i] = std::max({0.0, lo - e, e - hi});
      const double row_lo = lo == -kInfinity ? -kInfinity : std::min(gain * (lo - e), saturation.linear) - partial[i];
      const double row_hi = hi == kInfinity ? kInfinity : std::max(gain * (hi - e), -saturation.linear) - partial[i];
      writer.set_bounds(first + i, row_lo, row_hi);
    }
    return true;
  }
  [[nodiscard]] double residual() const noexcept { return violation.norm(); }
};

template <expr::Expression E>
[[nodiscard]] auto position_bounds(const E& e, const typename expr::KindOf<E>::Value& lower,
                                   const typename expr::KindOf<E>::Value& upper, double gain) noexcept {
  PositionBounds<E> c{e, lower, upper};
  c.gain = gain;
  return c;
}

}  // namespace concerto::task
