// State machines over the reduced skills of composition_skills.hpp, for the compile checks
// of the state machine rules: two regions of two states each.
#pragma once

#include "composition_skills.hpp"
#include "concerto/fsm/machine.hpp"
#include "concerto/fsm/master_slave_coupling.hpp"

namespace concerto::compile_check {

struct Idle { static constexpr const char* kName = "idle"; };
struct Moving { static constexpr const char* kName = "moving"; };
struct Elsewhere { static constexpr const char* kName = "elsewhere"; };

using TwoStates = fsm::StateList<fsm::State<Idle, TypeIII>, fsm::State<Moving, TypeI>>;

}  // namespace concerto::compile_check
