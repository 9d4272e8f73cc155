// Weight scaling fades a skill with progress: a first skill of Type III is refused.
#include "composition_skills.hpp"
#include "concerto/skill/weight_scaling.hpp"
#include "concerto/expr/signals.hpp"

using namespace concerto;
using namespace concerto::compile_check;
template struct concerto::skill::WeightScaling<TypeIII, TypeIII, expr::Input<expr::Scalar, 0>>;
int main() { return 0; }
