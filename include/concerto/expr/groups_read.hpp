// The variable groups a type names, found at compile time from its template arguments and
// its declared Operands down to the leaves: what the controller checks against its space.
#pragma once

#include <type_traits>

#include "concerto/expr/expression.hpp"
#include "concerto/expr/variable_space.hpp"

namespace concerto::expr {

template <class... G>
struct GroupList {};

namespace detail {

template <class... L>
struct ConcatGroups;
template <>
struct ConcatGroups<> {
  using type = GroupList<>;
};
template <class... A>
struct ConcatGroups<GroupList<A...>> {
  using type = GroupList<A...>;
};
template <class... A, class... B, class... Rest>
struct ConcatGroups<GroupList<A...>, GroupList<B...>, Rest...> {
  using type = typename ConcatGroups<GroupList<A..., B...>, Rest...>::type;
};

template <class T>
using GroupIfVariable = std::conditional_t<VariableGroup<T>, GroupList<T>, GroupList<>>;

// The groups among a type's own template arguments: a leaf's (RobotFrame<G>,
// GroupVariable<G>) and a skill's (Hold<G>, CartesianMotion<G, F>, GuardedMotion<G, slot>),
// including groups a skill reads without an expression (its joint columns, its chi).
template <class T>
struct GroupArguments {
  using type = GroupList<>;
};
template <template <class...> class T, class... A>
struct GroupArguments<T<A...>> {
  using type = typename ConcatGroups<GroupIfVariable<A>...>::type;
};
template <template <class, int> class T, class A, int kN>
struct GroupArguments<T<A, kN>> {
  using type = GroupIfVariable<A>;
};

template <class T>
struct GroupsReadOf;
template <class List>
struct GroupsReadOfList;
template <class... T>
struct GroupsReadOfList<Operands<T...>> {
  using type = typename ConcatGroups<typename GroupsReadOf<T>::type...>::type;
};
template <class T, bool = requires { typename T::Operands; }>
struct OperandGroups {
  using type = typename GroupsReadOfList<typename T::Operands>::type;
};
template <class T>
struct OperandGroups<T, false> {  // the skill protocol's check says what is missing
  using type = GroupList<>;
};

template <class T>
struct GroupsReadOf {
  using type = typename ConcatGroups<typename GroupArguments<T>::type, typename OperandGroups<T>::type>::type;
};

}  // namespace detail

// Every variable group T names (a GroupList<G...>, a group once per mention), through its
// template arguments and T::Operands recursively (a composition's skills, a constraint's
// expressions). Compile time only.
template <class T>
using GroupsRead = typename detail::GroupsReadOf<T>::type;

}  // namespace concerto::expr
