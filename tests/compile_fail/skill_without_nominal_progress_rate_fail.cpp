// Must not compile: a state's skill without nominal_progress_rate, entering a state; the first error states
// the member's rule and names the skill. (Twin: complete_skill_pass.cpp.)
#include "protocol_skills.hpp"

using namespace concerto;
using namespace concerto::compile_check;
struct SkillWithoutNominalProgressRate : piece::Type, piece::Rows, piece::OperandsOfNone, piece::Weights,
                                         piece::TaskRows, piece::ProgressRows, piece::Activate, piece::Step,
                                         piece::Progress, piece::ProgressRate, piece::ProgressTracking {};
static_assert(sizeof(OneSkillMachine<SkillWithoutNominalProgressRate>) > 0);
int main() { return 0; }
