// Skills reduced to their compile-time type, for the compile checks of the composition
// rules: one of each type.
#pragma once

#include "concerto/expr/expression.hpp"
#include "concerto/skill/skill_concept.hpp"

namespace concerto::compile_check {

template <skill::SkillType kSkillType>
struct TypedSkill {
  static constexpr skill::SkillType kType = kSkillType;
  static constexpr int kRows = 1;
  using Operands = expr::Operands<>;
  skill::SkillWeights weights{};
  double progress() const { return 0.0; }
  double progress_rate() const { return 0.0; }
  double nominal_progress_rate() const { return 0.0; }
};

using TypeI = TypedSkill<skill::SkillType::kI>;
using TypeII = TypedSkill<skill::SkillType::kII>;
using TypeIII = TypedSkill<skill::SkillType::kIII>;

}  // namespace concerto::compile_check
