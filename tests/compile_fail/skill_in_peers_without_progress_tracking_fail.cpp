// Must not compile: a Type I peer without write_progress_tracking, the second skill of a
// peers composition in a state; the first error states the member's rule and names the
// peer, not the composition. (Twin: complete_skill_pass.cpp.)
#include "protocol_skills.hpp"

using namespace concerto;
using namespace concerto::compile_check;
struct PeerWithoutProgressTracking : piece::Type, piece::Rows, piece::OperandsOfNone, piece::Weights,
                                     piece::TaskRows, piece::ProgressRows, piece::Activate, piece::Step,
                                     piece::Progress, piece::ProgressRate, piece::NominalProgressRate {};
static_assert(sizeof(OneSkillMachine<skill::Peers<CompleteSkill, PeerWithoutProgressTracking>>) > 0);
int main() { return 0; }
