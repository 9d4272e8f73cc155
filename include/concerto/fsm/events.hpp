// The events transitions fire on: a skill's own completion or contact, a controller fault,
// another region's state, the time spent in the state. Applications add their own types
// with the same static occurred().
#pragma once

#include <cstdint>

#include "concerto/skill/skill_concept.hpp"

namespace concerto::fsm {

// What an event sees besides the active skill: the machine (other regions' states), the
// application's I/O (e.g. gripper feedback), the controller's fault bits of this cycle, and
// how long the region has been in its state (s, controller time).
template <class Machine, class Io>
struct EventSource {
  const Machine& machine;
  const Io& io;
  std::uint32_t faults;
  double time_in_state;
};

// The skill reached its goal: its done() where it has one, else progress >= 1 (within the
// rounding of the profile's last step). A state without progress (Type III) never is done:
// a compile error, not an event that never fires.
struct Done {
  static constexpr const char* kName = "done";
  template <class Skill, class Source>
  [[nodiscard]] static bool occurred(const Skill& s, const Source&) noexcept {
    if constexpr (requires { s.done(); }) {
      return s.done();
    } else {
      static_assert(skill::has_progress<Skill>, "concerto: Done needs a state with progress (Type I or II)");
      return s.progress() >= 1.0 - kProgressTolerance;
    }
  }
  static constexpr double kProgressTolerance = 1e-9;
};

// A guarded motion's contact monitor fired in the last cycle.
struct Contact {
  static constexpr const char* kName = "contact";
  template <class Skill, class Source>
  [[nodiscard]] static bool occurred(const Skill& s, const Source&) noexcept {
    static_assert(requires { s.contact_event(); }, "concerto: Contact needs a state whose skill has contact_event()");
    return s.contact_event();
  }
};

// The controller reported a fault this cycle (input validation, a failed solve, overruns).
struct Fault {
  static constexpr const char* kName = "fault";
  template <class Skill, class Source>
  [[nodiscard]] static bool occurred(const Skill&, const Source& src) noexcept {
    return src.faults != 0;
  }
};

// Region kRegion of the machine is in the state tagged Tag: sequences one robot's task on
// another's (a robot waits until the other one has started its insertion).
template <int kRegion, class Tag>
struct InState {
  static constexpr const char* kName = "in state";
  template <class Skill, class Source>
  [[nodiscard]] static bool occurred(const Skill&, const Source& src) noexcept {
    return src.machine.template region<kRegion>().template is_active<Tag>();
  }
};

// Region kRegion is in the state tagged Tag and that state's progress is at least
// kPermille / 1000: a robot starts a motion shortly before another robot's motion that it
// will lead (integer permille: no floating-point template parameters).
template <int kRegion, class Tag, int kPermille>
struct Reached {
  static constexpr const char* kName = "reached";
  static_assert(kPermille >= 0 && kPermille <= 1000, "concerto: Reached takes a progress in permille, 0 to 1000");
  template <class Skill, class Source>
  [[nodiscard]] static bool occurred(const Skill&, const Source& src) noexcept {
    const auto& region = src.machine.template region<kRegion>();
    return region.template is_active<Tag>() && region.template skill<Tag>().progress() >= 1e-3 * kPermille;
  }
};

// The region has been in its state for at least kMilliseconds (integer: no floating-point
// template parameters, DESIGN.md section 3).
template <int kMilliseconds>
struct After {
  static constexpr const char* kName = "after";
  static_assert(kMilliseconds >= 0, "concerto: After needs a duration >= 0 ms");
  template <class Skill, class Source>
  [[nodiscard]] static bool occurred(const Skill&, const Source& src) noexcept {
    return src.time_in_state >= 1e-3 * kMilliseconds - 1e-9;
  }
};

}  // namespace concerto::fsm
