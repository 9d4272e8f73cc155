// The progress side of the skill protocol for Type III (reactive) skills: no progress, no
// progress rows, nothing to do on activation or after a cycle unless the skill says so.
#pragma once

#include "concerto/skill/skill_type.hpp"

namespace concerto::skill {

struct ReactiveSkill {
  static constexpr SkillType kType = SkillType::kIII;

  SkillWeights weights{};

  template <class Context>
  void activate(Context&) noexcept {}
  template <class Context, class Writer>
  [[nodiscard]] bool write_progress_rows(const Context&, Writer&, SkillWeights) noexcept {
    return true;
  }
  template <class Context>
  void step(const Context&, double) noexcept {}
  [[nodiscard]] double progress() const noexcept { return 0.0; }
  [[nodiscard]] double progress_rate() const noexcept { return 0.0; }
  [[nodiscard]] double nominal_progress_rate() const noexcept { return 0.0; }
};

}  // namespace concerto::skill
