// The transition table of a region: rows "from state, on event, to state" as types, checked
// at compile time against the region's states, evaluated in table order each cycle.
#pragma once

namespace concerto::fsm {

// The wildcard source: the transition leaves whatever state is active (e.g. to a safe
// state on a fault), except the state it enters.
struct AnyState {
  static constexpr const char* kName = "any";
};

// From and To are state tags (From may be AnyState); Event a type with
//   template <class Skill, class Source> static bool occurred(const Skill&, const Source&) noexcept
// evaluated on the active state's skill with an EventSource (events.hpp).
template <class From, class Event, class To>
struct Transition {
  using from = From;
  using event = Event;
  using to = To;
};

// The rows of a region's table. The first row whose source is the active state (or
// AnyState) and whose event occurred fires; at most one transition per region per cycle.
template <class... Transitions>
struct TransitionTable {};

// The states of a region, each an fsm::State.
template <class... States>
struct StateList {};

}  // namespace concerto::fsm
