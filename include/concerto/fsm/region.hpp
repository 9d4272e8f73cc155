// One region of a state machine (one robot's task): its states' skills in static storage,
// the active one, and its transition table, all checked at compile time.
#pragma once

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <tuple>
#include <type_traits>
#include <utility>

#include "concerto/fsm/events.hpp"
#include "concerto/fsm/state.hpp"
#include "concerto/fsm/transition.hpp"
#include "concerto/skill/skill_type.hpp"

namespace concerto::fsm {

template <class Initial, class States, class Table>
class Region;

// Every state's skill lives in the region (no heap; the region's size is the sum of its
// skills'), one of them active. Each cycle the machine writes the active skill's rows,
// steps it after the solve, then evaluates the table: the first row leaving the active
// state whose event occurred enters its target (entry action, then activate()).
// Memory: sizeof the skills plus a few words. Cost per cycle: the active skill's, plus one
// event evaluation per table row leaving the active state (until one fires).
template <class Initial, class... S, class... T>
class Region<Initial, StateList<S...>, TransitionTable<T...>> {
  static_assert(sizeof...(S) > 0, "concerto: a region has at least one state");

  template <class Tag, std::size_t... I>
  static constexpr int find(std::index_sequence<I...>) noexcept {
    int index = -1;
    ((std::is_same_v<Tag, typename S::tag> && index < 0 ? (index = static_cast<int>(I)) : 0), ...);
    return index;
  }

 public:
  static constexpr int kStates = static_cast<int>(sizeof...(S));
  // The index of the state tagged Tag, -1 when the region has none.
  template <class Tag>
  static constexpr int index_of = find<Tag>(std::index_sequence_for<S...>{});
  // The most task rows one of its states writes (the region's share of the QP capacity).
  static constexpr int kMaxRows = std::max({S::skill_type::kRows...});
  // Every state's skill type, in state order (for compile-time checks over the machine).
  using SkillTypes = std::tuple<typename S::skill_type...>;

 private:
  template <class Tag>
  static constexpr bool has_state = index_of<Tag> >= 0;
  template <class Tag>
  static constexpr int count_of = (0 + ... + (std::is_same_v<Tag, typename S::tag> ? 1 : 0));
  static_assert(((count_of<typename S::tag> == 1) && ...), "concerto: two states of a region have the same tag");
  static_assert(has_state<Initial>, "concerto: the initial state is not a state of its region");
  static_assert(((std::is_same_v<typename T::from, AnyState> || has_state<typename T::from>) && ...),
                "concerto: a transition leaves a state that is not in its region");
  static_assert((has_state<typename T::to> && ...), "concerto: a transition enters a state that is not in its region");

  template <int I>
  using StateAt = std::tuple_element_t<static_cast<std::size_t>(I), std::tuple<S...>>;

 public:
  // The region's weights on every one of its skills' (the paper weights the iiwa's skills
  // above the LWR4's): multiplied into the task and progress weights of the active state.
  skill::SkillWeights factors{};

  template <class Tag>
  [[nodiscard]] auto& skill() noexcept {
    static_assert(has_state<Tag>, "concerto: the region has no state with this tag");
    return std::get<static_cast<std::size_t>(index_of<Tag>)>(skills_);
  }
  template <class Tag>
  [[nodiscard]] const auto& skill() const noexcept {
    static_assert(has_state<Tag>, "concerto: the region has no state with this tag");
    return std::get<static_cast<std::size_t>(index_of<Tag>)>(skills_);
  }
  template <class Tag>
  [[nodiscard]] bool is_active() const noexcept {
    return has_state<Tag> && active_ == index_of<Tag>;
  }
  [[nodiscard]] int active() const noexcept { return active_; }
  [[nodiscard]] const char* active_name() const noexcept { return kNames[static_cast<std::size_t>(active_)]; }
  [[nodiscard]] static constexpr const char* name_of(int state) noexcept { return kNames[static_cast<std::size_t>(state)]; }
  // States entered since start() (the first counts): changes exactly when the state does.
  [[nodiscard]] std::uint32_t entries() const noexcept { return entries_; }
  [[nodiscard]] double time_in_state() const noexcept { return time_in_state_; }
  // The table row that fired in the last dispatch (-1 when none did) and its event's name
  // (the event type's kName, "event" for an event without one; "" when none fired).
  [[nodiscard]] int fired_row() const noexcept { return last_row_; }
  [[nodiscard]] const char* fired_event() const noexcept {
    return last_row_ < 0 ? "" : kEventNames[static_cast<std::size_t>(last_row_)];
  }

  // Enters the initial state.
  template <class Context, class Io>
  void start(Context& ctx, Io& io) noexcept {
    entries_ = 0;
    enter(index_of<Initial>, ctx, io);
  }

