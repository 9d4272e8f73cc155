// Must not compile: a slave without step, two compositions deep (a master-slave inside a
// parallel composition, in a state); the first error states the member's rule and names the
// slave. (Twin: complete_skill_pass.cpp.)
#include "protocol_skills.hpp"

using namespace concerto;
using namespace concerto::compile_check;
struct SlaveWithoutStep : piece::Type, piece::Rows, piece::OperandsOfNone, piece::Weights, piece::TaskRows,
                          piece::ProgressRows, piece::Activate, piece::Progress, piece::ProgressRate,
                          piece::NominalProgressRate, piece::ProgressTracking {};
using Nested = skill::Parallel<skill::MasterSlave<TypeIIMaster, SlaveWithoutStep>, CompleteSkill>;
static_assert(sizeof(OneSkillMachine<Nested>) > 0);
int main() { return 0; }
