// The compile-time check of the whole skill protocol, instantiated where a skill enters a
// state, a composition, a machine or a controller: one static_assert per member, naming the skill type.
#pragma once

#include "concerto/skill/skill_concept.hpp"

namespace concerto::skill {

// SkillProtocol<S>::value is true; instantiating it with a type that lacks a member of the
// protocol (README.md in this folder) fails with that member's rule as the first error, and
// the diagnostic's "in instantiation of SkillProtocol<S>" names the type. Each rule is
// checked on its own, so a type missing two members gets two messages and nothing else
// from here. Compile time only.
template <class S>
struct SkillProtocol {
  static_assert(protocol::HasType<S>,
                "concerto: a skill declares static constexpr skill::SkillType kType (kI, kII or kIII; derive a Type "
                "III skill from skill::ReactiveSkill)");
  static_assert(protocol::HasRows<S>,
                "concerto: a skill declares static constexpr int kRows, the most QP rows it writes in one cycle");
  static_assert(expr::DeclaresOperands<S>,
                "concerto: a skill declares what it evaluates, using Operands = expr::Operands<its constraints, "
                "monitors and expressions> (expr::Operands<> for none): the controller checks the input slots "
                "they read");
  static_assert(protocol::HasWeights<S>, "concerto: a skill has a member skill::SkillWeights weights (its w_t, w_p)");
  static_assert(protocol::HasTaskRows<S>,
                "concerto: a skill has template <class Context, class Writer> bool write_task_rows(const Context&, "
                "Writer&, skill::SkillWeights factors)");
  static_assert(protocol::HasProgressRows<S>,
                "concerto: a skill has template <class Context, class Writer> bool write_progress_rows(const "
                "Context&, Writer&, skill::SkillWeights factors)");
  static_assert(protocol::HasActivate<S>,
                "concerto: a skill has template <class Context> void activate(Context&), called when it becomes "
                "active");
  static_assert(protocol::HasStep<S>,
                "concerto: a skill has template <class Context> void step(const Context&, double dt), called after "
                "each cycle's solve (dt in s)");
  static_assert(protocol::HasProgress<S>,
                "concerto: a skill has double progress() const: s in [0, 1] (Type I), its estimate (Type II), 0 "
                "(Type III)");
  static_assert(protocol::HasProgressRate<S>,
                "concerto: a skill has double progress_rate() const: ds/dt over the last cycle, 1/s");
  static_assert(protocol::HasNominalProgressRate<S>,
                "concerto: a skill has double nominal_progress_rate() const: the rate its own progress rows ask "
                "for now, 1/s");
  static_assert(!protocol::needs_progress_tracking<S> || protocol::HasProgressTracking<S>,
                "concerto: a Type I skill has template <class Context, class Writer> bool "
                "write_progress_tracking(const Context&, Writer&, double target, double target_rate, double gain, "
                "double weight), the row a composition or a coupling puts in place of its progress rows");
  static constexpr bool value = true;
};

template <class... S>
struct SkillList {};

// The skills a composition is made of (its first and second skill), named from its template
// arguments alone, so that they are checked before the composition is instantiated: each
// composition pattern specializes it next to its definition. Empty for a skill of its own.
template <class S>
struct ComposedOf {
  using type = SkillList<>;
};

namespace detail {

template <class... L>
struct JoinSkills;
template <>
struct JoinSkills<> {
  using type = SkillList<>;
};
template <class... A>
struct JoinSkills<SkillList<A...>> {
  using type = SkillList<A...>;
};
template <class... A, class... B, class... Rest>
struct JoinSkills<SkillList<A...>, SkillList<B...>, Rest...> {
  using type = typename JoinSkills<SkillList<A..., B...>, Rest...>::type;
};

template <class S>
struct ComponentsFirstOf;
template <class List>
struct ComponentsFirstOfList;
template <class... S>
struct ComponentsFirstOfList<SkillList<S...>> {
  using type = typename JoinSkills<typename ComponentsFirstOf<S>::type...>::type;
};
template <class S>
struct ComponentsFirstOf {
  using type = typename JoinSkills<typename ComponentsFirstOfList<typename ComposedOf<S>::type>::type,
                                   SkillList<S>>::type;
};

}  // namespace detail

// The skills of the lists L... (SkillLists), each preceded by the skills it is composed of,
// recursively: a master-slave's master and slave come before the composition itself.
template <class... L>
using ComponentsFirst =
    typename detail::ComponentsFirstOfList<typename detail::JoinSkills<L...>::type>::type;

// ProtocolOfEach<SkillList<S...>>::value is true; instantiating it checks SkillProtocol<S>
// for each S in order. Instantiated from the outermost template a user names (a machine, a
// controller) with ComponentsFirst's list, a missing member is the first error with only
// this template between the user's line and SkillProtocol<S> naming the skill: no
// composition, state or region is instantiated before (GCC prints every template between,
// one line each, ahead of the error). Compile time only.
template <class List>
struct ProtocolOfEach;
template <class... S>
struct ProtocolOfEach<SkillList<S...>> {
  static_assert((SkillProtocol<S>::value && ... && true));
  static constexpr bool value = true;
};

}  // namespace concerto::skill
