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

// AllOf<Check...>::value instantiates every Check (a rule above) from its own initializer:
// the only template between the controller's static_assert and a broken rule, so that the
// rule is the first error within a few lines (GCC prints one line per template between).
template <class... Check>
struct AllOf {
  static constexpr bool value = (Check::value && ... && true);
};

template <class... L>
struct JoinChecks;
template <>
struct JoinChecks<> {
  using type = AllOf<>;
};
template <class... A>
struct JoinChecks<AllOf<A...>> {
  using type = AllOf<A...>;
};
template <class... A, class... B, class... Rest>
struct JoinChecks<AllOf<A...>, AllOf<B...>, Rest...> {
  using type = typename JoinChecks<AllOf<A..., B...>, Rest...>::type;
};

// AllOf<Check<A, B>...> for every pair A before B of the list.
template <template <class, class> class Check, class... R>
struct EveryPair {
  using type = AllOf<>;
};
template <template <class, class> class Check, class First, class... Rest>
struct EveryPair<Check, First, Rest...> {
  using type = typename JoinChecks<AllOf<Check<First, Rest>...>, typename EveryPair<Check, Rest...>::type>::type;
};

template <class Skill, class Groups, class Space>
struct SkillGroupChecks;
template <class Skill, class... G, class Space>
struct SkillGroupChecks<Skill, expr::GroupList<G...>, Space> {
  using type = AllOf<SkillGroupIsInSpace<Skill, G, Space>...>;
};
template <class SkillTuple, class Space>
struct MachineGroupChecks;
template <class... Skill, class Space>
struct MachineGroupChecks<std::tuple<Skill...>, Space> {
  using type = typename JoinChecks<typename SkillGroupChecks<Skill, expr::GroupsRead<Skill>, Space>::type...>::type;
};

}  // namespace detail

// The rules over a controller's robots and machine, each ::value true where it holds (naming
// them instantiates nothing; ::value checks every robot, pair or skill and group). Compile
// time only.
template <class Space, class... Robots>
using RobotsInSpace = detail::AllOf<RobotGroupIsInSpace<Robots, Space>...>;
template <class... Robots>
using RobotsOnDistinctGroups = typename detail::EveryPair<RobotsDriveDistinctGroups, Robots...>::type;
template <int kInputs, class... Robots>
using WrenchSlotsFit = detail::AllOf<WrenchSlotFitsInputs<kInputs, Robots>...>;
template <class... Robots>
using WrenchSlotsDisjoint = typename detail::EveryPair<WrenchSlotsAreDisjoint, Robots...>::type;
template <class Machine, class Space>
using MachineGroupsInSpace = typename detail::MachineGroupChecks<typename Machine::SkillTypes, Space>::type;

}  // namespace concerto::control
