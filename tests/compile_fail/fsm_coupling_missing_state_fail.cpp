// A coupling that names a state its region does not have is rejected at compile time.
#include "fsm_machines.hpp"

using namespace concerto;
using namespace concerto::compile_check;
using R = fsm::Region<Idle, TwoStates, fsm::TransitionTable<>>;
using Broken = fsm::Machine<fsm::Regions<R, R>, fsm::Couplings<fsm::MasterSlaveCoupling<0, Moving, 1, Elsewhere>>>;
static_assert(Broken::kRows == 1 + 1 + 1);
int main() { return 0; }
