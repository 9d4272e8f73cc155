// A user's skill declares its Operands, but its own expression node does not: the walk to
// the input leaves cannot go through it. (Twin: wrench_slot_user_skill_pass.cpp.)
#include "input_skills.hpp"

using namespace concerto;
using namespace concerto::compile_check;
static_assert(sizeof(control::Controller<OneSkillMachine<SkillOfUndeclaredNode>, UserContext, 32, 1, control::Robot<Arm, 0>>) > 0);
int main() { return 0; }
