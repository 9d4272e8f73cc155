// Skills reduced to their compile-time type, for the compile checks of the composition
// rules: one of each type, with every member of the protocol and rows of none.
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
  template <class Context, class Writer>
  bool write_task_rows(const Context&, Writer&, skill::SkillWeights) { return true; }
  template <class Context, class Writer>
  bool write_progress_rows(const Context&, Writer&, skill::SkillWeights) { return true; }
  template <class Context>
  void activate(Context&) {}
  template <class Context>
  void step(const Context&, double) {}
  template <class Context, class Writer>
  bool write_progress_tracking(const Context&, Writer&, double, double, double, double) { return true; }
  double progress() const { return 0.0; }
  double progress_rate() const { return 0.0; }
  double nominal_progress_rate() const { return 0.0; }
};

using TypeI = TypedSkill<skill::SkillType::kI>;
using TypeII = TypedSkill<skill::SkillType::kII>;
using TypeIII = TypedSkill<skill::SkillType::kIII>;

}  // namespace concerto::compile_check
