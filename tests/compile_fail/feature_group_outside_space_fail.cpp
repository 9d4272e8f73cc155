// Must not compile: the iiwa's joint motion runs on a chi (FeatureGroup<5, 1>) that is not in
// the controller's variable space; its rows would have no columns. (Twin:
// cell_configuration_pass.cpp.)
#include "cell_configurations.hpp"

using namespace concerto;
using namespace concerto::compile_check;
using StrayChi = expr::FeatureGroup<5, 1>;
using Cell = CellController<CellMachine<StrayChi>, control::Robot<Iiwa, 0>, control::Robot<Lwr, 6>>;
void cycle(Cell& cell) { run_one_cycle(cell); }
int main() { return 0; }
