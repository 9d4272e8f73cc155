// Must not compile: the second region holds a robot (JointGroup<3, 6>) that is not in the
// controller's variable space. (Twin: cell_configuration_pass.cpp.)
#include "cell_configurations.hpp"

using namespace concerto;
using namespace concerto::compile_check;
using StrayArm = expr::JointGroup<3, 6>;
using Cell = CellController<CellMachine<IiwaChi, StrayArm>, control::Robot<Iiwa, 0>, control::Robot<Lwr, 6>>;
void cycle(Cell& cell) { run_one_cycle(cell); }
int main() { return 0; }
