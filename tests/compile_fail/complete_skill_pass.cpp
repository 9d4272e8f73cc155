// Twin of the skill protocol checks: a skill with every member of the protocol is a state's
// skill and a master-slave's slave.
#include "protocol_skills.hpp"

using namespace concerto;
using namespace concerto::compile_check;
static_assert(skill::Skill<CompleteSkill>);
static_assert(sizeof(OneSkillMachine<CompleteSkill>) > 0);
static_assert(sizeof(OneSkillMachine<skill::MasterSlave<TypeIIMaster, CompleteSkill>>) > 0);
int main() { return 0; }
