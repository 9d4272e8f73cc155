// Must not compile: a robot of the controller (JointGroup<3, 6>) is not in its variable space.
// (Twin: cell_configuration_pass.cpp.)
#include "cell_configurations.hpp"

using namespace concerto;
using namespace concerto::compile_check;
using StrayArm = expr::JointGroup<3, 6>;
using Cell = CellController<CellMachine<>, control::Robot<Iiwa, 0>, control::Robot<Lwr, 6>, control::Robot<StrayArm>>;
void cycle(Cell& cell) { run_one_cycle(cell); }
int main() { return 0; }
