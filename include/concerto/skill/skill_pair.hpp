// What every composition of two skills shares: the two skills, the composite's own
// weights, activation and stepping of both, and progress taken from the first skill.
#pragma once

#include "concerto/expr/expression.hpp"
#include "concerto/skill/skill_protocol.hpp"

namespace concerto::skill {

// The base of the composition patterns. The composite's progress is the first skill's
// (the master, the primary) unless the pattern defines its own (peers: the mean); a
// coupling that tracks the composite's progress acts on the first skill. Both skills are
// checked against the whole protocol first (skill_protocol.hpp), before any pattern's rule.
template <class First, class Second>
struct SkillPair {
  static_assert(SkillProtocol<First>::value && SkillProtocol<Second>::value);
  using Operands = expr::Operands<First, Second>;
  First first;
  Second second;
  SkillWeights weights{};

  // Context may be mutable: a skill starts its feature variables on activation.
  template <class Context>
  void activate(Context& ctx) noexcept {
    first.activate(ctx);
    second.activate(ctx);
  }
  template <class Context>
  void step(const Context& ctx, double dt) noexcept {
    first.step(ctx, dt);
    second.step(ctx, dt);
  }
  template <class Context, class Writer>
  [[nodiscard]] bool write_progress_tracking(const Context& ctx, Writer& writer, double target, double target_rate,
                                             double k, double weight) noexcept
    requires(is_type_i<First>)
  {
    return first.write_progress_tracking(ctx, writer, target, target_rate, k, weight);
  }
  [[nodiscard]] double progress() const noexcept { return first.progress(); }
  [[nodiscard]] double progress_rate() const noexcept { return first.progress_rate(); }
  [[nodiscard]] double nominal_progress_rate() const noexcept { return first.nominal_progress_rate(); }

 protected:
  // Both skills' task rows, with the composite's weights on top of the enclosing factors.
  template <class Context, class Writer>
  [[nodiscard]] bool write_both_task_rows(const Context& ctx, Writer& writer, SkillWeights factors) noexcept {
    const SkillWeights f = combine(weights, factors);
    return first.write_task_rows(ctx, writer, f) && second.write_task_rows(ctx, writer, f);
  }
};

}  // namespace concerto::skill
