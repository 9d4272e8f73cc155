// A transition into a state its region does not have is rejected at compile time.
#include "fsm_machines.hpp"

using namespace concerto;
using namespace concerto::compile_check;
using Broken = fsm::Region<Idle, TwoStates, fsm::TransitionTable<fsm::Transition<Idle, fsm::Fault, Elsewhere>>>;
static_assert(Broken::kStates == 2);
int main() { return 0; }
