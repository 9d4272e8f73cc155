// Must not compile: the LWR4's wrench at [12, 18) does not fit the context's 16 inputs.
// (Twin: cell_configuration_pass.cpp.)
#include "cell_configurations.hpp"

using namespace concerto;
using namespace concerto::compile_check;
using Cell = CellController<CellMachine<>, control::Robot<Iiwa, 0>, control::Robot<Lwr, 12>>;
void cycle(Cell& cell) { run_one_cycle(cell); }
int main() { return 0; }
