// The weight-scaling composition: a reactive Type III skill takes over from a Type I or II
// skill as an activation expression rises (e.g. the measured force of a push), through
// weights w = tanh(alpha max(0, zeta - zeta_0)).
#pragma once

#include <algorithm>
#include <cmath>

#include "concerto/expr/expression.hpp"
#include "concerto/skill/skill_concept.hpp"

namespace concerto::skill {

// With w = tanh(alpha max(0, zeta - zeta_0)) (zeta_0 a deadband that keeps sensor noise from
// activating it): w_t' = (1 - s_t w) w_t of the first skill, w_p' = (1 - s_p w) w_p of the
// first skill, and w w_t of the second (DESIGN.md section 1: the paper's matrix read with
// its intended semantics; s_t, s_p select which of the first skill's weights fade). The
// activation is a scalar expression, evaluated once per cycle in write_task_rows. The
// composite has the first skill's type and progress.
template <Skill Primary, Skill Reactive, class Activation>
struct WeightScaling {
  static_assert(has_progress<Primary>, "concerto: weight_scaling needs a first skill of Type I or II");
  static_assert(Reactive::kType == SkillType::kIII, "concerto: weight_scaling scales a Type III skill");
  static_assert(expr::is_scalar_kind<expr::KindOf<Activation>>, "concerto: a weight scaling's activation is a scalar");
  static constexpr SkillType kType = Primary::kType;
  static constexpr int kRows = Primary::kRows + Reactive::kRows;

  Primary primary;
  Reactive reactive;
  Activation activation;
  double alpha = 1.0;   // 1 / (unit of zeta)
  double zeta_0 = 0.0;  // deadband, unit of zeta
  bool scale_task = true;      // s_t
  bool scale_progress = true;  // s_p
  SkillWeights weights{};
  double w = 0.0;  // the last cycle's scaling weight, in [0, 1)

  template <class Context, class Writer>
  [[nodiscard]] bool write_task_rows(const Context& ctx, Writer& writer, SkillWeights factors) noexcept {
    const double zeta = activation.eval(ctx).value;
    // A NaN activation (a failed sensor) counts as fully active: the reactive skill takes
    // over, the motion stops, rather than a NaN weight.
    w = std::isnan(zeta) ? 1.0 : std::tanh(alpha * std::max(0.0, zeta - zeta_0));
    const SkillWeights f = combine(weights, factors);
    return primary.write_task_rows(ctx, writer, {f.task * (scale_task ? 1.0 - w : 1.0), f.progress}) &&
           reactive.write_task_rows(ctx, writer, {f.task * w, f.progress * w});
  }
  template <class Context, class Writer>
  [[nodiscard]] bool write_progress_rows(const Context& ctx, Writer& writer, SkillWeights factors) noexcept {
    const SkillWeights f = combine(weights, factors);
    return primary.write_progress_rows(ctx, writer, {f.task, f.progress * (scale_progress ? 1.0 - w : 1.0)});
  }
  template <class Context, class Writer>
  [[nodiscard]] bool write_progress_tracking(const Context& ctx, Writer& writer, double target, double target_rate,
                                             double k, double weight) noexcept
    requires(is_type_i<Primary>)
  {
    return primary.write_progress_tracking(ctx, writer, target, target_rate, k,
                                           weight * (scale_progress ? 1.0 - w : 1.0));
  }
  template <class Context>
  void activate(const Context& ctx) noexcept {
    primary.activate(ctx);
    reactive.activate(ctx);
  }
  template <class Context>
  void step(const Context& ctx, double dt) noexcept {
    primary.step(ctx, dt);
    reactive.step(ctx, dt);
  }
  [[nodiscard]] double progress() const noexcept { return primary.progress(); }
  [[nodiscard]] double progress_rate() const noexcept { return primary.progress_rate(); }
  [[nodiscard]] double nominal_progress_rate() const noexcept { return primary.nominal_progress_rate(); }
};

template <Skill Primary, Skill Reactive, expr::Expression Activation>
[[nodiscard]] WeightScaling<Primary, Reactive, Activation> weight_scaling(const Primary& primary,
                                                                          const Reactive& reactive,
                                                                          const Activation& activation, double alpha,
                                                                          double zeta_0) noexcept {
  WeightScaling<Primary, Reactive, Activation> c{primary, reactive, activation};
  c.alpha = alpha;
  c.zeta_0 = zeta_0;
  return c;
}

}  // namespace concerto::skill
