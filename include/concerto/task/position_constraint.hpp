// A constraint at position level: an expression driven to a target expression through a
// proportional controller, de/dt = de_d/dt + K (e_d - e), optionally saturated, in one row
// per derivative row of the kind; also in the model/measurement form.
#pragma once

#include <type_traits>

#include "concerto/expr/expression.hpp"
#include "concerto/task/constraint_weight.hpp"
#include "concerto/task/kind_difference.hpp"
#include "concerto/task/rate_limit.hpp"

namespace concerto::task {

// The Measured parameter of a PositionConstraint whose error comes from its model.
struct FromModel {
  using Operands = expr::Operands<>;
};

template <class Kind, class Measured>
[[nodiscard]] constexpr bool measured_has_kind() noexcept {
  if constexpr (std::is_same_v<Measured, FromModel>) {
    return true;
  } else {
    return std::is_same_v<Kind, expr::KindOf<Measured>>;
  }
}

// Rows (kRows of the kind; a rotation 3, a frame 6), each an equality on x = [qdot; chidot]:
//   (J_model - J_target) x = sat(K (e_d - e)) + de_d/dt|partial - de/dt|partial
// with e_d - e = kind_difference(target, e) (a rotation vector for rotations, base
// coordinates), e the model's value or, in the model/measurement form, the measured
// expression's (eTaSL's split: Jacobian from a model, error from a measurement). A target
// that depends on feature variables (a path pose at chi) contributes its Jacobian with a
// minus sign: the row then moves the robot and the feature variable together; its partial
// time derivative is the feed-forward. Gain K in 1/s.
template <class Model, class Target, class Measured = FromModel>
struct PositionConstraint {
  using Kind = expr::KindOf<Model>;
  using Operands = expr::Operands<Model, Target, Measured>;
  static_assert(std::is_same_v<Kind, expr::KindOf<Target>>,
                "concerto: a position constraint's target has the kind of its expression");
  static constexpr bool kSplit = !std::is_same_v<Measured, FromModel>;
  static_assert(measured_has_kind<Kind, Measured>(),
                "concerto: a measured expression has the kind of its model");
  static constexpr int kRows = Kind::kRows;

  Model model;
  Target target;
  Measured measured{};
  double gain = 1.0;  // K, 1/s
  RateLimit saturation{};
  ConstraintWeight weight{};
  int level = 1;
  KindRows<Kind> error = KindRows<Kind>::Zero();  // e_d - e at the last write

  // Evaluates and writes the rows through a TaskRowWriter, the weight times weight_factor
  // (a skill's w_t or w_p); false when the writer has no room.
  template <class Context, class Writer>
  [[nodiscard]] bool write(const Context& ctx, Writer& writer, double weight_factor) noexcept {
    const auto rm = model.eval(ctx);
    const auto rt = target.eval(ctx);
    if constexpr (kSplit) {
      error = kind_difference<Kind>(rt.value, measured.eval(ctx).value);
    } else {
      error = kind_difference<Kind>(rt.value, rm.value);
    }
    const KindRows<Kind> rhs = saturate<Kind>(gain * error, saturation) + rt.time_derivative() - rm.time_derivative();
    const int first = writer.template claim<kRows>(level, weight.value() * weight_factor);
    if (first < 0) return false;
    writer.add_jacobian(first, rm, 1.0);
    if constexpr (expr::ColsOf<Target>::kVariableSize > 0) writer.add_jacobian(first, rt, -1.0);
    for (int i = 0; i < kRows; ++i) writer.set_bounds(first + i, rhs[i], rhs[i]);
    return true;
  }
  [[nodiscard]] double residual() const noexcept { return error.norm(); }
};

template <expr::Expression Model, expr::Expression Target>
[[nodiscard]] auto position_constraint(const Model& model, const Target& target, double gain) noexcept {
  PositionConstraint<Model, Target> c{model, target};
  c.gain = gain;
  return c;
}
template <expr::Expression Model, expr::Expression Measured, expr::Expression Target>
[[nodiscard]] auto measured_position_constraint(const Model& model, const Measured& measured, const Target& target,
                                                double gain) noexcept {
  PositionConstraint<Model, Target, Measured> c{model, target, measured};
  c.gain = gain;
  return c;
}

}  // namespace concerto::task
