// Twin of the weight_scaling rules: Type II then Type III compiles.
#include "composition_skills.hpp"
#include "concerto/skill/weight_scaling.hpp"
#include "concerto/expr/signals.hpp"

using namespace concerto;
using namespace concerto::compile_check;
static_assert(skill::WeightScaling<TypeII, TypeIII, expr::Input<expr::Scalar, 0>>::kType == skill::SkillType::kII);
int main() { return 0; }
