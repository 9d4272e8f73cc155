// A controller whose QP cannot hold its state machine's rows is rejected at compile time:
// two regions of at most 1 row, a coupling row and 7 recovery rows need 10 task rows.
#include "concerto/control/controller.hpp"
#include "fsm_machines.hpp"

using namespace concerto;
using namespace concerto::compile_check;
using Arm = expr::JointGroup<0, 7>;
using R = fsm::Region<Idle, TwoStates, fsm::TransitionTable<>>;
using M = fsm::Machine<fsm::Regions<R, R>, fsm::Couplings<fsm::MasterSlaveCoupling<0, Moving, 1, Moving>>>;
using Ctx = expr::EvalContext<expr::VariableSpace<Arm>, 8, 8>;
static_assert(sizeof(control::Controller<M, Ctx, 9, 1, control::Robot<Arm>>) > 0);
int main() { return 0; }
