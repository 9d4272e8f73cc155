// A guarded motion reads the wrench at input slot 0 (its contact monitor), but the
// controller's robot is declared without a wrench slot: the skill would read zeros and the
// force check would be skipped (a guarded motion pressed 40 mm into a surface at 371 N).
// It does not compile; the diagnostic names the skill, the slot and the robot.
#include "input_skills.hpp"

using namespace concerto;
using namespace concerto::compile_check;
using Machine = OneSkillMachine<skill::GuardedMotion<Arm, 0>>;
static_assert(sizeof(control::Controller<Machine, UserContext, 32, 1, control::Robot<Arm>>) > 0);
int main() { return 0; }
