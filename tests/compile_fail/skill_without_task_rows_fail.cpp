// Must not compile: a state's skill without write_task_rows, entering a state; the first error states
// the member's rule and names the skill. (Twin: complete_skill_pass.cpp.)
#include "protocol_skills.hpp"

using namespace concerto;
using namespace concerto::compile_check;
struct SkillWithoutTaskRows : piece::Type, piece::Rows, piece::OperandsOfNone, piece::Weights,
                              piece::ProgressRows, piece::Activate, piece::Step, piece::Progress,
                              piece::ProgressRate, piece::NominalProgressRate, piece::ProgressTracking {};
static_assert(sizeof(OneSkillMachine<SkillWithoutTaskRows>) > 0);
int main() { return 0; }
