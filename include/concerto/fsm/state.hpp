// A state of a region of a state machine: a tag type that names it and the skill (or
// composition) that is active while the region is in it, with an optional entry action.
#pragma once

#include <concepts>

namespace concerto::fsm {

// A tag is an empty type with `static constexpr const char* kName`: the state's identity in
// transition tables and couplings, and its name in cycle reports and traces.
template <class T>
concept StateTag = requires {
  { T::kName } -> std::convertible_to<const char*>;
};

// The entry action of a state that has none.
struct NoEntry {
  template <class Skill, class Context, class Io>
  static void on_entry(Skill&, Context&, Io&) noexcept {}
};

// Entry is a type with `static void on_entry(Skill&, Context&, Io&) noexcept`, run when the
// region enters the state, before the skill's activate(): it sets the skill's parameters
// from the present situation (a retreat 10 cm above wherever the insertion ended) and
// commands the application's devices through Io (close a gripper). activate() then starts
// the skill from the current pose.
// SkillType is checked against the whole skill protocol by the machine that holds the state,
// before it instantiates its regions (fsm::MachineSkills, skill::ProtocolOfEach): not by a
// constraint on the parameter, so that the first error names the missing member, and not
// here, two templates deeper, each of which GCC prints ahead of the error.
template <StateTag Tag, class SkillType, class Entry = NoEntry>
struct State {
  using tag = Tag;
  using skill_type = SkillType;
  using entry = Entry;
};

}  // namespace concerto::fsm
