// The weight-scaling composition: a reactive Type III skill takes over from a Type I or II
// skill as an activation expression rises (e.g. the measured force of a push), through
// weights w = tanh(alpha max(0, zeta - zeta_0)).
#pragma once

#include <algorithm>
#include <cmath>

#include "concerto/expr/expression.hpp"
#include "concerto/skill/skill_pair.hpp"

namespace concerto::skill {

// With w = tanh(alpha max(0, zeta - zeta_0)) (zeta_0 a deadband that keeps sensor noise from
// activating it): w_t' = (1 - s_t w) w_t of the first skill, w_p' = (1 - s_p w) w_p of the
// first skill, and w w_t of the second (DESIGN.md section 1: the paper's matrix read with
// its intended semantics; s_t, s_p select which of the first skill's weights fade). The
// activation is a scalar expression, evaluated once per cycle in write_task_rows. first is
// the primary (Type I or II), second the reactive skill (Type III); the composite has the
// primary's type and progress.
template <class Primary, class Reactive, class Activation>
struct WeightScaling : SkillPair<Primary, Reactive> {
  static_assert(has_progress<Primary>, "concerto: weight_scaling needs a first skill of Type I or II");
  static_assert(Reactive::kType == SkillType::kIII, "concerto: weight_scaling scales a Type III skill");
  static_assert(expr::is_scalar_kind<expr::KindOf<Activation>>, "concerto: a weight scaling's activation is a scalar");
  static constexpr SkillType kType = Primary::kType;
  using Operands = expr::Operands<Primary, Reactive, Activation>;  // the activation reads a sensor, typically
  static constexpr int kRows = Primary::kRows + Reactive::kRows;

  Activation activation;
  double alpha = 1.0;   // 1 / (unit of zeta)
  double zeta_0 = 0.0;  // deadband, unit of zeta
  bool scale_task = true;      // s_t
  bool scale_progress = true;  // s_p
  double w = 0.0;  // the last cycle's scaling weight, in [0, 1)

  template <class Context, class Writer>
  [[nodiscard]] bool write_task_rows(const Context& ctx, Writer& writer, SkillWeights factors) noexcept {
    const double zeta = activation.eval(ctx).value;
    // A NaN activation (a failed sensor) counts as fully active: the reactive skill takes
    // over, the motion stops, rather than a NaN weight.
    w = std::isnan(zeta) ? 1.0 : std::tanh(alpha * std::max(0.0, zeta - zeta_0));
    const SkillWeights f = combine(this->weights, factors);
    return this->first.write_task_rows(ctx, writer, {f.task * (scale_task ? 1.0 - w : 1.0), f.progress}) &&
           this->second.write_task_rows(ctx, writer, {f.task * w, f.progress * w});
  }
  template <class Context, class Writer>
  [[nodiscard]] bool write_progress_rows(const Context& ctx, Writer& writer, SkillWeights factors) noexcept {
    const SkillWeights f = combine(this->weights, factors);
    return this->first.write_progress_rows(ctx, writer, {f.task, f.progress * progress_scale()});
  }
  template <class Context, class Writer>
  [[nodiscard]] bool write_progress_tracking(const Context& ctx, Writer& writer, double target, double target_rate,
                                             double k, double weight) noexcept
    requires(is_type_i<Primary>)
  {
    return this->first.write_progress_tracking(ctx, writer, target, target_rate, k, weight * progress_scale());
  }

 private:
  [[nodiscard]] double progress_scale() const noexcept { return scale_progress ? 1.0 - w : 1.0; }
};

// Its skills are checked against the protocol before it is instantiated (skill_protocol.hpp).
template <class Primary, class Reactive, class Activation>
struct ComposedOf<WeightScaling<Primary, Reactive, Activation>> {
  using type = SkillList<Primary, Reactive>;
};

template <class Primary, class Reactive, expr::Expression Activation>
[[nodiscard]] WeightScaling<Primary, Reactive, Activation> weight_scaling(const Primary& primary,
                                                                          const Reactive& reactive,
                                                                          const Activation& activation, double alpha,
                                                                          double zeta_0) noexcept {
  WeightScaling<Primary, Reactive, Activation> c{{primary, reactive}, activation};
  c.alpha = alpha;
  c.zeta_0 = zeta_0;
  return c;
}

}  // namespace concerto::skill
