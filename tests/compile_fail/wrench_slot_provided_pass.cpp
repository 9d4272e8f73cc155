// The twin of wrench_slot_missing_fail.cpp and wrench_slot_activation_fail.cpp: the robot
// declares its wrench at input slot 0, where the guarded motion reads it.
#include "input_skills.hpp"

using namespace concerto;
using namespace concerto::compile_check;
using Machine = OneSkillMachine<skill::GuardedMotion<Arm, 0>>;
static_assert(sizeof(control::Controller<Machine, UserContext, 32, 1, control::Robot<Arm, 0>>) > 0);
int main() { return 0; }
