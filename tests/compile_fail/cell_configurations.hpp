// Cells for the compile checks of a controller's configuration: two 7-joint arms (an iiwa
// and an LWR4), a chi for the iiwa's joint motion, 16 inputs (each arm's wrench takes 6).
#pragma once

#include "concerto/control/controller.hpp"
#include "concerto/expr.hpp"
#include "concerto/fsm/machine.hpp"
#include "concerto/skill/hold.hpp"
#include "concerto/skill/joint_motion.hpp"

namespace concerto::compile_check {

using Iiwa = expr::JointGroup<0, 7>;
using Lwr = expr::JointGroup<1, 7>;
using IiwaChi = expr::FeatureGroup<2, 1>;
using CellContext = expr::EvalContext<expr::VariableSpace<Iiwa, Lwr, IiwaChi>, 16, 8>;
struct Moving { static constexpr const char* kName = "moving"; };
struct Holding { static constexpr const char* kName = "holding"; };

// The iiwa's region: a joint motion on chi F, then a hold; the LWR4's: a hold of joints G.
template <class F = IiwaChi, class G = Lwr>
using CellMachine = fsm::Machine<fsm::Regions<
    fsm::Region<Moving, fsm::StateList<fsm::State<Moving, skill::JointMotion<Iiwa, F>>, fsm::State<Holding, skill::Hold<Iiwa>>>,
                fsm::TransitionTable<>>,
    fsm::Region<Holding, fsm::StateList<fsm::State<Holding, skill::Hold<G>>>, fsm::TransitionTable<>>>>;

// A given skill in the iiwa's region, then a hold; the LWR4 holds.
template <class Skill>
using SkillCellMachine = fsm::Machine<fsm::Regions<
    fsm::Region<Moving, fsm::StateList<fsm::State<Moving, Skill>, fsm::State<Holding, skill::Hold<Iiwa>>>,
                fsm::TransitionTable<>>,
    fsm::Region<Holding, fsm::StateList<fsm::State<Holding, skill::Hold<Lwr>>>, fsm::TransitionTable<>>>>;

template <class Machine, class... Robots>
using CellController = control::Controller<Machine, CellContext, 40, 1, Robots...>;

// One cycle, so that the checks hold with the controller's whole code instantiated (a rule
// broken must stop the diagnostic short, not lead into the cycle's templates).
struct NoDevices {};
template <class Controller>
void run_one_cycle(Controller& controller) {
  NoDevices io;
  (void)controller.update(0, io);
}

}  // namespace concerto::compile_check
