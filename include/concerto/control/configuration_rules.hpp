// The compile-time rules of a controller's configuration: robots on distinct joint groups of
// its space, wrench slots inside its inputs and disjoint, skills' groups inside its space.
#pragma once

#include <tuple>
#include <type_traits>

#include "concerto/control/controlled_robot.hpp"
#include "concerto/expr/groups_read.hpp"

namespace concerto::control {

// Doubles of the context's inputs a robot's wrench takes: [F; tau], base coordinates.
inline constexpr int kWrenchWidth = 6;

// Each rule is a checking template instantiated per robot, pair of robots or skill and group,
// so that its diagnostic names them (control::Robot<group, wrench slot>, -1: none); value is
// true, and instantiating it with a configuration that breaks the rule fails with the rule
// as the first error.
template <class Robot, class Space>
struct RobotGroupIsInSpace {
  static_assert(Space::template contains<typename Robot::Group>,
                "concerto: a robot's joint group is not in the controller's variable space: add it to the "
                "context's expr::VariableSpace");
  static constexpr bool value = true;
};
template <class RobotA, class RobotB>
struct RobotsDriveDistinctGroups {
  static_assert(!std::is_same_v<typename RobotA::Group, typename RobotB::Group>,
                "concerto: two robots of a controller drive one joint group: each control::Robot has its own "
                "expr::JointGroup");
  static constexpr bool value = true;
};
template <int kInputs, class Robot>
struct WrenchSlotFitsInputs {
  static_assert(Robot::kWrench == kNoWrench || (Robot::kWrench >= 0 && Robot::kWrench + kWrenchWidth <= kInputs),
                "concerto: a robot's wrench slot [slot, slot + 6) lies outside the context's inputs");
  static constexpr bool value = true;
};
template <class RobotA, class RobotB>
struct WrenchSlotsAreDisjoint {
  static_assert(RobotA::kWrench == kNoWrench || RobotB::kWrench == kNoWrench ||
                    RobotA::kWrench >= RobotB::kWrench + kWrenchWidth || RobotB::kWrench >= RobotA::kWrench + kWrenchWidth,
                "concerto: two robots' wrench slots overlap");
  static constexpr bool value = true;
};
// Group is named by Skill (its template arguments or an expression it evaluates): a skill's
// rows and its state live in the space's columns and values.
template <class Skill, class Group, class Space>
struct SkillGroupIsInSpace {
  static_assert(Space::template contains<Group>,
                "concerto: a skill's variable group (a robot's JointGroup or a FeatureGroup) is not in the "
                "controller's variable space: add it to the context's expr::VariableSpace");
  static constexpr bool value = true;
};

namespace detail {

// Check<A, B>::value for every pair A before B of the list.
template <template <class, class> class Check, class... R>
struct EveryPair {
  static constexpr bool value = true;
};
template <template <class, class> class Check, class First, class... Rest>
struct EveryPair<Check, First, Rest...> {
  static constexpr bool value = (Check<First, Rest>::value && ... && true) && EveryPair<Check, Rest...>::value;
};

template <class Skill, class Groups, class Space>
struct SkillGroupsAreInSpace;
template <class Skill, class... G, class Space>
struct SkillGroupsAreInSpace<Skill, expr::GroupList<G...>, Space> {
  static constexpr bool value = (SkillGroupIsInSpace<Skill, G, Space>::value && ... && true);
};
template <class SkillTuple, class Space>
struct AllSkillGroupsAreInSpace;
template <class... Skill, class Space>
struct AllSkillGroupsAreInSpace<std::tuple<Skill...>, Space> {
  static constexpr bool value = (SkillGroupsAreInSpace<Skill, expr::GroupsRead<Skill>, Space>::value && ... && true);
};

}  // namespace detail

// The rules over a controller's robots and machine. Compile time only.
template <class Space, class... Robots>
inline constexpr bool robots_in_space = (RobotGroupIsInSpace<Robots, Space>::value && ... && true);
template <class... Robots>
inline constexpr bool robots_on_distinct_groups = detail::EveryPair<RobotsDriveDistinctGroups, Robots...>::value;
template <int kInputs, class... Robots>
inline constexpr bool wrench_slots_fit = (WrenchSlotFitsInputs<kInputs, Robots>::value && ... && true);
template <class... Robots>
inline constexpr bool wrench_slots_disjoint = detail::EveryPair<WrenchSlotsAreDisjoint, Robots...>::value;
template <class Machine, class Space>
inline constexpr bool machine_groups_in_space =
    detail::AllSkillGroupsAreInSpace<typename Machine::SkillTypes, Space>::value;

}  // namespace concerto::control
