// Must not compile: two robots of the controller on the iiwa's joint group; both would
// command the same joints. (Twin: cell_configuration_pass.cpp.)
#include "cell_configurations.hpp"

using namespace concerto;
using namespace concerto::compile_check;
using Cell = CellController<CellMachine<>, control::Robot<Iiwa>, control::Robot<Iiwa>>;
void cycle(Cell& cell) { run_one_cycle(cell); }
int main() { return 0; }
