// Must not compile: a Type I slave without write_progress_tracking, used as the slave of a master-slave composition; the first error states
// the member's rule and names the skill. (Twin: complete_skill_pass.cpp.)
#include "protocol_skills.hpp"

using namespace concerto;
using namespace concerto::compile_check;
struct SkillWithoutProgressTracking : piece::Type, piece::Rows, piece::OperandsOfNone, piece::Weights,
                                      piece::TaskRows, piece::ProgressRows, piece::Activate, piece::Step,
                                      piece::Progress, piece::ProgressRate, piece::NominalProgressRate {};
static_assert(sizeof(OneSkillMachine<skill::MasterSlave<TypeIIMaster, SkillWithoutProgressTracking>>) > 0);
int main() { return 0; }
