// Twin of the coupling check: the coupling between two existing states compiles.
#include "fsm_machines.hpp"

using namespace concerto;
using namespace concerto::compile_check;
using R = fsm::Region<Idle, TwoStates, fsm::TransitionTable<>>;
using Fine = fsm::Machine<fsm::Regions<R, R>, fsm::Couplings<fsm::MasterSlaveCoupling<0, Moving, 1, Moving>>>;
static_assert(Fine::kRows == 1 + 1 + 1);
int main() { return 0; }
