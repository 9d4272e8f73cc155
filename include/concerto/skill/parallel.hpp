// Plain parallel composition: two skills active together with no coupling between them,
// each keeping its own task and progress rows.
#pragma once

#include "concerto/skill/skill_concept.hpp"

namespace concerto::skill {

// The composite has the first skill's type and progress (the second's goes on unobserved
// by enclosing compositions).
template <Skill First, Skill Second>
struct Parallel {
  static constexpr SkillType kType = First::kType;
  static constexpr int kRows = First::kRows + Second::kRows;

  First first;
  Second second;
  SkillWeights weights{};

  template <class Context, class Writer>
  [[nodiscard]] bool write_task_rows(const Context& ctx, Writer& writer, SkillWeights factors) noexcept {
    const SkillWeights f = combine(weights, factors);
    return first.write_task_rows(ctx, writer, f) && second.write_task_rows(ctx, writer, f);
  }
  template <class Context, class Writer>
  [[nodiscard]] bool write_progress_rows(const Context& ctx, Writer& writer, SkillWeights factors) noexcept {
    const SkillWeights f = combine(weights, factors);
    return first.write_progress_rows(ctx, writer, f) && second.write_progress_rows(ctx, writer, f);
  }
  template <class Context, class Writer>
  [[nodiscard]] bool write_progress_tracking(const Context& ctx, Writer& writer, double target, double target_rate,
                                             double k, double weight) noexcept
    requires(is_type_i<First>)
  {
    return first.write_progress_tracking(ctx, writer, target, target_rate, k, weight);
  }
  template <class Context>
  void activate(const Context& ctx) noexcept {
    first.activate(ctx);
    second.activate(ctx);
  }
  template <class Context>
  void step(const Context& ctx, double dt) noexcept {
    first.step(ctx, dt);
    second.step(ctx, dt);
  }
  [[nodiscard]] double progress() const noexcept { return first.progress(); }
  [[nodiscard]] double progress_rate() const noexcept { return first.progress_rate(); }
  [[nodiscard]] double nominal_progress_rate() const noexcept { return first.nominal_progress_rate(); }
};

template <Skill First, Skill Second>
[[nodiscard]] Parallel<First, Second> parallel(const First& first, const Second& second) noexcept {
  return {first, second};
}

}  // namespace concerto::skill
