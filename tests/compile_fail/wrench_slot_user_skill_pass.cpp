// The twin of wrench_slot_user_skill_fail.cpp and node_without_operands_fail.cpp: the robot
// provides its wrench at inputs [8, 14), where the user's skill reads it.
#include "input_skills.hpp"

using namespace concerto;
using namespace concerto::compile_check;
static_assert(sizeof(control::Controller<OneSkillMachine<PressWithSensor>, UserContext, 32, 1, control::Robot<Arm, 8>>) > 0);
int main() { return 0; }
