// Must not compile: a skill without weights in a state of the iiwa's region, named only
// through the controller of the two-arm cell with one cycle instantiated; the first error
// states the member's rule and names the skill. (Twin: complete_skill_pass.cpp.)
#include "cell_configurations.hpp"
#include "protocol_skills.hpp"

using namespace concerto;
using namespace concerto::compile_check;
struct SkillWithoutWeights : piece::Type, piece::Rows, piece::OperandsOfNone, piece::TaskRows,
                             piece::ProgressRows, piece::Activate, piece::Step, piece::Progress,
                             piece::ProgressRate, piece::NominalProgressRate, piece::ProgressTracking {};
using Cell = CellController<SkillCellMachine<SkillWithoutWeights>, control::Robot<Iiwa, 0>, control::Robot<Lwr, 6>>;
void cycle(Cell& cell) { run_one_cycle(cell); }
int main() { return 0; }
