// The rule that a skill acting on a control point (TCP or flange) reads its robot's wrench
// about that same point, checked over every skill of a machine before the controller starts.
#pragma once

#include <array>
#include <concepts>
#include <cstddef>
#include <tuple>
#include <utility>

#include "concerto/control/controlled_robot.hpp"
#include "concerto/control/provided_inputs.hpp"
#include "concerto/expr/inputs_read.hpp"
#include "concerto/sensing/payload.hpp"
#include "concerto/skill/control_point.hpp"

namespace concerto::control {

// The point a robot's compensated wrench is taken about, as a skill's control point.
[[nodiscard]] constexpr skill::ControlPoint control_point_of(WrenchReference about) noexcept {
  return about == WrenchReference::kFlange ? skill::ControlPoint::kFlange : skill::ControlPoint::kTcp;
}

// A skill that lets its parameters choose its control point (the library's Cartesian skills,
// and a user's skill that follows them: `parameters.control_point`).
template <class S>
concept ChoosesControlPoint = requires(const S& s) {
  { s.parameters.control_point } -> std::convertible_to<skill::ControlPoint>;
};
// A composition of two skills (skill_pair.hpp): the rule applies to each of them.
template <class S>
concept ComposesTwoSkills = requires(const S& s) {
  s.first;
  s.second;
};

namespace detail {

template <class Skill, class Slots, class... Robots>
struct AgreesWithWrenches;
template <class Skill, class... Slot, class... Robots>
struct AgreesWithWrenches<Skill, expr::InputSlots<Slot...>, Robots...> {
  // Every robot whose wrench one of the skill's input slots lies in must have its wrench
  // about the skill's control point.
  [[nodiscard]] static bool check(skill::ControlPoint point,
                                  const std::array<WrenchReference, sizeof...(Robots)>& about) noexcept {
    bool ok = true;
    [&]<std::size_t... I>(std::index_sequence<I...>) {
      ((ok = ok && (!reads_wrench_of<std::tuple_element_t<I, std::tuple<Robots...>>>() ||
                    control_point_of(about[I]) == point)),
       ...);
    }(std::index_sequence_for<Robots...>{});
    return ok;
  }
  template <class Robot>
  [[nodiscard]] static constexpr bool reads_wrench_of() noexcept {
    return (is_provided_by<Slot, Robot> || ... || false);
  }
};

}  // namespace detail

// True when every skill in `skill` (itself, or each skill of a composition, however nested)
// that chooses a control point and reads the wrench of one of Robots (an input slot inside
// that robot's wrench slot) chooses the point that robot's wrench is about: about[i] is
// robot i's WrenchCompensationSettings::about. A force alone is the same about any point,
// but a skill that moves the TCP while reading the torque about the flange (or the reverse)
// acts on the wrong lever arm without a sign of it, so the rule is on the skill, whatever
// part of the wrench it reads. Configuration time (O(skills x slots x robots), no heap).
template <class... Robots, class Skill>
[[nodiscard]] bool control_point_agrees(const Skill& s,
                                        const std::array<WrenchReference, sizeof...(Robots)>& about) noexcept {
  if constexpr (ComposesTwoSkills<Skill>) {
    return control_point_agrees<Robots...>(s.first, about) && control_point_agrees<Robots...>(s.second, about);
  } else if constexpr (ChoosesControlPoint<Skill>) {
    return detail::AgreesWithWrenches<Skill, expr::InputsRead<Skill>, Robots...>::check(s.parameters.control_point,
                                                                                          about);
  } else {
    return true;  // no choice of point (joint space, collision pairs, a user's fixed point)
  }
}

// The same over every skill of a machine, active or not (fsm::Machine::for_each_skill).
template <class... Robots, class Machine>
[[nodiscard]] bool machine_control_points_agree(const Machine& machine,
                                                const std::array<WrenchReference, sizeof...(Robots)>& about) noexcept {
  bool ok = true;
  machine.for_each_skill([&](const auto& s) { ok = ok && control_point_agrees<Robots...>(s, about); });
  return ok;
}

}  // namespace concerto::control