  // Calls f(skill) on the active state's skill; returns what f returns (bool).
  template <class F>
  [[nodiscard]] bool visit_active(F&& f) noexcept {
    return visit(f, std::index_sequence_for<S...>{});
  }
  template <class F>
  [[nodiscard]] bool visit_active(F&& f) const noexcept {
    return visit(f, std::index_sequence_for<S...>{});
  }

  // Calls f(skill) on every state's skill, active or not, in state order: for checks of the
  // configuration over all states before the machine starts (control/control_point_rule.hpp).
  template <class F>
  void for_each_skill(F&& f) const noexcept {
    std::apply([&](const auto&... skill) { (f(skill), ...); }, skills_);
  }

  // After the solve: the active skill's step, and the time in state.
  template <class Context>
  void step(const Context& ctx, double dt) noexcept {
    (void)visit_active([&](auto& s) {
      s.step(ctx, dt);
      return true;
    });
    time_in_state_ += dt;
  }

  // Evaluates the table for the active state; enters the target of the first row that
  // fires. True when the state changed.
  template <class Machine, class Context, class Io>
  bool dispatch(const Machine& machine, Context& ctx, Io& io, std::uint32_t faults) noexcept {
    const EventSource<Machine, Io> source{machine, io, faults, time_in_state_};
    int next = -1;
    int row = -1;
    (void)dispatch_from(source, next, row, std::index_sequence_for<S...>{});
    last_row_ = row;
    if (next < 0) return false;
    enter(next, ctx, io);
    return true;
  }

 private:
  static constexpr std::array<const char*, sizeof...(S)> kNames{S::tag::kName...};
  template <class Event>
  static constexpr const char* event_name() noexcept {
    if constexpr (requires { Event::kName; })
      return Event::kName;
    else
      return "event";
  }
  static constexpr std::array<const char*, (sizeof...(T) > 0 ? sizeof...(T) : 1)> kEventNames{event_name<typename T::event>()...};

  template <class F, std::size_t... I>
  bool visit(F& f, std::index_sequence<I...>) noexcept {
    bool result = false;
    (void)((active_ == static_cast<int>(I) ? (result = f(std::get<I>(skills_)), true) : false) || ...);
    return result;
  }
  template <class F, std::size_t... I>
  bool visit(F& f, std::index_sequence<I...>) const noexcept {
    bool result = false;
    (void)((active_ == static_cast<int>(I) ? (result = f(std::get<I>(skills_)), true) : false) || ...);
    return result;
  }

  template <class Source, std::size_t... I>
  bool dispatch_from(const Source& source, int& next, int& row, std::index_sequence<I...>) noexcept {
    return ((active_ == static_cast<int>(I)
                 ? (next = first_firing<static_cast<int>(I)>(std::get<I>(skills_), source, row), true)
                 : false) ||
            ...);
  }
  // The target of the first row leaving state I whose event occurred, or -1; `row` its
  // index in the table.
  template <int I, class Skill, class Source>
  static int first_firing(const Skill& s, const Source& source, int& row) noexcept {
    int next = -1;
    [&]<std::size_t... K>(std::index_sequence<K...>) {
      ((next < 0 ? (next = try_row<T, I>(s, source), row = next >= 0 ? static_cast<int>(K) : -1, 0) : 0), ...);
    }(std::index_sequence_for<T...>{});
    return next;
  }
  template <class Row, int I, class Skill, class Source>
  static int try_row(const Skill& s, const Source& source) noexcept {
    constexpr bool from_here = std::is_same_v<typename Row::from, AnyState>
                                   ? index_of<typename Row::to> != I  // a wildcard never re-enters its target
                                   : index_of<typename Row::from> == I;
    if constexpr (from_here) {
      return Row::event::occurred(s, source) ? index_of<typename Row::to> : -1;
    } else {
      return -1;
    }
  }

  template <class Context, class Io>
  void enter(int index, Context& ctx, Io& io) noexcept {
    enter_impl(index, ctx, io, std::index_sequence_for<S...>{});
  }
  template <class Context, class Io, std::size_t... I>
  void enter_impl(int index, Context& ctx, Io& io, std::index_sequence<I...>) noexcept {
    (void)((index == static_cast<int>(I) ? (enter_state<static_cast<int>(I)>(ctx, io), true) : false) || ...);
  }
  template <int I, class Context, class Io>
  void enter_state(Context& ctx, Io& io) noexcept {
    auto& s = std::get<static_cast<std::size_t>(I)>(skills_);
    StateAt<I>::entry::on_entry(s, ctx, io);
    s.activate(ctx);
    active_ = I;
    ++entries_;
    time_in_state_ = 0.0;
  }

  std::tuple<typename S::skill_type...> skills_{};
  int active_ = index_of<Initial>;
  std::uint32_t entries_ = 0;
  int last_row_ = -1;
  double time_in_state_ = 0.0;  // s
};

}  // namespace concerto::fsm
