// The three skill types of the paper, by how a skill's progress s in [0, 1] can be
// observed, and the compile-time rules the composition patterns check against them.
#pragma once

#include <cstdint>

namespace concerto::skill {

enum class SkillType : std::uint8_t {
  kI,    // s = f(q, chi) observable and controllable (a progress constraint drives it)
  kII,   // s increasing but unobservable, ends on an event; exposes an estimate, never controlled
  kIII,  // no progress: reactive only (admittance, collision avoidance)
};

// w_t and w_p of a skill: factors on every task and every progress constraint weight,
// settable at run time (each constraint's own weight fades, so a change injects no jump).
struct SkillWeights {
  double task = 1.0;
  double progress = 1.0;
};

// A composition's own weights applied on top of its enclosing factors.
[[nodiscard]] constexpr SkillWeights combine(SkillWeights own, SkillWeights factors) noexcept {
  return {factors.task * own.task, factors.progress * own.progress};
}

}  // namespace concerto::skill
