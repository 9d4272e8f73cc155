// Twin of robot_command_write_fail.cpp and robot_q_cmd_write_fail.cpp: the same cell writes
// its configuration and its inputs and reads the command and q_cmd it may not write.
#include "cell_configurations.hpp"

using namespace concerto;
using namespace concerto::compile_check;
using Cell = CellController<CellMachine<>, control::Robot<Iiwa, 0>, control::Robot<Lwr, 6>>;
double cycle(Cell& cell) {
  cell.robot_configuration<0>().limits.velocity_max[2] = 1.5;  // rad/s, not RT: before the first cycle
  cell.robot_inputs<1>().measured.position[3] = 0.2;           // rad, the port's reading
  cell.robot_inputs<1>().accepts_commands = true;
  run_one_cycle(cell);
  return cell.robot_output<1>().command.position[3] + cell.robot_control_state<0>().q_cmd[2];
}
int main() { return 0; }
