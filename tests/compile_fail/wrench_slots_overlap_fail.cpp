// Must not compile: the LWR4's wrench at [3, 9) overlaps the iiwa's at [0, 6); one sensor
// would overwrite the other's reading. (Twin: cell_configuration_pass.cpp.)
#include "cell_configurations.hpp"

using namespace concerto;
using namespace concerto::compile_check;
using Cell = CellController<CellMachine<>, control::Robot<Iiwa, 0>, control::Robot<Lwr, 3>>;
void cycle(Cell& cell) { run_one_cycle(cell); }
int main() { return 0; }
