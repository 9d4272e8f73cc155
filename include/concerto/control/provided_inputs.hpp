// The input slots a controller provides (each robot's validated wrench) and the compile-time
// check that every skill of its machine reads only those: a force sensor cannot be absent.
#pragma once

#include <tuple>

#include "concerto/control/configuration_rules.hpp"
#include "concerto/control/controlled_robot.hpp"
#include "concerto/expr/inputs_read.hpp"

namespace concerto::control {

// The slot lies inside the wrench slot of one of the robots.
template <class Slot, class... Robots>
inline constexpr bool is_provided_by =
    ((Robots::kWrench != kNoWrench && Slot::offset >= Robots::kWrench &&
      Slot::offset + Slot::width <= Robots::kWrench + kWrenchWidth) ||
     ...);

// Instantiated for each input slot a skill reads, so that the diagnostic names the skill (a
// state's or an always-active one, compositions whole), the slot (expr::InputSlot<offset,
// width>) and the controller's robots (control::Robot<group, wrench slot>, -1: none).
template <class Skill, class Slot, class... Robots>
struct SkillInputIsProvided {
  static_assert(is_provided_by<Slot, Robots...>,
                "concerto: a skill reads an input slot that no robot of the controller provides: declare the robot "
                "whose sensor it reads as control::Robot<Group, slot> (the controller then validates its wrench "
                "every cycle and writes it, base coordinates, at inputs [slot, slot + 6))");
  static constexpr bool value = true;
};

namespace detail {

template <class Skill, class Slots, class... Robots>
struct SkillInputChecks;
template <class Skill, class... S, class... Robots>
struct SkillInputChecks<Skill, expr::InputSlots<S...>, Robots...> {
  using type = AllOf<SkillInputIsProvided<Skill, S, Robots...>...>;
};

template <class SkillTuple, class... Robots>
struct MachineInputChecks;
template <class... Skill, class... Robots>
struct MachineInputChecks<std::tuple<Skill...>, Robots...> {
  using type = typename JoinChecks<typename SkillInputChecks<Skill, expr::InputsRead<Skill>, Robots...>::type...>::type;
};

}  // namespace detail

// ::value is true; instantiating it fails, with the rule as the first error (one template
// between the controller and the rule, configuration_rules.hpp's AllOf), when a skill of the
// machine reads an input slot that none of the robots provides. Compile time only.
template <class Machine, class... Robots>
using MachineReadsProvidedInputs = typename detail::MachineInputChecks<typename Machine::SkillTypes, Robots...>::type;

}  // namespace concerto::control
