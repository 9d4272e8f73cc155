// Twin of the capacity check: with 10 task rows the same controller compiles.
#include "concerto/control/controller.hpp"
#include "fsm_machines.hpp"

using namespace concerto;
using namespace concerto::compile_check;
using Arm = expr::JointGroup<0, 7>;
using R = fsm::Region<Idle, TwoStates, fsm::TransitionTable<>>;
using M = fsm::Machine<fsm::Regions<R, R>, fsm::Couplings<fsm::MasterSlaveCoupling<0, Moving, 1, Moving>>>;
using Ctx = expr::EvalContext<expr::VariableSpace<Arm>, 8, 8>;
static_assert(control::Controller<M, Ctx, 10, 1, control::Robot<Arm>>::kRowsNeeded == 10);
int main() { return 0; }
