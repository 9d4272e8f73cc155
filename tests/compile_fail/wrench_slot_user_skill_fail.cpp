// A user's skill reads a second sensor at inputs [8, 14) through its own expressions; the
// robot provides its wrench at [0, 6) only: the skill would read zeros. It does not compile.
#include "input_skills.hpp"

using namespace concerto;
using namespace concerto::compile_check;
static_assert(sizeof(control::Controller<OneSkillMachine<PressWithSensor>, UserContext, 32, 1, control::Robot<Arm, 0>>) > 0);
int main() { return 0; }
