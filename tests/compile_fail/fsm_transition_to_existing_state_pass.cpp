// Twin of the missing-state check: the same table into a state the region has compiles.
#include "fsm_machines.hpp"

using namespace concerto;
using namespace concerto::compile_check;
using Fine = fsm::Region<Idle, TwoStates, fsm::TransitionTable<fsm::Transition<Idle, fsm::Fault, Moving>>>;
static_assert(Fine::kStates == 2 && Fine::index_of<Moving> == 1);
int main() { return 0; }
