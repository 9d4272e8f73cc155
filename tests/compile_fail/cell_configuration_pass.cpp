// Twin of the controller configuration checks: each arm on its own joint group of the space,
// wrench slots [0, 6) and [6, 12) inside 16 inputs, every skill's groups in the space.
#include "cell_configurations.hpp"

using namespace concerto;
using namespace concerto::compile_check;
using Cell = CellController<CellMachine<>, control::Robot<Iiwa, 0>, control::Robot<Lwr, 6>>;
void cycle(Cell& cell) { run_one_cycle(cell); }
int main() { return 0; }
