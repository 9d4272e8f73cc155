// What a skill is to the rest of the library: a type with a compile-time skill type and
// row capacity that writes its task and progress rows and reports its progress.
#pragma once

#include <concepts>

#include "concerto/skill/skill_type.hpp"

namespace concerto::skill {

// A skill S provides
//   static constexpr SkillType kType;
//   static constexpr int kRows;   // most rows it writes in one cycle (task, progress, couplings)
//   using Operands = expr::Operands<...>;  // what it evaluates: its constraints, monitors and
//                                          // expressions (inner skills for a composition);
//                                          // expr::Operands<> for none. The controller finds
//                                          // the input slots the skill reads through it (a
//                                          // slot no robot provides does not compile), so a
//                                          // skill reads inputs only through expr::input.
//   SkillWeights weights;         // its w_t, w_p
//   template <class Ctx, class W> bool write_task_rows(const Ctx&, W&, SkillWeights factors);
//   template <class Ctx, class W> bool write_progress_rows(const Ctx&, W&, SkillWeights factors);
//   template <class Ctx> void activate(Ctx&);  // on entry: start from the current state, set its chis
//   template <class Ctx> void step(const Ctx&, double dt);  // after the solve of a cycle
//   double progress() const;               // s (Type I), its estimate (Type II), 0 (Type III)
//   double progress_rate() const;          // ds/dt over the last cycle, 1/s
//   double nominal_progress_rate() const;  // the rate its own progress rows ask for now, 1/s
// and, for Type I, a coupling row on its progress expression s:
//   template <class Ctx, class W> bool write_progress_tracking(const Ctx&, W&, double target,
//       double target_rate, double gain, double weight);  // J_s x = rate + K (target - s)
// `factors` are the enclosing compositions' weight factors, multiplied into the skill's own.
// Task rows (with a composition's coupling rows, weighted by the progress factor) always
// stay; progress rows are the ones a composition replaces by a coupling. Within a cycle
// write_task_rows comes before write_progress_rows (a weight scaling evaluates its
// activation in the first).
template <class S>
concept Skill = requires(const S& s) {
  { S::kType } -> std::convertible_to<SkillType>;
  { S::kRows } -> std::convertible_to<int>;
  { s.progress() } -> std::convertible_to<double>;
  { s.progress_rate() } -> std::convertible_to<double>;
};

template <class S>
inline constexpr bool is_type_i = S::kType == SkillType::kI;
template <class S>
inline constexpr bool has_progress = S::kType != SkillType::kIII;

}  // namespace concerto::skill
