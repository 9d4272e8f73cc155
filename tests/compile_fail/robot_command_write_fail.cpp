// Only the controller writes a robot's command: robot_output<I>() is const, so a port, a
// test or an application that writes one does not compile (robot_output_read_pass.cpp reads it).
#include "cell_configurations.hpp"

using namespace concerto;
using namespace concerto::compile_check;
using Cell = CellController<CellMachine<>, control::Robot<Iiwa, 0>, control::Robot<Lwr, 6>>;
void cycle(Cell& cell) {
  run_one_cycle(cell);
  cell.robot_output<1>().command.position[3] = 0.5;  // rad: past the controller's checks
}
int main() { return 0; }
