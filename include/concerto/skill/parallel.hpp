// Plain parallel composition: two skills active together with no coupling between them,
// each keeping its own task and progress rows.
#pragma once

#include "concerto/skill/skill_pair.hpp"

namespace concerto::skill {

// The composite has the first skill's type and progress (the second's goes on unobserved
// by enclosing compositions).
template <class First, class Second>
struct Parallel : SkillPair<First, Second> {
  static constexpr SkillType kType = First::kType;
  static constexpr int kRows = First::kRows + Second::kRows;

  template <class Context, class Writer>
  [[nodiscard]] bool write_task_rows(const Context& ctx, Writer& writer, SkillWeights factors) noexcept {
    return this->write_both_task_rows(ctx, writer, factors);
  }
  template <class Context, class Writer>
  [[nodiscard]] bool write_progress_rows(const Context& ctx, Writer& writer, SkillWeights factors) noexcept {
    const SkillWeights f = combine(this->weights, factors);
    return this->first.write_progress_rows(ctx, writer, f) && this->second.write_progress_rows(ctx, writer, f);
  }
};

// Its skills are checked against the protocol before it is instantiated (skill_protocol.hpp).
template <class First, class Second>
struct ComposedOf<Parallel<First, Second>> {
  using type = SkillList<First, Second>;
};

template <class First, class Second>
[[nodiscard]] Parallel<First, Second> parallel(const First& first, const Second& second) noexcept {
  return {{first, second}};
}

}  // namespace concerto::skill
