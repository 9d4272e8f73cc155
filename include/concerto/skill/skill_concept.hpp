// What a skill is to the rest of the library: the members of the skill protocol, each as a
// compile-time test, and the Skill concept that holds when a type has all of them.
#pragma once

#include <concepts>
#include <type_traits>

#include "concerto/expr/inputs_read.hpp"
#include "concerto/skill/skill_type.hpp"

namespace concerto::skill {

// The protocol, member by member with units and the order of calls within a cycle, is in
// include/concerto/skill/README.md. The rows and the state a skill writes go through its
// context and row writer, template parameters of its members: the tests below call them
// with probe types (the members are templates, so only their declarations are checked),
// and skill_protocol.hpp states which member a type lacks, one static_assert each.
namespace protocol {

// Stand-ins for an expr::EvalContext and a task::TaskRowWriter: a skill's members are
// templates over both, never written for one concrete context or writer.
struct ProbeContext {};
struct ProbeRowWriter {};

template <class S>
concept HasType = requires {
  requires std::same_as<std::remove_cv_t<decltype(S::kType)>, SkillType>;
  typename std::integral_constant<SkillType, S::kType>;  // a constant expression
};
template <class S>
concept HasRows = requires {
  requires std::convertible_to<decltype(S::kRows), int>;
  typename std::integral_constant<int, S::kRows>;
};
template <class S>
concept HasWeights = requires(S& s) {
  { s.weights } -> std::same_as<SkillWeights&>;
};
template <class S>
concept HasTaskRows = requires(S& s, const ProbeContext& ctx, ProbeRowWriter& writer, SkillWeights factors) {
  { s.write_task_rows(ctx, writer, factors) } -> std::convertible_to<bool>;
};
template <class S>
concept HasProgressRows = requires(S& s, const ProbeContext& ctx, ProbeRowWriter& writer, SkillWeights factors) {
  { s.write_progress_rows(ctx, writer, factors) } -> std::convertible_to<bool>;
};
template <class S>
concept HasActivate = requires(S& s, ProbeContext& ctx) { s.activate(ctx); };
template <class S>
concept HasStep = requires(S& s, const ProbeContext& ctx, double dt) { s.step(ctx, dt); };
template <class S>
concept HasProgress = requires(const S& s) {
  { s.progress() } -> std::convertible_to<double>;
};
template <class S>
concept HasProgressRate = requires(const S& s) {
  { s.progress_rate() } -> std::convertible_to<double>;
};
template <class S>
concept HasNominalProgressRate = requires(const S& s) {
  { s.nominal_progress_rate() } -> std::convertible_to<double>;
};
template <class S>
concept HasProgressTracking = requires(S& s, const ProbeContext& ctx, ProbeRowWriter& writer, double target,
                                       double target_rate, double gain, double weight) {
  { s.write_progress_tracking(ctx, writer, target, target_rate, gain, weight) } -> std::convertible_to<bool>;
};

// Type I needs write_progress_tracking (a composition or a coupling replaces its progress
// rows by one); false for a type without kType, whose absence is reported on its own.
template <class S>
inline constexpr bool needs_progress_tracking = [] {
  if constexpr (HasType<S>)
    return S::kType == SkillType::kI;
  else
    return false;
}();

}  // namespace protocol

template <class S>
concept Skill = protocol::HasType<S> && protocol::HasRows<S> && expr::DeclaresOperands<S> &&
                protocol::HasWeights<S> && protocol::HasTaskRows<S> && protocol::HasProgressRows<S> &&
                protocol::HasActivate<S> && protocol::HasStep<S> && protocol::HasProgress<S> &&
                protocol::HasProgressRate<S> && protocol::HasNominalProgressRate<S> &&
                (!protocol::needs_progress_tracking<S> || protocol::HasProgressTracking<S>);

template <class S>
inline constexpr bool is_type_i = S::kType == SkillType::kI;
template <class S>
inline constexpr bool has_progress = S::kType != SkillType::kIII;

}  // namespace concerto::skill
