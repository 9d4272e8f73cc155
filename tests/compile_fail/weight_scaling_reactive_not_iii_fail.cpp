// Weight scaling hands over to a reactive skill: a second skill of Type I is refused.
#include "composition_skills.hpp"
#include "concerto/skill/weight_scaling.hpp"
#include "concerto/expr/signals.hpp"

using namespace concerto;
using namespace concerto::compile_check;
template struct concerto::skill::WeightScaling<TypeI, TypeI, expr::Input<expr::Scalar, 0>>;
int main() { return 0; }
