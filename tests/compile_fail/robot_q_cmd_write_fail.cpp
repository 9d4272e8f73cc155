// Only the controller writes its own state: robot_control_state<I>() is const, so moving a
// robot's q_cmd from outside does not compile (robot_output_read_pass.cpp reads it).
#include "cell_configurations.hpp"

using namespace concerto;
using namespace concerto::compile_check;
using Cell = CellController<CellMachine<>, control::Robot<Iiwa, 0>, control::Robot<Lwr, 6>>;
void cycle(Cell& cell) {
  run_one_cycle(cell);
  cell.robot_control_state<0>().q_cmd[2] = 0.5;  // rad: the next command would start from here
}
int main() { return 0; }
