// A user's skill that does not declare what it evaluates cannot be a state: the controller
// could not see the inputs it reads. (Twin: wrench_slot_user_skill_pass.cpp.)
#include "input_skills.hpp"

using namespace concerto;
using namespace concerto::compile_check;
static_assert(sizeof(OneSkillMachine<SkillWithoutOperands>) > 0);
int main() { return 0; }
