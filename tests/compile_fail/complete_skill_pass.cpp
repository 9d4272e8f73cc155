// Twin of the skill protocol checks: a skill with every member of the protocol is a state's
// skill, a master-slave's slave, a peer, a slave inside a parallel composition and a state's
// skill of a controller's machine (one cycle instantiated).
#include "cell_configurations.hpp"
#include "protocol_skills.hpp"

using namespace concerto;
using namespace concerto::compile_check;
static_assert(skill::Skill<CompleteSkill>);
static_assert(sizeof(OneSkillMachine<CompleteSkill>) > 0);
static_assert(sizeof(OneSkillMachine<skill::MasterSlave<TypeIIMaster, CompleteSkill>>) > 0);
static_assert(sizeof(OneSkillMachine<skill::Peers<CompleteSkill, CompleteSkill>>) > 0);
static_assert(sizeof(OneSkillMachine<skill::Parallel<skill::MasterSlave<TypeIIMaster, CompleteSkill>, CompleteSkill>>) > 0);
using Cell = CellController<SkillCellMachine<CompleteSkill>, control::Robot<Iiwa, 0>, control::Robot<Lwr, 6>>;
void cycle(Cell& cell) { run_one_cycle(cell); }
int main() { return 0; }
